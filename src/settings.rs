//! Settings: how a compositor renders (grid, background, damage tracking, refinement,
//! variant, budget).

use crate::budget::Budget;
use crate::grid::Grid;
use crate::pixel::Rgba;
use crate::variant::Variant;

/// How a [`Compositor`](crate::Compositor) renders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    pub(crate) grid: Grid,
    pub(crate) background: [u8; 4],
    pub(crate) damage_tracking: bool,
    pub(crate) refinement: bool,
    pub(crate) variant: Variant,
    pub(crate) budget: Option<Budget>,
    pub(crate) auto_grid: bool,
}

impl Settings {
    /// The settings for `grid`, with the defaults for everything else.
    pub fn new(grid: Grid) -> Settings {
        Settings {
            grid,
            ..Settings::default()
        }
    }

    /// The grid, i.e. which fraction of the pixels each tick renders.
    /// Default: 2x2, the paper's grid.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// The premultiplied RGBA8 colour the phase image is cleared to before painters draw.
    /// Default: opaque black, `[0, 0, 0, 255]`.
    pub fn background(&self) -> [u8; 4] {
        self.background
    }

    /// Whether only reported damage is repainted ([`Compositor::damage`](crate::Compositor::damage)). Off, every tick
    /// treats the whole display as changed: a phase of everything, every tick, the paper's
    /// plain method. Default: `false`.
    pub fn damage_tracking(&self) -> bool {
        self.damage_tracking
    }

    /// Whether, with damage tracking, a still region that has had all its phases is rendered
    /// once more at full resolution, so that the display becomes exactly what full redraw
    /// shows, for every painter. Default: `true`.
    pub fn refinement(&self) -> bool {
        self.refinement
    }

    /// The paper's mapping from phase image to display. Default: [`Variant::Regular`].
    pub fn variant(&self) -> Variant {
        self.variant
    }

    /// What a tick may spend on rendering damaged tiles at full resolution beyond the grid's
    /// phase, or `None` for the plain method at the grid. Default: `None`.
    pub fn budget(&self) -> Option<Budget> {
        self.budget
    }

    /// Sets the budget; see [`Budget`]. A budget of zero is the same as none.
    pub fn with_budget(mut self, budget: Budget) -> Settings {
        self.budget = (!budget.is_zero()).then_some(budget);
        self
    }

    /// Takes the budget away: the plain method at the grid.
    pub fn without_budget(mut self) -> Settings {
        self.budget = None;
        self
    }

    /// Whether the compositor picks the grid itself, from 1 x 1 to 4 x 4: the finest grid at
    /// which one phase of the whole display fits the [budget](Settings::budget) (predicted
    /// for a time budget, counted for a pixel budget), so that what the budget cannot render
    /// at full resolution still keeps to it. It changes the grid only after the same choice
    /// held for [`AUTO_GRID_PATIENCE`](crate::AUTO_GRID_PATIENCE) ticks that painted, and
    /// goes finer only with a quarter of the budget to spare, so it does not hop between
    /// grids. The grid set is where it starts. Without a budget it does nothing. Default:
    /// `false`.
    pub fn auto_grid(&self) -> bool {
        self.auto_grid
    }

    /// Turns the automatic grid on or off; see [`Settings::auto_grid`].
    pub fn with_auto_grid(mut self, on: bool) -> Settings {
        self.auto_grid = on;
        self
    }

    /// Sets the variant; see [`Settings::variant`].
    pub fn with_variant(mut self, variant: Variant) -> Settings {
        self.variant = variant;
        self
    }

    /// Sets the grid.
    pub fn with_grid(mut self, grid: Grid) -> Settings {
        self.grid = grid;
        self
    }

    /// Sets the background, premultiplied RGBA8. A colour channel above the alpha is clamped
    /// to it, so the value is always valid premultiplied.
    pub fn with_background(mut self, premultiplied_rgba: [u8; 4]) -> Settings {
        let [r, g, b, a] = premultiplied_rgba;
        self.background = [r.min(a), g.min(a), b.min(a), a];
        self
    }

    /// Sets the background from a straight-alpha colour (what a toolkit user holds); it is
    /// premultiplied here. Equivalent to [`Settings::with_background`] with
    /// [`Rgba::premultiplied`].
    pub fn with_background_color(self, color: Rgba) -> Settings {
        self.with_background(color.premultiplied())
    }

    /// Turns damage tracking on or off; see [`Settings::damage_tracking`].
    pub fn with_damage_tracking(mut self, on: bool) -> Settings {
        self.damage_tracking = on;
        self
    }

    /// Turns refinement on or off; see [`Settings::refinement`].
    pub fn with_refinement(mut self, on: bool) -> Settings {
        self.refinement = on;
        self
    }
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            grid: Grid::default(),
            background: [0, 0, 0, 255],
            damage_tracking: false,
            refinement: true,
            variant: Variant::Regular,
            budget: None,
            auto_grid: false,
        }
    }
}
