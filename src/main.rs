//! The `drivepref` binary: thin faces over the library's learning loop.

mod cli;

fn main() {
    std::process::exit(cli::main());
}
