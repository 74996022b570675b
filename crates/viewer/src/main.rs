//! `worley-viewer`: the interactive viewer. Errors (a bad material, preset or value, no window)
//! are one message and exit code 2.

use std::process::ExitCode;

use clap::Parser;
use worley_gpu::Gpu;
use worley_viewer::{Options, Outcome, Viewer, native_options};

fn main() -> ExitCode {
    // SAFETY: first thing in `main`, before any other thread starts.
    unsafe { worley_gpu::set_runtime_dir_if_missing() };
    match run(&Options::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("worley-viewer: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(options: &Options) -> anyhow::Result<()> {
    let start = options.start()?;
    let gpu = if options.cpu {
        Err("asked for with --cpu".to_string())
    } else {
        Gpu::new().map_err(|e| {
            eprintln!("worley-viewer: drawing on the CPU: {e}");
            "no GPU adapter".to_string()
        })
    };
    let native = native_options(options.size, gpu.as_ref().ok());
    let outcome = Outcome::default();
    let result = outcome.clone();
    eframe::run_native(
        "worley-viewer",
        native,
        Box::new(move |cc| Ok(Box::new(Viewer::new(cc.wgpu_render_state.as_ref(), gpu, start, result)))),
    )
    .map_err(|e| anyhow::anyhow!("cannot open the window: {e}"))?;
    let failed = outcome.lock().ok().and_then(|mut e| e.take());
    match failed {
        Some(e) => Err(anyhow::anyhow!(e)),
        None => Ok(()),
    }
}
