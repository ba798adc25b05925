//! The display: the persistent full-resolution pixels that every tick updates in part.

use crate::geometry::Size;

/// The full-resolution image the viewer sees, kept across ticks.
///
/// Pixels are `u32` in softbuffer's format, `0x00RRGGBB`, row-major with no padding. The
/// display is opaque: the resolve step composites premultiplied phase pixels over black, so a
/// transparent phase pixel shows as black.
#[derive(Clone, PartialEq, Eq)]
pub struct DisplayImage {
    size: Size,
    pixels: Vec<u32>,
}

impl DisplayImage {
    /// A display of `size` filled with one `0x00RRGGBB` colour.
    pub fn new(size: Size, fill: u32) -> DisplayImage {
        DisplayImage {
            size,
            pixels: vec![fill & 0x00ff_ffff; size.area()],
        }
    }

    /// The display size.
    pub fn size(&self) -> Size {
        self.size
    }

    /// All pixels, `0x00RRGGBB`, row-major.
    pub fn pixels(&self) -> &[u32] {
        &self.pixels
    }

    /// All pixels as [`Compositor::present_into`](crate::Compositor::present_into) writes them
    /// into a window buffer: `0xFFRRGGBB`, the top byte opaque.
    pub fn window_words(&self) -> Vec<u32> {
        self.pixels
            .iter()
            .map(|p| p | crate::pixel::OPAQUE)
            .collect()
    }

    pub(crate) fn pixels_mut(&mut self) -> &mut [u32] {
        &mut self.pixels
    }

    /// The pixel at `(x, y)`, or `None` outside the display.
    pub fn pixel(&self, x: u32, y: u32) -> Option<u32> {
        (x < self.size.width() && y < self.size.height())
            .then(|| self.pixels[y as usize * self.size.width() as usize + x as usize])
    }

    /// The display as straight RGBA8 bytes (alpha always 255), e.g. for PNG.
    pub fn to_rgba8(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for &p in &self.pixels {
            out.extend_from_slice(&crate::pixel::xrgb_to_rgba(p));
        }
        out
    }

    pub(crate) fn reset(&mut self, size: Size, fill: u32) {
        self.size = size;
        self.pixels.clear();
        self.pixels.resize(size.area(), fill & 0x00ff_ffff);
    }
}

/// A summary (size and a checksum of the pixels), not millions of numbers: an `assert_eq!`
/// between displays stays readable. Compare with [`diff::compare`](crate::testing::diff::compare) to
/// see where they differ.
impl std::fmt::Debug for DisplayImage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "DisplayImage {{ {}x{}, checksum {:016x} }}",
            self.size.width(),
            self.size.height(),
            checksum(self.pixels.iter().flat_map(|p| p.to_le_bytes()))
        )
    }
}

/// FNV-1a over bytes: a cheap fingerprint for debug output.
pub(crate) fn checksum(bytes: impl Iterator<Item = u8>) -> u64 {
    bytes.fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}
