//! The strided lattice: a pixel store seen as one phase of the display, and the shading
//! interface the scan converter fills it through.

use super::*;

/// A pixel store seen as a sparse view of the display: the pixels at one offset of every
/// `n x n` block (all of them for `n = 1`).
pub(crate) struct Strided<'a, P: ?Sized> {
    pub data: &'a mut P,
    pub stride: usize,
    pub n: i64,
    pub dx: i64,
    pub dy: i64,
    /// The first phase row `data` holds: a band of the phase's rows starts there.
    row0: i64,
    /// `2^32 / n` rounded up, for [`div_small`].
    recip: u64,
}

/// The reciprocal [`div_small`] multiplies by to divide by `n`.
pub(super) fn reciprocal(n: i64) -> u64 {
    (1u64 << 32) / n as u64 + 1
}

/// `a / n` for `0 <= a < 2^24` and `n` in `1..=4`, by a multiply with `recip`, the
/// [`reciprocal`] of `n` (exact in that range; a 64-bit division costs tens of cycles, and
/// spans are found several times per item and tick).
#[inline(always)]
pub(super) fn div_small(a: i64, recip: u64) -> i64 {
    debug_assert!((0..1 << 24).contains(&a));
    ((a as u64 * recip) >> 32) as i64
}

impl<'a, P: Pixels + ?Sized> Strided<'a, P> {
    /// The phase at offset `(dx, dy)` of an `n x n` grid, in `data` with rows of `stride`
    /// pixels.
    pub(crate) fn new(data: &'a mut P, stride: usize, n: i64, dx: i64, dy: i64) -> Self {
        debug_assert!((1..=4).contains(&n) && (0..n).contains(&dx) && (0..n).contains(&dy));
        Strided {
            data,
            stride,
            n,
            dx,
            dy,
            row0: 0,
            recip: reciprocal(n),
        }
    }

    /// The same phase when `data` holds only the rows from phase row `row0` on: a band of
    /// rows, drawn through a clip that stays within it.
    pub(crate) fn starting_at_row(mut self, row0: i64) -> Self {
        self.row0 = row0;
        self
    }

    /// The phase columns (or rows) whose display pixel lies in `lo..hi`, for
    /// `0 <= lo <= hi <= 2^24 - n` (clipped to the display).
    #[inline]
    pub(super) fn span(&self, lo: i64, hi: i64, offset: i64) -> std::ops::Range<i64> {
        let first = div_small(lo - offset + self.n - 1, self.recip);
        let end = div_small(hi - offset + self.n - 1, self.recip);
        first..end.max(first)
    }

    /// The phase columns and rows of the samples in display pixels `bounds` and `clip`
    /// (`clip` inside the display), or `None` if there are none.
    #[inline]
    pub(super) fn spans_in(
        &self,
        bounds: PixelBox,
        clip: PixelBox,
    ) -> Option<(std::ops::Range<i64>, std::ops::Range<i64>)> {
        let (x0, x1) = (bounds.x0.max(clip.x0), bounds.x1.min(clip.x1));
        let (y0, y1) = (bounds.y0.max(clip.y0), bounds.y1.min(clip.y1));
        if x0 >= x1 || y0 >= y1 {
            return None;
        }
        let cols = self.span(x0, x1, self.dx);
        let rows = self.span(y0, y1, self.dy);
        (!cols.is_empty() && !rows.is_empty()).then_some((cols, rows))
    }

    /// The index of phase pixel `(x, y)`.
    #[inline]
    pub(super) fn index(&self, x: i64, y: i64) -> usize {
        (y - self.row0) as usize * self.stride + x as usize
    }

    /// The indices of phase pixels `x0..x1` of row `y`.
    #[inline]
    pub(super) fn run(&self, y: i64, x0: i64, x1: i64) -> std::ops::Range<usize> {
        let row = (y - self.row0) as usize * self.stride;
        row + x0 as usize..row + x1 as usize
    }
}

/// What colour a covered sample gets. `weights` are the barycentric weights of the three
/// vertices (for quads: the sample's fractional position across the quad).
pub(crate) trait Shade {
    /// The colour of every sample, when it does not vary: lets spans be filled in one go.
    fn flat(&self) -> Option<[u8; 4]>;
    /// Whether shaded colours may have a channel above alpha (egui's additive colours).
    /// Otherwise [`shade`](Shade::shade) returns plain premultiplied colours, blended the
    /// fast way. A constant, so that the fast loops are compiled without the check.
    const ADDITIVE: bool = false;
    fn shade(&self, weights: [f32; 3], px: i64, py: i64) -> [u8; 4];
    /// Blends the covered samples of one row (of a quad or a triangle), the samples at
    /// display pixels `px0`, `px0 + n`, ... of row `py`, when the shader has a faster way
    /// than one [`shade`] call a sample (which needs the weights); returns whether it did.
    ///
    /// [`shade`]: Shade::shade
    fn blend_row<P: Pixels + ?Sized>(
        &self,
        _dst: &mut P,
        _run: std::ops::Range<usize>,
        _px0: i64,
        _n: i64,
        _py: i64,
    ) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn div_small_is_exact_over_its_whole_range() {
        for n in 1..=4i64 {
            for a in 0..1i64 << 24 {
                assert_eq!(div_small(a, reciprocal(n)), a / n, "{a} / {n}");
            }
        }
    }
}
