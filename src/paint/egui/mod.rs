//! The egui painter path: a strided software rasterizer for epaint's meshes and textures.

mod damage;
mod draw;
mod occlusion;
mod prepare;
mod reuse;
mod shading;
mod textures;

use std::collections::{HashMap, HashSet};

use epaint::textures::{TextureFilter, TextureOptions, TextureWrapMode, TexturesDelta};
use epaint::{ClippedPrimitive, Color32, ImageData, Mesh, Primitive, TextureId, Vertex};

use crate::error::Error;
use crate::geometry::Size;
use crate::raster::{self as mesh, Fixed, Permuted, PixelBox, Pixels, Shade, Strided};
use crate::target::PhaseTarget;
use damage::CellHashes;
use prepare::*;
use reuse::*;
use shading::*;
use textures::*;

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
    /// The prepared frame, a batch a mesh.
    batches: Vec<Batch>,
    /// Display pixels that an opaque flat fill of the prepared frame surely covers (within
    /// its clip): what was under them is never shown (see `hide_occluded`).
    opaque: Vec<PixelBox>,
    /// The prepared frame's estimated row costs (see `row_costs`), worked out by the first
    /// paint in bands that needs them, for the display size held (`None` until then).
    row_costs: std::sync::Mutex<(Option<Size>, std::sync::Arc<Vec<i64>>)>,
    /// Every mesh is prepared anew, and no copy of the last frame's meshes is kept (see
    /// `reuse`).
    always_prepare: bool,
    /// How many batches of the prepared frame came from the frame before, how many of
    /// those came moved, and how many meshes were prepared anew in part.
    reused: usize,
    moved: usize,
    in_part: usize,
    /// Under the randomized grid, the regular phase is sampled and scattered (see
    /// `set_exact_random_grid`).
    scattered_random_grid: bool,
    /// The version of each texture's contents, bumped by every change.
    versions: HashMap<TextureId, u64>,
    /// The damage cells of the frame given to `set_frame`, and of the one before.
    cells: Option<CellHashes>,
    previous_cells: Option<CellHashes>,
    /// Frames whose cells were worked out: what a moved batch adds to its cells, new in
    /// every frame.
    frames_hashed: u64,
    /// `frame_damage` has been called: `set_frame` works out the cells.
    damage_wanted: bool,
    /// What a frame works with, kept from frame to frame so that a warm frame allocates
    /// nothing.
    scratch: Scratch,
}

/// The mesh of a primitive that [`EguiRasterizer::set_frame`] took as one.
fn mesh_of(primitive: &ClippedPrimitive) -> &Mesh {
    match &primitive.primitive {
        Primitive::Mesh(m) => m,
        Primitive::Callback(_) => unreachable!("only meshes become jobs"),
    }
}

/// A mesh of the frame being set: its primitive, its clip in display pixels, its texture's
/// version, and the batch it is prepared into (`fresh`) or kept from the last frame.
#[derive(Debug)]
struct Job {
    primitive: usize,
    clip: PixelBox,
    version: u64,
    fresh: bool,
    /// Prepared keeping the items of its unchanged part (see `Batch::prepare`).
    in_part: bool,
    batch: Option<Batch>,
}

/// The rasterizer's scratch, kept from frame to frame.
#[derive(Debug, Default)]
struct Scratch {
    /// The last frame's batches, while the new frame's meshes take them.
    previous: Previous,
    /// The new frame's meshes, while they are prepared.
    jobs: Vec<Job>,
    /// Opaque fills that hide what is drawn before them (see `hide_occluded`), with their
    /// items' places, and one item's overlaps with them.
    occluders: Vec<(usize, PixelBox)>,
    overlaps: Vec<(i64, PixelBox)>,
    /// The last damage `frame_damage` gave.
    damage: Vec<crate::PixelRect>,
}

impl EguiRasterizer {
    /// A rasterizer with no textures.
    pub fn new() -> EguiRasterizer {
        EguiRasterizer::default()
    }

    /// Whether [`set_frame`](EguiRasterizer::set_frame) reuses the preparation of a mesh
    /// that came, the same, in the frame before (its vertices, indices, texture contents and
    /// scale all unchanged; egui emits a mesh per layer and clip, so the windows and panels
    /// that did not change), or moved by whole display pixels (the same indices, colours,
    /// texture coordinates and texture, every position moved by one offset that is whole
    /// display pixels at this scale: a dragged window, a scrolled list; its preparation is
    /// moved with it): on by default. The image is the same either way. Off, every
    /// mesh is prepared anew, and no copy of the last frame's meshes (24 bytes a vertex and
    /// 4 an index) is kept to compare against.
    pub fn set_reuse(&mut self, on: bool) {
        self.always_prepare = !on;
        if !on {
            for batch in &mut self.batches {
                batch.source.vertices = Vec::new();
                batch.source.indices = Vec::new();
            }
        }
    }

    /// Under the randomized grid, whether each phase pixel is shaded where the resolve puts
    /// it, each block's own permuted pixel: on by default, and exact, so nothing needs
    /// refining. Off, the regular phase is shaded and the resolve scatters it, as the paper
    /// does (and as a tiny-skia painter is): each pixel then shows a sample from within its
    /// `n x n` block until the display is refined, and a tick costs about what the regular
    /// grid's does instead of about twice (measured in the README). The other grids are not
    /// affected.
    pub fn set_exact_random_grid(&mut self, on: bool) {
        self.scattered_random_grid = !on;
    }

    /// Number of textures held.
    pub fn texture_count(&self) -> usize {
        self.textures.len()
    }

    fn warn(&mut self, message: &str) {
        // Once per distinct message: a bad mesh repeats every tick.
        if self.warned.len() < 1024 && !self.warned.contains(message) {
            self.warned.insert(message.to_string());
            log::warn!("{message}");
        }
    }

    /// Paints `primitives` (positions in points) into the target's phase: [`set_frame`]
    /// and [`paint_frame`] in one call. `pixels_per_point` scales points to display pixels.
    /// (Named apart from [`PhasePainter::paint`](crate::PhasePainter::paint), which paints
    /// the frame already set.)
    ///
    /// [`set_frame`]: EguiRasterizer::set_frame
    /// [`paint_frame`]: EguiRasterizer::paint_frame
    pub fn paint_primitives(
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
        self.row_costs
            .get_mut()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .0 = None;
        // The last frame's batches, for the meshes of this one to take (the vectors are
        // kept from frame to frame, so a warm frame allocates nothing).
        let previous = &mut self.scratch.previous;
        previous.refill(&mut self.batches);
        (self.reused, self.moved, self.in_part) = (0, 0, 0);
        if !(pixels_per_point.is_finite() && pixels_per_point > 0.0) {
            self.warn(&format!(
                "pixels_per_point {pixels_per_point} is not a positive number; nothing painted"
            ));
            self.hash_cells();
            return;
        }
        // First what each primitive needs (a batch of the last frame's, or preparing), so
        // that the batches no mesh takes are known before any is prepared anew.
        let mut jobs = std::mem::take(&mut self.scratch.jobs);
        jobs.clear();
        for (at, primitive) in primitives.iter().enumerate() {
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
                    if !self.textures.contains_key(&m.texture_id) {
                        let id = m.texture_id;
                        self.warn(&format!("mesh uses unknown texture {id:?}; skipped"));
                        continue;
                    }
                    let version = self.versions.get(&m.texture_id).copied().unwrap_or(0);
                    let taken = (!self.always_prepare)
                        .then(|| self.scratch.previous.take(m, version, pixels_per_point))
                        .flatten();
                    self.moved += usize::from(taken.as_ref().is_some_and(|t| t.moved.is_some()));
                    jobs.push(Job {
                        primitive: at,
                        clip,
                        version,
                        fresh: taken.is_none(),
                        in_part: false,
                        batch: taken.map(|t| t.batch),
                    });
                }
                Primitive::Callback(_) => {
                    self.warn("paint callbacks need a GPU backend; skipped");
                }
            }
        }
        // Every mesh not reused gets a batch to be prepared into (a spare one, for its
        // allocation: the first left of the last frame's, so that a frame like the last one
        // gets each mesh the batch its place held), and then all of them are prepared at
        // once: each on its own.
        for job in jobs.iter_mut().filter(|job| job.batch.is_none()) {
            let texture = mesh_of(&primitives[job.primitive]).texture_id;
            job.batch = Some(
                self.scratch
                    .previous
                    .spare()
                    .unwrap_or_else(|| Batch::new(texture)),
            );
        }
        let (textures, keep) = (&self.textures, !self.always_prepare);
        // The meshes to prepare, the dearest first, each on the thread that prepared it the
        // frame before (the same place's batch), with each thread's own scratch.
        crate::bands::for_each_costliest_first(
            jobs.iter_mut().filter(|job| job.fresh),
            |job| mesh_of(&primitives[job.primitive]).indices.len() as u64,
            |job| {
                thread_local! {
                    /// A thread's scratch for preparing meshes, kept from mesh to mesh.
                    static SCRATCH: std::cell::RefCell<prepare::MeshScratch> =
                        std::cell::RefCell::new(prepare::MeshScratch::default());
                }
                let m = mesh_of(&primitives[job.primitive]);
                let batch = job.batch.as_mut().expect("every job has a batch");
                job.in_part = SCRATCH.with_borrow_mut(|scratch| {
                    batch.prepare(
                        &textures[&m.texture_id],
                        m,
                        (job.version, pixels_per_point, keep),
                        scratch,
                    )
                });
                // What is known of its items (a reused batch keeps its own).
                batch.index_items();
            },
        );
        for job in jobs.drain(..) {
            self.reused += usize::from(!job.fresh);
            self.in_part += usize::from(job.in_part);
            let mut batch = job.batch.expect("every job has a batch");
            if let Some(problem) = batch.source.problem.take() {
                self.warn(&problem);
                batch.source.problem = Some(problem);
            }
            batch.clip = job.clip;
            self.batches.push(batch);
        }
        self.scratch.jobs = jobs;
        self.hide_occluded();
        self.hash_cells();
    }

    /// The damage cells of the frame just prepared, from its batches' keys, once
    /// [`frame_damage`](EguiRasterizer::frame_damage) has been called. The last frame's
    /// become the previous ones, and the new ones are worked out in the allocation of the
    /// ones before.
    fn hash_cells(&mut self) {
        if self.damage_wanted {
            std::mem::swap(&mut self.cells, &mut self.previous_cells);
            let versions = &self.versions;
            self.frames_hashed += 1;
            self.cells
                .get_or_insert_with(CellHashes::default)
                .hash_batches(
                    &mut self.batches,
                    |id| versions.get(&id).copied().unwrap_or(0),
                    self.frames_hashed,
                );
        } else {
            self.previous_cells = self.cells.take();
        }
    }

    /// What the rasterizer can do as a painter: [`Capabilities::STRIDED`](crate::Capabilities::STRIDED),
    /// without sampling where resolved once made to scatter the randomized grid
    /// ([`set_exact_random_grid(false)`](EguiRasterizer::set_exact_random_grid)).
    pub fn capabilities(&self) -> crate::Capabilities {
        let mut caps = crate::Capabilities::STRIDED;
        caps.samples_where_resolved = !self.scattered_random_grid;
        caps
    }

    /// How the frame given to [`set_frame`](EguiRasterizer::set_frame) is drawn: how many
    /// triangles took each fast path, and how many meshes were kept from the frame before. For checking that a mesh producer's output reaches
    /// them (a tessellator's index order does not matter; its geometry does).
    pub fn frame_stats(&self) -> FrameStats {
        let mut stats = FrameStats {
            meshes: self.batches.len(),
            meshes_reused: self.reused,
            meshes_moved: self.moved,
            meshes_in_part: self.in_part,
            ..FrameStats::default()
        };
        for item in self.batches.iter().flat_map(|b| &b.items) {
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
    ///
    /// The cells are worked out in [`set_frame`](EguiRasterizer::set_frame) only once this
    /// has been called, so the first two frames after the first call are the whole display
    /// too. (The per-triangle keys they are made from are kept with every mesh prepared,
    /// asked for or not: a mesh kept from before the first call must have them.)
    pub fn frame_damage(&mut self, size: Size) -> &[crate::PixelRect] {
        self.damage_wanted = true;
        let out = &mut self.scratch.damage;
        out.clear();
        match (&self.cells, &self.previous_cells) {
            (Some(cells), Some(previous)) => cells.changed_since(previous, size, out),
            _ => out.push(crate::PixelRect::of_size(size)),
        }
        out
    }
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
    /// The frame's meshes.
    pub meshes: usize,
    /// The meshes that were the same as one of the frame before's, or the same moved by
    /// whole display pixels, and kept its preparation (see
    /// [`set_reuse`](EguiRasterizer::set_reuse)).
    pub meshes_reused: usize,
    /// Of those, the meshes that came moved (their preparation moved with them).
    pub meshes_moved: usize,
    /// The meshes prepared anew in part: the mesh the same place held in the frame before
    /// with a part changed (a label's text in a window), whose unchanged triangles kept what
    /// was made of them.
    pub meshes_in_part: usize,
}

/// The rasterizer paints the frame given to [`set_frame`](EguiRasterizer::set_frame), and
/// converges exactly: it samples the display pixel centres of each phase, so nothing it
/// paints needs refining. Tick with `compositor.tick_with(&mut rasterizer)`.
impl crate::PhasePainter for EguiRasterizer {
    fn paint(&mut self, target: &mut PhaseTarget) {
        self.paint_frame(target);
    }

    fn paint_over(&mut self, target: &mut PhaseTarget, background: [u8; 4]) {
        self.paint_phase(target, Some(background));
    }

    fn capabilities(&self) -> crate::Capabilities {
        EguiRasterizer::capabilities(self)
    }

    fn paint_xrgb(
        &mut self,
        pixels: &mut [u32],
        size: Size,
        grid: crate::Grid,
        phase: crate::Phase,
        region: crate::PixelRect,
        background: [u8; 4],
    ) {
        let word = Some(crate::pixel::rgba_to_xrgb(background));
        let lattice = crate::grid::Lattice::new(grid, phase);
        if let Err(e) = self.paint_xrgb_phase_bands(pixels, size, lattice, region, word) {
            log::warn!("a paint straight into the display was skipped: {e}");
        }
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

    /// A fill of random shape: centre, radii, sides, colour, alpha and clip (the 96 x 64
    /// display without one).
    type Fill = (
        f32,
        f32,
        f32,
        f32,
        usize,
        [u8; 3],
        u8,
        Option<(f32, f32, f32, f32)>,
    );

    /// The fills as egui's primitives, each an ellipse or a rectangle.
    fn fills(shapes: &[Fill]) -> Vec<ClippedPrimitive> {
        shapes
            .iter()
            .map(|&(cx, cy, rx, ry, k, [red, g, b], a, clip)| {
                let colour = Color32::from_rgba_premultiplied(red.min(a), g.min(a), b.min(a), a);
                let clip_rect = clip.map_or(
                    Rect::from_min_max(Pos2::ZERO, pos2(96.0, 64.0)),
                    |(x, y, w, h)| Rect::from_min_size(pos2(x, y), epaint::vec2(w, h)),
                );
                ClippedPrimitive {
                    clip_rect,
                    primitive: Primitive::Mesh(ellipse_or_rect(cx, cy, rx, ry, k, colour)),
                }
            })
            .collect()
    }

    /// A third of the time (by `k`) an axis-aligned rectangle of the ellipse's bounds, which
    /// is prepared as a quad; else the ellipse.
    fn ellipse_or_rect(cx: f32, cy: f32, rx: f32, ry: f32, k: usize, colour: Color32) -> Mesh {
        if !k.is_multiple_of(3) {
            return ellipse(cx, cy, rx, ry, k, colour);
        }
        let mut mesh = Mesh::default();
        let rect = Rect::from_center_size(pos2(cx, cy), epaint::vec2(2.0 * rx, 2.0 * ry));
        mesh.add_colored_rect(rect, colour);
        mesh
    }

    /// Each polygon's hidden rectangles, in drawing order.
    fn hidden(batches: &[Batch]) -> Vec<Vec<PixelBox>> {
        (batches.iter().flat_map(|b| &b.items))
            .filter_map(|item| match item {
                Item::Polygon(p, _) => Some(p.hidden().to_vec()),
                _ => None,
            })
            .collect()
    }

    /// Occlusion as it was worked out before each batch kept an index of its opaque items
    /// and polygons: every item of every batch scanned, in drawing order (what an item
    /// covers is `Item::opaque_cover` in both). Returns the occluders' rectangles.
    fn hide_by_scan(batches: &mut [Batch]) -> Vec<PixelBox> {
        const MIN_AREA: i64 = 1024;
        let mut occluders = Vec::new();
        let items = batches.iter_mut().flat_map(|b| {
            let clip = b.clip;
            b.items.iter_mut().map(move |item| (clip, item))
        });
        for (i, (clip, item)) in items.enumerate() {
            if let Item::Polygon(p, _) = item {
                p.unhide();
            }
            if let Some(r) = item.opaque_cover()
                && r.intersect(clip).area() >= MIN_AREA
            {
                occluders.push((i, r.intersect(clip)));
            }
        }
        let items = batches.iter_mut().flat_map(|b| &mut b.items);
        for (i, item) in items.enumerate() {
            let Item::Polygon(p, _) = item else {
                continue;
            };
            let bounds = p.bounds();
            let mut overlaps: Vec<(i64, PixelBox)> = (occluders.iter())
                .filter(|(j, _)| *j > i)
                .map(|&(_, r)| (r.intersect(bounds).area(), r))
                .filter(|&(a, _)| a >= MIN_AREA)
                .collect();
            overlaps.sort_by_key(|&(a, _)| std::cmp::Reverse(a));
            for &(_, r) in &overlaps {
                if !p.hide(r) {
                    break;
                }
            }
        }
        occluders.into_iter().map(|(_, r)| r).collect()
    }

    #[test]
    fn a_moved_fan_under_a_kept_panel_hides_what_a_scan_hides() {
        // An opaque fan (hidden in part by the panel over it) moved by whole pixels while
        // the panel stays: the fan's batch comes moved, the panel's kept, and the index
        // of each gives what scanning every item gives.
        let fan = |cx: f32| (cx, 30.0, 30.0, 25.0, 16, [200, 40, 40], 255, None);
        let panel = (60.0, 32.0, 30.0, 30.0, 3, [20, 20, 90], 255, None);
        let mut r = with_white_texture();
        for (frame, cx) in [30.0, 30.0, 33.0, 36.0].into_iter().enumerate() {
            r.set_frame(&fills(&[fan(cx), panel]), 1.0);
            let stats = r.frame_stats();
            let moved = usize::from(frame >= 2);
            assert_eq!(
                (stats.meshes_reused, stats.meshes_moved),
                (2 * usize::from(frame > 0), moved)
            );
            let found = (r.opaque.clone(), hidden(&r.batches));
            let mut batches = r.batches.clone();
            let scanned = hide_by_scan(&mut batches);
            assert_eq!(found, (scanned, hidden(&batches)), "frame {frame}");
            assert!(
                !found.1[0].is_empty(),
                "frame {frame}: the panel hides nothing of the fan"
            );
        }
    }

    #[test]
    fn a_moved_batch_knows_of_its_items_what_working_it_out_again_gives() {
        // Opaque and translucent fans and rectangles moved every way, off the display too:
        // what a moved batch moved of its index (rows, opaque covers, polygons) is what
        // `index_items` works out from its moved items.
        let shapes = |x: f32, y: f32| {
            [
                (x + 30.0, y + 30.0, 30.0, 25.0, 16, [200, 40, 40], 255, None),
                (x + 60.0, y + 32.0, 30.0, 30.0, 3, [20, 20, 90], 255, None),
                (x + 50.0, y + 20.0, 12.0, 9.0, 6, [90, 20, 20], 120, None),
            ]
        };
        let mut r = with_white_texture();
        let offsets = [
            (0.0, 0.0),
            (3.0, -2.0),
            (-70.0, 41.0),
            (5000.0, -9000.0),
            (1.0, 1.0),
        ];
        let mut moved = 0;
        for (x, y) in offsets {
            r.set_frame(&fills(&shapes(x, y)), 1.0);
            moved += r.frame_stats().meshes_moved;
            for batch in &r.batches {
                let mut again = batch.clone();
                again.index_items();
                assert_eq!(
                    (&batch.rows, batch.all_rows, &batch.opaque, &batch.polygons),
                    (&again.rows, again.all_rows, &again.opaque, &again.polygons),
                    "moved to ({x}, {y})"
                );
            }
        }
        assert!(moved >= 8, "only {moved} batches came moved");
    }

    /// A random piece of a mesh: a fan (an ellipse), a rectangle, a triangle with a colour
    /// at each corner, a degenerate triangle, or a stray triangle of the pieces before it;
    /// its triangles' indices rotated or flipped.
    fn random_piece(next: &mut impl FnMut() -> f32, before: usize) -> Mesh {
        let colour = |next: &mut dyn FnMut() -> f32| {
            let a = if next() < 0.5 {
                255
            } else {
                (next() * 255.0) as u8
            };
            let c = |v: f32| ((v * 255.0) as u8).min(a);
            Color32::from_rgba_premultiplied(c(next()), c(next()), c(next()), a)
        };
        let (cx, cy) = (next() * 96.0, next() * 64.0);
        let (rx, ry) = (1.0 + next() * 20.0, 1.0 + next() * 20.0);
        let mut mesh = match (next() * 5.0) as u32 {
            0 => ellipse(cx, cy, rx, ry, 3 + (next() * 14.0) as usize, colour(next)),
            1 => {
                let mut m = Mesh::default();
                let r = Rect::from_center_size(
                    pos2(cx.round(), cy.round()),
                    epaint::vec2(rx.round(), ry.round()),
                );
                m.add_colored_rect(r, colour(next));
                m
            }
            2 => {
                let mut m = Mesh::default();
                for (x, y) in [(cx, cy), (cx + rx, cy + ry * 0.3), (cx - rx * 0.4, cy + ry)] {
                    m.colored_vertex(pos2(x, y), colour(next));
                }
                m.add_triangle(0, 1, 2);
                m
            }
            3 => {
                let mut m = Mesh::default();
                for _ in 0..3 {
                    m.colored_vertex(pos2(cx, cy), colour(next));
                }
                m.add_triangle(0, 1, 2);
                m
            }
            _ => {
                // A triangle of vertices that came before it (meshes need not keep to
                // their own pieces), or a fan when there are none.
                if before < 3 {
                    return ellipse(cx, cy, rx, ry, 5, colour(next));
                }
                let mut m = Mesh::default();
                let pick = |next: &mut dyn FnMut() -> f32| (next() * before as f32) as u32;
                let t = [pick(next), pick(next), pick(next)];
                m.indices.extend(t.map(|i| i.wrapping_sub(before as u32)));
                return m;
            }
        };
        let (turns, flip) = ((next() * 3.0) as usize, next() < 0.5);
        for t in mesh.indices.chunks_exact_mut(3) {
            t.rotate_left(turns);
            if flip {
                t.swap(1, 2);
            }
        }
        mesh
    }

    /// The pieces as one mesh, in order.
    fn mesh_of_pieces(pieces: &[Mesh]) -> Mesh {
        let mut mesh = Mesh::default();
        for p in pieces {
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend_from_slice(&p.vertices);
            // (A stray triangle's indices are relative to where it goes.)
            mesh.indices
                .extend(p.indices.iter().map(|&i| i.wrapping_add(base)));
        }
        mesh
    }

    #[test]
    fn a_mesh_changed_in_part_keeps_the_rest_and_makes_what_preparing_anew_makes() {
        // Meshes of random pieces, then the same with pieces replaced, inserted, removed or
        // recoloured: preparing the changed mesh in the batch of the first makes the same
        // items, spans, damage keys and index as preparing it in a fresh rasterizer.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut in_part = 0;
        let cases = 400;
        for case in 0..cases {
            let count = 1 + (next() * 12.0) as usize;
            let mut pieces: Vec<Mesh> = Vec::new();
            for _ in 0..count {
                let before = pieces.iter().map(|p| p.vertices.len()).sum();
                pieces.push(random_piece(&mut next, before));
            }
            // A mesh that ends with a piece cut short, then comes whole: its last item looked
            // past the last triangle, and is made again.
            let cut = next() < 0.25;
            let mut first_pieces = pieces.clone();
            if cut && let Some(last) = first_pieces.last_mut() {
                let keep = last.indices.len().saturating_sub(3);
                last.indices.truncate(keep);
            }
            let first = mesh_of_pieces(&first_pieces);
            for _ in 0..usize::from(!cut) + (next() * 3.0) as usize {
                let at = (next() * pieces.len() as f32) as usize;
                let before = pieces[..at].iter().map(|p| p.vertices.len()).sum();
                match (next() * 5.0) as u32 {
                    0 => pieces[at] = random_piece(&mut next, before),
                    1 => pieces.insert(at, random_piece(&mut next, before)),
                    2 if pieces.len() > 1 => drop(pieces.remove(at)),
                    // The pieces from `at` on moved by whole pixels (a window dragged over a
                    // still part of its layer).
                    3 => {
                        let (dx, dy) = ((next() * 7.0).floor() - 3.0, (next() * 7.0).floor() - 3.0);
                        for v in pieces[at..].iter_mut().flat_map(|p| &mut p.vertices) {
                            v.pos += epaint::vec2(dx, dy);
                        }
                    }
                    _ => {
                        for v in &mut pieces[at].vertices {
                            v.color = Color32::from_rgba_premultiplied(9, 8, 7, 200);
                        }
                    }
                }
            }
            let changed = mesh_of_pieces(&pieces);
            let primitive = |mesh: Mesh| ClippedPrimitive {
                clip_rect: Rect::from_min_max(Pos2::ZERO, pos2(96.0, 64.0)),
                primitive: Primitive::Mesh(mesh),
            };
            let mut r = with_white_texture();
            r.set_frame(&[primitive(first)], 1.0);
            r.set_frame(&[primitive(changed.clone())], 1.0);
            in_part += r.frame_stats().meshes_in_part;
            let mut fresh = with_white_texture();
            fresh.set_frame(&[primitive(changed)], 1.0);
            let (got, want) = (&r.batches[..], &fresh.batches[..]);
            assert_eq!(got.len(), want.len(), "case {case}");
            for (g, w) in got.iter().zip(want) {
                assert_eq!(
                    format!("{:?}", g.items),
                    format!("{:?}", w.items),
                    "case {case}"
                );
                assert_eq!(g.spans, w.spans, "case {case}");
                let keys = |b: &Batch| format!("{:?}", (&b.damage_keys, b.anchor));
                assert_eq!(keys(g), keys(w), "case {case}");
                let index =
                    |b: &Batch| format!("{:?}", (&b.rows, b.all_rows, &b.opaque, &b.polygons));
                assert_eq!(index(g), index(w), "case {case}");
            }
        }
        assert!(
            in_part > cases / 2,
            "only {in_part} of {cases} meshes were prepared in part"
        );
    }

    #[test]
    fn a_mesh_whose_last_part_moved_by_whole_pixels_is_found_so() {
        // A still rectangle, then an ellipse that moves: the ellipse's vertices are the last
        // ones moved, at every scale where the move is whole display pixels.
        for ppp in [1.0f32, 1.25, 1.5, 2.0] {
            let mut still = Mesh::default();
            still.add_colored_rect(
                Rect::from_min_max(pos2(4.0, 4.0), pos2(20.0, 12.0)),
                Color32::from_rgb(9, 90, 40),
            );
            let shape = |dx: f32, dy: f32| {
                ellipse(
                    40.0 + dx,
                    30.0 + dy,
                    9.0,
                    6.0,
                    12,
                    Color32::from_rgb(200, 40, 9),
                )
            };
            let old = mesh_of_pieces(&[still.clone(), shape(0.0, 0.0)]);
            let corners_of = |m: &Mesh| -> Vec<_> {
                m.vertices.iter().map(|v| prepare::corner(v, ppp)).collect()
            };
            let moved_by = |dx: f32, dy: f32| {
                let new = mesh_of_pieces(&[still.clone(), shape(dx, dy)]);
                reuse::moved_suffix(&old.vertices, &new.vertices, &corners_of(&new), ppp)
            };
            let ellipse_vertices = shape(0.0, 0.0).vertices.len();
            // 4 points are whole display pixels at every scale here (5, 6 and 8 of them).
            let (px, py) = ((4.0 * ppp) as i64, (-8.0 * ppp) as i64);
            assert_eq!(
                moved_by(4.0, -8.0),
                Some(((px, py), ellipse_vertices)),
                "ppp {ppp}"
            );
            // A move by a fraction of a pixel is not a move.
            assert_eq!(moved_by(0.3 / ppp, 0.0), None, "ppp {ppp}");
            // Nor is a moved part recoloured.
            let mut recoloured = mesh_of_pieces(&[still.clone(), shape(4.0, -8.0)]);
            recoloured.vertices.last_mut().unwrap().color = Color32::BLUE;
            let corners = corners_of(&recoloured);
            assert_eq!(
                reuse::moved_suffix(&old.vertices, &recoloured.vertices, &corners, ppp),
                None,
                "ppp {ppp}"
            );
        }
    }

    /// An opaque rectangle `[x0, y0, x1, y1]` (a quad) on the 96 x 64 display.
    fn opaque_rect([x0, y0, x1, y1]: [f32; 4], [red, g, b]: [u8; 3]) -> ClippedPrimitive {
        let mut mesh = Mesh::default();
        mesh.add_colored_rect(
            Rect::from_min_max(pos2(x0, y0), pos2(x1, y1)),
            Color32::from_rgb(red, g, b),
        );
        ClippedPrimitive {
            clip_rect: Rect::from_min_max(Pos2::ZERO, pos2(96.0, 64.0)),
            primitive: Primitive::Mesh(mesh),
        }
    }

    #[test]
    fn a_panel_through_the_middle_of_a_clip_leaves_the_sides_to_be_painted_below() {
        // An opaque panel from x 10 to 94 over the whole height of a 96 x 64 display: what
        // shows through is the columns on either side, painted below one at a time; a clip
        // under the panel alone is not painted below at all.
        let mut r = with_white_texture();
        r.set_frame(&[opaque_rect([10.0, 0.0, 94.0, 64.0], [27, 27, 27])], 1.0);
        let size = Size::new(96, 64).unwrap();
        for (clip, want) in [
            (
                crate::PixelRect::from_xywh(0, 20, 96, 30),
                vec![
                    crate::PixelRect::from_xywh(0, 20, 10, 30),
                    crate::PixelRect::from_xywh(94, 20, 2, 30),
                ],
            ),
            (crate::PixelRect::from_xywh(12, 0, 60, 64), vec![]),
        ] {
            let mut t = PhaseTarget::new(size, Grid::new(2).unwrap());
            t.begin(0, Grid::new(2).unwrap().phase(1), [9, 9, 9, 255]);
            t.set_clip(clip);
            let mut clips = Vec::new();
            r.paint_frame_above(&mut t, |t| clips.push(t.clip()));
            clips.sort_by_key(|c| (c.x0, c.y0));
            assert_eq!(clips, want, "clip {clip:?}");
            assert_eq!(t.clip(), clip);
        }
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

    /// A rasterizer that knows egui's font texture as one white texel (what flat fills use).
    fn with_white_texture() -> EguiRasterizer {
        let mut r = EguiRasterizer::new();
        let mut delta = TexturesDelta::default();
        let white = ColorImage::new([1, 1], vec![Color32::WHITE]);
        delta.set.insert(
            TextureId::Managed(0),
            [ImageDelta::full(white, TextureOptions::LINEAR)].into(),
        );
        r.update_textures(delta);
        r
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
            let mut r = with_white_texture();
            let primitives = fills(&shapes);
            r.set_frame(&primitives, 1.0);
            let with_occlusion = render(&r, size, n);
            // At full resolution over a background, the pixels under opaque fills are never
            // cleared: from any prior contents, the same as a buffer cleared first.
            let background = [9, 9, 9, 255];
            let mut cleared = vec![crate::pixel::rgba_to_xrgb(background); size.area()];
            r.paint_frame_xrgb(&mut cleared, size).unwrap();
            let mut over: Vec<u32> = (0..size.area() as u32).map(|i| i.wrapping_mul(0x9e37_79b9)).collect();
            r.paint_frame_xrgb_over(&mut over, size, background).unwrap();
            prop_assert!(over == cleared, "over a background differs from clearing first");
            let mut hid = 0;
            for item in r.batches.iter_mut().flat_map(|b| &mut b.items) {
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

        /// Occlusion read from each batch's index of opaque items and polygons hides what a
        /// scan of every item of every batch hides (the way it was worked out before the
        /// index): random fills, then the same frame again (its batches kept), then with
        /// some fills moved by whole pixels (moved batches) and the rest kept or new.
        #[test]
        fn occlusion_from_the_batches_index_hides_what_a_scan_of_every_item_hides(
            shapes in prop::collection::vec(
                (0.0f32..96.0, 0.0f32..64.0, 4.0f32..60.0, 4.0f32..40.0, 5usize..24,
                 any::<[u8; 3]>(), prop::sample::select(vec![255u8, 255, 255, 200, 96, 1]),
                 prop::option::of((0.0f32..96.0, 0.0f32..64.0, 10.0f32..96.0, 10.0f32..64.0))),
                1..10,
            ),
            moves in prop::collection::vec((0usize..3, -8i32..8, -8i32..8), 10),
        ) {
            let mut r = with_white_texture();
            let mut moved = shapes.clone();
            for (shape, &(how, dx, dy)) in moved.iter_mut().zip(&moves) {
                match how {
                    0 => {}
                    1 => (shape.0, shape.1) = (shape.0 + dx as f32, shape.1 + dy as f32),
                    _ => shape.2 += 1.0,
                }
            }
            for frame in [&shapes, &shapes, &moved] {
                r.set_frame(&fills(frame), 1.0);
                let found = (r.opaque.clone(), hidden(&r.batches));
                let mut batches = r.batches.clone();
                let scanned = hide_by_scan(&mut batches);
                prop_assert_eq!(found, (scanned, hidden(&batches)));
            }
        }

        /// Content painted only where the frame's opaque fills leave it showing gives the
        /// bytes of painting it everywhere under the frame: random fills, opaque and
        /// translucent, some clipped, over content that differs at every pixel, at every grid,
        /// phase and clip; and a clip that an opaque fill covers whole is never painted below.
        #[test]
        fn content_skipped_under_opaque_fills_is_never_shown(
            shapes in prop::collection::vec(
                (0.0f32..96.0, 0.0f32..64.0, 4.0f32..60.0, 4.0f32..40.0, 5usize..24,
                 any::<[u8; 3]>(), prop::sample::select(vec![255u8, 255, 255, 200, 96]),
                 prop::option::of((0.0f32..96.0, 0.0f32..64.0, 10.0f32..96.0, 10.0f32..64.0))),
                1..8,
            ),
            n in 1u32..=4,
            k in 0u32..16,
            clip in (0u32..96, 0u32..64, 1u32..96, 1u32..64),
            band in any::<bool>(),
        ) {
            let size = Size::new(96, 64).unwrap();
            let grid = Grid::new(n).unwrap();
            let phase = grid.phase(k % grid.phase_count());
            let mut r = with_white_texture();
            let mut primitives = fills(&shapes);
            // An opaque window's background over a corner, as a quad.
            primitives.push(opaque_rect([40.0, 20.0, 96.0, 64.0], [30, 40, 50]));
            // And an opaque band from top to bottom, which splits the clips it crosses.
            if band {
                primitives.push(opaque_rect([20.0, 0.0, 40.0, 64.0], [60, 10, 10]));
            }
            r.set_frame(&primitives, 1.0);
            let (x0, y0) = (clip.0 % 96, clip.1 % 64);
            let clip = crate::PixelRect::from_xywh(x0, y0, 1 + clip.2 % (96 - x0), 1 + clip.3 % (64 - y0));
            // Content that differs at every sample, kept to the target's clip; counts its calls.
            let below = |t: &mut PhaseTarget, calls: &mut u32| {
                *calls += 1;
                let c = t.clip();
                let pw = t.size().width();
                for py in 0..t.size().height() {
                    for px in 0..pw {
                        let (x, y) = t.sample_position(px, py);
                        if c.contains(&crate::PixelRect::from_xywh(x, y, 1, 1)) {
                            let i = 4 * (py * pw + px) as usize;
                            let v = (x * 7 + y * 13) as u8;
                            t.data_mut()[i..i + 4].copy_from_slice(&[v, v / 2, v / 3, 255]);
                        }
                    }
                }
            };
            let target = || {
                let mut t = PhaseTarget::new(size, grid);
                t.begin(0, phase, [9, 9, 9, 255]);
                t.set_clip(clip);
                t
            };
            let (mut skipped, mut everywhere) = (target(), target());
            let mut calls = 0;
            r.paint_frame_above(&mut skipped, |t| below(t, &mut calls));
            prop_assert_eq!(skipped.clip(), clip, "the clip is given back");
            below(&mut everywhere, &mut 0);
            r.paint_frame(&mut everywhere);
            prop_assert!(skipped.data() == everywhere.data(), "n = {}, clip {:?}", n, clip);
            // The window's inscribed pixels: a clip inside them is not painted below.
            let covered = crate::PixelRect::from_xywh(41, 21, 54, 42).contains(&clip);
            prop_assert!(!covered || calls == 0, "a covered clip {:?} was painted below", clip);
        }

        /// Painting a phase over a background, cleared band by band, gives the bytes of
        /// clearing the clip's blocks first and painting then, from any prior contents:
        /// any size (odd ones too), grid, phase and clip, cut into bands by 1 or 3 threads.
        #[test]
        fn painting_over_a_background_equals_clearing_first(
            shapes in prop::collection::vec(
                (0.0f32..300.0, 0.0f32..200.0, 4.0f32..80.0, 4.0f32..60.0, 5usize..24,
                 any::<[u8; 3]>(), prop::sample::select(vec![255u8, 200, 96])),
                1..8,
            ),
            (w, h) in (1u32..=301, 1u32..=203),
            n in 1u32..=3,
            k in 0u32..9,
            clip in (0u32..301, 0u32..203, 1u32..301, 1u32..203),
            threads in prop::sample::select(vec![1usize, 3]),
        ) {
            let size = Size::new(w, h).unwrap();
            let grid = Grid::new(n).unwrap();
            let mut r = with_white_texture();
            let primitives: Vec<ClippedPrimitive> = shapes
                .iter()
                .map(|&(cx, cy, rx, ry, k, [red, g, b], a)| ClippedPrimitive {
                    clip_rect: Rect::from_min_max(Pos2::ZERO, pos2(w as f32, h as f32)),
                    primitive: Primitive::Mesh(ellipse(
                        cx, cy, rx, ry, k,
                        Color32::from_rgba_premultiplied(red.min(a), g.min(a), b.min(a), a),
                    )),
                })
                .collect();
            r.set_frame(&primitives, 1.0);
            // A clip inside the display, never empty.
            let (x0, y0) = (clip.0 % w, clip.1 % h);
            let rect = crate::PixelRect::from_xywh(x0, y0, 1 + clip.2 % (w - x0), 1 + clip.3 % (h - y0));
            let background = [9, 20, 30, 255];
            let target = || {
                let mut t = PhaseTarget::new(size, grid);
                t.set_phase(0, grid.phase(k % grid.phase_count()));
                for (i, b) in t.data_mut().iter_mut().enumerate() {
                    *b = (i as u32).wrapping_mul(0x9e37_79b9).to_le_bytes()[1];
                }
                t.set_clip(rect);
                t
            };
            let mut first = target();
            first.clear_region(rect, background);
            r.paint_frame(&mut first);
            let mut over = target();
            let paint = || crate::PhasePainter::paint_over(&mut r, &mut over, background);
            #[cfg(feature = "parallel")]
            rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(paint);
            #[cfg(not(feature = "parallel"))]
            {
                let _ = threads;
                let mut paint = paint;
                paint();
            }
            prop_assert!(over.data() == first.data(), "{}x{} n = {} clip {:?}", w, h, n, rect);
        }
    }
}
