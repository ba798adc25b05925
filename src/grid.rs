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

/// A damage tile is about this many display pixels a side ([`Grid::tile_side`]).
pub(crate) const TILE_PIXELS: u32 = 64;

/// Where one phase's pixels lie on the display: phase pixel `(px, py)` samples display pixel
/// `(n px + dx, n py + dy)`. Stages ask it, rather than working the lattice out themselves,
/// for the phase pixels that a span of display pixels holds and for the display pixel of a
/// phase pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Lattice {
    n: u32,
    dx: u32,
    dy: u32,
}

impl Lattice {
    /// The lattice of `phase` of `grid`.
    pub(crate) fn new(grid: Grid, phase: Phase) -> Lattice {
        Lattice {
            n: grid.n(),
            dx: phase.dx(),
            dy: phase.dy(),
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
    pub(crate) fn columns(self, x0: u32, x1: u32) -> std::ops::Range<u32> {
        Self::span(x0, x1, self.dx, self.n)
    }

    /// The phase rows whose display row lies in `y0..y1`.
    pub(crate) fn rows(self, y0: u32, y1: u32) -> std::ops::Range<u32> {
        Self::span(y0, y1, self.dy, self.n)
    }

    /// The `k` with `n k + d` in `lo..hi`: from the first at or after `lo` to the first at or
    /// after `hi`.
    fn span(lo: u32, hi: u32, d: u32, n: u32) -> std::ops::Range<u32> {
        let first = lo.saturating_sub(d).div_ceil(n);
        first..hi.saturating_sub(d).div_ceil(n).max(first)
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

    /// The side of the compositor's damage tiles in display pixels: 64 rounded up to whole
    /// blocks, so that a tile holds every phase of its blocks.
    pub fn tile_side(self) -> u32 {
        TILE_PIXELS.div_ceil(self.n()) * self.n()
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
    fn grid_sizes_outside_1_to_4_are_refused() {
        for n in [0, 5, 16, u32::MAX] {
            assert!(matches!(Grid::new(n), Err(Error::GridSize(m)) if m == n));
        }
        assert_eq!(Grid::default().n(), 2);
        assert_eq!(Grid::FULL.phase_count(), 1);
    }
}
