//! The `dorsal` binary: a thin shell over the library's command line.

/// Large buffers (a run's samples and solution) on huge pages: a short command's page faults were a third of its
/// run (`dorsal::memory`).
#[global_allocator]
static ALLOCATOR: dorsal::memory::HugePageAllocator = dorsal::memory::HugePageAllocator;

fn main() -> std::process::ExitCode {
    // Output piped into `head` and closed early ends the process quietly, as other command-line tools do, instead
    // of a panic in `println!`.
    #[cfg(unix)]
    // SAFETY: setting a signal disposition to its default is async-signal-safe and done before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    dorsal::cli::main()
}
