//! The window runner in a real window (under Xvfb in CI): egui's demo app runs, presents
//! through softbuffer with buffer age, and shows the UI.
#![cfg(feature = "window")]

use frameless::window::{WindowOptions, run_egui};
use frameless::{Grid, RgbaImage};

#[test]
fn the_egui_demo_runs_in_a_real_window() {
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
    let mut calls = 0u64;
    let options = WindowOptions {
        size: (900.0, 640.0),
        grid: Grid::new(2).unwrap(),
        exit_after_ticks: Some(60),
        ..WindowOptions::default()
    };
    let report = run_egui(options, |ui| {
        calls += 1;
        demo.ui(ui);
    })
    .expect("the window opens and presents");
    assert_eq!(report.ticks, 60);
    assert!(report.egui_frames >= 1 && report.egui_frames == calls);
    let display = report.display.expect("something was presented");
    let image = RgbaImage::from_display(&display);
    image
        .save_png(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/window-egui-demo.png"
        ))
        .unwrap();
    // The UI is there: text and widgets make many colours, the background is one.
    let mut colours: Vec<u32> = display.pixels().to_vec();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 50,
        "only {} colours: the UI did not render",
        colours.len()
    );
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
