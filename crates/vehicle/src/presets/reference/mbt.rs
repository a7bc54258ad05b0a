//! A generic main battle tank of about 46 t with 6 road wheels a side. Hull frame origin at the
//! centre of mass at design ride height. Derivations in docs/vehicle-presets.md.

use crate::hull::HullParams;
use crate::loads::{EngineParams, GunParams};
use crate::running_gear::{
    DamperParams, HullWheelParams, RoadWheelStationParams, SprocketParams, StopParams, TensionerParams,
    TrackEnd, TrackParams,
};
use crate::VehicleParams;

const COMBAT_MASS: f64 = 46_000.0;
/// kg, a dual road wheel with its hub, and its trailing arm.
const WHEEL_MASS: f64 = 150.0;
const ARM_MASS: f64 = 120.0;
/// kg, idler and sprocket (each side).
const IDLER_MASS: f64 = 150.0;
const SPROCKET_MASS: f64 = 200.0;
/// m and kg, a double-pin shoe of the M60 class (T142: 6.94 in pitch), and shoes per side.
const SHOE_PITCH: f64 = 0.1763;
const SHOE_MASS: f64 = 36.0;
const SHOES: u32 = 79;
const HULL_LENGTH: f64 = 6.9;
const HULL_WIDTH: f64 = 3.6;
const HULL_HEIGHT: f64 = 2.2;

/// N·m/rad, a solid steel torsion bar: G·π·d⁴/(32·length), d = 63 mm, length 2.2 m, G = 79.3 GPa.
fn torsion_bar_stiffness() -> f64 {
    let d: f64 = 0.063;
    79.3e9 * std::f64::consts::PI * d.powi(4) / 32.0 / 2.2
}

/// The generic 46 t main battle tank.
pub fn mbt() -> VehicleParams {
    let station_x = [2.0, 1.2, 0.4, -0.4, -1.2, -2.0];
    let has_damper = [true, true, false, false, true, true];
    let stations = station_x
        .iter()
        .zip(has_damper)
        .map(|(&x, damper)| RoadWheelStationParams {
            pivot_x: x,
            pivot_z: -0.574,
            arm_length: 0.45,
            static_arm_angle: 0.45,
            torsion_stiffness: torsion_bar_stiffness(),
            torsion_damping: 5e2,
            preload: None,
            damper: damper.then_some(DamperParams {
                bump: 28_600.0,
                rebound: 28_600.0,
                blow_off_velocity: 0.254,
                blow_off_ratio: 0.25,
            }),
            bump_stop: StopParams { clearance: 0.25, stiffness: 2e6, progressive: 2e8 },
            rebound_stop: StopParams { clearance: 0.15, stiffness: 2e6, progressive: 2e8 },
            wheel_mass: WHEEL_MASS,
            arm_mass: ARM_MASS,
            wheel_radius: 0.33,
        })
        .collect();
    let hull_mass = COMBAT_MASS
        - 12.0 * (WHEEL_MASS + ARM_MASS)
        - 2.0 * (IDLER_MASS + SPROCKET_MASS)
        - 2.0 * SHOES as f64 * SHOE_MASS;
    let box_inertia = |a: f64, b: f64| hull_mass * (a * a + b * b) / 12.0;
    VehicleParams {
        name: "mbt".into(),
        hull: HullParams {
            mass: hull_mass,
            inertia: [
                [box_inertia(HULL_WIDTH, HULL_HEIGHT), 0.0, 0.0],
                [0.0, box_inertia(HULL_LENGTH, HULL_HEIGHT), 0.0],
                [0.0, 0.0, box_inertia(HULL_LENGTH, HULL_WIDTH)],
            ],
            com: [0.0, 0.0, 0.0],
        },
        driver_seat: [2.3, 0.4, -0.2],
        track: TrackParams {
            gauge: 2.9,
            pad_stiffness: 3e6,
            pad_damping: 6e3,
            traction_coefficient: 0.7,
            side_slip_damping: 20.0 * COMBAT_MASS,
            shoe_pitch: SHOE_PITCH,
            shoe_mass: SHOE_MASS,
            shoe_count: SHOES,
            shoe_thickness: 0.07,
            shoe_joint_gap: 0.04,
            longitudinal_stiffness: 2e8,
        },
        stations,
        right_side_x_offset: 0.0,
        front_wheel: HullWheelParams { x: 2.9, z: -0.55, radius: 0.30, mass: IDLER_MASS },
        rear_wheel: HullWheelParams {
            x: -2.95,
            z: -0.42,
            radius: SHOE_PITCH / (2.0 * (std::f64::consts::PI / 12.0).sin()),
            mass: SPROCKET_MASS,
        },
        sprocket: SprocketParams { end: TrackEnd::Rear, teeth: 12 },
        tensioner: TensionerParams {
            stiffness: 2e6,
            damping: 3e4,
            preload: 6e4,
            right_preload: None,
            axis: [1.0, 0.0],
        },
        // its top run rests on support rollers
        top_run: None,
        gun: Some(GunParams {
            turret_axis: [0.3, 0.0, 0.8],
            trunnion_offset: [0.7, 0.0, 0.0],
            projectile_mass: 7.3,
            charge_mass: 8.1,
            muzzle_velocity: 1650.0,
            gas_velocity_factor: 1.5,
            recoil_mass: 3100.0,
            recoil_stroke: 0.34,
        }),
        engine: Some(EngineParams {
            mount: [-2.0, 0.0, -0.2],
            rpm: 2000.0,
            cylinders: 12,
            strokes: 4,
            force_amplitude: 1000.0,
            moment_amplitude: 2000.0,
        }),
    }
}
