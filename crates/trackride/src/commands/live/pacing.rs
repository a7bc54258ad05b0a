//! Wall-clock pacing by absolute deadlines: tick k is due at `start + k·period`, computed from the
//! start every time, so rounding never accumulates and an hour-long run does not drift. The wait
//! sleeps until shortly before the deadline and spins the rest, because the OS sleep overshoots by
//! tens of microseconds.

use std::time::{Duration, Instant};

/// Something that tells the time and can sleep: the real clock, or a fake one in tests.
pub trait Clock {
    fn now(&self) -> Instant;
    fn sleep(&self, duration: Duration);
}

/// The monotonic system clock.
pub struct SystemClock;

impl Clock for SystemClock {
    fn now(&self) -> Instant {
        Instant::now()
    }
    fn sleep(&self, duration: Duration) {
        std::thread::sleep(duration);
    }
}

/// A clock that moves only when slept on, polled or advanced: each `now()` costs `poll_cost`,
/// each sleep overshoots by `sleep_overshoot`. Clones share the time, so a test's motion source
/// can spend "compute time" on the clock the loop reads. `poll_cost` must be positive, or a wait
/// that spins on the clock would never end.
#[derive(Debug, Clone)]
pub struct FakeClock {
    now: std::rc::Rc<std::cell::Cell<Instant>>,
    pub sleep_overshoot: Duration,
    pub poll_cost: Duration,
}

impl FakeClock {
    pub fn new(start: Instant, sleep_overshoot: Duration, poll_cost: Duration) -> Self {
        Self { now: std::rc::Rc::new(std::cell::Cell::new(start)), sleep_overshoot, poll_cost }
    }

    /// Moves the time on by `d` (a step's computation, a stall).
    pub fn advance(&self, d: Duration) {
        self.now.set(self.now.get() + d);
    }

    /// Sets the time.
    pub fn set(&self, t: Instant) {
        self.now.set(t);
    }

    /// The time, without the cost of a poll.
    pub fn peek(&self) -> Instant {
        self.now.get()
    }
}

impl Clock for FakeClock {
    fn now(&self) -> Instant {
        let t = self.now.get();
        self.now.set(t + self.poll_cost);
        t
    }
    fn sleep(&self, d: Duration) {
        self.now.set(self.now.get() + d + self.sleep_overshoot);
    }
}

/// What happened at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    /// Index of the deadline met (after skipping any that were missed entirely).
    pub index: u64,
    /// The deadline.
    pub deadline: Instant,
    /// How late the wait returned after the deadline (≥ 0).
    pub lateness: Duration,
    /// Deadlines skipped because the loop was more than one whole period behind.
    pub skipped: u64,
}

pub struct Pacer {
    start: Instant,
    period_s: f64,
    spin: Duration,
    next_index: u64,
}

impl Pacer {
    /// Deadlines `start + k·period_s` for k = 0, 1, ...; the last `spin` before each one is spent
    /// polling the clock instead of sleeping.
    pub fn new(start: Instant, period_s: f64, spin: Duration) -> Self {
        Self { start, period_s, spin, next_index: 0 }
    }

    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    pub fn deadline(&self, index: u64) -> Instant {
        self.start + Duration::from_secs_f64(index as f64 * self.period_s)
    }

    /// Waits for the next deadline and returns it. A loop that fell more than one period behind does
    /// not send a burst to catch up: the missed deadlines are skipped (and reported), because a
    /// platform fed a burst of stale commands would jerk.
    pub fn wait(&mut self, clock: &impl Clock) -> Tick {
        let mut deadline = self.deadline(self.next_index);
        let now = clock.now();
        let mut skipped = 0;
        if now > deadline {
            let behind = now.duration_since(deadline).as_secs_f64();
            if behind >= self.period_s {
                // Skip to the first deadline still ahead.
                skipped = (behind / self.period_s).floor() as u64 + 1;
                self.next_index += skipped;
                deadline = self.deadline(self.next_index);
            }
        }
        let now = clock.now();
        if deadline > now {
            let remaining = deadline - now;
            if remaining > self.spin {
                clock.sleep(remaining - self.spin);
            }
            while clock.now() < deadline {
                std::hint::spin_loop();
            }
        }
        let index = self.next_index;
        self.next_index += 1;
        let lateness = clock.now().saturating_duration_since(deadline);
        Tick { index, deadline, lateness, skipped }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_hour_at_one_kilohertz_does_not_drift() {
        let start = Instant::now();
        let clock = FakeClock::new(start, Duration::from_micros(90), Duration::from_micros(2));
        let mut pacer = Pacer::new(start, 1e-3, Duration::from_micros(100));
        let n = 3_600_000u64;
        let mut last = None;
        for _ in 0..n {
            let tick = pacer.wait(&clock);
            assert_eq!(tick.skipped, 0);
            // Lateness is the fake clock's polling granularity (a poll, then the final reading).
            assert!(tick.lateness <= Duration::from_micros(5), "{:?}", tick.lateness);
            last = Some(tick);
        }
        let last = last.unwrap();
        assert_eq!(last.index, n - 1);
        // The n-th deadline is exactly (n - 1) ms after the start, to the nanosecond: no drift.
        let elapsed = last.deadline.duration_since(start);
        let error = elapsed.as_nanos() as i128 - (n as i128 - 1) * 1_000_000;
        assert!(error.abs() <= 1, "drift {error} ns");
    }

    #[test]
    fn a_long_stall_skips_deadlines_instead_of_bursting() {
        let start = Instant::now();
        let clock = FakeClock::new(start, Duration::ZERO, Duration::from_micros(1));
        let mut pacer = Pacer::new(start, 0.01, Duration::from_micros(100));
        assert_eq!(pacer.wait(&clock).index, 0);
        // The step after tick 0 took 35 ms: deadlines 1, 2, 3 (10, 20, 30 ms) are gone; 4 is next.
        clock.set(start + Duration::from_millis(35));
        let tick = pacer.wait(&clock);
        assert_eq!((tick.index, tick.skipped), (4, 3));
        assert_eq!(tick.deadline, start + Duration::from_millis(40));
        // A small overrun is caught up without skipping: the next deadline is simply already due.
        clock.set(start + Duration::from_millis(52));
        let tick = pacer.wait(&clock);
        assert_eq!((tick.index, tick.skipped), (5, 0));
        let late = tick.lateness.as_secs_f64();
        assert!((late - 2e-3).abs() < 1e-5, "{late}");
    }
}
