fn main() -> std::process::ExitCode {
    keep_freed_memory();
    trackride::main_with_args()
}

/// glibc hands large freed blocks back to the kernel at once (blocks above its mmap threshold are
/// unmapped, a heap's free top above its trim threshold is trimmed), so every run of a sweep or of
/// `ride-limit` would fault its course, envelopes and records into fresh pages again: about 4 000
/// page faults a run of the default scenario, a tenth of its CPU time in the kernel. Kept, the
/// pages are reused by the next run; the process gives them back when it ends. And one heap for
/// every thread: glibc gives each new thread that allocates a heap (an arena) of its own, whose
/// freed blocks no other thread reuses, so the threads a run starts (the build's helper, the
/// writer, the plots, the view, the report's figures) each faulted in pages of their own; in one
/// heap the default run takes 6 400 page faults rather than 7 000 (about 2 µs each on this
/// project's machines). Its lock is taken only when a thread allocates, which none does while
/// stepping.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_freed_memory() {
    // the largest mmap threshold glibc takes (half its 64 MB heap size); blocks larger than it are
    // mapped afresh, as before
    const LARGEST_MMAP_THRESHOLD: libc::c_int = 32 << 20;
    // SAFETY: mallopt only sets the allocator's parameters; called before any thread starts
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, LARGEST_MMAP_THRESHOLD);
        libc::mallopt(libc::M_TRIM_THRESHOLD, libc::c_int::MAX);
        libc::mallopt(libc::M_ARENA_MAX, 1);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}
