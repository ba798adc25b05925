//! Ticks of recorded tiny-skia content: the compositor compares each recording with the last
//! and damages what changed.

use super::Compositor;
use crate::geometry::PixelRect;
use crate::paint::recording::{Bounds, DiffScratch, Recording, Signature, diff};
use crate::report::TickReport;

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
        // A phase pixel's footprint reaches `n` display pixels, anti-aliasing one more.
        let margin = self.settings.grid.n() as f32 + 2.0;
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
                Bounds::Rect(r) if !all => {
                    let rect = PixelRect::covering(
                        r.left() - margin,
                        r.top() - margin,
                        r.right() + margin,
                        r.bottom() + margin,
                        size,
                    );
                    self.tiles.damage(&rect, refine);
                }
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
        // On the regular grid a phase pixel samples its own display pixel: where the
        // recording draws a tile exactly at every phase, its phases need no refinement.
        let n = self.settings.grid.n();
        if n > 1 && self.settings.variant == crate::variant::Variant::Regular {
            let size = self.display.size();
            let (exact, side, cols, rows) = self.tiles.exact_content();
            recording.exact_tiles(n, size, (side, cols, rows), exact);
        }
        let report = self.tick_shared(|target| recording.play(&mut target.canvas()));
        // It holds for this recording only (a tick that planned nothing left it).
        self.tiles.exact_content().0.clear();
        report
    }
}
