//! Discrete terrain features (obstacles, ditches, steps, washboard, grades) added onto a base
//! profile, and the [`ProfileBuilder`] that assembles a course.
//!
//! Every feature starts at its placement distance `at` (m): it occupies `[at, at + extent]`, except a
//! step and a grade, which change the ground from `at` to the end of the course. Elevations add, so
//! a half-round on a grade sits on the slope.

use serde::{Deserialize, Serialize};

use crate::error::{require_positive, TerrainError};
pub use crate::feature::Feature;
use crate::iso8608::RandomProfile;
use crate::profile::{Profile, TrackProfile};

/// Which track lines a feature lies under.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnTracks {
    #[default]
    Both,
    Left,
    Right,
}

/// Where a feature is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// m, path distance where the feature starts.
    pub at: f64,
    #[serde(default)]
    pub tracks: OnTracks,
}

impl Placement {
    pub fn both(at: f64) -> Self {
        Self { at, tracks: OnTracks::Both }
    }
    pub fn left(at: f64) -> Self {
        Self { at, tracks: OnTracks::Left }
    }
    pub fn right(at: f64) -> Self {
        Self { at, tracks: OnTracks::Right }
    }
}

/// A feature with its placement, as one flat record: `{ type = "ditch", width = 2, depth = 1,
/// wall_slope = 4, at = 50, tracks = "both" }` (`tracks` optional).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlacedFeature {
    #[serde(flatten)]
    pub feature: Feature,
    /// m.
    pub at: f64,
    #[serde(default)]
    pub tracks: OnTracks,
}

/// The ground the features are added onto.
#[derive(Debug, Clone, PartialEq)]
pub enum Base {
    /// Level ground at elevation 0.
    Flat,
    /// An ISO 8608 random profile generated on the builder's grid.
    Random(RandomProfile),
    /// An existing profile (e.g. imported), sampled at the builder's grid points (linear
    /// interpolation, flat beyond its ends).
    Profile(Profile),
}

/// Assembles a course: a base profile on a grid of spacing `ds` over [0, length] plus features.
///
/// ```
/// use terrain::{Feature, Placement, ProfileBuilder};
/// let course = ProfileBuilder::new(2.159, 100.0, 0.01)
///     .feature(Feature::HalfRound { radius: 0.3 }, Placement::both(20.0))
///     .feature(Feature::Step { height: -0.2 }, Placement::left(60.0))
///     .build()
///     .unwrap();
/// assert!((course.left.elevation(20.3) - 0.3).abs() < 1e-9);
/// assert!((course.left.elevation(80.0) + 0.2).abs() < 1e-9);
/// assert_eq!(course.right.elevation(80.0), 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct ProfileBuilder {
    gauge: f64,
    length: f64,
    ds: f64,
    base: Base,
    features: Vec<(Feature, Placement)>,
}

impl ProfileBuilder {
    /// `gauge` (m) between the track centre lines, course `length` (m), grid spacing `ds` (m).
    pub fn new(gauge: f64, length: f64, ds: f64) -> Self {
        Self { gauge, length, ds, base: Base::Flat, features: Vec::new() }
    }

    pub fn base(mut self, base: Base) -> Self {
        self.base = base;
        self
    }

    pub fn feature(mut self, feature: Feature, placement: Placement) -> Self {
        self.features.push((feature, placement));
        self
    }

    pub fn placed(self, placed: PlacedFeature) -> Self {
        self.feature(placed.feature, Placement { at: placed.at, tracks: placed.tracks })
    }

    /// Builds the profile. Errors name the parameter; a feature's fields are reported as
    /// `features[i].field` with i its 0-based position in the order added.
    pub fn build(self) -> Result<Profile, TerrainError> {
        require_positive("gauge", self.gauge)?;
        require_positive("length", self.length)?;
        require_positive("ds", self.ds)?;
        crate::profile::check_grid(self.length, self.ds)?;
        let samples = (self.length / self.ds).round() as usize + 1;
        if samples < 2 {
            return Err(TerrainError::invalid("ds", format!("{} m leaves fewer than two samples", self.ds)));
        }
        for (i, (feature, placement)) in self.features.iter().enumerate() {
            let field = |name: &str| format!("features[{i}].{name}");
            feature.validate().map_err(|e| match e {
                TerrainError::Invalid { field: f, reason } => TerrainError::Invalid {
                    field: field(&f),
                    reason: format!("{reason} ({})", feature.kind()),
                },
                other => other,
            })?;
            if !(placement.at.is_finite() && placement.at >= 0.0 && placement.at < self.length) {
                return Err(TerrainError::invalid(
                    field("at"),
                    format!("{} m is outside the course [0, {} m)", placement.at, self.length),
                ));
            }
            if let Some((name, size)) = feature.resolution_need() {
                if size < 4.0 * self.ds {
                    return Err(TerrainError::invalid(
                        field(name),
                        format!(
                            "a {} of this size spans fewer than 4 grid points at ds = {} m; use ds ≤ {} m",
                            feature.kind(),
                            self.ds,
                            size / 4.0
                        ),
                    ));
                }
            }
        }
        let (mut left, mut right) = match &self.base {
            Base::Flat => (vec![0.0; samples], vec![0.0; samples]),
            Base::Random(random) => {
                let p = random.generate(self.gauge, self.length, self.ds)?;
                (p.left.samples().to_vec(), p.right.samples().to_vec())
            }
            Base::Profile(p) => {
                let grid = |t: &TrackProfile| (0..samples).map(|i| t.elevation(i as f64 * self.ds)).collect();
                (grid(&p.left), grid(&p.right))
            }
        };
        for (feature, placement) in &self.features {
            let first = (placement.at / self.ds).ceil() as usize;
            let end = placement.at + feature.extent();
            let last = if end.is_finite() {
                ((end / self.ds).floor() as usize).min(samples - 1)
            } else {
                samples - 1
            };
            for i in first..=last.max(first).min(samples - 1) {
                let dz = feature.elevation(i as f64 * self.ds - placement.at);
                if placement.tracks != OnTracks::Right {
                    left[i] += dz;
                }
                if placement.tracks != OnTracks::Left {
                    right[i] += dz;
                }
            }
        }
        // the features each line holds, in closed form, on top of a base that is linear between
        // samples (a flat or random base is; a resampled profile is by construction)
        let on = |track: OnTracks| {
            self.features
                .iter()
                .filter(|(_, p)| p.tracks == OnTracks::Both || p.tracks == track)
                .map(|(f, p)| (p.at, *f))
                .collect::<Vec<_>>()
        };
        Ok(Profile {
            gauge: self.gauge,
            left: TrackProfile::new(0.0, self.ds, left).with_features(on(OnTracks::Left)),
            right: TrackProfile::new(0.0, self.ds, right).with_features(on(OnTracks::Right)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(features: &[(Feature, Placement)]) -> Profile {
        features
            .iter()
            .fold(ProfileBuilder::new(2.0, 50.0, 0.005), |b, (f, p)| b.feature(*f, *p))
            .build()
            .unwrap()
    }

    #[test]
    fn half_round_is_a_circle_of_its_radius() {
        let p = flat(&[(Feature::HalfRound { radius: 0.4 }, Placement::both(10.0))]);
        // Points on the circle (x - 10.4)² + z² = r².
        for &u in &[0.1, 0.25, 0.4, 0.63] {
            let expected = (0.16f64 - (u - 0.4f64).powi(2)).sqrt();
            assert!((p.left.elevation(10.0 + u) - expected).abs() < 2e-3, "u = {u}");
        }
        assert_eq!(p.left.elevation(9.9), 0.0);
        assert_eq!(p.right.elevation(10.9), 0.0);
    }

    #[test]
    fn ditch_has_its_depth_width_and_wall_slope() {
        let p = flat(&[(Feature::Ditch { width: 3.0, depth: 1.0, wall_slope: 2.0 }, Placement::right(5.0))]);
        assert!((p.right.elevation(6.5) + 1.0).abs() < 1e-12);
        assert!((p.right.elevation(5.25) + 0.5).abs() < 1e-9); // wall: 2 m down per m across
        assert!((p.right.slope(5.2) + 2.0).abs() < 1e-6);
        assert_eq!(p.left.elevation(6.5), 0.0);
        // Area of the trapezoidal cross-section: (3 + 2)/2 · 1 = 2.5 m².
        let mean = p.right.footprint_mean(6.5, 4.0);
        assert!((mean * 4.0 + 2.5).abs() < 1e-6, "{mean}");
    }

    #[test]
    fn trapezoid_step_sine_and_grade_have_their_shapes() {
        let p = flat(&[
            (Feature::Trapezoid { height: 0.2, top_length: 1.0, ramp_length: 0.5 }, Placement::both(2.0)),
            (Feature::Sine { amplitude: 0.05, wavelength: 2.0, count: 3 }, Placement::both(10.0)),
            (Feature::Step { height: 0.15 }, Placement::both(20.0)),
            (Feature::Grade { percent: 10.0 }, Placement::both(30.0)),
        ]);
        let z = |s: f64| p.left.elevation(s);
        assert!((z(2.25) - 0.1).abs() < 1e-12 && (z(3.0) - 0.2).abs() < 1e-12 && z(4.1) == 0.0);
        assert!((z(10.5) - 0.05).abs() < 1e-9 && (z(11.5) + 0.05).abs() < 1e-9 && z(16.5) == 0.0);
        assert!((z(25.0) - 0.15).abs() < 1e-12);
        assert!((z(40.0) - (0.15 + 1.0)).abs() < 1e-9);
        assert!((p.left.slope(35.0) - 0.1).abs() < 1e-9);
    }

    #[test]
    fn errors_name_the_feature_field() {
        let err = ProfileBuilder::new(2.0, 50.0, 0.01)
            .feature(Feature::Step { height: 0.1 }, Placement::both(1.0))
            .feature(Feature::Ditch { width: 1.0, depth: 1.0, wall_slope: 1.0 }, Placement::both(5.0))
            .build()
            .unwrap_err();
        assert!(err.to_string().starts_with("features[1].wall_slope:"), "{err}");
        let err = ProfileBuilder::new(2.0, 50.0, 0.01)
            .feature(Feature::HalfRound { radius: 0.3 }, Placement::both(60.0))
            .build()
            .unwrap_err();
        assert!(err.to_string().starts_with("features[0].at:"), "{err}");
        let err = ProfileBuilder::new(2.0, 50.0, 0.1)
            .feature(Feature::HalfRound { radius: 0.1 }, Placement::both(6.0))
            .build()
            .unwrap_err();
        assert!(err.to_string().starts_with("features[0].radius:"), "{err}");
    }
}
