//! Done-when properties of issue 6, with expectations independent of the code under test.

use motion::fidelity::delivered_signals;
use motion::presets::{self, PLATFORM_NAMES};
use motion::washout::{Washout, WashoutParams};
use motion::{Cueing, LimiterParams, Pose};
use proptest::prelude::*;

const G: f64 = 9.80665;

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, .. ProptestConfig::default() })]

    /// FK(IK(q)) = q over the workspace (poses inside the published limits and the stroke).
    #[test]
    fn forward_kinematics_inverts_inverse_kinematics(u in proptest::array::uniform6(-0.6f64..0.6)) {
        for name in PLATFORM_NAMES {
            let p = presets::platform(name).unwrap();
            let q: [f64; 6] = std::array::from_fn(|i| {
                if u[i] >= 0.0 { u[i] * p.limits.excursion_max[i] } else { -u[i] * p.limits.excursion_min[i] }
            });
            let pose = Pose::from_array(q);
            prop_assume!(p.hexapod.is_reachable(&pose, 0.0));
            let legs = p.hexapod.inverse(&pose);
            let back = p.hexapod.forward(&legs).unwrap().to_array();
            for i in 0..6 {
                prop_assert!((back[i] - q[i]).abs() < 1e-9, "{name}: dof {i}: {} vs {}", back[i], q[i]);
            }
        }
    }

}

proptest! {
    // Cheap (a few ms a case in the dev profile), so many cases.
    #![proptest_config(ProptestConfig { cases: 512, .. ProptestConfig::default() })]

    /// Whatever the input, the command stays inside the excursion, stroke, joint-angle,
    /// velocity and acceleration limits, and the last-resort pull-back never fires.
    #[test]
    fn nothing_ever_exceeds_a_limit(
        levels in proptest::collection::vec((proptest::array::uniform3(-30.0f64..30.0), proptest::array::uniform3(-3.0f64..3.0), 1usize..80), 1..12),
        rate in prop_oneof![Just(100.0), Just(1000.0)],
        gain in 0.3f64..2.0,
    ) {
        let platform = presets::default_platform();
        let mut washout = WashoutParams::default();
        for c in [&mut washout.translational.surge, &mut washout.translational.sway, &mut washout.translational.heave,
                  &mut washout.rotational.roll, &mut washout.rotational.pitch, &mut washout.rotational.yaw] {
            c.gain = gain;
            c.input_limit *= 3.0;
        }
        let dt = 1.0 / rate;
        let mut cueing = Cueing::new(&platform, washout, LimiterParams::default(), dt).unwrap();
        let lim = platform.limits;
        let hp = *platform.hexapod.params();
        let (mut prev, mut prev_v) = ([0.0; 6], [0.0; 6]);
        let tol = 1e-9;
        for (f_dev, w, count) in levels {
            for _ in 0..count * (rate as usize / 100) {
                let cmd = cueing.step([f_dev[0], f_dev[1], G + f_dev[2]], w);
                let q = cmd.pose.to_array();
                for i in 0..6 {
                    prop_assert!((lim.excursion_min[i] - tol..=lim.excursion_max[i] + tol).contains(&q[i]), "excursion dof {i}: {}", q[i]);
                    let v = (q[i] - prev[i]) / dt;
                    prop_assert!(v.abs() <= lim.velocity[i] * (1.0 + 1e-9) + tol, "velocity dof {i}: {v}");
                    let a = (v - prev_v[i]) / dt;
                    prop_assert!((lim.acceleration_min[i] * (1.0 + 1e-6) - 1e-6..=lim.acceleration_max[i] * (1.0 + 1e-6) + 1e-6).contains(&a),
                        "acceleration dof {i}: {a} ({:?}, pose {:?})", cmd.limited, cmd.pose);
                    prev_v[i] = v;
                }
                prev = q;
                for l in cmd.legs {
                    prop_assert!((hp.leg_min - tol..=hp.leg_max + tol).contains(&l), "leg {l}");
                }
                let check = platform.hexapod.check_pose(&cmd.pose, 0.0);
                prop_assert!(check.legs == cmd.legs, "legs {:?} vs IK {:?}", cmd.legs, check.legs);
                for k in 0..6 {
                    prop_assert!(check.base_joint_angles[k] <= hp.max_base_joint_angle + tol);
                    prop_assert!(check.platform_joint_angles[k] <= hp.max_platform_joint_angle + tol);
                }
                prop_assert!(!cmd.limited.stroke_override, "pull-back at {:?}", cmd.pose);
            }
        }
    }
}

/// A sustained surge acceleration washes out to zero displacement while tilt delivers the
/// sustained specific force (−g·sin θ = gain·a), never faster than the tilt rate limit.
#[test]
fn sustained_surge_is_carried_by_tilt() {
    let platform = presets::default_platform();
    let washout = WashoutParams::default();
    let dt = 0.01;
    let mut cueing = Cueing::new(&platform, washout, LimiterParams::default(), dt).unwrap();
    let a = 1.5;
    let mut poses = Vec::new();
    for _ in 0..(90.0 / dt) as usize {
        poses.push(cueing.step([a, 0.0, G], [0.0; 3]).pose);
    }
    let last = *poses.last().unwrap();
    let sustained = washout.translational.surge.gain * a;
    assert!(last.surge.abs() < 1e-3, "surge {}", last.surge);
    assert!(last.heave.abs() < 1e-3, "heave {}", last.heave);
    assert!((last.pitch + (sustained / G).asin()).abs() < 1e-4, "pitch {}", last.pitch);
    let (f, _) = delivered_signals(&poses, dt, G);
    let fx_end = f[0][poses.len() - 2];
    assert!((fx_end - sustained).abs() < 1e-3, "delivered fx {fx_end} vs {sustained}");
    let rate_limit = washout.tilt.rate_limit;
    for pair in poses.windows(2) {
        let rate = (pair[1].pitch - pair[0].pitch).abs() / dt;
        assert!(rate <= rate_limit * (1.0 + 1e-9), "tilt rate {} deg/s", rate.to_degrees());
    }
    // And the onset is cued at once by the translational channel: the platform moves forward.
    assert!(poses[20].surge > 0.0);
}

/// Final value theorem: for step inputs the high-passed channels return to neutral
/// (s·P(s)/s → P(0) = 0 for P = s/(s²+2ζωs+ω²) and s/((s²+2ζωs+ω²)(s+ω_b))).
#[test]
fn washout_step_responses_return_to_neutral() {
    let mut params = WashoutParams::default();
    params.tilt.max_angle = 0.0; // isolate the high-pass channels
    let mut w = Washout::new(params, 0.01).unwrap();
    let mut out = w.step([0.0; 3], [0.0; 3], [0.0; 3]);
    let mut peak: f64 = 0.0;
    for _ in 0..20_000 {
        out = w.step([0.0, 1.0, G + 2.0], [0.2, -0.1, 0.3], [0.0; 3]);
        peak = peak.max(out.pose.heave.abs());
    }
    assert!(peak > 1e-3, "the step moved the platform");
    for (i, v) in out.pose.to_array().iter().enumerate() {
        assert!(v.abs() < 1e-9, "dof {i}: {v}");
    }
}

/// The published single-axis limits of the preset are what the limiter enforces: a huge
/// sustained demand on one axis ends inside, and close to, the limit.
#[test]
fn limits_are_approached_smoothly() {
    let platform = presets::default_platform();
    let mut washout = WashoutParams::default();
    washout.rotational.yaw.gain = 5.0;
    let mut cueing = Cueing::new(&platform, washout, LimiterParams::default(), 0.001).unwrap();
    let mut max_yaw: f64 = 0.0;
    for _ in 0..2000 {
        max_yaw = max_yaw.max(cueing.step([0.0, 0.0, G], [0.0, 0.0, 0.6]).pose.yaw);
    }
    assert!(max_yaw < platform.limits.excursion_max[5]);
    assert!(max_yaw > 0.7 * platform.limits.excursion_max[5], "{max_yaw}");
    assert!(cueing.limit_counts().excursion > 0);
}
