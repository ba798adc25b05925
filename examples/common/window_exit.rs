//! How the window examples end (`#[path]`-included): print what the run did, save the last
//! display if asked, or say in one line why the window could not run.

use std::process::ExitCode;

use frameless::window::RunReport;

/// The exit status of a window run: its report printed and, with `screenshot`, the last
/// display saved as PNG; with no display, the headless command to run instead.
pub fn finish(
    result: Result<RunReport, frameless::Error>,
    screenshot: Option<&std::path::Path>,
) -> ExitCode {
    match result {
        Ok(report) => {
            println!(
                "{} ticks, {} egui frames, {} pixels presented",
                report.ticks, report.egui_frames, report.pixels_presented
            );
            if let (Some(path), Some(display)) = (screenshot, &report.display)
                && let Err(e) = frameless::RgbaImage::from_display(display).save_png(path)
            {
                eprintln!("error: cannot write {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(frameless::Error::NoDisplay(_)) => {
            eprintln!(
                "error: no display to open a window on; run under `xvfb-run -a`, or render \
                 headless: cargo run --release --all-features --example render -- --scene drag"
            );
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
