//! The window runner in a real window (under Xvfb in CI): egui's demo app runs, presents
//! through softbuffer with buffer age, and shows the UI.
#![cfg(feature = "window")]

#[path = "common/window.rs"]
mod window;

#[test]
fn the_egui_demo_runs_in_a_real_window() {
    let Some((report, display)) = window::run_demo((900.0, 640.0), 2, 60, "window-egui-demo.png")
    else {
        return;
    };
    // With buffer age, a tick presents about 1/n^2 of the window, not all of it.
    let area = display.size().area() as u64;
    println!(
        "presented {} pixels over {} ticks of {area}",
        report.pixels_presented, report.ticks
    );
    assert!(
        report.pixels_presented < report.ticks * area / 2,
        "every present copied the whole window"
    );
}
