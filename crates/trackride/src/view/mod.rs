//! `view.html`: a self-contained 3D replay of a run (hull, running gear, track, terrain, events and,
//! when the run was cued, the motion platform), built on a vendored three.js.
//!
//! The page is one file that opens from disk: three.js, the replay script and the data are inlined.
//! The data are the run's rows decimated to at most [`MAX_FRAME_RATE`] frames per second, as
//! base64 little-endian `Float32Array`s, plus the geometry the scene is drawn from ([`Meta`]).
//!
//! `trackride run` builds it from memory ([`Frames`] fed row by row, [`Meta::of_run`]) and also
//! writes the geometry to `view-meta.json`, so `trackride view RUN_DIR` ([`write_from_dir`]) can
//! rebuild the page later from the folder's files alone.

use std::borrow::Cow;
use std::path::Path;

use anyhow::{Context, Result};
use motion::presets::Platform;
use motion::Hexapod;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use vehicle::VehicleParams;

use crate::error::usage;
use crate::output::Drawn;
use crate::table::Table;

/// The three.js build embedded in every page (version and source in assets/three/README.md).
const THREE_MODULE: &str = include_str!("../../assets/three/three.module.min.js");
/// The page: markup, style and the replay script, with placeholders for the data.
const TEMPLATE: &str = include_str!("../../assets/view/view.html");

/// Hz, highest frame rate kept: a screen shows no more, and it bounds the page size.
pub const MAX_FRAME_RATE: f64 = 60.0;
/// Most terrain samples kept per track line; longer courses are thinned by a whole factor.
const MAX_TERRAIN_SAMPLES: usize = 20_000;
/// m, terrain shown beyond the section the hull drove over, ahead and behind.
const TERRAIN_MARGIN: f64 = 15.0;
/// Gun length drawn, per metre of hull length, when the preset has a gun (presets give the
/// trunnion, not the barrel; a tank gun is about three quarters of its hull's length).
const GUN_LENGTH_PER_HULL_LENGTH: f64 = 0.75;
/// m, height of the trunnions above the turret ring (a drawing estimate; presets give no turret).
const TRUNNION_ABOVE_RING: f64 = 0.4;
/// File names in a run folder.
pub const VIEW_HTML: &str = "view.html";
pub const VIEW_META: &str = "view-meta.json";

/// A wheel fixed to the hull (idler or sprocket), hull frame, m.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct HullWheel {
    pub x: f64,
    pub z: f64,
    pub radius: f64,
}

/// One road-wheel station of the left track, hull frame (m, rad); the right track mirrors it.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Station {
    pub pivot_x: f64,
    pub pivot_z: f64,
    pub arm_length: f64,
    /// rad, arm angle below the hull's x axis at zero travel; travel τ turns it to this − τ/arm.
    pub static_arm_angle: f64,
    pub wheel_radius: f64,
}

/// Turret and gun, hull frame (m).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Gun {
    pub turret_axis: [f64; 3],
    pub trunnion_offset: [f64; 3],
    pub length: f64,
}

/// The hull's outline as a box, hull frame (m).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct HullBox {
    /// x, y of the box centre.
    pub centre: [f64; 2],
    pub length: f64,
    pub width: f64,
    pub z_bottom: f64,
    pub z_top: f64,
    /// z where the turret sits on the hull, when there is a gun.
    pub z_turret_ring: Option<f64>,
}

/// Everything drawn of the vehicle, in the hull frame of `vehicle::VehicleParams`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Geometry {
    pub name: String,
    pub hull: HullBox,
    /// Centre of mass: the timeseries' hull_x/y/z is this point.
    pub com: [f64; 3],
    pub seat: [f64; 3],
    pub gauge: f64,
    pub right_side_x_offset: f64,
    pub stations: Vec<Station>,
    /// The left track's front and rear hull wheels.
    pub front_wheel: HullWheel,
    pub rear_wheel: HullWheel,
    /// The right track's: a track resting at a lower force than the left has its idler further
    /// along its tensioner's axis (`vehicle::VehicleParams::hull_wheels`).
    pub right_front_wheel: HullWheel,
    pub right_rear_wheel: HullWheel,
    pub gun: Option<Gun>,
}

impl Geometry {
    pub fn of(params: &VehicleParams) -> Self {
        // The presets give mass properties, not an outline: the uniform box of the hull's mass
        // and inertia has the hull's length, width and height (for `mbt` exactly its drawing's).
        let [l, w, h] = equivalent_box(params.hull.mass, &params.hull.inertia);
        let com = params.hull.com;
        // the arm pivots are carried by the hull floor
        let z_bottom = params.stations.iter().map(|s| s.pivot_z).fold(f64::INFINITY, f64::min);
        let z_top = com[2] + 0.5 * h;
        let gun = params.gun.map(|g| Gun {
            turret_axis: g.turret_axis,
            trunnion_offset: g.trunnion_offset,
            length: GUN_LENGTH_PER_HULL_LENGTH * l,
        });
        let z_turret_ring = gun.map(|g| (g.turret_axis[2] - TRUNNION_ABOVE_RING).max(z_bottom));
        let wheel = |w: &vehicle::HullWheelParams| HullWheel { x: w.x, z: w.z, radius: w.radius };
        let [front_wheel, rear_wheel] = params.hull_wheels(true).map(|w| wheel(&w));
        let [right_front_wheel, right_rear_wheel] = params.hull_wheels(false).map(|w| wheel(&w));
        Self {
            name: params.name.clone(),
            hull: HullBox {
                centre: [com[0], com[1]],
                length: l,
                width: w,
                z_bottom,
                z_top: z_top.max(z_bottom + 0.1 * h),
                z_turret_ring,
            },
            com,
            seat: params.driver_seat,
            gauge: params.track.gauge,
            right_side_x_offset: params.right_side_x_offset,
            stations: params
                .stations
                .iter()
                .map(|s| Station {
                    pivot_x: s.pivot_x,
                    pivot_z: s.pivot_z,
                    arm_length: s.arm_length,
                    static_arm_angle: s.static_arm_angle,
                    wheel_radius: s.wheel_radius,
                })
                .collect(),
            front_wheel,
            rear_wheel,
            right_front_wheel,
            right_rear_wheel,
            gun,
        }
    }
}

/// m, length, width and height of the uniform box with mass `mass` and the principal moments of
/// `inertia` (I_xx = m·(w² + h²)/12 and its two companions, solved for the sides).
pub fn equivalent_box(mass: f64, inertia: &[[f64; 3]; 3]) -> [f64; 3] {
    let k = 12.0 / mass;
    let (a, b, c) = (k * inertia[0][0], k * inertia[1][1], k * inertia[2][2]); // w²+h², l²+h², l²+w²
    let half_sum = 0.5 * (a + b + c);
    [(half_sum - a).max(0.0).sqrt(), (half_sum - b).max(0.0).sqrt(), (half_sum - c).max(0.0).sqrt()]
}

/// Samples a driven span is counted in at most, before it is thinned to [`MAX_TERRAIN_SAMPLES`].
const MAX_SPAN_SAMPLES: f64 = 1e15;

/// The terrain under both track lines over the driven section: elevations (m) at path distance
/// `s0 + i·ds`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TerrainStrip {
    pub s0: f64,
    pub ds: f64,
    pub left: Vec<f64>,
    pub right: Vec<f64>,
}

impl TerrainStrip {
    /// The course between path distances `from` and `to` (m), widened by [`TERRAIN_MARGIN`];
    /// beyond the course's ends its end elevations, as the vehicle feels there.
    pub fn of(profile: &terrain::Profile, from: f64, to: f64) -> Self {
        let (left, right) = (&profile.left, &profile.right);
        let start = from - TERRAIN_MARGIN;
        let end = (to + TERRAIN_MARGIN).max(start);
        let spacing = left.spacing();
        // a hull thrown off (a feather-weight vehicle) drives a span no strip could hold: the
        // counts are capped before they become integers
        let count = |span: f64, step: f64| (span / step).floor().min(MAX_SPAN_SAMPLES) as usize + 1;
        let wanted = count(end - start, spacing);
        let thin = wanted.div_ceil(MAX_TERRAIN_SAMPLES).max(1);
        let ds = spacing * thin as f64;
        let n = count(end - start, ds).min(MAX_TERRAIN_SAMPLES + 1);
        // rounded to 0.1 mm: finer than the track sees, and view-meta.json stays small
        let round = |z: f64| (z * 1e4).round() / 1e4;
        let line = |track: &terrain::TrackProfile| {
            (0..n).map(|i| round(track.elevation(start + i as f64 * ds))).collect()
        };
        Self { s0: start, ds, left: line(left), right: line(right) }
    }
}

/// A scenario obstacle or event, as marked in the scene.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Marker {
    pub kind: String,
    /// m of path distance for obstacles; s for events.
    pub at: f64,
    /// `both` | `left` | `right` for obstacles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<String>,
    /// rad, for shots: turret azimuth and gun elevation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turret_azimuth: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gun_elevation: Option<f64>,
}

/// What a page needs besides the rows: written as view-meta.json by `trackride run`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Meta {
    pub title: String,
    /// Hz, rate of the rows in timeseries.csv (the scenario's, exactly: not re-estimated from t).
    pub output_rate: f64,
    pub geometry: Geometry,
    pub terrain: TerrainStrip,
    pub obstacles: Vec<Marker>,
    pub events: Vec<Marker>,
}

impl Meta {
    /// The metadata of a run over `profile` with `params`, whose hull covered path distances
    /// `s_range` (m).
    pub fn of_run(
        loaded: &scenario::Loaded,
        params: &VehicleParams,
        profile: &terrain::Profile,
        s_range: (f64, f64),
    ) -> Self {
        let geometry = Geometry::of(params);
        let front = [geometry.front_wheel, geometry.right_front_wheel];
        let rear = [geometry.rear_wheel, geometry.right_rear_wheel];
        let reach_ahead =
            front.iter().map(|w| w.x + w.radius).fold(f64::NEG_INFINITY, f64::max) - geometry.com[0];
        let reach_behind =
            geometry.com[0] - rear.iter().map(|w| w.x - w.radius).fold(f64::INFINITY, f64::min);
        let terrain = TerrainStrip::of(
            profile,
            s_range.0 - reach_behind.max(0.5 * geometry.hull.length),
            s_range.1 + reach_ahead.max(0.5 * geometry.hull.length),
        );
        let sc = &loaded.scenario;
        let obstacles = sc
            .terrain
            .obstacles
            .iter()
            .map(|o| Marker {
                kind: o.kind.clone(),
                at: o.at,
                track: Some(o.track.clone().unwrap_or_else(|| "both".into())),
                turret_azimuth: None,
                gun_elevation: None,
            })
            .collect();
        let events = sc
            .events
            .iter()
            .map(|e| Marker {
                kind: e.kind.clone(),
                at: e.at,
                track: None,
                turret_azimuth: (e.kind == "fire").then(|| e.turret_azimuth_deg.unwrap_or(0.0).to_radians()),
                gun_elevation: (e.kind == "fire").then(|| e.gun_elevation_deg.unwrap_or(0.0).to_radians()),
            })
            .collect();
        Self {
            title: loaded.name.clone(),
            output_rate: sc.timing().output_rate,
            geometry,
            terrain,
            obstacles,
            events,
        }
    }
}

/// The run's rows thinned to at most [`MAX_FRAME_RATE`]: every `stride`-th row, plus the
/// envelope of `driver_az` over each frame so the plot keeps the peaks the thinning skips.
#[derive(Debug, Clone, Default)]
pub struct Frames {
    stride: usize,
    /// (name in the page, column index in a row)
    picked: Vec<(String, usize)>,
    az: usize,
    values: Vec<Vec<f32>>,
    az_min: Vec<f32>,
    az_max: Vec<f32>,
    rows_seen: usize,
    wheels: Vec<String>,
}

/// Row columns every page needs.
const FRAME_COLUMNS: [&str; 9] =
    ["t", "s", "hull_x", "hull_y", "hull_z", "roll", "pitch", "yaw", "driver_az"];

/// How many rows one frame stands for at `output_rate` (Hz).
pub fn frame_stride(output_rate: f64) -> usize {
    (output_rate / MAX_FRAME_RATE).ceil().max(1.0) as usize
}

impl scenario::SampleSink for Frames {
    fn push_row(&mut self, row: &[f64]) -> std::result::Result<(), String> {
        Frames::push_row(self, row);
        Ok(())
    }
}

impl Frames {
    /// For rows with `columns` (timeseries.csv's header) at `output_rate` (Hz). The error names
    /// the missing column.
    pub fn new(columns: &[String], output_rate: f64) -> Result<Self> {
        let find = |name: &str| {
            columns.iter().position(|c| c == name).ok_or_else(|| {
                usage(format!(
                    "timeseries.csv: no column '{name}' (the view needs hull pose and wheel travel)"
                ))
            })
        };
        let mut picked = Vec::new();
        for name in FRAME_COLUMNS {
            picked.push((name.to_string(), find(name)?));
        }
        let wheels: Vec<String> = columns
            .iter()
            .filter_map(|c| c.strip_prefix('w').and_then(|c| c.strip_suffix("_travel")))
            .map(str::to_string)
            .collect();
        for w in &wheels {
            for suffix in ["travel", "contact"] {
                let name = format!("w{w}_{suffix}");
                picked.push((name.clone(), find(&name)?));
            }
        }
        let stride = frame_stride(output_rate);
        Ok(Self {
            stride,
            az: find("driver_az")?,
            values: vec![Vec::new(); picked.len()],
            picked,
            az_min: Vec::new(),
            az_max: Vec::new(),
            rows_seen: 0,
            wheels,
        })
    }

    pub fn push_row(&mut self, row: &[f64]) {
        let az = row[self.az] as f32;
        if self.rows_seen % self.stride == 0 {
            for ((_, j), out) in self.picked.iter().zip(&mut self.values) {
                out.push(row[*j] as f32);
            }
            self.az_min.push(az);
            self.az_max.push(az);
        } else if let (Some(lo), Some(hi)) = (self.az_min.last_mut(), self.az_max.last_mut()) {
            *lo = lo.min(az);
            *hi = hi.max(az);
        }
        self.rows_seen += 1;
    }

    pub fn len(&self) -> usize {
        self.az_min.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Rows per frame.
    pub fn stride(&self) -> usize {
        self.stride
    }

    /// Smallest and largest path distance of the frames (m).
    pub fn s_range(&self) -> (f64, f64) {
        let s = &self.values[1];
        let lo = s.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = s.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        (lo as f64, hi as f64)
    }

    /// The frames' JSON: `{"channels":{name: base64, ...},"count":..,"wheels":[..]}`, keys in
    /// order as serde_json writes a map, each channel's base64 written straight in (its alphabet
    /// needs no escaping) rather than scanned again as a JSON string.
    fn json_text(&self) -> Result<String> {
        let mut channels: Vec<(&str, &[f32])> = self
            .picked
            .iter()
            .zip(&self.values)
            .map(|((name, _), values)| (name.as_str(), &values[..]))
            .collect();
        channels.push(("driver_az_min", &self.az_min));
        channels.push(("driver_az_max", &self.az_max));
        channels.sort_by(|a, b| a.0.cmp(b.0));
        let base64_length: usize = channels.iter().map(|(_, values)| 4 * values.len()).sum::<usize>() * 4 / 3;
        let mut out = String::with_capacity(base64_length + 64 * channels.len());
        out.push_str("{\"channels\":{");
        for (k, (name, values)) in channels.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            out.push_str(&serde_json::to_string(name)?);
            out.push_str(":\"");
            push_base64_f32(&mut out, values);
            out.push('"');
        }
        out.push_str("},\"count\":");
        out.push_str(&self.len().to_string());
        out.push_str(",\"wheels\":");
        out.push_str(&serde_json::to_string(&self.wheels)?);
        out.push('}');
        Ok(out)
    }
}

/// The platform's motion, thinned with the same stride as the [`Frames`] of the run it cues.
#[derive(Debug, Clone)]
pub struct PlatformFrames {
    name: String,
    base_joints: [[f64; 3]; 6],
    platform_joints: [[f64; 3]; 6],
    neutral_height: f64,
    leg_min: f64,
    leg_max: f64,
    stride: usize,
    rows_seen: usize,
    /// surge, sway, heave, roll, pitch, yaw, l1..l6
    values: [Vec<f32>; 12],
}

impl PlatformFrames {
    pub fn new(preset: &Platform, stride: usize) -> Self {
        Self::of_hexapod(&preset.name, &preset.hexapod, stride)
    }

    /// The frames of platform `name` with the kinematics `h`.
    pub fn of_hexapod(name: &str, h: &Hexapod, stride: usize) -> Self {
        Self {
            name: name.to_string(),
            base_joints: *h.base_joints(),
            platform_joints: *h.platform_joints(),
            neutral_height: h.params().neutral_height,
            leg_min: h.params().leg_min,
            leg_max: h.params().leg_max,
            stride,
            rows_seen: 0,
            values: Default::default(),
        }
    }

    /// One cueing sample: the pose (m, rad, from neutral) and the six leg lengths (m).
    pub fn push(&mut self, pose: &[f64; 6], legs: &[f64; 6]) {
        if self.rows_seen % self.stride == 0 {
            for (out, v) in self.values.iter_mut().zip(pose.iter().chain(legs)) {
                out.push(*v as f32);
            }
        }
        self.rows_seen += 1;
    }

    fn to_json(&self) -> Value {
        const NAMES: [&str; 12] =
            ["surge", "sway", "heave", "roll", "pitch", "yaw", "l1", "l2", "l3", "l4", "l5", "l6"];
        let channels: serde_json::Map<String, Value> =
            NAMES.iter().zip(&self.values).map(|(n, v)| (n.to_string(), json!(base64_f32(v)))).collect();
        json!({
            "name": self.name,
            "base_joints": self.base_joints,
            "platform_joints": self.platform_joints,
            "neutral_height": self.neutral_height,
            "leg_min": self.leg_min,
            "leg_max": self.leg_max,
            "count": self.values[0].len(),
            "channels": channels,
        })
    }
}

/// Standard base64 (RFC 4648, padded) of the little-endian bytes of `values`.
pub fn base64_f32(values: &[f32]) -> String {
    let mut out = String::new();
    push_base64_f32(&mut out, values);
    out
}

/// [`base64_f32`] appended to `text`.
fn push_base64_f32(text: &mut String, values: &[f32]) {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut out = Vec::with_capacity(bytes.len().div_ceil(3) * 4);
    let sextet = |n: u32, k: u32| ALPHABET[((n >> (18 - 6 * k)) & 63) as usize];
    let whole = bytes.chunks_exact(3);
    let rest = whole.remainder();
    for chunk in whole {
        let n = (u32::from(chunk[0]) << 16) | (u32::from(chunk[1]) << 8) | u32::from(chunk[2]);
        out.extend_from_slice(&[sextet(n, 0), sextet(n, 1), sextet(n, 2), sextet(n, 3)]);
    }
    if !rest.is_empty() {
        let n = (u32::from(rest[0]) << 16) | (u32::from(*rest.get(1).unwrap_or(&0)) << 8);
        let kept = rest.len() + 1;
        out.extend((0..4).map(|k| if k < kept { sextet(n, k as u32) } else { b'=' }));
    }
    // every byte is from the alphabet or '='
    text.push_str(std::str::from_utf8(&out).expect("base64 is ASCII"));
}

/// The page for the metadata and `frames` (and the platform, when the run was cued). `meta_text`
/// is view-meta.json's text, `title` the title it holds.
pub fn html(
    meta_text: &str,
    title: &str,
    frames: &Frames,
    platform: Option<&PlatformFrames>,
) -> Result<String> {
    Ok(html_parts(meta_text, title, frames, platform)?.concat())
}

/// [`html`] as the parts it is made of, end to end: the template's text and three.js as they are
/// in the program, the rest made here, so that the page (1.5 MB for the default run) is written
/// from them without being copied into one string first.
pub fn html_parts(
    meta_text: &str,
    title: &str,
    frames: &Frames,
    platform: Option<&PlatformFrames>,
) -> Result<Vec<Cow<'static, str>>> {
    // the object {"frames", "meta", "platform"}. "</" cannot occur in the JSON of numbers, the
    // columns' names and base64 (the frames), but the metadata's title or a platform file's name
    // could hold one; escaped, it cannot close the script element that carries the data
    let title = escape_html(title);
    let platform = serde_json::to_string(&platform.map(PlatformFrames::to_json))?.replace("</", "<\\/");
    let data: Vec<Cow<'static, str>> = vec![
        "{\"frames\":".into(),
        frames.json_text()?.into(),
        ",\"meta\":".into(),
        compact_json(meta_text).replace("</", "<\\/").into(),
        ",\"platform\":".into(),
        platform.into(),
        "}".into(),
    ];
    Ok(fill_parts(
        TEMPLATE,
        vec![
            ("TITLE", vec![title.into()]),
            ("THREE_VERSION", vec![THREE_VERSION.into()]),
            ("VIEW_DATA", data),
            ("THREE_MODULE", vec![THREE_MODULE.into()]),
        ],
    ))
}

/// `json` (valid JSON text) without the whitespace between its tokens: what `serde_json::to_string`
/// writes of the value `serde_json::to_string_pretty` wrote as `json`, without serializing it again.
fn compact_json(json: &str) -> String {
    let mut out = Vec::with_capacity(json.len());
    let (mut in_string, mut escaped) = (false, false);
    for &b in json.as_bytes() {
        if in_string {
            (in_string, escaped) = (escaped || b != b'"', !escaped && b == b'\\');
        } else if matches!(b, b' ' | b'\n' | b'\r' | b'\t') {
            continue;
        } else {
            in_string = b == b'"';
        }
        out.push(b);
    }
    // only ASCII whitespace outside strings was left out: still UTF-8
    String::from_utf8(out).expect("JSON text less its whitespace is UTF-8")
}

/// `template` with every `{{KEY}}` of `values` replaced; the inserted text is not searched again.
#[cfg(test)]
fn fill(template: &'static str, values: &[(&str, &str)]) -> String {
    let values = values.iter().map(|(k, v)| (*k, vec![Cow::Owned(v.to_string())])).collect();
    fill_parts(template, values).concat()
}

/// [`fill`] as parts: the template's own text between the keys, and each key's parts where it
/// stands (a key standing twice has its parts twice).
fn fill_parts(template: &'static str, values: Vec<(&str, Vec<Cow<'static, str>>)>) -> Vec<Cow<'static, str>> {
    let mut out = Vec::new();
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        let key_and_rest = &rest[open + 2..];
        let found = key_and_rest.find("}}").and_then(|close| {
            values.iter().find(|(k, _)| *k == &key_and_rest[..close]).map(|(_, v)| (close, v))
        });
        match found {
            Some((close, value)) => {
                out.push(Cow::Borrowed(&rest[..open]));
                out.extend(value.iter().cloned());
                rest = &key_and_rest[close + 2..];
            }
            None => {
                out.push(Cow::Borrowed(&rest[..open + 2]));
                rest = key_and_rest;
            }
        }
    }
    out.push(Cow::Borrowed(rest));
    out
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// three.js release embedded (the `REVISION` of the vendored file).
pub const THREE_VERSION: &str = "0.170.0";

/// Writes `dir/view.html` (through a temporary file, renamed into place).
pub fn write_html(
    dir: &Path,
    meta_text: &str,
    title: &str,
    frames: &Frames,
    platform: Option<&PlatformFrames>,
) -> Result<()> {
    let page = html(meta_text, title, frames, platform)?;
    crate::output::write_atomic(&dir.join(VIEW_HTML), page.as_bytes()).context("writing view.html")
}

/// Rebuilds `dir/view.html` from the folder's view-meta.json, timeseries.csv and, when present,
/// platform.csv with cueing.json (the preset named there). Missing or unusable inputs are usage
/// errors naming the file; nothing is written then.
pub fn write_from_dir(dir: &Path) -> Result<()> {
    if !dir.is_dir() {
        return Err(usage(format!("RUN_DIR: '{}' is not a folder", dir.display())));
    }
    let ts_path = dir.join("timeseries.csv");
    if !ts_path.is_file() {
        return Err(usage(format!(
            "RUN_DIR: '{}' has no timeseries.csv (write one with `trackride run`)",
            dir.display()
        )));
    }
    let meta_path = dir.join(VIEW_META);
    let meta_text = std::fs::read_to_string(&meta_path).map_err(|e| {
        usage(format!(
            "RUN_DIR: cannot read '{}' ({e}); rerun `trackride run` to write it",
            meta_path.display()
        ))
    })?;
    let not_meta =
        |e: serde_json::Error| usage(format!("{}: not the view metadata of a run: {e}", meta_path.display()));
    let meta: Meta = serde_json::from_str(&meta_text).map_err(not_meta)?;
    crate::output::check_output_path(&dir.join(VIEW_HTML), "RUN_DIR")?;

    let table = Table::read(&ts_path)?;
    let name = ts_path.display().to_string();
    // checks the rows are evenly spaced; the frames use the run's exact rate, as `run` did
    table.sample_rate(&name, "t")?;
    let mut frames = Frames::new(&table.headers, meta.output_rate)?;
    let mut row = vec![0.0; table.headers.len()];
    for i in 0..table.rows() {
        for (v, column) in row.iter_mut().zip(&table.columns) {
            *v = column[i];
        }
        frames.push_row(&row);
    }
    let platform = platform_from_dir(dir, frames.stride())?;
    write_html(dir, &meta_text, &meta.title, &frames, platform.as_ref())
}

/// The platform frames of `dir/platform.csv`, with the preset that cueing.json names.
#[allow(clippy::needless_range_loop)] // i walks the rows of twelve parallel columns
fn platform_from_dir(dir: &Path, stride: usize) -> Result<Option<PlatformFrames>> {
    let csv_path = dir.join("platform.csv");
    if !csv_path.is_file() {
        return Ok(None);
    }
    let cueing_path = dir.join("cueing.json");
    let cueing: Value = std::fs::read_to_string(&cueing_path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .ok_or_else(|| {
            usage(format!(
                "{}: missing or not JSON (platform.csv needs it: it names the platform)",
                cueing_path.display()
            ))
        })?;
    let platform_name = cueing["platform"].as_str().unwrap_or_default();
    // The joints the run was cued on; a cueing.json without them names a preset.
    let hexapod = match cueing.get("geometry") {
        Some(geometry) => serde_json::from_value(geometry.clone())
            .ok()
            .and_then(|g| Hexapod::from_joints(g).ok())
            .ok_or_else(|| {
                usage(format!("{}: geometry: not a valid platform geometry", cueing_path.display()))
            })?,
        None => {
            crate::commands::platform::platform_preset(platform_name)
                .with_context(|| format!("{}: platform", cueing_path.display()))?
                .hexapod
        }
    };
    let table = Table::read(&csv_path)?;
    let name = csv_path.display().to_string();
    let names = ["surge", "sway", "heave", "roll", "pitch", "yaw", "l1", "l2", "l3", "l4", "l5", "l6"];
    let columns: Vec<&[f64]> = names.iter().map(|c| table.column(&name, c)).collect::<Result<_>>()?;
    let mut frames = PlatformFrames::of_hexapod(platform_name, &hexapod, stride);
    for i in 0..table.rows() {
        let v: [f64; 12] = std::array::from_fn(|k| columns[k][i]);
        frames.push(&v[..6].try_into().expect("six"), &v[6..].try_into().expect("six"));
    }
    Ok(Some(frames))
}

/// Writes view-meta.json and view.html of a finished run into `dir`, from the run's thinned rows
/// and, when it was cued, the cueing's poses and legs. `built` is the vehicle and course the run
/// drove, when the session has them; otherwise they are built again from the scenario.
pub fn write_run_view(
    dir: &Path,
    loaded: &scenario::Loaded,
    built: Option<(&vehicle::VehicleParams, &terrain::Profile)>,
    frames: &Frames,
    cued: Option<&crate::commands::cue::CueSummary>,
) -> Result<()> {
    draw_run_view(dir, loaded, built, frames, cued)?.write()
}

/// [`write_run_view`]'s files, drawn but not yet written.
pub fn draw_run_view(
    dir: &Path,
    loaded: &scenario::Loaded,
    built: Option<(&vehicle::VehicleParams, &terrain::Profile)>,
    frames: &Frames,
    cued: Option<&crate::commands::cue::CueSummary>,
) -> Result<Drawn> {
    use scenario::{course, model};
    let rebuilt;
    let (params, profile) = match built {
        Some(built) => built,
        None => {
            let params = model::vehicle_params(loaded)?;
            // the same course the run drove: built from the same keys and seed
            let profile = course::build(loaded, params.track.gauge)?;
            rebuilt = (params, profile);
            (&rebuilt.0, &rebuilt.1)
        }
    };
    let meta = Meta::of_run(loaded, params, profile, frames.s_range());
    let mut drawn = Drawn::default();
    let mut meta_text = serde_json::to_string_pretty(&meta)?;
    meta_text.push('\n');
    let platform = match cued {
        Some(c) => {
            let mut p = PlatformFrames::of_hexapod(&c.platform, &c.hexapod, frames.stride());
            for (pose, legs) in c.poses.iter().zip(&c.legs) {
                p.push(&pose.to_array(), legs);
            }
            Some(p)
        }
        None => None,
    };
    let page = html_parts(&meta_text, &meta.title, frames, platform.as_ref())?;
    drawn.add(dir.join(VIEW_META), meta_text);
    drawn.add_parts(dir.join(VIEW_HTML), page);
    Ok(drawn)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Strings with spaces, escaped quotes and backslashes, newlines and non-ASCII keep every byte;
    /// the whitespace between tokens goes, as serde_json's compact writer leaves it out.
    #[test]
    fn compacting_pretty_json_gives_the_compact_json() {
        let value = json!({
            "title": "a \"quoted\" run \\ with\tspaces\nand lines </script>",
            "empty": {}, "none": [], "nested": [[1.5, -2e-7, {"k": " v "}], "\\", "\\\""],
            "ümlaut key": "ß ∆", "numbers": [0.1, 1e300, -0.0, 12345678901234567890u64],
            "flag": true, "nothing": null,
        });
        let pretty = serde_json::to_string_pretty(&value).unwrap() + "\n";
        assert_eq!(compact_json(&pretty), serde_json::to_string(&value).unwrap());
    }

    #[test]
    fn equivalent_box_recovers_the_sides_of_a_box() {
        let (m, l, w, h) = (1000.0, 6.9, 3.6, 2.2);
        let i = |a: f64, b: f64| m * (a * a + b * b) / 12.0;
        let inertia = [[i(w, h), 0.0, 0.0], [0.0, i(l, h), 0.0], [0.0, 0.0, i(l, w)]];
        let [l2, w2, h2] = equivalent_box(m, &inertia);
        assert!((l2 - l).abs() < 1e-12 && (w2 - w).abs() < 1e-12 && (h2 - h).abs() < 1e-12);
    }

    /// Each track's hull wheels are drawn where it has them: the `m113`'s right track rests at
    /// 136 kN against the left's 183 kN, so its idler stands the spring's give between the two
    /// (47 kN over Chrono's 1e6 N/m, 0.047 m) further back along the tensioner's axis (hull −x);
    /// the sprockets stand together.
    #[test]
    fn each_track_is_drawn_over_its_own_hull_wheels() {
        let params = vehicle::presets::m113();
        let g = Geometry::of(&params);
        let give = (183e3 - 136e3) / 1e6;
        assert_eq!(g.rear_wheel.x, params.rear_wheel.x);
        assert!(
            (g.right_rear_wheel.x - (params.rear_wheel.x - give)).abs() < 1e-12,
            "{}",
            g.right_rear_wheel.x
        );
        assert_eq!((g.right_rear_wheel.z, g.right_rear_wheel.radius), (g.rear_wheel.z, g.rear_wheel.radius));
        assert_eq!(g.right_front_wheel, g.front_wheel);
    }

    /// A hull thrown off to s = 1e300 (a vehicle of 1e-300 kg drove there) once overflowed the
    /// sample count; the strip stays bounded and starts where the drive did.
    #[test]
    fn a_strip_over_an_absurd_span_stays_bounded() {
        let profile = terrain::Profile::flat(2.9, 100.0);
        for to in [1e300, f64::MAX] {
            let strip = TerrainStrip::of(&profile, 0.0, to);
            assert!(strip.left.len() <= MAX_TERRAIN_SAMPLES + 1, "{}", strip.left.len());
            assert_eq!(strip.s0, -TERRAIN_MARGIN);
        }
        let normal = TerrainStrip::of(&profile, 0.0, 50.0);
        let expected = ((50.0 + 2.0 * TERRAIN_MARGIN) / profile.left.spacing()).floor() as usize + 1;
        assert_eq!(normal.left.len(), expected);
    }

    #[test]
    fn base64_matches_the_rfc_examples_and_float_bytes() {
        // 1.0f32 is 00 00 80 3f little-endian
        assert_eq!(base64_f32(&[1.0]), "AACAPw==");
        assert_eq!(base64_f32(&[]), "");
        assert_eq!(base64_f32(&[1.0, -2.0, 0.5]), "AACAPwAAAMAAAAA/");
        // Python's base64.b64encode(struct.pack('<ff', 1.0, -2.0)) and of five values
        assert_eq!(base64_f32(&[1.0, -2.0]), "AACAPwAAAMA=");
        assert_eq!(base64_f32(&[1.0, -2.0, 0.5, 3.25, -1e-3]), "AACAPwAAAMAAAAA/AABQQG8Sg7o=");
    }

    #[test]
    fn frames_keep_every_strideth_row_and_the_envelope_between() {
        let columns: Vec<String> = FRAME_COLUMNS
            .iter()
            .map(|c| c.to_string())
            .chain(["wL1_travel", "wL1_force", "wL1_contact"].map(String::from))
            .collect();
        let mut frames = Frames::new(&columns, 500.0).unwrap();
        assert_eq!(frames.stride(), 9, "500 Hz thinned to at most 60 frames/s");
        for i in 0..20 {
            let mut row = vec![0.0; columns.len()];
            row[0] = i as f64 / 500.0;
            row[8] = if i == 4 {
                30.0
            } else if i == 13 {
                -5.0
            } else {
                9.81
            };
            frames.push_row(&row);
        }
        assert_eq!(frames.len(), 3, "rows 0, 9, 18");
        let t = |row: f64| (row / 500.0) as f32;
        assert_eq!(frames.values[0], vec![t(0.0), t(9.0), t(18.0)]);
        assert_eq!(frames.az_max, vec![30.0, 9.81, 9.81]);
        assert_eq!(frames.az_min, vec![9.81, -5.0, 9.81]);
        assert_eq!(frames.wheels, vec!["L1"]);

        // the page's JSON of the frames is what serde_json writes of them as a map
        let mut channels = serde_json::Map::new();
        for ((name, _), values) in frames.picked.iter().zip(&frames.values) {
            channels.insert(name.clone(), json!(base64_f32(values)));
        }
        channels.insert("driver_az_min".into(), json!(base64_f32(&frames.az_min)));
        channels.insert("driver_az_max".into(), json!(base64_f32(&frames.az_max)));
        let as_map = json!({"count": frames.len(), "wheels": frames.wheels, "channels": channels});
        assert_eq!(frames.json_text().unwrap(), serde_json::to_string(&as_map).unwrap());
    }

    #[test]
    fn fill_replaces_known_keys_once_and_leaves_the_rest() {
        let out = fill("a {{X}} b {{Y}} {{UNKNOWN}} {{X}}", &[("X", "{{Y}}"), ("Y", "2")]);
        assert_eq!(out, "a {{Y}} b 2 {{UNKNOWN}} {{Y}}");
    }

    #[test]
    fn the_template_holds_every_placeholder() {
        for key in ["{{TITLE}}", "{{THREE_VERSION}}", "{{VIEW_DATA}}", "{{THREE_MODULE}}"] {
            assert!(TEMPLATE.contains(key), "{key}");
        }
        assert!(THREE_MODULE.contains(&format!("const t=\"{}\"", THREE_VERSION.split('.').nth(1).unwrap())));
        assert!(!THREE_MODULE.contains("</script"), "the module is inlined in a script element");
    }

    #[test]
    fn frames_name_a_missing_column() {
        let err = Frames::new(&["t".to_string()], 100.0).unwrap_err().to_string();
        assert!(err.contains("no column 's'"), "{err}");
    }
}
