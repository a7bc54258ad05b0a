//! `trackride live` over loopback: the real binary, the real vehicle model and cueing, a receiver
//! socket in the test. Each run lasts a couple of seconds.

use std::io::Write;
use std::net::UdpSocket;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use trackride::commands::live::control::{self, Controls};
use trackride::commands::live::protocol::{status, PlatformPacket};

mod common;
use common::{assert_success, command, stderr, stdout, trackride};

const SCENARIO: &str = r#"
duration = 2.0
dt = 0.001
[vehicle]
preset = "m113"
[terrain]
type = "flat"
[[terrain.obstacles]]
type = "half_round"
radius = 0.15
at = 4.0
[motion]
speed_kmh = 20
"#;

fn scenario(dir: &Path) -> PathBuf {
    let path = dir.join("live.toml");
    std::fs::File::create(&path).unwrap().write_all(SCENARIO.as_bytes()).unwrap();
    path
}

fn receiver() -> (UdpSocket, String) {
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    socket.set_read_timeout(Some(Duration::from_millis(100))).unwrap();
    let addr = socket.local_addr().unwrap().to_string();
    (socket, addr)
}

fn free_port() -> String {
    UdpSocket::bind("127.0.0.1:0").unwrap().local_addr().unwrap().to_string()
}

/// (arrival, packet) until the parked packet or `limit` passes.
fn collect(socket: &UdpSocket, limit: Duration) -> Vec<(Instant, PlatformPacket)> {
    let start = Instant::now();
    let mut buf = [0u8; 2048];
    let mut packets = Vec::new();
    while start.elapsed() < limit {
        if let Ok(n) = socket.recv(&mut buf) {
            let packet = PlatformPacket::decode(&buf[..n]).expect("magic, version, length and CRC check");
            packets.push((Instant::now(), packet));
            if packet.status & status::PARKED != 0 {
                break;
            }
        }
    }
    packets
}

/// Gap-free sequence, every pose inside the preset's excursion limits, legs inside the stroke,
/// the last packet parked at neutral.
fn check_packets(packets: &[(Instant, PlatformPacket)]) {
    let platform = motion::presets::default_platform();
    let limits = platform.limits;
    let geometry = *platform.hexapod.params();
    assert!(!packets.is_empty(), "no packets");
    for (k, (_, p)) in packets.iter().enumerate() {
        assert_eq!(p.sequence as usize, k, "sequence gap or reorder at packet {k}");
        for i in 0..6 {
            let v = p.pose[i] as f64;
            assert!(
                v >= limits.excursion_min[i] - 1e-6 && v <= limits.excursion_max[i] + 1e-6,
                "packet {k} axis {i} at {v}"
            );
        }
        for l in p.legs {
            assert!(
                (l as f64) >= geometry.leg_min - 1e-6 && (l as f64) <= geometry.leg_max + 1e-6,
                "leg {l}"
            );
        }
    }
    let (_, last) = packets.last().unwrap();
    assert_ne!(last.status & status::PARKED, 0, "no parked packet at the end");
    assert!(last.pose.iter().all(|v| v.abs() < 1e-5), "parked away from neutral: {:?}", last.pose);
}

fn finish(child: std::process::Child) -> Output {
    child.wait_with_output().unwrap()
}

/// Starts `cmd` with stdout and stderr captured, for [`finish`].
fn spawn_piped(cmd: &mut Command) -> std::process::Child {
    cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
}

fn stats(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn packets_arrive_at_the_rate_without_gaps_and_within_limits() {
    let dir = tempfile::tempdir().unwrap();
    let (socket, addr) = receiver();
    let stats_path = dir.path().join("stats.json");
    let child = spawn_piped(
        command()
            .args(["live", scenario(dir.path()).to_str().unwrap(), "--udp-out", &addr, "--rate", "200"])
            .args(["--duration", "2.5", "--ramp", "0.5", "--stats", stats_path.to_str().unwrap()]),
    );
    let packets = collect(&socket, Duration::from_secs(20));
    let out = finish(child);
    assert_success(&out);
    check_packets(&packets);
    let stdout = stdout(&out);
    assert!(stdout.contains("compute") && stdout.contains("p99"), "{stdout}");

    let s = stats(&stats_path);
    assert_eq!(s["packets_sent"].as_u64().unwrap() as usize, packets.len());
    assert_eq!(s["stop_reason"], "duration");
    assert_eq!(s["cueing"], "classical");
    assert!(s["solver"].is_null(), "{}", s["solver"]);
    for key in ["p50_us", "p99_us", "max_us"] {
        assert!(s["compute"][key].as_f64().unwrap() > 0.0);
        assert!(s["send_jitter"][key].as_f64().is_some());
    }
    // The rate over the run: deadlines the scheduler skipped after a stall of the (shared)
    // machine send no packet, so they are added back; each is counted in the stats.
    let skipped = s["skipped_periods"].as_u64().unwrap();
    let span = packets.last().unwrap().0.duration_since(packets[0].0).as_secs_f64();
    let rate = (packets.len() as u64 - 1 + skipped) as f64 / span;
    assert!((rate - 200.0).abs() <= 0.02 * 200.0, "{rate} Hz over {span} s ({skipped} skipped)");
    // Simulation time advances by exactly one period per packet unless a deadline was skipped.
    let steps = packets.windows(2).filter(|w| ((w[1].1.time - w[0].1.time) - 0.005).abs() > 1e-9).count();
    assert_eq!(steps, 0, "simulation time is not one period per packet");
    assert!(
        packets.iter().any(|(_, p)| p.pose.iter().any(|v| v.abs() > 1e-4)),
        "the bump never moved the platform"
    );
}

#[test]
fn text_format_is_one_line_per_packet_sequence_first() {
    let dir = tempfile::tempdir().unwrap();
    let (socket, addr) = receiver();
    let out = command()
        .args(["live", scenario(dir.path()).to_str().unwrap(), "--udp-out", &addr, "--format", "text"])
        .args(["--duration", "0.5", "--quiet"])
        .output()
        .unwrap();
    assert_success(&out);
    assert!(out.stdout.is_empty(), "--quiet printed");
    let mut buf = [0u8; 2048];
    let mut k = 0u32;
    while let Ok(n) = socket.recv(&mut buf) {
        let line = std::str::from_utf8(&buf[..n]).unwrap();
        assert!(line.ends_with('\n'));
        let fields: Vec<f64> = line.trim_end().split(',').map(|f| f.parse().unwrap()).collect();
        assert_eq!(fields.len(), 8, "{line}");
        assert_eq!(fields[0] as u32, k);
        k += 1;
    }
    assert!(k >= 50, "{k} lines");
}

#[test]
fn the_watchdog_brakes_and_parks_and_garbage_is_counted() {
    let dir = tempfile::tempdir().unwrap();
    let (socket, addr) = receiver();
    let control_addr = free_port();
    let stats_path = dir.path().join("stats.json");
    let child = spawn_piped(
        command()
            .args([
                "live",
                scenario(dir.path()).to_str().unwrap(),
                "--udp-out",
                &addr,
                "--control-in",
                &control_addr,
            ])
            .args([
                "--duration",
                "3",
                "--ramp",
                "0.2",
                "--watchdog-ms",
                "150",
                "--stats",
                stats_path.to_str().unwrap(),
            ]),
    );
    let sender = std::thread::spawn(move || {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        let drive = Controls { throttle: 0.5, brake: 0.0, steering: 0.2, fire: false };
        let mut out_of_range = control::encode(0, &drive);
        out_of_range[12..16].copy_from_slice(&2.0f32.to_le_bytes());
        let crc = crc32fast::hash(&out_of_range[..28]);
        out_of_range[28..32].copy_from_slice(&crc.to_le_bytes());
        // 1 s of controls at 50 Hz, each followed by garbage of every kind, then silence.
        for k in 1..=50u32 {
            let good = control::encode(k, &drive);
            let _ = socket.send_to(&good, &control_addr);
            let _ = socket.send_to(&good, &control_addr); // the same sequence again: stale
            let _ = socket.send_to(&good[..20], &control_addr);
            let _ = socket.send_to(&[0xAB; 500], &control_addr);
            let mut flipped = good;
            flipped[15] ^= 0x40;
            let _ = socket.send_to(&flipped, &control_addr);
            let _ = socket.send_to(&out_of_range, &control_addr);
            std::thread::sleep(Duration::from_millis(20));
        }
    });
    let packets = collect(&socket, Duration::from_secs(20));
    sender.join().unwrap();
    let out = finish(child);
    assert_success(&out);
    check_packets(&packets);

    let watchdog: Vec<&PlatformPacket> =
        packets.iter().map(|(_, p)| p).filter(|p| p.status & status::WATCHDOG != 0).collect();
    assert!(watchdog.len() >= 100, "{} watchdog packets", watchdog.len());
    // When it trips depends on this machine's scheduling of the sender thread; the deterministic
    // timing is tested on the fake clock (live::engine tests). Here: it trips, and parks.
    // The platform is at neutral, and stays there, well before the end of the run.
    let at_neutral = |p: &PlatformPacket| p.pose.iter().all(|v| v.abs() < 1e-5);
    assert!(watchdog.iter().rev().take(20).all(|p| at_neutral(p)), "watchdog did not park the platform");

    let s = stats(&stats_path);
    let c = &s["control"];
    let accepted = c["accepted"].as_u64().unwrap();
    assert!((1..=50).contains(&accepted), "{c}");
    // Every accepted packet came with one of each kind of garbage right behind it.
    for key in ["stale", "short", "oversized", "bad_crc", "out_of_range"] {
        assert!(c[key].as_u64().unwrap() >= accepted.saturating_sub(1), "{key}: {c}");
    }
    assert!(s["watchdog_trips"].as_u64().unwrap() >= 1);
}

#[test]
fn sigterm_parks_the_platform_sends_the_final_packet_and_exits_zero() {
    let dir = tempfile::tempdir().unwrap();
    let (socket, addr) = receiver();
    let child = spawn_piped(
        command()
            .args(["live", scenario(dir.path()).to_str().unwrap(), "--udp-out", &addr, "--duration", "60"])
            .args(["--ramp", "0.2"]),
    );
    // Let it run (and the cue move) for about a second, then ask it to stop.
    let mut packets = Vec::new();
    let mut buf = [0u8; 2048];
    let start = Instant::now();
    while start.elapsed() < Duration::from_millis(1200) {
        if let Ok(n) = socket.recv(&mut buf) {
            packets.push((Instant::now(), PlatformPacket::decode(&buf[..n]).unwrap()));
        }
    }
    assert!(!packets.is_empty(), "no packets before the signal");
    let killed = Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let stopped = Instant::now();
    packets.extend(collect(&socket, Duration::from_secs(15)));
    let out = finish(child);
    assert_success(&out);
    assert!(stopped.elapsed() < Duration::from_secs(15));
    check_packets(&packets);
    assert!(packets.iter().any(|(_, p)| p.status & status::PARKING != 0));
    let sim_end = packets.last().unwrap().1.time;
    assert!(sim_end < 10.0, "ran on to {sim_end} s after SIGTERM");
}

fn usage_error(args: &[&str]) -> String {
    let out = trackride(args);
    let stderr = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    stderr
}

#[test]
fn bad_input_is_one_line_naming_the_flag_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(dir.path());
    let sc = sc.to_str().unwrap();
    let out = "127.0.0.1:9";
    for (args, flag) in [
        (vec!["live", sc, "--udp-out", out, "--rate", "300"], "--rate"),
        (vec!["live", sc, "--udp-out", out, "--rate", "2000"], "--rate"),
        (vec!["live", sc, "--udp-out", out, "--rate", "-5"], "--rate"),
        (vec!["live", sc, "--udp-out", "nowhere"], "--udp-out"),
        (vec!["live", sc, "--udp-out", "127.0.0.1:0"], "--udp-out"),
        (vec!["live", sc, "--udp-out", out, "--format", "xml"], "--format"),
        (vec!["live", sc, "--udp-out", out, "--control-in", "1.2.3:x"], "--control-in"),
        (vec!["live", sc, "--udp-out", out, "--watchdog-ms", "0"], "--watchdog-ms"),
        (vec!["live", sc, "--udp-out", out, "--duration", "abc"], "--duration"),
        (vec!["live", sc, "--udp-out", out, "--platform", "nope"], "--platform"),
        (vec!["live", sc, "--udp-out", out, "--stats", "/no/such/dir/s.json"], "--stats"),
        (vec!["live", sc, "--udp-out", out, "--washout", "/no/such/washout.toml"], "--washout"),
    ] {
        let stderr = usage_error(&args);
        assert!(stderr.contains(flag), "{args:?}: {stderr}");
    }
    let missing = usage_error(&["live", "/no/such/scenario.toml", "--udp-out", out]);
    assert!(missing.contains("/no/such/scenario.toml"), "{missing}");
}

/// `--cueing mpc`: the same packets, guard and parking as the classical washout, one QP solve per
/// 10 ms of simulated time, every solve converged, and the cueing named in `--stats`.
#[test]
fn mpc_cueing_drives_the_platform_within_its_limits() {
    let dir = tempfile::tempdir().unwrap();
    let (socket, addr) = receiver();
    let stats_path = dir.path().join("stats.json");
    let child = spawn_piped(
        command()
            .args(["live", scenario(dir.path()).to_str().unwrap(), "--udp-out", &addr, "--cueing", "mpc"])
            .args(["--duration", "1.5", "--ramp", "0.3", "--quiet", "--stats", stats_path.to_str().unwrap()]),
    );
    let packets = collect(&socket, Duration::from_secs(30));
    let out = finish(child);
    assert_success(&out);
    check_packets(&packets);
    let s = stats(&stats_path);
    assert_eq!(s["cueing"], "mpc");
    let solver = &s["solver"];
    let simulated = s["simulation_time_s"].as_f64().unwrap();
    let solves = solver["solves"].as_u64().unwrap();
    let expected = (simulated / 0.01).round() as u64;
    assert!(solves.abs_diff(expected) <= 1, "{solves} solves in {simulated} s simulated");
    assert_eq!(solver["failures"], 0, "{solver}");
    assert!(solver["iterations"].as_u64().unwrap() >= solves, "{solver}");
    assert!(
        packets.iter().any(|(_, p)| p.pose.iter().any(|v| v.abs() > 1e-4)),
        "the MPC never moved the platform"
    );
}

/// The fire trigger through the real binary: a press fires the gun once (the reload ignores a
/// second press within 6 s), counted as `trigger_shots` in `--stats`; a vehicle without a gun
/// ignores the trigger, and trackride says so once, at start-up, not per press.
#[test]
fn the_trigger_fires_per_press_and_a_vehicle_without_a_gun_is_reported_once() {
    for (preset, shots, notices) in [("mbt", 1, 0), ("m113", 0, 1)] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("live.toml");
        std::fs::write(&path, SCENARIO.replace(r#"preset = "m113""#, &format!("preset = \"{preset}\"")))
            .unwrap();
        let (socket, addr) = receiver();
        let control_addr = free_port();
        let stats_path = dir.path().join("stats.json");
        let child = spawn_piped(
            command()
                .args(["live", path.to_str().unwrap(), "--udp-out", &addr, "--control-in", &control_addr])
                .args(["--duration", "1.2", "--ramp", "0.2", "--stats", stats_path.to_str().unwrap()]),
        );
        // The control socket is bound before the first platform packet goes out.
        let mut buf = [0u8; 2048];
        let started = Instant::now();
        while socket.recv(&mut buf).is_err() {
            assert!(started.elapsed() < Duration::from_secs(20), "{preset}: no packet");
        }
        let sender = std::thread::spawn(move || {
            let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
            // Two presses of five packets each, 0.2 s apart.
            for k in 1..=30u32 {
                let fire = (5..10).contains(&k) || (15..20).contains(&k);
                let controls = Controls { throttle: 0.2, brake: 0.0, steering: 0.0, fire };
                let _ = socket.send_to(&control::encode(k, &controls), &control_addr);
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        let packets = collect(&socket, Duration::from_secs(20));
        sender.join().unwrap();
        let out = finish(child);
        assert_success(&out);
        assert!(!packets.is_empty());
        let s = stats(&stats_path);
        assert_eq!(s["trigger_shots"].as_u64(), Some(shots), "{preset}: {s}");
        assert!(s["control"]["accepted"].as_u64().unwrap() >= 25, "{preset}: {}", s["control"]);
        let stderr = stderr(&out);
        assert_eq!(stderr.matches("no gun").count(), notices, "{preset}: {stderr}");
        assert!(stdout(&out).contains(&format!("{shots} shot(s) fired")), "{preset}: {}", stdout(&out));
    }
}
