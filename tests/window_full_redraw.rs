//! The window runner at a 1x1 grid (under Xvfb in CI): full redraw rasterizes egui straight
//! into the display, with no phase image, and every present copies the whole window.
#![cfg(feature = "window")]

#[path = "common/window.rs"]
mod window;

#[test]
fn full_redraw_runs_in_a_real_window() {
    let png = "window-egui-demo-full-redraw.png";
    let Some((report, display)) = window::run_demo((700.0, 500.0), 1, 60, png) else {
        return;
    };
    // Every tick redraws everything, so every present copies the whole window.
    let area = display.size().area() as u64;
    assert_eq!(report.pixels_presented, report.ticks * area);
    // And every tick paints the whole display at full resolution.
    assert_eq!(report.pixels_painted, report.ticks * area);
}
