//! Resolve: maps the phase image into the display, fused with the conversion to `0x00RRGGBB`,
//! by the variant's sample mapping: regular, permuted (the randomized grid), blended (the
//! semi-transparent grid) or the bleeding hole, each in a file of its own.

mod blended;
mod hole;
mod permuted;
mod regular;

pub(crate) use hole::hole_bounds;
use regular::{fill, scatter};

use crate::bands::{self, Cut};
use crate::display::DisplayImage;
use crate::geometry::PixelRect;
use crate::plan::Treatment;
use crate::target::PhaseTarget;
use crate::variant::Variant;

/// How a tick's phase image is written into the display.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ResolveMode {
    /// Each phase pixel overwrites its one display pixel per block (paper section 3).
    Scatter,
    /// Each phase pixel overwrites its whole `n x n` block: pixel replication. Used for the
    /// first tick after the display was created, resized or switched to another grid, so that
    /// nothing stale or blank is ever shown; later ticks refine it to full resolution.
    Fill,
}

impl ResolveMode {
    /// How a region the tick plan gives `treatment` is resolved: [`Treatment::Fill`] fills,
    /// [`Treatment::Phase`] scatters, and [`Treatment::Full`], [`Treatment::Cached`] and
    /// [`Treatment::Revealed`] have no mode, since they are copied from a full-resolution image
    /// rather than resolved from a phase.
    pub fn of(treatment: Treatment) -> Option<ResolveMode> {
        match treatment {
            Treatment::Fill => Some(ResolveMode::Fill),
            Treatment::Phase => Some(ResolveMode::Scatter),
            Treatment::Full | Treatment::Cached | Treatment::Revealed => None,
        }
    }
}

/// The resolve stage on its own: writes `target` into `display` by `mode`, converting to
/// `0x00RRGGBB`. Phase pixels whose display pixel is outside the display are discarded;
/// nothing outside either buffer is read or written. [`Compositor::tick`](crate::Compositor::tick)
/// calls it for you.
///
/// # Panics
/// If `target` was made for a display of another size.
pub fn resolve(target: &PhaseTarget, display: &mut DisplayImage, mode: ResolveMode) {
    let whole = PixelRect::of_size(display.size());
    resolve_region(target, display, mode, whole);
}

/// [`resolve`] limited to the display pixels of `rect`, which must be aligned to the grid's
/// blocks (or end at the display's edge) for every block it touches to be written whole.
/// Returns the display pixels written.
pub(crate) fn resolve_region(
    target: &PhaseTarget,
    display: &mut DisplayImage,
    mode: ResolveMode,
    rect: PixelRect,
) -> u64 {
    assert_eq!(
        target.display_size(),
        display.size(),
        "the phase target was made for another display size"
    );
    let rect = rect.intersect(&PixelRect::of_size(display.size()));
    if rect.is_empty() {
        return 0;
    }
    let n = target.grid().n() as usize;
    in_bands(display, rect, n, |band, first_row, width, rect| {
        match (mode, n) {
            (_, 1) => scatter::<1>(target, band, first_row, width, rect),
            (ResolveMode::Scatter, 2) => scatter::<2>(target, band, first_row, width, rect),
            (ResolveMode::Scatter, 3) => scatter::<3>(target, band, first_row, width, rect),
            (ResolveMode::Scatter, _) => scatter::<4>(target, band, first_row, width, rect),
            (ResolveMode::Fill, 2) => fill::<2>(target, band, first_row, width, rect),
            (ResolveMode::Fill, 3) => fill::<3>(target, band, first_row, width, rect),
            (ResolveMode::Fill, _) => fill::<4>(target, band, first_row, width, rect),
        }
    })
}

/// The resolve stage for one region of a tick: writes `target` into the blocks of `rect` by
/// `mode` and `variant` (a fill is the same for every variant). Returns the display pixels
/// written, and whether they are exactly the phase's own pixels of the rectangle (what the
/// present stage can copy as a phase).
pub(crate) fn resolve_into(
    target: &PhaseTarget,
    display: &mut DisplayImage,
    mode: ResolveMode,
    variant: &Variant,
    rect: PixelRect,
) -> (u64, bool) {
    if mode == ResolveMode::Fill || *variant == Variant::Regular {
        let written = resolve_region(target, display, mode, rect);
        (written, mode == ResolveMode::Scatter)
    } else {
        (resolve_variant(target, display, variant, rect), false)
    }
}

/// Resolves `target` (its phase, at its tick) into the blocks of `rect` by a variant other
/// than the regular grid, in bands of whole block rows on every thread. Returns the display
/// pixels written. For [`Variant::Random`] the target holds the permutations.
fn resolve_variant(
    target: &PhaseTarget,
    display: &mut DisplayImage,
    variant: &Variant,
    rect: PixelRect,
) -> u64 {
    let (phase, tick) = (target.phase(), target.tick());
    let rect = rect.intersect(&PixelRect::of_size(display.size()));
    if rect.is_empty() {
        return 0;
    }
    let n = target.grid().n() as usize;
    in_bands(display, rect, n, |pixels, first, width, rect| {
        let rows = Rows {
            pixels,
            first,
            width,
            rect,
        };
        match variant {
            Variant::Random { .. } => permuted::resolve(target, rows, phase),
            Variant::Semi { filter } => blended::resolve(target, rows, *filter, phase),
            Variant::Hole(hole) => hole::resolve(target, rows, hole, tick),
            Variant::Regular => unreachable!("the regular grid resolves by resolve_region"),
        }
    })
}

/// One band of display rows to resolve into: `pixels` holds the display's rows from `first`
/// on, `width` pixels each, and `rect` (within them) is what to write.
struct Rows<'a> {
    pixels: &'a mut [u32],
    first: usize,
    width: usize,
    rect: PixelRect,
}

/// Runs `work(band, first_row, width, rect)` over bands of the display rows of `rect` (cut by
/// [`bands`](crate::bands), whole blocks of `n` rows each, so a block is never split), `band`
/// holding the display's rows from `first_row` on and `rect` cut down to them. Returns the
/// pixels written.
fn in_bands(
    display: &mut DisplayImage,
    rect: PixelRect,
    n: usize,
    work: impl Fn(&mut [u32], usize, usize, PixelRect) -> u64 + Sync,
) -> u64 {
    let width = display.size().width() as usize;
    let cut = Cut::aligned(rect.y0 as usize..rect.y1 as usize, rect.width() as usize, n);
    bands::run(
        display.pixels_mut(),
        width,
        &cut,
        bands::alike,
        |rows, band| {
            let cut = PixelRect {
                y0: rect.y0.max(rows.start as u32),
                y1: rect.y1.min(rows.end as u32),
                ..rect
            };
            work(band, rows.start, width, cut)
        },
    )
}

/// Copies the pixels of `rect` from a full-resolution (1 x 1 grid) target into the display.
/// Returns the pixels written.
pub(crate) fn copy_full(target: &PhaseTarget, display: &mut DisplayImage, rect: PixelRect) -> u64 {
    debug_assert_eq!(target.grid().n(), 1);
    let rect = rect.intersect(&PixelRect::of_size(display.size()));
    if rect.is_empty() {
        return 0;
    }
    in_bands(display, rect, 1, |band, first_row, width, rect| {
        scatter::<1>(target, band, first_row, width, rect)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Grid, Size};

    fn target_with_ramp(display: Size, grid: Grid, phase: u32) -> PhaseTarget {
        let mut t = PhaseTarget::new(display, grid);
        t.begin(0, grid.phase(phase), [0, 0, 0, 255]);
        for (k, px) in t.data_mut().chunks_exact_mut(4).enumerate() {
            px.copy_from_slice(&[k as u8, (k >> 8) as u8, 7, 255]);
        }
        t
    }

    #[test]
    fn scatter_writes_exactly_the_phase_pixels() {
        for (w, h) in [(1, 1), (3, 5), (7, 2), (16, 9)] {
            let size = Size::new(w, h).unwrap();
            for n in 1..=4 {
                let grid = Grid::new(n).unwrap();
                for k in 0..grid.phase_count() {
                    let t = target_with_ramp(size, grid, k);
                    let mut d = DisplayImage::new(size, 0xdead);
                    resolve(&t, &mut d, ResolveMode::Scatter);
                    let phase = grid.phase(k);
                    for y in 0..h {
                        for x in 0..w {
                            let got = d.pixel(x, y).unwrap();
                            if x % n == phase.dx() && y % n == phase.dy() {
                                let i = ((y / n) * t.size().width() + x / n) as usize;
                                let want = ((i as u32 & 0xff) << 16) | (i as u32 & 0xff00) | 7;
                                assert_eq!(got, want, "{w}x{h} n={n} phase {k} at ({x},{y})");
                            } else {
                                assert_eq!(got, 0xdead, "{w}x{h} n={n} phase {k} at ({x},{y})");
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn fill_replicates_each_phase_pixel_over_its_block() {
        let size = Size::new(7, 5).unwrap();
        for n in 2..=4 {
            let grid = Grid::new(n).unwrap();
            let t = target_with_ramp(size, grid, 1);
            let mut d = DisplayImage::new(size, 0xdead);
            resolve(&t, &mut d, ResolveMode::Fill);
            for y in 0..5 {
                for x in 0..7 {
                    let i = (y / n) * t.size().width() + x / n;
                    assert_eq!(d.pixel(x, y).unwrap() >> 16, i & 0xff, "n={n} ({x},{y})");
                }
            }
        }
    }
}
