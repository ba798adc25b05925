//! Geometry shared by every stage: validated display sizes and pixel rectangles.

use crate::error::Error;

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
            return Err(Error::TooLarge {
                width,
                height,
                max: Self::MAX_DIMENSION,
            });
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

    /// A rectangle from its corner and size, clamped to `u32`.
    pub fn from_xywh(x: u32, y: u32, width: u32, height: u32) -> PixelRect {
        PixelRect {
            x0: x,
            y0: y,
            x1: x.saturating_add(width),
            y1: y.saturating_add(height),
        }
    }

    /// The smallest rectangle of whole pixels that covers the area `x0..x1` by `y0..y1`
    /// (fractional coordinates, e.g. a shape's bounds), clipped to `size`; empty for
    /// non-finite or inverted input.
    pub fn covering(x0: f32, y0: f32, x1: f32, y1: f32, size: Size) -> PixelRect {
        if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
            return PixelRect::default();
        }
        let clamp = |v: f32, max: u32| v.clamp(0.0, max as f32) as u32;
        PixelRect {
            x0: clamp(x0.floor(), size.width()),
            y0: clamp(y0.floor(), size.height()),
            x1: clamp(x1.ceil(), size.width()),
            y1: clamp(y1.ceil(), size.height()),
        }
    }

    /// Number of pixels.
    pub fn area(&self) -> u64 {
        u64::from(self.width()) * u64::from(self.height())
    }

    /// The pixels in both (empty if they do not meet).
    pub fn intersect(&self, other: &PixelRect) -> PixelRect {
        PixelRect {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        }
    }

    /// True when the two share at least one pixel.
    pub fn intersects(&self, other: &PixelRect) -> bool {
        !self.intersect(other).is_empty()
    }

    /// The smallest rectangle holding both (an empty one adds nothing).
    pub fn union(&self, other: &PixelRect) -> PixelRect {
        if self.is_empty() {
            return *other;
        }
        if other.is_empty() {
            return *self;
        }
        PixelRect {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }

    /// True when `other` lies inside this rectangle.
    pub fn contains(&self, other: &PixelRect) -> bool {
        other.is_empty()
            || (other.x0 >= self.x0
                && other.y0 >= self.y0
                && other.x1 <= self.x1
                && other.y1 <= self.y1)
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
