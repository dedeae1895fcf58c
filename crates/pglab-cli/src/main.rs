//! `pglab`: the headless command line. `main` parses and calls `run`; any error becomes one
//! line on stderr and exit code 2, with nothing on stdout.

use std::io::Write;
use std::process::ExitCode;

mod args;
mod commands;
mod json;

fn main() -> ExitCode {
    let cli = match args::parse() {
        Ok(cli) => cli,
        Err(args::ParseOutcome::Exit(code)) => return code,
        Err(args::ParseOutcome::Error(msg)) => return fail(&msg),
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    match commands::run(cli, &mut out).and_then(|()| out.flush().map_err(|e| e.to_string())) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => fail(&msg),
    }
}

fn fail(msg: &str) -> ExitCode {
    eprintln!("pglab: {msg}");
    ExitCode::from(2)
}
