//! HiDPI under Xvfb: at scale factors 1.25, 1.5 and 2 (`WINIT_X11_SCALE_FACTOR`) egui's demo
//! window is its logical size times the scale in pixels, the X server's screen shows exactly
//! what the runner presented, and once idle that is exactly `run_offscreen` at the same
//! pixels per point.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::time::Duration;

use frameless::Grid;
use frameless::testing::RgbaImage;
use frameless::window::{UiApp, WindowOptions, run_egui, run_offscreen};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "../examples/common/x11_drive.rs"]
#[allow(dead_code, reason = "shared with window_cost, each uses a part")]
mod x11_drive;

/// The logical size: at scale 2 it still fits xvfb-run's default 1280x1024 screen.
const POINTS: (u32, u32) = (600, 400);

/// Pixels differing between two images of the same size.
fn differing(a: &RgbaImage, b: &RgbaImage) -> usize {
    assert_eq!(a.size(), b.size());
    a.data()
        .chunks(4)
        .zip(b.data().chunks(4))
        .filter(|(p, q)| p[..3] != q[..3])
        .count()
}

#[test]
fn scaled_windows_show_what_they_present_and_what_offscreen_renders() {
    if !support::has_display() {
        return;
    }
    let x11 = x11_drive::X11::connect().unwrap();
    // The pointer away from the window, so that nothing is hovered.
    x11.move_to(1279, 1023).unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/hidpi");
    std::fs::create_dir_all(&dir).unwrap();
    for scale in [1.25f32, 1.5, 2.0] {
        let presented = dir.join(format!("presented-{scale}.png"));
        let size = format!("{}x{}", POINTS.0, POINTS.1);
        let scale_factor = scale.to_string();
        let (app, window) = x11
            .start(
                &support::example("egui_demo"),
                &[
                    "--size",
                    &size,
                    "--grid",
                    "2",
                    "--seconds",
                    "3",
                    "--screenshot",
                    presented.to_str().unwrap(),
                ],
                &[("WINIT_X11_SCALE_FACTOR", &scale_factor)],
            )
            .unwrap();
        // Converged and idle well before this (the last tick comes at about 0.3 s).
        std::thread::sleep(Duration::from_millis(2000));
        let (w, h) = (
            (POINTS.0 as f32 * scale).round() as u32,
            (POINTS.1 as f32 * scale).round() as u32,
        );
        let (ox, oy) = x11.origin(window).unwrap();
        let screen_png = dir.join(format!("screen-{scale}.png"));
        support::grab_screen(&screen_png, (ox, oy), w, h);
        let out = app.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "scale {scale}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let presented = RgbaImage::load_png(&presented).unwrap();
        assert_eq!(
            (presented.size().width(), presented.size().height()),
            (w, h),
            "scale {scale}: the display is not the window's physical size"
        );
        let screen = RgbaImage::load_png(&screen_png).unwrap();
        let off = differing(&presented, &screen);
        assert_eq!(
            off, 0,
            "scale {scale}: {off} screen pixels differ from the presented"
        );
        let mut demo = egui_demo_lib::DemoWindows::default();
        let options = WindowOptions {
            size: (f64::from(POINTS.0), f64::from(POINTS.1)),
            grid: Grid::new(2).unwrap(),
            pixels_per_point: Some(scale),
            ..WindowOptions::default()
        };
        let report = run_offscreen(&options, UiApp(|ui: &mut egui::Ui| demo.ui(ui)), 10_000);
        let offscreen = RgbaImage::from_display(&report.unwrap().display.unwrap());
        offscreen
            .save_png(dir.join(format!("offscreen-{scale}.png")))
            .unwrap();
        let off = differing(&presented, &offscreen);
        assert_eq!(
            off, 0,
            "scale {scale}: {off} pixels differ from run_offscreen"
        );
    }
}

#[test]
fn a_window_refuses_a_pixels_per_point_of_its_own() {
    let options = WindowOptions {
        pixels_per_point: Some(2.0),
        ..WindowOptions::default()
    };
    let e = run_egui(options, |_| {}).unwrap_err();
    assert!(matches!(e, frameless::Error::PixelsPerPoint(_)), "{e}");
}

#[test]
fn offscreen_refuses_a_scale_out_of_range() {
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY, 100.0] {
        let options = WindowOptions {
            pixels_per_point: Some(bad),
            ..WindowOptions::default()
        };
        let e = run_offscreen(&options, UiApp(|_: &mut egui::Ui| {}), 10).unwrap_err();
        assert!(e.to_string().contains("0.25 to 8"), "{bad}: {e}");
    }
}
