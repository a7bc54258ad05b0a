//! The speed of `trackride run`'s built-in default scenario (examples/default.toml: the `mbt` over
//! an ISO 8608 class D road at 30 km/h for 60 s, one shot and a ditch, 1 ms step, rows at 500 Hz),
//! built exactly as `run` builds it. Reports the real-time factor (target ≥ 2000× on one core)
//! and checks that stepping allocates nothing over a simulated hour (flat memory).
//!
//! File writing is left out: it happens on the rows only, and is measured by `run` itself.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use scenario::{Loaded, SampleSink, Session};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// ns this thread has run on a CPU (Linux schedstat), so other load on the machine does not
/// distort the per-core figure; `None` elsewhere.
fn thread_cpu_ns() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// A sink that looks at every row and keeps nothing: the run's stepping without its files.
struct Discard;

impl SampleSink for Discard {
    fn push_row(&mut self, row: &[f64]) -> Result<(), String> {
        std::hint::black_box(row);
        Ok(())
    }
}

/// The session's stepping loop, rows at the scenario's rate handed to [`Discard`].
fn drive(session: &mut Session) {
    session.run(&mut [&mut Discard], &mut |_| {}).expect("the default scenario runs");
}

fn bench(c: &mut Criterion) {
    let loaded = Loaded::builtin().expect("built-in scenario");
    let timing = loaded.scenario.timing();

    // the default scenario once, timed on the thread's CPU clock
    let mut session = Session::new(loaded.clone()).expect("built-in scenario builds");
    let cpu_start = thread_cpu_ns();
    let start = Instant::now();
    drive(&mut session);
    let wall = start.elapsed().as_secs_f64();
    let simulated = timing.steps as f64 * loaded.scenario.dt;
    let cpu = match (cpu_start, thread_cpu_ns()) {
        (Some(a), Some(b)) => (b - a) * 1e-9,
        _ => wall,
    };
    println!(
        "default scenario ({simulated} s simulated): {:.3} µs per step on CPU, real-time factor {:.0}x \
         per core (target >= 2000x); {:.0}x by the wall clock",
        cpu / timing.steps as f64 * 1e6,
        simulated / cpu,
        simulated / wall
    );

    // flat memory: the same scenario stretched to an hour allocates nothing while stepping
    let mut hour = loaded.clone();
    hour.scenario.duration = 3600.0;
    let mut session = Session::new(hour).expect("one-hour scenario builds");
    let cpu_start = thread_cpu_ns();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    drive(&mut session);
    let allocated = ALLOCATIONS.load(Ordering::Relaxed) - before;
    if let (Some(a), Some(b)) = (cpu_start, thread_cpu_ns()) {
        println!(
            "one simulated hour: {:.0}x real time per core, allocations while stepping: {allocated}",
            3600.0 / ((b - a) * 1e-9)
        );
    }
    assert_eq!(allocated, 0, "stepping allocated");

    let mut group = c.benchmark_group("default_scenario");
    group.sample_size(10);
    group.bench_function("run_60s_1ms", |b| {
        b.iter_batched(
            || Session::new(loaded.clone()).expect("built-in scenario builds"),
            |mut session| {
                drive(&mut session);
                session
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
