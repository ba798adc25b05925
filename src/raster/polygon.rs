//! Convex polygons: egui's flat fans scanned a row at a time from their boundary edges, with
//! rectangles that later opaque fills hide skipped.

use super::*;

/// The most rectangles a [`ConvexPolygon`] skips as hidden.
pub(crate) const MAX_HIDDEN: usize = 3;

/// A boundary edge of a convex polygon with the rows (pixel centres) it spans.
#[derive(Clone, Copy, Debug)]
pub(super) struct ChainEdge {
    edge: Edge,
    /// Fixed-point y where the edge starts (its top).
    y0: i64,
    /// Fixed-point y where it ends (its bottom).
    y1: i64,
}

/// A flat-coloured convex polygon (what egui's fan of a rounded rectangle or circle fill is),
/// scanned a row at a time from its active boundary edges instead of once per fan triangle.
/// It uses exactly the fan's boundary edge functions and biases, so it covers exactly the
/// pixels the fan's triangles cover.
#[derive(Clone, Debug)]
pub(crate) struct ConvexPolygon {
    /// Edges going up (inside to their right: lower bounds on x), by y.
    left: Vec<ChainEdge>,
    /// Edges going down (upper bounds on x), by y.
    right: Vec<ChainEdge>,
    /// Horizontal edges: each row is wholly inside or outside them.
    level: Vec<Edge>,
    bounds: PixelBox,
    /// Display pixels that a later opaque item overwrites whatever is under them: not
    /// drawn (see [`ConvexPolygon::hide`]).
    hidden: Vec<PixelBox>,
}

impl ConvexPolygon {
    /// The polygon through `v` (a fan's apex first, then its rim), or `None` unless it is
    /// strictly convex with one winding (then the caller draws the triangles instead).
    pub(crate) fn new(v: &[Fixed]) -> Option<ConvexPolygon> {
        let k = v.len();
        if k < 3 {
            return None;
        }
        let cross =
            |a: Fixed, b: Fixed, c: Fixed| (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        let sign = cross(v[0], v[1], v[2]).signum();
        if sign == 0 {
            return None;
        }
        for i in 0..k {
            if cross(v[i], v[(i + 1) % k], v[(i + 2) % k]).signum() != sign {
                return None;
            }
        }
        // Turning must sum to one revolution: a strictly convex, simple polygon.
        let mut angle = 0.0f64;
        for i in 0..k {
            let (a, b, c) = (v[i], v[(i + 1) % k], v[(i + 2) % k]);
            let (d1, d2) = (
                ((b.x - a.x) as f64, (b.y - a.y) as f64),
                ((c.x - b.x) as f64, (c.y - b.y) as f64),
            );
            angle += (d1.0 * d2.1 - d1.1 * d2.0).atan2(d1.0 * d2.0 + d1.1 * d2.1);
        }
        if (angle.abs() - std::f64::consts::TAU).abs() > 1e-3 {
            return None;
        }
        let mut polygon = ConvexPolygon {
            left: Vec::new(),
            right: Vec::new(),
            level: Vec::new(),
            bounds: PixelBox {
                x0: 0,
                y0: 0,
                x1: 0,
                y1: 0,
            },
            hidden: Vec::new(),
        };
        let (mut min_x, mut max_x, mut min_y, mut max_y) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
        for i in 0..k {
            // Walk so that the area is positive, as Triangle does.
            let (p, q) = if sign > 0 {
                (v[i], v[(i + 1) % k])
            } else {
                (v[(i + 1) % k], v[i])
            };
            let edge = edge_of(p, q);
            let chain = ChainEdge {
                edge,
                y0: p.y.min(q.y),
                y1: p.y.max(q.y),
            };
            match edge.step_x {
                s if s > 0 => polygon.left.push(chain),
                s if s < 0 => polygon.right.push(chain),
                _ => polygon.level.push(edge),
            }
            min_x = min_x.min(p.x);
            max_x = max_x.max(p.x);
            min_y = min_y.min(p.y);
            max_y = max_y.max(p.y);
        }
        polygon.left.sort_by_key(|e| e.y0);
        polygon.right.sort_by_key(|e| e.y0);
        polygon.bounds = PixelBox {
            x0: (min_x - HALF + ONE - 1).div_euclid(ONE),
            y0: (min_y - HALF + ONE - 1).div_euclid(ONE),
            x1: (max_x - HALF).div_euclid(ONE) + 1,
            y1: (max_y - HALF).div_euclid(ONE) + 1,
        };
        Some(polygon)
    }

    /// Display pixels whose centres may be inside, end exclusive.
    pub(crate) fn bounds(&self) -> PixelBox {
        self.bounds
    }

    /// Whether the centre of display pixel `(x, y)` is inside, by the fill rule.
    fn covers(&self, x: i64, y: i64) -> bool {
        let (cx, cy) = (x * ONE + HALF, y * ONE + HALF);
        let inside = |e: &Edge| e.origin + e.step_x * cx + e.step_y * cy + e.bias >= 0;
        self.left.iter().all(|c| inside(&c.edge))
            && self.right.iter().all(|c| inside(&c.edge))
            && self.level.iter().all(inside)
    }

    /// A rectangle of display pixels that the polygon covers entirely, found by shrinking
    /// its bounds evenly until all four corner pixels are covered (the polygon is convex, so
    /// then every pixel between them is), or `None`.
    pub(crate) fn inscribed(&self) -> Option<PixelBox> {
        let b = self.bounds;
        let shrunk = |k: i64| PixelBox {
            x0: b.x0 + k,
            y0: b.y0 + k,
            x1: b.x1 - k,
            y1: b.y1 - k,
        };
        let fits = |r: PixelBox| {
            r.x0 < r.x1
                && r.y0 < r.y1
                && [
                    (r.x0, r.y0),
                    (r.x1 - 1, r.y0),
                    (r.x0, r.y1 - 1),
                    (r.x1 - 1, r.y1 - 1),
                ]
                .iter()
                .all(|&(x, y)| self.covers(x, y))
        };
        // Fitting is monotonic in the shrink: search for the least that fits, up to the most
        // that leaves a pixel.
        let (mut lo, mut hi) = (0, ((b.x1 - b.x0).min(b.y1 - b.y0) - 1) / 2);
        if !fits(shrunk(hi)) {
            return None;
        }
        while lo < hi {
            let mid = (lo + hi) / 2;
            if fits(shrunk(mid)) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        Some(shrunk(lo))
    }

    /// Marks display pixels `rect` as overwritten by a later opaque item: they are skipped,
    /// which changes nothing that is shown (an opaque colour replaces whatever is under it)
    /// and saves blending them. At most [`MAX_HIDDEN`] rectangles are kept; returns whether
    /// this one was.
    pub(crate) fn hide(&mut self, rect: PixelBox) -> bool {
        let room = self.hidden.len() < MAX_HIDDEN;
        if room {
            self.hidden.push(rect);
        }
        room
    }

    /// Forgets the hidden rectangles (to compare against drawing everything).
    #[cfg(test)]
    pub(crate) fn unhide(&mut self) {
        self.hidden.clear();
    }

    /// Fills the polygon with one colour in the phase, inside `clip`.
    pub(crate) fn fill<P: Pixels + ?Sized>(
        &self,
        dst: &mut Strided<'_, P>,
        clip: PixelBox,
        colour: [u8; 4],
    ) {
        if self.left.is_empty() || self.right.is_empty() {
            return;
        }
        let Some((cols, rows)) = dst.spans_in(self.bounds, clip) else {
            return;
        };
        let n = dst.n;
        let px0 = (n * cols.start + dst.dx) * ONE + HALF;
        let width = cols.end - cols.start;
        let column_step = n * ONE;
        // The bound one edge puts on the run of columns in row `py`.
        let inv_n = 1.0 / n as f64;
        let bound = |e: &Edge, py: i64, lo: &mut i64, hi: &mut i64| {
            let v = e.origin + e.step_x * px0 + e.step_y * py + e.bias;
            let st = e.step_x * column_step;
            if st > 0 {
                *lo = (*lo).max(first_inside(v, st, e.inv_step * inv_n));
            } else {
                *hi = (*hi).min(first_inside(-v - 1, -st, -e.inv_step * inv_n));
            }
        };
        // The hidden rectangles in phase columns, with their display rows.
        let mut hidden: [(std::ops::Range<i64>, std::ops::Range<i64>); MAX_HIDDEN] =
            Default::default();
        let mut count = 0;
        for h in &self.hidden {
            let (x0, x1) = (h.x0.clamp(clip.x0, clip.x1), h.x1.clamp(clip.x0, clip.x1));
            let (rows, cols) = (h.y0..h.y1, dst.span(x0, x1.max(x0), dst.dx));
            if !rows.is_empty() && !cols.is_empty() {
                hidden[count] = (rows, cols);
                count += 1;
            }
        }
        let hidden = &hidden[..count];
        let (mut li, mut ri) = (0usize, 0usize);
        // Per side, a vertical active edge's index and the bound it puts on every row.
        let mut cached = [(usize::MAX, 0i64); 2];
        for y in rows {
            let py = (n * y + dst.dy) * ONE + HALF;
            if self
                .level
                .iter()
                .any(|e| e.origin + e.step_y * py + e.bias < 0)
            {
                continue;
            }
            // The active edge on each side is the last that starts at or above this row; its
            // neighbours are checked too, for rows that pass exactly through a vertex.
            while li + 1 < self.left.len() && self.left[li + 1].y0 <= py {
                li += 1;
            }
            while ri + 1 < self.right.len() && self.right[ri + 1].y0 <= py {
                ri += 1;
            }
            let (mut lo, mut hi) = (0i64, width);
            for (side, chain, at) in [(0, &self.left, li), (1, &self.right, ri)] {
                let active = &chain[at];
                if active.y0 < py && py < active.y1 {
                    // Strictly between the active edge's ends, it alone bounds the row: every
                    // other edge's line passes on the outside of it (the polygon is strictly
                    // convex). A vertical edge bounds every row alike.
                    if active.edge.step_y == 0 && cached[side].0 == at {
                        let b = cached[side].1;
                        if side == 0 {
                            lo = lo.max(b)
                        } else {
                            hi = hi.min(b)
                        }
                        continue;
                    }
                    let (mut l, mut h) = (0, width);
                    bound(&active.edge, py, &mut l, &mut h);
                    if active.edge.step_y == 0 {
                        cached[side] = (at, if side == 0 { l } else { h });
                    }
                    (lo, hi) = (lo.max(l), hi.min(h));
                    continue;
                }
                // Through a vertex: the active edge's neighbours are checked too.
                for e in &chain[at.saturating_sub(1)..(at + 2).min(chain.len())] {
                    bound(&e.edge, py, &mut lo, &mut hi);
                }
            }
            if lo < hi {
                let py = n * y + dst.dy;
                blend_run_except(dst, y, py, cols.start + lo..cols.start + hi, hidden, colour);
            }
        }
    }
}

/// Blends `colour` over phase columns `run` of phase row `y` (display row `py`), except where
/// a hidden rectangle (display rows, phase columns) covers them.
pub(super) fn blend_run_except<P: Pixels + ?Sized>(
    dst: &mut Strided<'_, P>,
    y: i64,
    py: i64,
    run: std::ops::Range<i64>,
    hidden: &[(std::ops::Range<i64>, std::ops::Range<i64>)],
    colour: [u8; 4],
) {
    if run.is_empty() {
        return;
    }
    match hidden.split_first() {
        None => {
            let run = dst.run(y, run.start, run.end);
            dst.data.blend_run(run, colour);
        }
        Some(((rows, cols), rest)) => {
            if !rows.contains(&py) || cols.end <= run.start || run.end <= cols.start {
                blend_run_except(dst, y, py, run, rest, colour);
            } else {
                let (left, right) = (run.start..cols.start, cols.end..run.end);
                blend_run_except(dst, y, py, left, rest, colour);
                blend_run_except(dst, y, py, right, rest, colour);
            }
        }
    }
}
