//! The interleaved grid: block size `n`, its phases and the order in which ticks visit them.
//!
//! The display is cut into `n x n` blocks. A *phase* is one pixel offset `(dx, dy)` inside a
//! block; one tick renders one phase, i.e. the pixel at that offset in every block.
//!
//! Phase orders, chosen so that consecutive ticks are spread over the block:
//! - `n = 1`: the single phase (full redraw).
//! - `n = 2`: the paper's order (section 4.1): top-left, bottom-right, top-right, bottom-left.
//!   This is also the 2x2 Bayer matrix.
//! - `n = 3`: `(0,0) (1,2) (2,1) (0,2) (1,1) (2,0) (0,1) (1,0) (2,2)`. Every run of three ticks
//!   starting at a multiple of three covers each row and each column of the block once, and any
//!   two consecutive ticks, including the wrap from the last phase to the first, differ in both
//!   row and column. (On a 3x3 block that tiles the plane, every two offsets are neighbours, so
//!   spreading by distance is impossible; spreading over rows and columns is what is left.)
//! - `n = 4`: the 4x4 Bayer matrix: the first four ticks put one sample in each 2x2 quadrant of
//!   the block, and so does every following run of four.

use crate::error::Error;

/// A validated grid size `n` in `1..=4`: each tick renders `1/n^2` of the display.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Grid {
    n: u8,
}

/// One pixel offset inside an `n x n` block, with its place in the grid's phase order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Phase {
    index: u8,
    dx: u8,
    dy: u8,
}

impl Phase {
    /// Position of this phase in its grid's order, `0..n^2`.
    pub fn index(self) -> u32 {
        u32::from(self.index)
    }

    /// Column offset inside the block, `0..n`.
    pub fn dx(self) -> u32 {
        u32::from(self.dx)
    }

    /// Row offset inside the block, `0..n`.
    pub fn dy(self) -> u32 {
        u32::from(self.dy)
    }
}

/// Where one phase's pixels lie on the display: phase pixel `(px, py)` samples display pixel
/// `(n px + dx, n py + dy)`, and lies in block `(px, py)`. Every stage asks it, rather than
/// working the lattice out itself, for the phase pixels that a span of display pixels holds,
/// the display pixel of a phase pixel and the blocks of a rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Lattice {
    n: u32,
    dx: u32,
    dy: u32,
    /// `2^32 / n` rounded up: `a / n` is `(a * recip) >> 32` for `a < 2^24` (a 64-bit
    /// division costs tens of cycles, and the rasterizer finds spans several times per item
    /// and tick).
    recip: u64,
}

/// Below this, [`Lattice`]'s division by a multiply is exact.
const FAST_DIVISION: u32 = 1 << 24;

impl Lattice {
    /// The lattice of `phase` of `grid`.
    pub(crate) fn new(grid: Grid, phase: Phase) -> Lattice {
        Lattice::of_offsets(grid.n(), phase.dx(), phase.dy())
    }

    /// The lattice of the phase at offset `(dx, dy)` of an `n x n` grid.
    ///
    /// # Panics
    /// In debug builds, unless `n` is in `1..=4` and the offsets are below it.
    pub(crate) fn of_offsets(n: u32, dx: u32, dy: u32) -> Lattice {
        debug_assert!((1..=4).contains(&n) && dx < n && dy < n);
        Lattice {
            n,
            dx,
            dy,
            recip: (1u64 << 32) / u64::from(n) + 1,
        }
    }

    /// The grid size `n`.
    pub(crate) fn n(self) -> u32 {
        self.n
    }

    /// The display pixel that phase pixel `(px, py)` samples (it may lie past the display's
    /// right or bottom edge when `n` does not divide its size).
    pub(crate) fn display_of(self, px: u32, py: u32) -> (u32, u32) {
        (self.n * px + self.dx, self.n * py + self.dy)
    }

    /// The phase columns whose display column lies in `x0..x1`.
    #[inline]
    pub(crate) fn columns(self, x0: u32, x1: u32) -> std::ops::Range<u32> {
        self.span(x0, x1, self.dx)
    }

    /// The phase rows whose display row lies in `y0..y1`.
    #[inline]
    pub(crate) fn rows(self, y0: u32, y1: u32) -> std::ops::Range<u32> {
        self.span(y0, y1, self.dy)
    }

    /// Where the samples in display pixels `rect` lie, a row at a time, for rows `y0..y1` of
    /// it: each sample row's display row, and the display columns from its first sample in
    /// `rect` to `rect`'s right edge (every `n`th of them a sample).
    pub(crate) fn sample_rows(
        self,
        rect: &crate::geometry::PixelRect,
        y0: u32,
        y1: u32,
    ) -> impl Iterator<Item = (u32, std::ops::Range<u32>)> {
        let columns = self.columns(rect.x0, rect.x1);
        let rows = match columns.is_empty() {
            true => 0..0,
            false => self.rows(y0.max(rect.y0), y1.min(rect.y1)),
        };
        rows.map(move |k| {
            let (x0, row) = self.display_of(columns.start, k);
            (row, x0..rect.x1)
        })
    }

    /// The blocks that display pixels `rect` touch, as a rectangle of block (and phase
    /// pixel) coordinates.
    pub(crate) fn blocks(self, rect: &crate::geometry::PixelRect) -> crate::geometry::PixelRect {
        let (columns, rows) = (
            self.touched_blocks(rect.x0, rect.x1),
            self.touched_blocks(rect.y0, rect.y1),
        );
        crate::geometry::PixelRect {
            x0: columns.start,
            y0: rows.start,
            x1: columns.end,
            y1: rows.end,
        }
    }

    /// The block columns (or rows) that display columns `lo..hi` touch.
    pub(crate) fn touched_blocks(self, lo: u32, hi: u32) -> std::ops::Range<u32> {
        self.div_floor(lo)..self.div_ceil(hi)
    }

    /// The block columns (or rows) that lie wholly in display columns `lo..hi`.
    pub(crate) fn whole_blocks(self, lo: u32, hi: u32) -> std::ops::Range<u32> {
        let first = self.div_ceil(lo);
        first..self.div_floor(hi).max(first)
    }

    /// The phase pixels of the blocks that display pixels `rect` touch: what painting the
    /// phase of a block-aligned region costs.
    pub(crate) fn blocks_in(self, rect: &crate::geometry::PixelRect) -> u64 {
        let blocks = self.blocks(rect);
        u64::from(blocks.width()) * u64::from(blocks.height())
    }

    /// The block column (or row) of display column `a`, and `a`'s offset inside it.
    pub(crate) fn block_and_offset(self, a: u32) -> (u32, u32) {
        let block = self.div_floor(a);
        (block, a - self.n * block)
    }

    /// The block columns (or rows) whose centre, `n bx + n/2`, lies in `lo..=hi` display
    /// pixels (none for a NaN bound; columns past `u32::MAX` are cut off).
    pub(crate) fn blocks_centred_in(self, lo: f32, hi: f32) -> std::ops::Range<u32> {
        if lo.is_nan() || hi.is_nan() {
            return 0..0;
        }
        let (n, half) = (self.n as f32, self.n as f32 / 2.0);
        let first = ((lo - half) / n).ceil().max(0.0);
        let end = ((hi - half) / n).floor() + 1.0;
        if end <= first {
            return 0..0;
        }
        first as u32..end.min(u32::MAX as f32) as u32
    }

    /// The centre of block column (or row) `b`, in display pixels.
    pub(crate) fn block_centre(self, b: u32) -> f32 {
        (self.n * b) as f32 + self.n as f32 / 2.0
    }

    /// The display pixel at the top-left corner of block `(bx, by)`.
    pub(crate) fn block_origin(self, bx: u32, by: u32) -> (u32, u32) {
        (self.n * bx, self.n * by)
    }

    /// The `k` with `n k + d` in `lo..hi`: from the first at or after `lo` to the first at or
    /// after `hi`.
    #[inline]
    fn span(self, lo: u32, hi: u32, d: u32) -> std::ops::Range<u32> {
        let first = self.div_ceil(lo.saturating_sub(d));
        first..self.div_ceil(hi.saturating_sub(d)).max(first)
    }

    /// `a / n` rounded down.
    #[inline(always)]
    fn div_floor(self, a: u32) -> u32 {
        if a < FAST_DIVISION {
            ((u64::from(a) * self.recip) >> 32) as u32
        } else {
            a / self.n
        }
    }

    /// `a / n` rounded up.
    #[inline(always)]
    fn div_ceil(self, a: u32) -> u32 {
        if a < FAST_DIVISION - 4 {
            self.div_floor(a + self.n - 1)
        } else {
            a.div_ceil(self.n)
        }
    }
}

const ORDER_1: [(u8, u8); 1] = [(0, 0)];
const ORDER_2: [(u8, u8); 4] = [(0, 0), (1, 1), (1, 0), (0, 1)];
const ORDER_3: [(u8, u8); 9] = [
    (0, 0),
    (1, 2),
    (2, 1),
    (0, 2),
    (1, 1),
    (2, 0),
    (0, 1),
    (1, 0),
    (2, 2),
];
/// The 4x4 Bayer matrix read as "tick k visits the cell holding k":
/// ```text
///  0  8  2 10
/// 12  4 14  6
///  3 11  1  9
/// 15  7 13  5
/// ```
const ORDER_4: [(u8, u8); 16] = [
    (0, 0),
    (2, 2),
    (2, 0),
    (0, 2),
    (1, 1),
    (3, 3),
    (3, 1),
    (1, 3),
    (1, 0),
    (3, 2),
    (3, 0),
    (1, 2),
    (0, 1),
    (2, 3),
    (2, 1),
    (0, 3),
];

impl Grid {
    /// Ordinary full redraw: every tick renders every pixel. The baseline for every comparison.
    pub const FULL: Grid = Grid { n: 1 };
    /// The paper's 2x2 grid: each tick renders a quarter of the pixels.
    pub const N2: Grid = Grid { n: 2 };
    /// A 3x3 grid: each tick renders a ninth of the pixels.
    pub const N3: Grid = Grid { n: 3 };
    /// A 4x4 grid: each tick renders a sixteenth of the pixels.
    pub const N4: Grid = Grid { n: 4 };

    /// Checks and creates an `n x n` grid.
    ///
    /// # Errors
    /// [`Error::GridSize`] unless `n` is 1, 2, 3 or 4.
    pub fn new(n: u32) -> Result<Grid, Error> {
        match n {
            1..=4 => Ok(Grid { n: n as u8 }),
            _ => Err(Error::GridSize(n)),
        }
    }

    /// The block side `n`.
    pub fn n(self) -> u32 {
        u32::from(self.n)
    }

    /// Number of phases, `n^2`: the ticks a still scene needs to reach full resolution.
    pub fn phase_count(self) -> u32 {
        self.n() * self.n()
    }

    /// The phase visited at position `index` of the order (taken modulo `n^2`).
    pub fn phase(self, index: u32) -> Phase {
        let order = self.order();
        let index = index % self.phase_count();
        let (dx, dy) = order[index as usize];
        Phase {
            index: index as u8,
            dx,
            dy,
        }
    }

    /// All phases in tick order.
    pub fn phases(self) -> impl Iterator<Item = Phase> {
        (0..self.phase_count()).map(move |k| self.phase(k))
    }

    fn order(self) -> &'static [(u8, u8)] {
        match self.n {
            1 => &ORDER_1,
            2 => &ORDER_2,
            3 => &ORDER_3,
            _ => &ORDER_4,
        }
    }
}

impl Default for Grid {
    /// The paper's 2x2 grid.
    fn default() -> Grid {
        Grid { n: 2 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn offsets(grid: Grid) -> Vec<(u32, u32)> {
        grid.phases().map(|p| (p.dx(), p.dy())).collect()
    }

    #[test]
    fn n2_is_the_papers_order() {
        // Top-left, bottom-right, top-right, bottom-left (paper section 4.1).
        assert_eq!(
            offsets(Grid::new(2).unwrap()),
            [(0, 0), (1, 1), (1, 0), (0, 1)]
        );
    }

    #[test]
    fn every_order_is_a_permutation_of_the_block() {
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            let mut seen = offsets(grid);
            seen.sort();
            let all: Vec<_> = (0..n).flat_map(|x| (0..n).map(move |y| (x, y))).collect();
            assert_eq!(seen, all, "n = {n}");
            for (k, p) in grid.phases().enumerate() {
                assert_eq!(p.index() as usize, k);
            }
        }
    }

    #[test]
    fn n3_spreads_over_rows_and_columns() {
        let o = offsets(Grid::new(3).unwrap());
        for k in 0..9 {
            let (a, b) = (o[k], o[(k + 1) % 9]);
            assert!(
                a.0 != b.0 && a.1 != b.1,
                "ticks {k} and {} share a row or column",
                k + 1
            );
        }
        for group in o.chunks(3) {
            let mut cols: Vec<_> = group.iter().map(|p| p.0).collect();
            let mut rows: Vec<_> = group.iter().map(|p| p.1).collect();
            cols.sort();
            rows.sort();
            assert_eq!(cols, [0, 1, 2]);
            assert_eq!(rows, [0, 1, 2]);
        }
    }

    #[test]
    fn n4_is_the_bayer_matrix() {
        // Recursive Bayer construction: B(2m) = [[4B, 4B+2], [4B+3, 4B+1]].
        let b2 = [[0u32, 2], [3, 1]];
        let mut b4 = [[0u32; 4]; 4];
        for (y, row) in b4.iter_mut().enumerate() {
            for (x, v) in row.iter_mut().enumerate() {
                *v = 4 * b2[y % 2][x % 2] + b2[y / 2][x / 2];
            }
        }
        for p in Grid::new(4).unwrap().phases() {
            assert_eq!(b4[p.dy() as usize][p.dx() as usize], p.index());
        }
        // Every run of four ticks puts one sample in each 2x2 quadrant.
        let o = offsets(Grid::new(4).unwrap());
        for group in o.chunks(4) {
            let mut quadrants: Vec<_> = group.iter().map(|p| (p.0 / 2, p.1 / 2)).collect();
            quadrants.sort();
            assert_eq!(quadrants, [(0, 0), (0, 1), (1, 0), (1, 1)]);
        }
    }

    #[test]
    fn a_lattice_span_holds_exactly_the_phase_pixels_inside_it() {
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            for phase in grid.phases() {
                let lattice = Lattice::new(grid, phase);
                for lo in 0..12 {
                    for hi in 0..12 {
                        let want: Vec<u32> = (0..12)
                            .filter(|k| (lo..hi).contains(&(n * k + phase.dx())))
                            .collect();
                        let got: Vec<u32> = lattice.columns(lo, hi).collect();
                        assert_eq!(got, want, "n = {n}, {phase:?}, {lo}..{hi}");
                        let want: Vec<u32> = (0..12)
                            .filter(|k| (lo..hi).contains(&(n * k + phase.dy())))
                            .collect();
                        assert_eq!(lattice.rows(lo, hi).collect::<Vec<u32>>(), want);
                    }
                }
                assert_eq!(
                    lattice.display_of(3, 5),
                    (3 * n + phase.dx(), 5 * n + phase.dy())
                );
            }
        }
    }

    #[test]
    fn lattice_division_is_exact_over_its_whole_range() {
        for n in 1..=4 {
            let lattice = Lattice::of_offsets(n, 0, 0);
            for a in (0..FAST_DIVISION + 64).chain(u32::MAX - 64..=u32::MAX) {
                assert_eq!(lattice.div_floor(a), a / n, "{a} / {n}");
                assert_eq!(lattice.div_ceil(a), a.div_ceil(n), "{a} / {n} up");
            }
        }
    }

    #[test]
    fn blocks_hold_their_rectangle() {
        use crate::geometry::PixelRect;
        for n in 1..=4 {
            let lattice = Lattice::of_offsets(n, 0, 0);
            for (lo, hi) in [(0u32, 0u32), (0, 1), (1, 7), (5, 6), (3, 12), (13, 13)] {
                let rect = PixelRect {
                    x0: lo,
                    y0: lo,
                    x1: hi,
                    y1: hi,
                };
                let blocks = lattice.blocks(&rect);
                let touched: Vec<u32> =
                    (0..16).filter(|b| b * n < hi && (b + 1) * n > lo).collect();
                assert_eq!(
                    (blocks.x0..blocks.x1).collect::<Vec<_>>(),
                    touched,
                    "n = {n}"
                );
                let whole: Vec<u32> = (0..16)
                    .filter(|b| b * n >= lo && (b + 1) * n <= hi)
                    .collect();
                assert_eq!(
                    lattice.whole_blocks(lo, hi).collect::<Vec<_>>(),
                    whole,
                    "n = {n}"
                );
                assert_eq!(lattice.block_origin(3, 2), (3 * n, 2 * n));
            }
        }
    }

    #[test]
    fn blocks_centred_in_a_span_are_those_whose_centre_lies_in_it() {
        for n in 1..=4 {
            let lattice = Lattice::of_offsets(n, 0, 0);
            for (lo, hi) in [
                (0.0f32, 0.0f32),
                (-5.0, 3.0),
                (1.0, 9.5),
                (2.5, 2.5),
                (7.0, 3.0),
            ] {
                let want: Vec<u32> = (0..16)
                    .filter(|&b| (lo..=hi).contains(&lattice.block_centre(b)))
                    .collect();
                let got: Vec<u32> = lattice.blocks_centred_in(lo, hi).collect();
                assert_eq!(got, want, "n = {n}, {lo}..={hi}");
            }
            assert!(lattice.blocks_centred_in(f32::NAN, 4.0).is_empty());
        }
    }

    #[test]
    fn grid_sizes_outside_1_to_4_are_refused() {
        for n in [0, 5, 16, u32::MAX] {
            assert!(matches!(Grid::new(n), Err(Error::GridSize(m)) if m == n));
        }
        assert_eq!(Grid::default().n(), 2);
        assert_eq!(Grid::FULL.phase_count(), 1);
    }
}
