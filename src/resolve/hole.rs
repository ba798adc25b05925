//! The bleeding hole's resolve (paper section 5.3): inside a circle each block's sample
//! fills its whole block, in a border around it with a falling probability, and elsewhere
//! it goes to its one pixel as in the regular grid.

use super::Rows;
use crate::geometry::{PixelRect, Size};
use crate::grid::Lattice;
use crate::permutations::mix;
use crate::pixel::{load_rgba as load, rgba_word_to_xrgb as convert};
use crate::target::PhaseTarget;
use crate::variant::Hole;

/// Writes the phase of `target` into `rows` with `hole` at `tick`; returns the display
/// pixels written.
pub(super) fn resolve(target: &PhaseTarget, rows: Rows<'_>, hole: &Hole, tick: u64) -> u64 {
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
    let stride = target.size().width() as usize * 4;
    let (xs, xe) = (rect.x0, rect.x1);
    let at = |x: u32, y: u32| (y as usize - first) * width + x as usize;
    let mut written = 0u64;
    for by in by0..by1 {
        let (full, border) = hole_spans(hole, lattice, by);
        let src = &target.data()[by as usize * stride..(by as usize + 1) * stride];
        for bx in bx0..bx1 {
            let s = convert(load(&src[bx as usize * 4..bx as usize * 4 + 4]));
            let whole = full.contains(&bx)
                || (border.contains(&bx) && writes_block(hole, lattice, bx, by, tick));
            let (x0, y0) = lattice.block_origin(bx, by);
            if whole {
                for y in y0.max(rect.y0)..(y0 + n).min(rect.y1) {
                    for x in x0.max(xs)..(x0 + n).min(xe) {
                        pixels[at(x, y)] = s;
                        written += 1;
                    }
                }
            } else {
                let (x, y) = lattice.display_of(bx, by);
                if x >= xs && x < xe && y >= rect.y0 && y < rect.y1 {
                    pixels[at(x, y)] = s;
                    written += 1;
                }
            }
        }
    }
    written
}

/// For block row `by`: the blocks whose centre is inside the hole, and those in its border
/// band (a superset, tested one by one), as ranges of block columns.
fn hole_spans(
    hole: &Hole,
    lattice: Lattice,
    by: u32,
) -> (std::ops::Range<u32>, std::ops::Range<u32>) {
    let dy = lattice.block_centre(by) - hole.centre.1;
    let span = |radius: f32| {
        let reach2 = radius * radius - dy * dy;
        if !(reach2 >= 0.0 && hole.centre.0.is_finite()) {
            return 0..0;
        }
        let reach = reach2.sqrt();
        lattice.blocks_centred_in(hole.centre.0 - reach, hole.centre.0 + reach)
    };
    // The inner span is shrunk by a hair, so rounding never puts a border block inside;
    // writes_block decides those exactly.
    let inner = span(hole.radius - 1e-3);
    let outer = span(hole.radius + border_width(hole, lattice.n()) + 1.0);
    (inner, outer)
}

/// The width of the bleeding hole's diffuse border, in display pixels, beyond its radius.
fn border_width(hole: &Hole, n: u32) -> f32 {
    (hole.radius * 0.25).max(4.0 * n as f32)
}

/// Whether block `(bx, by)`'s sample writes the whole block at `tick`: always inside the
/// hole; in the border with a probability that falls from 1 at the circle to 0 at the
/// border's outer edge, drawn from the seed, the block and the tick.
fn writes_block(hole: &Hole, lattice: Lattice, bx: u32, by: u32, tick: u64) -> bool {
    let (cx, cy) = (lattice.block_centre(bx), lattice.block_centre(by));
    let d = ((cx - hole.centre.0).powi(2) + (cy - hole.centre.1).powi(2)).sqrt();
    if !(d.is_finite() && hole.radius.is_finite()) {
        return false;
    }
    if d <= hole.radius {
        return true;
    }
    let band = border_width(hole, lattice.n());
    if d >= hole.radius + band {
        return false;
    }
    let p = 1.0 - (d - hole.radius) / band;
    let key = mix(hole.seed ^ mix(u64::from(bx) << 32 | u64::from(by)) ^ mix(tick));
    ((key >> 40) as f32 / (1u64 << 24) as f32) < p
}

/// The display rectangle the hole (with its border) can reach, for making its tiles crisp.
pub(crate) fn hole_bounds(hole: &Hole, n: u32, size: Size) -> PixelRect {
    let r = hole.radius + border_width(hole, n) + n as f32;
    PixelRect::covering(
        hole.centre.0 - r,
        hole.centre.1 - r,
        hole.centre.0 + r,
        hole.centre.1 + r,
        size,
    )
}
