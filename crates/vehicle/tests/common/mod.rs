//! Shared test vehicles and terrains.
#![allow(dead_code)]

use vehicle::*;

/// A symmetric test vehicle: three stations a side placed symmetrically about the centre of mass,
/// horizontal arms at design height, hull-fixed wheels well clear of the ground, and a track with
/// neither mass, thickness nor tension (so the suspension alone carries the hull), smooth shoes.
pub fn symmetric(torsion_stiffness: f64, damper: Option<DamperParams>) -> VehicleParams {
    let stations = [1.0, 0.0, -1.0]
        .iter()
        .map(|&x| RoadWheelStationParams {
            pivot_x: x + 0.4,
            pivot_z: -0.6,
            arm_length: 0.4,
            static_arm_angle: 0.0,
            torsion_stiffness,
            torsion_damping: 0.0,
            preload: None,
            damper,
            bump_stop: StopParams { clearance: 0.2, stiffness: 1e6, progressive: 0.0 },
            rebound_stop: StopParams { clearance: 0.2, stiffness: 1e6, progressive: 0.0 },
            wheel_mass: 50.0,
            arm_mass: 0.0,
            wheel_radius: 0.3,
        })
        .collect();
    VehicleParams {
        name: "symmetric".into(),
        hull: HullParams {
            mass: 10_000.0,
            inertia: [[8e3, 0.0, 0.0], [0.0, 2e4, 0.0], [0.0, 0.0, 2.2e4]],
            com: [0.0; 3],
        },
        driver_seat: [1.5, 0.4, 0.3],
        track: TrackParams {
            gauge: 2.4,
            pad_stiffness: 5e6,
            pad_damping: 0.0,
            traction_coefficient: 0.7,
            side_slip_damping: 2e5,
            shoe_pitch: 0.15,
            shoe_mass: 0.0,
            shoe_count: 80,
            shoe_thickness: 0.0,
            shoe_joint_gap: 0.0,
            longitudinal_stiffness: 1e9,
        },
        stations,
        right_side_x_offset: 0.0,
        front_wheel: HullWheelParams { x: 2.5, z: 0.0, radius: 0.3, mass: 0.0 },
        rear_wheel: HullWheelParams { x: -2.5, z: 0.0, radius: 0.3, mass: 0.0 },
        sprocket: SprocketParams { end: TrackEnd::Front, teeth: 10 },
        // a tensioner that holds no tension: the belt adds nothing
        tensioner: TensionerParams {
            stiffness: 1e-6,
            damping: 0.0,
            preload: 0.0,
            right_preload: None,
            axis: [-1.0, 0.0],
        },
        gun: None,
        top_run: None,
        engine: None,
    }
}

/// Both track lines with the same elevation function, sampled every `ds` over [s0, s1].
pub fn profile(gauge: f64, s0: f64, s1: f64, ds: f64, z: impl Fn(f64) -> f64) -> terrain::Profile {
    let n = ((s1 - s0) / ds).round() as usize + 1;
    let samples: Vec<f64> = (0..n).map(|i| z(s0 + i as f64 * ds)).collect();
    let track = terrain::TrackProfile::new(s0, ds, samples);
    terrain::Profile { gauge, left: track.clone(), right: track }
}

/// A deterministic rough road: a sum of sines whose amplitudes follow the ISO 8608 displacement
/// PSD G(n) = G0 (n/n0)^-2 (class given by G0 in m³; class D: 1024e-6), with left and right
/// phases different, plus an optional ditch.
pub fn rough_road(gauge: f64, length: f64, g0: f64, ditch_at: Option<f64>) -> terrain::Profile {
    let ds = 0.05;
    let n = (length / ds) as usize + 1;
    let waves = 200;
    let (n_lo, n_hi): (f64, f64) = (0.011, 2.83);
    let mut seed: u64 = 0x9E3779B97F4A7C15;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut comps = Vec::with_capacity(waves);
    let ratio = (n_hi / n_lo).powf(1.0 / waves as f64);
    for k in 0..waves {
        let a = n_lo * ratio.powi(k as i32);
        let b = a * ratio;
        let nc = (a * b).sqrt();
        let psd = g0 * (nc / 0.1).powi(-2);
        let amp = (2.0 * psd * (b - a)).sqrt();
        comps.push((nc, amp, next() * std::f64::consts::TAU, next() * std::f64::consts::TAU));
    }
    let ditch = |s: f64| match ditch_at {
        Some(at) if s > at && s < at + 1.0 => -0.3 * (std::f64::consts::PI * (s - at)).sin(),
        _ => 0.0,
    };
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    for i in 0..n {
        let s = i as f64 * ds;
        let (mut zl, mut zr) = (0.0, 0.0);
        for &(nc, amp, pl, pr) in &comps {
            let arg = std::f64::consts::TAU * nc * s;
            zl += amp * (arg + pl).sin();
            zr += amp * (arg + pr).sin();
        }
        left.push(zl + ditch(s));
        right.push(zr + ditch(s));
    }
    terrain::Profile {
        gauge,
        left: terrain::TrackProfile::new(0.0, ds, left),
        right: terrain::TrackProfile::new(0.0, ds, right),
    }
}
