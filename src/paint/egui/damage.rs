//! egui damage: which cells of the display changed between two egui frames, found exactly
//! from what the frames draw there.
//!
//! A pixel's colour depends only on the triangles whose bounds (clipped) touch it, in their
//! order, on their texture's contents and on the clip. Each cell of the display keeps a hash
//! of exactly that sequence; a cell whose hash is the same as last frame's shows the same
//! pixels, whatever changed elsewhere. A triangle is hashed as preparing sees it (snapped
//! positions, texture coordinates, colours), once, when its mesh is prepared: a mesh kept from
//! the last frame adds its kept keys, and a moved one's damage comes from its move (its old
//! and new bounds), without its vertices being hashed again.

use epaint::TextureId;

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

/// What a prepared mesh's triangle adds to the cells it touches: a hash of its corners'
/// snapped positions relative to the mesh's anchor (its first vertex), texture coordinates
/// and colours, and its bounds in display pixels (not clipped). Both are worked out when the
/// mesh is prepared and kept with its batch: a mesh kept from the last frame is not hashed
/// again, and one that came moved only moves its bounds and its anchor.
#[derive(Clone, Copy, Debug)]
pub(super) struct TriangleKey {
    pub(super) hash: u64,
    pub(super) bounds: [f32; 4],
}

/// The hash of a vertex for [`TriangleKey`]: its snapped position relative to `anchor`, its
/// texture coordinates and colour (what preparing reads of it).
pub(super) fn vertex_key(
    at: crate::raster::Fixed,
    anchor: crate::raster::Fixed,
    uv: [f32; 2],
    colour: [u8; 4],
) -> u64 {
    let (dx, dy) = (at.x - anchor.x, at.y - anchor.y);
    let h = mix(
        (dx as u64) << 32 ^ (dy as u64 & 0xffff_ffff),
        u64::from(uv[0].to_bits()) << 32 | u64::from(uv[1].to_bits()),
    );
    mix(h, u64::from(u32::from_le_bytes(colour)))
}

/// A triangle's key from its corners' vertex keys and snapped positions.
pub(super) fn triangle_key(keys: [u64; 3], at: [crate::raster::Fixed; 3]) -> TriangleKey {
    let px = |v: i64| v as f32 / 256.0;
    let xs = at.map(|p| px(p.x));
    let ys = at.map(|p| px(p.y));
    TriangleKey {
        hash: mix(mix(keys[0], keys[1]), keys[2]),
        bounds: [
            xs[0].min(xs[1]).min(xs[2]),
            ys[0].min(ys[1]).min(ys[2]),
            xs[0].max(xs[1]).max(xs[2]),
            ys[0].max(ys[1]).max(ys[2]),
        ],
    }
}

impl CellHashes {
    /// Makes these the cell hashes of the prepared `batches`, with `version(id)` the version
    /// of each texture's contents, in the allocation of the hashes they were. A batch's
    /// triangles come from its keys (see [`TriangleKey`]), with its texture, clip and anchor.
    pub(super) fn hash_batches(
        &mut self,
        batches: &[super::prepare::Batch],
        version: impl Fn(TextureId) -> u64,
    ) {
        let clamp = |v: i64| v.clamp(-10_000_000, 10_000_000) as f32;
        // Every triangle's bounds are clipped: the clips bound the cells (one pixel of slack).
        let cell_of = |v: f32| ((v.max(0.0) / CELL as f32) as u32).min(MAX_CELLS - 1);
        let (mut columns, mut rows) = (0, 0);
        for b in batches {
            columns = columns.max(cell_of(clamp(b.clip.x1) + 1.0) + 1);
            rows = rows.max(cell_of(clamp(b.clip.y1) + 1.0) + 1);
        }
        let mut hashes = std::mem::take(&mut self.hashes);
        hashes.clear();
        hashes.resize(columns as usize * rows as usize, UNTOUCHED);
        for batch in batches {
            let clip = [batch.clip.x0, batch.clip.y0, batch.clip.x1, batch.clip.y1].map(clamp);
            let mut base = mix(texture_key(batch.texture), version(batch.texture));
            for v in [batch.clip.x0, batch.clip.y0, batch.clip.x1, batch.clip.y1] {
                base = mix(base, v as u64);
            }
            base = mix(mix(base, batch.anchor.x as u64), batch.anchor.y as u64);
            for key in &batch.damage_keys {
                let h = mix(base, key.hash);
                let [x0, y0, x1, y1] = key.bounds;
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
