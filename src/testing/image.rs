//! Straight-alpha RGBA8 images: what renders are saved as, loaded from and compared.

use crate::display::DisplayImage;
use crate::error::Error;
use crate::geometry::Size;

/// An owned RGBA8 image with straight (not premultiplied) alpha, row-major, no padding.
#[derive(Clone, PartialEq, Eq)]
pub struct RgbaImage {
    size: Size,
    data: Vec<u8>,
}

impl RgbaImage {
    /// Wraps RGBA8 bytes.
    ///
    /// # Errors
    /// A bad size ([`Error::ZeroSize`], [`Error::TooLarge`]) or [`Error::BufferSize`] if
    /// `data` is not exactly `4 * width * height` bytes.
    pub fn from_rgba8(width: u32, height: u32, data: Vec<u8>) -> Result<RgbaImage, Error> {
        let size = Size::new(width, height)?;
        if data.len() != size.area() * 4 {
            return Err(Error::BufferSize {
                expected: size.area() * 4,
                actual: data.len(),
            });
        }
        Ok(RgbaImage { size, data })
    }

    /// A copy of a display (alpha 255).
    pub fn from_display(display: &DisplayImage) -> RgbaImage {
        RgbaImage {
            size: display.size(),
            data: display.to_rgba8(),
        }
    }

    /// The image size.
    pub fn size(&self) -> Size {
        self.size
    }

    /// The RGBA8 bytes.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// The RGBA8 bytes, writable.
    pub fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// The pixel at `(x, y)`, or `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.size.width() || y >= self.size.height() {
            return None;
        }
        let i = (y as usize * self.size.width() as usize + x as usize) * 4;
        Some([
            self.data[i],
            self.data[i + 1],
            self.data[i + 2],
            self.data[i + 3],
        ])
    }

    /// Images side by side, top-aligned, on a transparent background (e.g. expected | diff |
    /// actual).
    ///
    /// # Errors
    /// [`Error::TooLarge`] if the strip would exceed [`Size::MAX_DIMENSION`];
    /// [`Error::ZeroSize`] for an empty list.
    pub fn side_by_side(images: &[&RgbaImage]) -> Result<RgbaImage, Error> {
        let width: u32 = images.iter().map(|i| i.size.width()).sum();
        let height = images.iter().map(|i| i.size.height()).max().unwrap_or(0);
        let size = Size::new(width, height)?;
        let mut data = vec![0; size.area() * 4];
        let mut x0 = 0usize;
        for img in images {
            let w = img.size.width() as usize;
            for (y, row) in img.data.chunks_exact(w * 4).enumerate() {
                let at = (y * width as usize + x0) * 4;
                data[at..at + w * 4].copy_from_slice(row);
            }
            x0 += w;
        }
        Ok(RgbaImage { size, data })
    }

    /// Encodes the image as a PNG file's bytes.
    ///
    /// # Errors
    /// [`Error::Png`] if the encoder fails.
    #[cfg(feature = "png")]
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        let mut out = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut out, self.size.width(), self.size.height());
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder
                .write_header()
                .map_err(|e| Error::Png(Box::new(e)))?;
            writer
                .write_image_data(&self.data)
                .map_err(|e| Error::Png(Box::new(e)))?;
        }
        Ok(out)
    }

    /// Writes the image as a PNG file.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be written, [`Error::Png`] if encoding fails.
    #[cfg(feature = "png")]
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), Error> {
        std::fs::write(path, self.to_png()?)?;
        Ok(())
    }

    /// Decodes PNG bytes. Any colour type and bit depth is converted to RGBA8.
    ///
    /// # Errors
    /// [`Error::Png`] for a broken or unsupported file, a bad size for an image of zero or
    /// excessive dimensions.
    #[cfg(feature = "png")]
    pub fn from_png(bytes: &[u8]) -> Result<RgbaImage, Error> {
        let png_err = |e: png::DecodingError| Error::Png(Box::new(e));
        let mut decoder = png::Decoder::new(bytes);
        decoder.set_transformations(png::Transformations::normalize_to_color8());
        let mut reader = decoder.read_info().map_err(png_err)?;
        let (w, h) = (reader.info().width, reader.info().height);
        Size::new(w, h)?;
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).map_err(png_err)?;
        buf.truncate(info.buffer_size());
        let data = match info.color_type {
            png::ColorType::Rgba => buf,
            png::ColorType::Rgb => buf
                .chunks_exact(3)
                .flat_map(|p| [p[0], p[1], p[2], 255])
                .collect(),
            png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
            png::ColorType::GrayscaleAlpha => buf
                .chunks_exact(2)
                .flat_map(|p| [p[0], p[0], p[0], p[1]])
                .collect(),
            png::ColorType::Indexed => {
                return Err(Error::Png("indexed colour was not expanded".into()));
            }
        };
        RgbaImage::from_rgba8(w, h, data)
    }

    /// Reads a PNG file.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; otherwise as [`RgbaImage::from_png`].
    #[cfg(feature = "png")]
    pub fn load_png(path: impl AsRef<std::path::Path>) -> Result<RgbaImage, Error> {
        RgbaImage::from_png(&std::fs::read(path)?)
    }
}

/// A summary (size and checksum), like [`DisplayImage`]'s.
impl std::fmt::Debug for RgbaImage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "RgbaImage {{ {}x{}, checksum {:016x} }}",
            self.size.width(),
            self.size.height(),
            crate::display::checksum(self.data.iter().copied())
        )
    }
}

#[cfg(all(test, feature = "png"))]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_is_exact() {
        let data: Vec<u8> = (0..3 * 2 * 4).map(|i| (i * 37) as u8).collect();
        let img = RgbaImage::from_rgba8(3, 2, data).unwrap();
        assert_eq!(RgbaImage::from_png(&img.to_png().unwrap()).unwrap(), img);
    }

    #[test]
    fn broken_png_and_wrong_buffer_are_errors() {
        assert!(matches!(
            RgbaImage::from_png(b"not a png"),
            Err(Error::Png(_))
        ));
        let mut bytes = RgbaImage::from_rgba8(4, 4, vec![9; 64])
            .unwrap()
            .to_png()
            .unwrap();
        bytes.truncate(bytes.len() / 2);
        assert!(RgbaImage::from_png(&bytes).is_err());
        assert!(matches!(
            RgbaImage::from_rgba8(2, 2, vec![0; 15]),
            Err(Error::BufferSize {
                expected: 16,
                actual: 15
            })
        ));
    }
}
