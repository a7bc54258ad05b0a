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

use motion::SolverStats;
use serde::Serialize;

use super::control::{ControlCounts, ControlReceiver, ControlState, Controls};
use super::pacing::{Clock, Pacer, SystemClock};
use super::protocol::{status, Encoder, Format, PlatformPacket};
use super::safety::{self, Effort, Limiter, Limits};
use super::stats::{Histogram, Summary};
use crate::commands::cueing_choice::CueingKind;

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
    /// The cueing that drove the platform (`classical` or `mpc`); null with `--test-signal`.
    pub cueing: Option<CueingKind>,
    /// The MPC's solver counts (solves, failed solves, solves with a soft constraint given,
    /// interior-point iterations); null unless `--cueing mpc`.
    pub solver: Option<SolverStats>,
}

/// Where the loop's datagrams go: a UDP socket, or a recorder in tests.
pub trait PacketSink {
    fn send(&mut self, datagram: &[u8]) -> std::io::Result<()>;
}

/// A UDP socket and the address it sends to.
pub struct UdpSink<'a> {
    pub socket: &'a UdpSocket,
    pub addr: SocketAddr,
}

impl PacketSink for UdpSink<'_> {
    fn send(&mut self, datagram: &[u8]) -> std::io::Result<()> {
        self.socket.send_to(datagram, self.addr).map(|_| ())
    }
}

/// Where the driver's controls come from: the control socket, or a script in tests.
pub trait ControlInput {
    /// Takes in whatever arrived by `wall` (s since the start).
    fn poll(&mut self, wall: f64);
    fn state(&self) -> &ControlState;
}

impl ControlInput for ControlReceiver {
    fn poll(&mut self, wall: f64) {
        self.drain(wall);
    }
    fn state(&self) -> &ControlState {
        &self.state
    }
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
    let mut sink = UdpSink { socket: &io.out, addr: io.out_addr };
    run_loop_with(source, platform, config, &SystemClock, &mut sink, io.control.as_mut(), &io.stop)
}

/// [`run_loop`] with the clock, the packet sink and the control input given: the system clock and
/// sockets in use, a [`super::pacing::FakeClock`] and recorders in tests, which makes pacing,
/// watchdog, parking and overruns deterministic.
pub fn run_loop_with<S: MotionSource, P: Platform, C: Clock, K: PacketSink, I: ControlInput>(
    source: &mut S,
    platform: &P,
    config: &LoopConfig,
    clock: &C,
    sink: &mut K,
    mut control: Option<&mut I>,
    stop: &AtomicBool,
) -> Report {
    let period = config.period;
    let limits = platform.limits();
    let mut limiter = Limiter::new(limits, period);
    let mut compute = Histogram::new();
    let mut jitter = Histogram::new();
    let mut encoder = Encoder::new(config.format.clone());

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
        cueing: None,
        solver: None,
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

    // Commands that bring the platform under control (Moog: DOF mode, engage) go before packet 0.
    for datagram in encoder.start() {
        if sink.send(&datagram).is_err() {
            report.send_errors += 1;
        }
    }

    loop {
        let tick = pacer.wait(clock);
        report.skipped_periods += tick.skipped;
        let sent = sink.send(encoder.packet(&packet));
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
        let watchdog = match control.as_deref_mut() {
            Some(rx) => {
                rx.poll(wall);
                rx.state().timed_out(wall, config.watchdog)
            }
            None => false,
        };
        if watchdog && !watchdog_was {
            report.watchdog_trips += 1;
        }
        watchdog_was = watchdog;

        if mode == Mode::Running {
            if stop.load(Ordering::Relaxed) {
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
        let drive = match control.as_deref() {
            None => Drive::Scenario,
            Some(_) if watchdog || mode == Mode::Parking => Drive::Driver(Controls::BRAKE_TO_STOP),
            Some(rx) => Drive::Driver(rx.state().latest().unwrap_or(Controls::BRAKE_TO_STOP)),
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
            let due = last_warning.is_none_or(|at: Instant| clock.now().duration_since(at) >= WARN_EVERY);
            if config.warn && due {
                eprintln!(
                    "warning: live step at t = {sim_time:.3} s took {:.3} ms, over the {:.3} ms period \
                     ({overruns_since_warning} overrun(s) since the last warning)",
                    elapsed.as_secs_f64() * 1e3,
                    period * 1e3
                );
                last_warning = Some(clock.now());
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

    // And the command that hands the parked platform back (Moog: park) after the last.
    for datagram in encoder.stop() {
        if sink.send(&datagram).is_err() {
            report.send_errors += 1;
        }
    }

    report.wall_time_s = clock.now().duration_since(start).as_secs_f64();
    report.simulation_time_s = sim_time;
    report.compute = compute.summary();
    report.send_jitter = jitter.summary();
    report.control = control.as_deref().map(|rx| rx.state().counts);
    report.trigger_shots = control.as_ref().and_then(|_| source.trigger_shots());
    report
}

#[cfg(test)]
mod tests {
    use super::super::control;
    use super::super::pacing::FakeClock;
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

    /// A real socket pair: the loop's output and a receiver.
    fn setup() -> (UdpSocket, Io) {
        let receiver = UdpSocket::bind("127.0.0.1:0").unwrap();
        let io = Io {
            out: UdpSocket::bind("127.0.0.1:0").unwrap(),
            out_addr: receiver.local_addr().unwrap(),
            control: None,
            stop: Arc::new(AtomicBool::new(false)),
        };
        (receiver, io)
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

    /// Control packets offered at given wall times (s from the start), as the socket would
    /// deliver them to the loop's poll.
    struct ScriptedControls {
        script: Vec<(f64, Vec<u8>)>,
        next: usize,
        state: ControlState,
    }

    impl ControlInput for ScriptedControls {
        fn poll(&mut self, wall: f64) {
            while self.next < self.script.len() && self.script[self.next].0 <= wall {
                let _ = self.state.offer(&self.script[self.next].1, wall);
                self.next += 1;
            }
        }
        fn state(&self) -> &ControlState {
            &self.state
        }
    }

    /// Records every datagram.
    #[derive(Default)]
    struct Recorder(Vec<Vec<u8>>);

    impl PacketSink for Recorder {
        fn send(&mut self, datagram: &[u8]) -> std::io::Result<()> {
            self.0.push(datagram.to_vec());
            Ok(())
        }
    }

    /// [`Wild`] on a fake clock: each step costs `cost(step)` of the clock's time, and the stop
    /// flag is raised once simulated time reaches `stop_at`.
    struct OnFakeClock {
        wild: Wild,
        clock: FakeClock,
        cost: fn(usize) -> Duration,
        stop_at: Option<(f64, Arc<AtomicBool>)>,
    }

    impl MotionSource for OnFakeClock {
        fn advance(&mut self, drive: &Drive) -> Result<(f64, [f64; 6]), String> {
            self.clock.advance((self.cost)(self.wild.drives.len()));
            let out = self.wild.advance(drive)?;
            if let Some((at, stop)) = &self.stop_at {
                if out.0 >= *at - 1e-9 {
                    stop.store(true, Ordering::Relaxed);
                }
            }
            Ok(out)
        }
    }

    fn no_cost(_: usize) -> Duration {
        Duration::from_micros(50)
    }

    /// The loop on a fake clock (period 10 ms): the source, the report and the datagrams.
    fn run_fake(
        source: Wild,
        cost: fn(usize) -> Duration,
        cfg: &LoopConfig,
        controls: Option<Vec<(f64, Vec<u8>)>>,
        stop_at: Option<f64>,
    ) -> (Wild, Report, Vec<Vec<u8>>) {
        let clock = FakeClock::new(Instant::now(), Duration::from_micros(20), Duration::from_micros(1));
        let stop = Arc::new(AtomicBool::new(false));
        let mut source = OnFakeClock {
            wild: source,
            clock: clock.clone(),
            cost,
            stop_at: stop_at.map(|t| (t, Arc::clone(&stop))),
        };
        let mut sink = Recorder::default();
        let mut control =
            controls.map(|script| ScriptedControls { script, next: 0, state: ControlState::new() });
        let report =
            run_loop_with(&mut source, &BallPlatform, cfg, &clock, &mut sink, control.as_mut(), &stop);
        (source.wild, report, sink.0)
    }

    fn wild(amplitude: f64, omega: f64) -> Wild {
        Wild { t: 0.0, period: 0.01, fail_at: None, drives: vec![], amplitude, omega }
    }

    fn decoded(datagrams: &[Vec<u8>]) -> Vec<PlatformPacket> {
        datagrams.iter().map(|d| PlatformPacket::decode(d).expect("valid packet")).collect()
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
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
        let (receiver, mut io) = setup();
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
        let (receiver, mut io) = setup();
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
        let (receiver, mut io) = setup();
        let mut source =
            Wild { t: 0.0, period: 0.01, fail_at: Some(0.3), drives: vec![], amplitude: 1.0, omega: 9.0 };
        let report = run_loop(&mut source, &BallPlatform, &config(5.0), &mut io);
        let packets = receive_all(&receiver);
        check_safe(&packets);
        check_parked(&packets);
        assert!(matches!(report.stop_reason, StopReason::SourceFailed(ref m) if m.contains("t = 0.3")));
        assert!(report.parked);
    }

    /// With control input the vehicle is the driver's from the first step: held at full brake
    /// until the first packet, the watchdog tripping `watchdog` after the start and again after
    /// the last packet; a stop request then parks. On the fake clock every instant is known: a
    /// step computes the packet of the next period, so packet k (time k·T) is computed at wall
    /// time (k − 1)·T, and the watchdog (0.205 s, between whole periods) trips at the first step
    /// more than 0.205 s after the start or the last accepted packet.
    #[test]
    fn watchdog_hand_over_and_stop_on_the_fake_clock() {
        let drive = control::Controls { throttle: 0.7, brake: 0.0, steering: 0.1, fire: false };
        // 30 packets, one every 10 ms from 0.605 s, garbage between them.
        let mut script = Vec::new();
        for j in 0..30u32 {
            let at = 0.605 + j as f64 * 0.01;
            script.push((at, control::encode(j + 1, &drive).to_vec()));
            script.push((at, b"garbage".to_vec()));
        }
        let mut cfg = config(100.0);
        cfg.duration = None;
        cfg.watchdog = 0.205;
        let (source, report, datagrams) = run_fake(wild(1.0, 9.0), no_cost, &cfg, Some(script), Some(1.5));
        let packets = decoded(&datagrams);
        check_safe(&packets);
        check_parked(&packets);
        assert_eq!((report.skipped_periods, report.overruns), (0, 0));
        assert_eq!(report.stop_reason, StopReason::Signal);

        // Full brake until the step at wall 0.61 s (the first poll after 0.605 s): step 61.
        let first = source.drives.iter().position(|d| *d != Drive::Driver(Controls::BRAKE_TO_STOP)).unwrap();
        assert_eq!(first, 61);
        assert!(matches!(source.drives[61], Drive::Driver(c) if c.throttle == 0.7f32 as f64));
        // Watchdog: packets 22 ..= 61 (computed at 0.21 .. 0.60 s), then again from the step more
        // than 0.205 s after the last packet was taken in at 0.90 s: packet 112 on.
        let tripped: Vec<usize> = packets
            .iter()
            .enumerate()
            .filter(|(_, p)| p.status & status::WATCHDOG != 0)
            .map(|(k, _)| k)
            .collect();
        assert_eq!(tripped[0], 22);
        assert!(close(packets[22].time, 0.22));
        assert_eq!(tripped.iter().take_while(|k| **k <= 61).count(), 40);
        assert!(!tripped.contains(&62));
        assert_eq!(tripped.iter().find(|k| **k > 62), Some(&112));
        assert_eq!(report.watchdog_trips, 2);
        let counts = report.control.unwrap();
        assert_eq!((counts.accepted, counts.short), (30, 30));
        // The stop raised at t = 1.5 s is seen at the next step: parking from packet 151.
        let parking = packets.iter().position(|p| p.status & status::PARKING != 0).unwrap();
        assert_eq!(parking, 151);
        assert!(matches!(source.drives.last(), Some(Drive::Driver(c)) if *c == Controls::BRAKE_TO_STOP));
    }

    /// The ramp flag is on exactly while 0 < t < ramp and the cue is scaled by the C¹ cubic.
    #[test]
    fn the_start_up_ramp_scales_the_cue_on_the_fake_clock() {
        let mut cfg = config(0.6);
        cfg.ramp = 0.3;
        let (_, report, datagrams) = run_fake(wild(0.005, 2.0), no_cost, &cfg, None, None);
        let packets = decoded(&datagrams);
        check_safe(&packets);
        check_smooth(&packets);
        check_parked(&packets);
        assert_eq!(report.limited_packets, 0, "a small cue needs no limiting");
        for p in packets.iter().filter(|p| p.status & status::PARKING == 0).skip(1) {
            let t = p.time;
            let x = (t / 0.3).min(1.0);
            let gain = x * x * (3.0 - 2.0 * x);
            // (At t = 0.3 s itself the sum of thirty 0.01 s steps may fall either side.)
            if (t - 0.3).abs() > 1e-9 {
                assert_eq!(p.status & status::RAMP != 0, t < 0.3, "t = {t}");
            }
            let want = gain * 0.005 * (t * 2.0).sin();
            assert!((p.pose[0] as f64 - want).abs() < 1e-7, "t = {t}: {} vs {want}", p.pose[0]);
        }
    }

    /// A step longer than the period is an overrun (flagged on the packet it computed); a stall
    /// of more than one period skips the deadlines it missed instead of sending a burst.
    #[test]
    fn overruns_and_stalls_on_the_fake_clock() {
        fn cost(step: usize) -> Duration {
            match step {
                30 => Duration::from_millis(15),
                60 => Duration::from_millis(35),
                _ => Duration::from_micros(50),
            }
        }
        let (_, report, datagrams) = run_fake(wild(0.01, 3.0), cost, &config(1.0), None, None);
        let packets = decoded(&datagrams);
        check_safe(&packets);
        check_parked(&packets);
        assert_eq!(report.overruns, 2);
        let flagged: Vec<usize> = packets
            .iter()
            .enumerate()
            .filter(|(_, p)| p.status & status::OVERRUN != 0)
            .map(|(k, _)| k)
            .collect();
        // Step i computes packet i + 1.
        assert_eq!(flagged, vec![31, 61]);
        // 15 ms ends 5 ms past the next deadline: sent late, nothing skipped. 35 ms ends 25 ms past
        // it: that deadline and the next two are skipped (3), the one after is kept.
        assert_eq!(report.skipped_periods, 3);
        assert_eq!(report.packets_sent as usize, packets.len());
    }

    /// At the end of the duration the platform eases to neutral with the parking effort.
    #[test]
    fn parking_after_the_duration_on_the_fake_clock() {
        // A cue inside the ball workspace: no pull-in, so every step keeps to the hard limits.
        let (_, report, datagrams) = run_fake(wild(0.05, 6.0), no_cost, &config(0.8), None, None);
        let packets = decoded(&datagrams);
        check_safe(&packets);
        check_parked(&packets);
        assert_eq!(report.stop_reason, StopReason::Duration);
        assert!(report.parked);
        let first = packets.iter().position(|p| p.status & status::PARKING != 0).unwrap();
        assert!(close(packets[first].time, 0.81), "{}", packets[first].time);
        assert!(packets[first..].iter().all(|p| p.status & status::PARKING != 0));
        // Within the hard speed and acceleration limits all the way down.
        check_smooth(&packets[first - 1..]);
        assert!(packets.len() - first > 10, "it took time to get to neutral");
    }

    /// The Moog format engages before the first position and parks after the last.
    #[test]
    fn moog_commands_frame_the_run() {
        let mut cfg = config(0.3);
        cfg.format = Format::Moog;
        let (_, report, datagrams) = run_fake(wild(0.01, 3.0), no_cost, &cfg, None, None);
        let words: Vec<u32> =
            datagrams.iter().map(|d| u32::from_be_bytes(d[0..4].try_into().unwrap())).collect();
        assert_eq!(words[..2], [170, 180]);
        assert_eq!(words[words.len() - 1], 210);
        assert!(words[2..words.len() - 1].iter().all(|w| *w == 130));
        assert_eq!(report.packets_sent as usize, datagrams.len() - 3);
    }
}
