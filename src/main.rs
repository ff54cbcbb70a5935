//! The `ridelab` command line: argument parsing and printing over the library.

mod cli;

use clap::Parser;
use clap::error::ErrorKind;
use std::process::ExitCode;

fn main() -> ExitCode {
    restore_default_sigpipe();
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e)
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) =>
        {
            e.exit()
        }
        Err(e) => {
            // A usage error (unknown flag, a value clap refuses: `--esc maybe`) on one line, exit 2
            // as the README's exit-code table says; clap's own text without its `--help` hint.
            eprintln!("{}", usage_line(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// clap's multi-line usage error as one line: its lines joined, the closing `--help` hint and the
/// usage block dropped.
fn usage_line(text: &str) -> String {
    let kept: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:"))
        .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
        .collect();
    ridelab::foundation::error::one_line(&kept.join(" "))
}

/// A closed pipe (`ridelab run ... | head`) ends the process quietly, as for any Unix filter,
/// instead of a panic in `println!`: Rust ignores SIGPIPE by default, so restore its default
/// action.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_DFL at start-up, before any other thread
    // exists, has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
