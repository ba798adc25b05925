//! Variants: the resolve step's other mappings from phase image to display (paper section 5):
//! per-block permutations, blending through a temporal filter, and the bleeding hole.

use crate::display::Display;
use crate::geometry::{PixelRect, Size};
use crate::grid::{Grid, Phase};
use crate::pixel::{lerp_xrgb as blend, rgba_word_to_xrgb as convert};
use crate::plan::{Hole, Variant};
use crate::resolve::in_bands;
use crate::target::PhaseTarget;

/// SplitMix64's finaliser: a well-mixed hash of one word.
fn mix(mut z: u64) -> u64 {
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

/// Resolves `target` (phase `phase`, at tick `tick`) into the blocks of `rect` by `variant`.
/// Returns the display pixels written. For [`Variant::Random`] the target holds the
/// permutations.
pub(crate) fn resolve_variant(
    target: &PhaseTarget,
    display: &mut Display,
    variant: &Variant,
    rect: PixelRect,
    phase: Phase,
    tick: u64,
) -> u64 {
    let n = target.grid().n();
    let rect = rect.intersect(&PixelRect::of_size(display.size()));
    if rect.is_empty() {
        return 0;
    }
    // Bands of whole block rows, on every thread: each band's rows of the display.
    in_bands(display, rect, n as usize, |band, first, width, rect| {
        resolve_rows(target, band, first, width, rect, variant, phase, tick)
    })
}

/// [`resolve_variant`] for the rows of `rect`, which are `band`'s from display row `first`
/// on, `width` pixels each; `rect`'s rows are whole block rows but at the display's edge.
#[allow(
    clippy::too_many_arguments,
    reason = "one band of resolve_variant's work"
)]
fn resolve_rows(
    target: &PhaseTarget,
    band: &mut [u32],
    first: usize,
    width: usize,
    rect: PixelRect,
    variant: &Variant,
    phase: Phase,
    tick: u64,
) -> u64 {
    let grid = target.grid();
    let n = grid.n();
    let (bx0, by0) = (rect.x0 / n, rect.y0 / n);
    let (bx1, by1) = (rect.x1.div_ceil(n), rect.y1.div_ceil(n));
    let stride = target.size().width() as usize;
    let src = target.data();
    let samples = |by: u32| {
        let row = &src[by as usize * stride * 4..(by as usize + 1) * stride * 4];
        row.chunks_exact(4)
            .map(|p| convert(u32::from_le_bytes([p[0], p[1], p[2], p[3]])))
    };
    // The band's pixel at display (x, y).
    let at = |x: u32, y: u32| (y as usize - first) * width + x as usize;
    let pixels = band;
    let (xs, xe) = (rect.x0, rect.x1);
    let mut written = 0u64;
    match variant {
        Variant::Random { .. } => {
            let perms = target
                .permutations()
                .expect("the target holds the randomized grid's permutations");
            let (nu, w) = (n as usize, width);
            for by in by0..by1 {
                let offsets = perms.row(phase.index(), by);
                let src = &src[by as usize * stride * 4..][..stride * 4];
                let sample = |bx: usize| {
                    let p = &src[bx * 4..bx * 4 + 4];
                    convert(u32::from_le_bytes([p[0], p[1], p[2], p[3]]))
                };
                // Blocks wholly inside the rectangle write without a test.
                let whole_rows = by * n >= rect.y0 && by * n + n <= rect.y1;
                let (inner0, inner1) = if whole_rows {
                    (xs.div_ceil(n).min(bx1), (xe / n).max(bx0))
                } else {
                    (bx1, bx1)
                };
                let (inner0, inner1) = (inner0.max(bx0), inner1.max(inner0.max(bx0)));
                let base = (by as usize * nu - first) * w;
                for bx in inner0 as usize..inner1 as usize {
                    let (dx, dy) = split(offsets[bx]);
                    pixels[base + dy as usize * w + bx * nu + dx as usize] = sample(bx);
                }
                written += u64::from(inner1 - inner0);
                for bx in (bx0..inner0).chain(inner1..bx1) {
                    let (dx, dy) = split(offsets[bx as usize]);
                    let (x, y) = (bx * n + dx, by * n + dy);
                    if x >= xs && x < xe && y >= rect.y0 && y < rect.y1 {
                        pixels[at(x, y)] = sample(bx as usize);
                        written += 1;
                    }
                }
            }
        }
        Variant::Semi { filter } => {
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
            written += semi(target, pixels, first, width, rect, &weights);
        }
        Variant::Hole(hole) => {
            for by in by0..by1 {
                let (full, band) = hole_spans(hole, n, by);
                for (bx, s) in samples(by)
                    .enumerate()
                    .skip(bx0 as usize)
                    .take((bx1 - bx0) as usize)
                {
                    let bx = bx as u32;
                    let whole = full.contains(&bx)
                        || (band.contains(&bx) && writes_block(hole, n, bx, by, tick));
                    let (x0, y0) = (bx * n, by * n);
                    if whole {
                        for y in y0.max(rect.y0)..(y0 + n).min(rect.y1) {
                            for x in x0.max(xs)..(x0 + n).min(xe) {
                                pixels[at(x, y)] = s;
                                written += 1;
                            }
                        }
                    } else {
                        let (x, y) = (x0 + phase.dx(), y0 + phase.dy());
                        if x >= xs && x < xe && y >= rect.y0 && y < rect.y1 {
                            pixels[at(x, y)] = s;
                            written += 1;
                        }
                    }
                }
            }
        }
        Variant::Regular => unreachable!("the regular grid resolves in resolve.rs"),
    }
    written
}

/// The semi-transparent grid over `rect` (whose left edge is on a block boundary, as every
/// planned region's is), into `pixels`, the display's rows from `first` on: each display row's pixels blend toward their block's sample by
/// their offset's weight. `N` is a const so the per-block loop unrolls.
fn semi_rows<const N: usize>(
    target: &PhaseTarget,
    pixels: &mut [u32],
    first: usize,
    width: usize,
    rect: PixelRect,
    weights: &[u32; 16],
) -> u64 {
    let stride = target.size().width() as usize * 4;
    let (x0, x1) = (rect.x0 as usize, rect.x1 as usize);
    debug_assert_eq!(x0 % N, 0);
    let mut written = 0u64;
    for y in rect.y0 as usize..rect.y1 as usize {
        let (by, oy) = (y / N, y % N);
        let mut w = [0u32; N];
        w.copy_from_slice(&weights[oy * N..oy * N + N]);
        let src = &target.data()[by * stride + x0 / N * 4..(by + 1) * stride];
        let row = &mut pixels[(y - first) * width + x0..(y - first) * width + x1];
        for (block, p) in row.chunks_mut(N).zip(src.chunks_exact(4)) {
            let s = convert(u32::from_le_bytes([p[0], p[1], p[2], p[3]]));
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

/// For block row `by`: the blocks whose centre is inside the hole, and those in its border
/// band (a superset, tested one by one), as ranges of block columns.
fn hole_spans(hole: &Hole, n: u32, by: u32) -> (std::ops::Range<u32>, std::ops::Range<u32>) {
    let half = n as f32 / 2.0;
    let dy = (by * n) as f32 + half - hole.centre.1;
    let span = |radius: f32| {
        let reach2 = radius * radius - dy * dy;
        if !(reach2 >= 0.0 && hole.centre.0.is_finite()) {
            return 0..0;
        }
        let reach = reach2.sqrt();
        // Block centres bx * n + half within centre.x ± reach.
        let lo = ((hole.centre.0 - reach - half) / n as f32).ceil().max(0.0);
        let hi = ((hole.centre.0 + reach - half) / n as f32).floor() + 1.0;
        if hi <= lo || hi.is_nan() {
            return 0..0;
        }
        lo as u32..hi.min(u32::MAX as f32) as u32
    };
    // The inner span is shrunk by a hair, so rounding never puts a border block inside;
    // writes_block decides those exactly.
    let inner = span(hole.radius - 1e-3);
    let outer = span(hole.radius + border_width(hole, n) + 1.0);
    (inner, outer)
}

/// The width of the bleeding hole's diffuse border, in display pixels, beyond its radius.
pub(crate) fn border_width(hole: &Hole, n: u32) -> f32 {
    (hole.radius * 0.25).max(4.0 * n as f32)
}

/// Whether block `(bx, by)`'s sample writes the whole block at `tick`: always inside the
/// hole; in the border with a probability that falls from 1 at the circle to 0 at the
/// border's outer edge, drawn from the seed, the block and the tick.
pub(crate) fn writes_block(hole: &Hole, n: u32, bx: u32, by: u32, tick: u64) -> bool {
    let half = n as f32 / 2.0;
    let (cx, cy) = ((bx * n) as f32 + half, (by * n) as f32 + half);
    let d = ((cx - hole.centre.0).powi(2) + (cy - hole.centre.1).powi(2)).sqrt();
    if !(d.is_finite() && hole.radius.is_finite()) {
        return false;
    }
    if d <= hole.radius {
        return true;
    }
    let band = border_width(hole, n);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::TemporalFilter;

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

    #[test]
    fn the_papers_ramp() {
        let f = TemporalFilter::Ramp;
        assert_eq!([0, 1, 2, 3].map(|d| f.weight(d)), [256, 0, 128, 64]);
        assert_eq!(
            [0, 1, 2, 3].map(|d| TemporalFilter::Box.weight(d)),
            [256, 0, 0, 0]
        );
    }
}
