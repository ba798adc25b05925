//! The compositor: owns the schedule, the phase target and the display, and runs one tick.

#[cfg(feature = "tiny-skia")]
mod recorded;
mod tick;

use crate::budget::{Budget, CostModel};
use crate::damage::Damage;
use crate::display::DisplayImage;
use crate::error::Error;
use crate::geometry::{PixelRect, Size};
use crate::grid::{Grid, Phase};
use crate::paint::PhasePainter;
use crate::permutations::Permutations;
use crate::pixel::{Rgba, rgba_to_xrgb};
use crate::plan::{Region, TickPlan};
use crate::present::{PresentStats, PresentTracker};
use crate::report::TickReport;
use crate::resolve::hole_bounds;
use crate::schedule::Schedule;
use crate::settings::Settings;
use crate::target::PhaseTarget;
use crate::tiles::Tiles;
use crate::variant::{HoleMode, Variant};

/// Practically frameless rendering of one display.
///
/// Each [`tick`](Compositor::tick) plans what the tick renders (a [`TickPlan`]), lets the
/// painter draw each planned region into the phase target and resolves it into the persistent
/// display. With an `n x n` grid a still scene reaches full resolution after `n^2` ticks;
/// anything that moves is shown at `n^2` tick times at once.
///
/// A running app changes its settings with [`set_settings`](Compositor::set_settings), or one
/// at a time with the setters it calls (`set_grid`, `set_variant`, `set_budget`,
/// `set_damage_tracking`, `set_refinement`, `set_background`): each keeps the display and
/// repaints only what the change calls for. Set everything else up front in [`Settings`].
///
/// With [damage tracking](Settings::with_damage_tracking), only the tiles of the display that
/// were [damaged](Compositor::damage) are painted: each owes the `n^2` phases, then one
/// full-resolution refinement, then costs nothing.
///
/// ```
/// # #[cfg(feature = "tiny-skia")] {
/// use frameless::{Compositor, Grid, Settings, Size};
/// use tiny_skia::{FillRule, Paint, PathBuilder, Transform};
///
/// let size = Size::new(64, 48).unwrap();
/// let mut compositor = Compositor::new(size, Settings::new(Grid::new(2).unwrap()));
/// let circle = PathBuilder::from_circle(32.0, 24.0, 16.0).unwrap();
/// let mut paint = Paint::default();
/// paint.set_color_rgba8(200, 80, 40, 255);
/// for _ in 0..4 {
///     compositor.tick(|target: &mut frameless::PhaseTarget| {
///         let mut canvas = target.canvas();
///         canvas.fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
///     });
/// }
/// // After n^2 = 4 ticks the centre of the circle is at full resolution.
/// assert_eq!(compositor.display().pixel(32, 24), Some(0x00c8_5028));
/// # }
/// ```
#[derive(Debug)]
pub struct Compositor {
    settings: Settings,
    schedule: Schedule,
    target: PhaseTarget,
    /// The full-resolution image that refined and crisp regions are painted into, made when
    /// first needed.
    full: Option<PhaseTarget>,
    display: DisplayImage,
    needs_fill: bool,
    presents: PresentTracker,
    tiles: Tiles,
    plan: TickPlan,
    /// The randomized grid's permutations, made when that variant is chosen.
    permutations: Option<std::sync::Arc<Permutations>>,
    /// The crisp rectangles the caller asked for (the bleeding hole's crisp mode adds its own).
    crisp: Vec<PixelRect>,
    /// What the last recording given to [`Compositor::damage_recording`] drew, for the next
    /// to be compared with.
    #[cfg(feature = "tiny-skia")]
    recorded: recorded::Recorded,
    /// What a tick works with, kept from tick to tick so that a warm tick allocates nothing.
    scratch: tick::TickScratch,
    /// What each painter cost per pixel and per call in recent ticks, for a time budget.
    costs: CostModel,
    /// With the automatic grid: the grid it would pick, and for how many painting ticks in a
    /// row it has.
    grid_wanted: (Grid, u32),
    /// Painting ticks since the last that rendered at full resolution: a time budget that
    /// has not seen one for [`PROBE_AFTER`](crate::budget::PROBE_AFTER) tries one tile, so
    /// that a full-resolution cost measured too high once is measured again.
    since_full: u32,
    /// How many painting ticks without one make a probe now (doubling after each probe that
    /// did not fit).
    probe_after: u32,
}

impl Compositor {
    /// A compositor for a display of `size`. The display starts as the background colour.
    pub fn new(size: Size, settings: Settings) -> Compositor {
        let schedule = Schedule::new(settings.grid);
        let mut tiles = Tiles::new(size, settings.grid);
        tiles.damage_all(settings.refinement);
        let mut c = Compositor {
            settings,
            target: PhaseTarget::new(size, settings.grid),
            full: None,
            display: DisplayImage::new(size, background_pixel(settings.background)),
            needs_fill: true,
            presents: PresentTracker::default(),
            tiles,
            plan: TickPlan {
                tick: 0,
                grid: settings.grid,
                phase: schedule.peek(),
                regions: Vec::new(),
            },
            schedule,
            permutations: None,
            crisp: Vec::new(),
            #[cfg(feature = "tiny-skia")]
            recorded: recorded::Recorded::default(),
            scratch: tick::TickScratch::default(),
            costs: CostModel::default(),
            grid_wanted: (settings.grid, 0),
            since_full: 0,
            probe_after: crate::budget::PROBE_AFTER,
        };
        c.prepare_full_target();
        c.apply_variant();
        c
    }

    /// Like [`Compositor::new`], with the tick counter starting at `tick`.
    pub fn starting_at_tick(size: Size, settings: Settings, tick: u64) -> Compositor {
        let mut c = Compositor::new(size, settings);
        c.schedule = Schedule::starting_at(settings.grid, tick);
        c
    }

    /// Reports that the pixels of `rect` may have changed since the last tick. Only read with
    /// [damage tracking](Settings::with_damage_tracking); without it everything is taken as
    /// changed every tick. Parts outside the display are ignored.
    pub fn damage(&mut self, rect: PixelRect) {
        self.tiles.damage(&rect, self.settings.refinement);
    }

    /// Reports `damage`: [`damage_all`](Compositor::damage_all) for [`Damage::All`],
    /// [`damage`](Compositor::damage) for each rectangle of [`Damage::Rects`].
    pub fn add_damage(&mut self, damage: &Damage) {
        match damage {
            Damage::All => self.damage_all(),
            Damage::Rects(rects) => rects.iter().for_each(|r| self.damage(*r)),
        }
    }

    /// Reports that anything may have changed (for example, the scene was replaced).
    pub fn damage_all(&mut self) {
        self.tiles.damage_all(self.settings.refinement);
    }

    /// Makes the tiles that `rects` touch crisp: when damaged they are rendered at full
    /// resolution at once, with no blur and no fade, instead of owing the `n^2` phases (for
    /// text a user must read while things move, a caret). Replaces the previous crisp set.
    pub fn set_crisp(&mut self, rects: &[PixelRect]) {
        self.crisp.clear();
        self.crisp.extend_from_slice(rects);
        self.apply_crisp();
    }

    fn apply_crisp(&mut self) {
        let n = self.settings.grid.n();
        match self.settings.variant {
            Variant::Hole(hole) if hole.mode == HoleMode::Crisp => {
                let mut rects = self.crisp.clone();
                rects.push(hole_bounds(&hole, n, self.display.size()));
                self.tiles.set_crisp(&rects);
            }
            _ => self.tiles.set_crisp(&self.crisp),
        }
    }

    /// Switches to another variant from the next tick on. The display is kept: each block
    /// changes over as its pixels are next written, so nothing is shown that is neither the
    /// old display nor newly painted.
    pub fn set_variant(&mut self, variant: Variant) {
        if variant != self.settings.variant {
            self.settings.variant = variant;
            self.apply_variant();
            // Refined tiles are exact under any variant; tiles still owing keep owing.
        }
    }

    /// Makes what the variant needs: the permutations, the hole's crisp tiles.
    fn apply_variant(&mut self) {
        let (size, grid) = (self.display.size(), self.settings.grid);
        if let Variant::Random { seed } = self.settings.variant
            && !self
                .permutations
                .as_ref()
                .is_some_and(|p| p.fits(size, grid, seed))
        {
            self.permutations = Some(std::sync::Arc::new(Permutations::new(size, grid, seed)));
        }
        // Phase pixels are resolved (and, by painters that can, sampled) through them.
        let random = matches!(self.settings.variant, Variant::Random { .. });
        self.target
            .set_permutations(self.permutations.clone().filter(|_| random));
        self.apply_crisp();
    }

    /// True when nothing is owed: with damage tracking, every damaged tile has had its phases
    /// (and its refinement, if on), so ticks are idle until new damage.
    pub fn is_settled(&self) -> bool {
        self.settings.damage_tracking && !self.needs_fill && self.tiles.is_settled()
    }

    /// What the last tick did, region by region.
    pub fn last_plan(&self) -> &TickPlan {
        &self.plan
    }

    /// Renders one tick: plans it, and for each planned phase region clears it to the
    /// background, lets `paint` draw into it (with [`PhaseTarget::clip`] set to the region)
    /// and resolves it into the display. The tick's full-resolution regions (refinement,
    /// crisp tiles) are painted in one more call per cluster of overlapping regions, over the
    /// cluster's bounding box, and copied in. An
    /// idle tick (nothing owed) calls nothing. Without damage tracking, this is one call that
    /// paints a phase of the whole display.
    pub fn tick(&mut self, mut paint: impl FnMut(&mut PhaseTarget)) -> TickReport {
        self.run_tick(&mut paint, None)
    }

    /// The same tick with any [`PhasePainter`]: the
    /// [`EguiRasterizer`](crate::EguiRasterizer) (`&mut rasterizer`) or a type of yours, whose
    /// [`Capabilities`](crate::Capabilities) decide what is refined and whether the regular
    /// grid paints straight into the display. `tick(f)` is `tick_with(&mut f)`; it exists because a
    /// closure passed where only `PhasePainter` is asked for cannot have its argument's type
    /// inferred.
    pub fn tick_with<P: PhasePainter + ?Sized>(&mut self, painter: &mut P) -> TickReport {
        self.run_tick(painter, None)
    }

    /// [`Compositor::tick`] with a painter that can be called from several threads at once
    /// (`Fn + Sync`: it draws the same scene from shared data). With the `parallel` feature
    /// and more than one thread in rayon's pool, the regions of a tick (damaged tiles) are
    /// painted at once, each thread into a phase image of its own, and a full-resolution
    /// render (refinement, crisp tiles) in bands of rows the same way; the regions' pixels
    /// are then copied in. Painting a region into a phase image of the same geometry gives
    /// the same pixels, so the display is byte for byte what [`tick`](Compositor::tick)
    /// shows. A tick that paints one region is painted by one thread.
    pub fn tick_shared(&mut self, paint: impl Fn(&mut PhaseTarget) + Sync) -> TickReport {
        let mut serial = |target: &mut PhaseTarget| paint(target);
        self.run_tick(&mut serial, Some(&paint))
    }

    /// Keeps what this tick did, for [`last_plan`](Compositor::last_plan) (its regions' vector
    /// is reused by the next tick's plan).
    fn keep_plan(&mut self, tick: u64, phase: Phase, regions: Vec<Region>) {
        self.plan = TickPlan {
            tick,
            grid: self.settings.grid,
            phase,
            regions,
        };
    }

    /// Changes the display size. The display is cleared to the background and the next tick
    /// fills every block, so no stale pixel is ever shown; it converges again after `n^2`
    /// ticks. Resizing to the current size does nothing.
    pub fn resize(&mut self, size: Size) {
        if size == self.display.size() {
            return;
        }
        self.target.reshape(size, self.settings.grid);
        self.full = None;
        self.display
            .reset(size, background_pixel(self.settings.background));
        self.reset_tiles();
    }

    /// Switches to `settings` where they differ from the ones in force, each as its own
    /// setter does: [`set_grid`](Compositor::set_grid),
    /// [`set_variant`](Compositor::set_variant),
    /// [`set_damage_tracking`](Compositor::set_damage_tracking),
    /// [`set_refinement`](Compositor::set_refinement),
    /// [`set_background`](Compositor::set_background) and
    /// [`set_budget`](Compositor::set_budget), and the [automatic
    /// grid](Settings::auto_grid) is turned on or off. Settings that are the same change
    /// nothing. While the automatic grid stays on, the grid it picked is kept whatever grid
    /// `settings` names.
    pub fn set_settings(&mut self, settings: Settings) {
        self.set_budget(settings.budget);
        // The automatic grid keeps the grid it picked: the settings' grid is where it starts.
        if !(settings.auto_grid && self.settings.auto_grid) {
            self.set_grid(settings.grid);
        }
        self.settings.auto_grid = settings.auto_grid;
        self.set_variant(settings.variant);
        self.set_damage_tracking(settings.damage_tracking);
        self.set_refinement(settings.refinement);
        self.set_background(settings.background);
    }

    /// Changes the budget from the next tick on (`None`: the plain method at the grid); see
    /// [`Budget`]. What tiles owe is kept.
    pub fn set_budget(&mut self, budget: Option<Budget>) {
        self.settings = match budget {
            Some(b) => self.settings.with_budget(b),
            None => self.settings.without_budget(),
        };
        self.prepare_full_target();
    }

    /// Switches to another grid. The next tick fills every block of the new grid and starts
    /// its phase order; the display converges again after `n^2` ticks of the new grid.
    pub fn set_grid(&mut self, grid: Grid) {
        if grid == self.settings.grid {
            return;
        }
        self.settings.grid = grid;
        self.schedule.set_grid(grid);
        self.target.reshape(self.display.size(), grid);
        self.reset_tiles();
    }

    /// Changes the background colour (premultiplied RGBA8, clamped to valid as in
    /// [`Settings::with_background`]); everything is repainted over it.
    pub fn set_background(&mut self, premultiplied_rgba: [u8; 4]) {
        let settings = self.settings.with_background(premultiplied_rgba);
        if settings != self.settings {
            self.settings = settings;
            self.damage_all();
        }
    }

    /// [`Compositor::set_background`] from a straight-alpha colour.
    pub fn set_background_color(&mut self, color: Rgba) {
        self.set_background(color.premultiplied());
    }

    /// Turns refinement on or off from the next damage on; see [`Settings::refinement`].
    pub fn set_refinement(&mut self, on: bool) {
        self.settings.refinement = on;
    }

    /// Turns damage tracking on or off; see [`Settings::damage_tracking`]. Everything is
    /// taken as changed once, so nothing stale is kept.
    pub fn set_damage_tracking(&mut self, on: bool) {
        if on != self.settings.damage_tracking {
            self.settings.damage_tracking = on;
            self.prepare_full_target();
            self.damage_all();
        }
    }

    /// With damage tracking or a budget at `n > 1`, the full-resolution image is made up
    /// front, so that no tick pays for making it (and a time budget does not learn that
    /// cost as the painter's).
    fn prepare_full_target(&mut self) {
        let s = self.settings;
        if (s.damage_tracking || s.budget.is_some()) && s.grid.n() > 1 && self.full.is_none() {
            self.full = Some(full_target(self.display.size(), s.background));
        }
    }

    fn reset_tiles(&mut self) {
        self.prepare_full_target();
        // New tiles first: the variant's and the caller's crisp marks go onto them.
        self.tiles.reset(self.display.size(), self.settings.grid);
        self.apply_variant();
        self.tiles.damage_all(self.settings.refinement);
        self.needs_fill = true;
        self.presents.record_reset();
    }

    /// Copies the display into a window buffer of the same size, writing only what the buffer
    /// lacks. `age` is the buffer's age as softbuffer reports it: 0 for unknown contents
    /// (everything is copied), `k` when it holds the frame presented `k` presents ago.
    ///
    /// Each word is the display's `0x00RRGGBB` with its top byte set to `0xFF` (opaque): some
    /// compositors read that byte, though softbuffer's format leaves it unused.
    ///
    /// # Errors
    /// [`Error::BufferSize`] if `buffer` does not hold exactly `width * height` pixels; the
    /// buffer is then left untouched.
    pub fn present_into(&mut self, buffer: &mut [u32], age: u8) -> Result<PresentStats<'_>, Error> {
        self.presents
            .present(&self.display, self.settings.grid, buffer, age)
    }

    /// The display as it stands after the last tick.
    pub fn display(&self) -> &DisplayImage {
        &self.display
    }

    /// The display size.
    pub fn size(&self) -> Size {
        self.display.size()
    }

    /// The settings in force.
    pub fn settings(&self) -> Settings {
        self.settings
    }

    /// The number the next tick will have.
    pub fn next_tick(&self) -> u64 {
        self.schedule.ticks()
    }
}

/// The display-sized image refined and crisp regions are painted into, with every page
/// touched: a fresh allocation is mapped on first write, which a refining tick would pay for.
fn full_target(size: Size, background: [u8; 4]) -> PhaseTarget {
    let mut full = PhaseTarget::new(size, Grid::FULL);
    full.clear(background);
    full
}

fn background_pixel(rgba: [u8; 4]) -> u32 {
    rgba_to_xrgb(rgba)
}

#[cfg(test)]
mod tests;
