//! The `ridelab` command line: argument parsing and printing over the library.

mod cli;

use clap::Parser;
use clap::error::ErrorKind;
use std::process::ExitCode;

fn main() -> ExitCode {
    restore_default_sigpipe();
    clean_up_on_signals();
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

/// SIGINT and SIGTERM (Ctrl-C, a scheduler's kill) remove the staging directories of the run
/// before the process exits with 128 + the signal, so an interrupted run leaves its `--out` as it
/// was and nothing beside it. The signals are blocked in every thread (the mask is inherited by
/// the threads started later) and taken by one waiting thread, where the clean-up is ordinary code.
fn clean_up_on_signals() {
    #[cfg(unix)]
    // SAFETY: the sigset is initialised by sigemptyset before use; pthread_sigmask and sigwait are
    // called with valid pointers, at start-up before any other thread exists.
    unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        libc::sigaddset(&mut set, libc::SIGINT);
        libc::sigaddset(&mut set, libc::SIGTERM);
        if libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) != 0 {
            return;
        }
        std::thread::spawn(move || {
            let mut sig: libc::c_int = 0;
            if libc::sigwait(&set, &mut sig) == 0 {
                ridelab::foundation::io::remove_active_staging();
                eprintln!("error: interrupted by signal {sig}; the run's staging directory removed");
                std::process::exit(128 + sig);
            }
        });
    }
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
