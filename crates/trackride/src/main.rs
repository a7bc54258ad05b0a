fn main() -> std::process::ExitCode {
    keep_freed_memory();
    trackride::main_with_args()
}

/// glibc hands large freed blocks back to the kernel at once (blocks above its mmap threshold are
/// unmapped, a heap's free top above its trim threshold is trimmed), so every run of a sweep or of
/// `ride-limit` would fault its course, envelopes and records into fresh pages again: about 4 000
/// page faults a run of the default scenario, a tenth of its CPU time in the kernel. Kept, the
/// pages are reused by the next run; the process gives them back when it ends.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn keep_freed_memory() {
    // the largest mmap threshold glibc takes (half its 64 MB heap size); blocks larger than it are
    // mapped afresh, as before
    const LARGEST_MMAP_THRESHOLD: libc::c_int = 32 << 20;
    // SAFETY: mallopt only sets the allocator's parameters; called before any thread starts
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, LARGEST_MMAP_THRESHOLD);
        libc::mallopt(libc::M_TRIM_THRESHOLD, libc::c_int::MAX);
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn keep_freed_memory() {}
