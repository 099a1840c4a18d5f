//! The `spinal` command line; all logic lives in the library crates.
fn main() {
    std::process::exit(0);
}
