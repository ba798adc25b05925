//! The window layer with content of the app's own: tiny-skia below an egui UI, in one tick,
//! in a real window (under Xvfb in CI), converging and then idling.
#![cfg(feature = "window")]

use std::time::Duration;

use frameless::tiny_skia::{Paint, Rect, Transform};
use frameless::window::{WindowApp, WindowOptions, run};
use frameless::{Grid, PhaseTarget};

struct Desktop {
    frames: u64,
}

// One event loop per process: this file holds one window test.

impl WindowApp for Desktop {
    fn ui(&mut self, ui: &mut egui::Ui) {
        self.frames += 1;
        // (A lone egui::Window in this small viewport keeps egui asking for frames: its fade-in
        // restarts every frame. That is noted for follow-up; a label idles as it should.)
        egui::Frame::new()
            .fill(egui::Color32::from_rgb(30, 30, 60))
            .inner_margin(8.0)
            .show(ui, |ui| {
                ui.label("egui, drawn over tiny-skia in the same tick");
                ui.label("and a second line of text");
            });
    }

    fn paint_below(&mut self, target: &mut PhaseTarget) {
        let mut paint = Paint::default();
        paint.set_color_rgba8(200, 40, 40, 255);
        let s = target.display_size();
        let rect = Rect::from_xywh(0.0, 0.0, s.width() as f32, s.height() as f32).unwrap();
        target
            .canvas()
            .fill_rect(rect, &paint, Transform::identity());
    }

    fn paints_below(&self) -> bool {
        true
    }
}

#[test]
fn tiny_skia_below_egui_in_one_window_converges_and_idles() {
    let options = WindowOptions {
        size: (480.0, 320.0),
        grid: Grid::N2,
        exit_after: Some(Duration::from_secs(3)),
        ..WindowOptions::default()
    };
    let mut app = Desktop { frames: 0 };
    let report = match run(options, &mut app) {
        Err(frameless::Error::NoDisplay(e)) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "CI must run this under xvfb-run: {e}"
            );
            return;
        }
        other => other.expect("the window opens"),
    };
    let display = report.display.expect("something was presented");
    // The desktop is red where the UI is not, and the UI is there.
    assert_eq!(display.pixel(470, 310), Some(0x00c8_2828));
    let mut colours: Vec<u32> = display.pixels().to_vec();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 20, "only {} colours: no UI", colours.len());
    // Three seconds with no input: a few egui frames to lay out, the ticks they owe, and the
    // refinement of the tiny-skia content; nothing like a tick per frame of wall time.
    assert!(
        report.ticks < 60,
        "{} ticks, {} egui frames in 3 s: not idle",
        report.ticks,
        report.egui_frames
    );
}
