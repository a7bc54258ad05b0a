//! Runs the simulation's own tests share: rough ground on a chosen lane backend, and every
//! backend the test machine has.

use super::lanes::LaneBackend;
use super::Simulation;
use crate::manoeuvre::Manoeuvre;
use crate::params::VehicleParams;

/// `vehicle` at 10 m/s over two superposed sines (±13 cm), on the lane backend given.
pub(super) fn rough_run(vehicle: VehicleParams, lanes: LaneBackend) -> Simulation {
    let n = 4000;
    let z: Vec<f64> =
        (0..n).map(|i| 0.08 * (i as f64 * 0.05 * 1.7).sin() + 0.05 * (i as f64 * 0.05 * 4.3).cos()).collect();
    let track = terrain::TrackProfile::new(0.0, 0.05, z);
    let ground = terrain::Profile { gauge: vehicle.track.gauge, left: track.clone(), right: track };
    let mut sim = Simulation::new(vehicle, ground, Manoeuvre::constant(10.0), Vec::new(), 1e-3).unwrap();
    sim.model.lanes = lanes;
    sim
}
