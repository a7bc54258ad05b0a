//! Running gear: road-wheel stations (trailing arm, torsion bar, damper, stops), the track (its
//! contact with the ground on the rolling envelope, the tensioned belt, the shoes' pitch
//! excitation, the ground run bent over what stands between the wheels, the free top run's string modes and its rest on the road wheels), the idler on its
//! tensioner and the drive sprocket.

pub(crate) mod belt_lanes;
pub(crate) mod grid_lanes;
pub(crate) mod ground_run;
pub mod idler;
pub mod road_wheel_station;
pub(crate) mod road_wheels;
pub mod shoes;
pub mod sprocket;
pub mod tensioner;
pub mod top_run;
pub(crate) mod top_run_wheels;
pub(crate) mod track_belt;
pub mod track_contact;

pub use idler::HullWheelParams;
pub use road_wheel_station::{DamperParams, RoadWheelStationParams, StopParams};
pub use sprocket::{SprocketParams, TrackEnd};
pub use tensioner::TensionerParams;
pub use top_run::TopRunParams;
pub use track_contact::TrackParams;
