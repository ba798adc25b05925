//! egui damage: which cells of the display changed between two egui frames, found exactly
//! from what the frames draw there.
//!
//! A pixel's colour depends only on the triangles whose bounds (clipped) touch it, in their
//! order, on their texture's contents and on the clip. Each cell of the display keeps a hash
//! of exactly that sequence; a cell whose hash is the same as last frame's shows the same
//! pixels, whatever changed elsewhere.

use epaint::{ClippedPrimitive, Primitive, TextureId};

use crate::geometry::{PixelRect, Size};

/// The side of a damage cell, in display pixels: a cell is one of the compositor's tiles, so
/// a changed cell damages exactly one tile, at every grid size.
pub(crate) const CELL: u32 = crate::tiles::TILE_SIDE;

/// Cells per side at most: [`Size::MAX_DIMENSION`] pixels. Whatever is drawn beyond lands in
/// the last cell, which no display reaches.
const MAX_CELLS: u32 = Size::MAX_DIMENSION / CELL + 1;

/// The hash of a cell that no triangle touches.
const UNTOUCHED: u64 = 0x51_7cc1_b727_220a;

/// The hashes of one frame's cells, row by row over the cells its clip rectangles reach.
#[derive(Debug, Default)]
pub(crate) struct CellHashes {
    columns: u32,
    rows: u32,
    hashes: Vec<u64>,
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
    /// Makes these the cell hashes of `primitives` at `pixels_per_point`, with `version(id)`
    /// the version of each texture's contents, in the allocation of the hashes they were
    /// (`vertices` is scratch).
    pub(crate) fn hash_frame(
        &mut self,
        primitives: &[ClippedPrimitive],
        pixels_per_point: f32,
        version: impl Fn(TextureId) -> u64,
        vertices: &mut Vec<(u64, f32, f32)>,
    ) {
        let to_px = |v: f32| (v * pixels_per_point).clamp(-1e7, 1e7);
        let clip_of = |p: &ClippedPrimitive| {
            let r = p.clip_rect;
            let clip = [
                to_px(r.min.x),
                to_px(r.min.y),
                to_px(r.max.x),
                to_px(r.max.y),
            ];
            (clip[0] < clip[2] && clip[1] < clip[3]).then_some(clip)
        };
        // Every triangle's bounds are clipped: the clips bound the cells (one pixel of slack).
        let cell_of = |v: f32| ((v.max(0.0) / CELL as f32) as u32).min(MAX_CELLS - 1);
        let (mut columns, mut rows) = (0, 0);
        for clip in primitives.iter().filter_map(clip_of) {
            columns = columns.max(cell_of(clip[2] + 1.0) + 1);
            rows = rows.max(cell_of(clip[3] + 1.0) + 1);
        }
        let mut hashes = std::mem::take(&mut self.hashes);
        hashes.clear();
        hashes.resize(columns as usize * rows as usize, UNTOUCHED);
        // Each vertex hashed and placed once (triangles share them).
        for primitive in primitives {
            let Some(clip) = clip_of(primitive) else {
                continue;
            };
            let Primitive::Mesh(mesh) = &primitive.primitive else {
                continue;
            };
            let mut base = mix(texture_key(mesh.texture_id), version(mesh.texture_id));
            for c in clip {
                base = mix(base, u64::from(c.to_bits()));
            }
            vertices.clear();
            vertices.extend(mesh.vertices.iter().map(|v| {
                let mut h = mix(
                    u64::from(v.pos.x.to_bits()) << 32 | u64::from(v.pos.y.to_bits()),
                    u64::from(v.uv.x.to_bits()) << 32 | u64::from(v.uv.y.to_bits()),
                );
                h = mix(h, u64::from(u32::from_le_bytes(v.color.to_array())));
                (h, to_px(v.pos.x), to_px(v.pos.y))
            }));
            for tri in mesh.indices.chunks_exact(3) {
                let (Some(a), Some(b), Some(c)) = (
                    vertices.get(tri[0] as usize),
                    vertices.get(tri[1] as usize),
                    vertices.get(tri[2] as usize),
                ) else {
                    continue;
                };
                let h = mix(mix(mix(base, a.0), b.0), c.0);
                // (`min` and `max` pass over a NaN; three NaNs stay NaN and are skipped.)
                let (x0, x1) = (a.1.min(b.1).min(c.1), a.1.max(b.1).max(c.1));
                let (y0, y1) = (a.2.min(b.2).min(c.2), a.2.max(b.2).max(c.2));
                if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
                    continue;
                }
                // One pixel of slack: a pixel counts as touched when its centre may be covered.
                let (x0, y0) = (x0.max(clip[0]) - 1.0, y0.max(clip[1]) - 1.0);
                let (x1, y1) = (x1.min(clip[2]) + 1.0, y1.min(clip[3]) + 1.0);
                if x0 >= x1 || y0 >= y1 || x1 < 0.0 || y1 < 0.0 {
                    continue;
                }
                for row in cell_of(y0)..=cell_of(y1) {
                    let at = row as usize * columns as usize;
                    for column in cell_of(x0)..=cell_of(x1) {
                        let e = &mut hashes[at + column as usize];
                        *e = mix(*e, h);
                    }
                }
            }
        }
        *self = CellHashes {
            columns,
            rows,
            hashes,
        };
    }

    /// The hash of cell `(column, row)`, [`UNTOUCHED`] beyond the cells this frame reaches.
    fn get(&self, column: u32, row: u32) -> u64 {
        if column < self.columns && row < self.rows {
            self.hashes[(row * self.columns + column) as usize]
        } else {
            UNTOUCHED
        }
    }

    /// Appends to `out` the display rectangles (cells, clipped to `size`), in row order,
    /// whose contents differ between `self` and `previous`.
    pub(crate) fn changed_since(
        &self,
        previous: &CellHashes,
        size: Size,
        out: &mut Vec<PixelRect>,
    ) {
        let whole = PixelRect::of_size(size);
        let columns = self.columns.max(previous.columns);
        let rows = self.rows.max(previous.rows);
        for row in 0..rows {
            for column in 0..columns {
                if self.get(column, row) != previous.get(column, row) {
                    let cell = PixelRect::from_xywh(column * CELL, row * CELL, CELL, CELL);
                    let r = cell.intersect(&whole);
                    if !r.is_empty() {
                        out.push(r);
                    }
                }
            }
        }
    }
}
