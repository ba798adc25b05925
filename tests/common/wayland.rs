//! What the Wayland tests share (`#[path]`-included): where a window's presented pixels are
//! on a compositor's screenshot, where the tests' images go, and a window example's report.

use std::path::{Path, PathBuf};
use std::process::Command;

use frameless::testing::RgbaImage;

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
