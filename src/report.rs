//! The tick report: what one tick did, counted by the stages as they run.

use crate::grid::Phase;
use crate::resolve::ResolveMode;

/// What one tick did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TickReport {
    /// The tick's number, counting from 0 (saturating at `u64::MAX`).
    pub tick: u64,
    /// The phase it sampled.
    pub phase: Phase,
    /// How the phase image was written into the display: [`ResolveMode::Fill`] on the first
    /// tick after a reset, else [`ResolveMode::Scatter`].
    pub mode: ResolveMode,
    /// Painter calls: one per phase region painted, and one per cluster of overlapping
    /// full-resolution regions (painted as the cluster's bounding box); 0 for an idle tick.
    pub paint_calls: u32,
    /// Pixels of the images painted into that the regions cover: phase pixels for phase
    /// regions, display pixels for full-resolution ones.
    pub painted_pixels: u64,
    /// Of [`painted_pixels`](TickReport::painted_pixels), those painted at full resolution:
    /// refinement, crisp regions, what a budget takes, a cached region's render. They cost
    /// what full redraw pays for them at every grid.
    pub full_resolution_pixels: u64,
    /// Display pixels written by the resolve step.
    pub resolved_pixels: u64,
    /// True when some region was rendered at full resolution (refinement or a crisp region).
    pub refined: bool,
    /// True when, after this tick, no tile owes anything: the display is as converged as the
    /// settings make it. With a painter that converges exactly (the egui rasterizer), or with
    /// refinement, that is exactly what full redraw of the same content shows. Under a budget
    /// it is how often the budget let a tick show full redraw's pixels.
    pub settled: bool,
}

impl TickReport {
    /// True when the tick did nothing at all.
    pub fn is_idle(&self) -> bool {
        self.paint_calls == 0
    }
}
