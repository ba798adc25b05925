//! Idle is idle: once egui's demo has converged in a real window (under Xvfb in CI), the
//! runner runs no tick and no egui frame until input, a repaint request or a resize.
//! A process can open one winit event loop, so each grid runs in a child process of this
//! test binary.
#![cfg(feature = "window")]

use std::process::Command;
use std::time::{Duration, Instant};

use frameless::Grid;
use frameless::window::{WindowOptions, run_egui};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;
const CHILD: &str = "FRAMELESS_IDLE_GRID";
/// Which UI the child shows: `demo` (egui's demo windows, 800x600) or `lone` (one small
/// `egui::Window` fading in, in a 320x200 viewport).
const CHILD_UI: &str = "FRAMELESS_IDLE_UI";

/// Runs in a child: the UI for 3 s with no input, then prints what happened. Ignored in a
/// plain run: `a_converged_window_does_no_work` runs it, with the grid in `CHILD`.
#[test]
#[ignore = "run by a_converged_window_does_no_work in a process of its own"]
fn idle_child() {
    let n: u32 = std::env::var(CHILD)
        .ok()
        .and_then(|v| v.parse().ok())
        .expect("run by a_converged_window_does_no_work, which sets the grid");
    let lone = std::env::var(CHILD_UI).is_ok_and(|v| v == "lone");
    let started = Instant::now();
    let mut frames_after_first_second = 0u64;
    let mut demo = egui_demo_lib::DemoWindows::default();
    let options = WindowOptions {
        size: if lone { (320.0, 200.0) } else { (800.0, 600.0) },
        grid: Grid::new(n).unwrap(),
        exit_after: Some(Duration::from_secs(3)),
        ..WindowOptions::default()
    };
    let report = run_egui(options, |ui| {
        if started.elapsed() > Duration::from_secs(1) {
            frames_after_first_second += 1;
        }
        if lone {
            egui::Window::new("Lone").show(ui.ctx(), |ui| {
                ui.label("A window alone, fading in");
                let _ = ui.button("Press");
            });
        } else {
            demo.ui(ui);
        }
    })
    .expect("the window opens");
    println!(
        "RESULT ticks={} frames={} late_frames={frames_after_first_second}",
        report.ticks, report.egui_frames
    );
}

#[test]
fn a_converged_window_does_no_work() {
    if !support::has_display() {
        return;
    }
    // The lone window: a known limit of the README's until this was measured (it idles; it
    // was likely the runner taking egui-winit's repaint request on every redraw for egui's).
    for (n, ui) in [(1u32, "demo"), (2, "demo"), (4, "demo"), (2, "lone")] {
        let out = Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "idle_child", "--ignored", "--nocapture"])
            .env(CHILD, n.to_string())
            .env(CHILD_UI, ui)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "n = {n}, {ui}: {stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let line = stdout
            .lines()
            .find_map(|l| l.strip_prefix("RESULT "))
            .unwrap_or_else(|| panic!("n = {n}, {ui}: no result in {stdout}"));
        let value = |key: &str| -> u64 {
            line.split_whitespace()
                .find_map(|kv| kv.strip_prefix(key)?.strip_prefix('='))
                .unwrap()
                .parse()
                .unwrap()
        };
        let (ticks, frames, late) = (value("ticks"), value("frames"), value("late_frames"));
        println!(
            "n = {n}, {ui}: {ticks} ticks, {frames} egui frames, {late} after the first second"
        );
        // egui lays the demo out over its first few frames (windows sized, then faded in);
        // after that, with no input, nothing runs. Each frame is owed n^2 ticks at most.
        assert_eq!(
            late, 0,
            "n = {n}, {ui}: egui frames ran in the last two seconds"
        );
        assert!(
            ticks <= frames * u64::from(n * n) + 1,
            "n = {n}, {ui}: {ticks} ticks for {frames} egui frames"
        );
    }
}
