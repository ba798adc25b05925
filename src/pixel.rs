//! The pixel formats and the conversions between them, in one place: premultiplied RGBA8 (the
//! phase image, read as a little-endian word) and `0x00RRGGBB` words (the display, softbuffer's
//! format, opaque).

/// A colour with straight (not premultiplied) alpha, 8 bits a channel: what a toolkit user
/// holds (tiny-skia's `ColorU8`, CSS), for [`Settings::with_background_color`].
///
/// [`Settings::with_background_color`]: crate::Settings::with_background_color
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Rgba {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
    /// Alpha: 255 is opaque.
    pub a: u8,
}

impl Rgba {
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
        Rgba { r, g, b, a: 255 }
    }

    /// A colour with alpha (straight, not premultiplied).
    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Rgba {
        Rgba { r, g, b, a }
    }

    /// The colour premultiplied by its alpha, rounded, as RGBA8 bytes.
    pub fn premultiplied(self) -> [u8; 4] {
        let m = |c: u8| ((u32::from(c) * u32::from(self.a) + 127) / 255) as u8;
        [m(self.r), m(self.g), m(self.b), self.a]
    }
}

/// Premultiplied RGBA8 bytes as the little-endian word the resolve step reads.
#[inline(always)]
pub(crate) fn load_rgba(px: &[u8]) -> u32 {
    u32::from_le_bytes([px[0], px[1], px[2], px[3]])
}

/// A premultiplied RGBA8 pixel, read as a little-endian word, as `0x00RRGGBB`: its colour
/// channels composited over black (alpha is dropped, as the display is opaque).
#[inline(always)]
pub(crate) fn rgba_word_to_xrgb(word: u32) -> u32 {
    ((word & 0xff) << 16) | (word & 0xff00) | ((word >> 16) & 0xff)
}

/// The colour channels of a premultiplied RGBA8 colour as a `0x00RRGGBB` word.
#[inline(always)]
pub(crate) fn rgba_to_xrgb(c: [u8; 4]) -> u32 {
    u32::from_le_bytes([c[2], c[1], c[0], 0])
}

/// A `0x00RRGGBB` word as straight RGBA8 bytes (alpha 255), e.g. for PNG.
#[inline(always)]
pub(crate) fn xrgb_to_rgba(p: u32) -> [u8; 4] {
    [(p >> 16) as u8, (p >> 8) as u8, p as u8, 255]
}

/// Moves `old` toward `new` by `weight` 256ths (0 to 256), per channel of `0x00RRGGBB`
/// words, rounding to nearest: `old * (256 - w) + new * w`, red and blue in one word and green
/// in another. 256 gives `new` exactly, and equal colours stay exactly as they are.
#[inline(always)]
pub(crate) fn lerp_xrgb(old: u32, new: u32, weight: u32) -> u32 {
    let keep = 256 - weight;
    let rb = ((old & 0xff_00ff) * keep + (new & 0xff_00ff) * weight + 0x80_0080) >> 8;
    let g = ((old & 0xff00) * keep + (new & 0xff00) * weight + 0x8000) >> 8;
    (rb & 0xff_00ff) | (g & 0xff00)
}

/// The byte above red in every word written into a window buffer: opaque.
///
/// softbuffer's format is `XRGB8888`, whose top byte means nothing by definition, and its docs
/// ask for zero. But some compositors copy the byte as it is: Weston's pixman renderer puts it
/// into its framebuffer, and `weston-screenshooter` then saves it as alpha, so a zero there
/// made every window screenshot fully transparent (it looked white). softbuffer's newer alpha
/// modes read the byte as alpha. 0xFF is right under every reading of it.
pub(crate) const OPAQUE: u32 = 0xff00_0000;

/// Fills `bytes`, whole RGBA8 pixels, with `rgba` (written as one word a pixel, so that the
/// loop compiles to a plain memset-like one).
pub(crate) fn fill_rgba(bytes: &mut [u8], rgba: [u8; 4]) {
    let word = u32::from_ne_bytes(rgba);
    for px in bytes.chunks_exact_mut(4) {
        px.copy_from_slice(&word.to_ne_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_colours_premultiply() {
        assert_eq!(Rgba::rgb(10, 20, 30).premultiplied(), [10, 20, 30, 255]);
        assert_eq!(
            Rgba::new(255, 128, 0, 128).premultiplied(),
            [128, 64, 0, 128]
        );
        assert_eq!(Rgba::new(200, 200, 200, 0).premultiplied(), [0, 0, 0, 0]);
    }

    #[test]
    fn the_formats_agree() {
        let rgba = [0x11, 0x22, 0x33, 0xff];
        assert_eq!(rgba_word_to_xrgb(load_rgba(&rgba)), 0x0011_2233);
        assert_eq!(rgba_to_xrgb(rgba), 0x0011_2233);
        assert_eq!(xrgb_to_rgba(0x0011_2233), rgba);
    }

    #[test]
    fn lerp_is_exact_at_the_ends_and_keeps_equal_colours() {
        for (a, b) in [
            (0x0012_3456, 0x00ff_00aa),
            (0, 0x00ff_ffff),
            (0x0080_8080, 0x0080_8080),
        ] {
            assert_eq!(lerp_xrgb(a, b, 256), b);
            assert_eq!(lerp_xrgb(a, b, 0), a);
            assert_eq!(lerp_xrgb(a, a, 128), a);
        }
        assert_eq!(lerp_xrgb(0, 0x00ff_ffff, 128), 0x0080_8080);
    }
}
