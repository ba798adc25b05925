//! The window runner when its window is destroyed from outside (`xdotool windowclose`, as a
//! window manager or a killed client does): it exits cleanly with its report, no panic.
#![cfg(feature = "window")]

use std::process::Command;
use std::time::{Duration, Instant};

use frameless::window::{WindowOptions, run_egui};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;
const TITLE: &str = "frameless-window-closed-test";

#[test]
fn a_window_destroyed_from_outside_ends_the_run_cleanly() {
    if !support::has_display() {
        return;
    }
    let closer = std::thread::spawn(|| {
        let deadline = Instant::now() + Duration::from_secs(30);
        while Instant::now() < deadline {
            let found = Command::new("xdotool")
                .args(["search", "--name", &format!("^{TITLE}$")])
                .output()
                .expect("xdotool is installed (CI installs it)");
            let id = String::from_utf8_lossy(&found.stdout).trim().to_string();
            if !id.is_empty() {
                // Let it draw a few ticks first.
                std::thread::sleep(Duration::from_millis(500));
                let status = Command::new("xdotool")
                    .args(["windowclose", &id])
                    .status()
                    .unwrap();
                return status.success();
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        false
    });
    let mut demo = egui_demo_lib::DemoWindows::default();
    let options = WindowOptions {
        title: TITLE.into(),
        size: (640.0, 480.0),
        ..WindowOptions::default()
    };
    let report = run_egui(options, |ui| demo.ui(ui)).expect("a clean exit, with the report");
    assert!(
        closer.join().unwrap(),
        "xdotool found and closed the window"
    );
    assert!(report.ticks > 0 && report.egui_frames > 0, "{report:?}");
    assert!(
        report.display.is_some(),
        "the last display is in the report"
    );
}
