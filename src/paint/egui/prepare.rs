//! Frame preparation: epaint's meshes turned once per frame into quads, convex polygons and
//! triangles with their shading, found by geometry whatever the index order.

use super::*;

/// A vertex in display space.
#[derive(Clone, Copy, Debug)]
pub(super) struct Corner {
    pub(super) at: Fixed,
    colour: [f32; 4],
    uv: [f32; 2],
}

/// How to shade one triangle: interpolated colour times the texture.
#[derive(Clone, Copy, Debug)]
pub(super) struct TriangleShading {
    pub(super) filter: TextureFilter,
    pub(super) colour: [[f32; 4]; 3],
    pub(super) uv: [[f32; 2]; 3],
    /// The texel, when the texture coordinates are the same at every vertex.
    pub(super) texel: Option<[u8; 4]>,
    /// Colour and texture coordinates are the same at every vertex.
    pub(super) flat: Option<[u8; 4]>,
    /// With a constant texel: each channel as a plane `v0 + b dx + c dy` in display pixels
    /// from the first corner (a pure function of the pixel, so every grid computes the same
    /// value), already multiplied by the texel.
    pub(super) plane: Option<Planes>,
    /// A vertex colour or a texel it samples is additive (a channel above alpha).
    pub(super) additive: bool,
}

/// Per-channel colour planes about an origin (the triangle's first corner, so that thin
/// triangles with steep gradients keep their precision).
#[derive(Clone, Copy, Debug)]
pub(super) struct Planes {
    pub(super) origin: [f32; 2],
    /// Per channel: value at the origin, slope along x, slope along y (four lanes each, so
    /// that a pixel's four channels are computed side by side).
    pub(super) at_origin: [f32; 4],
    pub(super) along_x: [f32; 4],
    pub(super) along_y: [f32; 4],
}

/// The planes through three corners' values of four channels: per channel `[v0, b, c]`, with
/// value `v0 + b dx + c dy` at offset `(dx, dy)` in display pixels from the first corner, or
/// `None` for a degenerate triangle.
pub(super) fn planes(
    c: &[Corner; 3],
    value: impl Fn(&Corner, usize) -> f64,
) -> Option<[[f32; 3]; 4]> {
    let p = c.map(|k| (k.at.x as f64 / 256.0, k.at.y as f64 / 256.0));
    let (ux, uy) = (p[1].0 - p[0].0, p[1].1 - p[0].1);
    let (wx, wy) = (p[2].0 - p[0].0, p[2].1 - p[0].1);
    let det = ux * wy - uy * wx;
    if det == 0.0 {
        return None;
    }
    // One division, not eight (in f64, the slopes' f32 values are the same but for ties).
    let inv_det = 1.0 / det;
    Some(std::array::from_fn(|k| {
        let v0 = value(&c[0], k);
        let (uv, wv) = (value(&c[1], k) - v0, value(&c[2], k) - v0);
        let b = (uv * wy - uy * wv) * inv_det;
        let cc = (ux * wv - uv * wx) * inv_det;
        [v0 as f32, b as f32, cc as f32]
    }))
}

/// How to shade an axis-aligned quad: constant colour, texture coordinates linear in x and y.
#[derive(Clone, Copy, Debug)]
pub(super) struct QuadShading {
    pub(super) filter: TextureFilter,
    /// Colour at the low and high side of `axis` (both the same for a flat quad).
    pub(super) colour: [[f32; 4]; 2],
    /// 0: colour varies along x; 1: along y.
    pub(super) axis: usize,
    /// The colour, when it does not vary (a glyph): the texel is only multiplied by it.
    pub(super) uniform: Option<[u32; 4]>,
    pub(super) u: [f32; 2],
    pub(super) v: [f32; 2],
    pub(super) flat: Option<[u8; 4]>,
    /// The colour or a texel it samples is additive (a channel above alpha).
    pub(super) additive: bool,
    /// When texels map one to one onto display pixels, aligned to the pixel grid (glyphs at
    /// integer scale), the texel under display pixel `(px, py)` is `(px + ox, py + oy)`: no
    /// filtering is needed and none is done.
    pub(super) aligned: Option<(i64, i64)>,
}

/// One prepared piece of a mesh, in display space.
#[derive(Clone, Debug)]
pub(super) enum Item {
    Triangle(mesh::Triangle, TriangleShading),
    /// A flat fan (egui's convex fills), as one polygon, with its colour.
    Polygon(Box<mesh::ConvexPolygon>, [u8; 4]),
    Quad(Fixed, Fixed, QuadShading),
}

impl Item {
    /// The display pixels whose centres it may cover, end exclusive (not clipped).
    fn bounds(&self) -> PixelBox {
        match self {
            Item::Triangle(t, _) => t.bounds(),
            Item::Polygon(p, _) => p.bounds(),
            Item::Quad(lo, hi, _) => crate::raster::quad_bounds(*lo, *hi),
        }
    }

    /// The pixels the item surely covers with an opaque colour, if any: an opaque fan's
    /// inscribed rectangle, every pixel of a flat opaque quad (quads are not anti-aliased),
    /// such as a panel without rounded corners.
    pub(super) fn opaque_cover(&self) -> Option<PixelBox> {
        match self {
            Item::Polygon(p, colour) => (colour[3] == 255).then(|| p.inscribed()).flatten(),
            Item::Quad(lo, hi, shading) => match shading.flat {
                Some(colour) if colour[3] == 255 && !shading.additive => {
                    Some(crate::raster::quad_bounds(*lo, *hi))
                }
                _ => None,
            },
            Item::Triangle(..) => None,
        }
    }

    /// Moves the item by whole display pixels `(dx, dy)`. Everything that depends on
    /// where it is moves with it (its corners, edges and bounds, a colour plane's origin,
    /// which texel a display pixel reads); shading that depends on its shape alone stays.
    fn translate(&mut self, dx: i64, dy: i64) {
        match self {
            Item::Triangle(t, shading) => {
                t.translate(dx, dy);
                if let Some(plane) = &mut shading.plane {
                    // Exact: the origin is a corner's fixed-point position, far inside f32.
                    plane.origin[0] += dx as f32;
                    plane.origin[1] += dy as f32;
                }
            }
            Item::Polygon(p, _) => p.translate(dx, dy),
            Item::Quad(lo, hi, shading) => {
                *lo = lo.translated(dx, dy);
                *hi = hi.translated(dx, dy);
                if let Some((ox, oy)) = &mut shading.aligned {
                    *ox -= dx;
                    *oy -= dy;
                }
            }
        }
    }
}

/// One mesh prepared: items that share a texture and a clip rectangle.
#[derive(Clone, Debug)]
pub(super) struct Batch {
    pub(super) texture: TextureId,
    /// Display pixels, not yet clamped to the display.
    pub(super) clip: PixelBox,
    pub(super) items: Vec<Item>,
    /// The triangles each item was made from, for keeping it when its mesh comes again
    /// with another part changed.
    pub(super) spans: Vec<Span>,
    /// Each item's display rows `[y0, y1)`, and all of them together, for painting bands of
    /// rows: an item that misses a band is skipped at the cost of one comparison.
    pub(super) rows: Vec<[i32; 2]>,
    pub(super) all_rows: [i32; 2],
    /// The items that surely cover pixels with an opaque colour, each with those pixels
    /// (not yet clipped): an opaque fan's inscribed rectangle, every pixel of a flat opaque
    /// quad. With [`polygons`](Batch::polygons), what occlusion reads, so that it does not
    /// scan a kept batch's items every frame.
    pub(super) opaque: Vec<(u32, PixelBox)>,
    /// The places of the items that are polygons.
    pub(super) polygons: Vec<u32>,
    /// The mesh's first vertex, snapped: what its triangles' damage keys are relative to.
    pub(super) anchor: Fixed,
    /// Each drawable triangle's damage key (see [`damage`](super::damage)).
    pub(super) damage_keys: Vec<super::damage::TriangleKey>,
    /// What the keys add to each damage cell they touch, kept while the batch's keys, clip,
    /// anchor and texture stay (see [`damage`](super::damage)).
    pub(super) cells: super::damage::BatchCells,
    /// What the items were prepared from, for reuse by the same mesh in the next frame.
    pub(super) source: Source,
}

impl Batch {
    /// An empty batch for a mesh of `texture`.
    pub(super) fn new(texture: TextureId) -> Batch {
        Batch {
            texture,
            clip: PixelBox::default(),
            items: Vec::new(),
            spans: Vec::new(),
            rows: Vec::new(),
            all_rows: [0, 0],
            opaque: Vec::new(),
            polygons: Vec::new(),
            anchor: Fixed { x: 0, y: 0 },
            damage_keys: Vec::new(),
            cells: super::damage::BatchCells::default(),
            source: Source::default(),
        }
    }

    /// Works out what is known of the items as they are now, which depends on them alone
    /// (not on the clip or on what occlusion hides), so a kept batch keeps it:
    /// [`rows`](Batch::rows), [`opaque`](Batch::opaque) and [`polygons`](Batch::polygons).
    pub(super) fn index_items(&mut self) {
        let clamp = |v: i64| v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32;
        self.rows.clear();
        self.rows.extend(self.items.iter().map(|item| {
            let b = item.bounds();
            [clamp(b.y0), clamp(b.y1)]
        }));
        self.all_rows = self.rows.iter().fold([i32::MAX, i32::MIN], |[lo, hi], r| {
            [lo.min(r[0]), hi.max(r[1])]
        });
        self.opaque.clear();
        self.polygons.clear();
        for (k, item) in self.items.iter().enumerate() {
            let k = u32::try_from(k).expect("a mesh's items fit u32: its indices do");
            if let Item::Polygon(..) = item {
                self.polygons.push(k);
            }
            if let Some(r) = item.opaque_cover() {
                self.opaque.push((k, r));
            }
        }
    }

    /// Moves the prepared items by whole display pixels `(dx, dy)`: exactly what preparing
    /// the moved mesh gives (see [`reuse`](super::reuse)), without preparing it. The clip is
    /// the new frame's, set by the caller.
    pub(super) fn translate(&mut self, dx: i64, dy: i64) {
        for item in &mut self.items {
            item.translate(dx, dy);
        }
        self.anchor = self.anchor.translated(dx, dy);
        let (fx, fy) = (dx as f32, dy as f32);
        self.cells.moved(fx, fy);
        for key in &mut self.damage_keys {
            let [x0, y0, x1, y1] = key.bounds;
            key.bounds = [x0 + fx, y0 + fy, x1 + fx, y1 + fy];
        }
        // What is known of the items moves with them: each item's bounds and opaque cover
        // are its edges', which moved by exactly the offset, and which items are polygons
        // stays. Only rows clamped to `i32`, before or after the move, are worked out again.
        let [lo, hi] = self.all_rows;
        let unclamped = |v: i64| v > i64::from(i32::MIN) && v < i64::from(i32::MAX);
        let rows_move = [lo, hi]
            .map(i64::from)
            .iter()
            .all(|&v| unclamped(v) && unclamped(v + dy));
        if !self.items.is_empty() && rows_move {
            let dy = dy as i32;
            for r in &mut self.rows {
                *r = [r[0] + dy, r[1] + dy];
            }
            self.all_rows = [lo + dy, hi + dy];
            for (_, r) in &mut self.opaque {
                *r = r.translated(dx, dy.into());
            }
        } else {
            self.index_items();
        }
    }

    /// Prepares `mesh`, drawn with `texture`, into this batch's items (in place of what it
    /// held, in its allocation), with what it is prepared from: its texture's version, the
    /// scale, and whether to keep a copy of the mesh for reuse. Where the mesh is the one this
    /// batch was prepared from with a part changed (a label's text in a window's mesh), the
    /// items of the triangles before and after that part are kept (see
    /// [`prepare_in_part`](Batch::prepare_in_part)); returns whether they were. The caller
    /// then works out what is known of the items ([`index_items`](Batch::index_items)).
    pub(super) fn prepare(
        &mut self,
        texture: &Texture,
        mesh: &Mesh,
        (version, ppp, keep): (u64, f32, bool),
        scratch: &mut MeshScratch,
    ) -> bool {
        scratch.corners.clear();
        scratch
            .corners
            .extend(mesh.vertices.iter().map(|v| corner(v, ppp)));
        if keep && self.prepare_in_part(texture, mesh, (version, ppp), scratch) {
            return true;
        }
        // The polygons the items held are kept for the new ones.
        scratch.walk.recycle(self.items.drain(..));
        self.spans.clear();
        self.find_damage_keys(mesh, scratch);
        let parsed = prepare_mesh(
            texture,
            (&mesh.vertices, &mesh.indices),
            (0, &mut |_| false),
            (&mut self.items, &mut self.spans),
            &scratch.corners,
            &mut scratch.walk,
        );
        self.source.set_to(mesh, version, ppp, keep);
        self.source.problem = parsed.problem;
        self.texture = mesh.texture_id;
        false
    }

    /// Prepares `mesh` keeping what this batch made of the mesh it was prepared from where
    /// the two are the same, if they are alike enough; returns whether it did (if not, the
    /// batch is as it was). The corners of `mesh` are in `scratch`.
    ///
    /// The mesh's first triangles may be the old one's (the same indices, of vertices the
    /// same byte for byte), and its last ones too (the old last ones' indices plus how many
    /// more vertices there are now, of vertices the same counted from the end). Preparing is
    /// a walk from the first triangle that makes each item from the triangles from where it
    /// starts (looking ahead no further than its span's `read`), so
    /// - every item whose triangles, up to `read`, are among the first ones the same is what
    ///   preparing anew makes, and the walk goes on from where the last of them ends;
    /// - once the walk is at the first triangle of an item of the old mesh among its last
    ///   ones the same (counted from the end), everything after is made as it was then, and
    ///   the old items from there on are kept.
    ///
    /// The last vertices may instead be the old last ones moved by whole display pixels
    /// ([`moved_suffix`](super::reuse::moved_suffix)): the items kept from there on are then
    /// moved, exactly what preparing the moved triangles makes (see [`reuse`](super::reuse)),
    /// and their damage keys worked out anew (a key is relative to the first vertex, which
    /// stayed).
    ///
    /// A damage key depends on a triangle's vertices and the first vertex alone, so the keys
    /// of the triangles kept are kept too. An old mesh with a problem, or whose first vertex
    /// changed, is prepared anew.
    fn prepare_in_part(
        &mut self,
        texture: &Texture,
        mesh: &Mesh,
        (version, ppp): (u64, f32),
        scratch: &mut MeshScratch,
    ) -> bool {
        let old = &self.source;
        let (vs, is) = (&mesh.vertices[..], &mesh.indices[..]);
        let (count, old_count) = (is.len() / 3, old.indices.len() / 3);
        if self.texture != mesh.texture_id
            || old.version != version
            || old.pixels_per_point.to_bits() != ppp.to_bits()
            || old.problem.is_some()
            || old.vertices.is_empty()
            || !is.len().is_multiple_of(3)
            || !old.indices.len().is_multiple_of(3)
            || self.spans.len() != self.items.len()
            || self.damage_keys.len() != old_count
        {
            return false;
        }
        let bytes = bytemuck::bytes_of::<Vertex>;
        let same = |(a, b): (&Vertex, &Vertex)| bytes(a) == bytes(b);
        let vertices_before = vs
            .iter()
            .zip(&old.vertices)
            .take_while(|&p| same(p))
            .count();
        if vertices_before == 0 {
            return false;
        }
        // The last vertices the same, or else moved by whole display pixels (a window
        // dragged over a still part of its layer and clip): then the items made of them are
        // moved rather than made again, and their damage keys (relative to the first vertex,
        // which stayed) are worked out anew.
        let (vertices_after, moved) = match (vs.iter().rev().zip(old.vertices.iter().rev()))
            .take_while(|&p| same(p))
            .count()
        {
            0 => super::reuse::moved_suffix(&old.vertices, vs, &scratch.corners, ppp)
                .map_or((0, None), |(offset, count)| (count, Some(offset))),
            count => (count, None),
        };
        let (after_new, after_old) = (
            vs.len() - vertices_after,
            old.vertices.len() - vertices_after,
        );
        let more_vertices = vs.len() as i64 - old.vertices.len() as i64;
        let before = (is.chunks_exact(3).zip(old.indices.chunks_exact(3)))
            .take_while(|(a, b)| a == b && a.iter().all(|&i| (i as usize) < vertices_before))
            .count();
        let after = (is
            .chunks_exact(3)
            .rev()
            .zip(old.indices.chunks_exact(3).rev()))
        .take_while(|(a, b)| {
            a.iter().zip(*b).all(|(&a, &b)| {
                a as usize >= after_new
                    && b as usize >= after_old
                    && i64::from(a) - i64::from(b) == more_vertices
            })
        })
        .count()
        .min(count - before)
        .min(old_count - before);
        let kept_before = self
            .spans
            .iter()
            .take_while(|s| s.read as usize <= before)
            .count();
        let from = kept_before
            .checked_sub(1)
            .map_or(0, |i| self.spans[i].next as usize);
        // The walk stops at the first triangle of an old item among the last ones the same.
        let more = count as i64 - old_count as i64;
        let first_after = old_count - after;
        let spans = &self.spans;
        let mut next_old = kept_before;
        let mut stop = |k: usize| {
            let Some(old_k) = usize::try_from(k as i64 - more).ok() else {
                return false;
            };
            if old_k < first_after {
                return false;
            }
            while next_old < spans.len() && (spans[next_old].start as usize) < old_k {
                next_old += 1;
            }
            next_old < spans.len() && spans[next_old].start as usize == old_k
        };
        let MeshScratch {
            corners,
            walk,
            items: middle,
            spans: middle_spans,
            keys,
            ..
        } = scratch;
        middle.clear();
        middle_spans.clear();
        let parsed = prepare_mesh(
            texture,
            (vs, is),
            (from, &mut stop),
            (middle, middle_spans),
            corners,
            walk,
        );
        // The old items from `resumed` on are kept, those before it from `kept_before` not.
        let (to, resumed) = match parsed.stopped {
            Some(k) => (k, next_old),
            None => (count, spans.len()),
        };
        // The keys of the triangles walked anew, all of whose corners must snap (as the old
        // ones' did) for the keys to stay one a triangle.
        let anchor = self.anchor;
        let vertex_key = |i: u32, c: &Corner| {
            super::damage::vertex_key(c.at, anchor, c.uv, vs[i as usize].color.to_array())
        };
        // (With the last part moved, its keys too.)
        let keys_to = if moved.is_some() { count } else { to };
        keys.clear();
        keys.extend(
            (is[3 * from..3 * keys_to].chunks_exact(3))
                .map_while(|t| triangle_key_of(t, corners, vertex_key)),
        );
        if parsed.problem.is_some() || keys.len() != keys_to - from {
            walk.recycle(middle.drain(..));
            return false;
        }
        let old_keys_to = (keys_to as i64 - more) as usize;
        self.damage_keys.splice(from..old_keys_to, keys.drain(..));
        if let Some((dx, dy)) = moved {
            for item in &mut self.items[resumed..] {
                item.translate(dx, dy);
            }
        }
        walk.recycle(self.items.drain(kept_before..resumed));
        self.items
            .splice(kept_before..kept_before, middle.drain(..));
        for span in &mut self.spans[resumed..] {
            *span = span.shifted(more);
        }
        self.spans
            .splice(kept_before..resumed, middle_spans.drain(..));
        self.cells.forget();
        self.source.set_to(mesh, version, ppp, true);
        true
    }
}

impl Batch {
    /// Works out the damage keys of `mesh`'s triangles whose corners all snap (the others are
    /// not drawn), from the corners in `scratch`.
    fn find_damage_keys(&mut self, mesh: &Mesh, scratch: &mut MeshScratch) {
        use super::damage::vertex_key;
        let corners = &scratch.corners;
        let first = corners.first().copied().flatten();
        self.anchor = first.map_or(Fixed { x: 0, y: 0 }, |c| c.at);
        let anchor = self.anchor;
        scratch.vertex_keys.clear();
        scratch.vertex_keys.extend(
            corners
                .iter()
                .zip(&mesh.vertices)
                .map(|(c, v)| c.map_or(0, |c| vertex_key(c.at, anchor, c.uv, v.color.to_array()))),
        );
        self.damage_keys.clear();
        self.cells.forget();
        let vertex_keys = &scratch.vertex_keys;
        self.damage_keys.extend(
            (mesh.indices.chunks_exact(3))
                .filter_map(|t| triangle_key_of(t, corners, |i, _| vertex_keys[i as usize])),
        );
    }
}

/// The damage key of triangle `t` (its three indices), from its corners' snapped positions
/// and `vertex_key` of each corner, or `None` if a corner does not snap (the triangle is not
/// drawn).
fn triangle_key_of(
    t: &[u32],
    corners: &[Option<Corner>],
    vertex_key: impl Fn(u32, &Corner) -> u64,
) -> Option<super::damage::TriangleKey> {
    let corner = |i: u32| corners.get(i as usize).copied().flatten();
    let (a, b, c) = (corner(t[0])?, corner(t[1])?, corner(t[2])?);
    let keys = [
        vertex_key(t[0], &a),
        vertex_key(t[1], &b),
        vertex_key(t[2], &c),
    ];
    Some(super::damage::triangle_key(keys, [a.at, b.at, c.at]))
}

/// What preparing a mesh works with, a thread's own, kept from mesh to mesh.
#[derive(Debug, Default)]
pub(super) struct MeshScratch {
    /// The mesh's vertices snapped, and their damage keys.
    corners: Vec<Option<Corner>>,
    vertex_keys: Vec<u64>,
    walk: Walk,
    /// The items, their spans and the damage keys of the part of a mesh prepared anew when
    /// the rest is kept.
    items: Vec<Item>,
    spans: Vec<Span>,
    keys: Vec<super::damage::TriangleKey>,
}

/// What [`prepare_mesh`]'s walk works with.
#[derive(Debug, Default)]
pub(super) struct Walk {
    /// A fan's rim, and its corners.
    rim: Vec<usize>,
    points: Vec<Fixed>,
    /// Polygons of items prepared before, to be made into new ones in their allocations.
    #[allow(clippy::vec_box, reason = "the boxes go back into items as they are")]
    polygons: Vec<Box<mesh::ConvexPolygon>>,
}

impl Walk {
    /// Keeps the polygons of `items`, dropped, for the items made next.
    fn recycle(&mut self, items: impl Iterator<Item = Item>) {
        self.polygons.extend(items.filter_map(|item| match item {
            Item::Polygon(p, _) => Some(p),
            _ => None,
        }));
    }
}

pub(super) fn corner(v: &Vertex, ppp: f32) -> Option<Corner> {
    Some(Corner {
        at: Fixed::snap(v.pos.x * ppp, v.pos.y * ppp)?,
        colour: v.color.to_array().map(f32::from),
        uv: [v.uv.x, v.uv.y],
    })
}

pub(super) fn modulate(colour: Color32, texel: [u8; 4]) -> [u8; 4] {
    times_texel(colour.to_array().map(u32::from), texel)
}

/// A colour (channels `0..=255`) times a texel. Channels above alpha stay: egui's additive
/// colours (see [`mesh::blend`]).
#[inline(always)]
pub(super) fn times_texel(colour: [u32; 4], texel: [u8; 4]) -> [u8; 4] {
    std::array::from_fn(|c| mesh::mul_div_255(colour[c], u32::from(texel[c])) as u8)
}

/// An interpolated channel value rounded to a level `0..=255`.
#[inline(always)]
pub(super) fn to_level(v: f32) -> u32 {
    ((v.max(0.0) + 0.5) as u32).min(255)
}

/// Which filter applies to a triangle: magnification when a texel covers more than a pixel.
pub(super) fn filter_for(texture: &Texture, c: &[Corner; 3]) -> TextureFilter {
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

/// A fan of at least three triangles starting at triangle `k`: the vertex they all share
/// (the apex) and the rim, each triangle adding one rim vertex next to the last, whatever the
/// order of indices inside each triangle and whichever winding (so that the same fills in
/// epaint 0.34's order `(rim_i, apex, rim_i+1)`, 0.37's `(apex, rim_i, rim_i+1)` or any
/// other take this path). Leaves the polygon's vertices in `rim`, apex first, and returns
/// the triangle after the fan. `tri_at` answers `None` past the last triangle.
pub(super) fn fan_at(
    tri_at: &impl Fn(usize) -> Option<[usize; 3]>,
    k: usize,
    flat_vertex: &impl Fn(usize) -> bool,
    rim: &mut Vec<usize>,
) -> Option<usize> {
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
    rim.clear();
    rim.extend([apex, first, second]);
    let mut end = k + 1;
    while let Some(next) = tri_at(end) {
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
    (end - k >= 3).then_some(end)
}

/// If triangles `t` and `u` form an axis-aligned rectangle whose texture coordinates follow
/// the axes and whose colour is constant or varies along one axis, returns its low and high
/// corners and its colour. The geometry is judged on the snapped positions alone (as
/// everything else preparing does), so a mesh moved by whole pixels takes the same path.
pub(super) fn as_quad(
    vs: &[Vertex],
    corners: &[Option<Corner>],
    t: [usize; 3],
    u: [usize; 3],
) -> Option<(Corner, Corner, QuadColour)> {
    let mut idx = [t[0], t[1], t[2], 0];
    let mut extra = u.iter().copied().filter(|i| !t.contains(i));
    let (Some(fourth), None) = (extra.next(), extra.next()) else {
        return None;
    };
    idx[3] = fourth;
    let c = [
        corners[idx[0]]?,
        corners[idx[1]]?,
        corners[idx[2]]?,
        corners[idx[3]]?,
    ];
    let colours = idx.map(|i| vs[i].color);
    let xs = c.map(|k| k.at.x);
    let ys = c.map(|k| k.at.y);
    let (x0, x1) = (
        *xs.iter().min().expect("four"),
        *xs.iter().max().expect("four"),
    );
    let (y0, y1) = (
        *ys.iter().min().expect("four"),
        *ys.iter().max().expect("four"),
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
    for (x, colour) in c.iter().zip(colours) {
        let cx = if x.at.x == x0 {
            0
        } else if x.at.x == x1 {
            1
        } else {
            return None;
        };
        let cy = if x.at.y == y0 {
            0
        } else if x.at.y == y1 {
            1
        } else {
            return None;
        };
        seen |= 1 << (cx + 2 * cy);
        colour_at[cx][cy] = Some(colour);
        for (slot, value) in [(&mut u_at[cx], x.uv[0]), (&mut v_at[cy], x.uv[1])] {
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
    let mut shared = u.iter().filter(|i| t.contains(i)).map(|&i| corners[i]);
    let (Some(Some(p)), Some(Some(q))) = (shared.next(), shared.next()) else {
        return None;
    };
    if p.at.x == q.at.x || p.at.y == q.at.y {
        return None;
    }
    Some((lo?, hi?, colour))
}

/// A quad's colour: constant, or linear along one axis.
#[derive(Clone, Copy, Debug)]
pub(super) enum QuadColour {
    Flat(Color32),
    AlongX([Color32; 2]),
    AlongY([Color32; 2]),
}

/// The texel offset of a quad whose texels map one to one onto whole display pixels, or
/// `None`. Tolerance 1/1024 of a texel: bilinear weights are quantized to 1/256, so within it
/// filtering would return the texel itself.
pub(super) fn aligned_texels(texture: &Texture, lo: &Corner, hi: &Corner) -> Option<(i64, i64)> {
    const ONE: f32 = 256.0;
    let axis = |p0: i64, p1: i64, t0: f32, t1: f32, size: usize| -> Option<i64> {
        let (p0, p1) = (p0 as f32 / ONE, p1 as f32 / ONE);
        let (t0, t1) = (t0 * size as f32, t1 * size as f32);
        let near = |a: f32, b: f32| (a - b).abs() < 1.0 / 1024.0;
        // (`mesh::round`, not the library's call: this target has no rounding instruction.
        // They differ on ties only: there `near` fails for `p0` and `t0`, and `p1` below
        // rounds up, which can only refuse the fast path.)
        let (whole_p0, whole_t0) = (mesh::round(p0), mesh::round(t0));
        // One texel per pixel, and the quad's corners on whole pixels and whole texels.
        if !(near(t1 - t0, p1 - p0) && near(p0, whole_p0 as f32) && near(t0, whole_t0 as f32)) {
            return None;
        }
        let offset = whole_t0 - whole_p0;
        // Every texel read stays inside the texture.
        let first = whole_p0 + offset;
        let last = mesh::round(p1) - 1 + offset;
        (first >= 0 && last < size as i64).then_some(offset)
    };
    Some((
        axis(lo.at.x, hi.at.x, lo.uv[0], hi.uv[0], texture.width)?,
        axis(lo.at.y, hi.at.y, lo.uv[1], hi.uv[1], texture.height)?,
    ))
}

/// Turns a mesh into items: quads where two triangles make an axis-aligned rectangle,
/// triangles otherwise, with everything that does not depend on the phase worked out once.
pub(super) fn prepare_mesh(
    texture: &Texture,
    (vs, indices): (&[Vertex], &[u32]),
    (from, stop): (usize, &mut dyn FnMut(usize) -> bool),
    (out, spans): (&mut Vec<Item>, &mut Vec<Span>),
    corners: &[Option<Corner>],
    walk: &mut Walk,
) -> Parsed {
    let Walk {
        rim,
        points,
        polygons,
    } = walk;
    if !indices.len().is_multiple_of(3) {
        return Parsed {
            stopped: None,
            problem: Some(format!(
                "mesh has {} indices, not a multiple of 3; the rest skipped",
                indices.len()
            )),
        };
    }
    let mut problem = None;
    let count = indices.len() / 3;
    // How far the item being made has looked: one past the last triangle it read, or
    // `u32::MAX` once it looked past the last one (then it depends on the count too).
    let reach = std::cell::Cell::new(0u32);
    let tri_at = |k: usize| -> Option<[usize; 3]> {
        if k >= count {
            reach.set(u32::MAX);
            return None;
        }
        reach.set(reach.get().max(k as u32 + 1));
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
    let mut k = from;
    while k < count {
        if stop(k) {
            return Parsed {
                stopped: Some(k),
                problem,
            };
        }
        reach.set(0);
        let before = out.len();
        let start = k;
        let Some(t) = tri_at(k) else {
            problem = Some(format!(
                "mesh index out of range (of {} vertices); triangle skipped",
                vs.len()
            ));
            k += 1;
            continue;
        };
        // Fast path: two triangles that make an axis-aligned rectangle.
        if let Some(u) = tri_at(k + 1)
            && let Some((lo, hi, colour)) = as_quad(vs, corners, t, u)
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
            spans.push(Span::new(start, k, reach.get()));
            continue;
        }
        // Fast path: a flat fan [apex, r_i, r_i+1], [apex, r_i+1, r_i+2], ... (egui's convex
        // fills) drawn as one convex polygon.
        // (Texture coordinates compared as plain floats: epaint's `Pos2` equality asserts,
        // in debug builds, that neither is NaN.)
        let uv = |i: usize| [vs[i].uv.x, vs[i].uv.y];
        let flat_vertex = |i: usize| vs[i].color == vs[t[0]].color && uv(i) == uv(t[0]);
        if t.iter().all(|&i| flat_vertex(i))
            && let Some(end) = fan_at(&tri_at, k, &flat_vertex, rim)
            && {
                points.clear();
                points.extend(rim.iter().map_while(|&i| corners[i].map(|c| c.at)));
                points.len() == rim.len()
            }
            && let Some(polygon) = mesh::ConvexPolygon::new_in(points, polygons.pop())
        {
            let uv = [vs[rim[0]].uv.x, vs[rim[0]].uv.y];
            let colour = modulate(vs[rim[0]].color, sample(uv, texture.options.magnification));
            out.push(Item::Polygon(polygon, colour));
            k = end;
            spans.push(Span::new(start, k, reach.get()));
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
            (Some(t), None) => planes(&c, |corner, k| {
                f64::from(corner.colour[k]) * f64::from(t[k]) / 255.0
            })
            .map(|ch| Planes {
                origin: [c[0].at.x as f32 / 256.0, c[0].at.y as f32 / 256.0],
                at_origin: ch.map(|p| p[0]),
                along_x: ch.map(|p| p[1]),
                along_y: ch.map(|p| p[2]),
            }),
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
        if out.len() > before {
            spans.push(Span::new(start, k, reach.get()));
        }
    }
    Parsed {
        stopped: None,
        problem,
    }
}

/// Where [`prepare_mesh`] stopped: at the triangle `stop` chose, or at the end (`None`), and
/// the last problem it met (the triangles it skipped).
pub(super) struct Parsed {
    pub(super) stopped: Option<usize>,
    pub(super) problem: Option<String>,
}

/// The triangles one item was made from: its first, the one after it (where the next item
/// starts, or a triangle that made none), and one past the last one its making looked at,
/// `u32::MAX` if it looked past the mesh's last triangle (its making then depended on how
/// many there are). An item is made the same from the same triangles from `start` to `read`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Span {
    pub(super) start: u32,
    pub(super) next: u32,
    pub(super) read: u32,
}

impl Span {
    fn new(start: usize, next: usize, read: u32) -> Span {
        let at = |k: usize| u32::try_from(k).expect("a mesh's triangles fit u32: its indices do");
        Span {
            start: at(start),
            next: at(next),
            read,
        }
    }

    /// The same span in a mesh with `by` more triangles before it.
    fn shifted(self, by: i64) -> Span {
        let at = |k: u32| (i64::from(k) + by) as u32;
        Span {
            start: at(self.start),
            next: at(self.next),
            read: if self.read == u32::MAX {
                u32::MAX
            } else {
                at(self.read)
            },
        }
    }
}
