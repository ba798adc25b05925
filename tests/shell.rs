//! The demo shell in a real window under Xvfb: a window dragged by its title bar with
//! synthetic pointer input (xdotool), the X server's screen grabbed and compared with what
//! the shell presented, then the window closed from outside.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

fn xdotool(args: &[&str]) -> String {
    let out = Command::new("xdotool")
        .args(args)
        .output()
        .expect("xdotool (CI installs it)");
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

#[test]
fn the_shell_drags_a_window_shows_on_screen_what_it_presented_and_closes_cleanly() {
    if std::env::var_os("DISPLAY").is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must run this test under xvfb-run"
        );
        eprintln!("skipped: no display; run under `xvfb-run -a`");
        return;
    }
    let dir = std::env::temp_dir().join(format!("frameless-shell-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let presented = dir.join("presented.png");
    let screen = dir.join("screen.png");
    // Paused: once the drag is over, nothing moves, so the screen can be grabbed still.
    let start = || {
        Command::new(support::example("shell"))
            .args(["--paused", "--screenshot", presented.to_str().unwrap()])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    // Once in four CI runs the window did not appear within 30 s (not reproduced since; the
    // cause is not known). A second start is allowed, and the first one's state is reported.
    let mut found = None;
    for attempt in 1..=2 {
        let mut shell = start();
        let deadline = Instant::now() + Duration::from_secs(30);
        let window = loop {
            let id = xdotool(&["search", "--name", "^frameless shell$"]);
            if !id.is_empty() {
                break Some(id);
            }
            if let Some(status) = shell.try_wait().unwrap() {
                let out = shell.wait_with_output().unwrap();
                panic!(
                    "the shell exited ({status}) before its window appeared: {}",
                    String::from_utf8_lossy(&out.stderr)
                );
            }
            if Instant::now() >= deadline {
                break None;
            }
            std::thread::sleep(Duration::from_millis(100));
        };
        match window {
            Some(id) => {
                found = Some((shell, id));
                break;
            }
            None => {
                eprintln!("attempt {attempt}: the shell's window did not appear in 30 s");
                shell.kill().ok();
                shell.wait().ok();
            }
        }
    }
    let (shell, window) = found.expect("the shell's window never appeared, twice");
    std::thread::sleep(Duration::from_millis(800));
    // Drag the Notes window (title bar at y 70..96) by 200, 100, in small steps.
    xdotool(&["mousemove", "150", "80"]);
    xdotool(&["mousedown", "1"]);
    for k in 1..=20 {
        xdotool(&[
            "mousemove",
            &format!("{}", 150 + 10 * k),
            &format!("{}", 80 + 5 * k),
        ]);
        std::thread::sleep(Duration::from_millis(30));
    }
    xdotool(&["mouseup", "1"]);
    // Move the pointer off the desktop windows and let the display converge and refine.
    xdotool(&["mousemove", "1000", "700"]);
    std::thread::sleep(Duration::from_millis(1500));
    let grab = Command::new("import")
        .args([
            "-window",
            "root",
            "-crop",
            "1100x720+0+0",
            "+repage",
            screen.to_str().unwrap(),
        ])
        .status()
        .expect("ImageMagick's import (CI installs it)");
    assert!(grab.success());
    xdotool(&["windowclose", &window]);
    let out = shell.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let presented = frameless::RgbaImage::load_png(&presented).unwrap();
    let screen = frameless::RgbaImage::load_png(&screen).unwrap();
    // The X server shows exactly what the shell presented (buffer-age presents included).
    let c = frameless::diff::compare(&presented, &screen).unwrap();
    assert_eq!(
        c.differing_pixels, 0,
        "screen and presented display differ: {c}"
    );
    // The Notes window moved: its blue title bar is at the new place, not the old.
    let blue = |x, y| presented.pixel(x, y).map(|p| p[2] > 150 && p[0] < 100);
    assert_eq!(
        blue(360, 180),
        Some(true),
        "the title bar is not where it was dragged to"
    );
    assert_eq!(
        blue(100, 80),
        Some(false),
        "the title bar is still at its old place"
    );
}
