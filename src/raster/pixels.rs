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
        if run.is_empty() {
            return;
        }
        let first = self.step * run.start + self.offset;
        // A fixed step for each grid, and translucent runs in 16-bit lanes as at n = 1: word
        // by word they were most of the time of one phase of egui's demo windows fading in
        // at n = 2 (0.93 ms a phase of 1280x800 before, 0.64 after).
        match self.step {
            1 => self.words[first..first + run.len()].blend_run(0..run.len(), src),
            2 => blend_samples::<2>(self.words, first, run.len(), src),
            3 => blend_samples::<3>(self.words, first, run.len(), src),
            4 => blend_samples::<4>(self.words, first, run.len(), src),
            step => {
                for i in (first..).step_by(step).take(run.len()) {
                    self.words[i..=i].blend_run(0..1, src);
                }
            }
        }
    }
}

/// Blends `src` over `len` words `N` apart from word `first`: the `[u32]` store's cases,
/// decided once a run (word by word through `blend_any` took four times as long for an
/// opaque span).
#[inline(always)]
fn blend_samples<const N: usize>(words: &mut [u32], first: usize, len: usize, src: [u8; 4]) {
    let inv = 255 - u32::from(src[3]);
    let s = xrgb(src);
    let span = &mut words[first..first + N * (len - 1) + 1];
    if inv == 0 {
        each_sample::<N>(span, |_| s);
    } else if src[3] == 0 {
        each_sample::<N>(span, |d| add_word(d, s));
    } else if !is_premultiplied(src) {
        each_sample::<N>(span, |d| xrgb_over_saturating(src, d));
    } else if N == 2 {
        over_every_second(span, s, inv);
    } else if N > 2 {
        over_gathered::<N>(span, s, inv);
    } else {
        each_sample::<N>(span, |d| over(s, d, inv));
    }
}

/// [`over`] of `s` onto every second word of `span` from its first: [`over_bytes`]'s 16-bit
/// lanes over four words a step with the other two kept, the same bytes as a word at a time
/// (faster at n = 2 than gathering four samples a step).
#[inline(always)]
fn over_every_second(span: &mut [u32], s: u32, inv: u32) {
    let inv16 = inv as u16;
    let src = s.to_le_bytes();
    let mut chunks = span.chunks_exact_mut(4);
    for chunk in &mut chunks {
        let bytes: &mut [u8; 16] =
            bytemuck::cast_mut(<&mut [u32; 4]>::try_from(&mut *chunk).expect("chunks of four"));
        for k in 0..16 {
            let t = u16::from(bytes[k]) * inv16 + 128;
            let blended = src[k % 4] + ((t + (t >> 8)) >> 8) as u8;
            if (k / 4) % 2 == 0 {
                bytes[k] = blended;
            }
        }
    }
    for d in chunks.into_remainder().iter_mut().step_by(2) {
        *d = over(s, *d, inv);
    }
}

/// [`over`] of `s` onto every `N`th word of `span` from its first: four samples a step
/// gathered into [`over_bytes`]'s 16-bit lanes and put back, the same bytes as a word at a
/// time.
#[inline(always)]
fn over_gathered<const N: usize>(span: &mut [u32], s: u32, inv: u32) {
    let inv16 = inv as u16;
    let src = s.to_le_bytes();
    let mut chunks = span.chunks_exact_mut(4 * N);
    for chunk in &mut chunks {
        let mut bytes: [u8; 16] = bytemuck::cast([chunk[0], chunk[N], chunk[2 * N], chunk[3 * N]]);
        for k in 0..16 {
            let t = u16::from(bytes[k]) * inv16 + 128;
            bytes[k] = src[k % 4] + ((t + (t >> 8)) >> 8) as u8;
        }
        let words: [u32; 4] = bytemuck::cast(bytes);
        (chunk[0], chunk[N], chunk[2 * N], chunk[3 * N]) = (words[0], words[1], words[2], words[3]);
    }
    for d in chunks.into_remainder().iter_mut().step_by(N) {
        *d = over(s, *d, inv);
    }
}

/// Sets every `n`th word of `words` from its first to `word` (a fixed step for each grid:
/// through a `step_by` iterator, clearing the samples no opaque fill covers took twice as
/// long).
pub(crate) fn fill_every(words: &mut [u32], n: usize, word: u32) {
    if words.is_empty() {
        return;
    }
    let last = (words.len() - 1) / n * n;
    let span = &mut words[..=last];
    match n {
        1 => span.fill(word),
        2 => each_sample::<2>(span, |_| word),
        3 => each_sample::<3>(span, |_| word),
        4 => each_sample::<4>(span, |_| word),
        _ => span.iter_mut().step_by(n).for_each(|w| *w = word),
    }
}

/// Copies every `n`th word of `from` from its first into the same word of `to` (of the same
/// length), with a fixed step for each grid, and returns how many.
pub(crate) fn copy_every(from: &[u32], to: &mut [u32], n: usize) -> u64 {
    debug_assert_eq!(from.len(), to.len());
    if to.is_empty() {
        return 0;
    }
    let last = (to.len() - 1) / n * n;
    let copy = |to: &mut [u32], from: &[u32], step: usize| {
        for (t, f) in to.chunks_exact_mut(step).zip(from.chunks_exact(step)) {
            t[0] = f[0];
        }
    };
    match n {
        1 => to.copy_from_slice(from),
        2 => copy(&mut to[..last], &from[..last], 2),
        3 => copy(&mut to[..last], &from[..last], 3),
        4 => copy(&mut to[..last], &from[..last], 4),
        _ => {
            for (t, f) in to[..last].iter_mut().zip(&from[..last]).step_by(n) {
                *t = *f;
            }
        }
    }
    to[last] = from[last];
    (last / n + 1) as u64
}

/// Sets every `N`th word of `span`, from its first to its last, to `f` of what it holds.
#[inline(always)]
fn each_sample<const N: usize>(span: &mut [u32], f: impl Fn(u32) -> u32) {
    let (body, last) = span.split_at_mut(span.len() - 1);
    for c in body.chunks_exact_mut(N) {
        c[0] = f(c[0]);
    }
    last[0] = f(last[0]);
}

/// The saturating add of each byte of `s` to `d`.
#[inline(always)]
fn add_word(d: u32, s: u32) -> u32 {
    let mut w = d;
    add_bytes(bytemuck::bytes_of_mut(&mut w), s.to_le_bytes());
    w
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

    /// Translucent, opaque, additive with and without alpha, and nearly transparent.
    const COLOURS: [[u8; 4]; 6] = [
        [10, 20, 30, 40],
        [0, 0, 0, 96],
        [200, 100, 50, 254],
        [255, 255, 255, 255],
        [50, 0, 7, 0],
        [200, 100, 250, 10],
    ];

    #[test]
    fn sparse_runs_blend_as_the_words_do_one_at_a_time() {
        // Every grid's step and offset, every run from empty to past a few of the gathered
        // loops' steps: the fixed-step loops and their remainders alike.
        for src in COLOURS {
            let words: Vec<u32> = (0..160u32)
                .map(|k| k.wrapping_mul(0x9e37_79b9) >> 8)
                .collect();
            for step in 1..=5 {
                for offset in 0..step {
                    for start in 0..3 {
                        for end in start..(words.len() - offset) / step {
                            let (mut sparse, mut each) = (words.clone(), words.clone());
                            Sparse {
                                words: &mut sparse,
                                step,
                                offset,
                            }
                            .blend_run(start..end, src);
                            for i in start..end {
                                each[step * i + offset..].blend_run(0..1, src);
                            }
                            assert_eq!(sparse, each, "{src:?}, step {step}, {start}..{end}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn filling_every_nth_word_sets_those_and_only_those() {
        for n in 1..=5 {
            for len in 0..40 {
                let mut words = vec![7u32; len];
                fill_every(&mut words, n, 9);
                let want: Vec<u32> = (0..len).map(|i| if i % n == 0 { 9 } else { 7 }).collect();
                assert_eq!(words, want, "n {n}, {len} words");
            }
        }
    }

    #[test]
    fn copying_every_nth_word_copies_those_and_only_those() {
        for n in 1..=5 {
            for len in 0..40 {
                let from: Vec<u32> = (0..len as u32).collect();
                let mut to = vec![u32::MAX; len];
                let copied = copy_every(&from, &mut to, n);
                let want: Vec<u32> = (0..len)
                    .map(|i| if i % n == 0 { i as u32 } else { u32::MAX })
                    .collect();
                assert_eq!(to, want, "n {n}, {len} words");
                assert_eq!(copied as usize, len.div_ceil(n), "n {n}, {len} words");
            }
        }
    }

    #[test]
    fn word_span_blending_matches_word_blending() {
        // Every length from empty to past a few 16-byte steps, at every start: the vector
        // loop and its remainder alike.
        for src in COLOURS {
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
