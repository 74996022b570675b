//! `worley`: render, animate and export cellular materials, list their parameters, benchmark
//! the backends, and make the gallery.
//!
//! `main` parses the flags, runs the command, and decides the exit code in one place: 0 on
//! success, 2 on any error (each reported as one clear message), 130 when stopped by a signal
//! (Ctrl-C, SIGTERM, SIGHUP), with no output file left half-written (files are written to a
//! temporary name, then renamed; one still being written when stopped is removed).

use std::process::ExitCode;

use clap::Parser;

mod commands;

use worley_cli::args;

fn main() -> ExitCode {
    // SAFETY: first thing in `main`, before any other thread starts.
    unsafe { worley_gpu::set_runtime_dir_if_missing() };
    // Stopped (Ctrl-C, or SIGTERM or SIGHUP), it leaves no temporary file behind; 130 is the
    // code a shell gives a command stopped by Ctrl-C.
    let _ = ctrlc::set_handler(|| worley_cli::output::exit_removing_staged(130));
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            commands::note(format_args!("worley: {e:#}"));
            ExitCode::from(2)
        }
    }
}
