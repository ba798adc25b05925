//! Reuse: a mesh that comes again in the next frame, unchanged or moved by whole display
//! pixels, keeps its prepared items.
//!
//! egui emits one mesh per layer and clip rectangle, and from one frame to the next most of
//! them are the same (the windows that did not move, the panels). Preparing such a mesh
//! again would give the same items, since they depend only on its vertices and indices, its
//! texture's contents and the scale; so they are kept, with an exact copy of what they were
//! made from (compared byte for byte, not by a hash that could collide).
//!
//! A dragged window, a scrolled list or a sliding panel comes again *moved*: the same
//! indices, colours, texture coordinates and texture, every position the last frame's plus
//! one offset. Its items are then moved instead of made anew, which gives exactly the items
//! preparing would (tested over random meshes, offsets, scales and index orders), provided
//! that
//! - every vertex snaps (to 1/256 of a display pixel, as preparing does) to its old
//!   position plus one whole number of display pixels, the same for all: preparing judges
//!   geometry on the snapped positions alone, so every comparison comes out the same, and
//!   every edge, bound, colour plane and texel offset moves by that number exactly (egui's
//!   own positions of a moved window differ from the old ones plus the offset by float noise
//!   far below that);
//! - every position is within 32,768 display pixels of the origin (so the fixed-point
//!   positions preparing converts to `f32` stay exact).
//!
//! A mesh moved by a fraction of a display pixel (a scale at which the offset in points is
//! not whole pixels) is prepared anew.
//!
//! The same rules let a mesh changed in part keep its last part moved ([`moved_suffix`]): its
//! first vertices the same, its last ones the old last ones moved by one whole number of
//! display pixels (a window dragged over a still part of its layer and clip), whose items
//! are then moved, as a whole moved mesh's are.

use super::*;

/// What a batch's items were prepared from.
#[derive(Clone, Debug, Default)]
pub(super) struct Source {
    /// The texture's version (its contents and options) when prepared.
    pub(super) version: u64,
    pub(super) pixels_per_point: f32,
    pub(super) vertices: Vec<Vertex>,
    pub(super) indices: Vec<u32>,
    /// The vertices' snapped positions, when the batch came moved (worked out then, and so
    /// not again by the next frame's check of a move); empty otherwise.
    pub(super) snapped: Vec<Fixed>,
    /// The warning preparing it gave, if any.
    pub(super) problem: Option<String>,
}

impl Source {
    /// Makes this the source of `mesh` at `pixels_per_point` with its texture at `version`,
    /// with a copy of the mesh (in the allocation of the last) if `keep` (without one,
    /// nothing is reused).
    pub(super) fn set_to(&mut self, mesh: &Mesh, version: u64, pixels_per_point: f32, keep: bool) {
        (self.version, self.pixels_per_point) = (version, pixels_per_point);
        self.snapped.clear();
        if keep {
            self.vertices.clone_from(&mesh.vertices);
            self.indices.clone_from(&mesh.indices);
        } else {
            self.vertices = Vec::new();
            self.indices = Vec::new();
        }
        self.problem = None;
    }

    /// Whether `mesh` at `pixels_per_point`, with its texture at `version`, prepares into
    /// exactly the items prepared from `self`.
    fn prepares_like(&self, mesh: &Mesh, version: u64, pixels_per_point: f32) -> bool {
        self.version == version
            && self.pixels_per_point.to_bits() == pixels_per_point.to_bits()
            && self.indices == mesh.indices
            && bytemuck::cast_slice::<Vertex, u8>(&self.vertices)
                == bytemuck::cast_slice::<Vertex, u8>(&mesh.vertices)
    }
}

impl Source {
    /// The whole display pixels `(dx, dy)` by which `mesh` (at `pixels_per_point`, its
    /// texture at `version`) is the mesh of `self` moved, if it is, by the rules of the
    /// [module](self); `None` if it is not or if they do not hold.
    ///
    /// Leaves the new vertices' snapped positions in `snapped` (as far as it got).
    fn moved_to(
        &self,
        mesh: &Mesh,
        version: u64,
        pixels_per_point: f32,
        snapped: &mut Vec<Fixed>,
    ) -> Option<(i64, i64)> {
        if self.version != version
            || self.pixels_per_point.to_bits() != pixels_per_point.to_bits()
            || self.vertices.len() != mesh.vertices.len()
            || self.indices != mesh.indices
        {
            return None;
        }
        let snap = |v: &Vertex| near(corner(v, pixels_per_point)?.at);
        // The old positions as snapped when the batch came moved last, or snapped now.
        let known = self.snapped.len() == self.vertices.len();
        let old_at = |i: usize| match known {
            true => Some(self.snapped[i]),
            false => snap(&self.vertices[i]),
        };
        let (dx, dy) = whole_pixels_from(old_at(0)?, snap(mesh.vertices.first()?)?)?;
        snapped.clear();
        let moves = self
            .vertices
            .iter()
            .zip(&mesh.vertices)
            .enumerate()
            .all(|(i, (old, new))| {
                let Some(n) = snap(new).filter(|_| same_but_position(old, new)) else {
                    return false;
                };
                snapped.push(n);
                old_at(i).is_some_and(|o| o.translated(dx, dy) == n)
            });
        moves.then_some((dx, dy))
    }
}

/// Fixed-point positions at most this far out convert to `f32` exactly.
const FAR: i64 = (1 << 15) * 256;

/// A snapped position that a move by whole display pixels translates exactly (within
/// [`FAR`]), or `None`.
fn near(at: Fixed) -> Option<Fixed> {
    (at.x.abs() <= FAR && at.y.abs() <= FAR).then_some(at)
}

/// The whole display pixels `(dx, dy)` that take snapped position `from` to `to`, if whole.
fn whole_pixels_from(from: Fixed, to: Fixed) -> Option<(i64, i64)> {
    let one = 256;
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    (dx % one == 0 && dy % one == 0).then_some((dx / one, dy / one))
}

/// The vertices are the same but for their positions: colour and texture coordinates (bit
/// for bit), what a move leaves as it was.
fn same_but_position(a: &Vertex, b: &Vertex) -> bool {
    a.color == b.color
        && a.uv.x.to_bits() == b.uv.x.to_bits()
        && a.uv.y.to_bits() == b.uv.y.to_bits()
}

/// The last vertices of a mesh that came with its first part the same and the rest moved (a
/// window dragged over a still part of its layer and clip): how many of `new`'s last
/// vertices are `old`'s last ones moved by one whole number of display pixels `(dx, dy)`,
/// by the rules of the [module](self), and that number; `None` if not even the last one is.
/// `corners` are `new`'s vertices snapped at `pixels_per_point`.
pub(super) fn moved_suffix(
    old: &[Vertex],
    new: &[Vertex],
    corners: &[Option<prepare::Corner>],
    pixels_per_point: f32,
) -> Option<((i64, i64), usize)> {
    let old_at = |i: usize| near(corner(&old[i], pixels_per_point)?.at);
    let new_at = |i: usize| near(corners.get(i).copied().flatten()?.at);
    let (dx, dy) = whole_pixels_from(
        old_at(old.len().checked_sub(1)?)?,
        new_at(new.len().checked_sub(1)?)?,
    )?;
    let count = (1..=old.len().min(new.len()))
        .take_while(|&k| {
            same_but_position(&old[old.len() - k], &new[new.len() - k])
                && old_at(old.len() - k)
                    .zip(new_at(new.len() - k))
                    .is_some_and(|(o, n)| o.translated(dx, dy) == n)
        })
        .count();
    (count > 0).then_some(((dx, dy), count))
}

/// A batch of the last frame's taken by a mesh of the new one.
pub(super) struct Taken {
    pub(super) batch: Batch,
    /// The display pixels it was moved by, if it came moved.
    pub(super) moved: Option<(i64, i64)>,
}

/// The last frame's batches, to be taken by the meshes of the new one that match them. Its
/// vectors are kept from frame to frame.
#[derive(Debug, Default)]
pub(super) struct Previous {
    batches: Vec<Option<Batch>>,
    /// The batches by texture, vertex count and index count: the candidates of a mesh.
    by_shape: HashMap<(TextureId, usize, usize), Vec<usize>>,
    /// The first batch that may be left for [`spare`](Previous::spare).
    next_spare: usize,
    /// A moved mesh's snapped positions, while its move is checked.
    snapped: Vec<Fixed>,
}

impl Previous {
    /// Makes these the last frame's batches, moved out of `batches` (which is left empty,
    /// with its allocation); what was left of the frame before is dropped.
    pub(super) fn refill(&mut self, batches: &mut Vec<Batch>) {
        self.batches.clear();
        self.batches.extend(batches.drain(..).map(Some));
        // Shapes no longer seen are forgotten now and then, not every frame (their vectors
        // are what a warm frame reuses).
        if self.by_shape.len() > 4 * self.batches.len() + 64 {
            self.by_shape.clear();
        }
        self.by_shape.values_mut().for_each(Vec::clear);
        for (i, b) in self.batches.iter().enumerate() {
            let b = b.as_ref().expect("just filled");
            let shape = (b.texture, b.source.vertices.len(), b.source.indices.len());
            self.by_shape.entry(shape).or_default().push(i);
        }
        self.next_spare = 0;
    }

    /// The first of the batches no mesh took, for its allocations to serve a mesh prepared
    /// anew (so a frame like the last one gets each mesh the batch its place held).
    pub(super) fn spare(&mut self) -> Option<Batch> {
        while let Some(slot) = self.batches.get_mut(self.next_spare) {
            self.next_spare += 1;
            if let Some(batch) = slot.take() {
                return Some(batch);
            }
        }
        None
    }

    /// The batch prepared last frame from the same mesh, if there is one left, or else from
    /// the same mesh moved by whole display pixels (then moved to where the mesh is now).
    pub(super) fn take(
        &mut self,
        mesh: &Mesh,
        version: u64,
        pixels_per_point: f32,
    ) -> Option<Taken> {
        let shape = (mesh.texture_id, mesh.vertices.len(), mesh.indices.len());
        let candidates = self.by_shape.get_mut(&shape)?;
        let batch = |i: usize| self.batches[i].as_ref();
        if let Some(at) = candidates.iter().position(|&i| {
            batch(i).is_some_and(|b| b.source.prepares_like(mesh, version, pixels_per_point))
        }) {
            let batch = self.batches[candidates.swap_remove(at)].take()?;
            return Some(Taken { batch, moved: None });
        }
        let snapped = &mut self.snapped;
        let batches = &self.batches;
        let (at, offset) = candidates.iter().enumerate().find_map(|(at, &i)| {
            let source = &batches[i].as_ref()?.source;
            let offset = source.moved_to(mesh, version, pixels_per_point, snapped)?;
            Some((at, offset))
        })?;
        let mut batch = self.batches[candidates.swap_remove(at)].take()?;
        batch.translate(offset.0, offset.1);
        batch.source.vertices.clone_from(&mesh.vertices);
        // Its old positions' vector is the next check's.
        std::mem::swap(&mut batch.source.snapped, &mut self.snapped);
        Some(Taken {
            batch,
            moved: Some(offset),
        })
    }
}
