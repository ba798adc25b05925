//! The window tests' shared part (`#[path]`-included; a process can open one winit event
//! loop, so each window test is a binary of its own): egui's demo app run in a real window.

use frameless::testing::RgbaImage;
use frameless::window::{RunReport, WindowOptions, run_egui};
use frameless::{DisplayImage, Grid};

/// Runs egui_demo_lib's demo windows in a `size` window at `grid` for `ticks` ticks, saves the
/// last presented display as `target/<png>` (to look at), checks that the UI rendered and
/// returns the report and that display. `None` when there is no display to open a window on
/// (not allowed in CI, which must run the tests under `xvfb-run`).
pub fn run_demo(
    size: (f64, f64),
    grid: u32,
    ticks: u64,
    png: &str,
) -> Option<(RunReport, DisplayImage)> {
    let mut demo = egui_demo_lib::DemoWindows::default();
    let mut calls = 0u64;
    let options = WindowOptions {
        size,
        grid: Grid::new(grid).unwrap(),
        exit_after_ticks: Some(ticks),
        ..WindowOptions::default()
    };
    let result = run_egui(options, |ui| {
        calls += 1;
        demo.ui(ui);
    });
    let mut report = match result {
        Err(frameless::Error::NoDisplay(e)) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI must run this test under xvfb-run: {e}"
            );
            eprintln!("skipped: no display ({e}); run under `xvfb-run -a`");
            return None;
        }
        other => other.expect("the window opens and presents"),
    };
    assert_eq!(report.ticks, ticks);
    assert!(report.egui_frames >= 1 && report.egui_frames == calls);
    let display = report.display.take().expect("something was presented");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join(png);
    RgbaImage::from_display(&display).save_png(&path).unwrap();
    // The UI is there: text and widgets make many colours, the background is one.
    let mut colours: Vec<u32> = display.pixels().to_vec();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 50,
        "only {} colours: the UI did not render",
        colours.len()
    );
    Some((report, display))
}
