//! Physics checks against independent expectations: closed forms, conservation laws, statics.

mod common;

use vehicle::*;

fn flat(v: &VehicleParams) -> terrain::Profile {
    terrain::Profile::flat(v.track.gauge, 400.0)
}

fn at_rest(v: VehicleParams, events: Vec<Event>, dt: f64) -> Simulation {
    let ground = flat(&v);
    Simulation::new(v, ground, Manoeuvre::constant(0.0), events, dt).unwrap()
}

/// Untwisted torsion bars with the arms horizontal: loading the hull sinks it by the hull's weight
/// over the summed wheel rate k_t/ℓ², plus the whole weight over the summed pad stiffness.
#[test]
fn static_sag_equals_weight_over_summed_wheel_rate() {
    let mut v = common::symmetric(4e5, None);
    for s in &mut v.stations {
        s.preload = Some(0.0);
    }
    let n = v.wheel_count() as f64;
    let g = GRAVITY;
    let wheel_rate = 4e5 / (0.4f64 * 0.4);
    let unsprung: f64 = n * 50.0;
    let expected =
        v.hull.mass * g / (n * wheel_rate) + (v.hull.mass + unsprung) * g / (n * v.track.pad_stiffness);
    // hull COM height with bars untwisted, arms horizontal and pads just touching
    let free_height = 0.3 + 0.6;
    let sim = at_rest(v, Vec::new(), 1e-3);
    let sag = free_height - sim.sample().hull_z;
    assert!((sag - expected).abs() < 1e-3 * expected, "sag {sag} m, expected {expected} m");
}

/// Preloads derived from static equilibrium put the hull at design height, level, at rest; given
/// preloads (the `m113`'s are Chrono's) put it where they balance, which need not be level. Either
/// way the seat then feels exactly gravity. (With the shoes' joints under the wheels, a wheel
/// resting on a joint's edge also pushes along the path, which the driving force then holds: left
/// out here.)
#[test]
fn presets_start_level_at_rest_and_the_seat_reads_gravity() {
    for name in presets::NAMES {
        let mut v = presets::by_name(name).unwrap();
        v.engine = None;
        let derived = v.stations.iter().all(|s| s.preload.is_none());
        // a right track resting at another tension pulls its side down by another force through
        // the span angles: the `m113`'s right track, slacker, lets that side stand higher (as
        // Chrono's chassis stands 8–25 mm higher above its right road wheels than its left)
        let roll_bound = if v.tensioner.right_preload.is_some() { 0.01 } else { 1e-3 };
        let ground = flat(&v);
        let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
        let sim = Simulation::with_settings(v, ground, Manoeuvre::constant(0.0), Vec::new(), smooth).unwrap();
        let s = sim.sample();
        // level up to the pads' unequal compression under unequal wheel loads (a few mm over the
        // track length); with given preloads, upright
        let pitch_bound = if derived { 5e-3 } else { 0.05 };
        assert!(s.pitch.abs() < pitch_bound && s.roll.abs() < roll_bound, "{name}: {s:?}");
        // gravity seen in the (slightly pitched) hull frame: (−g sin p, g sin r cos p, g cos r cos p)
        let g = 9.81;
        assert!(
            (s.driver_az - g * s.pitch.cos() * s.roll.cos()).abs() < 1e-6,
            "{name}: driver_az {}",
            s.driver_az
        );
        assert!((s.driver_ax + g * s.pitch.sin()).abs() < 1e-6, "{name}: driver_ax {}", s.driver_ax);
        assert!(
            (s.driver_ay - g * s.roll.sin() * s.pitch.cos()).abs() < 1e-6,
            "{name}: driver_ay {}",
            s.driver_ay
        );
        let per_side = sim.wheel_count() / 2;
        for i in 0..sim.wheel_count() {
            // under a tight track (the `m113`'s 100 kN) the belt bent round an end wheel up to
            // the sprocket or idler can carry that wheel clear of the ground, as in Chrono's M113
            let end_wheel = i % per_side == 0 || i % per_side == per_side - 1;
            assert!(
                sim.wheel(i).in_contact || (!derived && end_wheel),
                "{name}: wheel {i} off the ground at rest"
            );
            assert!(sim.wheel(i).travel.abs() < 1e-3, "{name}: wheel {i} travel {}", sim.wheel(i).travel);
        }
    }
}

/// Placed at rest on a uniform 10 % grade, a vehicle is held there by its drive. The ground pushes
/// each wheel along its normal (−σ, 1)/√(1 + σ²) and the drive along the slope (1, σ)/√(1 + σ²),
/// so balancing the weight M·g takes a drive force of M·g·sin θ, tan θ = σ, whatever the loads on
/// the single wheels: the static equilibrium's (the first sample's) drive force is that to 1e-9
/// (it comes out 1e-13), and stepping from it the vehicle stays where it was placed (under 1 µm in
/// 5 s; without the hold it would start with no drive force and roll back). On the smooth track:
/// the shoe joints under the wheels push along the path too, which the drive also holds but which
/// is not part of the closed form.
#[test]
fn a_vehicle_placed_on_a_grade_is_held_there_by_its_drive() {
    let grade: f64 = 0.1;
    for name in presets::NAMES {
        let mut v = presets::by_name(name).unwrap();
        v.engine = None;
        let ground = common::profile(v.track.gauge, -50.0, 50.0, 0.05, |s| grade * s);
        let weight = v.total_mass() * GRAVITY;
        let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
        let mut sim =
            Simulation::with_settings(v, ground, Manoeuvre::constant(0.0), Vec::new(), smooth).unwrap();
        let placed = sim.sample();
        let holding = weight * grade.atan().sin();
        assert!(
            (placed.traction - holding).abs() < 1e-9 * holding,
            "{name}: held by {} N, M·g·sin θ = {holding} N",
            placed.traction
        );
        let mut moved: f64 = 0.0;
        for _ in 0..5000 {
            sim.step().unwrap();
            moved = moved.max((sim.sample().s - placed.s).abs());
        }
        assert!(moved < 1e-6, "{name}: moved {moved} m from where it was placed");
    }
}

/// A wheel's path distance is where its centre stands along its track line: at rest on level
/// ground every wheel's centre, placed by its path distance and height and brought into hull axes
/// by the hull's pose, lies an arm's length from its pivot on the drawing, all about one mass
/// centre near the hull's (the model's is the hull's with the wheels and the track added).
#[test]
fn a_wheels_path_distance_is_its_centres_place_along_the_track() {
    for name in presets::NAMES {
        let v = presets::by_name(name).unwrap();
        let (stations, offset, com) = (v.stations.clone(), v.right_side_x_offset, v.hull.com);
        let half_gauge = 0.5 * v.track.gauge;
        let ground = flat(&v);
        let sim = Simulation::new(v, ground, Manoeuvre::constant(0.0), Vec::new(), 1e-3).unwrap();
        let sample = sim.sample();
        // the equilibrium turns the hull in roll and pitch only: its yaw is the rounding of the
        // quaternion built from them, far below what moves a wheel by the 0.1 mm held below
        assert!(sample.yaw.abs() < 1e-15, "{name}: yaw {} at rest", sample.yaw);
        let (cp, sp, cr, sr) = (sample.pitch.cos(), sample.pitch.sin(), sample.roll.cos(), sample.roll.sin());
        let per_side = stations.len();
        // pivot (x, z) on the drawing, arm length, and the centre's offset from the mass centre in
        // hull axes (x, z): world x = cp·x + sp·sr·y + sp·cr·z and world z = −sp·x + cp·sr·y +
        // cp·cr·z (Z-Y-X), with the hull-axis y taken about the hull's mass centre, which is off
        // the model's by far less than the 0.1 mm held below over the roll's few milliradians
        let wheels: Vec<_> = sim
            .wheels()
            .enumerate()
            .map(|(i, w)| {
                let st = &stations[i % per_side];
                let (shift, y) = if i < per_side { (0.0, half_gauge) } else { (offset, -half_gauge) };
                let (a, b, y) = (w.path_distance - sample.s, w.height - sample.hull_z, y - com[1]);
                let x = cp * a - sp * b;
                let z = (sp * a + cp * b - sr * y) / cr;
                ([st.pivot_x + shift - x, st.pivot_z - z], st.arm_length)
            })
            .collect();
        // the mass centre on the circles about the first and the last wheel of the left side
        let ([x0, z0], r0) = wheels[0];
        let ([x1, z1], r1) = wheels[per_side - 1];
        let d = ((x1 - x0).powi(2) + (z1 - z0).powi(2)).sqrt();
        let along = (r0 * r0 - r1 * r1 + d * d) / (2.0 * d);
        let across = (r0 * r0 - along * along).sqrt();
        let (ux, uz) = ((x1 - x0) / d, (z1 - z0) / d);
        let centre = [-1.0, 1.0]
            .map(|side| [x0 + along * ux - side * across * uz, z0 + along * uz + side * across * ux])
            .into_iter()
            .min_by(|p, q| {
                let far = |c: &[f64; 2]| (c[0] - com[0]).hypot(c[1] - com[2]);
                far(p).total_cmp(&far(q))
            })
            .unwrap();
        assert!(
            (centre[0] - com[0]).hypot(centre[1] - com[2]) < 0.1,
            "{name}: the wheels put the mass centre at {centre:?}, the hull's is at {com:?}"
        );
        for (i, ([x, z], arm)) in wheels.iter().enumerate() {
            let reach = (x - centre[0]).hypot(z - centre[1]);
            assert!(
                (reach - arm).abs() < 1e-4,
                "{name}: wheel {i} is {reach} m from its pivot, its arm is {arm} m"
            );
        }
    }
}

/// Heave of the symmetric hull on linear springs and dampers, kicked by a vertical impulse at the
/// centre of mass, follows the closed-form damped oscillator (ERRATA's unified law) with the pads
/// in series with the wheel rates.
#[test]
fn heave_matches_the_closed_form_oscillator() {
    let c_wheel = 8_000.0;
    let damper =
        DamperParams { bump: c_wheel, rebound: c_wheel, blow_off_velocity: 100.0, blow_off_ratio: 1.0 };
    let mut v = common::symmetric(1e5, Some(damper));
    v.track.pad_stiffness = 1e8;
    for s in &mut v.stations {
        s.wheel_mass = 10.0;
    }
    let n = v.wheel_count() as f64;
    let m = v.hull.mass;
    let k_wheel = 1e5 / 0.16;
    let k = n / (1.0 / k_wheel + 1.0 / v.track.pad_stiffness);
    let mu = n * c_wheel;
    let impulse = 500.0; // N·s: 5 cm/s
    let dt = 1e-4;
    let events = vec![Event::Blast { at: 0.0, impulse, point: [0.0; 3], direction: [0.0, 0.0, 1.0] }];
    let mut sim = at_rest(v, events, dt);
    let z0 = sim.sample().hull_z;
    // closed form x(t) = A + e^{-nt}[u0 C + (V0 + n u0) S], piecewise: constant force during the
    // pulse (from rest), free afterwards
    let nd = mu / (2.0 * m);
    let k2 = k / m;
    let p = (k2 - nd * nd).sqrt();
    let law = |t: f64, a: f64, u0: f64, v0: f64| {
        let e = (-nd * t).exp();
        let (c, s) = ((p * t).cos(), (p * t).sin() / p);
        let x = a + e * (u0 * c + (v0 + nd * u0) * s);
        let dx = e
            * (-(v0 + nd * u0) * nd * s + (v0 + nd * u0) * (p * t).cos()
                - u0 * p * (p * t).sin()
                - nd * u0 * c);
        (x, dx)
    };
    let tau = vehicle::loads::BLAST_PULSE_DURATION;
    let a = impulse / tau / k;
    let (x_end, v_end) = law(tau, a, -a, 0.0);
    let mut worst: f64 = 0.0;
    let mut peak: f64 = 0.0;
    for _ in 0..(2.0 / dt) as usize {
        sim.step().unwrap();
        let t = sim.time();
        let expected = if t <= tau { law(t, a, -a, 0.0).0 } else { law(t - tau, 0.0, x_end, v_end).0 };
        let got = sim.sample().hull_z - z0;
        worst = worst.max((got - expected).abs());
        peak = peak.max(expected.abs());
    }
    assert!(worst < 0.01 * peak, "worst deviation {worst} m against peak {peak} m");
}

/// The same against the foundation's `oscillator` crate.
#[test]
fn heave_matches_the_oscillator_crate() {
    let c_wheel = 6_000.0;
    let damper =
        DamperParams { bump: c_wheel, rebound: c_wheel, blow_off_velocity: 100.0, blow_off_ratio: 1.0 };
    let mut v = common::symmetric(1e5, Some(damper));
    v.track.pad_stiffness = 1e8;
    for s in &mut v.stations {
        s.wheel_mass = 10.0;
    }
    let n = v.wheel_count() as f64;
    let k = n / (0.16 / 1e5 + 1.0 / v.track.pad_stiffness);
    let m = v.hull.mass;
    let impulse = 500.0;
    let tau = vehicle::loads::BLAST_PULSE_DURATION;
    let dt = 1e-4;
    let events = vec![Event::Blast { at: 0.0, impulse, point: [0.0; 3], direction: [0.0, 0.0, 1.0] }];
    let mut sim = at_rest(v, events, dt);
    let z0 = sim.sample().hull_z;
    let during = oscillator::Axis::new(oscillator::AxisParams {
        mass: m,
        stiffness: k,
        damping: n * c_wheel,
        force: impulse / tau,
        initial_position: 0.0,
        initial_velocity: 0.0,
    })
    .unwrap();
    let end = during.state(tau);
    let after = oscillator::Axis::new(oscillator::AxisParams {
        mass: m,
        stiffness: k,
        damping: n * c_wheel,
        force: 0.0,
        initial_position: end.position,
        initial_velocity: end.velocity,
    })
    .unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..(1.5 / dt) as usize {
        sim.step().unwrap();
        let t = sim.time();
        let expected = if t <= tau { during.position(t) } else { after.position(t - tau) };
        worst = worst.max((sim.sample().hull_z - z0 - expected).abs());
    }
    let peak = impulse / (m * (k / m).sqrt());
    assert!(worst < 0.01 * peak, "worst deviation {worst} m against peak ≈ {peak} m");
}

/// Free decay after a vertical kick shows the bounce frequency and decrement that the modal
/// analysis reports.
#[test]
fn free_decay_shows_the_bounce_mode_of_the_modal_analysis() {
    let damper =
        DamperParams { bump: 4_000.0, rebound: 4_000.0, blow_off_velocity: 100.0, blow_off_ratio: 1.0 };
    let mut v = common::symmetric(6e4, Some(damper));
    v.track.pad_stiffness = 2e6;
    v.track.pad_damping = 2e3;
    let modes = modes::analyse(&v, 0.0).unwrap();
    let bounce = modes.iter().find(|m| m.motion == Motion::Bounce).expect("a bounce mode");
    let dt = 5e-4;
    let events = vec![Event::Blast { at: 0.0, impulse: 800.0, point: [0.0; 3], direction: [0.0, 0.0, 1.0] }];
    let mut sim = at_rest(v, events, dt);
    let z0 = sim.sample().hull_z;
    let mut z = Vec::new();
    for _ in 0..(4.0 / dt) as usize {
        sim.step().unwrap();
        z.push((sim.time(), sim.sample().hull_z - z0));
    }
    // extremes after the first half second (wheel hop has died out by then)
    let mut extremes = Vec::new();
    for w in z.windows(3) {
        let (a, b, c) = (w[0].1, w[1].1, w[2].1);
        if w[1].0 > 0.3 && ((b > a && b >= c) || (b < a && b <= c)) {
            extremes.push(w[1]);
        }
    }
    assert!(extremes.len() >= 4, "too few extremes: {extremes:?}");
    let half_period = (extremes[3].0 - extremes[0].0) / 3.0;
    let frequency = 1.0 / (2.0 * half_period);
    let decrement = (extremes[1].1 / extremes[0].1).abs();
    let f_modes = bounce.damped_frequency_hz.unwrap();
    let d_modes = bounce.decrement.unwrap();
    assert!((frequency - f_modes).abs() < 0.02 * f_modes, "decay {frequency} Hz, modes {f_modes} Hz");
    assert!((decrement - d_modes).abs() < 0.03 * d_modes, "decay decrement {decrement}, modes {d_modes}");
}

/// With every damper off the mechanical energy stays constant (the integrator's bounded
/// oscillation aside) after a blast kicks the hull into bounce and pitch.
#[test]
fn energy_is_conserved_with_dampers_off() {
    let v = common::symmetric(1e5, None);
    let dt = 2e-4;
    let events =
        vec![Event::Blast { at: 0.0, impulse: 3000.0, point: [1.5, 0.0, 0.0], direction: [0.0, 0.0, 1.0] }];
    let mut sim = at_rest(v, events, dt);
    let e_rest = sim.energy();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let e0 = sim.energy();
    let injected = e0 - e_rest;
    assert!(injected > 100.0, "the blast injected only {injected} J");
    let mut worst: f64 = 0.0;
    for _ in 0..(3.0 / dt) as usize {
        sim.step().unwrap();
        worst = worst.max((sim.energy() - e0).abs());
    }
    assert!(sim.sample().pitch.abs() > 0.0, "pitch was not excited");
    assert!(worst < 0.01 * injected, "energy strayed by {worst} J of {injected} J injected");
}

/// On a uniform 10 % grade at rest the ground's reaction balances the vehicle's weight: normal
/// load m·g·cos θ, traction m·g·sin θ, and the hull does not move.
#[test]
fn at_rest_on_a_grade_the_ground_balances_gravity() {
    let v = presets::mbt();
    let weight = v.total_mass() * GRAVITY;
    let grade: f64 = 0.1;
    let ground = common::profile(v.track.gauge, -50.0, 50.0, 0.5, |s| grade * s);
    // smooth shoes: a wheel resting on a joint's edge would carry some of the slope's pull
    // through its tilted pad force, not as traction
    let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
    let mut sim = Simulation::with_settings(v, ground, Manoeuvre::constant(0.0), Vec::new(), smooth).unwrap();
    for _ in 0..15_000 {
        sim.step().unwrap();
    }
    let f = sim.ground_force();
    let s = sim.sample();
    let theta = grade.atan();
    assert!(s.speed.abs() < 1e-3, "still moving: {} m/s", s.speed);
    assert!(f[0].abs() < 1e-3 * weight && f[1].abs() < 1e-3 * weight, "horizontal residual {f:?}");
    assert!((f[2] - weight).abs() < 1e-3 * weight, "vertical {} N against weight {weight} N", f[2]);
    assert!((s.traction - weight * theta.sin()).abs() < 2e-3 * weight, "traction {} N", s.traction);
    assert!((s.pitch + theta).abs() < 0.01, "pitch {} rad on a {theta} rad grade", s.pitch);
}

/// A shot with the tracks unable to grip: the vehicle's horizontal momentum changes by exactly the
/// recoil momentum (m_p + β·m_c)·v0 along the bore. (Smooth shoes: without grip, the wheels
/// resting on the shoes' joint edges would push the vehicle along too.)
#[test]
fn recoil_momentum_equals_the_impulse_applied() {
    let mut v = presets::mbt();
    v.track.traction_coefficient = 0.0;
    let gun = v.gun.unwrap();
    let momentum = (gun.projectile_mass + gun.gas_velocity_factor * gun.charge_mass) * gun.muzzle_velocity;
    let mass = v.total_mass();
    let (az, el) = (0.5f64, 0.1f64);
    let events = vec![Event::Fire { at: 0.05, turret_azimuth: az, gun_elevation: el }];
    let ground = flat(&v);
    let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
    let mut sim = Simulation::with_settings(v, ground, Manoeuvre::constant(0.0), events, smooth).unwrap();
    for _ in 0..300 {
        sim.step().unwrap();
    }
    let s = sim.sample();
    let (px, py) = (mass * s.hull_vx, mass * s.hull_vy);
    let horizontal = momentum * el.cos();
    assert!((px + horizontal * az.cos()).abs() < 2e-3 * momentum, "px {px}");
    assert!((py + horizontal * az.sin()).abs() < 2e-3 * momentum, "py {py}");
}

/// Same inputs, same outputs, bit for bit.
#[test]
fn runs_reproduce_bit_for_bit() {
    let run = || {
        let v = presets::mbt();
        let ground = common::rough_road(v.track.gauge, 100.0, 1024e-6, Some(10.0));
        let events = vec![Event::Fire { at: 0.3, turret_azimuth: 0.2, gun_elevation: 0.05 }];
        let mut sim = Simulation::new(v, ground, Manoeuvre::constant(8.0), events, 1e-3).unwrap();
        let mut out = Vec::new();
        for _ in 0..1500 {
            sim.step().unwrap();
            let s = sim.sample();
            out.extend([s.hull_z, s.pitch, s.roll, s.driver_az, s.driver_ax].map(f64::to_bits));
        }
        out
    };
    assert_eq!(run(), run());
    // a clone carries the whole state: both continue identically
    let v = presets::mbt();
    let ground = common::rough_road(v.track.gauge, 100.0, 1024e-6, Some(10.0));
    let mut sim = Simulation::new(v, ground, Manoeuvre::constant(8.0), Vec::new(), 1e-3).unwrap();
    for _ in 0..700 {
        sim.step().unwrap();
    }
    let mut copy = sim.clone();
    for _ in 0..800 {
        sim.step().unwrap();
        copy.step().unwrap();
        assert_eq!(sim.sample(), copy.sample());
    }
}

/// In a steady left turn the hull yaws at κ·v, the seat feels the centripetal v²·κ, and the hull
/// rolls to the outside of the turn (right side down: positive roll).
#[test]
fn steady_turn_yaw_rate_centripetal_load_and_roll() {
    let v = presets::mbt();
    let ground = flat(&v);
    let (speed, kappa) = (8.0, 0.02);
    let m = Manoeuvre { curvature: vec![(0.0, kappa)], ..Manoeuvre::constant(speed) };
    let mut sim = Simulation::new(v, ground, m, Vec::new(), 1e-3).unwrap();
    let mut lateral = 0.0;
    let mut count = 0.0;
    for i in 0..8000 {
        sim.step().unwrap();
        if i >= 6000 {
            let s = sim.sample();
            // horizontal lateral specific force: undo the roll
            lateral += s.driver_ay * s.roll.cos() - s.driver_az * s.roll.sin();
            count += 1.0;
        }
    }
    let s = sim.sample();
    assert!((s.driver_wz - kappa * speed).abs() < 0.02 * kappa * speed, "yaw rate {}", s.driver_wz);
    let expected = speed * speed * kappa;
    assert!((lateral / count - expected).abs() < 0.05 * expected, "lateral {} m/s²", lateral / count);
    assert!(s.roll > 0.0, "roll {}", s.roll);
}

/// Braking pitches the nose down (positive pitch), accelerating pitches it up.
#[test]
fn braking_pitches_the_nose_down() {
    let v = presets::mbt();
    let ground = flat(&v);
    let m = Manoeuvre {
        speed: SpeedProfile::Points(vec![(0.0, 10.0), (0.5, 10.0), (3.0, 0.0)]),
        ..Manoeuvre::constant(10.0)
    };
    let mut sim = Simulation::new(v, ground, m, Vec::new(), 1e-3).unwrap();
    let mut max_pitch: f64 = 0.0;
    for _ in 0..2000 {
        sim.step().unwrap();
        max_pitch = max_pitch.max(sim.sample().pitch);
    }
    assert!(max_pitch > 0.005, "pitch while braking {max_pitch} rad");
}

/// Divergence is reported with the time and advice, not as silent garbage.
#[test]
fn divergence_is_reported_with_the_time() {
    let mut v = common::symmetric(1e5, None);
    v.track.pad_stiffness = 5e9;
    let ground = common::profile(v.track.gauge, 0.0, 50.0, 0.05, |s| if s > 2.0 { 0.05 } else { 0.0 });
    let mut sim = Simulation::new(v, ground, Manoeuvre::constant(5.0), Vec::new(), 2e-3).unwrap();
    let mut err = None;
    for _ in 0..5000 {
        if let Err(e) = sim.step() {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("should diverge");
    let text = e.to_string();
    assert!(matches!(e, VehicleError::Diverged { .. }), "{text}");
    assert!(text.contains("t = ") && text.contains("reduce the time step"), "{text}");
}

/// Sizes past any tracked vehicle are refused by name before they size the course's tables (a
/// wheel of radius 1e308 overflowed the envelope's margin) or stall the equilibrium's solver (a
/// gauge of 1e308 left the SVD turning for ever).
/// A change that spoils one parameter of a preset.
type Spoil = fn(&mut vehicle::VehicleParams);

#[test]
fn sizes_past_any_vehicle_name_the_field() {
    let cases: [(&str, Spoil); 8] = [
        ("stations[1].wheel_radius", |v| v.stations[1].wheel_radius = 1e308),
        ("stations[0].wheel_radius", |v| v.stations[0].wheel_radius = vehicle::MAX_ROLLING_RADIUS * 1.01),
        ("track.gauge", |v| v.track.gauge = 1e308),
        ("track.shoe_thickness", |v| v.track.shoe_thickness = 1e308),
        ("track.shoe_thickness", |v| v.track.shoe_thickness = vehicle::MAX_ROLLING_RADIUS - 0.2),
        ("front_wheel.x", |v| v.front_wheel.x = -1e308),
        ("driver_seat", |v| v.driver_seat[2] = vehicle::MAX_EXTENT + 1.0),
        // the right idler rests (preload − right_preload)/stiffness further along the axis
        ("tensioner.right_preload", |v| {
            v.tensioner.stiffness = 1e3;
            v.tensioner.right_preload = Some(v.tensioner.preload - 1e3 * (vehicle::MAX_EXTENT + 10.0));
        }),
    ];
    for (field, spoil) in cases {
        let mut v = presets::mbt();
        spoil(&mut v);
        let e = v.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    for v in [presets::mbt(), presets::m113()] {
        v.validate().unwrap();
    }
}

#[test]
fn bad_parameters_name_the_field() {
    let mut v = presets::mbt();
    v.stations[2].arm_length = -1.0;
    let e = v.validate().unwrap_err().to_string();
    assert!(e.contains("stations[2].arm_length"), "{e}");
    let mut v = presets::m113();
    v.hull.mass = f64::NAN;
    assert!(v.validate().unwrap_err().to_string().contains("hull.mass"));
    let v = presets::m113();
    let ground = flat(&v);
    let e = Simulation::new(
        v,
        ground,
        Manoeuvre::constant(1.0),
        vec![Event::Fire { at: 1.0, turret_azimuth: 0.0, gun_elevation: 0.0 }],
        1e-3,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("event 0") && e.contains("no gun"), "{e}");
}

/// A step too short to be useful (a stray exponent: `dt = 1e-300`) is refused up front, before it
/// makes a run of 1e300 steps; the bounds themselves are accepted.
#[test]
fn steps_outside_min_step_and_max_step_are_refused() {
    for dt in [1e-300, 1e-6, MIN_STEP * 0.99, MAX_STEP * 1.01, 0.0, -1e-3, f64::NAN] {
        let v = presets::m113();
        let ground = flat(&v);
        let e = Simulation::new(v, ground, Manoeuvre::constant(1.0), Vec::new(), dt).unwrap_err();
        assert!(matches!(e, VehicleError::InvalidStep { .. }), "dt = {dt}: {e}");
    }
    for dt in [MIN_STEP, MAX_STEP] {
        let v = presets::m113();
        let ground = flat(&v);
        assert!(Simulation::new(v, ground, Manoeuvre::constant(1.0), Vec::new(), dt).is_ok(), "dt = {dt}");
    }
}

/// Skid steering turns the hull by a couple of differential thrust, which the tracks can only
/// put on the ground through their grip: on a path turning at 1/50 m, the `mbt` coasting at
/// 5 m/s on level ground turns with it (ψ ≈ κ·v·t, 0.5 rad in 5 s, less the steering's lag),
/// and with no grip it holds its heading (nothing else turns a symmetric hull on level ground).
#[test]
fn the_tracks_turn_the_hull_only_through_their_grip() {
    let turned = |traction_coefficient: f64| {
        let mut v = presets::mbt();
        v.engine = None;
        v.track.traction_coefficient = traction_coefficient;
        let ground = terrain::Profile::flat(v.track.gauge, 60.0);
        let path = Manoeuvre { curvature: vec![(0.0, 0.02)], ..Manoeuvre::constant(5.0) };
        let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
        let mut sim = Simulation::with_settings(v, ground, path, Vec::new(), smooth).unwrap();
        for _ in 0..5000 {
            sim.step().unwrap();
        }
        sim.sample().yaw
    };
    let gripping = turned(presets::mbt().track.traction_coefficient);
    assert!(gripping > 0.3 && gripping < 0.5, "turned {gripping} rad on the path with grip");
    let sliding = turned(0.0);
    assert!(sliding.abs() < 1e-9, "turned {sliding} rad with no grip");
}
