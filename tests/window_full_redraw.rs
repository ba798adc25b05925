//! The window runner at a 1x1 grid (under Xvfb in CI): full redraw rasterizes egui straight
//! into the display, with no phase image, and every present copies the whole window. (A
//! process can open one winit event loop, so this is a test binary of its own.)
#![cfg(feature = "window")]

use frameless::window::{WindowOptions, run_egui};
use frameless::{Grid, RgbaImage};

#[test]
fn full_redraw_runs_in_a_real_window() {
    let has_display =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if !has_display {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must run this test under xvfb-run"
        );
        eprintln!("skipped: no display; run under `xvfb-run -a`");
        return;
    }
    let mut demo = egui_demo_lib::DemoWindows::default();
    let options = WindowOptions {
        size: (700.0, 500.0),
        grid: Grid::new(1).unwrap(),
        exit_after_ticks: Some(60),
        ..WindowOptions::default()
    };
    let report = run_egui(options, |ui| demo.ui(ui)).expect("the window opens and presents");
    assert_eq!(report.ticks, 60);
    let display = report.display.expect("something was presented");
    RgbaImage::from_display(&display)
        .save_png(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/window-egui-demo-full-redraw.png"
        ))
        .unwrap();
    let mut colours: Vec<u32> = display.pixels().to_vec();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 50,
        "only {} colours: the UI did not render",
        colours.len()
    );
    // Every tick redraws everything, so every present copies the whole window.
    let area = display.size().area() as u64;
    assert_eq!(report.pixels_presented, report.ticks * area);
}
