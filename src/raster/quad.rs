//! Axis-aligned quads: rectangles and glyphs, the most common thing egui draws.

use super::*;

/// The display pixels an axis-aligned quad from `lo` to `hi` covers, end exclusive.
pub(crate) fn quad_bounds(lo: Fixed, hi: Fixed) -> PixelBox {
    // Pixel X is inside when lo.x <= X*ONE + HALF < hi.x.
    let first = |v: i64| (v - HALF + ONE - 1).div_euclid(ONE);
    PixelBox {
        x0: first(lo.x),
        y0: first(lo.y),
        x1: first(hi.x),
        y1: first(hi.y),
    }
}

/// Draws an axis-aligned quad `[x0, x1) x [y0, y1)` (fixed point; the half-open edges are
/// exactly what the top-left rule gives its two triangles), shading with weights
/// `[fx, fy, 0]`: the sample's fractional position across the quad.
pub(crate) fn quad<P: Pixels + ?Sized, S: Shade>(
    dst: &mut Strided<'_, P>,
    lo: Fixed,
    hi: Fixed,
    clip: PixelBox,
    shade: &S,
) {
    let Some((cols, rows)) = dst.spans_in(quad_bounds(lo, hi), clip) else {
        return;
    };
    let (w, h) = ((hi.x - lo.x) as f32, (hi.y - lo.y) as f32);
    let n = dst.n;
    if let Some(colour) = shade.flat() {
        for y in rows {
            let run = dst.run(y, cols.start, cols.end);
            dst.data.blend_run(run, colour);
        }
        return;
    }
    let px0 = n * cols.start + dst.dx;
    for y in rows {
        let py = n * y + dst.dy;
        if shade.blend_row(dst.data, dst.run(y, cols.start, cols.end), px0, n, py) {
            continue;
        }
        let fy = ((py * ONE + HALF) - lo.y) as f32 / h;
        for x in cols.clone() {
            let px = n * x + dst.dx;
            let fx = ((px * ONE + HALF) - lo.x) as f32 / w;
            let colour = shade.shade([fx, fy, 0.0], px, py);
            let i = dst.index(x, y);
            if S::ADDITIVE {
                dst.data.blend_any(i, colour);
            } else {
                dst.data.blend(i, colour);
            }
        }
    }
}

/// [`quad`] at the randomized grid's sample positions: each block's pixel for this phase,
/// shaded and blended exactly as at full resolution.
pub(crate) fn quad_permuted<P: Pixels + ?Sized, S: Shade>(
    dst: &mut Permuted<'_, P>,
    lo: Fixed,
    hi: Fixed,
    clip: PixelBox,
    shade: &S,
) {
    let area = clipped(quad_bounds(lo, hi), clip);
    let (w, h) = ((hi.x - lo.x) as f32, (hi.y - lo.y) as f32);
    let flat = shade.flat();
    let mut fill = |data: &mut P, run: std::ops::Range<usize>| {
        if let Some(colour) = flat {
            data.blend_run(run, colour);
        }
    };
    dst.each_sample(
        area,
        |_| Some((area.x0, area.x1)),
        |data, i, x, y| {
            if let Some(colour) = flat {
                blend_sample(data, i, colour, !is_premultiplied(colour));
                return;
            }
            let fx = ((x * ONE + HALF) - lo.x) as f32 / w;
            let fy = ((y * ONE + HALF) - lo.y) as f32 / h;
            blend_sample(data, i, shade.shade([fx, fy, 0.0], x, y), S::ADDITIVE);
        },
        flat.is_some().then_some(&mut fill as _),
    );
}
