//! The `dorsal` binary: a thin shell over the library's command line.

fn main() -> std::process::ExitCode {
    dorsal::cli::main()
}
