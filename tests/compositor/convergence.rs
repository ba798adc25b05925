//! Convergence of still scenes and the write-once-per-cycle invariant, through the public API.
#![cfg(feature = "scenes")]

use frameless::testing::scenes::{self, SceneOptions};
use frameless::testing::{RgbaImage, diff};
use frameless::{Compositor, Grid, Settings, Size};

fn size(w: u32, h: u32) -> Size {
    Size::new(w, h).unwrap()
}

fn still(anti_alias: bool) -> Box<dyn scenes::Scene> {
    scenes::builtin(
        "still",
        SceneOptions {
            anti_alias,
            ..SceneOptions::default()
        },
    )
    .unwrap()
}

/// Runs `ticks` ticks of the still scene and returns the display after each.
fn run_still(n: u32, anti_alias: bool, ticks: u32) -> Vec<RgbaImage> {
    let mut scene = still(anti_alias);
    let mut c = Compositor::new(size(480, 270), Settings::new(Grid::new(n).unwrap()));
    (0..ticks)
        .map(|_| {
            scenes::tick(&mut c, scene.as_mut());
            RgbaImage::from_display(c.display())
        })
        .collect()
}

fn full_render(anti_alias: bool) -> RgbaImage {
    let d = scenes::reference(
        still(anti_alias).as_mut(),
        size(480, 270),
        Settings::default(),
        0.0,
    );
    RgbaImage::from_display(&d)
}

#[test]
fn still_scene_converges_after_exactly_n_squared_ticks() {
    for n in 2..=4 {
        let k = (n * n) as usize;
        let frames = run_still(n, true, 2 * k as u32 + 1);
        assert_ne!(
            frames[k - 2],
            frames[k - 1],
            "n = {n}: converged before n^2 ticks"
        );
        for later in &frames[k..] {
            assert_eq!(&frames[k - 1], later, "n = {n}: changed after n^2 ticks");
        }
    }
}

/// Aliased: the converged display is full redraw except for edge pixels whose centre lies
/// within tiny-skia's fixed-point rounding of an edge (the paper's Figure 6). Measured at
/// 480x270, where the full render has 8,505 edge pixels: 128 (n = 2), 240 (n = 3), 280
/// (n = 4) differ, most of them on the long, almost horizontal lines, where a 1/64-pixel
/// rounding moves a step by many pixels. The bounds leave about 10% for other platforms'
/// float rounding.
#[test]
fn aliased_still_scene_converges_to_full_redraw_but_a_handful_of_edge_pixels() {
    let full = full_render(false);
    for (n, bound) in [(2, 141), (3, 264), (4, 308)] {
        let converged = run_still(n, false, n * n).pop().unwrap();
        let c = diff::compare(&full, &converged).unwrap();
        println!("n = {n}: {c}");
        assert!(c.differing_pixels <= bound, "n = {n}: {c}");
        assert!(c.differing_pixels > 0, "n = {n}: suspiciously exact: {c}");
    }
}

/// Anti-aliased: coverage is computed over the phase pixel's n x n display-pixel footprint,
/// so edges converge softer and one-pixel detail (the scene's checkerboard) to its average.
/// Measured PSNR against full redraw: 26.64 dB (n = 2), 24.09 dB (n = 3), 22.38 dB (n = 4);
/// the bounds sit 0.5 dB below.
#[test]
fn antialiased_still_scene_converges_close_to_full_redraw() {
    let full = full_render(true);
    for (n, bound) in [(2, 26.1), (3, 23.5), (4, 21.8)] {
        let converged = run_still(n, true, n * n).pop().unwrap();
        let c = diff::compare(&full, &converged).unwrap();
        println!("n = {n}: {c}");
        assert!(c.psnr >= bound, "n = {n}: {c}");
    }
}

/// The oracle for tiny-skia content is tiny-skia itself, as Skia's PNGs are for tiny-skia's
/// own tests: every built-in scene's full redraw (n = 1, one tick) is byte for byte what its
/// recording gives played with tiny-skia's own calls into a plain `Pixmap` cleared to the
/// scene's background, in the display's `0x00RRGGBB` (premultiplied channels, as over black).
#[test]
fn full_redraw_of_every_builtin_scene_is_plain_tiny_skias_render() {
    let names = scenes::BUILTIN.iter().copied().chain(["dashboard"]);
    for name in names {
        for anti_alias in [true, false] {
            for (w, h, time) in [(320, 200, 0u64), (321, 199, 7)] {
                let options = SceneOptions {
                    anti_alias,
                    ..SceneOptions::default()
                };
                let mut scene = scenes::builtin(name, options).unwrap();
                let background = scene.background();
                let display = size(w, h);
                let mut pixmap = frameless::tiny_skia::Pixmap::new(w, h).unwrap();
                for px in pixmap.data_mut().chunks_exact_mut(4) {
                    px.copy_from_slice(&background);
                }
                let recording = scene.record(display, time as f64).expect("scenes record");
                assert!(recording.play_into_pixmap(&mut pixmap.as_mut()));
                drop(recording);
                let want: Vec<u32> = pixmap
                    .data()
                    .chunks_exact(4)
                    .map(|p| u32::from(p[0]) << 16 | u32::from(p[1]) << 8 | u32::from(p[2]))
                    .collect();
                let settings = Settings::new(Grid::FULL).with_background(background);
                let mut c = Compositor::starting_at_tick(display, settings, time);
                scenes::tick(&mut c, scene.as_mut());
                let off = want
                    .iter()
                    .zip(c.display().pixels())
                    .filter(|(a, b)| a != b)
                    .count();
                assert_eq!(
                    off, 0,
                    "{name}, anti-aliasing {anti_alias}, {w}x{h} at tick {time}: {off} pixels off"
                );
            }
        }
    }
}

/// Paints every phase pixel with a colour unique to the tick, so the display shows which tick
/// last wrote each pixel; checks that each tick of a cycle writes exactly its phase.
fn assert_written_once_per_cycle(w: u32, h: u32, n: u32) {
    let grid = Grid::new(n).unwrap();
    let mut c = Compositor::new(size(w, h), Settings::new(grid));
    let colour = |tick: u64| [(tick * 37 + 1) as u8, (tick * 11 + 3) as u8, 200, 255];
    let paint = |c: &mut Compositor| {
        c.tick(|t| {
            let rgba = colour(t.tick());
            t.clear(rgba);
        })
    };
    // The first tick fills every block; from then on each tick writes only its phase.
    paint(&mut c);
    let mut writes = vec![0u8; (w * h) as usize];
    let mut before = c.display().pixels().to_vec();
    for _ in 0..grid.phase_count() {
        let report = paint(&mut c);
        let after = c.display().pixels();
        let [r, g, b, _] = colour(report.tick);
        let want = (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b);
        for (i, (old, new)) in before.iter().zip(after).enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let in_phase = x % n == report.phase.dx() && y % n == report.phase.dy();
            if in_phase {
                assert_eq!(
                    *new, want,
                    "{w}x{h} n={n}: ({x},{y}) not written by its phase"
                );
                writes[i] += 1;
            } else {
                assert_eq!(new, old, "{w}x{h} n={n}: ({x},{y}) written out of phase");
            }
        }
        before = after.to_vec();
    }
    assert!(
        writes.iter().all(|&k| k == 1),
        "{w}x{h} n={n}: a pixel was not written once"
    );
}

#[test]
fn every_pixel_is_written_exactly_once_per_cycle() {
    for (w, h) in [
        (1, 1),
        (3, 5),
        (2, 2),
        (5, 3),
        (7, 1),
        (1, 9),
        (17, 13),
        (64, 48),
    ] {
        for n in 1..=4 {
            assert_written_once_per_cycle(w, h, n);
        }
    }
}

#[test]
fn every_pixel_is_written_exactly_once_per_cycle_at_1921x1081() {
    for n in 1..=4 {
        assert_written_once_per_cycle(1921, 1081, n);
    }
}

#[test]
fn ticks_follow_the_papers_order_for_n2() {
    let mut c = Compositor::new(size(8, 8), Settings::new(Grid::new(2).unwrap()));
    let offsets: Vec<_> = (0..8)
        .map(|_| {
            let p = c.tick(|_| {}).phase;
            (p.dx(), p.dy())
        })
        .collect();
    // Top-left, bottom-right, top-right, bottom-left, repeat.
    assert_eq!(
        offsets,
        [
            (0, 0),
            (1, 1),
            (1, 0),
            (0, 1),
            (0, 0),
            (1, 1),
            (1, 0),
            (0, 1)
        ]
    );
}

#[test]
fn first_tick_shows_a_complete_blocky_image() {
    // Nothing stays at the initial background: the first tick replicates each phase pixel
    // over its block.
    let mut c = Compositor::new(size(9, 7), Settings::new(Grid::new(3).unwrap()));
    c.tick(|t| t.clear([10, 20, 30, 255]));
    assert!(c.display().pixels().iter().all(|&p| p == 0x000a_141e));
}

#[test]
fn resizes_never_show_stale_pixels_and_converge_again() {
    let mut scene = still(true);
    for n in 1..=4 {
        let settings = Settings::new(Grid::new(n).unwrap());
        let mut c = Compositor::new(size(200, 120), settings);
        for _ in 0..5 {
            scenes::tick(&mut c, scene.as_mut());
        }
        for (w, h) in [(131, 77), (1, 1), (3, 5), (240, 160)] {
            c.resize(size(w, h));
            // Before the next tick the display is the background, never the old content.
            assert!(c.display().pixels().iter().all(|&p| p == 0));
            scenes::tick(&mut c, scene.as_mut());
            let mut fresh = Compositor::new(size(w, h), settings);
            for _ in 1..n * n {
                scenes::tick(&mut c, scene.as_mut());
            }
            // A fresh compositor at the same size, run from the same phase, converges to the
            // same image.
            for _ in 0..n * n {
                scenes::tick(&mut fresh, scene.as_mut());
            }
            assert_eq!(c.display(), fresh.display(), "n = {n}, {w}x{h}");
        }
    }
}

#[test]
fn switching_grids_converges_to_the_new_grids_image() {
    let mut scene = still(false);
    let mut c = Compositor::new(size(160, 90), Settings::new(Grid::new(4).unwrap()));
    for _ in 0..7 {
        scenes::tick(&mut c, scene.as_mut());
    }
    c.set_grid(Grid::new(2).unwrap());
    let mut fresh = Compositor::new(size(160, 90), Settings::new(Grid::new(2).unwrap()));
    for _ in 0..4 {
        scenes::tick(&mut c, scene.as_mut());
        scenes::tick(&mut fresh, scene.as_mut());
    }
    assert_eq!(c.display(), fresh.display());
}

#[test]
fn presenting_with_buffer_age_writes_only_what_the_buffer_lacks() {
    let mut c = Compositor::new(size(10, 6), Settings::new(Grid::new(2).unwrap()));
    let mut front = vec![0u32; 60];
    c.tick(|t| t.clear([1, 2, 3, 255]));
    let first = c.present_into(&mut front, 0).unwrap();
    assert!(first.full_copy && first.pixels_written == 60);
    c.tick(|t| t.clear([9, 9, 9, 255]));
    let second = c.present_into(&mut front, 1).unwrap();
    assert_eq!((second.full_copy, second.pixels_written), (false, 15));
    assert_eq!(front, c.display().window_words());
    // A double-buffered back buffer (age 2) misses the last two ticks.
    let mut back = front.clone();
    c.tick(|t| t.clear([7, 7, 7, 255]));
    c.present_into(&mut front, 1).unwrap();
    c.tick(|t| t.clear([5, 5, 5, 255]));
    let stats = c.present_into(&mut back, 2).unwrap();
    assert_eq!(stats.pixels_written, 30);
    assert_eq!(back, c.display().window_words());
    assert!(c.present_into(&mut vec![0; 59], 1).is_err());
}
