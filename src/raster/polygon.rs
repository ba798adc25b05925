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
    #[cfg(test)]
    pub(crate) fn new(v: &[Fixed]) -> Option<ConvexPolygon> {
        ConvexPolygon::new_in(v, None).map(|p| *p)
    }

    /// [`ConvexPolygon::new`] in the allocations of `reuse` (its edges' vectors), if given.
    pub(crate) fn new_in(
        v: &[Fixed],
        reuse: Option<Box<ConvexPolygon>>,
    ) -> Option<Box<ConvexPolygon>> {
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
        // Turning must sum to one revolution: a strictly convex, simple polygon. Each turn is
        // less than half a revolution (one sign of cross product), so every revolution of
        // the edges' direction has edges going right and edges going left, in one run each:
        // the direction of x changes sign twice per revolution (exactly, in integers).
        let dx = |i: usize| (v[(i + 1) % k].x - v[i].x).signum();
        let first = (0..k).map(dx).find(|&d| d != 0)?;
        let (mut changes, mut last) = (0, first);
        for d in (0..k).map(dx).filter(|&d| d != 0) {
            changes += usize::from(d != last);
            last = d;
        }
        if changes + usize::from(last != first) != 2 {
            return None;
        }
        let mut polygon = reuse.unwrap_or_else(|| {
            Box::new(ConvexPolygon {
                left: Vec::new(),
                right: Vec::new(),
                level: Vec::new(),
                bounds: PixelBox::default(),
                hidden: Vec::new(),
            })
        });
        polygon.left.clear();
        polygon.right.clear();
        polygon.level.clear();
        polygon.hidden.clear();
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

    /// The same polygon moved by whole pixels `(dx, dy)`: exactly what
    /// [`ConvexPolygon::new`] makes of the moved vertices, with nothing hidden.
    pub(crate) fn translate(&mut self, dx: i64, dy: i64) {
        for chain in self.left.iter_mut().chain(&mut self.right) {
            chain.edge.translate(dx, dy);
            chain.y0 += dy * ONE;
            chain.y1 += dy * ONE;
        }
        for edge in &mut self.level {
            edge.translate(dx, dy);
        }
        self.bounds = self.bounds.translated(dx, dy);
        self.hidden.clear();
    }

    /// Forgets the hidden rectangles: before they are worked out again for a new frame, or
    /// to compare against drawing everything.
    pub(crate) fn unhide(&mut self) {
        self.hidden.clear();
    }

    /// The rectangles marked hidden.
    #[cfg(test)]
    pub(crate) fn hidden(&self) -> &[PixelBox] {
        &self.hidden
    }

    /// Fills the polygon at the randomized grid's sample positions: each block's pixel for
    /// this phase, covered exactly as at full resolution (hidden rectangles are drawn: an
    /// opaque fill overwrites them later anyway).
    pub(crate) fn fill_permuted<P: Pixels + ?Sized>(
        &self,
        dst: &mut Permuted<'_, P>,
        clip: PixelBox,
        colour: [u8; 4],
    ) {
        let area = clipped(self.bounds, clip);
        let additive = !is_premultiplied(colour);
        // A row of a convex polygon is bounded by the edges that span it (both, at a
        // vertex) and decided by its horizontal edges.
        let edges = |py: i64| {
            (self.left.iter().chain(&self.right))
                .filter(move |c| c.y0 <= py && py <= c.y1)
                .map(|c| &c.edge)
                .chain(&self.level)
        };
        dst.each_sample(
            area,
            |y| row_inside(edges(y * ONE + HALF), y * ONE + HALF, area.x0, area.x1),
            |data, i, _, _| blend_sample(data, i, colour, additive),
            Some(&mut |data: &mut P, run| data.blend_run(run, colour)),
        );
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
            let (rows, cols) = (h.y0..h.y1, dst.columns(x0, x1.max(x0)));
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

#[cfg(test)]
mod tests {
    use super::super::test_support::*;
    use super::*;

    #[test]
    fn only_simple_convex_rims_make_a_polygon() {
        let rim = |points: &[(f32, f32)]| -> Vec<Fixed> {
            points
                .iter()
                .map(|&(x, y)| Fixed::snap(x, y).unwrap())
                .collect()
        };
        let star = |order: &[usize]| -> Vec<(f32, f32)> {
            order
                .iter()
                .map(|&i| {
                    let a = i as f32 * std::f32::consts::TAU / 5.0;
                    (10.0 + 8.0 * a.cos(), 10.0 + 8.0 * a.sin())
                })
                .collect()
        };
        // A pentagon in either winding; a rectangle whose first and last edges are vertical.
        assert!(ConvexPolygon::new(&rim(&star(&[0, 1, 2, 3, 4]))).is_some());
        assert!(ConvexPolygon::new(&rim(&star(&[4, 3, 2, 1, 0]))).is_some());
        let rectangle = [(1.0, 1.0), (1.0, 9.0), (9.0, 9.0), (9.0, 1.0)];
        assert!(ConvexPolygon::new(&rim(&rectangle)).is_some());
        // A pentagram turns the same way at every vertex but winds twice; a bow tie turns
        // both ways; collinear points do not turn.
        assert!(ConvexPolygon::new(&rim(&star(&[0, 2, 4, 1, 3]))).is_none());
        let bow_tie = [(1.0, 1.0), (9.0, 9.0), (9.0, 1.0), (1.0, 9.0)];
        assert!(ConvexPolygon::new(&rim(&bow_tie)).is_none());
        assert!(ConvexPolygon::new(&rim(&[(1.0, 1.0), (5.0, 5.0), (9.0, 9.0)])).is_none());
    }

    #[test]
    fn a_convex_polygon_covers_exactly_what_its_fan_covers_in_every_phase() {
        // Rounded-rectangle-like and circle-like rims, with vertices on pixel centres and
        // edges through them, in both windings.
        let mut rims: Vec<Vec<(f32, f32)>> = vec![
            vec![
                (0.5, 2.5),
                (2.5, 0.5),
                (12.5, 0.5),
                (14.5, 2.5),
                (14.5, 9.5),
                (12.5, 11.5),
                (2.5, 11.5),
                (0.5, 9.5),
            ],
            (0..24)
                .map(|k| {
                    let a = k as f32 * std::f32::consts::TAU / 24.0;
                    (7.3 + 6.1 * a.cos(), 6.2 + 5.4 * a.sin())
                })
                .collect(),
            vec![(1.0, 1.0), (14.0, 3.5), (9.5, 11.5)],
            vec![(3.5, 0.5), (11.5, 0.5), (11.5, 10.5), (3.5, 10.5)],
            // Long vertical sides, off the pixel grid and on it (rows a vertical edge bounds
            // alike), and a hexagon whose vertical sides meet slanted ones mid-row.
            vec![(2.3, 0.7), (13.7, 0.7), (13.7, 12.4), (2.3, 12.4)],
            vec![(4.0, 1.0), (12.0, 1.0), (12.0, 12.0), (4.0, 12.0)],
            vec![
                (8.0, 0.25),
                (14.5, 3.3),
                (14.5, 9.6),
                (8.0, 12.9),
                (1.5, 9.6),
                (1.5, 3.3),
            ],
        ];
        let reversed: Vec<_> = rims
            .iter()
            .map(|r| r.iter().rev().copied().collect())
            .collect();
        rims.extend(reversed);
        for rim in &rims {
            let fan: Vec<_> = (1..rim.len() - 1)
                .map(|i| [rim[0], rim[i], rim[i + 1]])
                .collect();
            let fixed: Vec<_> = rim
                .iter()
                .map(|&(x, y)| Fixed::snap(x, y).unwrap())
                .collect();
            let polygon = ConvexPolygon::new(&fixed).expect("convex");
            for n in 1..=4 {
                let by_fan = coverage(16, 13, n, &fan);
                let by_polygon = polygon_coverage(&polygon, 16, 13, n);
                assert_eq!(by_polygon, by_fan, "n = {n}, rim {rim:?}");
            }
        }
        // Not convex: refused.
        let dart = [(0.0, 0.0), (10.0, 5.0), (0.0, 10.0), (4.0, 5.0)]
            .map(|(x, y)| Fixed::snap(x, y).unwrap());
        assert!(ConvexPolygon::new(&dart).is_none());
    }

    #[test]
    fn an_inscribed_rectangle_is_covered_and_hidden_pixels_are_skipped_in_every_phase() {
        let (w, h) = (40i64, 30i64);
        // Rounded rectangles of several radii, a circle, a thin sliver and a triangle, some
        // reaching past the display.
        let rounded = |x0: f32, y0: f32, x1: f32, y1: f32, r: f32| -> Vec<(f32, f32)> {
            let corners = [
                (x1 - r, y1 - r, 0.0),
                (x0 + r, y1 - r, 1.0),
                (x0 + r, y0 + r, 2.0),
            ];
            let mut rim = Vec::new();
            for (cx, cy, quarter) in corners.into_iter().chain([(x1 - r, y0 + r, 3.0)]) {
                for k in 0..=4 {
                    let a = (quarter + k as f32 / 4.0) * std::f32::consts::FRAC_PI_2;
                    rim.push((cx + r * a.cos(), cy + r * a.sin()));
                }
            }
            rim.dedup();
            rim
        };
        let rims = vec![
            rounded(2.3, 1.7, 35.2, 27.9, 4.0),
            rounded(-5.0, -3.0, 45.0, 12.0, 1.5),
            rounded(10.5, 10.5, 24.5, 20.5, 3.0),
            (0..32)
                .map(|k| {
                    let a = k as f32 * std::f32::consts::TAU / 32.0;
                    (20.1 + 12.7 * a.cos(), 15.3 + 12.2 * a.sin())
                })
                .collect(),
            vec![(1.0, 1.0), (39.0, 2.0), (1.0, 3.2)],
            vec![(3.0, 2.0), (37.0, 8.0), (12.0, 28.0)],
        ];
        let mut tested = 0;
        for rim in &rims {
            let fixed: Vec<_> = rim
                .iter()
                .map(|&(x, y)| Fixed::snap(x, y).unwrap())
                .collect();
            let Some(polygon) = ConvexPolygon::new(&fixed) else {
                panic!("not convex: {rim:?}");
            };
            let full = polygon_coverage(&polygon, w, h, 1);
            let Some(r) = polygon.inscribed() else {
                continue;
            };
            tested += 1;
            for y in r.y0.max(0)..r.y1.min(h) {
                for x in r.x0.max(0)..r.x1.min(w) {
                    assert_eq!(full[(y * w + x) as usize], 1, "({x},{y}) of {r:?}, {rim:?}");
                }
            }
            let mut hiding = polygon.clone();
            hiding.hide(r);
            hiding.hide(PixelBox {
                x0: 5,
                y0: 4,
                x1: 9,
                y1: 30,
            });
            let hidden = |x: i64, y: i64| {
                (r.x0..r.x1).contains(&x) && (r.y0..r.y1).contains(&y)
                    || (5..9).contains(&x) && (4..30).contains(&y)
            };
            for n in 1..=4 {
                let got = polygon_coverage(&hiding, w, h, n);
                for y in 0..h {
                    for x in 0..w {
                        let want = if hidden(x, y) {
                            0
                        } else {
                            full[(y * w + x) as usize]
                        };
                        assert_eq!(got[(y * w + x) as usize], want, "n {n} ({x},{y}) {rim:?}");
                    }
                }
            }
        }
        assert!(
            tested >= 5,
            "only {tested} polygons had an inscribed rectangle"
        );
    }
}
