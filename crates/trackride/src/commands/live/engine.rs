//! The paced live loop, generic over what moves ([`MotionSource`]) and the platform it moves
//! ([`Platform`]), so the protocol, pacing, safety, watchdog and statistics are the same code for
//! the vehicle model and for a test signal.
//!
//! Each period: wait for the deadline, send the packet computed in the previous period (so the
//! send instant does not wait for the computation), then read the controls, advance the source by
//! one output period, limit the pose, compute the legs and encode the next packet.

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use serde::Serialize;

use super::control::{ControlCounts, ControlReceiver, Controls};
use super::pacing::{Clock, Pacer, SystemClock};
use super::protocol::{status, Format, PlatformPacket, PACKET_LEN};
use super::safety::{self, Effort, Limiter, Limits};
use super::stats::{Histogram, Summary};

/// What the source is driven by this period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// The scenario's own manoeuvre (no `--control-in`).
    Scenario,
    /// The driver's controls; full brake before the first control packet, while the watchdog
    /// has tripped and while parking.
    Driver(Controls),
}

/// One output period of the thing that moves the platform: vehicle model plus cueing.
pub trait MotionSource {
    /// Advances by one output period and returns the simulation time (s) and the pose the cueing
    /// asks of the platform (surge, sway, heave m; roll, pitch, yaw rad). The error text says what
    /// went wrong.
    fn advance(&mut self, drive: &Drive) -> Result<(f64, [f64; 6]), String>;

    /// Shots the driver's fire trigger has fired so far; `None` for a source without a gun
    /// model (the test signal).
    fn trigger_shots(&self) -> Option<u64> {
        None
    }
}

/// The platform: its limits and its inverse kinematics.
pub trait Platform {
    /// Per-axis excursion, velocity and acceleration limits.
    fn limits(&self) -> Limits;
    /// Leg lengths (m) of a pose.
    fn legs(&self, pose: &[f64; 6]) -> [f64; 6];
    /// Inside the workspace: legs within their stroke, joints within their angles.
    fn reachable(&self, pose: &[f64; 6]) -> bool;
}

/// Everything the loop needs to know besides the source and the platform.
#[derive(Debug, Clone)]
pub struct LoopConfig {
    /// s, output period (a whole number of the source's steps).
    pub period: f64,
    /// s of simulated running before parking; None = until a signal.
    pub duration: Option<f64>,
    /// s without a valid control packet before the watchdog trips.
    pub watchdog: f64,
    /// s, start-up ramp of the cue from neutral.
    pub ramp: f64,
    pub format: Format,
    /// Effort (fraction of the limits) when easing to neutral.
    pub park_effort: Effort,
    /// Print overrun warnings (stderr).
    pub warn: bool,
}

/// Why the loop ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    Duration,
    Signal,
    /// The source failed; the platform was parked all the same.
    SourceFailed(String),
}

/// The `--stats` JSON and the exit summary.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub rate_hz: f64,
    pub packets_sent: u64,
    pub send_errors: u64,
    pub wall_time_s: f64,
    pub simulation_time_s: f64,
    pub stop_reason: StopReason,
    pub parked: bool,
    /// Time from the start of a step's computation to its packet being ready.
    pub compute: Summary,
    /// Send instant minus its deadline.
    pub send_jitter: Summary,
    /// Steps whose computation took longer than the period.
    pub overruns: u64,
    /// Deadlines skipped after a stall of more than one period (no packet, no sequence gap).
    pub skipped_periods: u64,
    /// Packets in which the safety limiter changed the cue.
    pub limited_packets: u64,
    pub watchdog_trips: u64,
    pub watchdog_packets: u64,
    /// Packets whose pose the per-axis limiter would have put outside the workspace (legs,
    /// joints), pulled back toward neutral instead (may exceed the acceleration limit).
    pub workspace_overrides: u64,
    pub control: Option<ControlCounts>,
    /// Shots fired by the control packets' trigger (0 for a vehicle without a gun); null without
    /// `--control-in` or with `--test-signal`.
    pub trigger_shots: Option<u64>,
}

/// Where packets go and controls come from.
pub struct Io {
    pub out: UdpSocket,
    pub out_addr: SocketAddr,
    pub control: Option<ControlReceiver>,
    /// Set by SIGINT/SIGTERM (or a test): ease to neutral, send the parked packet, stop.
    pub stop: Arc<AtomicBool>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Running,
    Parking,
}

/// Rate limit of overrun warnings.
const WARN_EVERY: Duration = Duration::from_secs(1);
/// m or rad (and per s): "at neutral" for the final packet.
const PARKED_TOLERANCE: f64 = 1e-6;
/// Spinning the last stretch before a deadline beats the OS sleep's overshoot.
const SPIN: Duration = Duration::from_micros(150);
/// Bound on parking; the limiter's proof says it arrives long before.
const PARK_TIMEOUT_S: f64 = 60.0;

/// Runs until the duration, a stop request or a failure, then parks. Returns the report; a source
/// failure is reported in `stop_reason` (the platform is parked first).
pub fn run_loop<S: MotionSource, P: Platform>(
    source: &mut S,
    platform: &P,
    config: &LoopConfig,
    io: &mut Io,
) -> Report {
    let clock = SystemClock;
    let period = config.period;
    let limits = platform.limits();
    let mut limiter = Limiter::new(limits, period);
    let mut compute = Histogram::new();
    let mut jitter = Histogram::new();
    let mut text = String::with_capacity(128);
    let mut binary = [0u8; PACKET_LEN];

    let mut report = Report {
        rate_hz: 1.0 / period,
        packets_sent: 0,
        send_errors: 0,
        wall_time_s: 0.0,
        simulation_time_s: 0.0,
        stop_reason: StopReason::Duration,
        parked: false,
        compute: compute.summary(),
        send_jitter: jitter.summary(),
        overruns: 0,
        skipped_periods: 0,
        limited_packets: 0,
        watchdog_trips: 0,
        watchdog_packets: 0,
        workspace_overrides: 0,
        control: None,
        trigger_shots: None,
    };

    let start = clock.now();
    let mut pacer = Pacer::new(start, period, SPIN);
    let mut mode = Mode::Running;
    let mut watchdog_was = false;
    let mut source_ok = true;
    let mut sim_time = 0.0;
    let mut parking_since = 0.0;
    let mut sequence: u32 = 0;
    let mut last_warning: Option<Instant> = None;
    let mut overruns_since_warning = 0u64;
    let mut last_packet = false;

    // Packet 0: the platform at neutral, at rest.
    let mut packet = PlatformPacket {
        sequence,
        time: 0.0,
        pose: [0.0; 6],
        legs: platform.legs(&[0.0; 6]).map(|l| l as f32),
        status: status::RAMP,
    };

    loop {
        let tick = pacer.wait(&clock);
        report.skipped_periods += tick.skipped;
        let sent = match config.format {
            Format::Binary => {
                packet.encode(&mut binary);
                io.out.send_to(&binary, io.out_addr)
            }
            Format::Text => {
                packet.encode_text(&mut text);
                io.out.send_to(text.as_bytes(), io.out_addr)
            }
        };
        jitter.record(clock.now().saturating_duration_since(tick.deadline).as_secs_f64());
        match sent {
            Ok(_) => report.packets_sent += 1,
            Err(_) => report.send_errors += 1,
        }
        if last_packet {
            report.parked = packet.status & status::PARKED != 0;
            break;
        }

        // Next packet.
        let began = clock.now();
        let wall = began.duration_since(start).as_secs_f64();
        let watchdog = match &mut io.control {
            Some(rx) => {
                rx.drain(wall);
                rx.state.timed_out(wall, config.watchdog)
            }
            None => false,
        };
        if watchdog && !watchdog_was {
            report.watchdog_trips += 1;
        }
        watchdog_was = watchdog;

        if mode == Mode::Running {
            if io.stop.load(Ordering::Relaxed) {
                mode = Mode::Parking;
                report.stop_reason = StopReason::Signal;
            } else if config.duration.is_some_and(|d| sim_time >= d - 0.5 * period) {
                mode = Mode::Parking;
                report.stop_reason = StopReason::Duration;
            }
            if mode == Mode::Parking {
                parking_since = sim_time;
            }
        }

        // With control input the vehicle is the driver's from the start: no manoeuvre is scripted
        // for a vehicle a person is about to drive, so until their first packet it is held at full
        // brake (docs/live.md, "Watchdog").
        let drive = match &io.control {
            None => Drive::Scenario,
            Some(_) if watchdog || mode == Mode::Parking => Drive::Driver(Controls::BRAKE_TO_STOP),
            Some(rx) => Drive::Driver(rx.state.latest().unwrap_or(Controls::BRAKE_TO_STOP)),
        };
        let mut cue = [0.0; 6];
        if source_ok {
            match source.advance(&drive) {
                Ok((t, pose)) => {
                    sim_time = t;
                    cue = pose;
                }
                Err(message) => {
                    source_ok = false;
                    sim_time += period;
                    if mode == Mode::Running {
                        parking_since = sim_time;
                    }
                    mode = Mode::Parking;
                    report.stop_reason =
                        StopReason::SourceFailed(format!("at t = {sim_time:.6} s: {message}"));
                }
            }
        } else {
            sim_time += period;
        }

        let mut flags = 0;
        let cueing = mode == Mode::Running && !watchdog;
        let (target, effort, pulled) = if cueing {
            let gain = safety::ramp(sim_time, config.ramp);
            if gain < 1.0 {
                flags |= status::RAMP;
            }
            let ramped: [f64; 6] = std::array::from_fn(|i| gain * cue[i]);
            let (inside, pulled) = safety::pull_inside(&ramped, |p| platform.reachable(p));
            (inside, Effort::FULL, pulled)
        } else {
            ([0.0; 6], config.park_effort, false)
        };
        let overrides_before = report.workspace_overrides;
        let (mut pose, mut limited) = limiter.step(&target, effort);
        if !platform.reachable(&pose) {
            // The per-axis limiter keeps the box, but its trailing path can cut a corner of the
            // (smaller, coupled) leg workspace. Last resort: pull the pose toward neutral onto the
            // workspace, even if that exceeds the acceleration limit for this step.
            report.workspace_overrides += 1;
            pose = safety::pull_inside(&pose, |p| platform.reachable(p)).0;
            limiter.replace_last(&pose);
            limited = true;
        }
        let legs = platform.legs(&pose);
        // Limiting the cue is news; easing to neutral is the expected behaviour while parking.
        if (cueing && (limited || pulled)) || report.workspace_overrides > overrides_before {
            flags |= status::LIMITED;
            report.limited_packets += 1;
        }
        if watchdog {
            flags |= status::WATCHDOG;
            report.watchdog_packets += 1;
        }
        let mut last = false;
        if mode == Mode::Parking {
            flags |= status::PARKING;
            if limiter.is_parked(PARKED_TOLERANCE) {
                flags |= status::PARKED;
                last = true;
            } else if sim_time - parking_since > PARK_TIMEOUT_S {
                // Cannot happen with a consistent limiter; if it did, the last packet must not
                // claim neutral, so it goes out without PARKED.
                last = true;
            }
        }
        let elapsed = clock.now().duration_since(began);
        compute.record(elapsed.as_secs_f64());
        if elapsed.as_secs_f64() > period {
            report.overruns += 1;
            overruns_since_warning += 1;
            flags |= status::OVERRUN;
            let due = last_warning.is_none_or(|at: Instant| at.elapsed() >= WARN_EVERY);
            if config.warn && due {
                eprintln!(
                    "warning: live step at t = {sim_time:.3} s took {:.3} ms, over the {:.3} ms period \
                     ({overruns_since_warning} overrun(s) since the last warning)",
                    elapsed.as_secs_f64() * 1e3,
                    period * 1e3
                );
                last_warning = Some(Instant::now());
                overruns_since_warning = 0;
            }
        }

        sequence = sequence.wrapping_add(1);
        packet = PlatformPacket {
            sequence,
            time: sim_time,
            pose: pose.map(|v| v as f32),
            legs: legs.map(|l| l as f32),
            status: flags,
        };
        last_packet = last;
    }

    report.wall_time_s = clock.now().duration_since(start).as_secs_f64();
    report.simulation_time_s = sim_time;
    report.compute = compute.summary();
    report.send_jitter = jitter.summary();
    report.control = io.control.as_ref().map(|rx| rx.state.counts);
    report.trigger_shots = io.control.as_ref().and_then(|_| source.trigger_shots());
    report
}

#[cfg(test)]
mod tests {
    use super::super::control::{self, ControlReceiver};
    use super::super::protocol::{status, PlatformPacket};
    use super::super::safety::AxisLimits;
    use super::*;

    /// A platform whose workspace is a ball in pose space and whose "legs" are the pose itself:
    /// enough to check that the loop keeps to whatever the platform says.
    struct BallPlatform;

    const AXIS: AxisLimits = AxisLimits { min: -0.2, max: 0.2, velocity: 0.4, acceleration: 4.0 };

    impl Platform for BallPlatform {
        fn limits(&self) -> Limits {
            [AXIS; 6]
        }
        fn legs(&self, pose: &[f64; 6]) -> [f64; 6] {
            *pose
        }
        fn reachable(&self, pose: &[f64; 6]) -> bool {
            pose.iter().map(|v| v * v).sum::<f64>() <= 0.25 * 0.25
        }
    }

    /// Asks for far more than the platform can do, and fails on request.
    struct Wild {
        t: f64,
        period: f64,
        fail_at: Option<f64>,
        drives: Vec<Drive>,
        amplitude: f64,
        omega: f64,
    }

    impl MotionSource for Wild {
        fn advance(&mut self, drive: &Drive) -> Result<(f64, [f64; 6]), String> {
            self.t += self.period;
            self.drives.push(*drive);
            if self.fail_at.is_some_and(|t| self.t >= t) {
                return Err("NaN in the hull state".into());
            }
            let s = self.amplitude * (self.t * self.omega).sin();
            Ok((self.t, [s, -s, s, 0.5 * s, -s, s]))
        }
    }

    fn receive_all(socket: &UdpSocket) -> Vec<PlatformPacket> {
        socket.set_read_timeout(Some(Duration::from_millis(200))).unwrap();
        let mut buf = [0u8; 256];
        let mut packets = Vec::new();
        while let Ok(n) = socket.recv(&mut buf) {
            packets.push(PlatformPacket::decode(&buf[..n]).expect("valid packet"));
        }
        packets
    }

    fn setup(control: bool) -> (UdpSocket, Io, Option<UdpSocket>) {
        let receiver = UdpSocket::bind("127.0.0.1:0").unwrap();
        let control = control.then(|| {
            let listen = UdpSocket::bind("127.0.0.1:0").unwrap();
            let sender = UdpSocket::bind("127.0.0.1:0").unwrap();
            sender.connect(listen.local_addr().unwrap()).unwrap();
            (ControlReceiver::new(listen).unwrap(), sender)
        });
        let (rx, sender) = match control {
            Some((rx, s)) => (Some(rx), Some(s)),
            None => (None, None),
        };
        let io = Io {
            out: UdpSocket::bind("127.0.0.1:0").unwrap(),
            out_addr: receiver.local_addr().unwrap(),
            control: rx,
            stop: Arc::new(AtomicBool::new(false)),
        };
        (receiver, io, sender)
    }

    fn config(duration: f64) -> LoopConfig {
        LoopConfig {
            period: 0.01,
            duration: Some(duration),
            watchdog: 0.2,
            ramp: 0.2,
            format: Format::Binary,
            park_effort: Effort { velocity: 0.5, acceleration: 0.25 },
            warn: false,
        }
    }

    /// The loop with `--control-in` (no duration) on a [`Wild`] source of `amplitude` and `omega`,
    /// while a driver thread plays `script` on the control socket and then asks to stop: the
    /// source, the report, and the packets sent (checked safe and parked).
    fn drive_live(
        amplitude: f64,
        omega: f64,
        script: impl FnOnce(&UdpSocket) + Send + 'static,
    ) -> (Wild, Report, Vec<PlatformPacket>) {
        let (receiver, mut io, sender) = setup(true);
        let sender = sender.unwrap();
        let stop = Arc::clone(&io.stop);
        let driver = std::thread::spawn(move || {
            script(&sender);
            stop.store(true, Ordering::Relaxed);
        });
        let mut source = Wild { t: 0.0, period: 0.01, fail_at: None, drives: vec![], amplitude, omega };
        let mut cfg = config(100.0);
        cfg.duration = None;
        let report = run_loop(&mut source, &BallPlatform, &cfg, &mut io);
        driver.join().unwrap();
        let packets = receive_all(&receiver);
        check_safe(&packets);
        check_parked(&packets);
        (source, report, packets)
    }

    fn check_safe(packets: &[PlatformPacket]) {
        for (k, p) in packets.iter().enumerate() {
            assert_eq!(p.sequence as usize, k, "sequence gap");
            let r2: f64 = p.pose.iter().map(|v| (*v as f64).powi(2)).sum();
            assert!(r2 <= 0.25f64.powi(2) + 1e-6, "packet {k} outside the workspace: {:?}", p.pose);
            for v in p.pose {
                assert!((v as f64).abs() <= 0.2 + 1e-6);
            }
        }
    }

    /// Speed and acceleration limits, where no workspace override happened.
    fn check_smooth(packets: &[PlatformPacket]) {
        for w in packets.windows(3) {
            for i in 0..6 {
                let v1 = (w[1].pose[i] - w[0].pose[i]) as f64 / 0.01;
                let v2 = (w[2].pose[i] - w[1].pose[i]) as f64 / 0.01;
                assert!(v2.abs() <= 0.4 + 1e-3, "speed {v2}");
                assert!(((v2 - v1) / 0.01).abs() <= 4.0 + 0.2, "acceleration {}", (v2 - v1) / 0.01);
            }
        }
    }

    fn check_parked(packets: &[PlatformPacket]) {
        let last = packets.last().unwrap();
        assert_ne!(last.status & status::PARKED, 0);
        assert_eq!(last.pose, [0.0; 6]);
    }

    #[test]
    fn runs_limits_and_parks_at_the_end_of_its_duration() {
        let (receiver, mut io, _) = setup(false);
        let mut source =
            Wild { t: 0.0, period: 0.01, fail_at: None, drives: vec![], amplitude: 1.0, omega: 9.0 };
        let report = run_loop(&mut source, &BallPlatform, &config(0.5), &mut io);
        let packets = receive_all(&receiver);
        check_safe(&packets);
        check_parked(&packets);
        assert_eq!(report.stop_reason, StopReason::Duration);
        assert!(report.parked);
        assert_eq!(report.packets_sent as usize, packets.len());
        assert!(report.limited_packets > 0);

        assert!(source.drives.iter().all(|d| *d == Drive::Scenario));
        assert!(packets.iter().any(|p| p.status & status::PARKING != 0));
    }

    #[test]
    fn a_cue_inside_the_limits_goes_out_unchanged_after_the_ramp() {
        let (receiver, mut io, _) = setup(false);
        let mut source =
            Wild { t: 0.0, period: 0.01, fail_at: None, drives: vec![], amplitude: 0.03, omega: 3.0 };
        let report = run_loop(&mut source, &BallPlatform, &config(0.6), &mut io);
        let packets = receive_all(&receiver);
        check_safe(&packets);
        check_smooth(&packets);
        check_parked(&packets);
        assert_eq!(report.workspace_overrides, 0);
        // A fast ramp may need limiting; the cue itself never does.
        assert!(!packets.iter().any(|p| p.time > 0.25 && p.status & status::LIMITED != 0));
        let after_ramp = packets.iter().find(|p| p.time > 0.3 && p.status == 0).expect("running packet");
        let expected = 0.03 * (after_ramp.time * 3.0).sin();
        assert!((after_ramp.pose[0] as f64 - expected).abs() < 1e-6);
    }

    #[test]
    fn a_failing_source_still_parks_the_platform() {
        let (receiver, mut io, _) = setup(false);
        let mut source =
            Wild { t: 0.0, period: 0.01, fail_at: Some(0.3), drives: vec![], amplitude: 1.0, omega: 9.0 };
        let report = run_loop(&mut source, &BallPlatform, &config(5.0), &mut io);
        let packets = receive_all(&receiver);
        check_safe(&packets);
        check_parked(&packets);
        assert!(matches!(report.stop_reason, StopReason::SourceFailed(ref m) if m.contains("t = 0.3")));
        assert!(report.parked);
    }

    /// With control input configured the vehicle is the driver's from the first step: until the
    /// first packet it is held at full brake (the scenario's manoeuvre never drives), the watchdog
    /// trips `--watchdog-ms` after the start, and the first packet hands over the controls.
    #[test]
    fn with_control_in_the_vehicle_is_braked_from_the_start_until_the_first_packet() {
        let (source, report, packets) = drive_live(0.01, 3.0, |sender| {
            // The driver's controller connects 0.6 s after the start, drives 0.3 s, then stop.
            let drive = control::Controls { throttle: 0.7, brake: 0.0, steering: 0.0, fire: false };
            std::thread::sleep(Duration::from_millis(600));
            for k in 1..=30u32 {
                sender.send(&control::encode(k, &drive)).unwrap();
                std::thread::sleep(Duration::from_millis(10));
            }
        });

        assert!(!source.drives.contains(&Drive::Scenario), "the scenario drove with --control-in");
        let handed_over = source
            .drives
            .iter()
            .position(|d| matches!(d, Drive::Driver(c) if c.throttle == 0.7f32 as f64))
            .expect("the controls reached the source");
        // Simulated time follows the wall clock (less any deadlines skipped after a stall of the
        // machine): the first 0.6 s are before the driver connected.
        let skipped = report.skipped_periods;
        assert!(
            handed_over as u64 + skipped >= 55,
            "controls before the driver connected, at step {handed_over}"
        );
        assert!(source.drives[..handed_over].iter().all(|d| *d == Drive::Driver(Controls::BRAKE_TO_STOP)));
        // The watchdog counts from the start: not tripped before 0.2 s, tripped well before the
        // driver connected.
        let lag = skipped as f64 * 0.01;
        assert!(packets.iter().filter(|p| p.time <= 0.19 - lag).all(|p| p.status & status::WATCHDOG == 0));
        let first_trip = packets.iter().find(|p| p.status & status::WATCHDOG != 0).expect("watchdog trip");
        assert!(
            (0.2 - lag..=0.45).contains(&first_trip.time),
            "watchdog tripped at {} s ({lag} s skipped)",
            first_trip.time
        );
        assert!(report.watchdog_trips >= 1);
        assert_eq!(report.control.unwrap().accepted, 30);
    }

    #[test]
    fn stop_request_parks_and_watchdog_brakes_without_controls() {
        let (source, report, packets) = drive_live(1.0, 9.0, |sender| {
            // Drive for 0.3 s with garbage mixed in, go silent for 1.6 s (watchdog), then stop.
            let drive = control::Controls { throttle: 0.7, brake: 0.0, steering: 0.1, fire: false };
            for k in 1..=30u32 {
                sender.send(&control::encode(k, &drive)).unwrap();
                sender.send(b"garbage").unwrap();
                std::thread::sleep(Duration::from_millis(10));
            }
            std::thread::sleep(Duration::from_millis(1600));
        });
        assert_eq!(report.stop_reason, StopReason::Signal);
        assert_eq!(report.watchdog_trips, 1);
        let counts = report.control.unwrap();
        assert_eq!(counts.accepted, 30);
        assert_eq!(counts.short, 30);
        assert!(source.drives.iter().any(|d| matches!(d, Drive::Driver(c) if c.throttle == 0.7f32 as f64)));
        assert!(matches!(source.drives.last(), Some(Drive::Driver(c)) if *c == Controls::BRAKE_TO_STOP));
        let watchdog: Vec<_> = packets.iter().filter(|p| p.status & status::WATCHDOG != 0).collect();
        assert!(watchdog.len() >= 100, "{} watchdog packets", watchdog.len());
        // The watchdog eases the platform to neutral before the stop arrives.
        assert!(watchdog.last().unwrap().pose.iter().all(|v| v.abs() < 1e-5));
    }
}
