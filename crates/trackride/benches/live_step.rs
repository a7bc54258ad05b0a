//! One full live packet: the vehicle model (built-in default scenario, 1 ms step), the cueing, the
//! safety guard (workspace pull-in, per-axis limiter, reachability check), the inverse kinematics
//! and the packet encoding: the calls `trackride live` makes per packet.
//!
//! - `live_step_1khz`: classical washout, one model step per packet. Target: < 100 µs, at least
//!   10× headroom at 1 kHz.
//! - `live_packet_100hz_mpc`: `--cueing mpc` at the default 100 Hz, ten model steps and one MPC
//!   solve per packet. Target: < 2 ms, at least 5× headroom in the 10 ms period.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use motion::WashoutParams;
use scenario::Loaded;
use trackride::commands::cueing_choice::CueingKind;
use trackride::commands::live::engine::{Drive, MotionSource, Platform};
use trackride::commands::live::protocol::{PlatformPacket, PACKET_LEN};
use trackride::commands::live::safety::{self, Effort, Limiter};
use trackride::commands::live::source::{PresetPlatform, VehicleCue};

/// The loop's per-packet work after the source has advanced.
struct Guarded {
    limiter: Limiter,
    buffer: [u8; PACKET_LEN],
    sequence: u32,
}

impl Guarded {
    fn packet(&mut self, platform: &PresetPlatform, time: f64, cue: &[f64; 6]) -> &[u8] {
        let (target, _) = safety::pull_inside(cue, |p| platform.reachable(p));
        let (mut pose, _) = self.limiter.step(&target, Effort::FULL);
        if !platform.reachable(&pose) {
            pose = safety::pull_inside(&pose, |p| platform.reachable(p)).0;
            self.limiter.replace_last(&pose);
        }
        let legs = platform.legs(&pose);
        self.sequence = self.sequence.wrapping_add(1);
        let packet = PlatformPacket {
            sequence: self.sequence,
            time,
            pose: pose.map(|v| v as f32),
            legs: legs.map(|l| l as f32),
            status: 0,
        };
        packet.encode(&mut self.buffer);
        &self.buffer
    }
}

fn bench(c: &mut Criterion) {
    let loaded = Loaded::builtin().expect("built-in scenario");
    let platform = PresetPlatform::named(None).unwrap();
    let mut group = c.benchmark_group("live");
    group.sample_size(30);
    for (name, steps, cueing) in
        [("live_step_1khz", 1, CueingKind::Classical), ("live_packet_100hz_mpc", 10, CueingKind::Mpc)]
    {
        let period = steps as f64 * loaded.scenario.dt;
        // Course long enough for every iteration criterion runs.
        let mut source =
            VehicleCue::new(&loaded, steps, &platform, cueing, WashoutParams::default(), Some(600.0))
                .unwrap();
        let mut guarded = Guarded {
            limiter: Limiter::new(platform.limits(), period),
            buffer: [0; PACKET_LEN],
            sequence: 0,
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let (time, cue) = source.advance(&Drive::Scenario).expect("model runs");
                black_box(guarded.packet(&platform, time, &cue));
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
