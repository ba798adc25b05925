//! The egui painter path: a strided software rasterizer for epaint's meshes and textures.

use std::collections::{HashMap, HashSet};

use epaint::textures::{TextureFilter, TextureOptions, TextureWrapMode, TexturesDelta};
use epaint::{ClippedPrimitive, Color32, ImageData, Primitive, TextureId, Vertex};

use super::egui_damage::CellHashes;
use super::mesh::{self, Fixed, PixelBox, Pixels, Shade, Strided};
use crate::{Error, PhaseTarget, Size};

/// A texture as the rasterizer keeps it: premultiplied sRGBA texels and egui's options.
#[derive(Clone, Debug)]
struct Texture {
    width: usize,
    height: usize,
    texels: Vec<[u8; 4]>,
    options: TextureOptions,
    /// Some texel has a channel above alpha (an additive texel).
    additive: bool,
}

impl Texture {
    #[inline(always)]
    fn wrap(&self, i: i64, size: usize) -> usize {
        let s = size as i64;
        let i = match self.options.wrap_mode {
            TextureWrapMode::Repeat => i.rem_euclid(s),
            TextureWrapMode::MirroredRepeat => {
                let m = i.rem_euclid(2 * s);
                if m >= s { 2 * s - 1 - m } else { m }
            }
            _ => i.clamp(0, s - 1),
        };
        i as usize
    }

    #[inline(always)]
    fn texel(&self, x: i64, y: i64) -> [u8; 4] {
        self.texels[self.wrap(y, self.height) * self.width + self.wrap(x, self.width)]
    }

    /// Samples at normalized `(u, v)` with `filter`; bilinear weights in 1/256 steps, so the
    /// result is a pure function of `(u, v)`.
    #[inline(always)]
    fn sample(&self, u: f32, v: f32, filter: TextureFilter) -> [u8; 4] {
        let tx = u * self.width as f32;
        let ty = v * self.height as f32;
        // Out-of-range coordinates (egui never sends them) sample nothing rather than wrap
        // through an overflowing integer conversion.
        if !(tx.abs() < 1e9 && ty.abs() < 1e9) {
            return [0; 4];
        }
        match filter {
            TextureFilter::Nearest => self.texel(mesh::floor(tx), mesh::floor(ty)),
            TextureFilter::Linear => {
                let (fx, fy) = (tx - 0.5, ty - 0.5);
                let (x0, y0) = (mesh::floor(fx), mesh::floor(fy));
                let wx = ((fx - x0 as f32) * 256.0) as u32;
                let wy = ((fy - y0 as f32) * 256.0) as u32;
                let t = [
                    self.texel(x0, y0),
                    self.texel(x0 + 1, y0),
                    self.texel(x0, y0 + 1),
                    self.texel(x0 + 1, y0 + 1),
                ];
                let w = [
                    (256 - wx) * (256 - wy),
                    wx * (256 - wy),
                    (256 - wx) * wy,
                    wx * wy,
                ];
                let mut out = [0u8; 4];
                for (c, o) in out.iter_mut().enumerate() {
                    let sum: u32 = (0..4).map(|k| u32::from(t[k][c]) * w[k]).sum();
                    *o = ((sum + 32768) >> 16) as u8;
                }
                out
            }
        }
    }
}

/// Renders epaint's output, `ClippedPrimitive`s and `TexturesDelta`s, into a
/// [`PhaseTarget`], evaluating only the phase's sample positions (paper section 4.2).
///
/// The same rasterizer at `n = 1` is a full-resolution software renderer for egui. Coverage
/// uses exact integer edge functions at pixel centres with the top-left rule, so triangles
/// that share an edge cover every pixel once, and a still UI converges to the full-resolution
/// image bit for bit for every grid. Textures are sampled bilinearly (or nearest, as the
/// texture's options say) and multiplied by the vertex colour; blending is premultiplied
/// source-over in gamma space, as egui expects. Axis-aligned quads (most of what egui draws:
/// rectangles and glyphs) take a fast path.
///
/// Bad input is skipped with a `log` warning, never a panic: non-finite or huge vertex
/// positions, indices out of range, unknown texture ids, texture patches outside their
/// texture, and paint callbacks (which need a GPU).
///
/// ```
/// # #[cfg(feature = "egui")] {
/// use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};
///
/// let ctx = egui::Context::default();
/// let input = egui::RawInput {
///     screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(320.0, 200.0))),
///     ..Default::default()
/// };
/// let output = ctx.run_ui(input, |ui| {
///     ui.label("Hello");
/// });
/// let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
///
/// let mut rasterizer = EguiRasterizer::default();
/// rasterizer.update_textures(output.textures_delta);
/// // Prepared once per egui frame, painted into every phase until the next frame:
/// rasterizer.set_frame(&primitives, output.pixels_per_point);
/// let mut compositor = Compositor::new(Size::new(320, 200).unwrap(), Settings::new(Grid::new(2).unwrap()));
/// for _ in 0..4 {
///     compositor.tick_with(&mut rasterizer);
/// }
/// // A still UI converges exactly: the 1 x 1 grid shows the same pixels.
/// let mut full = Compositor::new(Size::new(320, 200).unwrap(), Settings::new(Grid::FULL));
/// full.tick_with(&mut rasterizer);
/// assert_eq!(compositor.display(), full.display());
/// # }
/// ```
#[derive(Debug, Default)]
pub struct EguiRasterizer {
    textures: HashMap<TextureId, Texture>,
    pending_free: Vec<TextureId>,
    warned: HashSet<String>,
    /// Each vertex of the mesh being prepared, snapped once; reused across meshes.
    corners: Vec<Option<Corner>>,
    /// The prepared frame.
    batches: Vec<Batch>,
    items: Vec<Item>,
    /// The version of each texture's contents, bumped by every change.
    versions: HashMap<TextureId, u64>,
    /// The damage cells of the frame given to `set_frame`, and of the one before.
    cells: Option<CellHashes>,
    previous_cells: Option<CellHashes>,
}

impl EguiRasterizer {
    /// A rasterizer with no textures.
    pub fn new() -> EguiRasterizer {
        EguiRasterizer::default()
    }

    /// Takes one egui frame's texture changes. Call once per egui frame, before painting that
    /// frame's primitives.
    ///
    /// frameless paints a frame's primitives over several ticks (until the next egui frame), so
    /// the textures this delta frees are kept until the *next* call, when the primitives that
    /// may still use them have been replaced. The delta is consumed (egui 0.37 asserts that
    /// no delta is dropped unapplied).
    pub fn update_textures(&mut self, mut delta: TexturesDelta) {
        for id in std::mem::take(&mut self.pending_free) {
            self.textures.remove(&id);
            *self.versions.entry(id).or_default() += 1;
        }
        for (id, deltas) in &delta.set {
            *self.versions.entry(*id).or_default() += 1;
            for d in deltas {
                let ImageData::Color(image) = &d.image;
                let [w, h] = image.size;
                let texels: Vec<[u8; 4]> = image.pixels.iter().map(|c| c.to_array()).collect();
                if texels.len() != w * h || w == 0 || h == 0 {
                    self.warn(format!(
                        "texture {id:?} has {} texels for {w}x{h}; skipped",
                        texels.len()
                    ));
                    continue;
                }
                match d.pos {
                    None => {
                        self.textures.insert(
                            *id,
                            Texture {
                                width: w,
                                height: h,
                                additive: !texels.iter().all(|&t| mesh::is_premultiplied(t)),
                                texels,
                                options: d.options,
                            },
                        );
                    }
                    Some([x, y]) => self.patch(*id, [x, y], [w, h], &texels, d.options),
                }
            }
        }
        self.pending_free.extend(delta.free.iter().copied());
        delta.clear();
    }

    fn patch(
        &mut self,
        id: TextureId,
        [x, y]: [usize; 2],
        [w, h]: [usize; 2],
        texels: &[[u8; 4]],
        options: TextureOptions,
    ) {
        let Some(tex) = self.textures.get_mut(&id) else {
            self.warn(format!("patch for unknown texture {id:?}; skipped"));
            return;
        };
        if x.checked_add(w).is_none_or(|r| r > tex.width)
            || y.checked_add(h).is_none_or(|b| b > tex.height)
        {
            let (tw, th) = (tex.width, tex.height);
            self.warn(format!(
                "patch {w}x{h} at ({x},{y}) lies outside texture {id:?} of {tw}x{th}; skipped"
            ));
            return;
        }
        tex.options = options;
        tex.additive |= !texels.iter().all(|&t| mesh::is_premultiplied(t));
        for (row, src) in texels.chunks_exact(w).enumerate() {
            let at = (y + row) * tex.width + x;
            tex.texels[at..at + w].copy_from_slice(src);
        }
    }

    /// Number of textures held.
    pub fn texture_count(&self) -> usize {
        self.textures.len()
    }

    fn warn(&mut self, message: String) {
        // Once per distinct message: a bad mesh repeats every tick.
        if self.warned.len() < 1024 && self.warned.insert(message.clone()) {
            log::warn!("{message}");
        }
    }

    /// Paints `primitives` (positions in points) into the target's phase: [`set_frame`]
    /// and [`paint_frame`] in one call. `pixels_per_point` scales points to display pixels.
    ///
    /// [`set_frame`]: EguiRasterizer::set_frame
    /// [`paint_frame`]: EguiRasterizer::paint_frame
    pub fn paint(
        &mut self,
        target: &mut PhaseTarget,
        primitives: &[ClippedPrimitive],
        pixels_per_point: f32,
    ) {
        self.set_frame(primitives, pixels_per_point);
        self.paint_frame(target);
    }

    /// Takes one egui frame's primitives (after [`update_textures`]) and prepares them:
    /// snapping, quad detection, flat colours and texture filters are worked out once here,
    /// since frameless paints the same frame into every phase until the next one arrives.
    /// A non-finite or non-positive `pixels_per_point` prepares an empty frame.
    ///
    /// [`update_textures`]: EguiRasterizer::update_textures
    pub fn set_frame(&mut self, primitives: &[ClippedPrimitive], pixels_per_point: f32) {
        let versions = &self.versions;
        let cells = CellHashes::of_frame(primitives, pixels_per_point, |id| {
            versions.get(&id).copied().unwrap_or(0)
        });
        self.previous_cells = self.cells.replace(cells);
        self.batches.clear();
        self.items.clear();
        if !(pixels_per_point.is_finite() && pixels_per_point > 0.0) {
            self.warn(format!(
                "pixels_per_point {pixels_per_point} is not a positive number; nothing painted"
            ));
            return;
        }
        for primitive in primitives {
            let r = primitive.clip_rect;
            // As egui's GPU backends do: scale and round (clamped to the display when painting).
            let edge = |v: f32| {
                let p = mesh::round((v * pixels_per_point).clamp(-1e7, 1e7));
                if v.is_nan() { 0 } else { p }
            };
            let clip = PixelBox {
                x0: edge(r.min.x),
                y0: edge(r.min.y),
                x1: edge(r.max.x),
                y1: edge(r.max.y),
            };
            if clip.x0 >= clip.x1 || clip.y0 >= clip.y1 {
                continue;
            }
            match &primitive.primitive {
                Primitive::Mesh(m) => {
                    let Some(texture) = self.textures.get(&m.texture_id) else {
                        let id = m.texture_id;
                        self.warn(format!("mesh uses unknown texture {id:?}; skipped"));
                        continue;
                    };
                    self.corners.clear();
                    self.corners
                        .extend(m.vertices.iter().map(|v| corner(v, pixels_per_point)));
                    let start = self.items.len();
                    let result = prepare_mesh(
                        texture,
                        &m.vertices,
                        &self.corners,
                        &m.indices,
                        pixels_per_point,
                        &mut self.items,
                    );
                    self.batches.push(Batch {
                        texture: m.texture_id,
                        clip,
                        items: start..self.items.len(),
                    });
                    if let Err(message) = result {
                        self.warn(message);
                    }
                }
                Primitive::Callback(_) => {
                    self.warn("paint callbacks need a GPU backend; skipped".to_string());
                }
            }
        }
        self.hide_occluded();
    }

    /// How the frame given to [`set_frame`](EguiRasterizer::set_frame) is drawn: how many
    /// triangles took each fast path. For checking that a mesh producer's output reaches
    /// them (a tessellator's index order does not matter; its geometry does).
    pub fn frame_stats(&self) -> FrameStats {
        let mut stats = FrameStats::default();
        for item in &self.items {
            match item {
                Item::Triangle(..) => stats.triangles += 1,
                Item::Polygon(..) => stats.polygons += 1,
                Item::Quad(..) => stats.quads += 1,
            }
        }
        stats
    }

    /// The display rectangles where the frame given to the last
    /// [`set_frame`](EguiRasterizer::set_frame) differs from the one before it, for
    /// [`Compositor::damage`](crate::Compositor::damage): exact, since a rectangle whose
    /// triangles, clip and textures are all the same as last frame's shows the same pixels.
    /// The whole display for the first frame.
    pub fn frame_damage(&self, size: Size) -> Vec<crate::PixelRect> {
        match (&self.cells, &self.previous_cells) {
            (Some(cells), Some(previous)) => cells.changed_since(previous, size),
            _ => vec![crate::PixelRect::of_size(size)],
        }
    }

    /// Occlusion: where a later opaque fill (a window's or panel's background) surely
    /// overwrites a flat fill drawn before it (the window's shadow, a window further back),
    /// the earlier fill skips those pixels. What is shown does not change, since an opaque
    /// colour replaces whatever is under it; the blending is saved.
    fn hide_occluded(&mut self) {
        /// Occluders smaller than this (in display pixels) save less than they cost a row.
        const MIN_AREA: i64 = 1024;
        let area = |r: PixelBox| (r.x1 - r.x0).max(0) * (r.y1 - r.y0).max(0);
        let mut occluders = Vec::new();
        for batch in &self.batches {
            for i in batch.items.clone() {
                if let Item::Polygon(p, colour) = &self.items[i]
                    && colour[3] == 255
                    && let Some(r) = p.inscribed()
                    && area(intersect(r, batch.clip)) >= MIN_AREA
                {
                    occluders.push((i, intersect(r, batch.clip)));
                }
            }
        }
        if occluders.is_empty() {
            return;
        }
        for (i, item) in self.items.iter_mut().enumerate() {
            let Item::Polygon(p, _) = item else {
                continue;
            };
            let bounds = p.bounds();
            let mut overlaps: Vec<(i64, PixelBox)> = occluders
                .iter()
                .filter(|(j, _)| *j > i)
                .map(|&(_, r)| (area(intersect(r, bounds)), r))
                .filter(|&(a, _)| a >= MIN_AREA)
                .collect();
            // The largest overlaps first.
            overlaps.sort_by_key(|&(a, _)| std::cmp::Reverse(a));
            for (_, r) in overlaps {
                if !p.hide(r) {
                    break;
                }
            }
        }
    }

    /// Rasterizes the frame given to [`set_frame`](EguiRasterizer::set_frame) into the
    /// target's phase, at the phase's sample positions only.
    pub fn paint_frame(&mut self, target: &mut PhaseTarget) {
        let display = target.display_size();
        let region = target.clip();
        let grid = target.grid();
        let phase = target.phase();
        let stride = target.size().width() as usize;
        let dst = Strided::new(
            target.data_mut(),
            stride,
            i64::from(grid.n()),
            i64::from(phase.dx()),
            i64::from(phase.dy()),
        );
        self.rasterize(dst, display, region);
    }

    /// Rasterizes the frame given to [`set_frame`](EguiRasterizer::set_frame) at full
    /// resolution straight into `pixels`, `0x00RRGGBB` words in rows of `size.width()`, such
    /// as a softbuffer buffer: the full-resolution renderer on its own, without a phase image
    /// or a resolve. The frame is blended over what `pixels` holds, as over an opaque
    /// surface, so clear it first. The result is exactly what a [`Compositor`] with a
    /// 1 x 1 grid shows for the same frame over the same background.
    ///
    /// # Errors
    /// [`Error::BufferSize`] if `pixels` does not hold `size.area()` words; nothing is drawn.
    ///
    /// ```
    /// # #[cfg(feature = "egui")] {
    /// use frameless::{EguiRasterizer, Size};
    ///
    /// let ctx = egui::Context::default();
    /// let input = egui::RawInput {
    ///     screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(320.0, 200.0))),
    ///     ..Default::default()
    /// };
    /// let output = ctx.run_ui(input, |ui| {
    ///     egui::Frame::new().fill(egui::Color32::RED).show(ui, |ui| ui.label("Hello"));
    /// });
    /// let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
    ///
    /// let mut rasterizer = EguiRasterizer::new();
    /// rasterizer.update_textures(output.textures_delta);
    /// rasterizer.set_frame(&primitives, output.pixels_per_point);
    /// let size = Size::new(320, 200).unwrap();
    /// let mut buffer = vec![0u32; size.area()]; // black, as 0x00RRGGBB
    /// rasterizer.paint_frame_xrgb(&mut buffer, size).unwrap();
    /// assert_eq!(buffer[size.width() as usize + 1], 0x00ff_0000); // inside the red frame
    /// assert!(rasterizer.paint_frame_xrgb(&mut buffer[1..], size).is_err());
    /// # }
    /// ```
    ///
    /// [`Compositor`]: crate::Compositor
    pub fn paint_frame_xrgb(&mut self, pixels: &mut [u32], size: Size) -> Result<(), Error> {
        if pixels.len() != size.area() {
            return Err(Error::BufferSize {
                expected: size.area(),
                actual: pixels.len(),
            });
        }
        let dst = Strided::new(pixels, size.width() as usize, 1, 0, 0);
        self.rasterize(dst, size, crate::PixelRect::of_size(size));
        Ok(())
    }

    /// Only the pixels of `region` are drawn: the same samples as a whole frame, fewer of them.
    fn rasterize<P: Pixels + ?Sized>(
        &self,
        mut dst: Strided<'_, P>,
        display: Size,
        region: crate::PixelRect,
    ) {
        let (dw, dh) = (i64::from(display.width()), i64::from(display.height()));
        let (rx0, ry0) = (i64::from(region.x0), i64::from(region.y0));
        let (rx1, ry1) = (i64::from(region.x1).min(dw), i64::from(region.y1).min(dh));
        for batch in &self.batches {
            let clip = PixelBox {
                x0: batch.clip.x0.clamp(rx0, rx1.max(rx0)),
                y0: batch.clip.y0.clamp(ry0, ry1.max(ry0)),
                x1: batch.clip.x1.clamp(rx0, rx1.max(rx0)),
                y1: batch.clip.y1.clamp(ry0, ry1.max(ry0)),
            };
            if clip.x0 >= clip.x1 || clip.y0 >= clip.y1 {
                continue;
            }
            // None for a texture freed since set_frame (update_textures without set_frame):
            // its flat fills are still drawn, since fills before them may count on them to
            // cover what they skipped (see hide_occluded).
            let texture = self.textures.get(&batch.texture);
            for item in &self.items[batch.items.clone()] {
                match (item, texture) {
                    (Item::Polygon(p, colour), _) => p.fill(&mut dst, clip, *colour),
                    (Item::Triangle(t, s), Some(texture)) => {
                        if s.additive {
                            t.draw(&mut dst, clip, &Fragment::<true> { texture, s })
                        } else {
                            t.draw(&mut dst, clip, &Fragment::<false> { texture, s })
                        }
                    }
                    (Item::Quad(lo, hi, s), Some(texture)) => {
                        if s.additive {
                            let shade = QuadFragment::<true> { texture, s };
                            mesh::quad(&mut dst, *lo, *hi, clip, &shade)
                        } else {
                            let shade = QuadFragment::<false> { texture, s };
                            mesh::quad(&mut dst, *lo, *hi, clip, &shade)
                        }
                    }
                    (_, None) => {}
                }
            }
        }
    }
}

/// The pixels in both `a` and `b` (empty if they do not meet).
fn intersect(a: PixelBox, b: PixelBox) -> PixelBox {
    PixelBox {
        x0: a.x0.max(b.x0),
        y0: a.y0.max(b.y0),
        x1: a.x1.min(b.x1),
        y1: a.y1.min(b.y1),
    }
}

/// A vertex in display space.
#[derive(Clone, Copy, Debug)]
struct Corner {
    at: Fixed,
    colour: [f32; 4],
    uv: [f32; 2],
}

/// How to shade one triangle: interpolated colour times the texture.
#[derive(Clone, Copy, Debug)]
struct TriangleShading {
    filter: TextureFilter,
    colour: [[f32; 4]; 3],
    uv: [[f32; 2]; 3],
    /// The texel, when the texture coordinates are the same at every vertex.
    texel: Option<[u8; 4]>,
    /// Colour and texture coordinates are the same at every vertex.
    flat: Option<[u8; 4]>,
    /// With a constant texel: each channel as a plane `v0 + b dx + c dy` in display pixels
    /// from the first corner (a pure function of the pixel, so every grid computes the same
    /// value), already multiplied by the texel.
    plane: Option<Planes>,
    /// A vertex colour or a texel it samples is additive (a channel above alpha).
    additive: bool,
}

/// Per-channel colour planes about an origin (the triangle's first corner, so that thin
/// triangles with steep gradients keep their precision).
#[derive(Clone, Copy, Debug)]
struct Planes {
    origin: [f32; 2],
    /// Per channel: value at the origin, slope along x, slope along y (four lanes each, so
    /// that a pixel's four channels are computed side by side).
    at_origin: [f32; 4],
    along_x: [f32; 4],
    along_y: [f32; 4],
}

/// The plane through three corners' values, `[v0, b, c]` with value `v0 + b dx + c dy` at
/// offset `(dx, dy)` in display pixels from the first corner, or `None` for a degenerate
/// triangle.
fn plane(c: &[Corner; 3], value: impl Fn(&Corner) -> f64) -> Option<[f32; 3]> {
    let p = c.map(|k| (k.at.x as f64 / 256.0, k.at.y as f64 / 256.0, value(&k)));
    let (ux, uy, uv) = (p[1].0 - p[0].0, p[1].1 - p[0].1, p[1].2 - p[0].2);
    let (wx, wy, wv) = (p[2].0 - p[0].0, p[2].1 - p[0].1, p[2].2 - p[0].2);
    let det = ux * wy - uy * wx;
    if det == 0.0 {
        return None;
    }
    let b = (uv * wy - uy * wv) / det;
    let cc = (ux * wv - uv * wx) / det;
    Some([p[0].2 as f32, b as f32, cc as f32])
}

/// How to shade an axis-aligned quad: constant colour, texture coordinates linear in x and y.
#[derive(Clone, Copy, Debug)]
struct QuadShading {
    filter: TextureFilter,
    /// Colour at the low and high side of `axis` (both the same for a flat quad).
    colour: [[f32; 4]; 2],
    /// 0: colour varies along x; 1: along y.
    axis: usize,
    /// The colour, when it does not vary (a glyph): the texel is only multiplied by it.
    uniform: Option<[u32; 4]>,
    u: [f32; 2],
    v: [f32; 2],
    flat: Option<[u8; 4]>,
    /// The colour or a texel it samples is additive (a channel above alpha).
    additive: bool,
    /// When texels map one to one onto display pixels, aligned to the pixel grid (glyphs at
    /// integer scale), the texel under display pixel `(px, py)` is `(px + ox, py + oy)`: no
    /// filtering is needed and none is done.
    aligned: Option<(i64, i64)>,
}

/// One prepared piece of a mesh, in display space.
#[derive(Clone, Debug)]
enum Item {
    Triangle(mesh::Triangle, TriangleShading),
    /// A flat fan (egui's convex fills), as one polygon, with its colour.
    Polygon(Box<mesh::ConvexPolygon>, [u8; 4]),
    Quad(Fixed, Fixed, QuadShading),
}

/// What [`EguiRasterizer::frame_stats`] counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Triangles drawn one by one (the general path).
    pub triangles: usize,
    /// Flat convex fans drawn as one polygon each.
    pub polygons: usize,
    /// Axis-aligned rectangles (two triangles each): rectangles and glyphs.
    pub quads: usize,
}

/// A run of items that share a texture and a clip rectangle.
#[derive(Clone, Debug)]
struct Batch {
    texture: TextureId,
    /// Display pixels, not yet clamped to the display.
    clip: PixelBox,
    items: std::ops::Range<usize>,
}

/// Shades a triangle; `ADDITIVE` when its colours may have a channel above alpha.
struct Fragment<'t, const ADDITIVE: bool> {
    texture: &'t Texture,
    s: &'t TriangleShading,
}

impl<const ADDITIVE: bool> Shade for Fragment<'_, ADDITIVE> {
    const ADDITIVE: bool = ADDITIVE;

    fn flat(&self) -> Option<[u8; 4]> {
        self.s.flat
    }

    #[inline(always)]
    fn shade(&self, w: [f32; 3], px: i64, py: i64) -> [u8; 4] {
        let s = self.s;
        if let Some(planes) = &s.plane {
            let dx = px as f32 + 0.5 - planes.origin[0];
            let dy = py as f32 + 0.5 - planes.origin[1];
            let v: [f32; 4] = std::array::from_fn(|k| {
                let v = planes.at_origin[k] + planes.along_x[k] * dx + planes.along_y[k] * dy;
                v.clamp(0.0, 255.0)
            });
            return plain_unless::<ADDITIVE>(v.map(mesh::level_of));
        }
        let t = match s.texel {
            Some(t) => t,
            None => {
                let u = w[0] * s.uv[0][0] + w[1] * s.uv[1][0] + w[2] * s.uv[2][0];
                let v = w[0] * s.uv[0][1] + w[1] * s.uv[1][1] + w[2] * s.uv[2][1];
                self.texture.sample(u, v, s.filter)
            }
        };
        let colour = std::array::from_fn(|c| {
            to_level(w[0] * s.colour[0][c] + w[1] * s.colour[1][c] + w[2] * s.colour[2][c])
        });
        plain_unless::<ADDITIVE>(times_texel(colour, t))
    }
}

/// `colour`, made plain premultiplied unless the shader is additive: interpolation rounds
/// each channel on its own and can put one a level above alpha.
#[inline(always)]
fn plain_unless<const ADDITIVE: bool>(colour: [u8; 4]) -> [u8; 4] {
    if ADDITIVE {
        colour
    } else {
        mesh::premultiplied(colour)
    }
}

/// Shades an axis-aligned quad; `ADDITIVE` when its colours may have a channel above alpha.
struct QuadFragment<'t, const ADDITIVE: bool> {
    texture: &'t Texture,
    s: &'t QuadShading,
}

impl<const ADDITIVE: bool> Shade for QuadFragment<'_, ADDITIVE> {
    const ADDITIVE: bool = ADDITIVE;

    fn flat(&self) -> Option<[u8; 4]> {
        self.s.flat
    }

    /// Glyphs: texels one to one, one colour. Most of a glyph's box is empty, and its texels
    /// are read straight from the row without filtering.
    #[inline(always)]
    fn blend_quad_row<P: Pixels + ?Sized>(
        &self,
        dst: &mut P,
        run: std::ops::Range<usize>,
        px0: i64,
        n: i64,
        py: i64,
    ) -> bool {
        let (Some((ox, oy)), Some(colour)) = (self.s.aligned, self.s.uniform) else {
            return false;
        };
        let tex = self.texture;
        let start = (py + oy) as usize * tex.width + (px0 + ox) as usize;
        let texels = tex.texels[start..].iter().step_by(n as usize);
        for (i, &t) in run.zip(texels) {
            // (As one word: an array comparison here compiled to four.)
            if u32::from_ne_bytes(t) != 0 {
                // Plain premultiplied colour times plain texel stays plain.
                if ADDITIVE {
                    dst.blend_any(i, times_texel(colour, t));
                } else {
                    dst.blend(i, times_texel(colour, t));
                }
            }
        }
        true
    }

    #[inline(always)]
    fn shade(&self, w: [f32; 3], px: i64, py: i64) -> [u8; 4] {
        let s = self.s;
        let t = if let Some((ox, oy)) = s.aligned {
            self.texture.texels[(py + oy) as usize * self.texture.width + (px + ox) as usize]
        } else {
            let u = s.u[0] + (s.u[1] - s.u[0]) * w[0];
            let v = s.v[0] + (s.v[1] - s.v[0]) * w[1];
            self.texture.sample(u, v, s.filter)
        };
        if let Some(colour) = s.uniform {
            // A plain colour times a plain texel (bilinear sampling keeps texels plain).
            return times_texel(colour, t);
        }
        let f = w[s.axis];
        let colour = std::array::from_fn(|c| {
            to_level(s.colour[0][c] + (s.colour[1][c] - s.colour[0][c]) * f)
        });
        plain_unless::<ADDITIVE>(times_texel(colour, t))
    }
}

fn corner(v: &Vertex, ppp: f32) -> Option<Corner> {
    Some(Corner {
        at: Fixed::snap(v.pos.x * ppp, v.pos.y * ppp)?,
        colour: v.color.to_array().map(f32::from),
        uv: [v.uv.x, v.uv.y],
    })
}

fn modulate(colour: Color32, texel: [u8; 4]) -> [u8; 4] {
    times_texel(colour.to_array().map(u32::from), texel)
}

/// A colour (channels `0..=255`) times a texel. Channels above alpha stay: egui's additive
/// colours (see [`mesh::blend`]).
#[inline(always)]
fn times_texel(colour: [u32; 4], texel: [u8; 4]) -> [u8; 4] {
    std::array::from_fn(|c| mesh::mul_div_255(colour[c], u32::from(texel[c])) as u8)
}

/// An interpolated channel value rounded to a level `0..=255`.
#[inline(always)]
fn to_level(v: f32) -> u32 {
    ((v.max(0.0) + 0.5) as u32).min(255)
}

/// Which filter applies to a triangle: magnification when a texel covers more than a pixel.
fn filter_for(texture: &Texture, c: &[Corner; 3]) -> TextureFilter {
    let o = texture.options;
    if o.magnification == o.minification {
        return o.magnification;
    }
    let screen = ((c[1].at.x - c[0].at.x) as f32 * (c[2].at.y - c[0].at.y) as f32
        - (c[1].at.y - c[0].at.y) as f32 * (c[2].at.x - c[0].at.x) as f32)
        .abs()
        / 65536.0;
    let tex = ((c[1].uv[0] - c[0].uv[0]) * (c[2].uv[1] - c[0].uv[1])
        - (c[1].uv[1] - c[0].uv[1]) * (c[2].uv[0] - c[0].uv[0]))
        .abs()
        * (texture.width * texture.height) as f32;
    if tex > screen {
        o.minification
    } else {
        o.magnification
    }
}

/// If triangles `t` and `u` form an axis-aligned rectangle whose texture coordinates follow
/// the axes and whose colour is constant or varies along one axis, returns its low and high
/// corners and its colour.
/// A fan of at least three triangles starting at triangle `k`: the vertex they all share
/// (the apex) and the rim, each triangle adding one rim vertex next to the last, whatever the
/// order of indices inside each triangle and whichever winding (so that the same fills in
/// epaint 0.34's order `(rim_i, apex, rim_i+1)`, 0.37's `(apex, rim_i, rim_i+1)` or any
/// other take this path). Returns the polygon's vertices, apex first, and the triangle after
/// the fan.
fn fan_at(
    tri_at: &impl Fn(usize) -> Option<[usize; 3]>,
    k: usize,
    count: usize,
    flat_vertex: &impl Fn(usize) -> bool,
) -> Option<(Vec<usize>, usize)> {
    if k + 2 >= count {
        return None;
    }
    let (t0, t1, t2) = (tri_at(k)?, tri_at(k + 1)?, tri_at(k + 2)?);
    let distinct = |t: [usize; 3]| t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
    if !distinct(t0) || !distinct(t1) {
        return None;
    }
    let mut apexes = t0
        .iter()
        .copied()
        .filter(|v| t1.contains(v) && t2.contains(v));
    let (Some(apex), None) = (apexes.next(), apexes.next()) else {
        return None;
    };
    // The first rim vertex is the one the second triangle does not share.
    let first = t0.iter().copied().find(|v| *v != apex && !t1.contains(v))?;
    let second = t0.iter().copied().find(|v| *v != apex && *v != first)?;
    let mut rim = vec![apex, first, second];
    let mut end = k + 1;
    while end < count {
        let Some(next) = tri_at(end) else { break };
        let last = rim[rim.len() - 1];
        if !distinct(next) || !next.contains(&apex) || !next.contains(&last) {
            break;
        }
        let new = next.iter().copied().find(|v| *v != apex && *v != last)?;
        if rim.contains(&new) || !flat_vertex(new) {
            break;
        }
        rim.push(new);
        end += 1;
    }
    (end - k >= 3).then_some((rim, end))
}

fn as_quad(
    vs: &[Vertex],
    t: [usize; 3],
    u: [usize; 3],
    ppp: f32,
) -> Option<(Corner, Corner, QuadColour)> {
    let mut idx = [t[0], t[1], t[2], 0];
    let mut extra = u.iter().copied().filter(|i| !t.contains(i));
    let (Some(fourth), None) = (extra.next(), extra.next()) else {
        return None;
    };
    idx[3] = fourth;
    let v = idx.map(|i| vs[i]);
    let xs = v.map(|x| x.pos.x);
    let ys = v.map(|x| x.pos.y);
    let (x0, x1) = (
        xs.iter().copied().fold(f32::INFINITY, f32::min),
        xs.iter().copied().fold(f32::NEG_INFINITY, f32::max),
    );
    let (y0, y1) = (
        ys.iter().copied().fold(f32::INFINITY, f32::min),
        ys.iter().copied().fold(f32::NEG_INFINITY, f32::max),
    );
    if !(x0 < x1 && y0 < y1) {
        return None;
    }
    // Every corner of the rectangle exactly once, with u a function of x and v of y, and the
    // colour constant or a function of one axis (egui's feathering strips along an edge).
    let mut lo = None;
    let mut hi = None;
    let mut seen = 0u8;
    let mut u_at = [f32::NAN; 2];
    let mut v_at = [f32::NAN; 2];
    let (mut along_x, mut along_y) = (true, true);
    let mut colour_at = [[None::<Color32>; 2]; 2];
    for x in &v {
        let cx = if x.pos.x == x0 {
            0
        } else if x.pos.x == x1 {
            1
        } else {
            return None;
        };
        let cy = if x.pos.y == y0 {
            0
        } else if x.pos.y == y1 {
            1
        } else {
            return None;
        };
        seen |= 1 << (cx + 2 * cy);
        colour_at[cx][cy] = Some(x.color);
        for (slot, value) in [(&mut u_at[cx], x.uv.x), (&mut v_at[cy], x.uv.y)] {
            if slot.is_nan() {
                *slot = value;
            } else if *slot != value {
                return None;
            }
        }
        if cx == 0 && cy == 0 {
            lo = Some(*x);
        }
        if cx == 1 && cy == 1 {
            hi = Some(*x);
        }
    }
    if seen != 0b1111 {
        return None;
    }
    for (c, column) in colour_at.iter().enumerate() {
        along_x &= column[0] == column[1];
        along_y &= colour_at[0][c] == colour_at[1][c];
    }
    let corner_colour = |cx: usize, cy: usize| colour_at[cx][cy].expect("all four corners seen");
    let colour = if along_x && along_y {
        QuadColour::Flat(corner_colour(0, 0))
    } else if along_x {
        QuadColour::AlongX([corner_colour(0, 0), corner_colour(1, 0)])
    } else if along_y {
        QuadColour::AlongY([corner_colour(0, 0), corner_colour(0, 1)])
    } else {
        return None;
    };
    // The two triangles must split the rectangle along a diagonal: the vertices they share
    // are opposite corners. (Sharing a side, they would overlap.)
    let mut shared = u.iter().filter(|i| t.contains(i)).map(|&i| vs[i].pos);
    let (Some(p), Some(q)) = (shared.next(), shared.next()) else {
        return None;
    };
    if p.x == q.x || p.y == q.y {
        return None;
    }
    Some((corner(&lo?, ppp)?, corner(&hi?, ppp)?, colour))
}

/// A quad's colour: constant, or linear along one axis.
#[derive(Clone, Copy, Debug)]
enum QuadColour {
    Flat(Color32),
    AlongX([Color32; 2]),
    AlongY([Color32; 2]),
}

/// The texel offset of a quad whose texels map one to one onto whole display pixels, or
/// `None`. Tolerance 1/1024 of a texel: bilinear weights are quantized to 1/256, so within it
/// filtering would return the texel itself.
fn aligned_texels(texture: &Texture, lo: &Corner, hi: &Corner) -> Option<(i64, i64)> {
    const ONE: f32 = 256.0;
    let axis = |p0: i64, p1: i64, t0: f32, t1: f32, size: usize| -> Option<i64> {
        let (p0, p1) = (p0 as f32 / ONE, p1 as f32 / ONE);
        let (t0, t1) = (t0 * size as f32, t1 * size as f32);
        let near = |a: f32, b: f32| (a - b).abs() < 1.0 / 1024.0;
        // One texel per pixel, and the quad's corners on whole pixels and whole texels.
        if !(near(t1 - t0, p1 - p0) && near(p0, p0.round()) && near(t0, t0.round())) {
            return None;
        }
        let offset = t0.round() as i64 - p0.round() as i64;
        // Every texel read stays inside the texture.
        let first = p0.round() as i64 + offset;
        let last = p1.round() as i64 - 1 + offset;
        (first >= 0 && last < size as i64).then_some(offset)
    };
    Some((
        axis(lo.at.x, hi.at.x, lo.uv[0], hi.uv[0], texture.width)?,
        axis(lo.at.y, hi.at.y, lo.uv[1], hi.uv[1], texture.height)?,
    ))
}

/// Turns a mesh into items: quads where two triangles make an axis-aligned rectangle,
/// triangles otherwise, with everything that does not depend on the phase worked out once.
fn prepare_mesh(
    texture: &Texture,
    vs: &[Vertex],
    corners: &[Option<Corner>],
    indices: &[u32],
    ppp: f32,
    out: &mut Vec<Item>,
) -> Result<(), String> {
    if !indices.len().is_multiple_of(3) {
        return Err(format!(
            "mesh has {} indices, not a multiple of 3; the rest skipped",
            indices.len()
        ));
    }
    let mut problem = None;
    let tri_at = |k: usize| -> Option<[usize; 3]> {
        let t = [indices[3 * k], indices[3 * k + 1], indices[3 * k + 2]].map(|i| i as usize);
        t.iter().all(|&i| i < vs.len()).then_some(t)
    };
    // Most triangles use the white texel: sample each distinct coordinate once.
    let mut last_texel: Option<([f32; 2], TextureFilter, [u8; 4])> = None;
    let mut sample = |uv: [f32; 2], filter: TextureFilter| match last_texel {
        Some((at, f, t)) if at == uv && f == filter => t,
        _ => {
            let t = texture.sample(uv[0], uv[1], filter);
            last_texel = Some((uv, filter, t));
            t
        }
    };
    let count = indices.len() / 3;
    let mut k = 0;
    while k < count {
        let Some(t) = tri_at(k) else {
            problem = Some(format!(
                "mesh index out of range (of {} vertices); triangle skipped",
                vs.len()
            ));
            k += 1;
            continue;
        };
        // Fast path: two triangles that make an axis-aligned rectangle.
        if k + 1 < count
            && let Some(u) = tri_at(k + 1)
            && let Some((lo, hi, colour)) = as_quad(vs, t, u, ppp)
        {
            let filter = filter_for(
                texture,
                &[
                    lo,
                    hi,
                    Corner {
                        at: Fixed {
                            x: lo.at.x,
                            y: hi.at.y,
                        },
                        ..lo
                    },
                ],
            );
            let (ends, axis) = match colour {
                QuadColour::Flat(c) => ([c, c], 0),
                QuadColour::AlongX(c) => (c, 0),
                QuadColour::AlongY(c) => (c, 1),
            };
            let flat = match colour {
                QuadColour::Flat(c) if lo.uv == hi.uv => Some(modulate(c, sample(lo.uv, filter))),
                _ => None,
            };
            let shading = QuadShading {
                filter,
                colour: ends.map(|c| c.to_array().map(f32::from)),
                axis,
                uniform: match colour {
                    QuadColour::Flat(c) => Some(c.to_array().map(u32::from)),
                    _ => None,
                },
                u: [lo.uv[0], hi.uv[0]],
                v: [lo.uv[1], hi.uv[1]],
                flat,
                additive: texture.additive
                    || ends.iter().any(|c| !mesh::is_premultiplied(c.to_array())),
                aligned: aligned_texels(texture, &lo, &hi),
            };
            out.push(Item::Quad(lo.at, hi.at, shading));
            k += 2;
            continue;
        }
        // Fast path: a flat fan [apex, r_i, r_i+1], [apex, r_i+1, r_i+2], ... (egui's convex
        // fills) drawn as one convex polygon.
        // (Texture coordinates compared as plain floats: epaint's `Pos2` equality asserts,
        // in debug builds, that neither is NaN.)
        let uv = |i: usize| [vs[i].uv.x, vs[i].uv.y];
        let flat_vertex = |i: usize| vs[i].color == vs[t[0]].color && uv(i) == uv(t[0]);
        if t.iter().all(|&i| flat_vertex(i))
            && let Some((rim, end)) = fan_at(&tri_at, k, count, &flat_vertex)
            && let Some(points) = rim
                .iter()
                .map(|&i| corners[i].map(|c| c.at))
                .collect::<Option<Vec<_>>>()
            && let Some(polygon) = mesh::ConvexPolygon::new(&points)
        {
            let uv = [vs[rim[0]].uv.x, vs[rim[0]].uv.y];
            let colour = modulate(vs[rim[0]].color, sample(uv, texture.options.magnification));
            out.push(Item::Polygon(Box::new(polygon), colour));
            k = end;
            continue;
        }
        let (Some(c0), Some(c1), Some(c2)) = (corners[t[0]], corners[t[1]], corners[t[2]]) else {
            problem = Some(
                "mesh vertex position is not finite or beyond ±2^21 pixels; triangle skipped"
                    .into(),
            );
            k += 1;
            continue;
        };
        let c = [c0, c1, c2];
        let same_uv = c[1].uv == c[0].uv && c[2].uv == c[0].uv;
        let same_colour = c[1].colour == c[0].colour && c[2].colour == c[0].colour;
        let filter = filter_for(texture, &c);
        let texel = same_uv.then(|| sample(c[0].uv, filter));
        let flat = texel
            .filter(|_| same_colour)
            .map(|texel| modulate(vs[t[0]].color, texel));
        // A constant texel scales the colour: fold it into per-channel planes.
        let plane = match (texel, flat) {
            (Some(t), None) => {
                let channel = |k: usize| {
                    plane(&c, |corner| {
                        f64::from(corner.colour[k]) * f64::from(t[k]) / 255.0
                    })
                };
                match (channel(0), channel(1), channel(2), channel(3)) {
                    (Some(r), Some(g), Some(b), Some(a)) => {
                        let ch = [r, g, b, a];
                        Some(Planes {
                            origin: [c[0].at.x as f32 / 256.0, c[0].at.y as f32 / 256.0],
                            at_origin: ch.map(|p| p[0]),
                            along_x: ch.map(|p| p[1]),
                            along_y: ch.map(|p| p[2]),
                        })
                    }
                    _ => None,
                }
            }
            _ => None,
        };
        let additive = t
            .iter()
            .any(|&i| !mesh::is_premultiplied(vs[i].color.to_array()))
            || texel.map_or(texture.additive, |t| !mesh::is_premultiplied(t));
        let shading = TriangleShading {
            filter,
            colour: [c[0].colour, c[1].colour, c[2].colour],
            uv: [c[0].uv, c[1].uv, c[2].uv],
            texel,
            flat,
            plane,
            additive,
        };
        if let Some(triangle) = mesh::Triangle::new([c[0].at, c[1].at, c[2].at]) {
            out.push(Item::Triangle(triangle, shading));
        }
        k += 1;
    }
    problem.map_or(Ok(()), Err)
}

/// The rasterizer paints the frame given to [`set_frame`](EguiRasterizer::set_frame), and
/// converges exactly: it samples the display pixel centres of each phase, so nothing it
/// paints needs refining. Tick with `compositor.tick_with(&mut rasterizer)`.
impl crate::Painter for EguiRasterizer {
    fn paint(&mut self, target: &mut PhaseTarget) {
        self.paint_frame(target);
    }

    fn converges_exactly(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Grid;
    use epaint::{ColorImage, ImageDelta, Mesh, Pos2, Rect, pos2};
    use proptest::prelude::*;

    /// A convex fill as egui emits one: a fan `(0, i, i + 1)` over the rim of an ellipse.
    fn ellipse(cx: f32, cy: f32, rx: f32, ry: f32, k: usize, colour: Color32) -> Mesh {
        let mut mesh = Mesh::default();
        for i in 0..k {
            let a = i as f32 * std::f32::consts::TAU / k as f32;
            mesh.colored_vertex(pos2(cx + rx * a.cos(), cy + ry * a.sin()), colour);
        }
        for i in 1..k as u32 - 1 {
            mesh.add_triangle(0, i, i + 1);
        }
        mesh
    }

    /// Every phase of `n` painted into one display-sized RGBA image.
    fn render(r: &EguiRasterizer, size: Size, n: u32) -> Vec<u8> {
        let grid = Grid::new(n).unwrap();
        let (w, h) = (size.width() as usize, size.height() as usize);
        let mut out = vec![0u8; w * h * 4];
        for k in 0..grid.phase_count() {
            let phase = grid.phase(k);
            let mut t = PhaseTarget::new(size, grid);
            t.set_phase(0, phase);
            t.clear([9, 9, 9, 255]);
            let pw = t.size().width() as usize;
            r.rasterize(
                Strided::new(
                    t.data_mut(),
                    pw,
                    i64::from(n),
                    i64::from(phase.dx()),
                    i64::from(phase.dy()),
                ),
                size,
                crate::PixelRect::of_size(size),
            );
            for (i, px) in t.data().chunks_exact(4).enumerate() {
                let (x, y) = (
                    (i % pw) * n as usize + phase.dx() as usize,
                    (i / pw) * n as usize + phase.dy() as usize,
                );
                if x < w && y < h {
                    out[(y * w + x) * 4..(y * w + x) * 4 + 4].copy_from_slice(px);
                }
            }
        }
        out
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Skipping what a later opaque fill overwrites never changes the image: random
        /// overlapping fills, opaque and translucent, some clipped, at every grid.
        #[test]
        fn occlusion_changes_nothing_that_is_shown(
            shapes in prop::collection::vec(
                (0.0f32..96.0, 0.0f32..64.0, 4.0f32..60.0, 4.0f32..40.0, 5usize..24,
                 any::<[u8; 3]>(), prop::sample::select(vec![255u8, 255, 255, 200, 96, 1]),
                 prop::option::of((0.0f32..96.0, 0.0f32..64.0, 10.0f32..96.0, 10.0f32..64.0))),
                1..10,
            ),
            n in 1u32..=4,
        ) {
            let size = Size::new(96, 64).unwrap();
            let mut r = EguiRasterizer::new();
            let mut delta = TexturesDelta::default();
            let white = ColorImage::new([1, 1], vec![Color32::WHITE]);
            delta.set.insert(TextureId::Managed(0), [ImageDelta::full(white, TextureOptions::LINEAR)].into());
            r.update_textures(delta);
            let primitives: Vec<ClippedPrimitive> = shapes
                .iter()
                .map(|&(cx, cy, rx, ry, k, [red, g, b], a, clip)| {
                    let colour = Color32::from_rgba_premultiplied(red.min(a), g.min(a), b.min(a), a);
                    let clip_rect = clip.map_or(
                        Rect::from_min_max(Pos2::ZERO, pos2(96.0, 64.0)),
                        |(x, y, w, h)| Rect::from_min_size(pos2(x, y), epaint::vec2(w, h)),
                    );
                    ClippedPrimitive {
                        clip_rect,
                        primitive: Primitive::Mesh(ellipse(cx, cy, rx, ry, k, colour)),
                    }
                })
                .collect();
            r.set_frame(&primitives, 1.0);
            let with_occlusion = render(&r, size, n);
            let mut hid = 0;
            for item in &mut r.items {
                if let Item::Polygon(p, _) = item {
                    hid += usize::from(p.inscribed().is_some());
                    p.unhide();
                }
            }
            let everything = render(&r, size, n);
            let differing = with_occlusion
                .chunks_exact(4)
                .zip(everything.chunks_exact(4))
                .filter(|(a, b)| a != b)
                .count();
            prop_assert_eq!(differing, 0, "{} polygons, n = {}", hid, n);
        }
    }
}
