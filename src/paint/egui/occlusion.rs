//! Occlusion: the pixels of flat fills that a later opaque fill surely overwrites are skipped.

use super::*;

impl EguiRasterizer {
    /// Occlusion: where a later opaque fill (a window's or panel's background) surely
    /// overwrites a flat fill drawn before it (the window's shadow, a window further back),
    /// the earlier fill skips those pixels. What is shown does not change, since an opaque
    /// colour replaces whatever is under it; the blending is saved.
    pub(super) fn hide_occluded(&mut self) {
        /// Occluders smaller than this (in display pixels) save less than they cost a row.
        const MIN_AREA: i64 = 1024;
        // Items in drawing order, each with its batch's clip. (A batch reused from the last
        // frame comes with last frame's hidden parts: they are worked out again.)
        let mut occluders = std::mem::take(&mut self.scratch.occluders);
        occluders.clear();
        let items = self.batches.iter_mut().flat_map(|b| {
            let clip = b.clip;
            b.items.iter_mut().map(move |item| (clip, item))
        });
        for (i, (clip, item)) in items.enumerate() {
            if let Item::Polygon(p, colour) = item {
                p.unhide();
                if colour[3] == 255
                    && let Some(r) = p.inscribed()
                    && r.intersect(clip).area() >= MIN_AREA
                {
                    occluders.push((i, r.intersect(clip)));
                }
            }
        }
        self.opaque.clear();
        self.opaque.extend(occluders.iter().map(|&(_, r)| r));
        if occluders.is_empty() {
            self.scratch.occluders = occluders;
            return;
        }
        let mut overlaps = std::mem::take(&mut self.scratch.overlaps);
        let items = self.batches.iter_mut().flat_map(|b| &mut b.items);
        for (i, item) in items.enumerate() {
            let Item::Polygon(p, _) = item else {
                continue;
            };
            let bounds = p.bounds();
            overlaps.clear();
            overlaps.extend(
                occluders
                    .iter()
                    .filter(|(j, _)| *j > i)
                    .map(|&(_, r)| (r.intersect(bounds).area(), r))
                    .filter(|&(a, _)| a >= MIN_AREA),
            );
            // The largest overlaps first. (A stable sort of a few elements sorts on the stack.)
            overlaps.sort_by_key(|&(a, _)| std::cmp::Reverse(a));
            for &(_, r) in overlaps.iter() {
                if !p.hide(r) {
                    break;
                }
            }
        }
        self.scratch.occluders = occluders;
        self.scratch.overlaps = overlaps;
    }
}
