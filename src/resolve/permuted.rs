//! The locally randomized grid's resolve (paper section 5.1): each block's sample goes to
//! the pixel its permutation gives this phase.

use super::Rows;
use crate::grid::Phase;
use crate::permutations::split;
use crate::pixel::load_rgba as load;
use crate::pixel::rgba_word_to_xrgb as convert;
use crate::target::PhaseTarget;

/// Writes phase `phase` of `target` into `rows` through the target's permutations; returns
/// the display pixels written.
pub(super) fn resolve(target: &PhaseTarget, rows: Rows<'_>, phase: Phase) -> u64 {
    let Rows {
        pixels,
        first,
        width,
        rect,
    } = rows;
    let lattice = target.lattice();
    let n = lattice.n();
    let blocks = lattice.blocks(&rect);
    let (bx0, by0, bx1, by1) = (blocks.x0, blocks.y0, blocks.x1, blocks.y1);
    let stride = target.size().width() as usize;
    let perms = target
        .permutations()
        .expect("the target holds the randomized grid's permutations");
    let (xs, xe) = (rect.x0, rect.x1);
    let (nu, w) = (n as usize, width);
    let mut written = 0u64;
    for by in by0..by1 {
        let offsets = perms.row(phase.index(), by);
        let src = &target.data()[by as usize * stride * 4..][..stride * 4];
        let sample = |bx: usize| convert(load(&src[bx * 4..bx * 4 + 4]));
        // Blocks wholly inside the rectangle write without a test.
        let (_, y0) = lattice.block_origin(0, by);
        let inner = if lattice.whole_blocks(rect.y0, rect.y1).contains(&by) {
            lattice.whole_blocks(xs, xe)
        } else {
            bx1..bx1
        };
        let inner0 = inner.start.clamp(bx0, bx1);
        let inner1 = inner.end.clamp(inner0, bx1);
        let base = (y0 as usize - first) * w;
        for bx in inner0 as usize..inner1 as usize {
            let (dx, dy) = split(offsets[bx]);
            pixels[base + dy as usize * w + bx * nu + dx as usize] = sample(bx);
        }
        written += u64::from(inner1 - inner0);
        for bx in (bx0..inner0).chain(inner1..bx1) {
            let (dx, dy) = split(offsets[bx as usize]);
            let (x0, y0) = lattice.block_origin(bx, by);
            let (x, y) = (x0 + dx, y0 + dy);
            if x >= xs && x < xe && y >= rect.y0 && y < rect.y1 {
                pixels[(y as usize - first) * w + x as usize] = sample(bx as usize);
                written += 1;
            }
        }
    }
    written
}
