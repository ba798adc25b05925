//! Coverage masks drawn into a phase image: each phase pixel takes the coverage of the display
//! pixel it samples (the strided method), so a mask costs its area over `n²` a phase and a
//! still one converges to full redraw exactly.

use tiny_skia::{Color, Mask};

use crate::geometry::PixelRect;
use crate::grid::Lattice;

/// Blends `color` source-over through `mask`, whose top-left pixel lies on display pixel
/// `(x, y)`, into `pixels` (premultiplied RGBA8 rows of `width` pixels): the phase image of
/// `lattice`, at its samples inside `clip`. The arithmetic is tiny-skia's for a fill through a
/// mask (`fill_rect` with a mask of the pixmap's size), so at full resolution the bytes are
/// the ones tiny-skia draws.
#[allow(clippy::too_many_arguments)]
pub(crate) fn fill_mask(
    pixels: &mut [u8],
    width: u32,
    lattice: Lattice,
    clip: PixelRect,
    mask: &Mask,
    x: i32,
    y: i32,
    color: Color,
) {
    let (mw, mh) = (i64::from(mask.width()), i64::from(mask.height()));
    let (x, y) = (i64::from(x), i64::from(y));
    // The display pixels both the mask and the clip hold.
    let x0 = x.max(i64::from(clip.x0));
    let x1 = (x + mw).min(i64::from(clip.x1));
    let y0 = y.max(i64::from(clip.y0));
    let y1 = (y + mh).min(i64::from(clip.y1));
    if x0 >= x1 || y0 >= y1 || width == 0 {
        return;
    }
    let height = (pixels.len() / 4 / width as usize) as u32;
    // In range of u32: the clip's.
    let (x0, x1, y0, y1) = (x0 as u32, x1 as u32, y0 as u32, y1 as u32);
    let columns = lattice.columns(x0, x1);
    let columns = columns.start..columns.end.min(width);
    let rows = lattice.rows(y0, y1);
    let rows = rows.start..rows.end.min(height);
    if columns.is_empty() {
        return;
    }
    let source = premultiplied_u16(color);
    let n = lattice.n() as usize;
    let coverage = mask.data();
    for row in rows {
        let (first, display_row) = lattice.display_of(columns.start, row);
        let mask_row = (i64::from(display_row) - y) as usize * mw as usize;
        let mut at = mask_row + (i64::from(first) - x) as usize;
        let start = (row as usize * width as usize + columns.start as usize) * 4;
        let end = start + columns.len() * 4;
        for pixel in pixels[start..end].chunks_exact_mut(4) {
            let c = u16::from(coverage[at]);
            at += n;
            if c != 0 {
                blend(pixel, source, c, false);
            }
        }
    }
}

/// Blends premultiplied `source` into `pixel` at coverage `c` (1 to 255) as tiny-skia's 16-bit
/// pipeline does: `lerp`, as it draws an opaque colour without a mask (source, lerped by the
/// coverage); otherwise scaled by the coverage and drawn source over.
#[inline(always)]
pub(super) fn blend(pixel: &mut [u8], source: [u16; 4], c: u16, lerp: bool) {
    if lerp {
        for (d, s) in pixel.iter_mut().zip(source) {
            *d = div255(u16::from(*d) * (255 - c) + s * c) as u8;
        }
    } else {
        let s = source.map(|v| div255(v * c));
        let inv = 255 - s[3];
        for (d, s) in pixel.iter_mut().zip(s) {
            *d = (s + div255(u16::from(*d) * inv)) as u8;
        }
    }
}

/// `color` premultiplied in 8 bits a channel, rounded as tiny-skia's pipeline rounds a
/// uniform colour.
pub(super) fn premultiplied_u16(color: Color) -> [u16; 4] {
    let c = color.premultiply();
    [c.red(), c.green(), c.blue(), c.alpha()].map(|v| (v * 255.0 + 0.5) as u16)
}

/// tiny-skia's division by 255 in its 16-bit pipeline.
#[inline(always)]
fn div255(v: u16) -> u16 {
    (v + 255) >> 8
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;
    use tiny_skia::{Paint, Pixmap, Rect, Transform};

    /// A mask of `w x h` with pseudo-random coverage, zero and full included.
    fn mask(w: u32, h: u32, seed: u32) -> Mask {
        let mut m = Mask::new(w, h).unwrap();
        let mut s = seed.wrapping_mul(2_654_435_761).max(1);
        for v in m.data_mut() {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            *v = match s % 5 {
                0 => 0,
                1 => 255,
                _ => (s >> 8) as u8,
            };
        }
        m
    }

    /// A display of translucent noise, premultiplied.
    fn background(w: u32, h: u32) -> Pixmap {
        let mut p = Pixmap::new(w, h).unwrap();
        for (k, px) in p.data_mut().chunks_exact_mut(4).enumerate() {
            let a = (k * 37 % 256) as u8;
            let c = |m: usize| ((k * m % 256) as u16 * u16::from(a) / 255) as u8;
            px.copy_from_slice(&[c(11), c(23), c(5), a]);
        }
        p
    }

    #[test]
    fn at_full_resolution_a_mask_draws_what_tiny_skia_draws_through_it() {
        let (w, h) = (37, 29);
        for (seed, (x, y)) in [(0, 0), (5, 3), (-7, 11), (30, -4), (20, 20)]
            .into_iter()
            .enumerate()
        {
            let m = mask(13, 9, seed as u32);
            for color in [
                Color::from_rgba8(250, 180, 60, 255),
                Color::from_rgba8(40, 200, 90, 128),
                Color::from_rgba8(255, 255, 255, 3),
            ] {
                let mut ours = background(w, h);
                fill_mask(
                    ours.data_mut(),
                    w,
                    Lattice::of_offsets(1, 0, 0),
                    PixelRect::from_xywh(0, 0, w, h),
                    &m,
                    x,
                    y,
                    color,
                );
                // tiny-skia's own: a rectangle through a mask of the pixmap's size.
                let mut placed = Mask::new(w, h).unwrap();
                for my in 0..m.height() as i32 {
                    for mx in 0..m.width() as i32 {
                        let (dx, dy) = (x + mx, y + my);
                        if (0..w as i32).contains(&dx) && (0..h as i32).contains(&dy) {
                            placed.data_mut()[(dy as u32 * w + dx as u32) as usize] =
                                m.data()[(my as u32 * m.width() + mx as u32) as usize];
                        }
                    }
                }
                let mut theirs = background(w, h);
                let mut paint = Paint::default();
                paint.set_color(color);
                paint.anti_alias = false;
                let all = Rect::from_xywh(0.0, 0.0, w as f32, h as f32).unwrap();
                theirs.fill_rect(all, &paint, Transform::identity(), Some(&placed));
                assert!(ours == theirs, "mask {seed} at ({x}, {y}), {color:?}");
            }
        }
    }

    #[test]
    fn a_mask_anywhere_draws_only_where_it_lies_and_never_panics() {
        let (w, h) = (16u32, 12u32);
        let m = mask(9, 7, 3);
        let color = Color::from_rgba8(200, 10, 90, 255);
        for (x, y) in [
            (i32::MIN, i32::MIN),
            (i32::MAX, i32::MAX),
            (i32::MAX - 3, 2),
            (-9, 0),
            (16, 5),
            (3, i32::MIN + 1),
        ] {
            for n in 1..=4 {
                let lattice = Lattice::of_offsets(n, n - 1, 0);
                let (pw, ph) = (w.div_ceil(n), h.div_ceil(n));
                let mut image = vec![7u8; (pw * ph * 4) as usize];
                let clip = PixelRect::from_xywh(0, 0, w, h);
                fill_mask(&mut image, pw, lattice, clip, &m, x, y, color);
                assert!(image.iter().all(|&v| v == 7), "({x}, {y}) at n = {n}");
            }
        }
    }

    #[test]
    fn each_phase_pixel_takes_the_coverage_of_the_display_pixel_it_samples() {
        // Full redraw, then each phase's image scattered to its samples: the same display,
        // and only the samples inside the clip are drawn.
        let (w, h) = (23, 17);
        let m = mask(15, 12, 9);
        let color = Color::from_rgba8(30, 144, 255, 200);
        let clip = PixelRect::from_xywh(2, 1, 18, 14);
        let mut full = background(w, h);
        let lattice = Lattice::of_offsets(1, 0, 0);
        fill_mask(full.data_mut(), w, lattice, clip, &m, 3, -2, color);
        for n in 2..=4 {
            let grid = Grid::new(n).unwrap();
            let mut scattered = background(w, h);
            for phase in grid.phases() {
                let lattice = Lattice::new(grid, phase);
                let (pw, ph) = (w.div_ceil(n), h.div_ceil(n));
                // Byte offsets of each sample in the phase image and in the display.
                let samples: Vec<(usize, usize)> = (0..ph)
                    .flat_map(|py| (0..pw).map(move |px| (px, py)))
                    .filter_map(|(px, py)| {
                        let (dx, dy) = lattice.display_of(px, py);
                        (dx < w && dy < h)
                            .then(|| (((py * pw + px) * 4) as usize, ((dy * w + dx) * 4) as usize))
                    })
                    .collect();
                // The phase image holds the background at its samples; drawn, it goes back.
                let mut image = vec![0u8; (pw * ph * 4) as usize];
                for &(at, on) in &samples {
                    image[at..at + 4].copy_from_slice(&scattered.data()[on..on + 4]);
                }
                fill_mask(&mut image, pw, lattice, clip, &m, 3, -2, color);
                for &(at, on) in &samples {
                    scattered.data_mut()[on..on + 4].copy_from_slice(&image[at..at + 4]);
                }
            }
            assert!(scattered == full, "n = {n}");
        }
        // Outside the clip nothing changed.
        let untouched = background(w, h);
        for yy in 0..h {
            for xx in 0..w {
                let inside = clip.x0 <= xx && xx < clip.x1 && clip.y0 <= yy && yy < clip.y1;
                let k = ((yy * w + xx) * 4) as usize;
                if !inside {
                    assert_eq!(full.data()[k..k + 4], untouched.data()[k..k + 4]);
                }
            }
        }
    }
}
