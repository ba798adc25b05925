//! The compositor: owns the schedule, the phase target and the display, and runs one tick.

use crate::Error;
use crate::display::Display;
use crate::geometry::Size;
use crate::grid::{Grid, Phase};
use crate::present::{PresentStats, PresentTracker};
use crate::resolve::{ResolveMode, convert, resolve};
use crate::schedule::Schedule;
use crate::target::PhaseTarget;

/// How a [`Compositor`] renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    grid: Grid,
    background: [u8; 4],
}

impl Settings {
    /// The settings for `grid`, with the default background.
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
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            grid: Grid::default(),
            background: [0, 0, 0, 255],
        }
    }
}

/// What one tick did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TickReport {
    /// The tick's number, counting from 0 (saturating at `u64::MAX`).
    pub tick: u64,
    /// The phase it rendered.
    pub phase: Phase,
    /// How the phase image was written into the display.
    pub mode: ResolveMode,
}

/// Practically frameless rendering of one display.
///
/// Each [`tick`](Compositor::tick) clears the phase target, lets the caller paint into it and
/// resolves it into the persistent display. With an `n x n` grid a still scene reaches full
/// resolution after `n^2` ticks; anything that moves is shown at `n^2` tick times at once.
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
///     compositor.tick(|target| {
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
    display: Display,
    needs_fill: bool,
    presents: PresentTracker,
}

impl Compositor {
    /// A compositor for a display of `size`. The display starts as the background colour.
    pub fn new(size: Size, settings: Settings) -> Compositor {
        Compositor {
            settings,
            schedule: Schedule::new(settings.grid),
            target: PhaseTarget::new(size, settings.grid),
            display: Display::new(size, background_pixel(settings.background)),
            needs_fill: true,
            presents: PresentTracker::default(),
        }
    }

    /// Like [`Compositor::new`], with the tick counter starting at `tick`.
    pub fn starting_at_tick(size: Size, settings: Settings, tick: u64) -> Compositor {
        let mut c = Compositor::new(size, settings);
        c.schedule = Schedule::starting_at(settings.grid, tick);
        c
    }

    /// Renders one tick: clears the phase target to the background, calls `paint` with it,
    /// and resolves it into the display.
    pub fn tick(&mut self, paint: impl FnOnce(&mut PhaseTarget)) -> TickReport {
        let tick = self.schedule.ticks();
        let phase = self.schedule.advance();
        self.target.begin(tick, phase, self.settings.background);
        paint(&mut self.target);
        let mode = if self.needs_fill {
            ResolveMode::Fill
        } else {
            ResolveMode::Scatter
        };
        resolve(&self.target, &mut self.display, mode);
        self.needs_fill = false;
        self.presents.record_tick(phase.index(), mode);
        TickReport { tick, phase, mode }
    }

    /// Changes the display size. The display is cleared to the background and the next tick
    /// fills every block, so no stale pixel is ever shown; it converges again after `n^2`
    /// ticks. Resizing to the current size does nothing.
    pub fn resize(&mut self, size: Size) {
        if size == self.display.size() {
            return;
        }
        self.target.reshape(size, self.settings.grid);
        self.display
            .reset(size, background_pixel(self.settings.background));
        self.needs_fill = true;
        self.presents.record_reset();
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
        self.needs_fill = true;
        self.presents.record_reset();
    }

    /// Copies the display into a window buffer of the same size, writing only what the buffer
    /// lacks. `age` is the buffer's age as softbuffer reports it: 0 for unknown contents
    /// (everything is copied), `k` when it holds the frame presented `k` presents ago.
    ///
    /// # Errors
    /// [`Error::BufferSize`] if `buffer` does not hold exactly `width * height` pixels; the
    /// buffer is then left untouched.
    pub fn present_into(&mut self, buffer: &mut [u32], age: u8) -> Result<PresentStats, Error> {
        self.presents
            .present(&self.display, self.settings.grid, buffer, age)
    }

    /// The display as it stands after the last tick.
    pub fn display(&self) -> &Display {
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

fn background_pixel(rgba: [u8; 4]) -> u32 {
    convert(u32::from_le_bytes(rgba))
}
