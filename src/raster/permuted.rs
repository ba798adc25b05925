//! Permuted sampling (the randomized grid, paper section 5.1): one sample per `n x n` block,
//! at the pixel of the block that this phase writes, shaded exactly as at full resolution.

use super::*;
use crate::variants::Permutations;

/// The phase image seen as one sample per block, each at its block's permuted pixel.
pub(crate) struct Permuted<'a, P: ?Sized> {
    pub data: &'a mut P,
    /// Phase pixels a row: the display's blocks a row.
    pub stride: usize,
    pub n: i64,
    perms: &'a Permutations,
    /// The phase index the permutations are read at.
    phase: u32,
}

impl<'a, P: Pixels + ?Sized> Permuted<'a, P> {
    pub(crate) fn new(
        data: &'a mut P,
        stride: usize,
        n: i64,
        perms: &'a Permutations,
        phase: u32,
    ) -> Self {
        Permuted {
            data,
            stride,
            n,
            perms,
            phase,
        }
    }

    /// Calls `visit(data, index, x, y)` for each block whose sample, display pixel `(x, y)`,
    /// lies inside `area` and inside the run `span(y)` of its row (display columns, end
    /// exclusive; `None`: none), in row order. `index` is the block's phase pixel.
    #[inline]
    pub(super) fn each_sample(
        &mut self,
        area: PixelBox,
        mut span: impl FnMut(i64) -> Option<(i64, i64)>,
        mut visit: impl FnMut(&mut P, usize, i64, i64),
    ) {
        if area.x0 >= area.x1 || area.y0 >= area.y1 {
            return;
        }
        let n = self.n;
        for by in area.y0 / n..=(area.y1 - 1) / n {
            let offsets = self.perms.row(self.phase, by as u32);
            for sub in 0..n {
                let y = by * n + sub;
                if y < area.y0 || y >= area.y1 {
                    continue;
                }
                let Some((x0, x1)) = span(y) else { continue };
                let (x0, x1) = (x0.max(area.x0), x1.min(area.x1));
                if x0 >= x1 {
                    continue;
                }
                for bx in x0 / n..=(x1 - 1) / n {
                    let o = i64::from(offsets[bx as usize]);
                    if o / n != sub {
                        continue;
                    }
                    let x = bx * n + o % n;
                    if x >= x0 && x < x1 {
                        visit(self.data, by as usize * self.stride + bx as usize, x, y);
                    }
                }
            }
        }
    }
}

/// The display columns `x0..x1` of row `y` (fixed-point centre `py`) inside every edge of
/// `edges` (top-left biases included), found exactly; horizontal edges decide the whole row.
#[inline]
pub(super) fn row_inside<'e>(
    edges: impl Iterator<Item = &'e Edge>,
    py: i64,
    x0: i64,
    x1: i64,
) -> Option<(i64, i64)> {
    let px0 = x0 * ONE + HALF;
    let (mut lo, mut hi) = (0i64, x1 - x0);
    for e in edges {
        let v = e.origin + e.step_x * px0 + e.step_y * py + e.bias;
        let st = e.step_x * ONE;
        if st > 0 {
            lo = lo.max(first_inside(v, st, e.inv_step));
        } else if st < 0 {
            hi = hi.min(first_inside(-v - 1, -st, -e.inv_step));
        } else if v < 0 {
            return None;
        }
    }
    (lo < hi).then_some((x0 + lo, x0 + hi))
}

/// Blends `colour` into pixel `i` as the scan converters do.
#[inline(always)]
pub(super) fn blend_sample<P: Pixels + ?Sized>(
    data: &mut P,
    i: usize,
    colour: [u8; 4],
    additive: bool,
) {
    if additive {
        data.blend_any(i, colour);
    } else {
        data.blend(i, colour);
    }
}
