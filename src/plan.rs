//! The tick plan: what one tick does where, as one value that the tile planner (`tiles`) makes
//! and every stage reads.

use crate::geometry::PixelRect;
use crate::grid::{Grid, Phase};

/// How one region of the display is rendered in a tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Treatment {
    /// The phase is painted and each phase pixel is written over its whole `n x n` block:
    /// the first tick after the display was created, resized or switched to another grid, so
    /// that nothing stale or blank is shown.
    Fill,
    /// The phase is painted and each phase pixel is written to its one display pixel per
    /// block: the paper's method.
    Phase,
    /// Painted at full resolution into a display-sized image and copied: the region becomes
    /// exactly what full redraw shows. Used for refinement (a still region that has had all
    /// its phases) and for crisp regions (see [`Compositor::set_crisp`]).
    ///
    /// [`Compositor::set_crisp`]: crate::Compositor::set_crisp
    Full,
    /// Painted at full resolution into the compositor's cache (not shown), and the phase's
    /// pixels copied from there into the display: a still region of a painter whose phases
    /// are its full-resolution pixels (the egui rasterizer's), which owes more phases than a
    /// full-resolution render costs. Its later phases are [`Revealed`](Treatment::Revealed).
    /// The display shows what painting the phase shows.
    Cached,
    /// The phase's pixels copied from what a [`Cached`](Treatment::Cached) region put in the
    /// cache in an earlier tick (the region has not been damaged since): nothing painted.
    Revealed,
}

/// A rectangle of the display and how it is rendered this tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Region {
    /// The display pixels it covers. Phase regions are aligned to the grid's blocks.
    pub rect: PixelRect,
    /// What is done to them.
    pub treatment: Treatment,
}

/// Everything one tick does: the phase it samples and the regions it renders, each with its
/// treatment. A tick whose plan has no region is idle: nothing is painted, resolved or
/// presented.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TickPlan {
    pub(crate) tick: u64,
    pub(crate) grid: Grid,
    pub(crate) phase: Phase,
    pub(crate) regions: Vec<Region>,
}

impl TickPlan {
    /// The tick's number, counting from 0: the scene time of this tick.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// The grid in use.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// The phase that the tick's [`Treatment::Phase`] and [`Treatment::Fill`] regions sample
    /// (and that its [`Treatment::Cached`] and [`Treatment::Revealed`] regions show).
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The regions rendered, in the order they are painted. They do not overlap.
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// True when the tick does nothing at all.
    pub fn is_idle(&self) -> bool {
        self.regions.is_empty()
    }
}
