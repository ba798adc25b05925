//! The two examples a newcomer starts from, run as a user runs them, in a window under Xvfb:
//! the X server's screen shows their content, the tiny-skia loop stops ticking once its scene
//! is still, and both close cleanly when the window manager's close button is pressed.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::time::Duration;

use frameless::testing::RgbaImage;

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "../examples/common/x11_drive.rs"]
#[allow(dead_code, reason = "shared with window_cost, each uses a part")]
mod x11_drive;

static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Starts example `name`, waits `settle`, grabs its `w` x `h` window from the X server's
/// screen, then closes it as a window manager does: what it printed and what was shown.
fn run(name: &str, settle: Duration, (w, h): (u32, u32)) -> (String, RgbaImage) {
    // One window at a time: with no window manager, windows open over each other.
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let x = x11_drive::X11::connect().expect("the X server");
    let (child, window) = x
        .start(&support::example(name), &[], &[])
        .expect("a window");
    std::thread::sleep(settle);
    let origin = x.origin(window).expect("its place");
    let png = std::env::temp_dir().join(format!("frameless-{name}-{}.png", std::process::id()));
    support::grab_screen(&png, origin, w, h);
    x.close(window).expect("closed");
    let out = child.wait_with_output().expect("it ends");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name}: {stdout} {stderr}");
    (stdout, RgbaImage::load_png(&png).expect("the grab"))
}

#[test]
fn the_tiny_skia_loop_shows_its_circle_and_stops_ticking_once_still() {
    if !support::has_display() {
        return;
    }
    // Two seconds: the circle slides for 60 ticks, then 4 phases and a refinement settle it.
    let (stdout, screen) = run("tiny_skia_window", Duration::from_secs(2), (640, 300));
    // The circle at its last place (x = 80 + 4 * 60), in its colour; the background black.
    assert_eq!(
        screen.pixel(320, 150),
        Some([230, 120, 60, 255]),
        "{stdout}"
    );
    assert_eq!(screen.pixel(20, 20), Some([0, 0, 0, 255]));
    assert_eq!(
        screen.pixel(80, 150),
        Some([0, 0, 0, 255]),
        "the first place is cleared"
    );
    let ticks: u64 = stdout
        .split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no tick count in {stdout:?}"));
    // Ticks ran as fast as the loop asked for them while the circle moved: a loop that did
    // not stop would have run thousands in two seconds.
    assert!((60..200).contains(&ticks), "{ticks} ticks: {stdout}");
    assert!(stdout.contains("settled: true"), "{stdout}");
}

#[test]
fn the_egui_window_shows_its_app() {
    if !support::has_display() {
        return;
    }
    let (stdout, screen) = run("egui_window", Duration::from_secs(2), (640, 400));
    // egui's dark panel, and the heading's light text on it.
    let panel = screen.pixel(600, 380).expect("inside");
    let light = (0..400)
        .flat_map(|x| (0..60).map(move |y| (x, y)))
        .filter(|&(x, y)| screen.pixel(x, y).is_some_and(|p| p[0] > 180))
        .count();
    assert!(panel[0] < 60 && panel[1] < 60, "{panel:?}");
    assert!(
        light > 50,
        "no heading text on the screen: {light} light pixels"
    );
    assert!(stdout.contains("egui frames"), "{stdout}");
}
