//! `autopilot`: the headless autopilot's command line. A thin shell over the library.

use autopilot::cli;
use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("autopilot: {e}");
            ExitCode::FAILURE
        }
    }
}
