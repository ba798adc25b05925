//! The tiny-skia painter path: a `PixmapMut` over the phase image and a [`Canvas`] that draws
//! through the phase transform exactly, far from the origin and with huge coordinates.

use tiny_skia::{
    Color, FillRule, Mask, Paint, Path, PathBuilder, PathStroker, Pattern, PixmapMut, PixmapPaint,
    PixmapRef, Point, Rect, Shader, SpreadMode, Stroke, Transform,
};

use super::guard::{guard_path, needs_guard};
use super::rect::UNTILED;
use crate::geometry::PixelRect;
use crate::grid::Lattice;
use crate::target::{PhaseTarget, PhaseTransform};

impl PhaseTarget {
    /// A tiny-skia pixmap over the phase image.
    ///
    /// Draw into it with [`PhaseTarget::tiny_skia_transform`] applied to your scene transform,
    /// and existing tiny-skia code works unchanged. [`PhaseTarget::canvas`] does the same with
    /// two safeguards: the phase offset survives scenes far from the origin, and geometry far
    /// off-screen cannot reach tiny-skia's overflowing fixed-point filler.
    pub fn pixmap(&mut self) -> PixmapMut<'_> {
        let size = self.size();
        PixmapMut::from_bytes(self.data_mut(), size.width(), size.height())
            .expect("the phase image has a valid non-zero size and matching length")
    }

    /// The phase transform applied after `scene`, composed in `f64` and rounded once.
    pub fn tiny_skia_transform(&self, scene: Transform) -> Transform {
        compose(self.transform(), scene)
    }

    /// A canvas over the phase image with tiny-skia's drawing calls.
    pub fn canvas(&mut self) -> Canvas<'_> {
        let phase = self.transform();
        let display = self.display_size();
        Canvas {
            phase,
            phase_ts: compose(phase, Transform::identity()),
            lattice: self.lattice(),
            display_width: display.width(),
            display_height: display.height(),
            clip: self.clip(),
            pixmap: self.pixmap(),
        }
    }
}

fn compose(phase: PhaseTransform, scene: Transform) -> Transform {
    let s = [scene.sx, scene.ky, scene.kx, scene.sy, scene.tx, scene.ty].map(f64::from);
    let [sx, ky, kx, sy, tx, ty] = phase.after(s).map(|v| v as f32);
    Transform::from_row(sx, ky, kx, sy, tx, ty)
}

/// tiny-skia's drawing calls, in display coordinates, drawn into one phase.
///
/// Each call takes the same arguments as the `PixmapMut` method of the same name (without the
/// mask; masks are full-resolution and have no phase equivalent). The geometry is first
/// mapped to display space with the scene transform, clamped into a guard band around the
/// display if it reaches far outside, and only then offset and scaled into the phase image:
/// a scene translated by 1e7 keeps its sub-pixel phase offset, and coordinates up to `f32`'s
/// range neither panic nor abort. Degenerate input (a non-finite transform, a negative stroke
/// width, an empty path) is skipped with a `log` warning; the rest of the frame still renders.
pub struct Canvas<'a> {
    pixmap: PixmapMut<'a>,
    phase: PhaseTransform,
    phase_ts: Transform,
    /// Where the phase's pixels lie on the display, for calls that sample it.
    lattice: Lattice,
    display_width: u32,
    display_height: u32,
    /// The display pixels this paint call must get right ([`PhaseTarget::clip`]).
    clip: PixelRect,
}

impl std::fmt::Debug for Canvas<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Canvas")
            .field("phase", &self.phase)
            .field("display", &(self.display_width, self.display_height))
            .finish_non_exhaustive()
    }
}

impl<'a> Canvas<'a> {
    /// Fills the whole phase image with `color`.
    pub fn fill(&mut self, color: Color) {
        self.pixmap.fill(color);
    }

    /// Fills a path, like `PixmapMut::fill_path`.
    pub fn fill_path(
        &mut self,
        path: &Path,
        paint: &Paint,
        fill_rule: FillRule,
        transform: Transform,
    ) {
        let Some(device) = self.to_device(path, transform, true) else {
            return;
        };
        let paint = shader_in_device_space(paint, transform);
        self.pixmap
            .fill_path(&device, &paint, fill_rule, self.phase_ts, None);
    }

    /// Fills a rectangle, like `PixmapMut::fill_rect`.
    ///
    /// At `n > 1` an anti-aliased rectangle of one solid colour, drawn source over through a
    /// transform without skew (a panel, a button, a window's background), is sampled: each
    /// phase pixel takes the pixel that full redraw gives the display pixel it samples, so
    /// its phases converge to full redraw exactly, with no refinement owed for its edges, and
    /// while it moves it combs as egui's content and masks do instead of blurring over each
    /// phase pixel's footprint.
    ///
    /// Any other rectangle (a gradient or pattern, another blend mode, a skew, no
    /// anti-aliasing) is drawn as tiny-skia fills it as a path, so that full redraw
    /// (`n = 1`) and phases rasterize it the same way; one whose edges fall on the phase
    /// image's pixel edges is blitted as the block of pixels that path covers, the same bytes
    /// for less work. Such a rectangle that reaches the display border is treated as
    /// continuing beyond it: a phase pixel near the border covers display area outside the
    /// display, and without this a full-window background would converge to a dark frame at
    /// `n > 1`.
    pub fn fill_rect(&mut self, rect: Rect, paint: &Paint, transform: Transform) {
        if self.fill_rect_sampled(rect, paint, transform) {
            return;
        }
        let rect = self.extend_past_border(rect, transform).unwrap_or(rect);
        if let Some((clipped, cut)) = self.clip_rect(rect, transform) {
            // Only the clip's pixels are used: an axis-aligned rectangle cut down to them
            // (with a margin wider than any pixel's footprint) keeps every edge that reaches
            // them, so they come out the same, and much less is drawn.
            let paint = shader_in_device_space(paint, transform);
            self.fill_rect_path(clipped, &paint, Transform::identity(), cut);
            return;
        }
        self.fill_rect_path(rect, paint, transform, Cut::NONE);
    }

    /// Fills an anti-aliased rectangle of one solid colour, drawn source over through a
    /// transform without skew, by sampling (at `n > 1`; false, with nothing drawn, for any
    /// other fill or at `n = 1`, where the path is drawn): each phase pixel takes the coverage
    /// that tiny-skia's path fill gives, at full resolution, the display pixel it samples
    /// ([`RectCoverage`](super::rect::RectCoverage)), blended as tiny-skia blends it. So a
    /// still rectangle's phases are full redraw's pixels, its edges as sharp on the way, and a
    /// phase costs its samples: the pixels it covers fully are one block, the edges a pixel
    /// each. (Drawn as a path at phase resolution, an edge on whole display pixels would halve
    /// every phase pixel along it at even `n`.)
    fn fill_rect_sampled(&mut self, rect: Rect, paint: &Paint, transform: Transform) -> bool {
        let (w, h) = (self.display_width, self.display_height);
        if self.lattice.n() == 1 {
            return false;
        }
        let Some((coverage, color)) = super::rect::sampled(rect, paint, transform, w, h) else {
            return false;
        };
        let Some(coverage) = coverage else {
            return true;
        };
        let phase_size = (self.pixmap.width(), self.pixmap.height());
        let block = super::rect::whole_block(self.lattice, self.clip, &coverage, phase_size);
        let whole = Rect::from_ltrb(
            block.x0 as f32,
            block.y0 as f32,
            block.x1 as f32,
            block.y1 as f32,
        );
        if let Some(whole) = whole.filter(|_| !block.is_empty()) {
            let mut paint = paint.clone();
            paint.anti_alias = false;
            self.pixmap
                .fill_rect(whole, &paint, Transform::identity(), None);
        }
        let width = self.pixmap.width();
        super::rect::fill_rect(
            self.pixmap.data_mut(),
            width,
            self.lattice,
            self.clip,
            &coverage,
            block,
            color,
        );
        true
    }

    /// Fills `rect` as [`Canvas::fill_path`] fills it as a path, byte for byte: as one block
    /// of whole pixels when its edges fall on the phase image's pixel edges, the path
    /// otherwise. The sides in `cut` lie beyond what the clip's samples read (see
    /// [`Canvas::clip_rect`]) and move out to the next pixel edge first, so a rectangle cut on
    /// every side (a background under a damaged region) is a block at every phase.
    fn fill_rect_path(&mut self, rect: Rect, paint: &Paint, transform: Transform, cut: Cut) {
        if !self.fill_rect_as_block(rect, paint, transform, cut) {
            let path = PathBuilder::from_rect(rect);
            self.fill_path(&path, paint, FillRule::Winding, transform);
        }
    }

    /// Fills `rect` as one block of whole phase pixels if its edges (its cut sides moved out
    /// to the next pixel edge) lie on pixel edges; false, with nothing drawn, if not.
    ///
    /// A path's pixel is covered by the edges that cross it, and none crosses a whole pixel of
    /// such a rectangle: tiny-skia's anti-aliased fill gives each of them full coverage and
    /// the pixels outside none, the bytes of a blit with no anti-aliasing (tested against the
    /// path as oracle). The blit skips the supersampling, four sub-rows of run bookkeeping a
    /// row and a blit a row; the rectangles of a frame around partly covered pixels cost more
    /// than they save, so there are none.
    fn fill_rect_as_block(
        &mut self,
        rect: Rect,
        paint: &Paint,
        transform: Transform,
        cut: Cut,
    ) -> bool {
        if !paint.anti_alias
            || transform.has_skew()
            || !transform.is_finite()
            || self.pixmap.width() > UNTILED
            || self.pixmap.height() > UNTILED
        {
            return false;
        }
        // The bounds of the path that `fill_path` hands tiny-skia, mapped as tiny-skia maps
        // it (the same corners through the same arithmetic), without making the path.
        let Some(device) = rect.transform(transform) else {
            return false;
        };
        if self.misses_clip(device) {
            return true;
        }
        if needs_guard(device, self.display_width, self.display_height) {
            return false;
        }
        let Some(b) = device.transform(self.phase_ts) else {
            return false;
        };
        let side = |v: f32, cut: bool, out: fn(f32) -> f32| if cut { out(v) } else { v };
        let (l, t) = (
            side(b.left(), cut.left, f32::floor),
            side(b.top(), cut.top, f32::floor),
        );
        let (r, bottom) = (
            side(b.right(), cut.right, f32::ceil),
            side(b.bottom(), cut.bottom, f32::ceil),
        );
        // tiny-skia clips a path's edges to the image, so only the sides within it count.
        let (w, h) = (self.pixmap.width() as f32, self.pixmap.height() as f32);
        let (l, t, r, bottom) = (l.max(0.0), t.max(0.0), r.min(w), bottom.min(h));
        let whole = |v: f32| v.fract() == 0.0;
        if !(whole(l) && whole(t) && whole(r) && whole(bottom)) || r <= l || bottom <= t {
            return false;
        }
        let Some(block) = Rect::from_ltrb(l, t, r, bottom) else {
            return false;
        };
        let mut paint = shader_in_device_space(paint, transform);
        if !self.phase_ts.is_identity() {
            paint.shader.transform(self.phase_ts);
        }
        // Without anti-aliasing tiny-skia differs only in drawing Clear as a transparent
        // fill, which gives the same pixels.
        paint.anti_alias = false;
        self.pixmap
            .fill_rect(block, &paint, Transform::identity(), None);
        true
    }

    /// The device-space part of an axis-aligned `rect` that the clip needs, when that is
    /// much less than the whole (a window's background under a small damaged region).
    /// Which of its sides were cut comes with it.
    fn clip_rect(&self, rect: Rect, transform: Transform) -> Option<(Rect, Cut)> {
        if transform.has_skew() || !transform.is_finite() {
            return None;
        }
        let margin = self.read_margin();
        let device = rect.transform(transform)?;
        let c = self.clip;
        let keep = Rect::from_ltrb(
            c.x0 as f32 - margin,
            c.y0 as f32 - margin,
            c.x1 as f32 + margin,
            c.y1 as f32 + margin,
        )?;
        let cut = Rect::from_ltrb(
            device.left().max(keep.left()),
            device.top().max(keep.top()),
            device.right().min(keep.right()),
            device.bottom().min(keep.bottom()),
        )?;
        let saved = device.width() * device.height() - cut.width() * cut.height();
        let sides = Cut {
            left: device.left() < keep.left(),
            top: device.top() < keep.top(),
            right: device.right() > keep.right(),
            bottom: device.bottom() > keep.bottom(),
        };
        (saved > 4096.0).then_some((cut, sides))
    }

    /// True when device-space `bounds` cannot reach the clip's pixels: the shape is skipped.
    /// A [`Recording`](crate::Recording) skips its calls by the same rule before the canvas
    /// maps their paths.
    pub(crate) fn misses_clip(&self, bounds: Rect) -> bool {
        let (l, t, r, b) = (bounds.left(), bounds.top(), bounds.right(), bounds.bottom());
        // A phase pixel covers up to n display pixels; anti-aliasing reaches one more.
        let margin = self.phase.scale().recip() as f32 + 1.0;
        let c = self.clip;
        r < c.x0 as f32 - margin
            || b < c.y0 as f32 - margin
            || l > c.x1 as f32 + margin
            || t > c.y1 as f32 + margin
    }

    /// How far past the clip, in display pixels, an edge can still change a pixel that the
    /// clip's samples read. A phase pixel's footprint reaches n / 2 display pixels past its
    /// sample, and anti-aliasing one phase pixel (n display pixels) more: an edge twice n and
    /// two beyond the clip changes none of them (the test of `clip_rect` below finds a cut
    /// n / 4 beyond wrong and n / 2 beyond right).
    fn read_margin(&self) -> f32 {
        2.0 * self.phase.scale().recip() as f32 + 2.0
    }

    /// True when device-space `rect` holds the clip with the [read
    /// margin](Canvas::read_margin) on every side: no edge of `rect` is drawn in a pixel
    /// that the clip's samples read, so a fill of it covers each of them fully.
    pub(crate) fn hides_clip(&self, rect: Rect) -> bool {
        let margin = self.read_margin();
        let c = self.clip;
        rect.left() <= c.x0 as f32 - margin
            && rect.top() <= c.y0 as f32 - margin
            && rect.right() >= c.x1 as f32 + margin
            && rect.bottom() >= c.y1 as f32 + margin
    }

    /// `rect` grown (in its own space) past the display border, for scale-and-translate
    /// transforms and grids above 1: an edge at or beyond the border moves out to the border
    /// plus `n`, and an edge within the last pixel before the border moves out in proportion
    /// (at `W - 1` it stays, at `W` it reaches `W + n`). The map is continuous, so a rectangle
    /// sliding over the border changes smoothly, as it does in full redraw.
    fn extend_past_border(&self, rect: Rect, transform: Transform) -> Option<Rect> {
        let n = self.phase.scale().recip() as f32;
        if n <= 1.0 || transform.has_skew() || !transform.is_finite() {
            return None;
        }
        let device = rect.transform(transform)?;
        let (w, h) = (self.display_width as f32, self.display_height as f32);
        let out = |hi: f32, max: f32| {
            if hi >= max {
                hi.max(max + n)
            } else if hi > max - 1.0 {
                (max - 1.0) + (hi - (max - 1.0)) * (1.0 + n)
            } else {
                hi
            }
        };
        // The low side is the high side mirrored about 0.
        let (l, r) = (-out(-device.left(), 0.0), out(device.right(), w));
        let (t, b) = (-out(-device.top(), 0.0), out(device.bottom(), h));
        Rect::from_ltrb(l, t, r, b)?.transform(transform.invert()?)
    }

    /// Strokes a path, like `PixmapMut::stroke_path`.
    ///
    /// As in tiny-skia, a stroke thinner than one pixel of the image drawn into is a hairline
    /// with coverage scaled by its width. The image drawn into is the phase image, where a
    /// display pixel is `1/n` wide, so thin strokes are decided at phase resolution: their
    /// converged image is softer than full redraw's (see the README's accuracy figures).
    pub fn stroke_path(
        &mut self,
        path: &Path,
        paint: &Paint,
        stroke: &Stroke,
        transform: Transform,
    ) {
        if stroke.width.is_nan() || stroke.width < 0.0 || !transform.is_finite() {
            log::warn!(
                "skipped a stroke: width {} or transform not finite",
                stroke.width
            );
            return;
        }
        let full = compose(self.phase, transform);
        let res_scale = PathStroker::compute_resolution_scale(&full);
        let dashed;
        let path = match &stroke.dash {
            Some(dash) => match path.dash(dash, res_scale) {
                Some(p) => {
                    dashed = p;
                    &dashed
                }
                None => {
                    log::warn!("skipped a stroke: dashing failed");
                    return;
                }
            },
            None => path,
        };
        let solid = Stroke {
            dash: None,
            ..stroke.clone()
        };
        if let Some(coverage) = hairline_coverage(paint, &solid, full) {
            let Some(device) = self.to_device(path, transform, false) else {
                return;
            };
            let paint = shader_in_device_space(paint, transform);
            let n = self.phase.scale().recip() as f32;
            if !paint.anti_alias && n > 1.0 {
                // An aliased hairline is one pixel of the image drawn into wide, i.e. n display
                // pixels in a phase image. Drawn as a one-display-pixel band instead, its phases
                // converge to the line full redraw shows.
                let band = Stroke {
                    width: 1.0,
                    ..solid
                };
                if let Some(outline) = device.stroke(&band, n) {
                    self.pixmap
                        .fill_path(&outline, &paint, FillRule::Winding, self.phase_ts, None);
                }
                return;
            }
            // Re-express the hairline so that tiny-skia, seeing only the phase scale, derives
            // the same coverage it would have derived from the full transform.
            let width = if solid.width == 0.0 || coverage >= 1.0 {
                0.0
            } else {
                coverage * n
            };
            let hairline = Stroke { width, ..solid };
            self.pixmap
                .stroke_path(&device, &paint, &hairline, self.phase_ts, None);
        } else if transform.is_translate() || transform.is_identity() {
            // A translation does not change the outline, so stroke in display space, where
            // f32 is fine-grained: a scene panned from 1e5 strokes as it would at the origin.
            // The outline is guarded by fill_path, as a fill: clamping the centre line first
            // would move a wide stroke's edge.
            let Some(device) = path.clone().transform(transform) else {
                log::warn!("skipped a stroke: its transformed coordinates are not finite");
                return;
            };
            let paint = shader_in_device_space(paint, transform);
            match device.stroke(&solid, res_scale) {
                Some(outline) => {
                    self.fill_path(&outline, &paint, FillRule::Winding, Transform::identity())
                }
                None => log::warn!("skipped a stroke: stroking failed"),
            }
        } else {
            match path.stroke(&solid, res_scale) {
                Some(outline) => self.fill_path(&outline, paint, FillRule::Winding, transform),
                None => log::warn!("skipped a stroke: stroking failed"),
            }
        }
    }

    /// Draws a pixmap at `(x, y)`, like `PixmapMut::draw_pixmap`.
    pub fn draw_pixmap(
        &mut self,
        x: i32,
        y: i32,
        pixmap: PixmapRef,
        paint: &PixmapPaint,
        transform: Transform,
    ) {
        let Some(rect) = Rect::from_xywh(
            x as f32,
            y as f32,
            pixmap.width() as f32,
            pixmap.height() as f32,
        ) else {
            return;
        };
        let paint = Paint {
            shader: Pattern::new(
                pixmap,
                SpreadMode::Pad,
                paint.quality,
                paint.opacity,
                Transform::from_translate(x as f32, y as f32),
            ),
            blend_mode: paint.blend_mode,
            anti_alias: false,
            ..Paint::default()
        };
        self.fill_rect(rect, &paint, transform);
    }

    /// Fills `color`, source over, through a full-resolution coverage `mask` whose top-left
    /// pixel lies on display pixel `(x, y)`: a line of text or an icon rasterized once (with
    /// `Mask::fill_path`, or a text engine's glyph images).
    ///
    /// Each phase pixel takes the coverage of the display pixel it samples, as the egui
    /// rasterizer samples its triangles, instead of a path's coverage over the phase pixel's
    /// `n x n` footprint. So a phase costs the mask's area over `n²` (a path's edges cost the
    /// same at every resolution), the phases of a still mask are its full-resolution pixels,
    /// and while it moves it combs like egui's content rather than blurring. At `n = 1` the
    /// bytes are tiny-skia's for `fill_rect` through a mask of the pixmap's size.
    ///
    /// ```
    /// use frameless::{Compositor, Grid, Settings, Size};
    /// use frameless::tiny_skia::{Color, FillRule, Mask, PathBuilder, Transform};
    ///
    /// // Rasterized once, at full resolution.
    /// let mut dot = Mask::new(16, 16).unwrap();
    /// let circle = PathBuilder::from_circle(8.0, 8.0, 6.0).unwrap();
    /// dot.fill_path(&circle, FillRule::Winding, true, Transform::identity());
    ///
    /// let mut compositor = Compositor::new(Size::new(64, 64)?, Settings::new(Grid::new(2)?));
    /// for _ in 0..4 {
    ///     compositor.tick(|target| {
    ///         target.canvas().fill_mask(&dot, 20, 30, Color::from_rgba8(30, 144, 255, 255))
    ///     });
    /// }
    /// // After the four phases the dot is there at full resolution.
    /// assert_eq!(compositor.display().pixel(28, 38), Some(0x1e90ff));
    /// # Ok::<(), frameless::Error>(())
    /// ```
    pub fn fill_mask(&mut self, mask: &Mask, x: i32, y: i32, color: Color) {
        let width = self.pixmap.width();
        super::mask::fill_mask(
            self.pixmap.data_mut(),
            width,
            self.lattice,
            self.clip,
            mask,
            x,
            y,
            color,
        );
    }

    /// The phase transform alone (display space to phase image).
    pub fn phase_transform(&self) -> Transform {
        self.phase_ts
    }

    /// The phase transform applied after `scene`, composed in `f64` and rounded once, as
    /// [`PhaseTarget::tiny_skia_transform`] gives it: for drawing into
    /// [`pixmap`](Canvas::pixmap) far from the origin.
    pub fn tiny_skia_transform(&self, scene: Transform) -> Transform {
        compose(self.phase, scene)
    }

    /// The pixmap underneath, for calls the canvas does not wrap. Draw with
    /// [`tiny_skia_transform(your_transform)`](Canvas::tiny_skia_transform), which keeps the
    /// phase offset far from the origin (`phase_transform().pre_concat(your_transform)` is
    /// composed in `f32` and loses it at coordinates of about 1e7).
    pub fn pixmap(&mut self) -> &mut PixmapMut<'a> {
        &mut self.pixmap
    }

    fn to_device(&self, path: &Path, transform: Transform, fill: bool) -> Option<Path> {
        if !transform.is_finite() {
            log::warn!("skipped a shape: its transform is not finite");
            return None;
        }
        let Some(device) = path.clone().transform(transform) else {
            log::warn!("skipped a shape: its transformed coordinates are not finite");
            return None;
        };
        if self.misses_clip(device.bounds()) {
            return None;
        }
        if needs_guard(device.bounds(), self.display_width, self.display_height) {
            guard_path(&device, self.display_width, self.display_height, fill)
        } else {
            Some(device)
        }
    }
}

/// The sides of a rectangle that [`Canvas::clip_rect`] cut, which may move further out.
#[derive(Clone, Copy, Debug)]
struct Cut {
    left: bool,
    top: bool,
    right: bool,
    bottom: bool,
}

impl Cut {
    const NONE: Cut = Cut {
        left: false,
        top: false,
        right: false,
        bottom: false,
    };
}

/// The paint with its shader mapped by `transform`, as tiny-skia does before drawing a path
/// that it has mapped to device space.
fn shader_in_device_space<'p>(paint: &Paint<'p>, transform: Transform) -> Paint<'p> {
    let mut paint = paint.clone();
    if !matches!(paint.shader, Shader::SolidColor(_)) {
        paint.shader.transform(transform);
    }
    paint
}

/// tiny-skia's rule for drawing a stroke as a coverage-modulated hairline (its private
/// `treat_as_hairline`), evaluated for the full transform.
fn hairline_coverage(paint: &Paint, stroke: &Stroke, mut ts: Transform) -> Option<f32> {
    fn fast_len(p: Point) -> f32 {
        let (x, y) = (p.x.abs(), p.y.abs());
        x.max(y) + x.min(y) * 0.5
    }
    if stroke.width == 0.0 {
        return Some(1.0);
    }
    if !paint.anti_alias {
        return None;
    }
    ts.tx = 0.0;
    ts.ty = 0.0;
    let mut points = [
        Point::from_xy(stroke.width, 0.0),
        Point::from_xy(0.0, stroke.width),
    ];
    ts.map_points(&mut points);
    let (a, b) = (fast_len(points[0]), fast_len(points[1]));
    (a <= 1.0 && b <= 1.0).then_some((a + b) * 0.5)
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;
    use tiny_skia::{
        BlendMode, Color, FillRule, GradientStop, LinearGradient, Paint, PathBuilder, Point, Rect,
        Shader, SpreadMode, Transform,
    };

    use crate::{Grid, PhaseTarget, PixelRect, Size};

    /// The rectangle between two of the x coordinates and two of the y coordinates in
    /// `corners` (each a whole part and a fraction), in either order.
    fn rect_of_corners(corners: &[(i32, f32)]) -> Option<Rect> {
        let c: Vec<f32> = corners.iter().map(|&(i, f)| i as f32 + f).collect();
        Rect::from_ltrb(
            c[0].min(c[1]),
            c[2].min(c[3]),
            c[0].max(c[1]),
            c[2].max(c[3]),
        )
    }

    /// A two-stop gradient from transparent-ish blue (`alpha`) to red, across `extent`.
    fn a_gradient(alpha: u8, extent: u32, spread: SpreadMode) -> Shader<'static> {
        LinearGradient::new(
            Point::from_xy(0.0, 0.0),
            Point::from_xy(37.0, extent as f32),
            vec![
                GradientStop::new(0.0, Color::from_rgba8(40, 72, 118, alpha)),
                GradientStop::new(1.0, Color::from_rgba8(250, 28, 48, 255)),
            ],
            spread,
            Transform::identity(),
        )
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            // The cut test leaves out the rectangles the canvas samples, about 3 in 16.
            max_global_rejects: 1 << 20,
            ..ProptestConfig::with_cases(256)
        })]

        /// A rectangle cut down to a clip (with its margin, its cut sides moved out to phase
        /// pixel edges) gives every pixel the clip's samples read the bytes of filling it
        /// whole as a path: fractional, huge and off-display
        /// rectangles, solid and gradient paints, with and without anti-aliasing, scaled and
        /// translated, at every grid and phase. (A solid anti-aliased one at n > 1 is sampled,
        /// not cut: the test below compares those with tiny-skia at full resolution.)
        #[test]
        fn a_rectangle_cut_to_the_clip_draws_the_clip_as_the_whole_does(
            (w, h) in (1u32..=160, 1u32..=120),
            n in 1u32..=4,
            k in 0u32..16,
            rect in (-3000.0f32..200.0, -3000.0f32..200.0, 0.5f32..6000.0, 0.5f32..6000.0),
            scale in prop::sample::select(vec![1.0f32, 0.75, 1.5, 2.0]),
            offset in (-20.3f32..20.3, -20.3f32..20.3),
            clip in (0u32..160, 0u32..120, 1u32..160, 1u32..120),
            gradient in any::<bool>(),
            anti_alias in any::<bool>(),
            alpha in prop::sample::select(vec![255u8, 180, 3]),
        ) {
            prop_assume!(n == 1 || gradient || !anti_alias);
            let size = Size::new(w, h).unwrap();
            let grid = Grid::new(n).unwrap();
            let phase = grid.phase(k % grid.phase_count());
            let (x0, y0) = (clip.0 % w, clip.1 % h);
            let clip = PixelRect::from_xywh(x0, y0, 1 + clip.2 % (w - x0), 1 + clip.3 % (h - y0));
            let rect = Rect::from_xywh(rect.0, rect.1, rect.2, rect.3).unwrap();
            let transform = Transform::from_row(scale, 0.0, 0.0, scale, offset.0, offset.1);
            let mut paint = Paint::default();
            paint.set_color_rgba8(200, 120, 40, alpha);
            paint.anti_alias = anti_alias;
            if gradient {
                paint.shader = a_gradient(alpha, h, SpreadMode::Pad);
            }
            let draw = |cut: bool| {
                let mut t = PhaseTarget::new(size, grid);
                t.begin(0, phase, [9, 9, 9, 255]);
                t.set_clip(clip);
                let mut canvas = t.canvas();
                if cut {
                    canvas.fill_rect(rect, &paint, transform);
                } else {
                    // The oracle: the rectangle (continued past the display's border, as
                    // `fill_rect` continues it) filled whole, as a path.
                    let whole = canvas.extend_past_border(rect, transform).unwrap_or(rect);
                    let path = PathBuilder::from_rect(whole);
                    canvas.fill_path(&path, &paint, FillRule::Winding, transform);
                }
                t
            };
            let (cut, whole) = (draw(true), draw(false));
            let pw = cut.size().width();
            for py in 0..cut.size().height() {
                for px in 0..pw {
                    let (x, y) = cut.sample_position(px, py);
                    if clip.contains(&PixelRect::from_xywh(x, y, 1, 1)) {
                        let i = 4 * (py * pw + px) as usize;
                        prop_assert_eq!(
                            &cut.data()[i..i + 4],
                            &whole.data()[i..i + 4],
                            "phase pixel ({}, {}), display ({}, {})", px, py, x, y
                        );
                    }
                }
            }
        }

        /// A rectangle filled as a block of whole pixels has the bytes of the same rectangle
        /// filled as a path: edges on, near and off the pixel grid, rectangles reaching off
        /// the image, flipped and scaled transforms, solid and gradient paints in several
        /// blend modes over a gradient, at every grid and phase.
        #[test]
        fn a_rectangle_filled_as_a_block_has_the_bytes_of_its_path(
            (w, h) in (1u32..=96, 1u32..=80),
            n in 1u32..=4,
            k in 0u32..16,
            corners in prop::collection::vec((-40i32..140, prop::sample::select(vec![
                0.0f32, 0.0, 0.0, 0.5, 0.25, 0.001, 0.999, 0.3,
            ])), 4),
            scale in prop::sample::select(vec![1.0f32, -1.0, 0.5, 0.75, 1.5, 2.0, 3.0]),
            offset in prop::sample::select(vec![0.0f32, 1.0, -2.0, 0.5, 7.25, -11.535]),
            gradient in any::<bool>(),
            alpha in prop::sample::select(vec![255u8, 180, 3]),
            blend in prop::sample::select(vec![
                BlendMode::SourceOver, BlendMode::Source, BlendMode::Clear,
                BlendMode::Multiply, BlendMode::DestinationOut, BlendMode::Xor,
            ]),
        ) {
            let size = Size::new(w, h).unwrap();
            let grid = Grid::new(n).unwrap();
            let phase = grid.phase(k % grid.phase_count());
            let Some(rect) = rect_of_corners(&corners) else {
                return Ok(());
            };
            let transform = Transform::from_row(scale, 0.0, 0.0, scale.abs(), offset, -offset);
            let mut paint = Paint::default();
            paint.set_color_rgba8(200, 120, 40, alpha);
            if gradient {
                paint.shader = a_gradient(alpha, h, SpreadMode::Reflect);
            }
            paint.blend_mode = blend;
            let below = Paint {
                shader: a_gradient(200, w, SpreadMode::Repeat),
                ..Paint::default()
            };
            let draw = |block: bool| {
                let mut t = PhaseTarget::new(size, grid);
                t.begin(0, phase, [9, 9, 9, 255]);
                let mut canvas = t.canvas();
                let all = PathBuilder::from_rect(Rect::from_xywh(0.0, 0.0, w as f32, h as f32).unwrap());
                canvas.fill_path(&all, &below, FillRule::Winding, Transform::identity());
                let path = PathBuilder::from_rect(rect);
                if block {
                    canvas.fill_rect_path(rect, &paint, transform, super::Cut::NONE);
                } else {
                    canvas.fill_path(&path, &paint, FillRule::Winding, transform);
                }
                t
            };
            let (block, path) = (draw(true), draw(false));
            let pw = block.size().width() as usize;
            for (i, (a, b)) in block.data().chunks(4).zip(path.data().chunks(4)).enumerate() {
                prop_assert_eq!(a, b, "phase pixel ({}, {}) of {:?}", i % pw, i / pw, rect);
            }
        }

        /// A solid anti-aliased rectangle drawn into a phase gives each phase pixel the bytes
        /// that tiny-skia's own path fill gives, at full resolution, the display pixel it
        /// samples, over a translucent background of noise: edges on, near and off the pixel
        /// grid (quarters, 1/256ths and what falls between), rectangles reaching off the display
        /// or within one pixel, flipped and scaled transforms, opaque and translucent colours,
        /// clips of any shape, at every grid and phase.
        #[test]
        fn a_solid_rectangle_is_sampled_with_the_bytes_of_full_redraw(
            (w, h) in (1u32..=96, 1u32..=80),
            n in 2u32..=4,
            k in 0u32..16,
            corners in prop::collection::vec((-40i32..140, prop::sample::select(vec![
                0.0f32, 0.0, 0.5, 0.25, 0.75, 0.125, 0.001, 0.999, 0.3, 0.00390625, 0.12890625,
            ])), 4),
            scale in prop::sample::select(vec![1.0f32, -1.0, 0.5, 0.75, 1.5, 2.0, 3.0]),
            offset in prop::sample::select(vec![0.0f32, 1.0, -2.0, 0.5, 7.25, -11.535]),
            alpha in prop::sample::select(vec![255u8, 255, 180, 3]),
            clip in (0u32..96, 0u32..80, 1u32..96, 1u32..80),
        ) {
            let size = Size::new(w, h).unwrap();
            let grid = Grid::new(n).unwrap();
            let phase = grid.phase(k % grid.phase_count());
            let Some(rect) = rect_of_corners(&corners) else {
                return Ok(());
            };
            let (x0, y0) = (clip.0 % w, clip.1 % h);
            let clip = PixelRect::from_xywh(x0, y0, 1 + clip.2 % (w - x0), 1 + clip.3 % (h - y0));
            let transform = Transform::from_row(scale, 0.0, 0.0, scale.abs(), offset, -offset);
            let mut paint = Paint::default();
            paint.set_color_rgba8(200, 120, 40, alpha);
            // Translucent noise, premultiplied, at display pixel (x, y).
            let noise = |x: u32, y: u32| {
                let k = (x * 7919 + y * 104_729) as usize;
                let a = (k * 37 % 256) as u8;
                let c = |m: usize| ((k * m % 256) as u16 * u16::from(a) / 255) as u8;
                [c(11), c(23), c(5), a]
            };
            let mut full = tiny_skia::Pixmap::new(w, h).unwrap();
            for (i, px) in full.data_mut().chunks_exact_mut(4).enumerate() {
                px.copy_from_slice(&noise(i as u32 % w, i as u32 / w));
            }
            let path = PathBuilder::from_rect(rect);
            full.fill_path(&path, &paint, FillRule::Winding, transform, None);
            let mut t = PhaseTarget::new(size, grid);
            t.begin(0, phase, [9, 9, 9, 255]);
            t.set_clip(clip);
            let pw = t.size().width();
            let samples: Vec<(u32, u32)> = (0..t.size().height())
                .flat_map(|py| (0..pw).map(move |px| (px, py)))
                .collect();
            let positions: Vec<(u32, u32)> =
                samples.iter().map(|&(px, py)| t.sample_position(px, py)).collect();
            for (px, &(x, y)) in t.pixmap().data_mut().chunks_exact_mut(4).zip(&positions) {
                px.copy_from_slice(&noise(x, y));
            }
            t.canvas().fill_rect(rect, &paint, transform);
            for (i, &(x, y)) in positions.iter().enumerate() {
                if clip.contains(&PixelRect::from_xywh(x, y, 1, 1)) {
                    let j = 4 * (y * w + x) as usize;
                    prop_assert_eq!(
                        &t.data()[4 * i..4 * i + 4],
                        &full.data()[j..j + 4],
                        "phase pixel {:?}, display ({}, {}), {:?}", samples[i], x, y, rect
                    );
                }
            }
        }
    }
}
