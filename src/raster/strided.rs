//! The strided lattice: a pixel store seen as one phase of the display, and the shading
//! interface the scan converter fills it through.

use super::*;

/// A pixel store seen as a sparse view of the display: the pixels at one offset of every
/// `n x n` block (all of them for `n = 1`).
pub(crate) struct Strided<'a, P: ?Sized> {
    pub data: &'a mut P,
    pub stride: usize,
    /// The grid size and the phase's offsets, for the edge functions' setup.
    pub n: i64,
    pub dx: i64,
    pub dy: i64,
    /// Where the phase's samples lie: asked for the samples within a span of display pixels.
    lattice: Lattice,
    /// The first phase row `data` holds: a band of the phase's rows starts there.
    row0: i64,
}

impl<'a, P: Pixels + ?Sized> Strided<'a, P> {
    /// The phase at offset `(dx, dy)` of an `n x n` grid, in `data` with rows of `stride`
    /// pixels.
    pub(crate) fn new(data: &'a mut P, stride: usize, n: i64, dx: i64, dy: i64) -> Self {
        Strided {
            data,
            stride,
            n,
            dx,
            dy,
            lattice: Lattice::of_offsets(n as u32, dx as u32, dy as u32),
            row0: 0,
        }
    }

    /// The same phase when `data` holds only the rows from phase row `row0` on: a band of
    /// rows, drawn through a clip that stays within it.
    pub(crate) fn starting_at_row(mut self, row0: i64) -> Self {
        self.row0 = row0;
        self
    }

    /// The phase columns whose display column lies in `x0..x1`, for `0 <= x0 <= x1` within
    /// the display.
    #[inline]
    pub(super) fn columns(&self, x0: i64, x1: i64) -> std::ops::Range<i64> {
        let cols = self.lattice.columns(x0 as u32, x1 as u32);
        i64::from(cols.start)..i64::from(cols.end)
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
        let cols = self.columns(x0, x1);
        let rows = self.lattice.rows(y0 as u32, y1 as u32);
        let rows = i64::from(rows.start)..i64::from(rows.end);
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
