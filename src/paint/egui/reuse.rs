//! Reuse: a mesh that comes again unchanged in the next frame keeps its prepared items.
//!
//! egui emits one mesh per layer and clip rectangle, and from one frame to the next most of
//! them are the same (the windows that did not move, the panels). Preparing such a mesh
//! again would give the same items, since they depend only on its vertices and indices, its
//! texture's contents and the scale; so they are kept, with an exact copy of what they were
//! made from (compared byte for byte, not by a hash that could collide).

use super::*;

/// What a batch's items were prepared from.
#[derive(Clone, Debug, Default)]
pub(super) struct Source {
    /// The texture's version (its contents and options) when prepared.
    pub(super) version: u64,
    pub(super) pixels_per_point: f32,
    pub(super) vertices: Vec<Vertex>,
    pub(super) indices: Vec<u32>,
    /// The warning preparing it gave, if any.
    pub(super) problem: Option<String>,
}

impl Source {
    /// The source of `mesh` at `pixels_per_point` with its texture at `version`, with a copy
    /// of the mesh if `keep` (without one, nothing is reused).
    pub(super) fn of(mesh: &Mesh, version: u64, pixels_per_point: f32, keep: bool) -> Source {
        Source {
            version,
            pixels_per_point,
            vertices: if keep {
                mesh.vertices.clone()
            } else {
                Vec::new()
            },
            indices: if keep {
                mesh.indices.clone()
            } else {
                Vec::new()
            },
            problem: None,
        }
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

/// The last frame's batches, to be taken by the meshes of the new one that match them.
pub(super) struct Previous {
    batches: Vec<Option<Batch>>,
    /// The batches by texture, vertex count and index count: the candidates of a mesh.
    by_shape: HashMap<(TextureId, usize, usize), Vec<usize>>,
}

impl Previous {
    pub(super) fn new(batches: Vec<Batch>) -> Previous {
        let mut by_shape: HashMap<_, Vec<usize>> = HashMap::new();
        for (i, b) in batches.iter().enumerate() {
            let shape = (b.texture, b.source.vertices.len(), b.source.indices.len());
            by_shape.entry(shape).or_default().push(i);
        }
        Previous {
            batches: batches.into_iter().map(Some).collect(),
            by_shape,
        }
    }

    /// The batch prepared last frame from the same mesh, if there is one left.
    pub(super) fn take(
        &mut self,
        mesh: &Mesh,
        version: u64,
        pixels_per_point: f32,
    ) -> Option<Batch> {
        let shape = (mesh.texture_id, mesh.vertices.len(), mesh.indices.len());
        let candidates = self.by_shape.get_mut(&shape)?;
        let at = candidates.iter().position(|&i| {
            self.batches[i]
                .as_ref()
                .is_some_and(|b| b.source.prepares_like(mesh, version, pixels_per_point))
        })?;
        self.batches[candidates.swap_remove(at)].take()
    }

    /// The batches no mesh took, the last frame's last first: their allocations serve the
    /// meshes prepared anew, taken from the end (so a frame like the last one gets each mesh
    /// the batch its place held).
    pub(super) fn into_spares(self) -> Vec<Batch> {
        self.batches.into_iter().rev().flatten().collect()
    }
}
