//! egui damage: which cells of the display changed between two egui frames, found exactly
//! from what the frames draw there.
//!
//! A pixel's colour depends only on the triangles whose bounds (clipped) touch it, in their
//! order, on their texture's contents and on the clip. Each cell of the display keeps a hash
//! of exactly that sequence; a cell whose hash is the same as last frame's shows the same
//! pixels, whatever changed elsewhere.

use std::collections::HashMap;

use epaint::{ClippedPrimitive, Primitive, TextureId};

use crate::geometry::{PixelRect, Size};

/// The side of a damage cell, in display pixels.
pub(crate) const CELL: u32 = 64;

/// The hashes of one frame's cells.
#[derive(Debug, Default)]
pub(crate) struct CellHashes {
    cells: HashMap<(u32, u32), u64>,
}

fn mix(h: u64, v: u64) -> u64 {
    (h ^ v).wrapping_mul(0x9e37_79b9_7f4a_7c15).rotate_left(23)
}

fn texture_key(id: TextureId) -> u64 {
    match id {
        TextureId::Managed(k) => k.wrapping_mul(2),
        TextureId::User(k) => k.wrapping_mul(2) | 1,
    }
}

impl CellHashes {
    /// The cell hashes of `primitives` at `pixels_per_point`, with `version(id)` the version
    /// of each texture's contents.
    pub(crate) fn of_frame(
        primitives: &[ClippedPrimitive],
        pixels_per_point: f32,
        version: impl Fn(TextureId) -> u64,
    ) -> CellHashes {
        let mut cells: HashMap<(u32, u32), u64> = HashMap::new();
        let to_px = |v: f32| (v * pixels_per_point).clamp(-1e7, 1e7);
        for primitive in primitives {
            let r = primitive.clip_rect;
            let clip = [
                to_px(r.min.x),
                to_px(r.min.y),
                to_px(r.max.x),
                to_px(r.max.y),
            ];
            if !(clip[0] < clip[2] && clip[1] < clip[3]) {
                continue;
            }
            let Primitive::Mesh(mesh) = &primitive.primitive else {
                continue;
            };
            let mut base = mix(texture_key(mesh.texture_id), version(mesh.texture_id));
            for c in clip {
                base = mix(base, u64::from(c.to_bits()));
            }
            for tri in mesh.indices.chunks_exact(3) {
                let Some(vs) = tri
                    .iter()
                    .map(|&i| mesh.vertices.get(i as usize))
                    .collect::<Option<Vec<_>>>()
                else {
                    continue;
                };
                let mut h = base;
                let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
                for v in &vs {
                    h = mix(
                        h,
                        u64::from(v.pos.x.to_bits()) << 32 | u64::from(v.pos.y.to_bits()),
                    );
                    h = mix(
                        h,
                        u64::from(v.uv.x.to_bits()) << 32 | u64::from(v.uv.y.to_bits()),
                    );
                    h = mix(h, u64::from(u32::from_le_bytes(v.color.to_array())));
                    let (x, y) = (to_px(v.pos.x), to_px(v.pos.y));
                    x0 = x0.min(x);
                    y0 = y0.min(y);
                    x1 = x1.max(x);
                    y1 = y1.max(y);
                }
                if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
                    continue;
                }
                // One pixel of slack: a pixel counts as touched when its centre may be covered.
                let (x0, y0) = (
                    (x0.max(clip[0]) - 1.0).max(0.0),
                    (y0.max(clip[1]) - 1.0).max(0.0),
                );
                let (x1, y1) = (x1.min(clip[2]) + 1.0, y1.min(clip[3]) + 1.0);
                if x0 >= x1 || y0 >= y1 {
                    continue;
                }
                let cell = CELL as f32;
                let (c0, c1) = ((x0 / cell) as u32, (x1 / cell) as u32);
                let (r0, r1) = ((y0 / cell) as u32, (y1 / cell) as u32);
                for row in r0..=r1.min(r0 + 4096) {
                    for col in c0..=c1.min(c0 + 4096) {
                        let e = cells.entry((col, row)).or_insert(0x51_7cc1_b727_220a);
                        *e = mix(*e, h);
                    }
                }
            }
        }
        CellHashes { cells }
    }

    /// The display rectangles (cells, clipped to `size`) whose contents differ between
    /// `self` and `previous`.
    pub(crate) fn changed_since(&self, previous: &CellHashes, size: Size) -> Vec<PixelRect> {
        let whole = PixelRect::of_size(size);
        let cell_rect = |&(col, row): &(u32, u32)| {
            PixelRect::from_xywh(col * CELL, row * CELL, CELL, CELL).intersect(&whole)
        };
        let mut out: Vec<PixelRect> = self
            .cells
            .iter()
            .filter(|(k, h)| previous.cells.get(k) != Some(h))
            .map(|(k, _)| cell_rect(k))
            .chain(
                previous
                    .cells
                    .keys()
                    .filter(|k| !self.cells.contains_key(k))
                    .map(cell_rect),
            )
            .filter(|r| !r.is_empty())
            .collect();
        out.sort_by_key(|r| (r.y0, r.x0));
        out
    }
}
