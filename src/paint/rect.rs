//! Solid anti-aliased rectangles drawn into a phase image by sampling: each phase pixel takes
//! the coverage that tiny-skia's path fill gives, at full resolution, the display pixel it
//! samples, so a still rectangle's phases are its full-resolution pixels.

use tiny_skia::{BlendMode, Color, Paint, Rect, Shader, Transform};

use super::guard::needs_guard;
use super::mask::{blend, premultiplied_u16};
use crate::geometry::PixelRect;
use crate::grid::Lattice;

/// tiny-skia draws images wider or taller than this in tiles.
pub(super) const UNTILED: u32 = 8191;

/// The device rectangle of a `fill_rect(rect, paint, transform)` of one solid colour, drawn
/// source over through a finite transform without skew, with the colour: inside it, the
/// colour at full coverage. `None` for any other fill.
pub(crate) fn solid_fill(rect: Rect, paint: &Paint, transform: Transform) -> Option<(Rect, Color)> {
    let Shader::SolidColor(color) = paint.shader else {
        return None;
    };
    if paint.blend_mode != BlendMode::SourceOver || transform.has_skew() || !transform.is_finite() {
        return None;
    }
    Some((rect.transform(transform)?, color))
}

/// Whether the canvas samples `fill_rect(rect, paint, transform)` on a display of
/// `width x height` at `n > 1`: an anti-aliased [solid fill](solid_fill) within tiny-skia's
/// untiled size and its guard band. If so, its coverage (`None` where tiny-skia draws
/// nothing) and colour.
pub(crate) fn sampled(
    rect: Rect,
    paint: &Paint,
    transform: Transform,
    width: u32,
    height: u32,
) -> Option<(Option<RectCoverage>, Color)> {
    if !paint.anti_alias || width > UNTILED || height > UNTILED {
        return None;
    }
    let (device, color) = solid_fill(rect, paint, transform)?;
    if needs_guard(device, width, height) {
        return None;
    }
    Some((RectCoverage::new(device, width, height), color))
}

/// The coverage tiny-skia's anti-aliased path fill gives each display pixel of an
/// axis-aligned rectangle on a display of `width x height`, worked out as its scan converter
/// works it out: 4x4 supersampling, each edge's coordinate truncated to 1/256 of a pixel and
/// rounded to a quarter, the rectangle clipped to the display, every sub-row of a pixel adding
/// its share (64 for a pixel its span crosses whole, 63 on the last sub-row, so that four make
/// 255; 16 a quarter for a pixel it crosses in part).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct RectCoverage {
    /// The span of every sub-row, in quarter pixels: `x0..x1` across, `y0..y1` down.
    x0: u32,
    x1: u32,
    y0: u32,
    y1: u32,
    /// The display's size.
    width: u32,
    height: u32,
}

/// How a sub-row's span covers one column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Column {
    /// Crossed whole: the sub-row's full share.
    Whole,
    /// Crossed in part: this much a sub-row.
    Part(u16),
}

impl RectCoverage {
    /// The coverage of `rect` (device space, finite, at most tiny-skia's untiled size away from
    /// the display), or `None` where tiny-skia draws nothing.
    pub(crate) fn new(rect: Rect, width: u32, height: u32) -> Option<RectCoverage> {
        // tiny-skia skips a path whose bounds are this thin.
        const NEARLY_ZERO: f32 = 1.0 / (1 << 12) as f32;
        if rect.width() <= NEARLY_ZERO || rect.height() <= NEARLY_ZERO {
            return None;
        }
        // The edge clipper moves edges outside the display onto its border; an edge's
        // FDot6 coordinate (at a quarter pixel's resolution) is truncated, then rounded to a
        // whole quarter.
        let quarter = |v: f32, max: u32| {
            let v = v.clamp(0.0, max as f32);
            (((v * 256.0) as i32 + 32) >> 6) as u32
        };
        let c = RectCoverage {
            x0: quarter(rect.left(), width),
            x1: quarter(rect.right(), width),
            y0: quarter(rect.top(), height),
            y1: quarter(rect.bottom(), height),
            width,
            height,
        };
        (c.x1 > c.x0 && c.y1 > c.y0).then_some(c)
    }

    /// How column `x` is covered, if at all.
    fn column(&self, x: u32) -> Option<Column> {
        let (first, last) = (self.x0 >> 2, self.x1 >> 2);
        let (fb, fe) = (self.x0 & 3, self.x1 & 3);
        if first == last {
            return (x == first).then_some(Column::Part(16 * (fe - fb) as u16));
        }
        if x == first && fb != 0 {
            Some(Column::Part(16 * (4 - fb) as u16))
        } else if x == last {
            (fe != 0).then_some(Column::Part(16 * fe as u16))
        } else {
            (first..last).contains(&x).then_some(Column::Whole)
        }
    }

    /// The coverage of display pixel `(x, y)`: the shares of its sub-rows that the span
    /// covers. A sample past the display's right or bottom edge (when `n` does not divide
    /// its size) takes the coverage of the last pixel before it, so that a rectangle reaching
    /// the border covers the whole block that a fill of whole blocks writes there.
    pub(crate) fn at(&self, x: u32, y: u32) -> u8 {
        let (x, y) = (x.min(self.width - 1), y.min(self.height - 1));
        let Some(column) = self.column(x) else {
            return 0;
        };
        let (top, bottom) = ((4 * y).max(self.y0), (4 * y + 4).min(self.y1));
        if bottom <= top {
            return 0;
        }
        let rows = (bottom - top) as u16;
        match column {
            // The last sub-row of a pixel adds one less, so that four add up to 255.
            Column::Whole => (64 * rows - u16::from(bottom == 4 * y + 4)) as u8,
            Column::Part(share) => (share * rows) as u8,
        }
    }

    /// The display pixels it covers fully, as columns `x0..x1` and rows `y0..y1` (perhaps
    /// empty).
    pub(crate) fn whole(&self) -> PixelRect {
        let x0 = self.x0.div_ceil(4);
        let y0 = self.y0.div_ceil(4);
        PixelRect {
            x0,
            y0,
            x1: (self.x1 >> 2).max(x0),
            y1: (self.y1 >> 2).max(y0),
        }
    }

    /// The display pixels it covers at all.
    fn reached(&self) -> PixelRect {
        PixelRect {
            x0: self.x0 >> 2,
            y0: self.y0 >> 2,
            x1: self.x1.div_ceil(4),
            y1: self.y1.div_ceil(4),
        }
    }

    /// The phase columns and rows of `lattice` whose samples lie in display pixels `rect`
    /// (within the phase image of `size`), with the samples past the display's border when
    /// `rect` reaches it (see [`at`](RectCoverage::at)).
    fn samples(&self, lattice: Lattice, rect: PixelRect, size: (u32, u32)) -> PixelRect {
        let beyond = |end: u32, border: u32| if end >= border { u32::MAX } else { end };
        let columns = lattice.columns(rect.x0, beyond(rect.x1, self.width));
        let rows = lattice.rows(rect.y0, beyond(rect.y1, self.height));
        PixelRect {
            x0: columns.start,
            y0: rows.start,
            x1: columns.end.min(size.0).max(columns.start),
            y1: rows.end.min(size.1).max(rows.start),
        }
    }
}

/// Blends `color` through `coverage` into `pixels` (premultiplied RGBA8 rows of `width`
/// pixels): the phase image of `lattice`, at its pixels in the blocks `clip` touches and
/// outside `skip` (phase pixels: the block the caller fills itself). The arithmetic is tiny-skia's for an anti-aliased fill:
/// an opaque colour drawn source over is drawn as source and lerped by its coverage, a
/// translucent one is scaled by it and drawn source over.
pub(crate) fn fill_rect(
    pixels: &mut [u8],
    width: u32,
    lattice: Lattice,
    clip: PixelRect,
    coverage: &RectCoverage,
    skip: PixelRect,
    color: Color,
) {
    if width == 0 {
        return;
    }
    let height = (pixels.len() / 4 / width as usize) as u32;
    let samples = coverage
        .samples(lattice, coverage.reached(), (width, height))
        .intersect(&lattice.blocks(&clip));
    let source = premultiplied_u16(color);
    let lerp = color.is_opaque();
    for row in samples.y0..samples.y1 {
        // A row through the block leaves out its columns.
        let (left, right) = match (skip.y0..skip.y1).contains(&row) && !skip.is_empty() {
            true => (samples.x0..skip.x0.max(samples.x0), skip.x1..samples.x1),
            false => (samples.x0..samples.x1, 0..0),
        };
        for column in left.chain(right) {
            let (x, y) = lattice.display_of(column, row);
            let c = coverage.at(x, y);
            if c != 0 {
                let i = 4 * (row as usize * width as usize + column as usize);
                blend(&mut pixels[i..i + 4], source, u16::from(c), lerp);
            }
        }
    }
}

/// The phase pixels (a rectangle of the phase image of `size`) of the blocks `clip` touches
/// whose samples `coverage` covers fully: a block to fill at once, which [`fill_rect`] then
/// skips.
pub(crate) fn whole_block(
    lattice: Lattice,
    clip: PixelRect,
    coverage: &RectCoverage,
    size: (u32, u32),
) -> PixelRect {
    let whole = coverage.whole();
    if whole.is_empty() {
        return PixelRect::default();
    }
    (coverage.samples(lattice, whole, size)).intersect(&lattice.blocks(&clip))
}
