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

/// s this thread has run on a CPU (`CLOCK_THREAD_CPUTIME_ID`), so other load on the machine does
/// not distort the per-core figure. Not `/proc/thread-self/schedstat`: its run time is brought up
/// to date only at the scheduler's ticks, and a 30 ms run read from it is up to 4 ms short.
fn thread_cpu_seconds() -> Option<f64> {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `now` is a valid timespec for the call to fill
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    (status == 0).then_some(now.tv_sec as f64 + now.tv_nsec as f64 * 1e-9)
}

/// Runs of the default scenario timed for the real-time factor: their best and their median.
const TIMED_RUNS: usize = 11;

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

    // the default scenario from fresh sessions, each run timed on the thread's CPU clock
    let simulated = timing.steps as f64 * loaded.scenario.dt;
    let mut cpu = Vec::with_capacity(TIMED_RUNS);
    let mut wall = Vec::with_capacity(TIMED_RUNS);
    for _ in 0..TIMED_RUNS {
        let mut session = Session::new(loaded.clone()).expect("built-in scenario builds");
        let cpu_start = thread_cpu_seconds();
        let start = Instant::now();
        drive(&mut session);
        let elapsed = start.elapsed().as_secs_f64();
        wall.push(elapsed);
        cpu.push(match (cpu_start, thread_cpu_seconds()) {
            (Some(a), Some(b)) => b - a,
            _ => elapsed,
        });
    }
    let best_and_median = |times: &mut Vec<f64>| {
        times.sort_by(f64::total_cmp);
        (times[0], times[times.len() / 2])
    };
    let (cpu_best, cpu_median) = best_and_median(&mut cpu);
    let (_, wall_median) = best_and_median(&mut wall);
    let per_step = |seconds: f64| seconds / timing.steps as f64 * 1e6;
    println!(
        "default scenario ({simulated} s simulated, {TIMED_RUNS} runs): {:.3} µs per step on CPU at best, \
         {:.3} median; real-time factor {:.0}x per core at best, {:.0}x median (target >= 2000x); \
         {:.0}x median by the wall clock",
        per_step(cpu_best),
        per_step(cpu_median),
        simulated / cpu_best,
        simulated / cpu_median,
        simulated / wall_median
    );

    // flat memory: the same scenario stretched to an hour allocates nothing while stepping
    let mut hour = loaded.clone();
    hour.scenario.duration = 3600.0;
    let mut session = Session::new(hour).expect("one-hour scenario builds");
    let cpu_start = thread_cpu_seconds();
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    drive(&mut session);
    let allocated = ALLOCATIONS.load(Ordering::Relaxed) - before;
    if let (Some(a), Some(b)) = (cpu_start, thread_cpu_seconds()) {
        println!(
            "one simulated hour: {:.0}x real time per core, allocations while stepping: {allocated}",
            3600.0 / (b - a)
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
