//! The `dorsal` binary: a thin shell over the library's command line.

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
