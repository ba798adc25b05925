//! Resolve: maps the phase image into the display, fused with the conversion to `0x00RRGGBB`.

use crate::display::Display;
use crate::target::PhaseTarget;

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

/// The resolve stage on its own: writes `target` into `display` by `mode`, converting to
/// `0x00RRGGBB`. Phase pixels whose display pixel is outside the display are discarded;
/// nothing outside either buffer is read or written. [`Compositor::tick`](crate::Compositor::tick)
/// calls it for you.
///
/// # Panics
/// If `target` was made for a display of another size.
pub fn resolve(target: &PhaseTarget, display: &mut Display, mode: ResolveMode) {
    assert_eq!(
        target.display_size(),
        display.size(),
        "the phase target was made for another display size"
    );
    match (mode, target.grid().n()) {
        (_, 1) => scatter::<1>(target, display),
        (ResolveMode::Scatter, 2) => scatter::<2>(target, display),
        (ResolveMode::Scatter, 3) => scatter::<3>(target, display),
        (ResolveMode::Scatter, _) => scatter::<4>(target, display),
        (ResolveMode::Fill, 2) => fill::<2>(target, display),
        (ResolveMode::Fill, 3) => fill::<3>(target, display),
        (ResolveMode::Fill, _) => fill::<4>(target, display),
    }
}

/// Converts one premultiplied RGBA8 pixel, read as a little-endian word, to `0x00RRGGBB`.
#[inline(always)]
pub(crate) fn convert(word: u32) -> u32 {
    ((word & 0xff) << 16) | (word & 0xff00) | ((word >> 16) & 0xff)
}

#[inline(always)]
fn load(px: &[u8]) -> u32 {
    u32::from_le_bytes([px[0], px[1], px[2], px[3]])
}

// `N` is a const so that the strided loops compile to fixed-step code for each grid size.
fn scatter<const N: usize>(target: &PhaseTarget, display: &mut Display) {
    let phase = target.phase();
    let (dx, dy) = (phase.dx() as usize, phase.dy() as usize);
    let width = display.size().width() as usize;
    let height = display.size().height() as usize;
    let src_stride = target.size().width() as usize * 4;
    let pixels = display.pixels_mut();
    for (y, src_row) in target.data().chunks_exact(src_stride).enumerate() {
        let row = N * y + dy;
        if row >= height {
            break;
        }
        let Some(dst_row) = pixels[row * width..(row + 1) * width].get_mut(dx..) else {
            continue;
        };
        if N == 1 {
            for (dst, src) in dst_row.iter_mut().zip(src_row.chunks_exact(4)) {
                *dst = convert(load(src));
            }
        } else {
            for (dst, src) in dst_row.chunks_mut(N).zip(src_row.chunks_exact(4)) {
                dst[0] = convert(load(src));
            }
        }
    }
}

fn fill<const N: usize>(target: &PhaseTarget, display: &mut Display) {
    let width = display.size().width() as usize;
    let height = display.size().height() as usize;
    let src_stride = target.size().width() as usize * 4;
    let pixels = display.pixels_mut();
    for (y, src_row) in target.data().chunks_exact(src_stride).enumerate() {
        let first = N * y;
        let rows = (first + N).min(height) - first;
        let (head, rest) = pixels[first * width..].split_at_mut(width);
        for (dst, src) in head.chunks_mut(N).zip(src_row.chunks_exact(4)) {
            dst.fill(convert(load(src)));
        }
        for copy in rest.chunks_exact_mut(width).take(rows - 1) {
            copy.copy_from_slice(head);
        }
    }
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
    fn conversion_swaps_to_xrgb() {
        assert_eq!(convert(load(&[0x11, 0x22, 0x33, 0xff])), 0x0011_2233);
    }

    #[test]
    fn scatter_writes_exactly_the_phase_pixels() {
        for (w, h) in [(1, 1), (3, 5), (7, 2), (16, 9)] {
            let size = Size::new(w, h).unwrap();
            for n in 1..=4 {
                let grid = Grid::new(n).unwrap();
                for k in 0..grid.phase_count() {
                    let t = target_with_ramp(size, grid, k);
                    let mut d = Display::new(size, 0xdead);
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
            let mut d = Display::new(size, 0xdead);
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
