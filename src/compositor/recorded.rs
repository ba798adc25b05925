//! Ticks of recorded tiny-skia content: the compositor compares each recording with the last
//! and damages what changed.

use super::Compositor;
use crate::geometry::PixelRect;
use crate::geometry::Size;
use crate::paint::recording::{Bounds, DiffScratch, Exactness, Recording, Signature, diff};
use crate::report::TickReport;
use crate::variant::Variant;

/// What the last recording given to [`Compositor::damage_recording`] drew, for the next to
/// be compared with, and the vectors a comparison works in (kept, so that a warm tick
/// allocates nothing).
#[derive(Debug, Default)]
pub(super) struct Recorded {
    last: Option<Vec<Signature>>,
    spare: Vec<Signature>,
    scratch: DiffScratch,
}

impl Compositor {
    /// Finds the damage of `recording` by itself: compares it with the recording given here
    /// last and damages the bounds of every call that moved, changed, appeared or went (see
    /// [`Recording`]). The first recording damages everything. Explicit
    /// [`damage`](Compositor::damage) can be reported beside it, for drawing the recording
    /// does not hold.
    pub fn damage_recording(&mut self, recording: &Recording) {
        // The last recording's calls and this one's, in the vectors of the two before.
        let mut recorded = std::mem::take(&mut self.recorded);
        let mut current = std::mem::take(&mut recorded.spare);
        current.clear();
        current.extend(recording.signatures());
        let Some(previous) = recorded.last.replace(current) else {
            self.recorded = recorded;
            self.damage_all();
            return;
        };
        let current = recorded.last.as_deref().expect("just stored");
        let n = self.settings.grid.n();
        let size = self.display.size();
        let refine = self.settings.refinement;
        let mut all = false;
        diff(
            &previous,
            current,
            &mut recorded.scratch,
            |bounds| match bounds {
                Bounds::Nothing => {}
                Bounds::Everywhere => all = true,
                Bounds::Rect(r) if !all => self.tiles.damage(&reach(r, n, size), refine),
                Bounds::Rect(_) => {}
            },
        );
        recorded.spare = previous;
        self.recorded = recorded;
        if all {
            self.damage_all();
        }
    }

    /// One tick of the content `recording` holds, with its damage found automatically:
    /// [`Compositor::damage_recording`], then a [`tick_shared`](Compositor::tick_shared) that
    /// plays the recording into every region planned (on every thread, with the `parallel`
    /// feature). An unchanged recording, once its tiles are
    /// refined, costs the comparison alone.
    pub fn tick_recording(&mut self, recording: &Recording) -> TickReport {
        self.damage_recording(recording);
        self.tick_recorded(recording, |target| recording.play(&mut target.canvas()))
    }

    /// [`tick_shared`](Compositor::tick_shared) with `paint`, which plays `recording` (its
    /// damage already found) and perhaps paints exactly over it (egui's UI above it, in a
    /// window): tiles that the recording paints exactly at every phase need no refinement.
    /// On the regular grid a phase pixel samples its own display pixel; worked out only
    /// while a tile owes something.
    pub(crate) fn tick_recorded(
        &mut self,
        recording: &Recording,
        paint: impl Fn(&mut crate::PhaseTarget) + Sync,
    ) -> TickReport {
        let n = self.settings.grid.n();
        let exactness = n > 1 && self.settings.variant == Variant::Regular;
        if exactness && !self.tiles.is_settled() {
            self.find_exact_tiles(recording);
        }
        let report = self.tick_shared(paint);
        self.tiles.end_exact_content();
        report
    }

    /// Tells the tiles which of them `recording` paints exactly at every phase of the
    /// regular grid (see [`Exactness`]).
    fn find_exact_tiles(&mut self, recording: &Recording) {
        let (n, size) = (self.settings.grid.n(), self.display.size());
        self.tiles.begin_exact_content();
        for (bounds, how) in recording.exactness(size) {
            let reached = match bounds {
                Bounds::Nothing => continue,
                Bounds::Everywhere => PixelRect::of_size(size),
                Bounds::Rect(r) => reach(r, n, size),
            };
            let covered = match how {
                Exactness::Keeps { hides } => {
                    if let Some(hidden) = hides {
                        self.tiles.hide_exactly(&hidden);
                    }
                    continue;
                }
                Exactness::Resets => {
                    self.tiles.begin_exact_content();
                    continue;
                }
                Exactness::Covers { rect, opaque } => Some((inside(rect, n, size), opaque)),
                Exactness::Breaks => None,
            };
            self.tiles.reach_exactly(&reached, covered);
        }
    }
}

/// The display pixels a call drawing within `r` can change: `r` grown by how far a phase
/// pixel's footprint reaches (`n` display pixels) and anti-aliasing one pixel more.
fn reach(r: tiny_skia::Rect, n: u32, size: Size) -> PixelRect {
    let margin = n as f32 + 2.0;
    PixelRect::covering(
        r.left() - margin,
        r.top() - margin,
        r.right() + margin,
        r.bottom() + margin,
        size,
    )
}

/// The display pixels that every phase pixel sampling them sees wholly inside `r`: `r`
/// shrunk by a phase pixel's footprint (`n`), where an edge at or past the display's border
/// reaches beyond it, as the canvas draws it.
fn inside(r: tiny_skia::Rect, n: u32, size: Size) -> PixelRect {
    let (w, h) = (size.width() as f32, size.height() as f32);
    let g = n as f32;
    let lo = |v: f32| if v <= 0.0 { 0.0 } else { (v + g).ceil() };
    let hi = |v: f32, max: f32| if v >= max { max } else { (v - g).floor() };
    let (x0, y0) = (lo(r.left()), lo(r.top()));
    let (x1, y1) = (hi(r.right(), w).max(x0), hi(r.bottom(), h).max(y0));
    PixelRect::covering(x0, y0, x1, y1, size)
}
