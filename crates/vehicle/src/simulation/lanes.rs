//! The road-wheel passes as [`numerics::lanes::LaneWork`]: written once over the lane backends,
//! run on the one [`LaneBackend`] picks.

use numerics::lanes::Lanes;
pub(super) use numerics::lanes::{LaneBackend, LaneWork};

use crate::params::MAX_WHEELS;
use crate::running_gear::road_wheels::RoadWheels;

/// [`RoadWheels::advance`] as [`LaneWork`]: one semi-implicit Euler step of the wheels' heights.
pub(super) struct AdvanceWheels<'a> {
    pub(super) wheels: &'a RoadWheels,
    pub(super) dt: f64,
    pub(super) az: &'a [f64; MAX_WHEELS],
    pub(super) z: &'a mut [f64; MAX_WHEELS],
    pub(super) vz: &'a mut [f64; MAX_WHEELS],
}

impl LaneWork for AdvanceWheels<'_> {
    type Output = ();
    #[inline(always)]
    fn run<V: Lanes>(self, token: V::Token) {
        self.wheels.advance::<V>(token, self.dt, self.az, self.z, self.vz)
    }
}

#[cfg(test)]
mod tests {
    use super::LaneBackend;
    use crate::simulation::test_runs::rough_run;
    use crate::simulation::Simulation;

    /// The road-wheel passes give the same bits on every lane backend (portable, SSE2, and AVX
    /// where the test machine has it), so a run reproduces on any processor.
    #[test]
    fn every_lane_backend_gives_the_same_bits() {
        let backends = LaneBackend::all();
        for vehicle in [crate::presets::mbt(), crate::presets::m113()] {
            let mut runs: Vec<_> = backends.iter().map(|&lanes| rough_run(vehicle.clone(), lanes)).collect();
            for _ in 0..2000 {
                runs.iter_mut().for_each(|run| run.step().unwrap());
            }
            let (first, rest) = runs.split_first().unwrap();
            for (run, backend) in rest.iter().zip(&backends[1..]) {
                let bits = |sim: &Simulation| sim.state.as_vector().map(f64::to_bits);
                assert_eq!(bits(first), bits(run), "{backend:?}");
                assert_eq!(
                    first.rates.ground_force.map(f64::to_bits),
                    run.rates.ground_force.map(f64::to_bits),
                    "{backend:?}"
                );
            }
        }
    }

    /// Lanes past the last road wheel (the m113 has 10 of 12 in three lane groups) carry no
    /// force, even over rough ground with wheels hitting their stops.
    #[test]
    fn lanes_past_the_last_wheel_stay_empty() {
        let mut sim = rough_run(crate::presets::m113(), LaneBackend::fastest());
        let n = sim.wheel_count();
        assert_eq!(n, 10);
        for _ in 0..2000 {
            sim.step().unwrap();
            let on_wheel = &sim.rates.wheel_pass.on_wheel;
            assert!(sim.rates.ground_force[n..].iter().chain(&on_wheel[n..]).all(|&f| f == 0.0));
        }
        assert!(sim.rates.ground_force[..n].iter().any(|&f| f > 0.0));
    }
}
