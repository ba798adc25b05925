//! What the Wayland tests share (`#[path]`-included): where a window's presented pixels are
//! on a compositor's screenshot, where the tests' images go, and a window example's report.

use std::path::{Path, PathBuf};
use std::process::Command;

use frameless::Grid;
use frameless::testing::RgbaImage;
use frameless::window::{UiApp, WindowOptions, run_offscreen};

/// Where `part` lies in `screen`, and how many of its pixels differ there (colour channels
/// and alpha, which must be opaque): the place where its middle row shows exactly and the
/// fewest pixels differ, if any. A compositor places a new window where it likes.
pub fn find(screen: &RgbaImage, part: &RgbaImage) -> Option<((u32, u32), usize)> {
    fn row(image: &RgbaImage, x: u32, y: u32, len: u32) -> &[u8] {
        let width = image.size().width() as usize;
        let at = (y as usize * width + x as usize) * 4;
        &image.data()[at..at + len as usize * 4]
    }
    let (sw, sh) = (screen.size().width(), screen.size().height());
    let (w, h) = (part.size().width(), part.size().height());
    let mut best: Option<((u32, u32), usize)> = None;
    for y in 0..=sh.checked_sub(h)? {
        for x in 0..=sw.checked_sub(w)? {
            if row(screen, x, y + h / 2, w) != row(part, 0, h / 2, w) {
                continue;
            }
            let differing = (0..h)
                .flat_map(|k| {
                    row(screen, x, y + k, w)
                        .chunks(4)
                        .zip(row(part, 0, k, w).chunks(4))
                })
                .filter(|(a, b)| a != b)
                .count();
            if best.is_none_or(|(_, d)| differing < d) {
                best = Some(((x, y), differing));
            }
        }
    }
    best
}

/// A directory of this test's own for the images it writes.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/wayland")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The "last tick at S s" of a window example's report.
pub fn last_tick(stdout: &str) -> f64 {
    stdout
        .split("last tick at ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no last tick in {stdout}"))
}

/// `program` set up to run as a client of the compositor whose socket is `socket` in
/// `runtime` (its `XDG_RUNTIME_DIR`), with no X display.
pub fn client(program: impl AsRef<std::ffi::OsStr>, runtime: &Path, socket: &str) -> Command {
    let mut command = Command::new(program);
    command
        .env("XDG_RUNTIME_DIR", runtime)
        .env("WAYLAND_DISPLAY", socket)
        .env_remove("DISPLAY");
    command
}

/// Checks egui's demo as a window example showed it, `points` in size at `scale`, under the
/// compositor (`what` names the case in failures): the display is the window's physical
/// size; presents followed the buffer's age (after the first buffers, each copied whole, a
/// tick copies only the phases missed, so not every tick copied the whole display); the
/// screen shows exactly what was presented; and that is what `run_offscreen` renders at the
/// same scale.
pub fn check_demo(
    what: &str,
    (stdout, screen, presented): (&str, &RgbaImage, &RgbaImage),
    points: (u32, u32),
    scale: u32,
) {
    assert_eq!(
        (presented.size().width(), presented.size().height()),
        (points.0 * scale, points.1 * scale),
        "{what}: the display is not the window's physical size"
    );
    let count = |word: &str| -> u64 {
        stdout
            .split(word)
            .next()
            .and_then(|head| head.split_whitespace().last())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{what}: no '{word}' in {stdout}"))
    };
    let (ticks, copied) = (count(" ticks,"), count(" pixels presented"));
    let area = u64::from(points.0 * scale * points.1 * scale);
    assert!(
        ticks > 2 && copied < ticks * area,
        "{what}: {ticks} ticks copied {copied} pixels of {area}: every present was whole"
    );
    let found = find(screen, presented);
    assert!(
        found.is_some_and(|(_, differing)| differing == 0),
        "{what}: the screen does not show what was presented: {found:?}"
    );
    assert!(
        offscreen_demo(points, scale) == *presented,
        "{what}: the window is not what run_offscreen renders at {scale} pixels per point"
    );
}

/// egui's demo as `run_offscreen` renders it settled at n = 2, `points` in size at `scale`
/// pixels per point: what a window of the demo must show.
pub fn offscreen_demo(points: (u32, u32), scale: u32) -> RgbaImage {
    let mut demo = egui_demo_lib::DemoWindows::default();
    let options = WindowOptions {
        size: (f64::from(points.0), f64::from(points.1)),
        grid: Grid::new(2).unwrap(),
        pixels_per_point: Some(scale as f32),
        ..WindowOptions::default()
    };
    let report = run_offscreen(&options, UiApp(|ui: &mut egui::Ui| demo.ui(ui)), 10_000);
    RgbaImage::from_display(&report.unwrap().display.unwrap())
}
