//! The one-evaluation scheme at the default 1 ms step against RK4 at a fifth of it: seat RMS and
//! peaks over rough ground, a ditch and a shot agree within the tolerances stated in
//! docs/step-size-study.md (RMS 2 %, peaks 5 %), with the ditch's wall spike held to them as that
//! page says: on average over where its kink falls within a step at 1 ms, and at every such place
//! at 0.25 ms.

mod common;

use vehicle::study::{seat_statistics, SeatStatistics};
use vehicle::{presets, Integrator};

/// Shifts of the ditch within one step's travel at 1 ms: the wall's kink falls at 64 places
/// within a step, enough for the average over them to be the average over every place (5.45, 5.21,
/// 5.07, 4.99 and 4.96 % over 8, 16, 32, 64 and 128 places; docs/step-size-study.md).
const PLACES_IN_A_STEP: usize = 64;

#[test]
fn semi_implicit_euler_at_1_ms_matches_rk4_at_0_2_ms() {
    let v = presets::mbt();
    let (speed, duration, fire_at) = (30.0 / 3.6, 2.5, 0.8);
    let relative = |f: f64, r: f64| (f - r) / r;
    let mut spike_errors = Vec::new();
    for k in 0..PLACES_IN_A_STEP {
        let ditch_at = 12.0 + k as f64 * speed * 1e-3 / PLACES_IN_A_STEP as f64;
        let ground = common::rough_road(v.track.gauge, 60.0, 1024e-6, Some(ditch_at));
        let run = |integrator, dt| -> SeatStatistics {
            seat_statistics(&v, &ground, speed, duration, fire_at, integrator, dt).unwrap()
        };
        let fast = run(Integrator::SemiImplicitEuler, 1e-3);
        let fine = run(Integrator::SemiImplicitEuler, 2.5e-4);
        let reference = run(Integrator::Rk4, 2e-4);
        for a in 0..3 {
            let axis = ["x", "y", "z"][a];
            let (f, r) = (fast.rms[a], reference.rms[a]);
            assert!(
                relative(f, r).abs() < 0.02,
                "ditch at {ditch_at} m: RMS driver_a{axis}: {f} vs reference {r}"
            );
            let (f, r) = (fine.peak[a], reference.peak[a]);
            assert!(
                relative(f, r).abs() < 0.05,
                "ditch at {ditch_at} m: peak driver_a{axis} at 0.25 ms: {f} vs reference {r}"
            );
        }
        for a in 0..2 {
            let (f, r) = (fast.peak[a], reference.peak[a]);
            assert!(relative(f, r).abs() < 0.05, "ditch at {ditch_at} m: peak {a}: {f} vs reference {r}");
            let (f, r) = (fast.rate_rms[a], reference.rate_rms[a]);
            assert!(relative(f, r).abs() < 0.02, "ditch at {ditch_at} m: RMS rate {a}: {f} vs reference {r}");
        }
        spike_errors.push(relative(fast.peak[2], reference.peak[2]));
    }
    let mean = spike_errors.iter().sum::<f64>() / spike_errors.len() as f64;
    assert!(mean.abs() < 0.05, "the ditch's spike at 1 ms, over where it falls in a step: {spike_errors:?}");
}
