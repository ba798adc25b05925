//! The semi-transparent grid's resolve (paper section 5.2): every pixel of a block moves
//! toward the block's new sample by a temporal filter's weight for how many phases ago it was
//! its own phase.

use super::Rows;
use crate::geometry::PixelRect;
use crate::grid::Phase;
use crate::pixel::{lerp_xrgb as blend, load_rgba as load, rgba_word_to_xrgb as convert};
use crate::target::PhaseTarget;
use crate::variant::TemporalFilter;

/// Blends phase `phase` of `target` into `rows` by `filter`; returns the display pixels
/// written.
pub(super) fn resolve(
    target: &PhaseTarget,
    rows: Rows<'_>,
    filter: TemporalFilter,
    phase: Phase,
) -> u64 {
    let grid = target.grid();
    let n = grid.n();
    // The weight of each pixel of a block this tick, by its distance in phase order.
    let count = grid.phase_count();
    let mut weights = [0u32; 16];
    for p in grid.phases() {
        let d = (p.index() + count - phase.index()) % count;
        weights[(p.dy() * n + p.dx()) as usize] = filter.weight(d);
    }
    let semi = match n {
        1 => semi_rows::<1>,
        2 => semi_rows::<2>,
        3 => semi_rows::<3>,
        _ => semi_rows::<4>,
    };
    semi(
        target,
        rows.pixels,
        rows.first,
        rows.width,
        rows.rect,
        &weights,
    )
}

/// The semi-transparent grid over `rect` (whose left edge is on a block boundary, as every
/// planned region's is), into `pixels`, the display's rows from `first` on: each display
/// row's pixels blend toward their block's sample by their offset's weight. `N` is a const so the per-block loop unrolls.
fn semi_rows<const N: usize>(
    target: &PhaseTarget,
    pixels: &mut [u32],
    first: usize,
    width: usize,
    rect: PixelRect,
    weights: &[u32; 16],
) -> u64 {
    let stride = target.size().width() as usize * 4;
    let lattice = target.lattice();
    let (x0, x1) = (rect.x0 as usize, rect.x1 as usize);
    let (bx0, offset) = lattice.block_and_offset(rect.x0);
    debug_assert_eq!(offset, 0);
    let bx0 = bx0 as usize;
    let mut written = 0u64;
    for y in rect.y0..rect.y1 {
        let (by, oy) = lattice.block_and_offset(y);
        let (by, oy, y) = (by as usize, oy as usize, y as usize);
        let mut w = [0u32; N];
        w.copy_from_slice(&weights[oy * N..oy * N + N]);
        let src = &target.data()[by * stride + bx0 * 4..(by + 1) * stride];
        let row = &mut pixels[(y - first) * width + x0..(y - first) * width + x1];
        for (block, p) in row.chunks_mut(N).zip(src.chunks_exact(4)) {
            let s = convert(load(p));
            for (px, &w) in block.iter_mut().zip(&w) {
                if w != 0 {
                    *px = blend(*px, s, w);
                    written += 1;
                }
            }
        }
    }
    written
}
