//! One full live step at 1 kHz: the vehicle model (built-in default scenario, 1 ms step), the
//! washout cueing, the safety guard (workspace pull-in, per-axis limiter, reachability check),
//! the inverse kinematics and the packet encoding: the calls `trackride live` makes per packet.
//! Target: < 100 µs, i.e. at least 10× headroom at 1 kHz.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use scenario::Loaded;
use trackride::commands::live::engine::{Drive, MotionSource, Platform};
use trackride::commands::live::protocol::{PlatformPacket, PACKET_LEN};
use trackride::commands::live::safety::{self, Effort, Limiter};
use trackride::commands::live::source::{PresetPlatform, VehicleCue};

fn bench(c: &mut Criterion) {
    let loaded = Loaded::builtin().expect("built-in scenario");
    let platform = PresetPlatform::named(None).unwrap();
    // Course long enough for every iteration criterion runs.
    let mut source = VehicleCue::new(&loaded, 1, &platform, Some(600.0)).unwrap();
    let mut limiter = Limiter::new(platform.limits(), 1e-3);
    let mut buffer = [0u8; PACKET_LEN];
    let mut sequence = 0u32;
    let mut group = c.benchmark_group("live");
    group.sample_size(30);
    group.bench_function("live_step_1khz", |b| {
        b.iter(|| {
            let (time, cue) = source.advance(&Drive::Scenario).expect("model runs");
            let (target, _) = safety::pull_inside(&cue, |p| platform.reachable(p));
            let (mut pose, _) = limiter.step(&target, Effort::FULL);
            if !platform.reachable(&pose) {
                pose = safety::pull_inside(&pose, |p| platform.reachable(p)).0;
                limiter.replace_last(&pose);
            }
            let legs = platform.legs(&pose);
            sequence = sequence.wrapping_add(1);
            let packet = PlatformPacket {
                sequence,
                time,
                pose: pose.map(|v| v as f32),
                legs: legs.map(|l| l as f32),
                status: 0,
            };
            packet.encode(&mut buffer);
            black_box(&buffer);
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
