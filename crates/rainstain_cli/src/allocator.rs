//! One allocator setting for long simulations.

/// Makes glibc return large freed blocks to the system.
///
/// Every step frees and reallocates large buffers (sort scratch, neighbour lists). glibc raises
/// its mmap threshold each time such a block is freed, so after the first step these buffers
/// come from the heap and their freed pages stay resident: measured at 1M particles, 304 bytes
/// per particle of resident memory with the dynamic threshold, 284 with a fixed 128 KiB one, at
/// the same speed.
pub fn return_large_blocks_to_the_system() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only changes an allocator tunable; called once at start-up, before any
    // other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 128 * 1024);
    }
}
