//! The immutable physics of one run ([`Model`]) and its building from the vehicle's
//! parameters: the mass layout (what the hull carries, what rides with each road wheel), the
//! road wheels as mounted on the hull and their free arm angles fitted to the preloads, the
//! belts, the rolling envelopes of every wheel's track line, the loads, the controllers. Also
//! the geometry look-ups the other parts share: the ground under a road wheel and the exact arm
//! angles of a state.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};

use super::lanes::LaneBackend;
use super::settings::StepSettings;
use super::state::State;
use crate::drivetrain::Drivetrain;
use crate::error::VehicleError;
use crate::hull::rotation;
use crate::loads::engine::StepPhase;
use crate::loads::{self, Pulse};
use crate::manoeuvre::{Event, Manoeuvre};
use crate::params::{VehicleParams, GRAVITY, MAX_STATIONS_PER_SIDE, MAX_WHEELS};
use crate::running_gear::belt_lanes::BeltLanes;
use crate::running_gear::ground_run::GroundRun;
use crate::running_gear::idler::HullWheel;
use crate::running_gear::road_wheels::{Arms, RoadWheels};
use crate::running_gear::shoes::{chord_sag, pitches_round, PolygonEffect};
use crate::running_gear::top_run::{TopRun, TopRunEnds, TOP_RUN_MAX_MODES};
use crate::running_gear::top_run_wheels::RunWheel;
use crate::running_gear::track_belt::{tangent, BeltGeometry, BeltSide};
use crate::running_gear::{HullWheelParams, RoadWheelStationParams, TrackEnd, TrackParams};

/// The hull-fixed wheels: the front and rear hull wheel (idler or sprocket) on each track.
const HULL_WHEELS: usize = 4;

/// The immutable physics of one run.
#[derive(Debug, Clone)]
pub(crate) struct Model {
    pub wheels: Vec<WheelConst>,
    /// The same road wheels in lane layout, for the force passes.
    pub(super) road_wheels: RoadWheels,
    /// The instructions the road-wheel passes run on (all give the same bits).
    pub(super) lanes: LaneBackend,
    pub(super) hull_wheels: [HullWheel; HULL_WHEELS],
    pub hull_mass: f64,
    pub horizontal_mass: f64,
    /// 1/kg: per world axis, the mass moving along it (horizontal, horizontal, hull).
    pub(super) inv_masses: Vector3<f64>,
    pub inertia: Matrix3<f64>,
    pub(super) inertia_inv: Matrix3<f64>,
    pub(super) track: TrackParams,
    pub seat: Vector3<f64>,
    pub(super) pulses: Vec<Pulse>,
    pub(super) engine: Option<Engine>,
    /// The speed and steering controllers, and what they follow.
    pub(super) drivetrain: Drivetrain,
    /// Rolling envelopes per (track line, rolling radius): the road wheels', idlers' and sprockets'.
    /// Shared: a model's copies (the static equilibrium's without the shoes' joints) read the same.
    pub(super) envelopes: Arc<Vec<terrain::RollingEnvelope>>,
    /// The tracks as belts, left and right, on the road wheels' lanes.
    pub(super) belts: BeltLanes,
    /// The ground run's spans between road wheels over the ground (none when switched off or when
    /// no span is long enough to hold a shoe's length off both its wheels).
    pub(super) ground_run: Option<GroundRun>,
    /// The free top runs' string modes, left and right (none where the vehicle has no `top_run`;
    /// boxed, so that a model without them stays as compact as it was).
    pub(super) top_runs: [Option<Box<TopRun>>; 2],
    /// Whether either side has one.
    pub(super) has_top_runs: bool,
    pub(super) gun: Option<crate::loads::GunParams>,
    /// rad, the hull's static stability angles in roll and pitch (the tilt that puts the centre of
    /// mass over the track's edge or over the front or rear hull wheel), and the sines the step's
    /// check compares with; set from the static equilibrium (`Model::set_stability_angles`).
    pub(super) stability: [f64; 2],
    pub(super) sin_stability: [f64; 2],
    /// m, hull centre of mass in the hull's design frame (where the gun's points are given).
    pub(super) com: Vector3<f64>,
}

/// A road wheel as mounted on the hull.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WheelConst {
    pub station: RoadWheelStationParams,
    pub left: bool,
    /// m, arm pivot relative to the COM, hull frame.
    pub pivot: Vector3<f64>,
    /// rad, arm angle at which the torsion bar is untwisted.
    pub theta_free: f64,
    /// Index into [`Model::envelopes`] of this wheel's rolling envelope.
    pub envelope: usize,
    /// m, wheel plus shoe: the radius its envelope is rolled with.
    pub rolling_radius: f64,
    /// kg, wheel, a third of the arm and the shoes under the wheel.
    pub unsprung_mass: f64,
}

impl WheelConst {
    /// m, the wheel centre relative to the COM (hull frame) at the design arm angle.
    pub(super) fn static_centre(&self) -> Vector3<f64> {
        let s = &self.station;
        self.pivot
            + Vector3::new(
                -s.arm_length * s.static_arm_angle.cos(),
                0.0,
                -s.arm_length * s.static_arm_angle.sin(),
            )
    }
}

/// The engine's vibration as the hull feels it.
#[derive(Debug, Clone)]
pub(super) struct Engine {
    pub(super) phase: StepPhase,
    pub(super) force: f64,
    /// N·m per unit phase: the force's moment about the COM from the mount plus the engine's
    /// own rolling moment, hull frame.
    pub(super) moment_per_phase: Vector3<f64>,
}

/// Shots `Simulation::fire` can have in flight at once without allocating (one recoil lasts
/// ≈ 0.1 s and the gun reloads in [`RELOAD_TIME`](crate::driver::RELOAD_TIME), so one would do).
const LIVE_PULSE_CAPACITY: usize = 8;

/// What the hull carries and what rides with the road wheels: the chassis plus two thirds of each
/// arm (at its pivot), the idlers and sprockets (at their centres) and the track's top run, wraps
/// and end spans (along them) make the sprung body; each road wheel carries its wheel, a third of
/// its arm and its share of the shoes lying on the ground.
struct MassLayout {
    hull_mass: f64,
    /// m, hull frame.
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
    /// kg, the ground run's shoes per road wheel.
    track_per_road_wheel: f64,
}

/// Points along which the track's hull-carried part is spread, per part of the loop.
const TRACK_POINTS_PER_PART: usize = 16;

impl MassLayout {
    fn of(vehicle: &VehicleParams) -> Result<Self, VehicleError> {
        let track = &vehicle.track;
        let gauge = track.gauge;
        let n = vehicle.stations.len();
        let mut points = Vec::new();
        let mut track_per_road_wheel = 0.0;
        for left in [true, false] {
            let (y, dx) = if left { (0.5 * gauge, 0.0) } else { (-0.5 * gauge, vehicle.right_side_x_offset) };
            let mut centres = Vec::with_capacity(n);
            for st in &vehicle.stations {
                let pivot = Vector3::new(st.pivot_x + dx, y, st.pivot_z);
                points.push((st.arm_mass * 2.0 / 3.0, pivot));
                let theta = st.static_arm_angle;
                centres.push((pivot.x - st.arm_length * theta.cos(), pivot.z - st.arm_length * theta.sin()));
            }
            let [f, b] = vehicle.hull_wheels(left);
            for hw in [&f, &b] {
                points.push((hw.mass, Vector3::new(hw.x, y, hw.z)));
            }
            // the ground run: between the first and last wheel centres, and a wheel radius beyond
            let radius = vehicle.stations[0].wheel_radius;
            let ground_run =
                centres.windows(2).map(|c| (c[1].0 - c[0].0).hypot(c[1].1 - c[0].1)).sum::<f64>()
                    + 2.0 * radius;
            let on_ground = ground_run * track.mass_per_length();
            let carried = track.loop_length() - ground_run;
            if carried <= 0.0 {
                return Err(VehicleError::param(
                    "track.shoe_count",
                    format!(
                        "{} shoes of {} m do not reach round the wheels",
                        track.shoe_count, track.shoe_pitch
                    ),
                ));
            }
            track_per_road_wheel = on_ground / n as f64;
            // the rest along the top run, round the two hull wheels and down the end spans, at
            // the track's pitch line
            let [fr, br] = vehicle.hull_wheel_pitch_radii();
            let (fc, bc) = ((f.x, f.z), (b.x, b.z));
            let wr = track.pin_line_radius(radius);
            let (top, top_length) = tangent(bc, br, fc, fr);
            let (front_span, front_length) = tangent(fc, fr, centres[0], wr);
            let (rear_span, rear_length) = tangent(centres[n - 1], wr, bc, br);
            let on_left = |c: (f64, f64), r: f64, t: (f64, f64)| (c.0 - r * t.1, c.1 + r * t.0);
            let line = |from: (f64, f64), t: (f64, f64), length: f64, out: &mut Vec<(f64, f64, f64)>| {
                for k in 0..TRACK_POINTS_PER_PART {
                    let u = (k as f64 + 0.5) / TRACK_POINTS_PER_PART as f64 * length;
                    out.push((length / TRACK_POINTS_PER_PART as f64, from.0 + u * t.0, from.1 + u * t.1));
                }
            };
            let mut parts = Vec::new();
            line(on_left(bc, br, top), top, top_length, &mut parts);
            line(on_left(fc, fr, front_span), front_span, front_length, &mut parts);
            line(on_left(centres[n - 1], wr, rear_span), rear_span, rear_length, &mut parts);
            // the wraps: clockwise from the arriving span's direction to the leaving one's
            for (c, r, arriving, leaving) in [(fc, fr, top, front_span), (bc, br, rear_span, top)] {
                let a0 = arriving.1.atan2(arriving.0);
                let turn = clockwise_turn(arriving, leaving);
                for k in 0..TRACK_POINTS_PER_PART {
                    let a = a0 - (k as f64 + 0.5) / TRACK_POINTS_PER_PART as f64 * turn;
                    // the track on the left of its direction (cos a, sin a)
                    parts.push((
                        r * turn / TRACK_POINTS_PER_PART as f64,
                        c.0 - r * a.sin(),
                        c.1 + r * a.cos(),
                    ));
                }
            }
            let total: f64 = parts.iter().map(|p| p.0).sum();
            for (length, x, z) in parts {
                points.push((track.mass_per_length() * carried * length / total, Vector3::new(x, y, z)));
            }
        }
        let (hull_mass, com, inertia) = crate::hull::with_point_masses(&vehicle.hull, &points);
        Ok(MassLayout { hull_mass, com, inertia, track_per_road_wheel })
    }
}

/// One side's belt: `side` its road wheels (front to rear, from the model's wheel `first_wheel`),
/// hull points relative to the centre of mass `com`.
fn belt_side(
    vehicle: &VehicleParams,
    side: &[WheelConst],
    first_wheel: usize,
    com: &Vector3<f64>,
    shoes: bool,
) -> BeltSide {
    let track = &vehicle.track;
    let at = |p: &HullWheelParams| (p.x - com.x, p.z - com.z);
    let [f, b] = vehicle.hull_wheels(side[0].left);
    let pitch_radii = vehicle.hull_wheel_pitch_radii();
    let geometry = BeltGeometry {
        first_wheel,
        front: at(&f),
        front_radius: pitch_radii[0],
        rear: at(&b),
        rear_radius: pitch_radii[1],
        road_wheels: side
            .iter()
            .map(|w| {
                let s = &w.station;
                (
                    (w.pivot.x, w.pivot.z),
                    s.arm_length,
                    s.static_arm_angle,
                    track.pin_line_radius(s.wheel_radius),
                )
            })
            .collect(),
    };
    let idler_at_rear = vehicle.sprocket.end == TrackEnd::Front;
    let t = &vehicle.tensioner;
    let mut belt = BeltSide::new(
        &geometry,
        idler_at_rear,
        (t.preload_on(side[0].left), t.stiffness, t.damping, t.unit_axis()),
        track.longitudinal_stiffness,
    );
    if shoes {
        let (top, top_run) =
            tangent(geometry.rear, geometry.rear_radius, geometry.front, geometry.front_radius);
        let [front_wrap, rear_wrap] = hull_wheel_wrap_pitches(vehicle, &belt, top);
        belt.polygon = Some(PolygonEffect::new(
            track.shoe_pitch,
            pitch_radii,
            hull_wheel_pitches(vehicle),
            rear_wrap + top_run / track.shoe_pitch + front_wrap,
        ));
    }
    belt
}

/// Shoe pitches round the front and rear hull wheels: the sprocket's teeth, and round the idler
/// as many chords of one pitch as its pin line holds.
fn hull_wheel_pitches(vehicle: &VehicleParams) -> [f64; 2] {
    let track = &vehicle.track;
    let front_is_sprocket = vehicle.sprocket.end == TrackEnd::Front;
    let radii = vehicle.hull_wheel_pitch_radii();
    let pitches = |radius: f64, is_sprocket: bool| {
        if is_sprocket {
            vehicle.sprocket.teeth as f64
        } else {
            pitches_round(track.shoe_pitch, radius)
        }
    };
    [pitches(radii[0], front_is_sprocket), pitches(radii[1], !front_is_sprocket)]
}

/// Shoe pitches in the track wrapped at design round the front hull wheel (from the top run,
/// direction `top`, to the belt's first span) and round the rear one (from its last span to the
/// top run): each wrap's turn over the turn of one pitch round that wheel. Counted so, not as the
/// wrap's arc over the pitch, since the pins round a wheel are the corners of a polygon of chords
/// p, not points on a circle p apart (a 10-tooth sprocket's half wrap is 5 pitches, where its arc
/// is 5.08 of them).
fn hull_wheel_wrap_pitches(vehicle: &VehicleParams, belt: &BeltSide, top: (f64, f64)) -> [f64; 2] {
    let spans = &belt.design_direction;
    let turns = [clockwise_turn(top, spans[0]), clockwise_turn(spans[belt.wheels], top)];
    let pitches = hull_wheel_pitches(vehicle);
    std::array::from_fn(|k| turns[k] * pitches[k] / std::f64::consts::TAU)
}

/// rad, the turn clockwise (seen from the left) from the direction `arriving` to `leaving`, in
/// [0, 2π): how far a span's wrap goes round its wheel.
fn clockwise_turn(arriving: (f64, f64), leaving: (f64, f64)) -> f64 {
    let mut turn = arriving.1.atan2(arriving.0) - leaving.1.atan2(leaving.0);
    while turn < 0.0 {
        turn += 2.0 * std::f64::consts::PI;
    }
    turn
}

/// One side's free top run over its belt `belt` and the model's road wheels `wheels`, on the left
/// side or the right, hull points relative to the centre of mass `com`; with the polygons at its
/// ends when `shoes`.
fn top_run(
    vehicle: &VehicleParams,
    belt: &BeltSide,
    wheels: &[WheelConst],
    left: bool,
    com: &Vector3<f64>,
    shoes: bool,
) -> Option<Box<TopRun>> {
    let params = vehicle.top_run.as_ref()?;
    let track = &vehicle.track;
    let [f, b] = vehicle.hull_wheels(left);
    let (front, rear) = ((f.x - com.x, f.z - com.z), (b.x - com.x, b.z - com.z));
    let [fr, br] = vehicle.hull_wheel_pitch_radii();
    let y = if left { 0.5 } else { -0.5 } * track.gauge - com.y;
    let mut run =
        TopRun::new(params, (rear, br), (front, fr), y, track.mass_per_length(), belt.design_tension);
    for (slot, i) in run.wheels.iter_mut().zip(belt.first_wheel..belt.first_wheel + belt.wheels) {
        let w = &wheels[i];
        *slot = RunWheel {
            index: i,
            pivot: (w.pivot.x, w.pivot.z),
            arm_length: w.station.arm_length,
            pin_line_radius: track.pin_line_radius(w.station.wheel_radius),
        };
    }
    run.wheel_count = belt.wheels;
    if shoes {
        let pitch = track.shoe_pitch;
        let [front_pitches, rear_pitches] = hull_wheel_pitches(vehicle);
        // the wrap from the top run round the front wheel to the first span
        let [front_wrap, _] = hull_wheel_wrap_pitches(vehicle, belt, run.direction);
        // a point of the track reaches the lower span's departure a wrap after the top run's
        // arrival, and that a top run after its departure from the rear wheel: the ends' phases in
        // pitches from the sprocket's lower span (`PolygonEffect`'s phase 0)
        let phase = numerics::trig::sin_cos_turns;
        run.ends = Some(TopRunEnds {
            sag: [chord_sag(br, rear_pitches), chord_sag(fr, front_pitches)],
            phase: [phase(front_wrap + run.length / pitch), phase(front_wrap)],
            wavenumber: 2.0 * std::f64::consts::PI / pitch,
        });
    }
    Some(Box::new(run))
}

impl Model {
    /// The model of `vehicle` on `terrain`, stepped as `settings` say.
    pub fn new(
        vehicle: &VehicleParams,
        terrain: terrain::Profile,
        manoeuvre: Manoeuvre,
        events: &[Event],
        settings: &StepSettings,
    ) -> Result<Self, VehicleError> {
        vehicle.validate()?;
        manoeuvre.validate()?;
        for (i, e) in events.iter().enumerate() {
            e.validate(i, vehicle.gun.is_some())?;
        }
        let track = &vehicle.track;
        let gauge = track.gauge;
        if (terrain.gauge - gauge).abs() > 1e-6 * gauge {
            return Err(VehicleError::param(
                "track.gauge",
                format!("is {gauge} m but the terrain's track lines are {} m apart", terrain.gauge),
            ));
        }
        let mass = MassLayout::of(vehicle)?;
        let com = mass.com;
        let mut wheels = Vec::with_capacity(vehicle.wheel_count());
        for left in [true, false] {
            for st in &vehicle.stations {
                let (y, dx) =
                    if left { (0.5 * gauge, 0.0) } else { (-0.5 * gauge, vehicle.right_side_x_offset) };
                wheels.push(WheelConst {
                    station: *st,
                    left,
                    pivot: Vector3::new(st.pivot_x + dx, y, st.pivot_z) - com,
                    theta_free: st.static_arm_angle,
                    envelope: 0,
                    rolling_radius: st.wheel_radius + track.shoe_thickness,
                    unsprung_mass: st.unsprung_mass() + mass.track_per_road_wheel,
                });
            }
        }
        let hull_mass = mass.hull_mass;
        let belts = [true, false].map(|left| {
            let first_wheel = if left { 0 } else { vehicle.stations.len() };
            let side = &wheels[first_wheel..first_wheel + vehicle.stations.len()];
            belt_side(vehicle, side, first_wheel, &com, settings.shoe_excitation)
        });
        fit_free_arm_angles(&mut wheels, &belts, hull_mass * GRAVITY, vehicle.stations.len())?;
        let top_runs =
            [0, 1].map(|k| top_run(vehicle, &belts[k], &wheels, k == 0, &com, settings.shoe_excitation));
        let unsprung: f64 = wheels.iter().map(|w| w.unsprung_mass).sum();
        let inertia = mass.inertia;
        let inertia_inv =
            inertia.try_inverse().ok_or_else(|| VehicleError::param("hull.inertia", "is singular"))?;
        // one envelope per track line and rolling radius: the road wheels', the idler's and the
        // sprocket's
        let mut rolled: Vec<(bool, f64)> = Vec::new();
        let mut envelope_of = |left: bool, radius: f64| {
            if let Some(k) = rolled.iter().position(|&(l, r)| l == left && r == radius) {
                return k;
            }
            rolled.push((left, radius));
            rolled.len() - 1
        };
        for w in &mut wheels {
            w.envelope = envelope_of(w.left, w.rolling_radius);
        }
        let outer = vehicle.hull_wheel_pitch_radii().map(|r| r + 0.5 * track.shoe_thickness);
        let mut hw = |p: &HullWheelParams, radius: f64, left: bool| HullWheel {
            point: Vector3::new(p.x, if left { 0.5 * gauge } else { -0.5 * gauge }, p.z) - com,
            radius,
            clear_above: if left { &terrain.left } else { &terrain.right }.max_elevation() + radius,
            envelope: envelope_of(left, radius),
        };
        let [[front_left, rear_left], [front_right, rear_right]] =
            [true, false].map(|left| vehicle.hull_wheels(left));
        let hull_wheels = [
            hw(&front_left, outer[0], true),
            hw(&front_right, outer[0], false),
            hw(&rear_left, outer[1], true),
            hw(&rear_right, outer[1], false),
        ];
        let build_envelope = |k: usize| {
            let (left, radius) = rolled[k];
            terrain::RollingEnvelope::new(if left { &terrain.left } else { &terrain.right }, radius)
        };
        let build_ground_run = || {
            settings.ground_run_contact.then(|| {
                // a track of no thickness has its pins on the ground itself, which a circle of a
                // micrometre follows to well within anything felt
                let half_shoe = (0.5 * track.shoe_thickness).max(1e-6);
                let pin_lines = [&terrain.left, &terrain.right]
                    .map(|line| terrain::RollingEnvelope::new(line, half_shoe));
                let ends: Vec<_> = wheels
                    .iter()
                    .map(|w| (usize::from(!w.left), w.rolling_radius, w.static_centre().x))
                    .collect();
                // a peak counts in full from as far above the ground's chord as a pad gives under a
                // road wheel's share of the weight: nearer, how the pads give decides whether the
                // belt meets it at all
                let pad_give = vehicle.total_mass() * GRAVITY / wheels.len() as f64 / track.pad_stiffness;
                let shoes = (track.shoe_thickness, track.shoe_pitch);
                GroundRun::new(&ends, [&pin_lines[0], &pin_lines[1]], shoes, pad_give)
            })
        };
        let (ground_run, envelopes) = shared_out(build_ground_run, build_envelope, rolled.len());
        let ground_run = ground_run.filter(GroundRun::any);
        // room for shots fired at run time, so firing does not allocate
        let mut pulses = Vec::with_capacity(events.len() + LIVE_PULSE_CAPACITY);
        for e in events {
            match *e {
                Event::Fire { at, turret_azimuth, gun_elevation } => {
                    let gun = vehicle.gun.as_ref().expect("validated");
                    pulses.push(gun.pulse(at, turret_azimuth, gun_elevation, &com));
                }
                Event::Blast { at, impulse, point, direction } => {
                    pulses.push(loads::blast::pulse(at, impulse, &point, &direction, &com));
                }
            }
        }
        let dt = settings.dt;
        let engine = vehicle.engine.map(|e| {
            let mount = Vector3::from(e.mount) - com;
            let omega = 2.0 * std::f64::consts::PI * e.firing_frequency();
            Engine {
                phase: StepPhase::new(omega, dt),
                force: e.force_amplitude,
                moment_per_phase: mount.cross(&Vector3::new(0.0, 0.0, e.force_amplitude))
                    + Vector3::new(e.moment_amplitude, 0.0, 0.0),
            }
        });
        let stations: Vec<_> =
            wheels.iter().map(|w| (w.station, w.pivot, w.theta_free, w.unsprung_mass)).collect();
        let mut road_wheels = RoadWheels::new(&stations, track, settings.shoe_excitation);
        for (i, w) in wheels.iter().enumerate() {
            road_wheels.set_envelope(i, w.envelope, envelopes[w.envelope].grid());
        }
        Ok(Model {
            wheels,
            road_wheels,
            lanes: LaneBackend::fastest(),
            hull_wheels,
            hull_mass,
            horizontal_mass: hull_mass + unsprung,
            inv_masses: Vector3::new(
                1.0 / (hull_mass + unsprung),
                1.0 / (hull_mass + unsprung),
                1.0 / hull_mass,
            ),
            inertia,
            inertia_inv,
            track: vehicle.track,
            seat: Vector3::from(vehicle.driver_seat) - com,
            pulses,
            engine,
            drivetrain: Drivetrain::new(manoeuvre),
            envelopes: Arc::new(envelopes),
            belts: BeltLanes::new(belts),
            ground_run,
            has_top_runs: top_runs.iter().any(Option::is_some),
            top_runs,
            gun: vehicle.gun,
            stability: [std::f64::consts::FRAC_PI_2; 2],
            sin_stability: [1.0; 2],
            com,
        })
    }

    /// The top runs' modal coordinates at rest: each its static sag (zero without one).
    pub(super) fn top_runs_at_rest(&self) -> [[f64; TOP_RUN_MAX_MODES]; 2] {
        self.top_runs.each_ref().map(|run| run.as_ref().map_or([0.0; TOP_RUN_MAX_MODES], |r| r.rest))
    }

    /// Per side (left, right): the top run's string modes kept (0 without a free run) and each
    /// mode's mass ρL/2 (kg).
    pub(crate) fn top_run_modes(&self) -> [(usize, f64); 2] {
        self.top_runs
            .each_ref()
            .map(|run| run.as_ref().map_or((0, 0.0), |r| (r.modes, 0.5 * r.mass_per_length * r.length)))
    }

    pub fn n(&self) -> usize {
        self.wheels.len()
    }

    /// The ground (m) under road wheel `i` at path distance `s` as the pads see it, its rolling
    /// envelope less its rolling radius (and less the shoe-joint dip), and its slope (1): the
    /// scalar look-up, the same operations as the lanes'.
    #[inline(never)]
    pub(super) fn wheel_ground(&self, i: usize, s: f64) -> (f64, f64) {
        self.wheel_ground_and_dip(i, s).0
    }

    /// [`Self::wheel_ground`], and the shoe-joint dip in it and its slope (m, 1), which the ground
    /// run's anchors rise by.
    pub(super) fn wheel_ground_and_dip(&self, i: usize, s: f64) -> ((f64, f64), (f64, f64)) {
        let wc = &self.wheels[i];
        let (height, slope) = self.envelopes[wc.envelope].at(s);
        let (dip, dip_slope) = self.road_wheels.joint_dip_of(i, s);
        ((height - wc.rolling_radius - dip, slope - dip_slope), (dip, dip_slope))
    }

    /// Arm angles from the state by the exact inverse of the arm geometry (trigonometric).
    pub fn exact_arms(&self, st: &State) -> Arms {
        let r = rotation(&st.quat);
        let (r31, r32, r33) = (r[(2, 0)], r[(2, 1)], r[(2, 2)]);
        let mut arms = Arms { theta: [0.0; MAX_WHEELS], cos: [1.0; MAX_WHEELS], sin: [0.0; MAX_WHEELS] };
        let rho = (r31 * r31 + r33 * r33).sqrt();
        let phi = r31.atan2(r33);
        for (i, w) in self.wheels.iter().enumerate() {
            let p = w.pivot;
            let h = st.wheel_z[i] - st.pos.z - (r31 * p.x + r32 * p.y + r33 * p.z);
            let x = (-h / (w.station.arm_length * rho)).clamp(-1.0, 1.0);
            let theta = x.asin() - phi;
            let (s, c) = theta.sin_cos();
            arms.theta[i] = theta;
            arms.cos[i] = c;
            arms.sin[i] = s;
        }
        arms
    }
}

/// Sets each road wheel's free arm angle (where its torsion bar is untwisted) from its preload:
/// as given, or the least-squares load distribution that holds a hull of `weight` (N) level,
/// less what the belt's preload tension already puts on each arm.
fn fit_free_arm_angles(
    wheels: &mut [WheelConst],
    belts: &[BeltSide; 2],
    weight: f64,
    stations_per_side: usize,
) -> Result<(), VehicleError> {
    let centre = WheelConst::static_centre;
    let n = wheels.len() as f64;
    let (mx, my) = wheels.iter().fold((0.0, 0.0), |a, w| (a.0 + centre(w).x / n, a.1 + centre(w).y / n));
    let (mut sxx, mut sxy, mut syy, mut sx, mut sy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for w in wheels.iter() {
        let c = centre(w);
        sxx += (c.x - mx) * c.x;
        sxy += (c.y - my) * c.x;
        syy += (c.y - my) * c.y;
        sx += c.x;
        sy += c.y;
    }
    // [sxx sxy; sxy' syy][a b] = -(W/n)[sx sy]; Σ(x−x̄)y = Σ(y−ȳ)x
    let det = sxx * syy - sxy * sxy;
    let (a, b) = if det.abs() > 1e-12 {
        let rx = -weight / n * sx;
        let ry = -weight / n * sy;
        ((rx * syy - sxy * ry) / det, (sxx * ry - sxy * rx) / det)
    } else {
        (0.0, 0.0)
    };
    let mut belt_torque = [0.0; MAX_WHEELS];
    for belt in belts {
        let (cos, sin): (Vec<f64>, Vec<f64>) = wheels[belt.first_wheel..belt.first_wheel + belt.wheels]
            .iter()
            .map(|w| (w.station.static_arm_angle.cos(), w.station.static_arm_angle.sin()))
            .unzip();
        let mut gradient = [0.0; MAX_STATIONS_PER_SIDE];
        belt.stretch(&cos, &sin, [0.0; 2], &mut gradient);
        for i in 0..belt.wheels {
            belt_torque[belt.first_wheel + i] = -belt.design_tension * gradient[i];
        }
    }
    for (i, w) in wheels.iter_mut().enumerate() {
        let s = w.station;
        let lever = s.arm_length * s.static_arm_angle.cos();
        let preload = match s.preload {
            Some(p) => p,
            None => {
                let c = centre(w);
                let load = weight / n + a * (c.x - mx) + b * (c.y - my);
                if load <= 0.0 {
                    return Err(VehicleError::param(
                        format!("stations[{}]", i % stations_per_side),
                        "the centre of mass lies outside the road-wheel stations: no level stance",
                    ));
                }
                load * lever - belt_torque[i]
            }
        };
        w.theta_free = s.static_arm_angle + preload / s.torsion_stiffness;
    }
    Ok(())
}

/// `(first(), [each(0), .. each(count - 1)])`, shared out with a thread of its own where the
/// machine has another core: building a run's ground-run peak tables (`first`, the longest) and its
/// rolling envelopes (`each`), while nothing else runs yet. This thread starts with `first`, the
/// other with the envelopes, and whichever is free takes the next envelope, so the two finish
/// together whatever the vehicle. All are pure, so the results do not depend on where they ran.
fn shared_out<A, T: Send + Sync>(
    first: impl FnOnce() -> A,
    each: impl Fn(usize) -> T + Sync,
    count: usize,
) -> (A, Vec<T>) {
    if count == 0 || std::thread::available_parallelism().map_or(1, |n| n.get()) < 2 {
        return (first(), (0..count).map(each).collect());
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let made: Vec<std::sync::OnceLock<T>> = (0..count).map(|_| std::sync::OnceLock::new()).collect();
    let take_the_rest = || loop {
        let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let Some(slot) = made.get(k) else { break };
        let _ = slot.set(each(k));
    };
    let a = std::thread::scope(|scope| {
        let other = scope.spawn(take_the_rest);
        let a = first();
        take_the_rest();
        other.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        a
    });
    (a, made.into_iter().map(|slot| slot.into_inner().expect("every index was taken")).collect())
}
