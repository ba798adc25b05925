//! Permuted sampling (the randomized grid, paper section 5.1): one sample per `n x n` block,
//! at the pixel of the block that this phase writes, shaded exactly as at full resolution.

use super::*;
use crate::permutations::{Permutations, split};

/// Blends a run of phase pixels (whole blocks inside a flat shape).
pub(super) type RunFill<'f, P> = dyn FnMut(&mut P, std::ops::Range<usize>) + 'f;

/// The phase image seen as one sample per block, each at its block's permuted pixel.
pub(crate) struct Permuted<'a, P: ?Sized> {
    pub data: &'a mut P,
    /// Phase pixels a row: the display's blocks a row.
    pub stride: usize,
    pub n: i64,
    /// The grid's blocks: asked which blocks a span of display pixels touches.
    blocks: Lattice,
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
            blocks: Lattice::of_offsets(n as u32, 0, 0),
            perms,
            phase,
        }
    }

    /// Calls `visit(data, index, x, y)` for each block whose sample, display pixel `(x, y)`,
    /// lies inside `area` and inside the run `span(y)` of its row (display columns, end
    /// exclusive; `None`: none), in row order. `index` is the block's phase pixel. With
    /// `inside`, the blocks whose every pixel is inside are handed to it as runs of phase
    /// pixels instead, untested (their sample is inside wherever it is).
    #[inline]
    pub(super) fn each_sample(
        &mut self,
        area: PixelBox,
        mut span: impl FnMut(i64) -> Option<(i64, i64)>,
        mut visit: impl FnMut(&mut P, usize, i64, i64),
        mut inside: Option<&mut RunFill<'_, P>>,
    ) {
        if area.x0 >= area.x1 || area.y0 >= area.y1 {
            return;
        }
        let (n, grid) = (self.n, self.blocks);
        // The blocks that display pixels lo..hi (within the display) touch, and lie wholly in.
        let touched = |lo: i64, hi: i64| {
            let b = grid.touched_blocks(lo as u32, hi as u32);
            i64::from(b.start)..i64::from(b.end)
        };
        let whole = |lo: i64, hi: i64| {
            let b = grid.whole_blocks(lo.max(0) as u32, hi.max(0) as u32);
            (i64::from(b.start), i64::from(b.end))
        };
        // Per block row: the runs of its n display rows, then one pass over the blocks
        // under any of them, each testing its own sample against its row's run.
        let mut runs = [(0i64, 0i64); 4];
        for by in touched(area.y0, area.y1) {
            let (mut lo, mut hi) = (i64::MAX, i64::MIN);
            // The columns inside on every row of the block row.
            let (mut all_lo, mut all_hi) = (i64::MIN, i64::MAX);
            for (sub, run) in runs.iter_mut().enumerate().take(n as usize) {
                let y = by * n + sub as i64;
                *run = (0, 0);
                let found = (area.y0..area.y1)
                    .contains(&y)
                    .then(|| span(y))
                    .flatten()
                    .map(|(x0, x1)| (x0.max(area.x0), x1.min(area.x1)))
                    .filter(|(x0, x1)| x0 < x1);
                match found {
                    Some((x0, x1)) => {
                        *run = (x0, x1);
                        lo = lo.min(x0);
                        hi = hi.max(x1);
                        all_lo = all_lo.max(x0);
                        all_hi = all_hi.min(x1);
                    }
                    None => (all_lo, all_hi) = (0, 0),
                }
            }
            if lo >= hi {
                continue;
            }
            let offsets = self.perms.row(self.phase, by as u32);
            let row = by as usize * self.stride;
            let mut test = |data: &mut P, blocks: std::ops::Range<i64>| {
                for bx in blocks {
                    let (dx, sub) = split(offsets[bx as usize]);
                    let (sub, x) = (i64::from(sub), bx * n + i64::from(dx));
                    let (x0, x1) = runs[sub as usize];
                    if x >= x0 && x < x1 {
                        visit(data, row + bx as usize, x, by * n + sub);
                    }
                }
            };
            // Whole blocks inside on every row.
            let (b0, b1) = whole(all_lo, all_hi);
            let blocks = touched(lo, hi);
            match inside.as_mut() {
                Some(fill) if b0 < b1 => {
                    test(self.data, blocks.start..b0);
                    fill(self.data, row + b0 as usize..row + b1 as usize);
                    test(self.data, b1..blocks.end);
                }
                _ => test(self.data, blocks),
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
