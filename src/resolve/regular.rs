//! The regular grid's resolve: each phase pixel to its one display pixel per block
//! (scatter), or over its whole block (fill).

use crate::geometry::PixelRect;
use crate::pixel::{load_rgba as load, rgba_word_to_xrgb as convert};
use crate::target::PhaseTarget;

// `N` is a const so that the strided loops compile to fixed-step code for each grid size.
// `pixels` holds the display's rows from `first_row` on, and `rect` lies within them.
pub(super) fn scatter<const N: usize>(
    target: &PhaseTarget,
    pixels: &mut [u32],
    first_row: usize,
    width: usize,
    rect: PixelRect,
) -> u64 {
    let lattice = target.lattice();
    let dx = target.phase().dx() as usize;
    let dy = target.phase().dy() as usize;
    let src_stride = target.size().width() as usize * 4;
    let x1 = rect.x1 as usize;
    // The phase columns whose display column N*px + dx lies in the rectangle's columns.
    let columns = lattice.columns(rect.x0, rect.x1);
    let (px0, px1) = (columns.start as usize, columns.end as usize);
    if px1 <= px0 {
        return 0;
    }
    let mut written = 0;
    let py0 = lattice.rows(rect.y0, rect.y1).start as usize;
    for py in py0.. {
        let row = N * py + dy;
        if row >= rect.y1 as usize {
            break;
        }
        let src_row = &target.data()[py * src_stride..(py + 1) * src_stride];
        let src = &src_row[px0 * 4..px1 * 4];
        let at = (row - first_row) * width;
        let dst_row = &mut pixels[at + N * px0 + dx..at + x1];
        if N == 1 {
            for (dst, src) in dst_row.iter_mut().zip(src.chunks_exact(4)) {
                *dst = convert(load(src));
            }
        } else {
            for (dst, src) in dst_row.chunks_mut(N).zip(src.chunks_exact(4)) {
                dst[0] = convert(load(src));
            }
        }
        written += (px1 - px0) as u64;
    }
    written
}

pub(super) fn fill<const N: usize>(
    target: &PhaseTarget,
    pixels: &mut [u32],
    first_row: usize,
    width: usize,
    rect: PixelRect,
) -> u64 {
    let lattice = target.lattice();
    let src_stride = target.size().width() as usize * 4;
    let (x0, x1) = (rect.x0 as usize, rect.x1 as usize);
    let blocks = lattice.blocks(&rect);
    for py in blocks.y0..blocks.y1 {
        let (_, top) = lattice.block_origin(0, py);
        let first = (top as usize).max(rect.y0 as usize);
        let last = (top as usize + N).min(rect.y1 as usize);
        let src_row = &target.data()[py as usize * src_stride..][..src_stride];
        let (head, rest) = pixels[(first - first_row) * width..].split_at_mut(width);
        for px in blocks.x0..blocks.x1 {
            let (left, _) = lattice.block_origin(px, 0);
            let (left, px) = (left as usize, px as usize);
            let word = convert(load(&src_row[px * 4..px * 4 + 4]));
            head[left.max(x0)..(left + N).min(x1)].fill(word);
        }
        for copy in rest.chunks_exact_mut(width).take(last - first - 1) {
            copy[x0..x1].copy_from_slice(&head[x0..x1]);
        }
    }
    rect.area()
}
