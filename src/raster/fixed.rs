//! Fixed point: display positions snapped to 1/256 pixel, and the exact integer and float
//! helpers the scan converter is built on.

/// Sub-pixel precision: 8 bits, 1/256 of a display pixel.
pub(super) const SUBPIXEL_BITS: u32 = 8;
pub(super) const ONE: i64 = 1 << SUBPIXEL_BITS;
pub(super) const HALF: i64 = ONE / 2;
/// Vertices beyond this many display pixels from the origin are refused: the edge function
/// products then stay below 2^61 and cannot overflow.
pub(crate) const MAX_COORDINATE: f32 = (1 << 21) as f32;

/// A display-space vertex snapped to fixed point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Fixed {
    pub x: i64,
    pub y: i64,
}

impl Fixed {
    /// The same position moved by whole pixels `(dx, dy)`.
    pub(crate) fn translated(self, dx: i64, dy: i64) -> Fixed {
        Fixed {
            x: self.x + dx * ONE,
            y: self.y + dy * ONE,
        }
    }

    /// Snaps a display-space position, or `None` if it is not finite or too far out.
    pub(crate) fn snap(x: f32, y: f32) -> Option<Fixed> {
        let ok = |v: f32| v.is_finite() && v.abs() <= MAX_COORDINATE;
        (ok(x) && ok(y)).then(|| Fixed {
            x: round(x * ONE as f32),
            y: round(y * ONE as f32),
        })
    }
}

/// A rectangle of display pixels, end exclusive, already intersected with the display.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct PixelBox {
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

impl PixelBox {
    /// The same box moved by whole pixels `(dx, dy)`.
    pub(crate) fn translated(self, dx: i64, dy: i64) -> PixelBox {
        PixelBox {
            x0: self.x0 + dx,
            y0: self.y0 + dy,
            x1: self.x1 + dx,
            y1: self.y1 + dy,
        }
    }

    /// The pixels in both (empty if they do not meet), as
    /// [`PixelRect::intersect`](crate::PixelRect::intersect) is for display rectangles.
    pub(crate) fn intersect(self, other: PixelBox) -> PixelBox {
        PixelBox {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        }
    }

    /// Its number of pixels (0 when empty).
    pub(crate) fn area(self) -> i64 {
        (self.x1 - self.x0).max(0) * (self.y1 - self.y0).max(0)
    }
}

/// `x` in `0.0..=255.0` rounded to the nearest level (ties to even), by the float adder: with
/// 2^23 added, the units are the low mantissa bits. Unlike `x as u8` this needs no
/// saturating conversion, so four channels compile to a few vector instructions. NaN gives 0.
#[inline(always)]
pub(crate) fn level_of(x: f32) -> u8 {
    debug_assert!(
        x.is_nan() || (0.0..=255.0).contains(&x),
        "{x} is not a level"
    );
    (x + 8_388_608.0).to_bits() as u8
}

/// `floor(x)` for finite `x` within `i64`, without a library call (the baseline x86-64
/// target has no rounding instruction).
#[inline(always)]
pub(crate) fn floor(x: f32) -> i64 {
    let i = x as i64;
    i - i64::from((i as f32) > x)
}

/// `x` rounded half up, for finite `x`.
#[inline(always)]
pub(crate) fn round(x: f32) -> i64 {
    floor(x + 0.5)
}

/// The least `k >= 0` with `v + k * step >= 0`, for `step > 0`: `ceil(-v / step)`, estimated
/// in `f64` (a multiply, not a 64-bit division) and then corrected exactly in integers.
/// For `step < 0` callers pass `(-v - 1, -step)`, which turns `v + k * step >= 0` into
/// `k < first_inside(-v - 1, -step)`.
#[inline(always)]
pub(super) fn first_inside(v: i64, step: i64, inv_step: f64) -> i64 {
    if v >= 0 {
        return 0;
    }
    let estimate = -(v as f64) * inv_step;
    let mut k = estimate as i64;
    while v + k * step < 0 {
        k += 1;
    }
    while k > 0 && v + (k - 1) * step >= 0 {
        k -= 1;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapping_refuses_non_finite_and_far_vertices() {
        assert!(Fixed::snap(f32::NAN, 0.0).is_none());
        assert!(Fixed::snap(0.0, f32::INFINITY).is_none());
        assert!(Fixed::snap(3e6, 0.0).is_none());
        assert_eq!(Fixed::snap(1.5, -2.0), Some(Fixed { x: 384, y: -512 }));
    }

    #[test]
    fn first_inside_is_the_exact_ceiling() {
        for v in [-1i64, -255, -256, -257, -1 << 40, -(1 << 61) + 7, 0, 5] {
            for step in [1i64, 3, 256, 1024, 1 << 20] {
                let k = first_inside(v, step, 1.0 / step as f64);
                assert!(v + k * step >= 0, "v {v} step {step}");
                assert!(k == 0 || v + (k - 1) * step < 0, "v {v} step {step}");
            }
        }
    }

    #[test]
    fn floor_and_round_match_the_library() {
        for x in [
            -2.5f32,
            -1.0,
            -0.5,
            -0.25,
            0.0,
            0.25,
            0.5,
            1.5,
            2.49,
            1e6 + 0.5,
            -7.75,
        ] {
            assert_eq!(floor(x), x.floor() as i64, "{x}");
            assert_eq!(round(x), (x + 0.5).floor() as i64, "{x}");
        }
    }
}
