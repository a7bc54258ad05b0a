//! Track-shoe pitch excitation: what a track of rigid shoes joined by pins adds to a smooth belt.
//!
//! **Road wheels over the shoe joints.** The road wheels roll on the shoes' wheel paths, which stop
//! short of each joint: between two shoes the path has a gap of length g (`track.shoe_joint_gap`).
//! A rigid wheel of radius r over the gap drops into it, resting on the gap's edges, by at most
//!
//! ```text
//! D = r − √(r² − g²/4)        (≈ g²/8r)
//! ```
//!
//! with its centre straight above the joint. The wheel's tyre and the shoe's pad round off the
//! rigid geometry's kinks (where the rim leaves the path and where it rests on both edges), so the
//! centre's path over the gap is taken as the smooth bump of the same depth and width,
//! d(u) = D·(1 − x²)², x = 2u/g (|x| ≤ 1), u the distance from the joint: no slope at its edges and
//! at its bottom, where a wheel can come to rest. The shoes on the ground lie still, so the joints
//! sit at fixed path distances, one shoe pitch p apart: a wheel at speed v meets one every p/v
//! seconds, and as a short dip each time it drives the wheel at v/p and its harmonics. Wheels of
//! one side stand at their own positions along the joints (station spacing / p is not a whole
//! number), so they are not in phase.
//!
//! **Sprocket and idler: the polygon effect.** A shoe pitch round a wheel of pitch radius R with
//! N pitches round it (the sprocket's teeth; π / asin(p/2R) chords for an idler) is a chord, sagging
//! δ = R(1 − cos(π/N)) inside the circle at its middle. As the track passes, the point where the
//! lower span leaves the wheel moves in and out by that sag once per shoe: with a pin there the
//! span leaves from the pitch circle, half a pitch on from a link's middle, δ inside it. The links
//! are rigid, so what is wrapped keeps its length; the span's end moves, as if it left a wheel of
//! radius R − δ·½(1 − cos 2π(s/p + ψ)). The span's angle, and with it the belt's pull on the first
//! (last) road wheel and on the sprocket (idler), swing at the meshing frequency v/p; the loop's
//! length changes only to second order (∂L/∂R of a span is its turn from the design direction).
//! The sprocket's phase ψ is 0 and the idler's the shoe pitches of track from the idler's lower
//! span round the idler, along the top run and round the sprocket to the sprocket's lower span
//! (round a wheel, its turn over one pitch's; along the run, its length over p): a pin leaves the
//! one that much later than it arrives at the other.
//!
//! Source: the chordal action of roller chains and tracks (e.g. Wong, *Theory of Ground
//! Vehicles*, ch. on tracked vehicles; Chrono's single-pin track, shoes as rigid links, shows the
//! same lines at v/p in its seat spectrum, shared/reference/chrono-m113). Both parts are
//! switched off with the scenario's `shoe_excitation = false`.

use numerics::lanes::{LaneMask, Lanes};

/// The deepest a wheel of radius `radius` (m) drops into a joint gap of `gap` (m): resting on
/// both edges.
pub fn joint_depth(radius: f64, gap: f64) -> f64 {
    radius - (radius * radius - 0.25 * gap * gap).sqrt()
}

/// The dip (m, ≥ 0) into a joint of depth `depth` (m) and half-width `1/inv_half_gap` (m; 0 for
/// no gap) and its derivative along s (1), with the wheel at fraction `fraction` ∈ [0, 1) of a
/// shoe pitch `pitch` past a joint. The scalar statement of the law; [`joint_dip_lanes`] is the
/// same on lanes.
pub fn joint_dip(fraction: f64, depth: f64, inv_half_gap: f64, pitch: f64) -> (f64, f64) {
    // the signed distance to the nearest joint
    let u = if fraction < 0.5 { fraction } else { fraction - 1.0 } * pitch;
    let x = (u * inv_half_gap).clamp(-1.0, 1.0);
    let w = 1.0 - x * x;
    (depth * w * w, -(depth * x * w * 4.0) * inv_half_gap)
}

/// [`joint_dip`] on four wheels at once, the same operations.
#[inline(always)]
pub(crate) fn joint_dip_lanes<V: Lanes>(
    token: V::Token,
    fraction: V,
    depth: V,
    inv_half_gap: V,
    pitch: V,
) -> (V, V) {
    let one = V::splat(token, 1.0);
    let u = fraction.lt(V::splat(token, 0.5)).select(fraction, fraction - 1.0) * pitch;
    let x = (u * inv_half_gap).clamp(-1.0, 1.0);
    let w = one - x * x;
    (depth * w * w, -(depth * x * w * 4.0) * inv_half_gap)
}

/// The polygon effect of the sprocket and the idler: where their lower spans leave them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PolygonEffect {
    /// 1/m, the shoes per metre of track, and 2π times that.
    per_pitch: f64,
    wavenumber: f64,
    /// m, per wheel (front, rear): the chordal sag; its phase (rad) as its sine and cosine.
    sag: [f64; 2],
    phase: [(f64, f64); 2],
}

impl PolygonEffect {
    /// For a track of `pitch` (m) round the front and rear hull wheels of pitch radii `radius`
    /// (m) with `pitches` shoe pitches round each, and `between` shoe pitches of track from the
    /// rear wheel's lower span to the front one's over the top (both wraps and the top run).
    pub fn new(pitch: f64, radius: [f64; 2], pitches: [f64; 2], between: f64) -> Self {
        let sag = |k: usize| chord_sag(radius[k], pitches[k]);
        let phase = 2.0 * std::f64::consts::PI * (between - between.floor());
        PolygonEffect {
            per_pitch: 1.0 / pitch,
            wavenumber: 2.0 * std::f64::consts::PI / pitch,
            sag: [sag(0), sag(1)],
            phase: [(0.0, 1.0), phase.sin_cos()],
        }
    }

    /// Per wheel (front, rear) with the track moved `s` (m) round: how far inside the pitch circle
    /// the lower span leaves (m, 0 to δ), and its derivative along s (1).
    #[inline(always)]
    pub fn departure_sag(&self, s: f64) -> [(f64, f64); 2] {
        self.departure_sag_at(self.wave(s))
    }

    /// The sine and cosine of the shoes' phase with the track moved `s` (m) round: what
    /// [`Self::departure_sag_at`] takes, shared by tracks of one pitch.
    #[inline(always)]
    pub fn wave(&self, s: f64) -> (f64, f64) {
        numerics::trig::sin_cos_turns(s * self.per_pitch)
    }

    /// Whether `other` is a track of the same pitch (one [`Self::wave`] serves both).
    pub fn same_pitch(&self, other: &PolygonEffect) -> bool {
        self.per_pitch == other.per_pitch
    }

    /// [`Self::departure_sag`] from the shoes' phase `wave` (its sine and cosine), turned by each
    /// wheel's own.
    #[inline(always)]
    pub fn departure_sag_at(&self, wave: (f64, f64)) -> [(f64, f64); 2] {
        std::array::from_fn(|k| {
            let (sag, slope, _) = chordal_sag(self.sag[k], self.wavenumber, turned(wave, self.phase[k]));
            (sag, slope)
        })
    }
}

/// The shoe pitches that go once round a pin line of radius `radius` (m) with pins `pitch` (m)
/// apart, π / asin(p / 2r): both pins of a shoe sit on the line, so a pitch turns the track by
/// 2 asin(p / 2r) round it, a little more than the arc p / r. A sprocket's pitch circle holds its
/// teeth's number; round a smooth idler it need not be a whole number.
pub(crate) fn pitches_round(pitch: f64, radius: f64) -> f64 {
    std::f64::consts::PI / (0.5 * pitch / radius).min(1.0).asin()
}

/// m, the chordal sag R(1 − cos(π/N)) of a shoe pitch round a wheel of pitch radius `radius` (m)
/// with `pitches` shoe pitches round it.
pub(crate) fn chord_sag(radius: f64, pitches: f64) -> f64 {
    radius * (1.0 - (std::f64::consts::PI / pitches).cos())
}

/// How far inside its pitch circle a span leaves a polygon of chordal sag `sag` (m), ½δ(1 − cos θ),
/// with its first and second derivatives along the track (1, 1/m), at the shoes' phase θ there
/// (its sine and cosine) on a track of `wavenumber` 2π/p (rad/m). The free top run's ends move so
/// too (`top_run.rs`).
#[inline(always)]
pub(crate) fn chordal_sag(sag: f64, wavenumber: f64, (sin, cos): (f64, f64)) -> (f64, f64, f64) {
    let half = sag * 0.5;
    (half * (1.0 - cos), half * wavenumber * sin, half * wavenumber * wavenumber * cos)
}

/// The phase `wave` (sine, cosine) turned on by `by` (sine, cosine).
#[inline(always)]
pub(crate) fn turned((sin_s, cos_s): (f64, f64), (sin_p, cos_p): (f64, f64)) -> (f64, f64) {
    (sin_s * cos_p + cos_s * sin_p, cos_s * cos_p - sin_s * sin_p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use numerics::lanes::F64x4;

    /// The deepest dip is a circle resting on both edges of the gap, worked out from the circle
    /// (centre at distance r from the edge points (±g/2, 0)); the dip is gone half a gap away from
    /// the joint, and its slope is its derivative, on lanes the same bits.
    #[test]
    fn the_dip_has_the_circle_s_depth_the_gap_s_width_and_its_slope() {
        let (r, g, p) = (0.305, 0.044, 0.154);
        let depth = joint_depth(r, g);
        let rest_on_edges = r - (r * r - (g / 2.0) * (g / 2.0)).sqrt();
        assert!((depth - rest_on_edges).abs() < 1e-15);
        assert!(depth > 0.95 * g * g / (8.0 * r) && depth < 1.05 * g * g / (8.0 * r));
        let inv = 2.0 / g;
        assert_eq!(joint_dip(0.0, depth, inv, p).0, depth);
        for &u in &[0.0221, 0.03, 0.07] {
            assert_eq!(joint_dip(u / p, depth, inv, p).0, 0.0);
            assert_eq!(joint_dip(1.0 - u / p, depth, inv, p).0, 0.0);
        }
        for k in 1..400 {
            let f = k as f64 / 400.0;
            let h = 1e-7;
            let (_, slope) = joint_dip(f, depth, inv, p);
            let numeric =
                (joint_dip(f + h / p, depth, inv, p).0 - joint_dip(f - h / p, depth, inv, p).0) / (2.0 * h);
            assert!((numeric - slope).abs() < 1e-6, "f = {f}: {slope} vs {numeric}");
            let lanes = joint_dip_lanes::<F64x4>(
                (),
                F64x4::splat(f),
                F64x4::splat(depth),
                F64x4::splat(inv),
                F64x4::splat(p),
            );
            assert_eq!(lanes.0.to_array()[0].to_bits(), joint_dip(f, depth, inv, p).0.to_bits());
            assert_eq!(lanes.1.to_array()[2].to_bits(), slope.to_bits());
        }
        // no gap: no dip
        assert_eq!(joint_dip(0.0, 0.0, 0.0, p), (0.0, -0.0));
    }

    /// Round a circle, a chord of length p sags by the sagitta r − √(r² − p²/4); the pitch circle
    /// of an N-tooth sprocket, p / (2 sin(π/N)), holds N pitches.
    #[test]
    fn the_pitches_round_a_pin_line_are_chords_of_one_pitch() {
        let p = 0.154;
        for r in [0.0771f64, 0.2, 0.285, 0.6] {
            let sagitta = r - (r * r - 0.25 * p * p).sqrt();
            let sag = chord_sag(r, pitches_round(p, r));
            assert!((sag - sagitta).abs() < 1e-12 * r, "r = {r}: {sag} vs {sagitta}");
            assert!(pitches_round(p, r) < 2.0 * std::f64::consts::PI * r / p);
        }
        for teeth in [3, 10, 12, 13] {
            let pitch_circle = p / (2.0 * (std::f64::consts::PI / teeth as f64).sin());
            let n = pitches_round(p, pitch_circle);
            assert!((n - teeth as f64).abs() < 1e-12, "{teeth}: {n}");
        }
    }

    #[test]
    fn the_departure_sag_is_the_chord_sag_once_per_pitch() {
        let effect = PolygonEffect::new(0.154, [0.249, 0.255], [10.0, 10.4], 3.9);
        let chord_sag = 0.249 * (1.0 - (std::f64::consts::PI / 10.0).cos());
        let mut deepest: f64 = 0.0;
        for k in 0..400 {
            let s = 0.0011 * k as f64;
            let h = 1e-6;
            let [(sag, slope), _] = effect.departure_sag(s);
            let numeric = (effect.departure_sag(s + h)[0].0 - effect.departure_sag(s - h)[0].0) / (2.0 * h);
            assert!((numeric - slope).abs() < 1e-6, "{s}");
            assert!((-1e-15..=chord_sag + 1e-15).contains(&sag));
            deepest = deepest.max(sag);
            let later = effect.departure_sag(s + 0.154 * 37.0)[0].0;
            assert!((later - sag).abs() < 1e-9);
        }
        assert!((deepest - chord_sag).abs() < 1e-6 * chord_sag, "{deepest} vs {chord_sag}");
        // half a pitch on (the link's middle at the departure) the sag is the whole chord's
        assert!((effect.departure_sag(0.077)[0].0 - chord_sag).abs() < 1e-12);
    }
}
