//! The `[terrain]` table as a `terrain::Profile`: the base course (flat, ISO 8608 random road, a
//! CSV file or an OpenCRG road) with the obstacles added onto it.

use terrain::crg::CrgRoad;
use terrain::{Base, Feature, OnTracks, Placement, Profile, ProfileBuilder, RandomProfile, Roughness};

use crate::schema::{
    at_line, iso_class, rms_definition, Loaded, ObstacleSpec, COURSE_MARGIN, DEFAULT_DITCH_WALL_SLOPE,
    DEFAULT_SPACING,
};
use crate::{Error, Result};

/// ISO 8608 waviness when `waviness` is not given.
const DEFAULT_WAVINESS: f64 = 2.0;

/// The ground a scenario's vehicle drives over, and the path it follows on it.
#[derive(Debug, Clone)]
pub struct Course {
    pub profile: Profile,
    /// (s, 1/m) points of the path's curvature when the terrain gives one (an OpenCRG road's
    /// reference line); `None` leaves the scenario's `[motion] curvature`.
    pub curvature: Option<Vec<(f64, f64)>>,
}

/// Builds the course for a vehicle of track gauge `gauge` (m). Terrain errors become usage errors
/// naming the scenario key (or the terrain file and line).
pub fn build(loaded: &Loaded, gauge: f64) -> Result<Profile> {
    Ok(course(loaded, gauge)?.profile)
}

/// [`build`] with the path's curvature of a terrain that has one.
pub fn course(loaded: &Loaded, gauge: f64) -> Result<Course> {
    let road = crg_road(loaded)?;
    let profile = profile(loaded, gauge, road.as_ref())?;
    let curvature = road.map(|(road, _)| road.curvature_points());
    Ok(Course { profile, curvature })
}

fn profile(loaded: &Loaded, gauge: f64, road: Option<&(CrgRoad, String)>) -> Result<Profile> {
    let sc = &loaded.scenario;
    let t = &sc.terrain;
    let name = &loaded.name;
    let obstacle_end = t.obstacles.iter().map(|o| o.at).fold(0.0, f64::max);
    let needed = (sc.distance_bound() + COURSE_MARGIN).max(obstacle_end + COURSE_MARGIN);
    let (base, length, spacing) = match t.kind.as_str() {
        "flat" => (Base::Flat, t.length.unwrap_or(needed), t.spacing.unwrap_or(DEFAULT_SPACING)),
        "iso8608" => {
            let waviness = t.waviness.unwrap_or(DEFAULT_WAVINESS);
            let roughness = if let Some(class) = &t.class {
                let class = iso_class(class).map_err(|m| Error::invalid(format!("{name}: {m}")))?;
                if t.waviness.is_some() {
                    Roughness::Spectrum { gd0: class.gd0(), waviness }
                } else {
                    Roughness::Class { class }
                }
            } else if let Some(gd0) = t.gd0 {
                Roughness::Spectrum { gd0, waviness }
            } else {
                let definition = rms_definition(t.rms_definition.as_deref())
                    .map_err(|m| Error::invalid(format!("{name}: {m}")))?;
                Roughness::Rms { rms: t.rms.unwrap_or(0.0), waviness, definition }
            };
            let road = RandomProfile::new(roughness).with_seed(sc.seed);
            (Base::Random(road), t.length.unwrap_or(needed), t.spacing.unwrap_or(DEFAULT_SPACING))
        }
        _ => {
            let course = match road {
                Some((road, shown)) => crg_track_lines(road, shown, gauge, t.track_offset.unwrap_or(0.0))?,
                None => {
                    let relative = t.path.as_deref().unwrap_or(std::path::Path::new(""));
                    let path = loaded.base_dir.join(relative);
                    let shown = path.display().to_string();
                    let text = std::fs::read_to_string(&path).map_err(|e| {
                        Error::invalid(format!("{name}: [terrain] path: cannot read '{shown}': {e}"))
                    })?;
                    terrain::import::parse_csv(&text, gauge).map_err(|e| match e {
                        terrain::TerrainError::Csv { line, reason } => at_line(&shown, Some(line), &reason),
                        other => Error::invalid(format!("{shown}: {other}")),
                    })?
                }
            };
            if t.obstacles.is_empty() {
                return Ok(course);
            }
            let spacing = course.left.spacing();
            let length = course.left.end().max(obstacle_end + COURSE_MARGIN);
            (Base::Profile(course), length, spacing)
        }
    };
    let mut builder = ProfileBuilder::new(gauge, length, spacing).base(base);
    for o in &t.obstacles {
        builder = builder.feature(feature(o), placement(o));
    }
    builder.build().map_err(|e| Error::invalid(format!("{name}: {}", describe(&e))))
}

/// The OpenCRG road of a `type = 'crg'` terrain, with the file name as messages show it; `None`
/// for the other types.
fn crg_road(loaded: &Loaded) -> Result<Option<(CrgRoad, String)>> {
    let t = &loaded.scenario.terrain;
    if t.kind != "crg" {
        return Ok(None);
    }
    let path = loaded.base_dir.join(t.path.as_deref().unwrap_or(std::path::Path::new("")));
    let shown = path.display().to_string();
    let bytes = std::fs::read(&path).map_err(|e| {
        Error::invalid(format!("{}: [terrain] path: cannot read '{shown}': {e}", loaded.name))
    })?;
    Ok(Some((parse_crg(&bytes, &shown)?, shown)))
}

/// An OpenCRG file's bytes as a road; errors name the file `shown` and its line.
pub fn parse_crg(bytes: &[u8], shown: &str) -> Result<CrgRoad> {
    terrain::crg::parse(bytes).map_err(|e| at_line(shown, Some(e.line), &e.reason))
}

/// The two track lines of a CRG road as a profile; errors name the file `shown` and its line.
pub fn crg_track_lines(road: &CrgRoad, shown: &str, gauge: f64, offset: f64) -> Result<Profile> {
    road.track_lines(gauge, offset).map_err(|e| match e {
        terrain::TerrainError::Csv { line, reason } => at_line(shown, Some(line), &reason),
        other => Error::invalid(format!("{shown}: {other}")),
    })
}

/// The terrain crate's error with its field spelled as the scenario key.
fn describe(err: &terrain::TerrainError) -> String {
    match err {
        terrain::TerrainError::Invalid { field, reason } => {
            if let Some(rest) = field.strip_prefix("features[") {
                if let Some((index, key)) = rest.split_once("].") {
                    if let Ok(i) = index.parse::<usize>() {
                        return format!("[[terrain.obstacles]] #{} {key}: {reason}", i + 1);
                    }
                }
            }
            let key = match field.as_str() {
                "ds" => "spacing",
                other => other,
            };
            format!("[terrain] {key}: {reason}")
        }
        other => format!("[terrain]: {other}"),
    }
}

/// A checked obstacle table as the terrain crate's feature.
fn feature(o: &ObstacleSpec) -> Feature {
    let v = |x: Option<f64>| x.unwrap_or(0.0);
    match o.kind.as_str() {
        "half_round" => Feature::HalfRound { radius: v(o.radius) },
        "trapezoid" => Feature::Trapezoid {
            height: v(o.height),
            top_length: v(o.top_length),
            ramp_length: v(o.ramp_length),
        },
        "ditch" => Feature::Ditch {
            width: v(o.width),
            depth: v(o.depth),
            wall_slope: o.wall_slope.unwrap_or(DEFAULT_DITCH_WALL_SLOPE),
        },
        "step" => Feature::Step { height: v(o.height) },
        "sine" => Feature::Sine {
            amplitude: v(o.amplitude),
            wavelength: v(o.wavelength),
            count: o.count.unwrap_or(1),
        },
        _ => Feature::Grade { percent: v(o.percent) },
    }
}

fn placement(o: &ObstacleSpec) -> Placement {
    let tracks = match o.track.as_deref() {
        Some("left") => OnTracks::Left,
        Some("right") => OnTracks::Right,
        _ => OnTracks::Both,
    };
    Placement { at: o.at, tracks }
}
