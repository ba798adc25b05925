//! Test support: drawing into every phase of a grid and summing what the phases wrote, the
//! one way the tests compare a phase-by-phase scan with full resolution.

use super::*;

/// Adds 1 to red wherever it covers: an additive colour.
pub(super) struct Count;
impl Shade for Count {
    fn flat(&self) -> Option<[u8; 4]> {
        None
    }
    const ADDITIVE: bool = true;
    fn shade(&self, _: [f32; 3], _: i64, _: i64) -> [u8; 4] {
        [1, 0, 0, 0]
    }
}

/// Per display pixel of a `w x h` display, the red channel `draw` leaves in its phase image,
/// summed over all phases of `n`: with counting colours, how often each pixel was covered.
/// Every sample of every phase lands on its one display pixel, so a scan that covers each
/// pixel exactly once at full resolution sums to 1 everywhere it covers, in every grid.
pub(super) fn summed_over_phases(
    w: i64,
    h: i64,
    n: i64,
    mut draw: impl FnMut(&mut Strided<'_, [u8]>, PixelBox),
) -> Vec<u8> {
    let mut total = vec![0u8; (w * h) as usize];
    let clip = PixelBox {
        x0: 0,
        y0: 0,
        x1: w,
        y1: h,
    };
    for dy in 0..n {
        for dx in 0..n {
            let (pw, ph) = ((w + n - 1) / n, (h + n - 1) / n);
            let mut data = vec![0u8; (pw * ph * 4) as usize];
            let mut dst = Strided::new(data.as_mut_slice(), pw as usize, n, dx, dy);
            draw(&mut dst, clip);
            for py in 0..ph {
                for px in 0..pw {
                    let (x, y) = (n * px + dx, n * py + dy);
                    if x < w && y < h {
                        total[(y * w + x) as usize] += data[((py * pw + px) * 4) as usize];
                    }
                }
            }
        }
    }
    total
}

/// How many of `tris` cover each display pixel, over all phases of `n`.
pub(super) fn coverage(w: usize, h: usize, n: i64, tris: &[[(f32, f32); 3]]) -> Vec<u8> {
    summed_over_phases(w as i64, h as i64, n, |dst, clip| {
        for t in tris {
            let v = t.map(|(x, y)| Fixed::snap(x, y).unwrap());
            triangle(dst, v, clip, &Count);
        }
    })
}

/// How often `polygon` filled each display pixel, over all phases of `n`.
pub(super) fn polygon_coverage(polygon: &ConvexPolygon, w: i64, h: i64, n: i64) -> Vec<u8> {
    summed_over_phases(w, h, n, |dst, clip| polygon.fill(dst, clip, [1, 0, 0, 1]))
}
