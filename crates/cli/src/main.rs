//! `worley`: render, animate and export cellular materials, list their parameters, benchmark
//! the backends, and make the gallery.
//!
//! `main` parses the flags, runs the command, and decides the exit code in one place: 0 on
//! success, 2 on any error (each reported as one clear message), with no output file left
//! half-written (files are written to a temporary name, then renamed).

use std::process::ExitCode;

use clap::Parser;

mod commands;

use worley_cli::args;

fn main() -> ExitCode {
    // SAFETY: first thing in `main`, before any other thread starts.
    unsafe { worley_gpu::set_runtime_dir_if_missing() };
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            commands::note(format_args!("worley: {e:#}"));
            ExitCode::from(2)
        }
    }
}
