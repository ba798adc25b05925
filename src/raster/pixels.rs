//! Pixel stores and blending: premultiplied RGBA8 bytes or `0x00RRGGBB` words, source-over
//! in gamma space, saturating for egui's additive colours.

/// A row-major store of pixels that premultiplied RGBA8 colours are blended over, source-over
/// in gamma space, as egui's backends blend.
///
/// Two stores: the phase image's premultiplied RGBA8 bytes (`[u8]`, four a pixel), and a
/// display's `0x00RRGGBB` words (`[u32]`, an opaque surface: alpha is not kept). The colour
/// channels come out the same in both, so a frame rasterized straight into a display equals
/// the same frame rasterized into a phase image and resolved.
pub(crate) trait Pixels {
    /// Blends `src`, plain premultiplied (no channel above alpha), over pixel `i`.
    fn blend(&mut self, i: usize, src: [u8; 4]);
    /// Blends any `src` over pixel `i`: channels above alpha (egui's additive colours) add
    /// and saturate.
    fn blend_any(&mut self, i: usize, src: [u8; 4]);
    /// Blends any `src` over pixels `run`.
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]);
}

impl Pixels for [u8] {
    #[inline(always)]
    fn blend(&mut self, i: usize, src: [u8; 4]) {
        blend(&mut self[4 * i..4 * i + 4], src);
    }

    #[inline(always)]
    fn blend_any(&mut self, i: usize, src: [u8; 4]) {
        blend_any(&mut self[4 * i..4 * i + 4], src);
    }

    #[inline(always)]
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]) {
        blend_span(&mut self[4 * run.start..4 * run.end], src);
    }
}

impl Pixels for [u32] {
    #[inline(always)]
    fn blend(&mut self, i: usize, src: [u8; 4]) {
        debug_assert!(is_premultiplied(src), "{src:?} is additive");
        let inv = 255 - u32::from(src[3]);
        let s = xrgb(src);
        let d = &mut self[i];
        *d = if inv == 0 { s } else { over(s, *d, inv) };
    }

    #[inline(always)]
    fn blend_any(&mut self, i: usize, src: [u8; 4]) {
        if is_premultiplied(src) {
            self.blend(i, src);
        } else {
            self[i] = xrgb_over_saturating(src, self[i]);
        }
    }

    #[inline(always)]
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]) {
        let inv = 255 - u32::from(src[3]);
        let s = xrgb(src);
        let words = &mut self[run];
        if inv == 0 {
            words.fill(s);
        } else if src[3] == 0 {
            // Purely additive (egui's striped rows): a saturating add of each channel.
            add_bytes(bytemuck::cast_slice_mut(words), s.to_le_bytes());
        } else if !is_premultiplied(src) {
            for d in words {
                *d = xrgb_over_saturating(src, *d);
            }
        } else {
            over_bytes(bytemuck::cast_slice_mut(words), s.to_le_bytes(), inv);
        }
    }
}

/// A display's `0x00RRGGBB` words seen as one phase of an `n x n` grid, so that a phase is
/// rasterized straight into the display at its sample positions: pixel `i` is word
/// `n i + offset`. With the display's width `W` as the phase's row stride, phase pixel
/// `(x, y)` of a band of whole block rows from phase row `y0` is `i = (y - y0) W + x`, and its
/// word `(n (y - y0) + dy) W + n x + dx` with `offset = dy W + dx`: the display pixel it
/// samples, counted from the band's first display row. The words blended are the same as
/// the `[u32]` store blends.
pub(crate) struct Sparse<'a> {
    pub(crate) words: &'a mut [u32],
    pub(crate) step: usize,
    pub(crate) offset: usize,
}

impl Pixels for Sparse<'_> {
    #[inline(always)]
    fn blend(&mut self, i: usize, src: [u8; 4]) {
        self.words.blend(self.step * i + self.offset, src);
    }

    #[inline(always)]
    fn blend_any(&mut self, i: usize, src: [u8; 4]) {
        self.words.blend_any(self.step * i + self.offset, src);
    }

    #[inline(always)]
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]) {
        // The `[u32]` store's cases, decided once a run: word by word through `blend_any`
        // took four times as long for an opaque span.
        let first = self.step * run.start + self.offset;
        let words = self.words[first..]
            .iter_mut()
            .step_by(self.step)
            .take(run.len());
        let inv = 255 - u32::from(src[3]);
        let s = xrgb(src);
        if inv == 0 {
            words.for_each(|d| *d = s);
        } else if src[3] == 0 {
            for d in words {
                add_bytes(bytemuck::bytes_of_mut(d), s.to_le_bytes());
            }
        } else if !is_premultiplied(src) {
            for d in words {
                *d = xrgb_over_saturating(src, *d);
            }
        } else {
            for d in words {
                *d = over(s, *d, inv);
            }
        }
    }
}

/// [`over_saturating`] onto a `0x00RRGGBB` word.
pub(super) fn xrgb_over_saturating(src: [u8; 4], d: u32) -> u32 {
    let [b, g, r, _] = d.to_le_bytes();
    xrgb(over_saturating(src, [r, g, b, 255]))
}

use crate::pixel::rgba_to_xrgb as xrgb;

/// Blends one colour over a run of phase pixels.
#[inline(always)]
pub(super) fn blend_span(row: &mut [u8], src: [u8; 4]) {
    if src[3] == 255 {
        for px in row.chunks_exact_mut(4) {
            px.copy_from_slice(&src);
        }
    } else if src[3] == 0 {
        // Purely additive (egui's striped rows).
        add_bytes(row, src);
    } else if !is_premultiplied(src) {
        for px in row.chunks_exact_mut(4) {
            let d = [px[0], px[1], px[2], px[3]];
            px.copy_from_slice(&over_saturating(src, d));
        }
    } else {
        over_bytes(row, src, 255 - u32::from(src[3]));
    }
}

/// [`over`] of the pixel `src` (four bytes, in the layout of `pixels`) over every pixel of
/// `pixels`, four pixels a step in 16-bit lanes, a loop that compiles to SSE2's 16-bit
/// multiplies; the same bytes as [`over`] a pixel at a time. `src` must be plain
/// premultiplied, `inv` its `255 - alpha`.
#[inline(always)]
fn over_bytes(pixels: &mut [u8], src: [u8; 4], inv: u32) {
    let inv16 = inv as u16;
    let pattern: [u8; 16] = std::array::from_fn(|k| src[k % 4]);
    let mut chunks = pixels.chunks_exact_mut(16);
    for chunk in &mut chunks {
        for k in 0..16 {
            let t = u16::from(chunk[k]) * inv16 + 128;
            chunk[k] = pattern[k] + ((t + (t >> 8)) >> 8) as u8;
        }
    }
    let s = u32::from_le_bytes(src);
    for px in chunks.into_remainder().chunks_exact_mut(4) {
        let d = u32::from_le_bytes([px[0], px[1], px[2], px[3]]);
        px.copy_from_slice(&over(s, d, inv).to_le_bytes());
    }
}

/// Each byte of `src` (one pixel) added to the same byte of every pixel of `pixels`,
/// saturating at 255: egui's additive colours with no alpha.
#[inline(always)]
fn add_bytes(pixels: &mut [u8], src: [u8; 4]) {
    for px in pixels.chunks_exact_mut(4) {
        for (d, s) in px.iter_mut().zip(src) {
            *d = d.saturating_add(s);
        }
    }
}

/// Whether no colour channel is above alpha: plain premultiplied, with no additive part, so
/// that [`over`] cannot carry out of a channel.
#[inline(always)]
pub(crate) fn is_premultiplied(c: [u8; 4]) -> bool {
    c[0] <= c[3] && c[1] <= c[3] && c[2] <= c[3]
}

/// Source-over for a colour with an additive part (a channel above alpha, as egui's
/// `Color32::additive` and `from_additive_luminance` make: alpha 0 adds the colour): each
/// channel saturates at 255, as a GPU's framebuffer does. The rare path.
#[inline(never)]
pub(super) fn over_saturating(s: [u8; 4], d: [u8; 4]) -> [u8; 4] {
    let inv = 255 - u32::from(s[3]);
    std::array::from_fn(|k| (u32::from(s[k]) + mul_div_255(u32::from(d[k]), inv)).min(255) as u8)
}

/// Makes a colour plain premultiplied (no channel above alpha): rounding in interpolation can
/// put a channel a level above alpha, where egui's colours are not additive.
#[inline(always)]
pub(crate) fn premultiplied(c: [u8; 4]) -> [u8; 4] {
    [c[0].min(c[3]), c[1].min(c[3]), c[2].min(c[3]), c[3]]
}

/// `s + d * inv / 255` on all four channels at once, two 16-bit lanes at a time; the same
/// rounding as [`mul_div_255`] per channel. `s` must be plain premultiplied
/// ([`is_premultiplied`]).
#[inline(always)]
pub(super) fn over(s: u32, d: u32, inv: u32) -> u32 {
    let lanes = |x: u32| {
        let t = x * inv + 0x0080_0080;
        ((t + ((t >> 8) & 0x00ff_00ff)) >> 8) & 0x00ff_00ff
    };
    let rb = lanes(d & 0x00ff_00ff);
    let ag = lanes((d >> 8) & 0x00ff_00ff);
    s + (rb | (ag << 8))
}

/// Source-over for any RGBA8 colour: [`blend`], or for channels above alpha (egui's
/// additive colours) [`over_saturating`].
#[inline(always)]
pub(crate) fn blend_any(dst: &mut [u8], src: [u8; 4]) {
    if is_premultiplied(src) {
        blend(dst, src);
    } else {
        let d = [dst[0], dst[1], dst[2], dst[3]];
        dst.copy_from_slice(&over_saturating(src, d));
    }
}

/// Source-over for plain premultiplied RGBA8, in gamma space, as egui's backends blend.
#[inline(always)]
pub(crate) fn blend(dst: &mut [u8], src: [u8; 4]) {
    debug_assert!(is_premultiplied(src), "{src:?} is additive");
    let inv = 255 - u32::from(src[3]);
    if inv == 0 {
        dst.copy_from_slice(&src);
        return;
    }
    let d = u32::from_le_bytes([dst[0], dst[1], dst[2], dst[3]]);
    dst.copy_from_slice(&over(u32::from_le_bytes(src), d, inv).to_le_bytes());
}

/// `a * b / 255`, rounded, for `a, b <= 255`.
#[inline(always)]
pub(crate) fn mul_div_255(a: u32, b: u32) -> u32 {
    let x = a * b + 128;
    (x + (x >> 8)) >> 8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_over_matches_the_per_channel_formula() {
        for sa in [0u32, 1, 77, 128, 254] {
            for d in [0u32, 1, 100, 200, 255] {
                for sc in [0, sa / 2, sa] {
                    let s = u32::from_le_bytes([sc as u8, 0, sc as u8, sa as u8]);
                    let dst = u32::from_le_bytes([d as u8, 255, (255 - d) as u8, d as u8]);
                    let got = over(s, dst, 255 - sa).to_le_bytes();
                    let want: Vec<u8> = dst
                        .to_le_bytes()
                        .iter()
                        .zip(s.to_le_bytes())
                        .map(|(&dc, sc)| sc + mul_div_255(u32::from(dc), 255 - sa) as u8)
                        .collect();
                    assert_eq!(got.to_vec(), want, "sa {sa} d {d} sc {sc}");
                }
            }
        }
    }

    #[test]
    fn span_blending_matches_pixel_blending() {
        for src in [
            [10u8, 20, 30, 40],
            [0, 0, 0, 96],
            [200, 100, 50, 254],
            [1, 1, 1, 1],
            // Additive: channels above alpha.
            [50, 0, 0, 0],
            [200, 100, 250, 10],
        ] {
            let mut span: Vec<u8> = (0..4 * 23).map(|k| (k * 37 % 256) as u8).collect();
            let mut each = span.clone();
            blend_span(&mut span, src);
            for px in each.chunks_exact_mut(4) {
                blend_any(px, src);
            }
            assert_eq!(span, each, "{src:?}");
        }
    }

    #[test]
    fn word_span_blending_matches_word_blending() {
        // Every length from empty to past a few 16-byte steps, at every start: the vector
        // loop and its remainder alike.
        for src in [
            [10u8, 20, 30, 40],
            [0, 0, 0, 96],
            [200, 100, 50, 254],
            [255, 255, 255, 255],
            [50, 0, 7, 0],
            [200, 100, 250, 10],
        ] {
            let words: Vec<u32> = (0..23u32)
                .map(|k| k.wrapping_mul(0x9e37_79b9) >> 8)
                .collect();
            for start in 0..4 {
                for end in start..words.len() {
                    let (mut span, mut each) = (words.clone(), words.clone());
                    span.blend_run(start..end, src);
                    for i in start..end {
                        each.blend_any(i, src);
                    }
                    assert_eq!(span, each, "{src:?} over {start}..{end}");
                }
            }
        }
    }

    #[test]
    fn blend_is_source_over_premultiplied() {
        let mut d = [200, 100, 0, 255];
        blend(&mut d, [0, 0, 128, 128]);
        assert_eq!(d, [100, 50, 128, 255]);
        blend(&mut d, [1, 2, 3, 255]);
        assert_eq!(d, [1, 2, 3, 255]);
        // Additive colours add and saturate.
        let mut d = [200, 100, 0, 255];
        blend_any(&mut d, [100, 50, 20, 0]);
        assert_eq!(d, [255, 150, 20, 255]);
        let mut words = [0x00c8_6400u32];
        words.blend_any(0, [100, 50, 20, 0]);
        assert_eq!(words[0], 0x00ff_9614);
        assert_eq!(mul_div_255(255, 255), 255);
        assert_eq!(mul_div_255(128, 255), 128);
        assert_eq!(mul_div_255(0, 200), 0);
    }
}
