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

    /// At a 1 x 1 grid, renders one tick straight into the display: clears it to the
    /// background and lets `paint` draw `0x00RRGGBB` words of `size` into it, with no phase
    /// image and no resolve. For painters that write the display's format themselves (the
    /// egui rasterizer); the window runner's full redraw.
    pub(crate) fn tick_full_resolution(
        &mut self,
        paint: impl FnOnce(&mut [u32], Size),
    ) -> TickReport {
        debug_assert_eq!(
            self.settings.grid.n(),
            1,
            "only a 1x1 grid is full resolution"
        );
        let tick = self.schedule.ticks();
        let phase = self.schedule.advance();
        let size = self.display.size();
        let pixels = self.display.pixels_mut();
        pixels.fill(background_pixel(self.settings.background));
        paint(pixels, size);
        self.needs_fill = false;
        // Every pixel was written.
        self.presents.record_tick(phase.index(), ResolveMode::Fill);
        TickReport {
            tick,
            phase,
            mode: ResolveMode::Fill,
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_full_resolution_tick_shows_what_a_one_by_one_tick_shows() {
        let size = Size::new(7, 5).unwrap();
        let settings = Settings::new(Grid::new(1).unwrap()).with_background([10, 20, 30, 255]);
        // The same picture painted as RGBA bytes into the phase image, and as words.
        let lit = |x: usize, y: usize| (x + 2 * y).is_multiple_of(3);
        let mut through_target = Compositor::new(size, settings);
        let mut direct = Compositor::new(size, settings);
        for round in 0..3u8 {
            let colour = [200, round * 40, 7, 255];
            through_target.tick(|t| {
                for (i, px) in t.data_mut().chunks_exact_mut(4).enumerate() {
                    if lit(i % 7, i / 7) {
                        px.copy_from_slice(&colour);
                    }
                }
            });
            let report = direct.tick_full_resolution(|pixels, size| {
                assert_eq!(pixels.len(), size.area());
                for (i, px) in pixels.iter_mut().enumerate() {
                    if lit(i % 7, i / 7) {
                        *px = u32::from_be_bytes([0, colour[0], colour[1], colour[2]]);
                    }
                }
            });
            assert_eq!(report.tick, u64::from(round));
            assert_eq!(through_target.display(), direct.display(), "round {round}");
            // Not lit: the background, cleared every tick.
            assert_eq!(direct.display().pixel(1, 0), Some(0x000a_141e));
            // A buffer one present behind gets the whole display.
            let mut buffer = vec![0; size.area()];
            let stats = direct.present_into(&mut buffer, 1).unwrap();
            assert_eq!(stats.pixels_written, size.area(), "round {round}");
            assert_eq!(buffer, direct.display().pixels());
        }
    }
}
