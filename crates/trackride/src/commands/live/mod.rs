//! `trackride live SCENARIO.toml --platform PRESET --udp-out HOST:PORT [--rate HZ]
//! [--format trackride|text|moog|flypt] [--cueing classical|mpc] [--washout FILE]
//! [--control-in HOST:PORT] [--duration S] [--stats FILE.json] [--quiet]`:
//! the vehicle model, motion cueing and hexapod kinematics in a loop paced to the wall clock,
//! sending one platform command per output period over UDP and taking the driver's controls over
//! UDP. Packet formats, safety behaviour and timing: docs/live.md.

pub mod control;
pub mod engine;
pub mod pacing;
pub mod protocol;
pub mod safety;
pub mod source;
pub mod stats;
pub mod test_signal;

use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use anyhow::{anyhow, Result};

use crate::args;
use crate::commands::cue::load_washout;
use crate::commands::cueing_choice::CueingKind;
use crate::error::usage;
use control::ControlReceiver;
use engine::{Io, LoopConfig, Report, StopReason};
use protocol::Format;
use safety::Effort;
use scenario::Loaded;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file (TOML, docs/scenarios.md): vehicle, terrain, manoeuvre, events, dt.
    pub scenario: PathBuf,
    /// Motion platform preset (`trackride platform list`); default: the documented default preset.
    #[arg(long)]
    pub platform: Option<String>,
    /// Platform file (TOML, docs/motion.md) instead of a preset.
    #[arg(long, conflicts_with = "platform")]
    pub platform_file: Option<PathBuf>,
    /// Cueing algorithm; the safety limiter follows either.
    #[arg(long, value_enum, default_value_t = CueingKind::Classical)]
    pub cueing: CueingKind,
    /// Washout parameters (TOML; keys in docs/motion.md), e.g. from `trackride cue --tune`.
    /// Defaults when omitted.
    #[arg(long)]
    pub washout: Option<PathBuf>,
    /// Where platform packets go, HOST:PORT (e.g. 127.0.0.1:7400).
    #[arg(long, value_name = "HOST:PORT")]
    pub udp_out: String,
    /// Hz, packets per second (≤ 1000); the period must be a whole number of the scenario's dt.
    #[arg(long, default_value = "100", allow_hyphen_values = true)]
    pub rate: String,
    /// Packet format: `trackride` (binary, CRC-checked), `text` (one ASCII line per packet),
    /// `moog` (Moog 6DOF2000E-class motion commands) or `flypt` (FlyPT Mover / SimTools text
    /// axes laid out by --axis-format); docs/live.md.
    #[arg(long, default_value = "trackride")]
    pub format: String,
    /// flypt: the line sent, with {surge} {sway} {heave} {roll} {pitch} {yaw} {seq} placeholders
    /// and \n \r \t escapes, e.g. 'A{surge}B{sway}C{heave}D{roll}E{pitch}F{yaw}\n'.
    #[arg(long, allow_hyphen_values = true)]
    pub axis_format: Option<String>,
    /// flypt: bits of each axis integer (0 ..= 2^bits − 1, neutral at mid-range).
    #[arg(long, default_value = "16", allow_hyphen_values = true)]
    pub axis_bits: String,
    /// Listen for driver control packets on HOST:PORT: the driver drives, and until the first
    /// packet the vehicle is held at full brake. Without it the scenario's manoeuvre drives.
    #[arg(long, value_name = "HOST:PORT")]
    pub control_in: Option<String>,
    /// s of driving before the platform parks and the program exits; default: the scenario's
    /// duration without --control-in, until SIGINT/SIGTERM with it.
    #[arg(long, allow_hyphen_values = true)]
    pub duration: Option<String>,
    /// ms without a valid control packet before the vehicle brakes and the platform parks.
    #[arg(long, default_value = "200", allow_hyphen_values = true)]
    pub watchdog_ms: String,
    /// s, start-up ramp of the cue from neutral.
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    pub ramp: String,
    /// Write timing and packet statistics to this JSON file at exit.
    #[arg(long, value_name = "FILE.json")]
    pub stats: Option<PathBuf>,
    /// Print nothing but errors (no summary, no overrun warnings).
    #[arg(long)]
    pub quiet: bool,
    /// Drive the platform with a built-in slow test motion instead of the vehicle model
    /// (commissioning a platform link).
    #[arg(long)]
    pub test_signal: bool,
}

/// Highest supported output rate, Hz.
pub const MAX_RATE: f64 = 1000.0;
/// Effort while easing to neutral: half the speed and a quarter of the acceleration limits.
pub const PARK_EFFORT: Effort = Effort { velocity: 0.5, acceleration: 0.25 };

/// A HOST:PORT flag value, resolved.
pub fn socket_addr(flag: &str, text: &str, allow_port_zero: bool) -> Result<SocketAddr> {
    let bad = || usage(format!("{flag}: '{text}' is not HOST:PORT (e.g. 127.0.0.1:7400)"));
    let addr = text.to_socket_addrs().map_err(|_| bad())?.next().ok_or_else(bad)?;
    if addr.port() == 0 && !allow_port_zero {
        return Err(usage(format!("{flag}: port 0 in '{text}' cannot receive packets")));
    }
    Ok(addr)
}

/// Steps of `dt` per output period at `rate`, or the --rate error.
pub fn steps_per_packet(rate_text: &str, dt: f64) -> Result<u64> {
    let rate = args::positive("--rate", rate_text)?;
    if rate > MAX_RATE {
        return Err(usage(format!("--rate: {rate_text} Hz is above the maximum of {MAX_RATE} Hz")));
    }
    let ratio = 1.0 / (rate * dt);
    let steps = ratio.round();
    if steps < 1.0 || (ratio - steps).abs() > 1e-9 * steps.max(1.0) {
        return Err(usage(format!(
            "--rate: {rate_text} Hz does not divide the step rate 1/dt = {} Hz evenly",
            1.0 / dt
        )));
    }
    Ok(steps as u64)
}

pub fn run(args: Args) -> Result<()> {
    // Every flag is checked, and the model built, before a socket opens.
    let format_name = args.format.as_str();
    if !matches!(format_name, "trackride" | "text" | "moog" | "flypt") {
        return Err(usage(format!("--format: '{format_name}' is not one of trackride, text, moog, flypt")));
    }
    if format_name == "flypt" && args.axis_format.is_none() {
        return Err(usage(
            "--axis-format: --format flypt needs the layout, e.g. 'A{surge}B{sway}C{heave}\\n'",
        ));
    }
    if format_name != "flypt" && args.axis_format.is_some() {
        return Err(usage("--axis-format: only applies to --format flypt"));
    }
    let axis_bits: u32 =
        args.axis_bits.trim().parse().ok().filter(|b| (1..=32).contains(b)).ok_or_else(|| {
            usage(format!("--axis-bits: '{}' is not a whole number 1 to 32", args.axis_bits))
        })?;
    let out_addr = socket_addr("--udp-out", &args.udp_out, false)?;
    let control_addr =
        args.control_in.as_deref().map(|t| socket_addr("--control-in", t, true)).transpose()?;
    let watchdog = args::positive("--watchdog-ms", &args.watchdog_ms)? * 1e-3;
    let ramp = args::non_negative("--ramp", &args.ramp)?;
    let duration = args.duration.as_deref().map(|t| args::positive("--duration", t)).transpose()?;
    if let Some(path) = &args.stats {
        crate::output::check_output_path(path, "--stats")?;
    }
    let washout = load_washout(args.washout.as_deref())?;
    let loaded = Loaded::from_file(&args.scenario)?;
    let dt = loaded.scenario.dt;
    let steps = steps_per_packet(&args.rate, dt)?;
    let period = steps as f64 * dt;
    let platform = match &args.platform_file {
        Some(path) => source::PresetPlatform { preset: crate::commands::platform::load_platform_file(path)? },
        None => source::PresetPlatform::named(args.platform.as_deref())?,
    };
    let format = match format_name {
        "trackride" => Format::Binary,
        "text" => Format::Text,
        "moog" => Format::Moog,
        _ => {
            let l = &platform.preset.limits;
            let limit = std::array::from_fn(|i| l.excursion_max[i].max(-l.excursion_min[i]));
            let text = args.axis_format.as_deref().unwrap_or_default();
            Format::Flypt(
                protocol::AxisLayout::parse(text, axis_bits, limit)
                    .map_err(|e| usage(format!("--axis-format: {e}")))?,
            )
        }
    };
    // The scenario's manoeuvre ends with the scenario; a driver drives until stopped.
    let duration = duration.or(if control_addr.is_none() { Some(loaded.scenario.duration) } else { None });

    let config =
        LoopConfig { period, duration, watchdog, ramp, format, park_effort: PARK_EFFORT, warn: !args.quiet };
    let bind_any: SocketAddr =
        if out_addr.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" }.parse().expect("literal");
    let out = UdpSocket::bind(bind_any).map_err(|e| anyhow!("opening a UDP socket for --udp-out: {e}"))?;
    let control = match control_addr {
        Some(addr) => {
            let socket = UdpSocket::bind(addr)
                .map_err(|e| usage(format!("--control-in: cannot listen on {addr}: {e}")))?;
            if !args.quiet {
                eprintln!("live: control input on {}", socket.local_addr()?);
            }
            Some(ControlReceiver::new(socket)?)
        }
        None => None,
    };
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(signal, Arc::clone(&stop))?;
    }
    let mut io = Io { out, out_addr, control, stop };

    let report = if args.test_signal {
        let mut signal = test_signal::TestSignal::new(engine::Platform::limits(&platform), period);
        engine::run_loop(&mut signal, &platform, &config, &mut io)
    } else {
        let mut vehicle = source::VehicleCue::new(&loaded, steps, &platform, args.cueing, washout, duration)?;
        if io.control.is_some() && !vehicle.has_gun() && !args.quiet {
            eprintln!(
                "live: the {} has no gun: the control packets' fire trigger is ignored",
                loaded.scenario.vehicle.label()
            );
        }
        let report = engine::run_loop(&mut vehicle, &platform, &config, &mut io);
        Report { cueing: Some(args.cueing), solver: vehicle.solver_stats(), ..report }
    };

    if let Some(path) = &args.stats {
        crate::output::write_json(path, &serde_json::to_value(&report)?)?;
    }
    if !args.quiet {
        print_summary(&report, &out_addr);
    }
    match &report.stop_reason {
        StopReason::SourceFailed(message) => Err(anyhow!(
            "live: the vehicle model failed {message} (platform parked); try a smaller dt (now {dt} s)"
        )),
        _ if !report.parked => Err(anyhow!("live: the platform did not reach neutral while parking")),
        _ => Ok(()),
    }
}

fn print_summary(r: &Report, out: &SocketAddr) {
    let why = match &r.stop_reason {
        StopReason::Duration => "end of duration",
        StopReason::Signal => "signal",
        StopReason::SourceFailed(_) => "model failure",
    };
    println!(
        "live: {} packets at {} Hz to {out} over {:.2} s ({:.2} s simulated); {} ({why})",
        r.packets_sent,
        r.rate_hz,
        r.wall_time_s,
        r.simulation_time_s,
        if r.parked { "parked" } else { "NOT parked" }
    );
    for (name, s) in [("compute", &r.compute), ("send jitter", &r.send_jitter)] {
        println!("  {name:<12} p50 {:>8.1} µs  p99 {:>8.1} µs  max {:>8.1} µs", s.p50_us, s.p99_us, s.max_us);
    }
    println!(
        "  overruns {}, skipped periods {}, limited packets {}, send errors {}",
        r.overruns, r.skipped_periods, r.limited_packets, r.send_errors
    );
    if let Some(c) = &r.control {
        println!(
            "  control: {} accepted, {} dropped (short {}, oversized {}, malformed {}, bad CRC {}, stale {}, \
             out of range {}); watchdog tripped {} time(s)",
            c.accepted,
            c.dropped(),
            c.short,
            c.oversized,
            c.malformed,
            c.bad_crc,
            c.stale,
            c.out_of_range,
            r.watchdog_trips
        );
    }
    if let Some(shots) = r.trigger_shots {
        println!("  trigger: {shots} shot(s) fired");
    }
}
