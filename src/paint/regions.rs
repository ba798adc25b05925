//! Painting a tick's regions with a painter that can be called from several threads at once:
//! separate regions into phase images of their own, and a full-resolution render in bands.

use crate::bands::{self, Cut};
use crate::geometry::PixelRect;
use crate::target::{PhaseTarget, Shared};

/// Paints `rects` with `paint`, at once on the pool's threads (see
/// [`map_with_scratch`](crate::bands::map_with_scratch)), each into a scratch target from
/// `scratch` that follows `like` (its geometry, phase and permutations); returns the bytes of
/// each rectangle's blocks, as [`PhaseTarget::region_bytes`] gives them, in order. Painting a
/// region into a target of the same geometry gives the same pixels as painting it into `like`.
pub(crate) fn paint_apart(
    paint: Shared<'_>,
    like: &PhaseTarget,
    scratch: &mut Vec<PhaseTarget>,
    rects: &[PixelRect],
    background: [u8; 4],
) -> Vec<Vec<u8>> {
    bands::map_with_scratch(
        rects,
        scratch,
        || like.clone(),
        |rect, target| {
            target.follow(like);
            target.clear_region(*rect, background);
            target.set_clip(*rect);
            paint(target);
            target.region_bytes(*rect)
        },
    )
}

/// Paints `bounds` of the full-resolution target `full` with `paint`, in one band of rows a
/// thread, each into a scratch target of the same geometry from `scratch`, and copies the
/// bands in. Each band pays for every shape that reaches it, whole (a shape is culled, not
/// cut), so bands are few: one a thread.
pub(crate) fn paint_full_in_bands(
    paint: Shared<'_>,
    full: &mut PhaseTarget,
    scratch: &mut Vec<PhaseTarget>,
    bounds: PixelRect,
    background: [u8; 4],
) {
    let cut = Cut::one_per_thread(bounds.y0 as usize..bounds.y1 as usize);
    let bands: Vec<PixelRect> = cut
        .bands()
        .map(|rows| PixelRect {
            y0: rows.start as u32,
            y1: rows.end as u32,
            ..bounds
        })
        .collect();
    let bytes = paint_apart(paint, full, scratch, &bands, background);
    for (band, bytes) in bands.iter().zip(&bytes) {
        full.set_region_bytes(*band, bytes);
    }
}
