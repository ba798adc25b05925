//! Image comparison for screenshot tests and accuracy figures: PSNR, maximum channel
//! difference, differing-pixel counts and diff images.

use crate::error::Error;
use crate::testing::RgbaImage;

/// How two images of the same size differ, over the R, G and B channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    /// Pixels whose colour differs at all.
    pub differing_pixels: usize,
    /// The largest difference of any one channel, `0..=255`.
    pub max_channel_diff: u8,
    /// Peak signal-to-noise ratio in dB, `10 log10(255^2 / MSE)`; infinite when identical.
    pub psnr: f64,
    /// Pixels compared.
    pub pixels: usize,
}

impl Comparison {
    /// True when the images are identical in colour.
    pub fn is_identical(&self) -> bool {
        self.differing_pixels == 0
    }
}

impl std::fmt::Display for Comparison {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} pixels differ, max channel diff {}, PSNR {:.2} dB",
            self.differing_pixels, self.pixels, self.max_channel_diff, self.psnr
        )
    }
}

fn same_size(a: &RgbaImage, b: &RgbaImage) -> Result<(), Error> {
    if a.size() != b.size() {
        let s = |i: &RgbaImage| (i.size().width(), i.size().height());
        return Err(Error::SizeMismatch {
            left: s(a),
            right: s(b),
        });
    }
    Ok(())
}

/// Compares two images channel by channel (alpha is ignored: displays are opaque).
///
/// # Errors
/// [`Error::SizeMismatch`] if the sizes differ.
pub fn compare(a: &RgbaImage, b: &RgbaImage) -> Result<Comparison, Error> {
    same_size(a, b)?;
    let mut differing_pixels = 0;
    let mut max_channel_diff = 0u8;
    let mut squared: u64 = 0;
    for (p, q) in a.data().chunks_exact(4).zip(b.data().chunks_exact(4)) {
        let mut differs = false;
        for c in 0..3 {
            let d = p[c].abs_diff(q[c]);
            differs |= d != 0;
            max_channel_diff = max_channel_diff.max(d);
            squared += u64::from(d) * u64::from(d);
        }
        differing_pixels += usize::from(differs);
    }
    let pixels = a.size().area();
    let mse = squared as f64 / (pixels * 3) as f64;
    let psnr = if squared == 0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    };
    Ok(Comparison {
        differing_pixels,
        max_channel_diff,
        psnr,
        pixels,
    })
}

/// A picture of where two images differ: identical pixels as a faint grey copy of `a`,
/// differing ones in red, brighter for larger differences (any difference is at least
/// half-bright so that a single level still shows).
///
/// # Errors
/// [`Error::SizeMismatch`] if the sizes differ.
pub fn diff_image(a: &RgbaImage, b: &RgbaImage) -> Result<RgbaImage, Error> {
    same_size(a, b)?;
    let mut out = a.clone();
    for (o, q) in out
        .data_mut()
        .chunks_exact_mut(4)
        .zip(b.data().chunks_exact(4))
    {
        let d = (0..3).map(|c| o[c].abs_diff(q[c])).max().unwrap_or(0);
        let px = if d == 0 {
            let grey = ((u16::from(o[0]) + u16::from(o[1]) + u16::from(o[2])) / 12) as u8 + 32;
            [grey, grey, grey, 255]
        } else {
            [128u8.saturating_add(d.saturating_mul(4) / 2), 0, 0, 255]
        };
        o.copy_from_slice(&px);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(px: &[[u8; 4]]) -> RgbaImage {
        RgbaImage::from_rgba8(px.len() as u32, 1, px.concat()).unwrap()
    }

    #[test]
    fn identical_images_have_infinite_psnr() {
        let a = img(&[[1, 2, 3, 255], [4, 5, 6, 255]]);
        let c = compare(&a, &a).unwrap();
        assert!(c.is_identical() && c.psnr.is_infinite() && c.max_channel_diff == 0);
    }

    #[test]
    fn psnr_and_counts_are_what_the_formula_gives() {
        let a = img(&[[0, 0, 0, 255], [10, 10, 10, 255]]);
        let b = img(&[[0, 0, 0, 255], [10, 10, 20, 255]]);
        let c = compare(&a, &b).unwrap();
        assert_eq!((c.differing_pixels, c.max_channel_diff), (1, 10));
        // MSE = 100 / 6.
        let want = 10.0 * (65025.0f64 / (100.0 / 6.0)).log10();
        assert!((c.psnr - want).abs() < 1e-12);
        let d = diff_image(&a, &b).unwrap();
        assert_eq!(d.pixel(1, 0).unwrap()[0], 148);
        assert_eq!(d.pixel(0, 0).unwrap()[1], 32);
    }

    #[test]
    fn different_sizes_are_an_error() {
        let a = img(&[[0; 4]]);
        let b = img(&[[0; 4], [0; 4]]);
        assert!(matches!(compare(&a, &b), Err(Error::SizeMismatch { .. })));
    }
}
