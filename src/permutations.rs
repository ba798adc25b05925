//! The locally randomized grid's sample mapping: for every block, which of its pixels each
//! phase writes (paper section 5.1), as a seeded permutation per block.

use crate::geometry::Size;
use crate::grid::Grid;

/// SplitMix64's finaliser: a well-mixed hash of one word.
pub(crate) fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The locally randomized grid's permutations: for every block, which of its pixels each
/// phase index writes. Made once per size, grid and seed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Permutations {
    grid: Grid,
    blocks_wide: u32,
    seed: u64,
    size: Size,
    /// `offsets[k * blocks + block]`: the pixel that phase `k` writes in `block`, as
    /// `dy << 2 | dx` (no division to take it apart; `n <= 4`).
    offsets: Vec<u8>,
}

impl Permutations {
    /// One seeded permutation per block (Fisher-Yates over the block's `n^2` pixels).
    pub(crate) fn new(size: Size, grid: Grid, seed: u64) -> Permutations {
        let n = grid.n();
        let count = grid.phase_count() as usize;
        let (bw, bh) = (size.width().div_ceil(n), size.height().div_ceil(n));
        let blocks = bw as usize * bh as usize;
        // Phase-major, so that a tick reads its phase's offsets in one sequential sweep.
        let mut offsets = vec![0u8; blocks * count];
        let mut perm = [0u8; 16];
        for block in 0..blocks {
            for (i, p) in perm.iter_mut().enumerate().take(count) {
                *p = i as u8;
            }
            let mut state = mix(seed ^ mix(block as u64));
            for i in (1..count).rev() {
                state = mix(state);
                let j = (state % (i as u64 + 1)) as usize;
                perm.swap(i, j);
            }
            for (k, &o) in perm.iter().enumerate().take(count) {
                let n = n as u8;
                offsets[k * blocks + block] = ((o / n) << 2) | (o % n);
            }
        }
        Permutations {
            grid,
            blocks_wide: bw,
            seed,
            size,
            offsets,
        }
    }

    /// True when these are the permutations for `size`, `grid` and `seed`.
    pub(crate) fn fits(&self, size: Size, grid: Grid, seed: u64) -> bool {
        self.size == size && self.grid == grid && self.seed == seed
    }

    /// The display pixel offset `(dx, dy)` in block `(bx, by)` that phase index `k` writes.
    #[cfg(test)]
    pub(crate) fn offset(&self, bx: u32, by: u32, k: u32) -> (u32, u32) {
        split(self.row(k, by)[bx as usize])
    }

    /// The offsets phase `k` writes in block row `by`, one byte (`dy << 2 | dx`, see
    /// [`split`]) per block.
    #[inline]
    pub(crate) fn row(&self, k: u32, by: u32) -> &[u8] {
        let blocks = self.offsets.len() / self.grid.phase_count() as usize;
        let start = k as usize * blocks + (by * self.blocks_wide) as usize;
        &self.offsets[start..start + self.blocks_wide as usize]
    }
}

/// A [`Permutations`] offset byte as the pixel `(dx, dy)` of its block.
#[inline(always)]
pub(crate) fn split(o: u8) -> (u32, u32) {
    (u32::from(o & 3), u32::from(o >> 2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_block_is_a_permutation() {
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            let size = Size::new(13, 7).unwrap();
            let p = Permutations::new(size, grid, 7);
            for by in 0..7u32.div_ceil(n) {
                for bx in 0..13u32.div_ceil(n) {
                    let mut seen: Vec<_> = (0..n * n).map(|k| p.offset(bx, by, k)).collect();
                    seen.sort();
                    seen.dedup();
                    assert_eq!(seen.len(), (n * n) as usize);
                }
            }
        }
    }
}
