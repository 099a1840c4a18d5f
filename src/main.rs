//! The `spinal` command line. All logic lives in the library; this only maps the result
//! to the process exit code.

fn main() -> std::process::ExitCode {
    spinal::cli::main()
}
