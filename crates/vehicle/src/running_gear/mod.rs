//! Running gear: road-wheel stations (trailing arm, torsion bar, damper, stops), the track's
//! contact with the ground (pad stiffness, bridging, lift-off), and the idler and sprocket that
//! touch the ground when the hull pitches.

pub mod idler;
pub mod road_wheel_station;
pub(crate) mod road_wheels;
pub mod track_contact;

pub use idler::HullWheelParams;
pub use road_wheel_station::{DamperParams, RoadWheelStationParams, StopParams};
pub use track_contact::TrackParams;
