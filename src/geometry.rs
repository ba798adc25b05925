//! Geometry shared by every stage: validated display sizes and pixel rectangles.

use crate::Error;

/// The size of a display in pixels, validated once: both sides are in
/// `1..=`[`Size::MAX_DIMENSION`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Size {
    width: u32,
    height: u32,
}

impl Size {
    /// The largest width or height accepted: 16384 pixels, a 1 GiB display at 4 bytes a pixel.
    pub const MAX_DIMENSION: u32 = 16384;

    /// Checks and creates a size.
    ///
    /// # Errors
    /// [`Error::ZeroSize`] if a side is zero, [`Error::TooLarge`] if a side is above
    /// [`Size::MAX_DIMENSION`].
    pub fn new(width: u32, height: u32) -> Result<Size, Error> {
        if width == 0 || height == 0 {
            return Err(Error::ZeroSize { width, height });
        }
        if width > Self::MAX_DIMENSION || height > Self::MAX_DIMENSION {
            return Err(Error::TooLarge { width, height });
        }
        Ok(Size { width, height })
    }

    /// The width in pixels, at least 1.
    pub fn width(self) -> u32 {
        self.width
    }

    /// The height in pixels, at least 1.
    pub fn height(self) -> u32 {
        self.height
    }

    /// `width * height`.
    pub fn area(self) -> usize {
        self.width as usize * self.height as usize
    }

    /// The size divided by `n`, rounded up: the phase image of an `n x n` grid.
    pub(crate) fn div_ceil(self, n: u32) -> Size {
        Size {
            width: self.width.div_ceil(n),
            height: self.height.div_ceil(n),
        }
    }
}

/// A rectangle of whole pixels, `x0..x1` by `y0..y1` (end exclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelRect {
    /// The rectangle covering a whole display.
    pub fn of_size(size: Size) -> PixelRect {
        PixelRect {
            x0: 0,
            y0: 0,
            x1: size.width(),
            y1: size.height(),
        }
    }

    /// True when the rectangle holds no pixel.
    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// Width in pixels (0 when empty).
    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    /// Height in pixels (0 when empty).
    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_and_huge_sizes_are_refused_with_what_was_asked() {
        assert!(matches!(
            Size::new(0, 5),
            Err(Error::ZeroSize {
                width: 0,
                height: 5
            })
        ));
        assert!(matches!(Size::new(5, 0), Err(Error::ZeroSize { .. })));
        assert!(matches!(
            Size::new(Size::MAX_DIMENSION + 1, 1),
            Err(Error::TooLarge { .. })
        ));
        assert!(matches!(
            Size::new(1, u32::MAX),
            Err(Error::TooLarge { .. })
        ));
        let s = Size::new(Size::MAX_DIMENSION, 1).unwrap();
        assert_eq!(s.area(), Size::MAX_DIMENSION as usize);
    }

    #[test]
    fn div_ceil_rounds_up() {
        let s = Size::new(1921, 1081).unwrap();
        assert_eq!(s.div_ceil(2), Size::new(961, 541).unwrap());
        assert_eq!(s.div_ceil(4), Size::new(481, 271).unwrap());
        assert_eq!(
            Size::new(1, 1).unwrap().div_ceil(4),
            Size::new(1, 1).unwrap()
        );
    }
}
