//! Property tests over random shapes, sizes, transforms and grids. Each asserts an invariant
//! of the convergence tests; failures found are frozen as named tests at the bottom.
//!
//! `PROPTEST_CASES=2000 cargo test --release --test stability` runs longer.

use frameless::testing::RgbaImage;
use frameless::tiny_skia::{FillRule, Paint, PathBuilder, Rect, Stroke, Transform};
use frameless::{Compositor, Grid, PhaseTarget, Settings, Size};
use proptest::prelude::*;

/// 64 cases each by default, or `PROPTEST_CASES`.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64)
}

fn settings(n: u32) -> Settings {
    Settings::new(Grid::new(n).unwrap())
}

/// Checks that each tick of a cycle writes exactly its phase's pixels, with a colour unique
/// to the tick, and that the cycle writes every pixel once.
fn written_once_per_cycle(w: u32, h: u32, n: u32) -> Result<(), TestCaseError> {
    let grid = Grid::new(n).unwrap();
    let mut c = Compositor::new(Size::new(w, h).unwrap(), Settings::new(grid));
    let colour = |tick: u64| [(tick * 37 + 1) as u8, (tick * 11 + 3) as u8, 200, 255];
    c.tick(|t| t.clear(colour(t.tick())));
    let mut writes = vec![0u8; (w * h) as usize];
    let mut before = c.display().pixels().to_vec();
    for _ in 0..grid.phase_count() {
        let report = c.tick(|t| t.clear(colour(t.tick())));
        let [r, g, b, _] = colour(report.tick);
        let want = (u32::from(r) << 16) | (u32::from(g) << 8) | u32::from(b);
        for (i, (old, new)) in before.iter().zip(c.display().pixels()).enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            if x % n == report.phase.dx() && y % n == report.phase.dy() {
                prop_assert_eq!(*new, want);
                writes[i] += 1;
            } else {
                prop_assert_eq!(new, old);
            }
        }
        before = c.display().pixels().to_vec();
    }
    prop_assert!(writes.iter().all(|&k| k == 1));
    Ok(())
}

fn polygon_paint(target: &mut PhaseTarget, points: &[(f32, f32)], anti_alias: bool) {
    let mut pb = PathBuilder::new();
    pb.move_to(points[0].0, points[0].1);
    for p in &points[1..] {
        pb.line_to(p.0, p.1);
    }
    pb.close();
    if let Some(path) = pb.finish() {
        let mut paint = Paint {
            anti_alias,
            ..Paint::default()
        };
        paint.set_color_rgba8(250, 200, 40, 255);
        target
            .canvas()
            .fill_path(&path, &paint, FillRule::EvenOdd, Transform::identity());
    }
}

fn converge(size: Size, n: u32, ticks: u32, paint: &dyn Fn(&mut PhaseTarget)) -> RgbaImage {
    let mut c = Compositor::new(size, settings(n));
    for _ in 0..ticks {
        c.tick(paint);
    }
    RgbaImage::from_display(c.display())
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 == 0.0 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    ((p.0 - a.0 - t * dx).powi(2) + (p.1 - a.1 - t * dy).powi(2)).sqrt()
}

/// How near an edge a pixel centre may be for rounding to flip it: tiny-skia snaps edges to
/// 1/64 of a pixel of the image it draws into, which is 1/64 of a phase pixel, n/64 display
/// pixels; with the rounding of both renders, twice that.
fn flip_distance(n: u32) -> f64 {
    2.0 * f64::from(n) / 64.0
}

/// Where an aliased polygon's converged display differs from full redraw, the pixel centre is
/// within rounding distance of an edge. Returns the largest distance seen. `error` display
/// pixels are added to both coordinates of every point in the phases only: a phase transform
/// that far off, for showing that the property catches one.
fn residual_only_at_edges(
    w: u32,
    h: u32,
    n: u32,
    points: &[(f32, f32)],
    error: f32,
) -> Result<f64, TestCaseError> {
    let size = Size::new(w, h).unwrap();
    let paint = |t: &mut PhaseTarget| polygon_paint(t, points, false);
    let moved: Vec<(f32, f32)> = points
        .iter()
        .map(|&(x, y)| (x + error, y + error))
        .collect();
    let off = |t: &mut PhaseTarget| polygon_paint(t, &moved, false);
    let full = converge(size, 1, 1, &paint);
    let frameless = converge(size, n, n * n, &off);
    let mut worst = 0.0f64;
    for y in 0..h {
        for x in 0..w {
            if full.pixel(x, y) != frameless.pixel(x, y) {
                let centre = (f64::from(x) + 0.5, f64::from(y) + 0.5);
                let d = (0..points.len())
                    .map(|i| {
                        let (a, b) = (points[i], points[(i + 1) % points.len()]);
                        let f = |p: (f32, f32)| (f64::from(p.0), f64::from(p.1));
                        segment_distance(centre, f(a), f(b))
                    })
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
                prop_assert!(
                    d <= flip_distance(n),
                    "({x},{y}) differs but is {d} px from every edge (n = {n})"
                );
            }
        }
    }
    Ok(worst)
}

fn awkward_f32() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(f32::NAN),
        Just(f32::INFINITY),
        Just(f32::NEG_INFINITY),
        Just(1e30f32),
        Just(-1e9f32),
        Just(1e9f32),
        Just(0.0f32),
        -1e6f32..1e6f32,
        -2.0f32..2.0f32,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn every_pixel_is_written_once_per_cycle(w in 1u32..90, h in 1u32..70, n in 1u32..=4) {
        written_once_per_cycle(w, h, n)?;
    }

    #[test]
    fn aliased_polygons_differ_from_full_redraw_only_at_their_edges(
        w in 8u32..70,
        h in 8u32..50,
        n in 2u32..=4,
        points in prop::collection::vec((-10.0f32..80.0, -10.0f32..60.0), 3..8),
    ) {
        residual_only_at_edges(w, h, n, &points, 0.0)?;
    }

    #[test]
    fn random_shapes_converge_in_one_cycle_and_stay(
        n in 1u32..=4,
        aa in any::<bool>(),
        shapes in prop::collection::vec((0.0f32..60.0, 0.0f32..40.0, 0.5f32..30.0, 0.0f32..6.0), 1..6),
    ) {
        let size = Size::new(61, 41).unwrap();
        let paint = |t: &mut PhaseTarget| {
            let mut canvas = t.canvas();
            for (k, &(x, y, r, width)) in shapes.iter().enumerate() {
                let mut paint = Paint { anti_alias: aa, ..Paint::default() };
                paint.set_color_rgba8(40 * k as u8, 255 - 30 * k as u8, 128, 200);
                if let Some(circle) = PathBuilder::from_circle(x, y, r) {
                    canvas.fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
                    let stroke = Stroke { width, ..Stroke::default() };
                    canvas.stroke_path(&circle, &paint, &stroke, Transform::from_rotate_at(17.0, x, y));
                }
            }
        };
        let once = converge(size, n, n * n, &paint);
        let twice = converge(size, n, 3 * n * n, &paint);
        prop_assert_eq!(once, twice);
    }

    #[test]
    fn awkward_transforms_and_coordinates_never_panic_and_keep_the_rest(
        n in 1u32..=4,
        aa in any::<bool>(),
        m in prop::array::uniform6(awkward_f32()),
        corners in prop::array::uniform4(prop_oneof![-1e9f32..1e9, -100.0f32..100.0]),
        width in awkward_f32(),
    ) {
        let size = Size::new(40, 30).unwrap();
        let marker = |t: &mut PhaseTarget| {
            let mut paint = Paint { anti_alias: aa, ..Paint::default() };
            paint.set_color_rgba8(0, 0, 255, 255);
            t.canvas().fill_rect(Rect::from_xywh(30.0, 20.0, 8.0, 8.0).unwrap(), &paint, Transform::identity());
        };
        let messy = |t: &mut PhaseTarget| {
            let ts = Transform::from_row(m[0], m[1], m[2], m[3], m[4], m[5]);
            let mut paint = Paint { anti_alias: aa, ..Paint::default() };
            paint.set_color_rgba8(255, 0, 0, 255);
            let mut pb = PathBuilder::new();
            pb.move_to(corners[0], corners[1]);
            pb.line_to(corners[2], corners[1]);
            pb.quad_to(corners[2], corners[3], corners[0], corners[3]);
            pb.close();
            if let Some(path) = pb.finish() {
                let mut canvas = t.canvas();
                canvas.fill_path(&path, &paint, FillRule::Winding, ts);
                canvas.fill_path(&path, &paint, FillRule::EvenOdd, Transform::identity());
                let stroke = Stroke { width, ..Stroke::default() };
                canvas.stroke_path(&path, &paint, &stroke, ts);
                canvas.stroke_path(&path, &paint, &stroke, Transform::identity());
            }
            marker(t);
        };
        let got = converge(size, n, n * n, &messy);
        // Whatever the shape did, the marker drawn after it is intact. (Its outermost pixels
        // are partly covered when anti-aliased: the n x n footprint reaches past its edge.)
        for (x, y) in [(32, 22), (34, 24), (35, 25)] {
            prop_assert_eq!(got.pixel(x, y), Some([0, 0, 255, 255]));
        }
    }
}

/// The edge property above guards the phase transform: a transform off by half a display
/// pixel (the `(n-1)/2` centring left out is that at n = 2) must fail it, and so must a
/// quarter pixel. Without the error, a concrete polygon's worst residual sits inside the bound.
#[test]
fn the_edge_property_fails_for_a_phase_error_of_a_quarter_pixel_or_more() {
    let points = [(3.3, 2.1), (57.9, 9.7), (31.2, 44.6), (8.8, 30.05)];
    for n in 2..=4 {
        let worst = residual_only_at_edges(64, 48, n, &points, 0.0).unwrap();
        assert!(worst <= flip_distance(n), "n = {n}: {worst}");
        for error in [0.5, 0.25] {
            assert!(
                residual_only_at_edges(64, 48, n, &points, error).is_err(),
                "n = {n}: a phase error of {error} px passes the edge property"
            );
        }
    }
}
