//! The track as a tensioned belt round the sprocket, the road wheels and the idler, in the hull's
//! side plane.
//!
//! **Geometry.** Going round one side's loop with the track on the outside of every wheel (as seen
//! from the left, clockwise: forward along the top run, down round the front wheel, back under the
//! road wheels, up round the rear wheel), each span is the outer common tangent of two
//! neighbouring wheels: from centre a (radius r_a, the track's pitch line) to centre b (r_b) its
//! direction is the centre line d turned by β with sin β = (r_b − r_a)/|d|, and its length
//! |d|·cos β. The loop's length is the spans' plus the wraps', and the wraps telescope span by
//! span: L = Σ_k [t_k + (r_end − r_start)·γ_k] + const, with γ_k the span's direction angle. The
//! top run joins the two hull-fixed wheels (over support rollers or the wheels' tops) and does not
//! change; the ground run follows the road wheels, whose centres move with their arm angles. So L
//! is a function of the arm angles alone: the belt lies in the hull frame, and its pull on the
//! hull-fixed idler and sprocket and on the arms are internal forces of the vehicle.
//!
//! **Tension.** T = max(0, T₀ + k_s·(L − L₀) + c_s·L̇), never negative (a slack track goes
//! slack, it does not push), with T₀ the tensioner's preload over its wrap ratio, L₀ the loop at
//! rest on level ground (where the tensioner is set to its preload), and k_s, c_s the tensioner seen
//! from the loop in series with the track's stretch (`tensioner.rs`). The polygon effect of the
//! sprocket and idler moves where the end spans leave them (`shoes.rs`).
//!
//! **Loads.** The belt's potential V(L) (∫T dL) acts on each arm angle as the generalised force
//! −T·∂L/∂θ_i. Moving a wheel centre c changes L by (t_in − t_out)·dc (t_in, t_out the unit
//! directions of the spans arriving at and leaving it), so the belt's torque on arm i is
//! `T·(t_out − t_in)·∂c_i/∂θ_i`: T times the span angles, lifting a wheel the belt is bent round
//! and pressing down the wheels beside a raised one (the belt spreads a short obstacle over its
//! neighbours), and it reaches the hull through the arms as every arm torque does. With the
//! dampers off the model conserves the energy including V (test
//! `energy_is_conserved_with_dampers_off`).
//!
//! The spans between road wheels bent over the ground that stands above them add their length to
//! the loop from `ground_run.rs` (the `extra` of [`super::belt_lanes::BeltLanes::load`]). Left
//! out: the belt's own sag, the ground under the spans to the sprocket and idler, and the idler's
//! own motion (its tensioner is quasi-static, see `tensioner.rs`). A free top run rests on the road wheels it meets
//! (`top_run_wheels.rs`); one carried by support rollers moves with the hull.

use super::shoes::PolygonEffect;
use crate::params::MAX_STATIONS_PER_SIDE;

/// Pulleys in one side's loop: the front hull wheel, the road wheels, the rear hull wheel.
const PULLEYS: usize = MAX_STATIONS_PER_SIDE + 2;

/// The outer common tangent from a circle at `a` (radius `ra`) to one at `b` (`rb`), travelling
/// with the circles on the right: its unit direction and length.
#[inline(always)]
pub(crate) fn tangent(a: (f64, f64), ra: f64, b: (f64, f64), rb: f64) -> ((f64, f64), f64) {
    let (dx, dz) = (b.0 - a.0, b.1 - a.1);
    let distance = (dx * dx + dz * dz).sqrt();
    let inv = 1.0 / distance;
    let (ux, uz) = (dx * inv, dz * inv);
    let sin = (rb - ra) * inv;
    let cos = (1.0 - sin * sin).sqrt();
    ((cos * ux - sin * uz, sin * ux + cos * uz), distance * cos)
}

/// One side's belt, its design geometry and its tension law.
#[derive(Debug, Clone)]
pub(crate) struct BeltSide {
    /// Index of this side's first road wheel in the model's wheel order.
    pub first_wheel: usize,
    pub wheels: usize,
    /// m, front and rear hull wheel centres (hull frame x, z, relative to the COM) and the
    /// pitch-line radii of all pulleys in loop order.
    pub(super) front: (f64, f64),
    pub(super) rear: (f64, f64),
    pub(super) radius: [f64; PULLEYS],
    /// Per road wheel: pivot (hull x, z relative to the COM) and arm length.
    pub(super) pivot: [(f64, f64); MAX_STATIONS_PER_SIDE],
    pub(super) arm: [f64; MAX_STATIONS_PER_SIDE],
    /// Per span (front wheel → first road wheel, …, last road wheel → rear wheel) at design: unit
    /// direction and length.
    pub(crate) design_direction: [(f64, f64); PULLEYS - 1],
    pub(super) design_length: [f64; PULLEYS - 1],
    /// m, the loop's length at rest on level ground less its design length: the tensioner is set
    /// to its preload there.
    pub rest_offset: f64,
    /// N, tension at rest on level ground; N/m and N·s/m, the loop's stiffness and damping.
    pub design_tension: f64,
    pub stiffness: f64,
    pub damping: f64,
    /// The sprocket's and idler's chordal action, when the shoes' excitation is on.
    pub polygon: Option<PolygonEffect>,
}

/// What the belt did in one evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct BeltLoad {
    /// N, the tension.
    pub tension: f64,
    /// m, the loop's length less its design length.
    pub stretch: f64,
    /// N, the force along the path, −T·∂L/∂s (from the polygon effect; second order).
    pub along_path: f64,
}

/// The design geometry a side's belt is built from.
pub(crate) struct BeltGeometry {
    pub first_wheel: usize,
    /// m: front and rear hull wheel centres (hull frame x, z, relative to the COM) and their
    /// pitch-line radii.
    pub front: (f64, f64),
    pub front_radius: f64,
    pub rear: (f64, f64),
    pub rear_radius: f64,
    /// Per road wheel, front to rear: pivot (x, z), arm length, design arm angle, pitch-line radius.
    pub road_wheels: Vec<((f64, f64), f64, f64, f64)>,
}

impl BeltSide {
    /// The belt over `geometry`, with the tensioner's force `preload` (N), `stiffness` (N/m) and
    /// `damping` (N·s/m) along `axis` (unit, hull x, z) at the `idler_at_rear` end (else front),
    /// and the track's own stretch stiffness `track_stiffness` (N/m).
    pub fn new(
        geometry: &BeltGeometry,
        idler_at_rear: bool,
        tensioner: (f64, f64, f64, (f64, f64)),
        track_stiffness: f64,
    ) -> Self {
        let n = geometry.road_wheels.len();
        assert!(n <= MAX_STATIONS_PER_SIDE);
        let mut radius = [0.0; PULLEYS];
        radius[0] = geometry.front_radius;
        let mut pivot = [(0.0, 0.0); MAX_STATIONS_PER_SIDE];
        let mut arm = [0.0; MAX_STATIONS_PER_SIDE];
        let mut centres = [(0.0, 0.0); PULLEYS];
        centres[0] = geometry.front;
        for (i, &(p, l, theta, r)) in geometry.road_wheels.iter().enumerate() {
            pivot[i] = p;
            arm[i] = l;
            radius[i + 1] = r;
            centres[i + 1] = (p.0 - l * theta.cos(), p.1 - l * theta.sin());
        }
        radius[n + 1] = geometry.rear_radius;
        centres[n + 1] = geometry.rear;
        let mut design_direction = [(0.0, 0.0); PULLEYS - 1];
        let mut design_length = [0.0; PULLEYS - 1];
        for k in 0..=n {
            (design_direction[k], design_length[k]) =
                tangent(centres[k], radius[k], centres[k + 1], radius[k + 1]);
        }
        // the top run, from the rear wheel forward to the front one
        let (top, _) = tangent(geometry.rear, geometry.rear_radius, geometry.front, geometry.front_radius);
        let (preload, spring, damper, axis) = tensioner;
        // the idler's wrap: moving it along the axis lengthens the loop by g per metre
        let (arriving, leaving) =
            if idler_at_rear { (design_direction[n], top) } else { (top, design_direction[0]) };
        let ratio = -((leaving.0 - arriving.0) * axis.0 + (leaving.1 - arriving.1) * axis.1);
        let ratio = ratio.abs().max(1e-6);
        BeltSide {
            first_wheel: geometry.first_wheel,
            wheels: n,
            front: geometry.front,
            rear: geometry.rear,
            radius,
            pivot,
            arm,
            design_direction,
            design_length,
            rest_offset: 0.0,
            design_tension: preload / ratio,
            stiffness: 1.0 / (1.0 / track_stiffness + ratio * ratio / spring),
            damping: damper / (ratio * ratio),
            polygon: None,
        }
    }

    /// The wheel centres (hull x, z relative to the COM) of the pulleys at arm angles given by
    /// their cosines and sines.
    #[inline(always)]
    fn centres(&self, cos: &[f64], sin: &[f64]) -> [(f64, f64); PULLEYS] {
        let mut c = [(0.0, 0.0); PULLEYS];
        let n = self.wheels;
        c[0] = self.front;
        for i in 0..n {
            c[i + 1] = (self.pivot[i].0 - self.arm[i] * cos[i], self.pivot[i].1 - self.arm[i] * sin[i]);
        }
        c[n + 1] = self.rear;
        c
    }

    /// m, the loop's length less its design length at these arm angles with the end spans leaving
    /// the front and rear hull wheels `sag` (m) inside their pitch circles; per road wheel ∂L/∂θ
    /// (m/rad) into `gradient`; and ∂L/∂sag of the two (1).
    #[inline(always)]
    pub fn stretch(
        &self,
        cos: &[f64],
        sin: &[f64],
        sag: [f64; 2],
        gradient: &mut [f64; MAX_STATIONS_PER_SIDE],
    ) -> (f64, [f64; 2]) {
        let n = self.wheels;
        let c = self.centres(cos, sin);
        let mut radius = self.radius;
        radius[0] -= sag[0];
        radius[n + 1] -= sag[1];
        let mut direction = [(0.0, 0.0); PULLEYS - 1];
        let mut turns = [0.0; 2];
        let mut stretch = -self.rest_offset;
        for k in 0..=n {
            let (t, length) = tangent(c[k], radius[k], c[k + 1], radius[k + 1]);
            direction[k] = t;
            stretch += length - self.design_length[k];
            let offset = radius[k + 1] - radius[k];
            // (the end spans' turns are also ∂L/∂sag)
            if offset != 0.0 || k == 0 || k == n {
                // the span's turn from its design direction, through the wraps at its ends
                let d0 = self.design_direction[k];
                let cross = d0.0 * t.1 - d0.1 * t.0;
                let dot = d0.0 * t.0 + d0.1 * t.1;
                let turn = numerics::trig::angle_of_unit(dot, cross);
                stretch += offset * turn;
                if k == 0 {
                    turns[0] = turn;
                }
                if k == n {
                    turns[1] = turn;
                }
            }
        }
        for i in 0..n {
            let (t_in, t_out) = (direction[i], direction[i + 1]);
            // ∂c/∂θ = ℓ(sin θ, −cos θ); ∂L/∂c = t_in − t_out
            let (gx, gz) = (t_in.0 - t_out.0, t_in.1 - t_out.1);
            gradient[i] = self.arm[i] * (gx * sin[i] - gz * cos[i]);
        }
        // ∂/∂r of a span's t + (r_end − r_start)·Δγ is −Δγ at its start and +Δγ at its end, and
        // the sag takes from the radius
        (stretch, [turns[0], -turns[1]])
    }

    /// The tension at `stretch` (m) growing at `rate` (m/s): never negative.
    #[inline(always)]
    pub fn tension(&self, stretch: f64, rate: f64) -> f64 {
        (self.design_tension + self.stiffness * stretch + self.damping * rate).max(0.0)
    }

    /// J, the belt's elastic energy at `stretch` (the integral of the undamped tension from the
    /// design length): T₀x + ½k_s·x² while taut, constant once slack.
    pub fn energy(&self, stretch: f64) -> f64 {
        let slack_at = -self.design_tension / self.stiffness;
        let x = stretch.max(slack_at);
        self.design_tension * x + 0.5 * self.stiffness * x * x
    }
}

impl BeltSide {
    /// The belt's tension at the arm angles given by `cos`, `sin` (this side's wheels, front to
    /// rear) turning at `theta_dot`, the track moved `s` (m) round at `v` (m/s); adds each arm's
    /// belt torque, as a vertical force on the wheel (∂θ/∂z_w = `dtheta_dz`), to `on_wheel`. The
    /// stepping loop runs the same on lanes, both sides at once (`belt_lanes.rs`), checked
    /// against this.
    #[cfg(test)]
    #[allow(clippy::too_many_arguments)]
    pub fn load(
        &self,
        cos: &[f64],
        sin: &[f64],
        theta_dot: &[f64],
        dtheta_dz: &[f64],
        on_wheel: &mut [f64],
        s: f64,
        v: f64,
    ) -> BeltLoad {
        let mut gradient = [0.0; MAX_STATIONS_PER_SIDE];
        let sags = self.polygon.map_or([(0.0, 0.0); 2], |p| p.departure_sag(s));
        let (stretch, per_sag) = self.stretch(cos, sin, [sags[0].0, sags[1].0], &mut gradient);
        let slope = per_sag[0] * sags[0].1 + per_sag[1] * sags[1].1;
        let mut rate = slope * v;
        for i in 0..self.wheels {
            rate += gradient[i] * theta_dot[i];
        }
        let tension = self.tension(stretch, rate);
        for i in 0..self.wheels {
            // −T·∂L/∂θ on the arm, as the force pair τ·∂θ/∂z_w every arm torque acts through
            on_wheel[i] -= tension * gradient[i] * dtheta_dz[i];
        }
        BeltLoad { tension, stretch, along_path: -tension * slope }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three road wheels of one radius between a front and rear wheel of the same radius, the
    /// middle one raised by an arm turned up: the belt's pull on each wheel is T times the span
    /// angles, the string statics T·(u_out − u_in) with the spans' angles worked out from the
    /// wheel centres; and the loop lengthens by the two raised spans' extra length.
    #[test]
    fn a_raised_wheel_is_loaded_by_the_tension_times_the_span_angles() {
        let (r, l) = (0.3, 0.4);
        let pivots = [(1.0, 0.0), (0.0, 0.0), (-1.0, 0.0)];
        let geometry = BeltGeometry {
            first_wheel: 0,
            front: (1.6, -0.2),
            front_radius: r,
            rear: (-2.4, -0.2),
            rear_radius: r,
            road_wheels: pivots.iter().map(|&p| (p, l, 0.5, r)).collect(),
        };
        let belt = BeltSide::new(&geometry, true, (2e4, 1e6, 0.0, (-1.0, 0.0)), 1e9);
        // the middle arm turned up from 0.5 to 0.1 rad
        let theta = [0.5, 0.1, 0.5];
        let (cos, sin): (Vec<f64>, Vec<f64>) = theta.iter().map(|t: &f64| (t.cos(), t.sin())).unzip();
        let mut gradient = [0.0; MAX_STATIONS_PER_SIDE];
        let (stretch, _) = belt.stretch(&cos, &sin, [0.0; 2], &mut gradient);
        let centre = |i: usize| (pivots[i].0 - l * cos[i], pivots[i].1 - l * sin[i]);
        let (c1, c2, c3) = (centre(0), centre(1), centre(2));
        let tension = 1.0e4;
        // string statics: every span pulls each wheel at its ends with T along the span, the
        // spans parallel to the centre lines (equal radii)
        let unit = |a: (f64, f64), b: (f64, f64)| {
            let n = (b.0 - a.0).hypot(b.1 - a.1);
            ((b.0 - a.0) / n, (b.1 - a.1) / n)
        };
        let points = [geometry.front, c1, c2, c3, geometry.rear];
        let force: Vec<(f64, f64)> = (1..4)
            .map(|k| {
                let (back, ahead) = (unit(points[k], points[k - 1]), unit(points[k], points[k + 1]));
                (tension * (back.0 + ahead.0), tension * (back.1 + ahead.1))
            })
            .collect();
        for i in 0..3 {
            // the arm torque of the belt, −T·∂L/∂θ, against the force's work through ∂c/∂θ
            let torque = -tension * gradient[i];
            let expected = force[i].0 * l * sin[i] - force[i].1 * l * cos[i];
            assert!((torque - expected).abs() < 1e-9 * tension, "wheel {i}: {torque} vs {expected}");
        }
        assert!(
            force[1].1 < -0.25 * tension && force[0].1 > 0.1 * tension,
            "the raised wheel is pulled down"
        );
        // the end spans keep their length to first order; the raised spans lengthen
        let design = |i: usize| (pivots[i].0 - l * 0.5f64.cos(), pivots[i].1 - l * 0.5f64.sin());
        let span = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1);
        let front = |c: (f64, f64)| span(geometry.front, c);
        let rear = |c: (f64, f64)| span(c, geometry.rear);
        let expected = span(c1, c2) + span(c2, c3) + front(c1) + rear(c3)
            - (span(design(0), design(1)) + span(design(1), design(2)) + front(design(0)) + rear(design(2)));
        assert!((stretch - expected).abs() < 1e-12, "{stretch} vs {expected}");
    }

    /// ∂L/∂θ is the derivative of the loop length, by central differences.
    #[test]
    // the M113's arm length, not 1/π
    #[allow(clippy::approx_constant)]
    fn the_gradient_is_the_derivative_of_the_loop_length() {
        let geometry = BeltGeometry {
            first_wheel: 0,
            front: (0.0, 0.0),
            front_radius: 0.28,
            rear: (-3.95, -0.12),
            rear_radius: 0.285,
            road_wheels: [-0.655, -1.322, -1.989, -2.656, -3.322]
                .iter()
                .map(|&x| ((x, -0.215), 0.318, 0.35, 0.335))
                .collect(),
        };
        let belt = BeltSide::new(&geometry, true, (2e4, 1e6, 0.0, (-1.0, 0.0)), 1e9);
        let theta = [0.3, 0.45, 0.2, 0.5, 0.38];
        let at = |theta: &[f64]| {
            let (c, s): (Vec<f64>, Vec<f64>) = theta.iter().map(|t| (t.cos(), t.sin())).unzip();
            let mut g = [0.0; MAX_STATIONS_PER_SIDE];
            let (stretch, _) = belt.stretch(&c, &s, [0.003, 0.001], &mut g);
            (stretch, g)
        };
        let (_, gradient) = at(&theta);
        for i in 0..5 {
            let h = 1e-6;
            let (mut up, mut down) = (theta, theta);
            up[i] += h;
            down[i] -= h;
            let numeric = (at(&up).0 - at(&down).0) / (2.0 * h);
            assert!((numeric - gradient[i]).abs() < 1e-7, "wheel {i}: {} vs {numeric}", gradient[i]);
        }
    }
}
