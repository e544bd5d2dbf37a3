//! `autopilot`: the headless autopilot's command line. A thin shell over the library.
//!
//! Every error it prints goes through [`sailing::escape_control`]: a message may quote a file's
//! bytes or a path, and neither may drive the terminal.

use autopilot::cli;
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprint!("{}", sailing::escape_control(&e.render().to_string()));
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("autopilot: {}", sailing::escape_control(&e));
            ExitCode::FAILURE
        }
    }
}
