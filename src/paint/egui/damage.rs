//! egui damage: which cells of the display changed between two egui frames, found exactly
//! from what the frames draw there.
//!
//! A pixel's colour depends only on the triangles whose bounds (clipped) touch it, in their
//! order, on their texture's contents and on the clip. Each cell of the display keeps a hash
//! of exactly that sequence; a cell whose hash is the same as last frame's shows the same
//! pixels, whatever changed elsewhere. A triangle is hashed as preparing sees it (snapped
//! positions, texture coordinates, colours), once, when its mesh is prepared: a mesh kept from
//! the last frame adds what its keys gave each cell last frame (a step a cell, not a step a
//! triangle), and a moved one's damage comes from its move: every cell of its old bounds and
//! of its new ones changes, without its vertices or its keys being looked at again.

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
///
/// A batch that came moved adds instead to every cell its keys' bounds reach a hash that is
/// new in every frame: each of those cells changes, and each cell its bounds reached in the
/// last frame changes too (what the batch added there is gone), so the damage is the old
/// bounds and the new ones, a step a cell. (Working the cells out from the moved keys would
/// change the same cells but those of the bounds that no key touches: a key's hash is
/// relative to the batch's anchor, which moved.) Those cells are kept, as worked-out ones
/// are, while the batch stays where it is; when its keys, texture or clip change, its
/// cells are worked out from its keys, and its bounds change once more.
#[derive(Clone, Debug, Default)]
pub(super) struct BatchCells {
    base: Option<u64>,
    cells: Vec<(u32, u32, u64)>,
    /// The batch moved since its cells were worked out: this frame's damage is its bounds.
    moved: bool,
    /// The union of the keys' bounds, as [`TriangleKey::bounds`] (empty when min > max),
    /// once worked out from these keys: a batch prepared before damage was asked for, or
    /// whose keys changed, has none yet, and its cells are worked out from its keys even
    /// when it moved.
    bounds: Option<[f32; 4]>,
}

/// The union of no keys' bounds.
const NO_BOUNDS: [f32; 4] = [
    f32::INFINITY,
    f32::INFINITY,
    f32::NEG_INFINITY,
    f32::NEG_INFINITY,
];

impl BatchCells {
    /// The keys changed: the cells are worked out again.
    pub(super) fn forget(&mut self) {
        self.base = None;
        self.moved = false;
        self.bounds = None;
    }

    /// The batch moved by whole pixels `(dx, dy)`, its keys with it: this frame's damage is
    /// its bounds, where it was and where it is.
    pub(super) fn moved(&mut self, dx: f32, dy: f32) {
        self.base = None;
        self.moved = true;
        if let Some([x0, y0, x1, y1]) = self.bounds {
            self.bounds = Some([x0 + dx, y0 + dy, x1 + dx, y1 + dy]);
        }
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

/// The cells that bounds `[x0, y0, x1, y1]` (as [`TriangleKey::bounds`]) touch within
/// `clip` (as [`clamp`] makes it), as inclusive ranges of columns and rows; `None` for none.
fn cells_touched(
    [x0, y0, x1, y1]: [f32; 4],
    clip: [f32; 4],
) -> Option<(std::ops::RangeInclusive<u32>, std::ops::RangeInclusive<u32>)> {
    // One pixel of slack: a pixel counts as touched when its centre may be covered.
    let (x0, y0) = (x0.max(clip[0]) - 1.0, y0.max(clip[1]) - 1.0);
    let (x1, y1) = (x1.min(clip[2]) + 1.0, y1.min(clip[3]) + 1.0);
    // (Not `!(x0 < x1)`: NaN cannot come from keys, whose bounds are snapped positions.)
    if x0 >= x1 || y0 >= y1 || x1 < 0.0 || y1 < 0.0 {
        return None;
    }
    Some((cell_of(x0)..=cell_of(x1), cell_of(y0)..=cell_of(y1)))
}

/// The batch's clip as cell arithmetic takes it.
fn clip_of(batch: &super::prepare::Batch) -> [f32; 4] {
    [batch.clip.x0, batch.clip.y0, batch.clip.x1, batch.clip.y1].map(clamp)
}

/// Works out what `batch`'s keys add to the cells they touch (for `base`), in `scratch`,
/// and the union of their bounds.
fn batch_cells(batch: &mut super::prepare::Batch, base: u64, scratch: &mut Vec<(u64, bool)>) {
    let clip = clip_of(batch);
    // Every key's bounds are clipped: the clip bounds the cells (one pixel of slack).
    let (c0, r0) = (cell_of(clip[0] - 1.0), cell_of(clip[1] - 1.0));
    let (c1, r1) = (cell_of(clip[2] + 1.0) + 1, cell_of(clip[3] + 1.0) + 1);
    // (An empty clip, egui's `Rect::NOTHING` say, reaches no cell.)
    let width = c1.saturating_sub(c0) as usize;
    scratch.clear();
    scratch.resize(width * r1.saturating_sub(r0) as usize, (0, false));
    let mut all = NO_BOUNDS;
    for key in &batch.damage_keys {
        let b = key.bounds;
        all = [
            all[0].min(b[0]),
            all[1].min(b[1]),
            all[2].max(b[2]),
            all[3].max(b[3]),
        ];
        let h = mix(base, key.hash);
        let Some((columns, rows)) = cells_touched(b, clip).filter(|_| width > 0) else {
            continue;
        };
        for row in rows {
            let at = (row - r0) as usize * width;
            for column in columns.clone() {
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
    batch.cells.bounds = Some(all);
    batch.cells.moved = false;
}

/// A moved batch's cells: every cell its keys' bounds touch gets a hash of `base` and
/// `frame`, new in this frame. They are kept while the batch is kept where it is with the
/// same `base`, as worked-out cells are: its pixels stay, and so do the cells' hashes.
fn moved_cells(batch: &mut super::prepare::Batch, bounds: [f32; 4], base: u64, frame: u64) {
    let h = mix(base, frame);
    let touched = cells_touched(bounds, clip_of(batch));
    let cells = &mut batch.cells.cells;
    cells.clear();
    if let Some((columns, rows)) = touched {
        for row in rows {
            cells.extend(columns.clone().map(|column| (column, row, h)));
        }
    }
    batch.cells.moved = false;
    batch.cells.base = Some(base);
}

impl CellHashes {
    /// Makes these the cell hashes of the prepared `batches`, with `version(id)` the version
    /// of each texture's contents, in the allocation of the hashes they were. A batch's
    /// triangles come from its keys (see [`TriangleKey`]), with its texture, clip and anchor;
    /// each cell folds, batch by batch in drawing order, what the batch's keys add to it
    /// ([`BatchCells`], kept with a batch whose keys, texture, clip and anchor stay; a batch
    /// that came moved adds `frame`, which must differ from the last frame's, to every cell
    /// of its bounds).
    pub(super) fn hash_batches(
        &mut self,
        batches: &mut [super::prepare::Batch],
        version: impl Fn(TextureId) -> u64,
        frame: u64,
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
            if let (true, Some(bounds)) = (batch.cells.moved, batch.cells.bounds) {
                moved_cells(batch, bounds, base, frame);
            } else if batch.cells.base != Some(base) {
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
