//! Occlusion: the pixels of flat fills that a later opaque fill surely overwrites are skipped.

use super::*;

impl EguiRasterizer {
    /// Occlusion: where a later opaque fill (a window's or panel's background, a fan or a
    /// flat quad) surely overwrites a flat fill drawn before it (the window's shadow, a window further back),
    /// the earlier fill skips those pixels. What is shown does not change, since an opaque
    /// colour replaces whatever is under it; the blending is saved.
    pub(super) fn hide_occluded(&mut self) {
        /// Occluders smaller than this (in display pixels) save less than they cost a row.
        const MIN_AREA: i64 = 1024;
        // Each batch knows its opaque items and its polygons (`Batch::index_items`), so a
        // kept batch's other items are not read. Places count items in drawing order over
        // all batches. (A batch reused from the last frame comes with last frame's hidden
        // parts: they are worked out again, and its clip may be new.)
        let mut occluders = std::mem::take(&mut self.scratch.occluders);
        occluders.clear();
        let mut first = 0;
        for b in &mut self.batches {
            for &k in &b.polygons {
                if let Item::Polygon(p, _) = &mut b.items[k as usize] {
                    p.unhide();
                }
            }
            for &(k, covered) in &b.opaque {
                let r = covered.intersect(b.clip);
                if r.area() >= MIN_AREA {
                    occluders.push((first + k as usize, r));
                }
            }
            first += b.items.len();
        }
        self.opaque.clear();
        self.opaque.extend(occluders.iter().map(|&(_, r)| r));
        if occluders.is_empty() {
            self.scratch.occluders = occluders;
            return;
        }
        let mut overlaps = std::mem::take(&mut self.scratch.overlaps);
        let mut first = 0;
        for b in &mut self.batches {
            for &k in &b.polygons {
                let i = first + k as usize;
                let Item::Polygon(p, _) = &mut b.items[k as usize] else {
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
                // The largest overlaps first. (A stable sort of a few elements sorts on the
                // stack.)
                overlaps.sort_by_key(|&(a, _)| std::cmp::Reverse(a));
                for &(_, r) in overlaps.iter() {
                    if !p.hide(r) {
                        break;
                    }
                }
            }
            first += b.items.len();
        }
        self.scratch.occluders = occluders;
        self.scratch.overlaps = overlaps;
    }
}

impl EguiRasterizer {
    /// The part of `rect` (display pixels) where what is painted under the prepared frame
    /// may show: `rect` with every edge strip that one of the frame's opaque fills covers
    /// cut off, until none is left to cut; `None` when nothing of it shows. Every pixel of
    /// `rect` outside the part is covered by an opaque flat fill, which replaces whatever is
    /// under it. (A part that several fills cover only together is kept: the result bounds
    /// what shows, it is not always the least such rectangle.)
    pub(super) fn showing_through(&self, rect: crate::PixelRect) -> Option<crate::PixelRect> {
        let mut r = PixelBox {
            x0: i64::from(rect.x0),
            y0: i64::from(rect.y0),
            x1: i64::from(rect.x1),
            y1: i64::from(rect.y1),
        };
        let mut cut = true;
        while cut && r.area() > 0 {
            cut = false;
            for b in &self.opaque {
                if b.y0 <= r.y0 && b.y1 >= r.y1 {
                    // A fill over the whole height: it cuts off the columns it covers at
                    // either end.
                    if b.x0 <= r.x0 && b.x1 > r.x0 {
                        r.x0 = b.x1.min(r.x1);
                        cut = true;
                    }
                    if b.x1 >= r.x1 && b.x0 < r.x1 {
                        r.x1 = b.x0.max(r.x0);
                        cut = true;
                    }
                }
                if b.x0 <= r.x0 && b.x1 >= r.x1 {
                    if b.y0 <= r.y0 && b.y1 > r.y0 {
                        r.y0 = b.y1.min(r.y1);
                        cut = true;
                    }
                    if b.y1 >= r.y1 && b.y0 < r.y1 {
                        r.y1 = b.y0.max(r.y0);
                        cut = true;
                    }
                }
                if r.area() == 0 {
                    return None;
                }
            }
        }
        (r.area() > 0).then_some(crate::PixelRect {
            x0: r.x0 as u32,
            y0: r.y0 as u32,
            x1: r.x1 as u32,
            y1: r.y1 as u32,
        })
    }
}
