//! The real-time path allocates nothing: `Cueing::step` (washout filters, limiter, inverse
//! kinematics) runs a simulated minute at 1 kHz under an allocator that counts, on this thread only,
//! every allocation made while counting is on; `MpcCueing::step` (the prediction, the QP's update and
//! solve) the same at 100 Hz once its solver is set up, but for one allocation a solve inside the
//! QP solver.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use motion::mpc::{MpcCueing, MpcParams};
use motion::washout::TranslationalOrder;
use motion::{presets, Cueing, LimiterParams, MotionCueing, WashoutParams};

struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The allocations counted on this thread.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.with(|n| n.set(n.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn cueing_step_allocates_nothing() {
    let platform = presets::default_platform();
    for order in [TranslationalOrder::Second, TranslationalOrder::Third] {
        let mut washout = WashoutParams { translational_order: order, ..Default::default() };
        // Gains high enough that the limiter acts too.
        washout.translational.surge.gain = 3.0;
        let mut cueing = Cueing::new(&platform, washout, LimiterParams::default(), 0.001).unwrap();
        COUNTING.with(|c| c.set(true));
        let mut heave = 0.0;
        for i in 0..60_000 {
            let t = i as f64 * 0.001;
            let f = [6.0 * (3.0 * t).sin(), 2.0 * (2.1 * t).cos(), 9.80665 + 3.0 * (11.0 * t).sin()];
            let w = [0.3 * (5.0 * t).sin(), 0.2 * (4.0 * t).cos(), 0.1 * (0.7 * t).sin()];
            heave += cueing.step(f, w).pose.heave;
        }
        COUNTING.with(|c| c.set(false));
        assert!(heave.is_finite());
        // the limiter's stages ran, so their paths were counted too
        assert!(cueing.limit_counts().limited > 0, "{order:?}: the limiter never acted");
        assert_eq!(allocations(), 0, "{order:?}: allocations in Cueing::step");
    }
}

#[test]
fn mpc_step_allocates_nothing() {
    let platform = presets::default_platform();
    // 100 Hz samples, an update each sample: every step solves
    let mut cueing = MpcCueing::new(&platform, MpcParams::default(), LimiterParams::default(), 0.01).unwrap();
    let sample = |i: usize| {
        let t = i as f64 * 0.01;
        let f = [2.0 * (1.3 * t).sin(), 1.0 * (2.1 * t).cos(), 9.80665 + 1.5 * (7.0 * t).sin()];
        let w = [0.1 * (5.0 * t).sin(), 0.1 * (4.0 * t).cos(), 0.05 * (0.7 * t).sin()];
        (f, w)
    };
    // the solver's workspace is made at the first solve
    for i in 0..10 {
        let (f, w) = sample(i);
        cueing.step(f, w);
    }
    let (before, solves_before) = (allocations(), cueing.solver_stats().unwrap().solves);
    COUNTING.with(|c| c.set(true));
    let mut heave = 0.0;
    for i in 10..1010 {
        let (f, w) = sample(i);
        heave += cueing.step(f, w).pose.heave;
    }
    COUNTING.with(|c| c.set(false));
    assert!(heave.is_finite());
    let stats = cueing.solver_stats().unwrap();
    let solves = stats.solves - solves_before;
    assert_eq!((solves, stats.failures), (1000, 0));
    // clarabel (0.11) clears its timer tree at each solve and makes the nested timers' map again:
    // one allocation a solve that is not this crate's
    let allocated = allocations() - before;
    assert!(allocated <= solves as usize, "{allocated} allocations in MpcCueing::step");
}
