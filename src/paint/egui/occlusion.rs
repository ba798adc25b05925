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

/// The parts of a rectangle that opaque fills leave showing, at most
/// [`MAX_PARTS`](Showing::MAX_PARTS) (see [`EguiRasterizer::showing_through`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Showing {
    parts: [PixelBox; Showing::MAX_PARTS],
    len: usize,
}

impl Showing {
    /// Parts kept apart at most: a fill through the middle of one splits it in two only
    /// while there are fewer.
    pub(super) const MAX_PARTS: usize = 4;

    /// The parts, as display rectangles.
    pub(super) fn parts(&self) -> impl Iterator<Item = crate::PixelRect> + '_ {
        self.parts[..self.len].iter().map(|r| crate::PixelRect {
            x0: r.x0 as u32,
            y0: r.y0 as u32,
            x1: r.x1 as u32,
            y1: r.y1 as u32,
        })
    }
}

impl EguiRasterizer {
    /// The parts of `rect` (display pixels) where what is painted under the prepared frame
    /// may show: `rect` with every edge strip that one of the frame's opaque fills covers
    /// cut off, and split in two where a fill crosses it through the middle (from edge to
    /// edge: a side panel's background that leaves a column showing on either side), until
    /// none is left to cut; none when nothing of it shows. Every pixel of `rect` outside the
    /// parts is covered by an opaque flat fill, which replaces whatever is under it. (A part
    /// that several fills cover only together is kept, and past
    /// [`Showing::MAX_PARTS`] parts none is split: the parts bound what shows, they are not
    /// always the least such rectangles.)
    pub(super) fn showing_through(&self, rect: crate::PixelRect) -> Showing {
        let whole = PixelBox {
            x0: i64::from(rect.x0),
            y0: i64::from(rect.y0),
            x1: i64::from(rect.x1),
            y1: i64::from(rect.y1),
        };
        let mut showing = Showing {
            parts: [whole; Showing::MAX_PARTS],
            len: usize::from(whole.area() > 0),
        };
        let mut cut = true;
        while cut {
            cut = false;
            let mut i = 0;
            while i < showing.len {
                let mut r = showing.parts[i];
                for b in &self.opaque {
                    let room = showing.len < Showing::MAX_PARTS;
                    if b.y0 <= r.y0 && b.y1 >= r.y1 {
                        // A fill over the whole height: it cuts off the columns it covers at
                        // either end, or splits the part where it crosses the middle.
                        let mut span = [r.x0, r.x1];
                        let (cut_here, split) = cut_span(&mut span, [b.x0, b.x1], room);
                        [r.x0, r.x1] = span;
                        if let Some([x0, x1]) = split {
                            showing.parts[showing.len] = PixelBox { x0, x1, ..r };
                            showing.len += 1;
                        }
                        cut |= cut_here;
                    }
                    let room = showing.len < Showing::MAX_PARTS;
                    if b.x0 <= r.x0 && b.x1 >= r.x1 {
                        let mut span = [r.y0, r.y1];
                        let (cut_here, split) = cut_span(&mut span, [b.y0, b.y1], room);
                        [r.y0, r.y1] = span;
                        if let Some([y0, y1]) = split {
                            showing.parts[showing.len] = PixelBox { y0, y1, ..r };
                            showing.len += 1;
                        }
                        cut |= cut_here;
                    }
                    if r.area() == 0 {
                        break;
                    }
                }
                if r.area() == 0 {
                    // The last part takes its place, and is looked at next.
                    showing.len -= 1;
                    showing.parts[i] = showing.parts[showing.len];
                } else {
                    showing.parts[i] = r;
                    i += 1;
                }
            }
        }
        showing
    }
}

/// Cuts a part's span `[lo, hi)` along one axis by a fill over `fill` on that axis that
/// covers the part across the other: off either end the fill covers, or, with `room` for
/// another part, in two where it crosses the middle (the span keeps the first piece and the
/// second is returned). Returns whether it cut.
fn cut_span(span: &mut [i64; 2], fill: [i64; 2], room: bool) -> (bool, Option<[i64; 2]>) {
    let [f0, f1] = fill;
    let mut cut = false;
    if f0 <= span[0] && f1 > span[0] {
        span[0] = f1.min(span[1]);
        cut = true;
    }
    if f1 >= span[1] && f0 < span[1] {
        span[1] = f0.max(span[0]);
        cut = true;
    }
    if f0 > span[0] && f1 < span[1] && room {
        let second = [f1, span[1]];
        span[1] = f0;
        return (true, Some(second));
    }
    (cut, None)
}
