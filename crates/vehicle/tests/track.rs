//! The track against independent expectations: a wheel rolling over an obstacle climbs its whole
//! height, the belt's static tension is the tensioner's preload over its wrap ratio worked out
//! from the geometry, energy is conserved with the belt and the shoes, and the shoes' excitation
//! shows at the shoe-passing frequency v/p, and the modal analysis finds the free top runs' string
//! modes.

mod common;

use vehicle::*;

fn m113_without_engine() -> VehicleParams {
    let mut v = presets::m113();
    v.engine = None;
    v
}

/// A 0.2 m half-round under the left track only, at `at` (m).
fn half_round(v: &VehicleParams, at: f64) -> terrain::Profile {
    terrain::ProfileBuilder::new(v.track.gauge, 80.0, 0.01)
        .feature(terrain::Feature::HalfRound { radius: 0.2 }, terrain::Placement::left(at))
        .build()
        .unwrap()
}

/// Crawling over a 0.2 m half-round, the second left road wheel's centre, when it stands over the
/// bump's top, has risen by the whole 0.2 m less what its pad gives under the extra load it
/// carries there (ΔN/k_pad): a wheel rolls over an obstacle, it does not average it over a
/// footprint (which would make it ≈ 0.09 m). (The first rides on the belt, its tight end span up
/// to the sprocket holding it clear of the ground.) Over the top the ground is level and the wheel
/// at the top of its path, so the pad's damping adds nothing there. Smooth shoes, so that no joint
/// dip (≤ 1.2 mm) sits under the wheel at either instant.
#[test]
fn a_road_wheel_crawling_over_a_half_round_rises_by_its_height() {
    let v = m113_without_engine();
    let pad = v.track.pad_stiffness;
    let (leading_edge, radius) = (12.0, 0.2);
    let ground = half_round(&v, leading_edge);
    let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
    let mut sim = Simulation::with_settings(v, ground, Manoeuvre::constant(0.3), Vec::new(), smooth).unwrap();
    let before = sim.wheel(1);
    assert!(before.in_contact, "the second road wheel is off the ground at rest");
    let off_top = |w: &WheelSample| (w.path_distance - (leading_edge + radius)).abs();
    let mut top = before;
    for _ in 0..60_000 {
        sim.step().unwrap();
        if off_top(&sim.wheel(1)) < off_top(&top) {
            top = sim.wheel(1);
        }
    }
    assert!(off_top(&top) < 1e-3, "the wheel came no nearer than {} m to the top", off_top(&top));
    let rise = top.height - before.height;
    let pad_gives = (top.ground_force - before.ground_force) / pad;
    assert!((rise + pad_gives - 0.2).abs() < 1e-3, "the wheel rose {rise} m, its pad gave {pad_gives} m");
    assert!(rise > 0.15, "the wheel rose only {rise} m");
}

/// The outer common tangent of two circles in the side plane (x, z), travelling with the circles
/// on the right: unit direction (by the angle between centre line and tangent, sin β =
/// (r_b − r_a)/d).
fn tangent_direction(a: (f64, f64), ra: f64, b: (f64, f64), rb: f64) -> (f64, f64) {
    let (dx, dz) = (b.0 - a.0, b.1 - a.1);
    let d = dx.hypot(dz);
    let beta = ((rb - ra) / d).asin();
    let angle = dz.atan2(dx) + beta;
    (angle.cos(), angle.sin())
}

/// At rest on level ground the belt holds the tension the tensioner's preload gives through the
/// idler's wrap: T = F/g with g = (t_top − t_rear)·(−axis)… worked out here from the M113's
/// drawing, trigonometrically; each track its own where the right one rests at another preload,
/// its idler then resting further along the tensioner's axis by the spring's give between the
/// two forces, (F_left − F_right)/k.
#[test]
fn static_tension_is_the_tensioner_preload_over_its_wrap_ratio() {
    for right_preload in [None, Some(1.36e5)] {
        let mut v = m113_without_engine();
        v.tensioner.right_preload = right_preload;
        let preloads = [v.tensioner.preload, right_preload.unwrap_or(v.tensioner.preload)];
        let ground = terrain::Profile::flat(v.track.gauge, 50.0);
        let h = 0.5 * v.track.shoe_thickness;
        let last = v.stations.last().unwrap();
        let sprocket = (v.front_wheel.x, v.front_wheel.z);
        let axis = v.tensioner.axis;
        let axis_length = axis[0].hypot(axis[1]);
        // left and right: the right track's stations sit `right_side_x_offset` further forward
        let expected: Vec<f64> = [0.0, v.right_side_x_offset]
            .iter()
            .zip(preloads)
            .map(|(dx, preload)| {
                let give = (v.tensioner.preload - preload) / v.tensioner.stiffness / axis_length;
                let idler = (v.rear_wheel.x + give * axis[0], v.rear_wheel.z + give * axis[1]);
                // the pins round the idler at its running surface plus half a shoe, round the
                // sprocket on its pitch circle (the preset's radius for it)
                let top_run =
                    tangent_direction(idler, v.rear_wheel.radius + h, sprocket, v.front_wheel.radius);
                let wheel = (
                    last.pivot_x + dx - last.arm_length * last.static_arm_angle.cos(),
                    last.pivot_z - last.arm_length * last.static_arm_angle.sin(),
                );
                let rear_span =
                    tangent_direction(wheel, last.wheel_radius + h, idler, v.rear_wheel.radius + h);
                let ratio = -((top_run.0 - rear_span.0) * axis[0] + (top_run.1 - rear_span.1) * axis[1]);
                assert!(ratio > 1.5 && ratio < 2.0, "wrap ratio {ratio}");
                preload / ratio
            })
            .collect();
        // the belt alone: the sprocket's polygon moves its span, and joint dips its wheels, a little
        let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
        let mut sim =
            Simulation::with_settings(v, ground, Manoeuvre::constant(0.0), Vec::new(), smooth).unwrap();
        for _ in 0..2000 {
            sim.step().unwrap();
        }
        // the expected tensions take the arms at their design angles; at rest the arms stand a
        // little off them, and with the right track slacker than the left the hull rolls to it
        // (2 mrad at 136 kN, its rear road wheel 4 mm lower than at 183 kN), which turns the
        // rear span, and with it the wrap ratio, by about 1e-6
        let tolerance = if right_preload.is_none() { 1e-6 } else { 1e-5 };
        for (tension, expected) in sim.track_tension().into_iter().zip(expected) {
            assert!(
                (tension - expected).abs() < tolerance * expected,
                "right preload {right_preload:?}: tension {tension} N, expected {expected} N"
            );
        }
    }
}

/// The energy's errors (J, at the same instants) of runs at `steps`, each half the one before:
/// asserts each run's worst error is below 0.6 of the coarser run's (first order halves it), and
/// returns per pair of runs the worst of what is left with the first order taken out
/// (Richardson: twice the error at half the step less the error at the step).
fn beyond_first_order(errors: &[Vec<f64>], steps: &[f64]) -> Vec<f64> {
    let worst = |e: &[f64]| e.iter().fold(0.0f64, |w, x| w.max(x.abs()));
    for (pair, dt) in errors.windows(2).zip(steps) {
        let (coarse, fine) = (worst(&pair[0]), worst(&pair[1]));
        assert!(
            fine < 0.6 * coarse,
            "energy error {coarse} J at {dt} s, {fine} J at half the step: not the step's"
        );
    }
    errors
        .windows(2)
        .map(|pair| worst(&pair[1].iter().zip(&pair[0]).map(|(f, c)| 2.0 * f - c).collect::<Vec<_>>()))
        .collect()
}

/// The energy's error (J) from its start every 10 ms of `seconds` at `speed` (m/s) over `ground`
/// at the step `dt`, `watch` shown the simulation at the start and after every step.
fn energy_errors(
    v: &VehicleParams,
    ground: &terrain::Profile,
    (speed, seconds, dt): (f64, f64, f64),
    mut watch: impl FnMut(&Simulation),
) -> Vec<f64> {
    let settings = StepSettings::new(dt);
    let mut sim = Simulation::with_settings(
        v.clone(),
        ground.clone(),
        Manoeuvre::constant(speed),
        Vec::new(),
        settings,
    )
    .unwrap();
    let e0 = sim.energy();
    let mut errors = Vec::new();
    let per_sample = (0.01 / dt).round() as usize;
    watch(&sim);
    for step in 1..=(seconds / dt).round() as usize {
        sim.step().unwrap();
        watch(&sim);
        if step % per_sample == 0 {
            errors.push(sim.energy() - e0);
        }
    }
    errors
}

/// With every damper off and no grip (so no controller does work), the M113 coasting over a
/// rough two-track road with its belt tensioned and bent over the ground between the wheels, its
/// free top runs vibrating and the shoes' excitation on keeps its mechanical energy (kinetic,
/// gravitational, torsion bars, stops, pads, the belt's V(L), the top runs' motion) up to the
/// first-order integrator's error, which halves
/// with the step: a force missing from the energy, or an energy missing from the forces, would
/// not. Near a resonance of the undamped top runs (4 m/s passes the shoes at 26 Hz, beside the
/// seventh string mode) the energy flowing into them leaves the integrator's first-order error
/// growing with it, and its higher orders too. With the first-order part taken out (Richardson:
/// twice the error at half the step less the error at the step, at the same instants), what is
/// left must fall faster than the step, halving after halving from 0.1 ms to 12.5 µs, until it
/// is below 2e-5 of the kinetic energy, and be below that at the finest pair (an energy missing
/// from the forces leaves a remainder that does not fall). Here it is 0.45, 0.33 and 0.13 J,
/// below that bound (1.8 J) from the coarsest pair on; with the span peaks moving on straight
/// lines between their samples, kinks the steps straddled, it was 3.7, 1.3 and 0.41 J. (The
/// instantaneous check, dE/dt along the equations themselves,
/// is `simulation::energy`'s test.) A step in the energy is such a remainder: a span's peak
/// appearing at full height as its rear wheel comes onto the course's first sample would leave
/// 7.6 J here (24, 11, 9.3 and 8.3 J from 0.2 ms to 12.5 µs), which is why the peak tables have
/// none at a line's ends.
#[test]
fn energy_is_conserved_with_the_belt_and_the_shoes() {
    let v = presets::m113().without_dissipation();
    let ground = common::rough_road(v.track.gauge, 120.0, 256e-6, None);
    let kinetic = 0.5 * presets::m113().total_mass() * 16.0;
    // the energy's error every 10 ms
    let drift = |dt: f64| {
        let (mut rest_tension, mut tension_swing, mut coasted) = (None, 0.0f64, 0.0);
        let errors = energy_errors(&v, &ground, (4.0, 6.0, dt), |sim| {
            let tension = sim.track_tension()[0];
            let rest = *rest_tension.get_or_insert(tension);
            tension_swing = tension_swing.max((tension - rest).abs());
            coasted = sim.sample().s;
        });
        assert!(coasted > 20.0, "coasted only {coasted} m");
        assert!(tension_swing > 500.0, "the belt's tension hardly moved: {tension_swing} N");
        errors
    };
    let steps = [1e-4, 5e-5, 2.5e-5, 1.25e-5];
    let errors: Vec<Vec<f64>> = steps.iter().map(|&dt| drift(dt)).collect();
    let remainders = beyond_first_order(&errors, &steps);
    let bound = 2e-5 * kinetic;
    for (pair, dt) in remainders.windows(2).zip(steps) {
        assert!(
            pair[1] < bound || pair[1] < 0.35 * pair[0],
            "beyond the first order the energy strayed by {} J from {dt} s and {} J from half of it: \
             not falling with the step as the integrator's error does",
            pair[0],
            pair[1]
        );
    }
    let finest = remainders[remainders.len() - 1];
    assert!(
        finest < bound,
        "energy strayed by {finest} J beyond the step's first order (kinetic {kinetic} J)"
    );
}

/// The seat's vertical specific force on flat ground, sampled every `dt` over `seconds` after a
/// second's settling, at `speed` (m/s), with or without the shoes' excitation.
fn flat_seat_signal(speed: f64, shoes: bool, seconds: f64) -> Vec<f64> {
    let v = m113_without_engine();
    let ground = terrain::Profile::flat(v.track.gauge, speed * (seconds + 2.0) + 20.0);
    let settings = StepSettings { shoe_excitation: shoes, ..StepSettings::new(1e-3) };
    let mut sim =
        Simulation::with_settings(v, ground, Manoeuvre::constant(speed), Vec::new(), settings).unwrap();
    for _ in 0..1000 {
        sim.step().unwrap();
    }
    (0..(seconds * 1000.0) as usize)
        .map(|_| {
            sim.step().unwrap();
            sim.sample().driver_az
        })
        .collect()
}

/// Power spectrum of `x` (mean removed) at `f` (Hz), sampled at 1 kHz: |DFT|² by direct sums.
fn power_at(x: &[f64], f: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let w = 2.0 * std::f64::consts::PI * f / 1000.0;
    let (mut re, mut im) = (0.0, 0.0);
    for (k, &v) in x.iter().enumerate() {
        // Hann window against leakage from the low-frequency motion
        let hann = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / x.len() as f64).cos();
        re += hann * (v - mean) * (w * k as f64).cos();
        im += hann * (v - mean) * (w * k as f64).sin();
    }
    re * re + im * im
}

/// On flat ground the seat's spectrum has a line at the shoe-passing frequency v/p (the highest
/// within ±10 % of it lies within 2 % of v/p and stands ten times above the floor between the
/// lines), and its second harmonic stands out too; without the shoes' excitation the line is gone.
#[test]
fn the_seat_spectrum_has_the_shoe_passing_line() {
    let pitch = presets::m113().track.shoe_pitch;
    for speed_kmh in [10.0, 20.0, 30.0] {
        let speed = speed_kmh / 3.6;
        let passing = speed / pitch;
        let x = flat_seat_signal(speed, true, 6.0);
        let (mut peak_f, mut peak_p) = (0.0, 0.0);
        let mut f = 0.9 * passing;
        while f < 1.1 * passing {
            let p = power_at(&x, f);
            if p > peak_p {
                (peak_f, peak_p) = (f, p);
            }
            f += 0.02;
        }
        let floor = power_at(&x, 1.5 * passing).max(power_at(&x, 0.5 * passing));
        assert!(
            (peak_f - passing).abs() < 0.02 * passing,
            "{speed_kmh} km/h: line at {peak_f} Hz, v/p = {passing} Hz"
        );
        assert!(peak_p > 10.0 * floor, "{speed_kmh} km/h: line {peak_p} vs floor {floor}");
        let second = power_at(&x, 2.0 * passing);
        assert!(second > 10.0 * power_at(&x, 2.5 * passing), "{speed_kmh} km/h: second harmonic {second}");
        let smooth = flat_seat_signal(speed, false, 6.0);
        let without = power_at(&smooth, passing);
        assert!(without < 1e-4 * peak_p, "{speed_kmh} km/h: {without} at v/p without shoes vs {peak_p}");
    }
}

/// A 0.05 m step (closed form) across both tracks, `at` (m) along the course, which starts 20 m
/// before `at` is 20 m beyond `shift` (so that the step can stand anywhere under the vehicle there,
/// sampled at the same places relative to the step whatever the shift).
fn step_at(v: &VehicleParams, at: f64, shift: f64) -> terrain::Profile {
    let step = terrain::Feature::Step { height: 0.05 };
    let (s0, ds) = (-20.0 - shift, 0.01);
    let z = (0..6001).map(|k| step.elevation(s0 + k as f64 * ds - at)).collect();
    let line = terrain::TrackProfile::new(s0, ds, z).with_features(vec![(at, step)]);
    terrain::Profile { gauge: v.track.gauge, left: line.clone(), right: line }
}

/// Crawling (0.5 m/s) up a 0.05 m step and stopping with its edge between the second and third
/// road wheels, the hull settles to the pitch and height of the static equilibrium there: the
/// equilibrium found by Newton's method on the force balance with the vehicle placed over the step
/// where it stopped (what `Simulation::new` solves before any step is taken), not by stepping. The
/// belt bent over the step's edge pushes the hull along the path, and the drive holds it there, at
/// the tracks' contacts (so its moment pitches the hull): the equilibrium balances that too
/// (without it Newton's method finds no equilibrium here). Stopped and settled, the dampers and the
/// inertia drop out, so the two agree to 0.2 % of the pitch change, 0.5 mm in height and 1 % of the
/// holding force (they come out within 1e-5, 0.2 µm and 3e-4). Both courses are sampled at the
/// same places relative to the step: the belt's bend over a sharp edge reads the sampled ground,
/// and an edge a third of a sample off moves its push by ~20 %.
///
/// The edge stands at five places from 0.4 to 0.6 of the way from the third wheel to the second,
/// and wherever the hull comes to rest Newton's method must find the held equilibrium there: the
/// bend's push changes continuously with where the wheels stand (the span peaks move between their
/// samples with a rate that never steps), so a point balances.
#[test]
fn crawling_up_a_step_the_hull_settles_to_its_static_equilibrium() {
    let v = m113_without_engine();
    let com_x = v.hull.com[0];
    let wheel_x = |k: usize| {
        let st = &v.stations[k];
        st.pivot_x - st.arm_length * st.static_arm_angle.cos() - com_x
    };
    let smooth = StepSettings { shoe_excitation: false, ..StepSettings::new(1e-3) };
    let (start, speed) = (6.0, 0.5);
    let crawl = Manoeuvre {
        speed: SpeedProfile::Points(vec![(0.0, speed), (start / speed, speed), (start / speed + 1.0, 0.0)]),
        ..Manoeuvre::constant(speed)
    };
    // the m113's pitch is lightly damped (ζ ≈ 0.04 at 0.88 Hz: 1/e in 5 s)
    let settle = |ground: terrain::Profile| {
        let mut sim =
            Simulation::with_settings(v.clone(), ground, crawl.clone(), Vec::new(), smooth).unwrap();
        while sim.time() < start / speed + 60.0 {
            sim.step().unwrap();
        }
        sim.sample()
    };
    let at_rest = |step: f64, shift: f64| {
        Simulation::with_settings(
            v.clone(),
            step_at(&v, step, shift),
            Manoeuvre::constant(0.0),
            Vec::new(),
            smooth,
        )
        .unwrap()
        .sample()
    };
    // where it stops (the speed ramps down over 1 s), found on level ground: far enough from
    // both wheels that neither rolls against the step's edge, so no drive force holds it there
    let stop = settle(step_at(&v, 1e3, 0.0)).s;
    let level = at_rest(30.0, 0.0);
    for towards_second in [0.4, 0.45, 0.5, 0.55, 0.6] {
        let edge = towards_second * wheel_x(1) + (1.0 - towards_second) * wheel_x(2);
        let settled = settle(step_at(&v, stop + edge, 0.0));
        assert!(settled.speed.abs() < 1e-4, "still moving at {} m/s", settled.speed);
        assert!(
            settled.traction.abs() > 500.0,
            "the bent belt pushes the hull by only {} N",
            settled.traction
        );
        let placed = at_rest(stop + edge - settled.s, settled.s);
        let at = format!("edge {towards_second} of the way to the second wheel");
        assert!(placed.traction != 0.0, "{at}: no held equilibrium found, the vehicle starts free");
        let change = placed.pitch - level.pitch;
        assert!(change.abs() > 5e-3, "the step pitches the hull only {change} rad");
        assert!(
            (settled.pitch - placed.pitch).abs() < 2e-3 * change.abs(),
            "{at}: settled at {} rad (s = {} m, traction {} N), static {} rad (level {} rad)",
            settled.pitch,
            settled.s,
            settled.traction,
            placed.pitch,
            level.pitch
        );
        assert!(
            (settled.hull_z - placed.hull_z).abs() < 5e-4,
            "{at}: {} vs {}",
            settled.hull_z,
            placed.hull_z
        );
        assert!(
            (settled.traction - placed.traction).abs() < 1e-2 * placed.traction.abs(),
            "{at}: held on the step by {} N, the equilibrium by {} N",
            settled.traction,
            placed.traction
        );
    }
}

/// `modes` linearises about the smooth track: the shoe joints are an excitation, not a stiffness.
/// Along the path nothing but the speed controller then holds the hull on flat ground, so the surge
/// mode is the controller's own closed form, x'' = −k_v·x' − k_s·x: ω_n = √k_s and ζ = k_v/(2√k_s),
/// for both presets, critically damped as the controller is, not listed as swinging. Wheels resting
/// in the joints' dips would hold the hull along the path as a groove does and stiffen it (the
/// `m113`'s surge came out at 0.18 or 0.24 Hz so, by where its wheels sat in them, not at 0.16 Hz).
#[test]
fn the_modes_take_the_track_smooth() {
    use vehicle::simulation::{POSITION_GAIN, SPEED_GAIN};
    let omega = POSITION_GAIN.sqrt();
    let (f_n, zeta) = (omega / (2.0 * std::f64::consts::PI), SPEED_GAIN / (2.0 * omega));
    for name in presets::NAMES {
        let modes = modes::analyse(&presets::by_name(name).unwrap(), 0.0).unwrap();
        let surge = modes.iter().find(|m| m.motion == modes::Motion::Surge).expect("a surge mode");
        assert!(
            (surge.natural_frequency_hz - f_n).abs() < 1e-3 * f_n,
            "{name}: surge at {} Hz, the controller's {f_n} Hz",
            surge.natural_frequency_hz
        );
        assert!(
            (surge.damping_ratio - zeta).abs() < 1e-3,
            "{name}: surge ζ {}, the controller's {zeta}",
            surge.damping_ratio
        );
        // a pair closer to the real axis than 1e-2·|λ| (ζ > 0.99995, the controller's ζ = 1
        // among them) does not swing; any other swings at f_n·√(1 − ζ²)
        let swing = (1.0 - zeta * zeta).max(0.0).sqrt();
        if swing < 1e-2 {
            assert_eq!(
                (surge.damped_frequency_hz, surge.decrement),
                (None, None),
                "{name}: a surge of ζ = {zeta} listed as swinging"
            );
        } else {
            let f_d = surge.damped_frequency_hz.expect("an underdamped surge swings");
            assert!((f_d - f_n * swing).abs() < 1e-3 * f_n, "{name}: surge swings at {f_d} Hz");
        }
    }
}

/// `modes` lists the free top runs' string modes: each side's n-th at the taut string's
/// f_n = n/(2L)·√(T/ρ), with L the run's length between the pin lines round the idler (its running
/// surface plus half a shoe) and the sprocket (its pitch circle), worked out here from the drawing
/// (a right track resting at a lower force has its idler further along the tensioner's axis by the
/// spring's give, (F_left − F_right)/k), T the belt's tension at rest and ρ a shoe's mass over its
/// pitch, at the preset's damping ratio. The hull takes part in the first mode (its ends ride on
/// the hull's bounce and roll, 2.3 and 1.8 Hz), which it shifts; from the second on (n > 1) the
/// run's ends carry its pull to the hull, tens of times heavier, and the string's frequencies hold.
#[test]
fn modes_list_the_top_runs_string_modes() {
    let v = m113_without_engine();
    let h = 0.5 * v.track.shoe_thickness;
    let (ra, (b, rb)) = (v.rear_wheel.radius + h, ((v.front_wheel.x, v.front_wheel.z), v.front_wheel.radius));
    let t = &v.tensioner;
    let length = [t.preload, t.right_preload.unwrap_or(t.preload)].map(|preload| {
        let axis = t.axis;
        let give = (t.preload - preload) / t.stiffness / axis[0].hypot(axis[1]);
        let a = (v.rear_wheel.x + give * axis[0], v.rear_wheel.z + give * axis[1]);
        ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2) - (rb - ra).powi(2)).sqrt()
    });
    let rho = v.track.shoe_mass / v.track.shoe_pitch;
    let ground = terrain::Profile::flat(v.track.gauge, 50.0);
    let sim = Simulation::new(v.clone(), ground, Manoeuvre::constant(0.0), Vec::new(), 1e-3).unwrap();
    let tension = sim.track_tension();
    let params = v.top_run.expect("the m113 has free top runs");
    let modes = modes::analyse(&v, 0.0).unwrap();
    let strings: Vec<&modes::Mode> = modes.iter().filter(|m| m.motion == modes::Motion::TopRun).collect();
    assert_eq!(strings.len(), 2 * params.modes as usize, "string modes listed");
    // both sides' n-th string modes (the right run may rest at another tension), sorted by
    // frequency as `modes` lists them
    let mut strings_expected: Vec<(f64, usize)> = (1..=params.modes as usize)
        .flat_map(|n| [0, 1].map(|k| (n as f64 / (2.0 * length[k]) * (tension[k] / rho).sqrt(), n)))
        .collect();
    strings_expected.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (mode, (expected, n)) in strings.iter().zip(strings_expected) {
        let (f, zeta) = (mode.natural_frequency_hz, mode.damping_ratio);
        if n == 1 {
            assert!(
                f > expected && f < 1.1 * expected,
                "first mode {f} Hz against the string's {expected} Hz"
            );
        } else {
            assert!(
                (f - expected).abs() < 0.015 * expected,
                "mode {n}: {f} Hz against the string's {expected} Hz"
            );
            assert!((zeta - params.damping_ratio).abs() < 0.05 * params.damping_ratio, "mode {n}: ζ {zeta}");
        }
    }
}

/// Half-rounds under the left track alone load it along the path and not the right one, at a
/// lateral lever: the hull's moment from them must be the gradient of the pads' energy, with the
/// track lines running along the hull's heading (so yawing it moves no wheel along its line). With
/// every damper off and no grip (no controller doing work), the `mbt` coasting over three of them
/// keeps its mechanical energy up to the first-order integrator's error: its error halves with
/// the step, and what is left with the first order taken out (Richardson, as above) is below 2e-5
/// of the kinetic energy at the finest pair. A yaw moment that no energy accounts for leaves a
/// remainder that does not fall.
#[test]
fn one_sided_obstacles_load_the_hull_without_making_or_losing_energy() {
    let v = presets::mbt().without_dissipation();
    let mut course = terrain::ProfileBuilder::new(v.track.gauge, 60.0, 0.01);
    for at in [10.0, 14.0, 18.0] {
        course = course.feature(terrain::Feature::HalfRound { radius: 0.1 }, terrain::Placement::left(at));
    }
    let ground = course.build().unwrap();
    let speed = 4.0;
    let kinetic = 0.5 * v.total_mass() * speed * speed;
    let drift = |dt: f64| {
        let mut roll: f64 = 0.0;
        let errors =
            energy_errors(&v, &ground, (speed, 6.0, dt), |sim| roll = roll.max(sim.sample().roll.abs()));
        assert!(roll > 1f64.to_radians(), "the half-rounds rolled the hull by only {roll} rad at {dt} s");
        errors
    };
    let steps = [1e-4, 5e-5, 2.5e-5];
    let errors: Vec<Vec<f64>> = steps.iter().map(|&dt| drift(dt)).collect();
    let finest = beyond_first_order(&errors, &steps)[1];
    let bound = 2e-5 * kinetic;
    assert!(
        finest < bound,
        "energy strayed by {finest} J beyond the step's first order (kinetic {kinetic} J)"
    );
}

/// The belts' rest found beforehand (as a scenario's build finds it beside the course) gives the
/// simulation `with_settings` builds, the same samples a second over a half-round; an error found
/// then is the build's error.
#[test]
fn belts_found_at_rest_beforehand_build_the_same_simulation() {
    let v = m113_without_engine();
    let settings = StepSettings::new(1e-3);
    let build = |at_rest| {
        let ground = half_round(&v, 3.0);
        Simulation::with_settings_at_rest(
            v.clone(),
            ground,
            Manoeuvre::constant(2.0),
            Vec::new(),
            settings,
            at_rest,
        )
    };
    let at_rest = BeltsAtRest::on_level_ground(&v, &settings).unwrap();
    let (mut here, mut beforehand) = (build(None).unwrap(), build(Some(Ok(at_rest))).unwrap());
    for _ in 0..1000 {
        here.step().unwrap();
        beforehand.step().unwrap();
        assert_eq!(here.sample(), beforehand.sample());
    }
    assert_eq!(here.track_tension(), beforehand.track_tension());

    let refused = VehicleError::InvalidParameter { field: "tensioner.preload".into(), reason: "test".into() };
    let Err(err) = build(Some(Err(refused))) else { panic!("the error found beforehand was lost") };
    assert!(err.to_string().contains("tensioner.preload"), "{err}");
}
