//! Guard band: clamps far-off-screen device geometry so tiny-skia's fixed-point filler can take it.
//!
//! tiny-skia 0.12 shifts path bounds for supersampling in `i32` and panics (or aborts, in a
//! release build's slice indexing) on coordinates far outside the pixmap
//! (linebender/tiny-skia#167). Catching that panic is not an option, so geometry that leaves
//! a generous box around the display is rewritten before it reaches tiny-skia.
//!
//! The rewrite is exact for filling inside the display:
//! - A line segment is split where it crosses the four lines bounding the outer box `S`, and
//!   every point is clamped into `S`. Clamping is a continuous retraction of the plane onto
//!   `S`, and the straight homotopy from a point to its clamped image never enters the interior
//!   of `S`, so the winding number of every point inside `S` is unchanged. Between the split
//!   points the clamp is affine, so clamping the end points clamps the whole piece.
//! - A curve whose control hull misses the inner box `G` (the display plus an anti-aliasing
//!   margin) is replaced by its chord: the region between them lies inside the hull, outside
//!   `G`. A curve whose hull lies inside `S` is kept as it is (clamping leaves it unchanged).
//!   Any other curve is split in two and each half is treated again.

use tiny_skia::{Path, PathBuilder, PathSegment, Rect};

/// Paths whose device bounds stay within this distance of the display are drawn untouched.
const UNGUARDED_MARGIN: f64 = 1024.0;
/// `G`: where the result must be exact. Covers the anti-aliasing footprint of the largest grid
/// (one phase pixel is up to 4 display pixels) with room to spare.
const INNER_MARGIN: f64 = 8.0;
/// `S`: the box geometry is clamped into.
const OUTER_MARGIN: f64 = 72.0;
/// Enough halvings to bring a curve spanning `f32::MAX` down to the margin between `G` and `S`.
const MAX_DEPTH: u32 = 140;

#[derive(Clone, Copy, Debug)]
struct Box2 {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Box2 {
    fn around(width: f64, height: f64, margin: f64) -> Box2 {
        Box2 {
            x0: -margin,
            y0: -margin,
            x1: width + margin,
            y1: height + margin,
        }
    }

    fn of_points(points: &[P]) -> Box2 {
        let mut b = Box2 {
            x0: f64::INFINITY,
            y0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y1: f64::NEG_INFINITY,
        };
        for p in points {
            b.x0 = b.x0.min(p.0);
            b.y0 = b.y0.min(p.1);
            b.x1 = b.x1.max(p.0);
            b.y1 = b.y1.max(p.1);
        }
        b
    }

    fn contains(&self, o: &Box2) -> bool {
        o.x0 >= self.x0 && o.y0 >= self.y0 && o.x1 <= self.x1 && o.y1 <= self.y1
    }

    fn misses(&self, o: &Box2) -> bool {
        o.x1 < self.x0 || o.x0 > self.x1 || o.y1 < self.y0 || o.y0 > self.y1
    }

    fn clamp(&self, p: P) -> P {
        (p.0.clamp(self.x0, self.x1), p.1.clamp(self.y0, self.y1))
    }
}

type P = (f64, f64);

/// Whether a device-space path with these bounds must be rewritten for a display of this size.
pub(crate) fn needs_guard(bounds: Rect, width: u32, height: u32) -> bool {
    let safe = Box2::around(f64::from(width), f64::from(height), UNGUARDED_MARGIN);
    let b = Box2 {
        x0: f64::from(bounds.left()),
        y0: f64::from(bounds.top()),
        x1: f64::from(bounds.right()),
        y1: f64::from(bounds.bottom()),
    };
    !safe.contains(&b)
}

/// Rewrites a device-space path so that every coordinate lies within a small margin of the
/// display. With `close_contours` (filling) every contour is closed explicitly, as a fill
/// closes it implicitly; without it (stroking hairlines) open contours stay open.
/// Returns `None` when nothing of the path is left to draw.
pub(crate) fn guard_path(
    path: &Path,
    width: u32,
    height: u32,
    close_contours: bool,
) -> Option<Path> {
    let (w, h) = (f64::from(width), f64::from(height));
    let mut clamper = Clamper {
        inner: Box2::around(w, h, INNER_MARGIN),
        outer: Box2::around(w, h, OUTER_MARGIN),
        out: PathBuilder::new(),
        current: (0.0, 0.0),
        start: (0.0, 0.0),
        open: false,
        close_contours,
    };
    let f = |p: tiny_skia::Point| (f64::from(p.x), f64::from(p.y));
    for segment in path.segments() {
        match segment {
            PathSegment::MoveTo(p) => clamper.move_to(f(p)),
            PathSegment::LineTo(p) => clamper.line_to(f(p)),
            PathSegment::QuadTo(c, p) => clamper.curve(&[clamper.current, f(c), f(p)], 0),
            PathSegment::CubicTo(c1, c2, p) => {
                clamper.curve(&[clamper.current, f(c1), f(c2), f(p)], 0)
            }
            PathSegment::Close => clamper.close(),
        }
    }
    clamper.end_contour();
    clamper.out.finish()
}

struct Clamper {
    inner: Box2,
    outer: Box2,
    out: PathBuilder,
    /// The unclamped current point.
    current: P,
    start: P,
    open: bool,
    close_contours: bool,
}

impl Clamper {
    fn emit_move(&mut self, p: P) {
        let q = self.outer.clamp(p);
        self.out.move_to(q.0 as f32, q.1 as f32);
    }

    fn emit_line(&mut self, p: P) {
        let q = self.outer.clamp(p);
        self.out.line_to(q.0 as f32, q.1 as f32);
    }

    fn move_to(&mut self, p: P) {
        self.end_contour();
        self.emit_move(p);
        self.current = p;
        self.start = p;
        self.open = true;
    }

    fn line_to(&mut self, b: P) {
        let a = self.current;
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut cuts = [f64::NAN; 4];
        for (slot, (edge, from, delta)) in cuts.iter_mut().zip([
            (self.outer.x0, a.0, dx),
            (self.outer.x1, a.0, dx),
            (self.outer.y0, a.1, dy),
            (self.outer.y1, a.1, dy),
        ]) {
            let t = (edge - from) / delta;
            if t > 0.0 && t < 1.0 {
                *slot = t;
            }
        }
        cuts.sort_by(|x, y| x.total_cmp(y));
        for t in cuts.into_iter().filter(|t| t.is_finite()) {
            self.emit_line((a.0 + t * dx, a.1 + t * dy));
        }
        self.emit_line(b);
        self.current = b;
    }

    fn curve(&mut self, points: &[P], depth: u32) {
        let end = points[points.len() - 1];
        let hull = Box2::of_points(points);
        if self.inner.misses(&hull) || depth >= MAX_DEPTH {
            self.line_to(end);
        } else if self.outer.contains(&hull) {
            // Inside `S` clamping is the identity, and the pen is already at points[0].
            let g = |p: P| (p.0 as f32, p.1 as f32);
            match *points {
                [_, c, p] => self.out.quad_to(g(c).0, g(c).1, g(p).0, g(p).1),
                [_, c1, c2, p] => {
                    self.out
                        .cubic_to(g(c1).0, g(c1).1, g(c2).0, g(c2).1, g(p).0, g(p).1)
                }
                _ => unreachable!("curves have 3 or 4 points"),
            }
            self.current = end;
        } else {
            let (left, right) = split_half(points);
            let k = points.len();
            self.curve(&left[..k], depth + 1);
            self.curve(&right[..k], depth + 1);
        }
    }

    fn close(&mut self) {
        if self.open {
            self.line_to(self.start);
            self.out.close();
            self.open = false;
        }
    }

    fn end_contour(&mut self) {
        if self.open && self.close_contours {
            self.close();
        }
        self.open = false;
    }
}

/// De Casteljau split at t = 1/2 of a quadratic (3 points) or cubic (4 points).
fn split_half(points: &[P]) -> ([P; 4], [P; 4]) {
    let mid = |a: P, b: P| ((a.0 + b.0) * 0.5, (a.1 + b.1) * 0.5);
    match *points {
        [p0, p1, p2] => {
            let (a, b) = (mid(p0, p1), mid(p1, p2));
            let m = mid(a, b);
            ([p0, a, m, m], [m, b, p2, p2])
        }
        [p0, p1, p2, p3] => {
            let (a, b, c) = (mid(p0, p1), mid(p1, p2), mid(p2, p3));
            let (d, e) = (mid(a, b), mid(b, c));
            let m = mid(d, e);
            ([p0, a, d, m], [m, e, c, p3])
        }
        _ => unreachable!("curves have 3 or 4 points"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use tiny_skia::{FillRule, Paint, Pixmap, Transform};

    fn render(path: &Path) -> Pixmap {
        let mut pixmap = Pixmap::new(40, 30).unwrap();
        let mut paint = Paint::default();
        paint.set_color_rgba8(255, 255, 255, 255);
        pixmap.fill_path(path, &paint, FillRule::Winding, Transform::identity(), None);
        pixmap
    }

    #[test]
    fn clamped_geometry_fills_the_same_pixels_inside_the_display() {
        // A triangle whose far corners lie 1e6 pixels away: small enough for tiny-skia to
        // draw it directly, so the guarded version can be compared with the original.
        let mut pb = PathBuilder::new();
        pb.move_to(10.5, 5.25);
        pb.line_to(1.0e6, 2.0e5);
        pb.line_to(-3.0e5, 1.0e6);
        pb.close();
        let path = pb.finish().unwrap();
        assert!(needs_guard(path.bounds(), 40, 30));
        let guarded = guard_path(&path, 40, 30, true).unwrap();
        let b = guarded.bounds();
        assert!(b.left() >= -72.0 && b.right() <= 112.0 && b.bottom() <= 102.0);
        let (want, got) = (render(&path), render(&guarded));
        let differing = want
            .pixels()
            .iter()
            .zip(got.pixels())
            .filter(|(a, b)| a != b)
            .count();
        // The split points are recomputed in f64 and rounded to f32: a pixel whose coverage
        // sits on a rounding boundary may differ by one level; none may differ by more.
        assert!(differing <= 2, "{differing} pixels differ");
    }

    #[test]
    fn huge_curves_are_reduced_without_changing_what_is_near_the_display() {
        let mut pb = PathBuilder::new();
        pb.move_to(-1.0e9, 15.0);
        pb.cubic_to(-1.0e9, -1.0e9, 1.0e9, -1.0e9, 1.0e9, 15.0);
        pb.quad_to(0.0, 1.0e9, -1.0e9, 15.0);
        pb.close();
        let path = pb.finish().unwrap();
        let guarded = guard_path(&path, 40, 30, true).unwrap();
        let b = guarded.bounds();
        assert!(b.left() >= -72.0 && b.top() >= -72.0 && b.right() <= 112.0 && b.bottom() <= 102.0);
        // The shape covers the whole display: every pixel must be filled.
        let pixmap = render(&guarded);
        assert!(pixmap.pixels().iter().all(|p| p.alpha() == 255));
    }
}
