//! egui damage: which cells of the display changed between two egui frames, found exactly
//! from what the frames draw there.
//!
//! A pixel's colour depends only on the triangles whose bounds (clipped) touch it, in their
//! order, on their texture's contents and on the clip. Each cell of the display keeps a hash
//! of exactly that sequence; a cell whose hash is the same as last frame's shows the same
//! pixels, whatever changed elsewhere. A triangle is hashed as preparing sees it (snapped
//! positions, texture coordinates, colours), once, when its mesh is prepared: a mesh kept from
//! the last frame adds what its keys gave each cell last frame (a step a cell, not a step a
//! triangle), and a moved one's damage comes from its move (its old and new bounds), its keys
//! moved with it and their cells worked out again, without its vertices being hashed again.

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
    /// Scratch for a batch's cells: each cell's hash so far and whether a key touched it,
    /// over the cells its clip reaches.
    scratch: Vec<(u64, bool)>,
}

/// What one batch's triangles add to each cell they touch, in order: `(column, row, hash)`,
/// a cell's hash folding the keys that touch it in drawing order. Worked out for one `base`
/// (the batch's texture and version, clip and anchor) and kept while it stays and the keys
/// do, so that a frame costs a kept mesh a step a cell, not a step a triangle and cell.
#[derive(Clone, Debug, Default)]
pub(super) struct BatchCells {
    base: Option<u64>,
    cells: Vec<(u32, u32, u64)>,
}

impl BatchCells {
    /// The keys changed: the cells are worked out again.
    pub(super) fn forget(&mut self) {
        self.base = None;
    }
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

/// Coordinates far beyond any display, as cell arithmetic takes them.
fn clamp(v: i64) -> f32 {
    v.clamp(-10_000_000, 10_000_000) as f32
}

/// The cell of display coordinate `v` (the first for negative ones, the last reachable beyond).
fn cell_of(v: f32) -> u32 {
    ((v.max(0.0) / CELL as f32) as u32).min(MAX_CELLS - 1)
}

/// Works out what `batch`'s keys add to the cells they touch (for `base`), in `scratch`.
fn batch_cells(batch: &mut super::prepare::Batch, base: u64, scratch: &mut Vec<(u64, bool)>) {
    let clip = [batch.clip.x0, batch.clip.y0, batch.clip.x1, batch.clip.y1].map(clamp);
    // Every key's bounds are clipped: the clip bounds the cells (one pixel of slack).
    let (c0, r0) = (cell_of(clip[0] - 1.0), cell_of(clip[1] - 1.0));
    let (c1, r1) = (cell_of(clip[2] + 1.0) + 1, cell_of(clip[3] + 1.0) + 1);
    // (An empty clip, egui's `Rect::NOTHING` say, reaches no cell.)
    let width = c1.saturating_sub(c0) as usize;
    scratch.clear();
    scratch.resize(width * r1.saturating_sub(r0) as usize, (0, false));
    for key in &batch.damage_keys {
        let h = mix(base, key.hash);
        let [x0, y0, x1, y1] = key.bounds;
        // One pixel of slack: a pixel counts as touched when its centre may be covered.
        let (x0, y0) = (x0.max(clip[0]) - 1.0, y0.max(clip[1]) - 1.0);
        let (x1, y1) = (x1.min(clip[2]) + 1.0, y1.min(clip[3]) + 1.0);
        if x0 >= x1 || y0 >= y1 || x1 < 0.0 || y1 < 0.0 || width == 0 {
            continue;
        }
        for row in cell_of(y0)..=cell_of(y1) {
            let at = (row - r0) as usize * width;
            for column in cell_of(x0)..=cell_of(x1) {
                let (e, touched) = &mut scratch[at + (column - c0) as usize];
                *e = mix(*e, h);
                *touched = true;
            }
        }
    }
    let cells = &mut batch.cells.cells;
    cells.clear();
    for (k, &(h, touched)) in scratch.iter().enumerate() {
        if touched {
            let (column, row) = (c0 + (k % width) as u32, r0 + (k / width) as u32);
            cells.push((column, row, h));
        }
    }
    batch.cells.base = Some(base);
}

impl CellHashes {
    /// Makes these the cell hashes of the prepared `batches`, with `version(id)` the version
    /// of each texture's contents, in the allocation of the hashes they were. A batch's
    /// triangles come from its keys (see [`TriangleKey`]), with its texture, clip and anchor;
    /// each cell folds, batch by batch in drawing order, what the batch's keys add to it
    /// ([`BatchCells`], kept with a batch whose keys, texture, clip and anchor stay).
    pub(super) fn hash_batches(
        &mut self,
        batches: &mut [super::prepare::Batch],
        version: impl Fn(TextureId) -> u64,
    ) {
        let (mut columns, mut rows) = (0, 0);
        for b in batches.iter() {
            columns = columns.max(cell_of(clamp(b.clip.x1) + 1.0) + 1);
            rows = rows.max(cell_of(clamp(b.clip.y1) + 1.0) + 1);
        }
        let mut hashes = std::mem::take(&mut self.hashes);
        hashes.clear();
        hashes.resize(columns as usize * rows as usize, UNTOUCHED);
        for batch in batches.iter_mut() {
            let mut base = mix(texture_key(batch.texture), version(batch.texture));
            for v in [batch.clip.x0, batch.clip.y0, batch.clip.x1, batch.clip.y1] {
                base = mix(base, v as u64);
            }
            base = mix(mix(base, batch.anchor.x as u64), batch.anchor.y as u64);
            if batch.cells.base != Some(base) {
                batch_cells(batch, base, &mut self.scratch);
            }
            for &(column, row, h) in &batch.cells.cells {
                let e = &mut hashes[row as usize * columns as usize + column as usize];
                *e = mix(*e, h);
            }
        }
        self.columns = columns;
        self.rows = rows;
        self.hashes = hashes;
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
