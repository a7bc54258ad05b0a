//! The M113 armoured personnel carrier, from Project Chrono's public M113 model (BSD licence;
//! src/chrono_models/vehicle/m113/). Hull frame: Chrono's, origin at the front sprocket centre.

use crate::hull::HullParams;
use crate::loads::EngineParams;
use crate::running_gear::{
    DamperParams, HullWheelParams, RoadWheelStationParams, SprocketParams, StopParams, TensionerParams,
    TopRunParams, TrackEnd, TrackParams,
};
use crate::VehicleParams;

const ARM_MASS: f64 = 75.26;
const ROAD_WHEEL_MASS: f64 = 35.56;
const IDLER_MASS: f64 = 25.76;
const SPROCKET_MASS: f64 = 27.68;
const SHOE_MASS: f64 = 18.02;
const CHASSIS_MASS: f64 = 7819.24;

/// The M113 (5 road wheels a side, wheel radius 0.305 m, 63 single-pin shoes a side, ≈ 11.3 t).
pub fn m113() -> VehicleParams {
    let station_x = [-0.655, -1.322, -1.989, -2.656, -3.322];
    // Chrono puts linear shocks on stations 1, 2 and 5.
    let has_shock = [true, true, false, false, true];
    let stations = station_x
        .iter()
        .zip(has_shock)
        .map(|(&x, shock)| RoadWheelStationParams {
            // Chrono's suspension location is the wheel centre at design; the arm's chassis
            // joint sits (0.288, 0.134) from it
            pivot_x: x + 0.288,
            pivot_z: -0.215 + 0.134,
            // Chrono's arm length, not 1/π
            #[allow(clippy::approx_constant)]
            arm_length: 0.318,
            static_arm_angle: 0.134f64.atan2(0.288),
            torsion_stiffness: 2.5e4,
            torsion_damping: 5e2,
            preload: Some(1e4),
            damper: shock.then_some(DamperParams {
                bump: 1e2,
                rebound: 1e2,
                blow_off_velocity: 10.0,
                blow_off_ratio: 1.0,
            }),
            bump_stop: StopParams { clearance: 0.12, stiffness: 1e6, progressive: 1e8 },
            rebound_stop: StopParams { clearance: 0.25, stiffness: 1e6, progressive: 1e8 },
            wheel_mass: ROAD_WHEEL_MASS,
            arm_mass: ARM_MASS,
            wheel_radius: 0.305,
        })
        .collect();
    let total = CHASSIS_MASS
        + 10.0 * (ROAD_WHEEL_MASS + ARM_MASS)
        + 2.0 * (IDLER_MASS + SPROCKET_MASS)
        + 2.0 * 63.0 * SHOE_MASS;
    VehicleParams {
        name: "m113".into(),
        hull: HullParams {
            mass: CHASSIS_MASS,
            inertia: [[13983.08, 0.0, 0.0], [0.0, 27287.61, 0.0], [0.0, 0.0, 28805.57]],
            com: [-2.006, 0.0, 0.406],
        },
        driver_seat: [0.0, 0.5, 1.2],
        track: TrackParams {
            gauge: 2.159,
            pad_stiffness: 1.5e6,
            pad_damping: 3e3,
            traction_coefficient: 0.7,
            side_slip_damping: 20.0 * total,
            shoe_pitch: 0.154,
            shoe_mass: SHOE_MASS,
            shoe_count: 63,
            shoe_thickness: 0.06,
            shoe_joint_gap: 0.154 - 0.10,
            longitudinal_stiffness: 1e9,
        },
        stations,
        right_side_x_offset: -0.085,
        front_wheel: HullWheelParams {
            x: 0.0,
            z: 0.0,
            radius: 0.154 / (2.0 * (std::f64::consts::PI / 10.0).sin()),
            mass: SPROCKET_MASS,
        },
        // the left idler where it rests: Chrono's idler location (−3.95, −0.12) is its carrier's
        // design place, with the tensioner 0.5 m long; the carrier slides along x, and at rest the
        // tensioner's law 2e4 − 1e6·(l − 0.75) N (below) pushes 183 kN at l = 0.587 m, so the
        // idler rests 0.087 m further back (the right one, at 136 kN, 0.047 m further still:
        // `VehicleParams::hull_wheels`)
        rear_wheel: HullWheelParams { x: -4.037, z: -0.12, radius: 0.255, mass: IDLER_MASS },
        sprocket: SprocketParams { end: TrackEnd::Front, teeth: 10 },
        // Chrono's tensioner force at rest on level ground: its law 2e4 − 1e6·(l − 0.75) N, fitted
        // at l = 0.5 m, less what the loop lets the idler back, the left track's 63 shoes to
        // 183.1 kN and the right track's 64 to 136.2 kN (measured in Chrono,
        // docs/scripts/chrono_m113/diagnostics)
        tensioner: TensionerParams {
            stiffness: 1e6,
            damping: 1.4e4,
            preload: 1.83e5,
            right_preload: Some(1.36e5),
            axis: [-1.0, 0.0],
        },
        // Chrono's M113 has no support rollers: its top run hangs free. Nine string modes reach
        // past 30 Hz (3.5 Hz apart); the damping ratio is the bound Chrono's spectra give
        // (half-power widths of its top-run peaks within the 0.24 Hz resolution: ζ ≤ 0.02)
        top_run: Some(TopRunParams { modes: 9, damping_ratio: 0.02 }),
        gun: None,
        engine: Some(EngineParams {
            mount: [-0.7, -0.5, 0.3],
            rpm: 2400.0,
            cylinders: 6,
            strokes: 2,
            force_amplitude: 500.0,
            moment_amplitude: 500.0,
        }),
    }
}
