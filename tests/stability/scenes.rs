//! Hard cases stay numerically stable: far from the origin, slow and stopping motion, long
//! runs, resize storms and extreme sizes.
//!
//! Long cases are sized for CI. `FRAMELESS_LONG=1 cargo test --release --test stability`
//! runs them ten times longer (or larger, where that is what stresses them).
#![cfg(feature = "scenes")]

use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::testing::{RgbaImage, diff};
use frameless::tiny_skia::{FillRule, Paint, PathBuilder, Rect, Stroke, Transform};
use frameless::{Compositor, Grid, PhaseTarget, Settings, Size};

use crate::support::{self, long};

fn size(w: u32, h: u32) -> Size {
    Size::new(w, h).unwrap()
}

fn settings(n: u32) -> Settings {
    Settings::new(Grid::new(n).unwrap())
}

/// Shapes built at `offset + (x, y)` in f32, drawn with `translate(-offset)`: a scene that
/// lives far from the origin and is panned back onto the screen. With `snapped`, the same
/// shapes are built at the origin from the coordinates the far scene ends up with on screen,
/// `f32(offset + x) - offset`, so both draw exactly the same device geometry.
struct Far {
    offset: f32,
    anti_alias: bool,
    /// Draw through the raw pixmap and `tiny_skia_transform` instead of the canvas.
    raw: bool,
    snapped: bool,
}

impl Far {
    fn new(offset: f32, anti_alias: bool) -> Far {
        Far {
            offset,
            anti_alias,
            raw: false,
            snapped: false,
        }
    }
}

impl Scene for Far {
    fn paint(&mut self, target: &mut PhaseTarget, _time: f64) {
        let o = self.offset;
        let snapped = self.snapped;
        // A coordinate as the far scene stores it, or as it lands on screen.
        let c = |v: f32| {
            let stored = o + v;
            if snapped {
                (f64::from(stored) - f64::from(o)) as f32
            } else {
                stored
            }
        };
        let pan = if snapped {
            Transform::identity()
        } else {
            Transform::from_translate(-o, -o)
        };
        let mut paint = Paint {
            anti_alias: self.anti_alias,
            ..Paint::default()
        };
        let mut shapes = Vec::new();
        // A circle from explicit points (a builder like push_oval would compute its control
        // points at the far coordinates, which is another geometry).
        let (cx, cy, r) = (40.3f32, 30.7f32, 21.2f32);
        let k = r * 0.552_284_8;
        let mut pb = PathBuilder::new();
        pb.move_to(c(cx + r), c(cy));
        pb.cubic_to(c(cx + r), c(cy + k), c(cx + k), c(cy + r), c(cx), c(cy + r));
        pb.cubic_to(c(cx - k), c(cy + r), c(cx - r), c(cy + k), c(cx - r), c(cy));
        pb.cubic_to(c(cx - r), c(cy - k), c(cx - k), c(cy - r), c(cx), c(cy - r));
        pb.cubic_to(c(cx + k), c(cy - r), c(cx + r), c(cy - k), c(cx + r), c(cy));
        pb.close();
        shapes.push((pb.finish().unwrap(), [230, 120, 60]));
        let mut pb = PathBuilder::new();
        pb.move_to(c(70.2), c(8.9));
        pb.line_to(c(118.6), c(20.1));
        pb.line_to(c(90.4), c(61.3));
        pb.close();
        shapes.push((pb.finish().unwrap(), [90, 200, 120]));
        let r = Rect::from_ltrb(c(10.25), c(60.5), c(110.75), c(68.25)).unwrap();
        shapes.push((PathBuilder::from_rect(r), [240, 240, 240]));
        let mut pb = PathBuilder::new();
        pb.move_to(c(5.0), c(75.0));
        pb.cubic_to(c(40.0), c(50.0), c(80.0), c(95.0), c(125.0), c(70.0));
        let curve = pb.finish().unwrap();
        let stroke = Stroke {
            width: 2.5,
            ..Stroke::default()
        };
        if self.raw {
            let t = target.tiny_skia_transform(pan);
            let mut pixmap = target.pixmap();
            for (path, [r, g, b]) in &shapes {
                paint.set_color_rgba8(*r, *g, *b, 255);
                pixmap.fill_path(path, &paint, FillRule::Winding, t, None);
            }
            paint.set_color_rgba8(250, 250, 90, 255);
            pixmap.stroke_path(&curve, &paint, &stroke, t, None);
        } else {
            let mut canvas = target.canvas();
            for (path, [r, g, b]) in &shapes {
                paint.set_color_rgba8(*r, *g, *b, 255);
                canvas.fill_path(path, &paint, FillRule::Winding, pan);
            }
            paint.set_color_rgba8(250, 250, 90, 255);
            canvas.stroke_path(&curve, &paint, &stroke, pan);
        }
    }
}

fn converged(scene: &mut dyn Scene, display: Size, n: u32) -> RgbaImage {
    let mut c = Compositor::new(display, settings(n));
    for _ in 0..n * n {
        c.tick(|t| scene.paint(t, 0.0));
    }
    RgbaImage::from_display(c.display())
}

fn full(scene: &mut dyn Scene, display: Size) -> RgbaImage {
    RgbaImage::from_display(&scenes::reference(scene, display, Settings::default(), 0.0))
}

/// Differing pixels between frameless (converged) and full redraw.
fn residual(scene: &mut Far, n: u32) -> usize {
    let d = size(130, 100);
    let (f, c) = (full(scene, d), converged(scene, d, n));
    diff::compare(&f, &c).unwrap().differing_pixels
}

/// Panned back from 1e5 or 1e7, the canvas draws exactly the device geometry the same shapes
/// have at the origin, so frameless and full redraw are each bit-identical to their origin
/// renders, anti-aliased or not, for every grid: nothing is lost to the distance beyond what
/// f32 already lost in storing the coordinates.
#[test]
fn far_from_the_origin_renders_exactly_as_the_same_geometry_at_the_origin() {
    let d = size(130, 100);
    for offset in [1e5, 1e7] {
        for anti_alias in [false, true] {
            for n in 1..=4 {
                let mut far = Far::new(offset, anti_alias);
                let mut near = Far {
                    snapped: true,
                    ..Far::new(offset, anti_alias)
                };
                let cmp = diff::compare(&converged(&mut far, d, n), &converged(&mut near, d, n));
                let cmp = cmp.unwrap();
                assert!(
                    cmp.is_identical(),
                    "offset {offset:e}, aa {anti_alias}, n = {n}: {cmp}"
                );
            }
        }
    }
}

/// And so frameless is as close to full redraw far away as at the origin.
#[test]
fn far_from_the_origin_frameless_matches_full_redraw_as_well_as_at_the_origin() {
    for n in 2..=4 {
        for offset in [1e5, 1e7] {
            let far = residual(&mut Far::new(offset, false), n);
            let near = residual(
                &mut Far {
                    snapped: true,
                    ..Far::new(offset, false)
                },
                n,
            );
            println!("n = {n}, offset {offset:e}: {far} pixels differ from full redraw");
            assert_eq!(far, near, "n = {n}, offset {offset:e}");
        }
    }
}

/// Measured at 1e7, n = 2: the raw route differs from full redraw in 261 pixels, the canvas
/// in 39 (the residual the same geometry has at the origin).
#[test]
fn the_raw_route_loses_the_phase_offset_at_1e7_and_the_canvas_does_not() {
    let canvas = residual(&mut Far::new(1e7, false), 2);
    let raw = residual(
        &mut Far {
            raw: true,
            ..Far::new(1e7, false)
        },
        2,
    );
    println!("offset 1e7, n = 2: canvas {canvas} pixels differ, raw route {raw}");
    assert!(raw > 4 * canvas.max(10), "raw {raw}, canvas {canvas}");
    // Near the origin the two routes agree.
    assert_eq!(
        residual(
            &mut Far {
                raw: true,
                ..Far::new(0.0, false)
            },
            2
        ),
        residual(&mut Far::new(0.0, false), 2)
    );
}

/// Where f32 itself gives out: at 1e7 coordinates are spaced one pixel apart, so the shapes
/// snap to whole pixels. Full redraw changes the same way; frameless follows full redraw.
#[test]
fn at_1e7_f32_snaps_the_geometry_for_full_redraw_too() {
    let d = size(130, 100);
    let near = full(&mut Far::new(0.0, false), d);
    let far = full(&mut Far::new(1e7, false), d);
    let moved = diff::compare(&near, &far).unwrap().differing_pixels;
    println!("full redraw at 1e7 against the origin: {moved} pixels differ");
    assert!(
        moved > 100,
        "f32 spacing at 1e7 is 1 px; the full render must change ({moved})"
    );
    let still_exact = full(&mut Far::new(1e5, false), d);
    assert!(diff::compare(&near, &still_exact).unwrap().differing_pixels < moved / 4);
}

/// A scene that moves at `velocity` pixels per tick until `stop`, then stays.
struct Moving {
    velocity: f64,
    stop: f64,
}

impl Scene for Moving {
    fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
        let x = 20.0 + self.velocity * time.min(self.stop);
        let mut paint = Paint::default();
        paint.set_color_rgba8(240, 200, 60, 255);
        let mut canvas = target.canvas();
        let ts = Transform::from_translate(x as f32, 10.0);
        canvas.fill_path(
            &PathBuilder::from_circle(0.0, 12.0, 9.5).unwrap(),
            &paint,
            FillRule::Winding,
            ts,
        );
        canvas.fill_rect(Rect::from_xywh(-6.0, 26.0, 30.0, 4.5).unwrap(), &paint, ts);
    }
}

/// The largest change of any channel of any pixel from one tick to the next, while moving.
fn largest_step(c: &mut Compositor, scene: &mut Moving, n: u32) -> u32 {
    let mut last = c.display().clone();
    let mut max_step = 0u32;
    for k in 0..scene.stop as u32 {
        scenes::tick(c, scene);
        if k > n * n {
            for (a, b) in last.pixels().iter().zip(c.display().pixels()) {
                for s in [0, 8, 16] {
                    max_step = max_step.max(((a >> s) & 0xff).abs_diff((b >> s) & 0xff));
                }
            }
        }
        last = c.display().clone();
    }
    max_step
}

/// At 0.01 px a tick, full redraw itself steps by up to 60 levels: tiny-skia supersamples
/// 4x4, so a vertical edge flips four sub-samples at once (a quarter of the contrast).
/// Frameless steps no more than that, also while the shapes slide over the right border;
/// once the motion stops it settles in one cycle.
#[test]
fn slow_motion_is_smooth_and_stopping_motion_converges_exactly() {
    let stop = if long() { 20_000.0 } else { 2_000.0 };
    let full_step = {
        let mut c = Compositor::new(size(56, 48), settings(1));
        largest_step(
            &mut c,
            &mut Moving {
                velocity: 0.01,
                stop,
            },
            1,
        )
    };
    assert!(full_step > 0, "the scene must move");
    for n in 1..=4 {
        let mut scene = Moving {
            velocity: 0.01,
            stop,
        };
        let mut c = Compositor::new(size(56, 48), settings(n));
        let max_step = largest_step(&mut c, &mut scene, n);
        println!("n = {n}: largest step {max_step} levels (full redraw: {full_step})");
        assert!(
            max_step <= full_step,
            "n = {n}: a pixel jumped {max_step} levels in one tick"
        );
        for _ in 0..n * n {
            scenes::tick(&mut c, &mut scene);
        }
        // Stopped at `stop`: after one more cycle the display is the still image, exactly.
        let mut frozen = Moving {
            velocity: 0.01,
            stop,
        };
        let want = {
            let mut f = Compositor::new(size(56, 48), settings(n));
            for _ in 0..n * n {
                f.tick(|t| frozen.paint(t, stop));
            }
            f.display().clone()
        };
        assert_eq!(
            c.display(),
            &want,
            "n = {n}: not converged one cycle after stopping"
        );
        for _ in 0..2 * n * n {
            scenes::tick(&mut c, &mut scene);
            assert_eq!(c.display(), &want, "n = {n}: oscillates after converging");
        }
    }
}

fn small_still(target: &mut PhaseTarget) {
    let mut paint = Paint::default();
    paint.set_color_rgba8(10, 200, 120, 255);
    let mut canvas = target.canvas();
    canvas.fill_path(
        &PathBuilder::from_circle(4.0, 3.0, 2.6).unwrap(),
        &paint,
        FillRule::Winding,
        Transform::identity(),
    );
}

#[test]
fn a_million_ticks_do_not_drift_or_overflow() {
    let ticks: u64 = if long() { 10_000_000 } else { 1_000_000 };
    for (n, start) in [(3, 0), (4, u64::MAX - ticks / 2)] {
        let mut c = Compositor::starting_at_tick(size(7, 6), settings(n), start);
        let mut reference = Compositor::new(size(7, 6), settings(n));
        for _ in 0..n * n {
            reference.tick(small_still);
        }
        let phases = u64::from(n * n);
        let mut expected_phase = (start % phases) as u32;
        for k in 0..ticks {
            let report = c.tick(small_still);
            assert_eq!(report.phase.index(), expected_phase, "n = {n}, tick {k}");
            expected_phase = (expected_phase + 1) % (n * n);
            if k % 100_003 == 99_999 {
                assert_eq!(
                    c.display(),
                    reference.display(),
                    "n = {n}, drifted by tick {k}"
                );
            }
        }
        assert_eq!(c.display(), reference.display());
        assert_eq!(c.next_tick(), start.saturating_add(ticks));
    }
}

#[test]
fn resize_storms_never_show_stale_pixels_and_converge_again() {
    let resizes = if long() { 3000 } else { 300 };
    let options = SceneOptions {
        anti_alias: true,
        ..SceneOptions::default()
    };
    let mut scene = scenes::builtin("still", options).unwrap();
    for n in 1..=4 {
        // SplitMix64, for reproducible storms.
        let mut seed = support::SplitMix64(u64::from(n));
        let mut c = Compositor::new(size(50, 40), settings(n));
        for k in 0..resizes {
            let (w, h) = match k % 10 {
                0 => (1, 1),
                1 => (0, (seed.next() % 50) as u32),
                2 => ((seed.next() % 4 + 1) as u32, (seed.next() % 4 + 1) as u32),
                _ => ((seed.next() % 160) as u32, (seed.next() % 120 + 1) as u32),
            };
            let before = c.display().clone();
            match Size::new(w, h) {
                Err(_) => {
                    // A refused size never reaches the compositor: the display is untouched.
                    assert!(w == 0 || h == 0);
                    assert_eq!(c.display(), &before);
                    continue;
                }
                Ok(s) if s == c.size() => {
                    // Resizing to the current size is a no-op.
                    c.resize(s);
                    assert_eq!(c.display(), &before);
                    continue;
                }
                Ok(s) => c.resize(s),
            }
            // The first tick after the resize equals a fresh compositor's first tick at the
            // same phase: every pixel is freshly written, nothing stale survives. The ticks
            // after it stay equal too.
            let mut fresh = Compositor::starting_at_tick(c.size(), settings(n), c.next_tick());
            let ticks = 1 + seed.next() % u64::from(2 * n * n);
            for t in 0..ticks {
                scenes::tick(&mut c, scene.as_mut());
                scenes::tick(&mut fresh, scene.as_mut());
                assert_eq!(
                    c.display(),
                    fresh.display(),
                    "n = {n}, resize {k} to {w}x{h}, tick {t}"
                );
            }
        }
    }
}

/// Rectangles whose edges sit on quarter pixels: no pixel centre is near an edge, so no
/// rounding can flip one and convergence must be exact.
struct QuarterRects;

impl Scene for QuarterRects {
    fn paint(&mut self, target: &mut PhaseTarget, _time: f64) {
        let mut paint = Paint {
            anti_alias: false,
            ..Paint::default()
        };
        let mut canvas = target.canvas();
        for (k, (x, y, w, h)) in [
            (0.25, 0.25, 1.0, 2.5),
            (1.75, 0.75, 2.5, 1.0),
            (-3.0, 2.25, 9.0, 0.5),
        ]
        .into_iter()
        .enumerate()
        {
            paint.set_color_rgba8(60 * k as u8 + 60, 200, 255 - 50 * k as u8, 255);
            let r = Rect::from_xywh(x, y, w, h).unwrap();
            canvas.fill_path(
                &PathBuilder::from_rect(r),
                &paint,
                FillRule::Winding,
                Transform::identity(),
            );
        }
    }
}

#[test]
fn grids_larger_than_the_display_converge_to_full_redraw() {
    let mut scene = QuarterRects;
    for (w, h) in [(1, 1), (2, 3), (3, 3), (1, 7), (5, 2)] {
        let d = size(w, h);
        let f = full(&mut scene, d);
        for n in 2..=4 {
            let cmp = diff::compare(&f, &converged(&mut scene, d, n)).unwrap();
            assert!(cmp.is_identical(), "{w}x{h} at n = {n}: {cmp}");
        }
    }
}

#[test]
fn extreme_sizes_render_and_converge() {
    // 8192 x 8192 (256 MiB a display): tiny-skia tiles pixmaps above 8191 for full redraw,
    // phases are 4096 and 2048 wide. Long mode uses the maximum, 16384.
    let side = if long() { Size::MAX_DIMENSION } else { 8192 };
    let d = size(side, side);
    let options = SceneOptions {
        anti_alias: false,
        ..SceneOptions::default()
    };
    let mut scene = scenes::builtin("spin", options).unwrap();
    let f = full(scene.as_mut(), d);
    let c = converged(scene.as_mut(), d, 4);
    let cmp = diff::compare(&f, &c).unwrap();
    println!("{side}x{side}, n = 4: {cmp}");
    assert!(cmp.psnr > 30.0, "{cmp}");
    // The thinnest extremes.
    for (w, h) in [(Size::MAX_DIMENSION, 1), (1, Size::MAX_DIMENSION)] {
        let mut c = Compositor::new(size(w, h), settings(3));
        for _ in 0..9 {
            scenes::tick(&mut c, scene.as_mut());
        }
        assert_eq!(c.display().pixels().len(), (w * h) as usize);
    }
}

/// Regression (found by the long slow-motion run): `Canvas::fill_rect` extended a rectangle
/// past the display border only once its edge reached the border, so at n = 4 a rectangle
/// sliding out jumped 120 levels in one tick. The extension is continuous now.
#[test]
fn regression_border_extension_of_rects_is_continuous() {
    let d = size(40, 20);
    for n in 2..=4 {
        let mut last: Option<RgbaImage> = None;
        for k in 0..=300 {
            let right = 37.5 + k as f32 * 0.01;
            let scene = |t: &mut PhaseTarget| {
                let mut paint = Paint::default();
                paint.set_color_rgba8(255, 255, 255, 255);
                let r = Rect::from_ltrb(10.0, 5.0, right, 15.0).unwrap();
                t.canvas().fill_rect(r, &paint, Transform::identity());
            };
            let mut c = Compositor::new(d, settings(n));
            for _ in 0..n * n {
                c.tick(scene);
            }
            let img = RgbaImage::from_display(c.display());
            if let Some(prev) = &last {
                let cmp = diff::compare(prev, &img).unwrap();
                // An edge moving 0.01 px changes coverage by at most a quarter of the
                // contrast (tiny-skia's 4x4 supersampling), 64 levels.
                assert!(
                    cmp.max_channel_diff <= 64,
                    "n = {n}, right edge {right}: {cmp}"
                );
            }
            last = Some(img);
        }
    }
}
