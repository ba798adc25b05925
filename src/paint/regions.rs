//! Painting a tick's regions with a painter that can be called from several threads at once:
//! separate regions into phase images of their own, and a full-resolution render in bands.

use crate::bands::{self, Cut};
use crate::geometry::PixelRect;
use crate::target::{PhaseTarget, Shared};

/// Paints `rects` with `paint`, at once on the pool's threads (see
/// [`for_each_with_scratch`](crate::bands::for_each_with_scratch)), each into a scratch target
/// from `scratch` that follows `like` (its geometry, phase and permutations), and leaves in
/// `bytes[i]` the bytes of `rects[i]`'s blocks, as [`PhaseTarget::region_bytes_into`] gives
/// them (`bytes` grows to hold them all; its buffers are kept from tick to tick). Painting a
/// region into a target of the same geometry gives the same pixels as painting it into `like`.
pub(crate) fn paint_apart(
    paint: Shared<'_>,
    like: &PhaseTarget,
    scratch: &mut Vec<PhaseTarget>,
    rects: &[PixelRect],
    background: [u8; 4],
    bytes: &mut Vec<Vec<u8>>,
) {
    if bytes.len() < rects.len() {
        bytes.resize_with(rects.len(), Vec::new);
    }
    bands::for_each_with_scratch(
        rects.iter().zip(bytes.iter_mut()),
        scratch,
        || like.clone(),
        |(rect, out), target| {
            target.follow(like);
            target.clear_region(*rect, background);
            target.set_clip(*rect);
            paint(target);
            target.region_bytes_into(*rect, out);
        },
    );
}

/// Paints `bounds` of the full-resolution target `full` with `paint`, in one band of rows a
/// thread, each into a scratch target of the same geometry from `scratch`, and copies the
/// bands in (through `bytes`, kept from tick to tick). Each band pays for every shape that
/// reaches it, whole (a shape is culled, not cut), so bands are few: one a thread.
pub(crate) fn paint_full_in_bands(
    paint: Shared<'_>,
    full: &mut PhaseTarget,
    scratch: &mut Vec<PhaseTarget>,
    bounds: PixelRect,
    background: [u8; 4],
    bytes: &mut Vec<Vec<u8>>,
) {
    let cut = Cut::one_per_thread(bounds.y0 as usize..bounds.y1 as usize);
    let bands = || {
        cut.bands().map(|rows| PixelRect {
            y0: rows.start as u32,
            y1: rows.end as u32,
            ..bounds
        })
    };
    let count = bands().count();
    if bytes.len() < count {
        bytes.resize_with(count, Vec::new);
    }
    let like = &*full;
    bands::for_each_with_scratch(
        bands().zip(bytes.iter_mut()),
        scratch,
        || like.clone(),
        |(band, out), target| {
            target.follow(like);
            target.clear_region(band, background);
            target.set_clip(band);
            paint(target);
            target.region_bytes_into(band, out);
        },
    );
    for (band, bytes) in bands().zip(bytes.iter()) {
        full.set_region_bytes(band, bytes);
    }
}
