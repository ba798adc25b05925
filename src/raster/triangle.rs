//! Triangles: exact integer edge functions with the top-left rule, scanned at a phase's
//! sample positions.

use super::*;

/// Triangles at most this many phase columns wide are scanned by testing every column of a
/// row, not by solving for the run's ends (cheaper for a few columns).
pub(super) const NARROW: i64 = 8;

/// One edge's function `(q - p) x (s - p)` in the form `origin + step_x * s.x + step_y * s.y`,
/// positive inside, and the top-left rule's bias (`-1` on edges that exclude their centres).
#[derive(Clone, Copy, Debug)]
pub(super) struct Edge {
    pub(super) step_x: i64,
    pub(super) step_y: i64,
    pub(super) origin: i64,
    pub(super) bias: i64,
    /// `1 / (step_x * ONE)`, 0 for a horizontal edge: divided by `n` it estimates where the
    /// edge crosses a row, in phase columns, without a division per tick.
    pub(super) inv_step: f64,
}

/// A triangle ready to scan: everything that does not depend on the phase, worked out once.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Triangle {
    edges: [Edge; 3],
    /// Display pixels whose centres may be inside, end exclusive (not clipped).
    bounds: PixelBox,
    inv_area: f32,
    /// The second and third vertices were swapped to make the area positive: the shader's
    /// weights are swapped back, so that each weight belongs to the vertex it was given for.
    swapped: bool,
}

impl Edge {
    /// The edge of the same two points moved by whole pixels `(dx, dy)`: exactly
    /// [`edge_of`] of the moved points (its steps and bias depend on their difference only).
    pub(super) fn translate(&mut self, dx: i64, dy: i64) {
        self.origin -= (self.step_x * dx + self.step_y * dy) * ONE;
    }
}

impl Triangle {
    /// The same triangle moved by whole pixels `(dx, dy)`: exactly what [`Triangle::new`]
    /// makes of the moved vertices.
    pub(crate) fn translate(&mut self, dx: i64, dy: i64) {
        for edge in &mut self.edges {
            edge.translate(dx, dy);
        }
        self.bounds = self.bounds.translated(dx, dy);
    }

    /// The display pixels whose centres may be inside, end exclusive (not clipped).
    pub(crate) fn bounds(&self) -> PixelBox {
        self.bounds
    }

    /// Sets up a triangle, or `None` for a degenerate (zero-area) one. Either winding works.
    pub(crate) fn new(v: [Fixed; 3]) -> Option<Triangle> {
        let [a, mut b, mut c] = v;
        let mut area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if area == 0 {
            return None;
        }
        let swapped = area < 0;
        if swapped {
            // egui does not keep one winding order; make every triangle positive.
            std::mem::swap(&mut b, &mut c);
            area = -area;
        }
        // Top-left rule: an edge is inclusive when it goes up (dy < 0), or is horizontal going
        // right (with positive area and y down, that is the top edge).
        let edge = edge_of;
        let (min_x, max_x) = (a.x.min(b.x).min(c.x), a.x.max(b.x).max(c.x));
        let (min_y, max_y) = (a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y));
        // Pixel X has its centre at X*ONE + HALF; it can be inside when min <= centre <= max.
        let first = |min: i64| (min - HALF + ONE - 1).div_euclid(ONE);
        let end = |max: i64| (max - HALF).div_euclid(ONE) + 1;
        Some(Triangle {
            edges: [edge(b, c), edge(c, a), edge(a, b)],
            bounds: PixelBox {
                x0: first(min_x),
                y0: first(min_y),
                x1: end(max_x),
                y1: end(max_y),
            },
            inv_area: 1.0 / area as f32,
            swapped,
        })
    }

    /// Draws the triangle into the phase, shading covered samples inside `clip`.
    pub(crate) fn draw<P: Pixels + ?Sized, S: Shade>(
        &self,
        dst: &mut Strided<'_, P>,
        clip: PixelBox,
        shade: &S,
    ) {
        let Some((cols, rows)) = dst.spans_in(self.bounds, clip) else {
            return;
        };
        let edges = &self.edges;
        let inv_area = self.inv_area;
        let n = dst.n;
        let flat = shade.flat();
        let sample = |col: i64, offset: i64| (n * col + offset) * ONE + HALF;
        let step = [
            edges[0].step_x * n * ONE,
            edges[1].step_x * n * ONE,
            edges[2].step_x * n * ONE,
        ];
        let inv_n = 1.0 / n as f64;
        let inv_step = [0, 1, 2].map(|k| edges[k].inv_step * inv_n);
        let px0 = sample(cols.start, dst.dx);
        // Edge values at (px0, 0); each row adds step_y * py.
        let base = [
            edges[0].origin + edges[0].step_x * px0,
            edges[1].origin + edges[1].step_x * px0,
            edges[2].origin + edges[2].step_x * px0,
        ];
        let width = cols.end - cols.start;
        for y in rows {
            let py = sample(y, dst.dy);
            let e0 = [
                base[0] + edges[0].step_y * py,
                base[1] + edges[1].step_y * py,
                base[2] + edges[2].step_y * py,
            ];
            // The samples inside all three edges form one run of columns; find it exactly.
            // Column cols.start + k is inside edge i when e0[i] + bias[i] + k * step[i] >= 0.
            let (lo, hi) = if width <= NARROW {
                // Few columns (egui's feathering strips): test each, three adds a column.
                let mut v = [0, 1, 2].map(|k| e0[k] + edges[k].bias);
                let (mut lo, mut hi) = (width, 0);
                for k in 0..width {
                    if (v[0] | v[1] | v[2]) >= 0 {
                        lo = lo.min(k);
                        hi = k + 1;
                    }
                    v = [v[0] + step[0], v[1] + step[1], v[2] + step[2]];
                }
                (lo, hi)
            } else {
                let mut lo = 0i64;
                let mut hi = width; // exclusive
                for k in 0..3 {
                    let v = e0[k] + edges[k].bias;
                    let st = step[k];
                    if st > 0 {
                        lo = lo.max(first_inside(v, st, inv_step[k]));
                    } else if st < 0 {
                        hi = hi.min(first_inside(-v - 1, -st, -inv_step[k]));
                    } else if v < 0 {
                        hi = lo;
                    }
                }
                (lo, hi)
            };
            if lo >= hi {
                continue;
            }
            let (x0, x1) = (cols.start + lo, cols.start + hi);
            if let Some(colour) = flat {
                let run = dst.run(y, x0, x1);
                dst.data.blend_run(run, colour);
                continue;
            }
            let (px0, py) = (n * x0 + dst.dx, n * y + dst.dy);
            if shade.blend_row(dst.data, dst.run(y, x0, x1), px0, n, py) {
                continue;
            }
            let mut e = [
                e0[0] + lo * step[0],
                e0[1] + lo * step[1],
                e0[2] + lo * step[2],
            ];
            // Edge (b, c) weighs a, (c, a) weighs b, (a, b) weighs c, after the swap.
            let (wb, wc) = if self.swapped { (2, 1) } else { (1, 2) };
            for x in x0..x1 {
                let weights = [
                    e[0] as f32 * inv_area,
                    e[wb] as f32 * inv_area,
                    e[wc] as f32 * inv_area,
                ];
                let colour = shade.shade(weights, n * x + dst.dx, n * y + dst.dy);
                let i = dst.index(x, y);
                if S::ADDITIVE {
                    dst.data.blend_any(i, colour);
                } else {
                    dst.data.blend(i, colour);
                }
                e[0] += step[0];
                e[1] += step[1];
                e[2] += step[2];
            }
        }
    }
}

impl Triangle {
    /// Draws the triangle at the randomized grid's sample positions: each block's pixel for
    /// this phase, shaded and blended exactly as at full resolution.
    pub(crate) fn draw_permuted<P: Pixels + ?Sized, S: Shade>(
        &self,
        dst: &mut Permuted<'_, P>,
        clip: PixelBox,
        shade: &S,
    ) {
        let area = clipped(self.bounds, clip);
        let edges = &self.edges;
        let inv_area = self.inv_area;
        let flat = shade.flat();
        let (wb, wc) = if self.swapped { (2, 1) } else { (1, 2) };
        let mut fill = |data: &mut P, run: std::ops::Range<usize>| {
            if let Some(colour) = flat {
                data.blend_run(run, colour);
            }
        };
        dst.each_sample(
            area,
            |y| row_inside(edges.iter(), y * ONE + HALF, area.x0, area.x1),
            |data, i, x, y| {
                if let Some(colour) = flat {
                    blend_sample(data, i, colour, !is_premultiplied(colour));
                    return;
                }
                let (px, py) = (x * ONE + HALF, y * ONE + HALF);
                let e = edges.map(|e| e.origin + e.step_x * px + e.step_y * py);
                let weights = [
                    e[0] as f32 * inv_area,
                    e[wb] as f32 * inv_area,
                    e[wc] as f32 * inv_area,
                ];
                blend_sample(data, i, shade.shade(weights, x, y), S::ADDITIVE);
            },
            flat.is_some().then_some(&mut fill as _),
        );
    }
}

/// The display pixels in both `a` and `b` (possibly empty).
pub(super) fn clipped(a: PixelBox, b: PixelBox) -> PixelBox {
    PixelBox {
        x0: a.x0.max(b.x0),
        y0: a.y0.max(b.y0),
        x1: a.x1.min(b.x1),
        y1: a.y1.min(b.y1),
    }
}

/// The edge function of `p -> q` with the top-left rule's bias, for a positive-area walk.
pub(super) fn edge_of(p: Fixed, q: Fixed) -> Edge {
    let (ex, ey) = (q.x - p.x, q.y - p.y);
    let inclusive = ey < 0 || (ey == 0 && ex > 0);
    Edge {
        step_x: -ey,
        step_y: ex,
        origin: -ex * p.y + ey * p.x,
        bias: if inclusive { 0 } else { -1 },
        inv_step: if ey == 0 {
            0.0
        } else {
            1.0 / (-ey * ONE) as f64
        },
    }
}

/// Draws one triangle into the phase, shading covered samples inside `clip`.
/// Degenerate (zero-area) triangles draw nothing.
#[cfg(test)]
pub(crate) fn triangle<P: Pixels + ?Sized>(
    dst: &mut Strided<'_, P>,
    v: [Fixed; 3],
    clip: PixelBox,
    shade: &impl Shade,
) {
    if let Some(t) = Triangle::new(v) {
        t.draw(dst, clip, shade);
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::*;

    #[test]
    fn triangles_sharing_an_edge_cover_their_union_exactly_once_in_every_phase() {
        // A quad split along a diagonal through pixel centres and along edges on centres:
        // the hardest case for a fill rule.
        let quads = [
            [(1.0, 1.0), (9.0, 1.5), (8.5, 7.0), (1.5, 6.5)],
            [(0.5, 0.5), (8.5, 0.5), (8.5, 6.5), (0.5, 6.5)],
            [(2.5, 0.5), (9.5, 3.5), (4.5, 7.5), (0.5, 3.5)],
        ];
        for q in quads {
            for n in 1..=4 {
                let both = coverage(10, 8, n, &[[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
                let reversed = coverage(10, 8, n, &[[q[0], q[2], q[1]], [q[3], q[2], q[0]]]);
                assert!(
                    both.iter().all(|&k| k <= 1),
                    "n = {n}: a pixel covered twice"
                );
                assert_eq!(both, reversed, "winding must not matter");
                // The union is the same set as at full resolution.
                assert_eq!(
                    both,
                    coverage(10, 8, 1, &[[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
                );
            }
        }
    }

    #[test]
    fn a_fan_around_a_centre_on_a_pixel_centre_covers_each_pixel_once() {
        let c = (5.5, 4.5);
        let ring = [
            (0.5, 0.5),
            (5.5, 0.25),
            (10.0, 0.5),
            (10.0, 4.5),
            (10.0, 8.0),
            (5.5, 8.0),
            (0.5, 8.0),
            (0.5, 4.5),
        ];
        let tris: Vec<_> = (0..ring.len())
            .map(|k| [c, ring[k], ring[(k + 1) % ring.len()]])
            .collect();
        for n in 1..=4 {
            let cov = coverage(11, 9, n, &tris);
            assert!(cov.iter().all(|&k| k <= 1), "n = {n}");
        }
    }
}
