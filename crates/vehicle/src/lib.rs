//! The tracked-vehicle ride model: a 6-DOF hull on trailing-arm road-wheel stations driving over
//! a two-track terrain profile, loaded by its own weight, the driving force, gun recoil, blasts and
//! engine vibration; with the driver's-seat signals, modal analysis and presets.
//!
//! This is the "improved model" the paper's conclusion asks for; the paper's hull on three
//! perpendicular springs (crate `oscillator`) is its simplest limit (docs/vehicle-model.md).
//!
//! **For:** ride and shock at the driver's seat over known ground, at 1 ms steps and thousands of
//! times faster than real time, for comfort metrics and motion-platform cueing downstream.
//! **Not for:** soft-soil mobility (no sinkage or shear), track dynamics (no individual shoes,
//! tension waves or sprocket engagement), handling at the limit (skid steering is a lateral
//! damper plus a yaw controller), or structural loads inside the hull. It does no I/O.
//!
//! # API (stable; additions only)
//!
//! - [`presets::by_name`]`(&str) -> Option<VehicleParams>`, [`presets::NAMES`] (`"m113"`, `"mbt"`).
//! - [`VehicleParams`] `{ name, hull: `[`HullParams`]` { mass, inertia, com }, driver_seat,
//!   track: `[`TrackParams`]`, stations: Vec<`[`RoadWheelStationParams`]`>, right_side_x_offset,
//!   front_wheel, rear_wheel: `[`HullWheelParams`]`, gun: Option<`[`GunParams`]`>,
//!   engine: Option<`[`EngineParams`]`> }`, all fields public (override e.g. `hull.mass`), and
//!   [`VehicleParams::validate`] naming the bad field.
//! - Vehicle files: [`vehicle_file::from_toml`]`(name, text) -> Result<VehicleParams>` (every
//!   field a key, the `Option`s left out when absent; errors name file, line and key) and
//!   [`vehicle_file::to_toml`]`(&VehicleParams) -> String`, which round-trips bit for bit. The
//!   presets are such files compiled in ([`presets::source`]).
//! - [`Manoeuvre`] `{ speed: `[`SpeedProfile`]` (Constant(m/s) | Points(Vec<(t, v)>)),
//!   max_acceleration, max_deceleration, curvature: Vec<(s, κ)> }`, [`Manoeuvre::constant`].
//! - [`Event`]`::Fire { at, turret_azimuth, gun_elevation }`,
//!   [`Event`]`::Blast { at, impulse, point, direction }` (hull frame).
//! - [`Simulation::new`]`(vehicle, terrain::Profile, manoeuvre, events, dt)` (static equilibrium
//!   at s = 0), [`Simulation::step`], [`Simulation::time`], [`Simulation::sample`] → [`Sample`]
//!   (`t, s, speed, hull_x, hull_y, hull_z, roll, pitch, yaw, driver_ax, driver_ay, driver_az,
//!   driver_wx, driver_wy, driver_wz, hull_alpha_x, hull_alpha_y, hull_alpha_z, traction`),
//!   [`Simulation::wheel_count`], [`Simulation::wheel`]`(i)` → [`WheelSample`]
//!   `{ travel, force, ground_force, in_contact }`, [`Simulation::energy`],
//!   [`Simulation::ground_force`], [`Simulation::with_integrator`].
//! - Run-time inputs (a driving simulator's controls): [`Simulation::set_driver`]`(`[`DriverInput`]
//!   `{ throttle, brake, steering })` replaces the manoeuvre's speed profile and path,
//!   [`Simulation::fire`]`(turret_azimuth, gun_elevation)` fires the gun now (see [`driver`]).
//!   [`Simulation::release_driver`] hands the driving back to the manoeuvre, and
//!   [`Simulation::set_speed_command`]`(Option<m/s>)` replaces the speed profile's target.
//! - [`modes::analyse`]`(&VehicleParams, speed_mps) -> Result<Vec<Mode>>`, [`Mode`]
//!   `{ motion: `[`Motion`]`, natural_frequency_hz, damped_frequency_hz, damping_ratio,
//!   decrement, log_decrement, participation }`; `Motion::as_str()` gives `"bounce"`, `"pitch"`,
//!   `"roll"`, `"wheel_hop"`, `"surge"`, `"sway"`, `"yaw"`, `"top_run"`.
//!
//! Units SI; frames x forward, y left, z up; roll, pitch, yaw Z-Y-X (positive pitch = nose down).
//! `driver_a*` is the specific force at the seat in the hull frame (a hull at rest reads
//! `driver_az = 9.81`) including α×r and ω×(ω×r); `driver_w*` the hull's angular velocity in the
//! hull frame. Wheels are numbered left track front to rear, then right track front to rear.
//!
//! # Example
//!
//! ```
//! use vehicle::{presets, Manoeuvre, Simulation};
//!
//! let mbt = presets::by_name("mbt").unwrap();
//! let ground = terrain::Profile::flat(mbt.track.gauge, 100.0);
//! let mut sim = Simulation::new(mbt, ground, Manoeuvre::constant(5.0), Vec::new(), 1e-3).unwrap();
//! for _ in 0..200 {
//!     sim.step().unwrap();
//! }
//! let seat = sim.sample();
//! assert!((seat.driver_az - 9.81).abs() < 0.05); // level ground, steady speed
//! assert!((seat.s - 1.0).abs() < 0.01);
//! ```

pub mod driver;
pub mod drivetrain;
pub mod error;
pub mod hull;
pub mod loads;
pub mod manoeuvre;
pub mod modes;
pub mod params;
pub mod presets;
pub mod running_gear;
pub mod simulation;
pub mod study;
pub mod vehicle_file;

pub use driver::DriverInput;
pub use error::{VehicleError, MAX_EXTENT, MAX_ROLLING_RADIUS};
pub use hull::HullParams;
pub use loads::{EngineParams, GunParams};
pub use manoeuvre::{Event, Manoeuvre, SpeedProfile};
pub use modes::{Mode, Motion};
pub use params::{VehicleParams, GRAVITY, MAX_STATIONS_PER_SIDE, MAX_WHEELS};
pub use running_gear::{
    DamperParams, HullWheelParams, RoadWheelStationParams, SprocketParams, StopParams, TensionerParams,
    TrackEnd, TrackParams,
};
pub use simulation::{
    BeltsAtRest, Integrator, Sample, Simulation, StepSettings, WheelSample, MAX_STEP, MIN_STEP,
};
