//! `pglab`: the headless command line. `main` parses and calls `run`; errors become one line
//! on stderr and an exit code:
//!
//! - 0: done, or stdout was closed early (`pglab run --steps 100000 | head -1` ends quietly,
//!   as it would had every line been read);
//! - 1: a step was refused (a non-finite theta or solve); the lines before it are printed;
//! - 2: bad input (a flag, a value, a file); nothing is printed on stdout;
//! - 70 (EX_SOFTWARE): pglab itself failed (a panic, which is a bug: no input should reach
//!   one); one line on stderr names where, with no backtrace, and lines not yet written are
//!   lost.

use std::io::{ErrorKind, Write};
use std::process::ExitCode;

mod args;
mod commands;
mod input;
mod output;

use input::Failure;

/// The exit code of a panic: a bug of pglab's, not of the input (sysexits' EX_SOFTWARE).
const PANICKED: i32 = 70;

fn main() -> ExitCode {
    // One line and exit 70 instead of the runtime's message, backtrace note and abort.
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .copied()
            .or_else(|| info.payload().downcast_ref::<String>().map(String::as_str))
            .unwrap_or("a panic");
        let what = pglab_core::error::clip(what.lines().next().unwrap_or_default());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let _ = writeln!(
            std::io::stderr(),
            "pglab: internal error ({what}{at}); this is a bug, please report it"
        );
        std::process::exit(PANICKED);
    }));
    let cli = match args::parse() {
        Ok(cli) => cli,
        Err(args::ParseOutcome::Exit(code)) => return code,
        Err(args::ParseOutcome::Error(msg)) => return fail(&msg, 2),
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let done = commands::run(cli, &mut out).and_then(|()| out.flush().map_err(Failure::Output));
    match done {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Output(e)) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(Failure::Output(e)) => fail(&format!("cannot write the output: {e}"), 1),
        Err(Failure::Stopped(msg)) => {
            // The lines before the refused step go out first.
            if let Err(e) = out.flush() {
                if e.kind() == ErrorKind::BrokenPipe {
                    return ExitCode::SUCCESS;
                }
            }
            fail(&msg, 1)
        }
        Err(Failure::Usage(msg)) => fail(&msg, 2),
    }
}

/// One line on stderr (a closed stderr is ignored, never a panic).
fn fail(msg: &str, code: u8) -> ExitCode {
    let _ = writeln!(std::io::stderr(), "pglab: {msg}");
    ExitCode::from(code)
}
