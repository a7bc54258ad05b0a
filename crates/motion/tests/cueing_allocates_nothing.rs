//! The real-time path allocates nothing: `Cueing::step` (washout filters, limiter, inverse
//! kinematics) runs a simulated minute at 1 kHz under an allocator that counts, on this thread only,
//! every allocation made while counting is on.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use motion::washout::TranslationalOrder;
use motion::{presets, Cueing, LimiterParams, WashoutParams};

struct CountingAllocator;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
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
        assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 0, "{order:?}: allocations in Cueing::step");
    }
}
