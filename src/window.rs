//! Window: runs an app (egui, and content of its own below it) in a winit + softbuffer window,
//! presented through frameless, in the spirit of eframe's `run_native` (feature `window`), or
//! offscreen with the same egui frames, ticks and damage and no winit at all (feature
//! `offscreen`, which `window` includes).

use std::time::Duration;
#[cfg(feature = "window")]
use std::time::Instant;

#[cfg(feature = "window")]
use winit::event_loop::EventLoop;

use crate::display::DisplayImage;
#[cfg(feature = "window")]
use crate::error::Error;
use crate::grid::Grid;

mod app;
mod offscreen;
mod pace;
#[cfg(feature = "window")]
mod runner;
mod stage;

pub use app::{TickTimes, UiApp, WindowApp};
pub use offscreen::run_offscreen;
#[cfg(feature = "window")]
use pace::{InputClock, Pacer};
pub use pace::{Latency, TickRate};
#[cfg(feature = "window")]
use runner::{Runner, window_error};

/// How [`run_egui`] opens its window.
#[derive(Clone, Debug)]
pub struct WindowOptions {
    /// The window title. Default: `"frameless"`.
    pub title: String,
    /// The inner size in logical points. Default: 1280 x 800.
    pub size: (f64, f64),
    /// The grid (where [`auto_grid`](WindowOptions::auto_grid) is on: the one it starts
    /// at). Default: 2x2.
    pub grid: Grid,
    /// What a tick may spend on rendering damaged tiles at full resolution; see
    /// [`Budget`](crate::Budget). Offscreen, give [`Budget::Pixels`](crate::Budget::Pixels)
    /// for the same bytes on every machine. Default: `None`, the plain method at the grid.
    pub budget: Option<crate::Budget>,
    /// The compositor picks the grid to keep to the budget
    /// ([`Settings::with_auto_grid`](crate::Settings::with_auto_grid)). In a window with no
    /// budget of its own, the budget is half the tick interval (8.3 ms at 60 Hz): the other
    /// half is left to egui's layout and tessellation, mesh preparation and presenting,
    /// which no grid makes cheaper. Offscreen it needs a budget. Default: `false`.
    pub auto_grid: bool,
    /// Close the window after this many ticks, ticking continuously even once converged (for
    /// tests, screenshots and timing). Nothing ticks while the window is minimized, so the
    /// count pauses then. Default: `None`.
    pub exit_after_ticks: Option<u64>,
    /// Close the window after this much time, ticking only as needed (for tests of idling).
    /// Default: `None`.
    pub exit_after: Option<Duration>,
    /// How often the window may tick while there is work. Pacing changes when ticks happen,
    /// never what they draw. Default: [`TickRate::Display`], once per refresh of the
    /// window's monitor.
    pub tick_rate: TickRate,
    /// Offscreen ([`run_offscreen`]): the scale factor to render at, in pixels per point, as
    /// a monitor's would be (from 0.25 to 8); the display is `size` times it, rounded. In a
    /// window the monitor's scale factor rules, so [`run`] refuses `Some`. Default: `None`,
    /// one pixel a point.
    pub pixels_per_point: Option<f32>,
    /// Whether the window has a title bar and borders (under Wayland without server-side
    /// decorations, winit draws them itself). Offscreen there is no window to decorate, as
    /// there is no title. Default: `true`.
    pub decorations: bool,
    /// Whether a redraw's work goes to rayon's pool or stays on the runner's thread (the
    /// same bytes either way). Default: [`Parallel::WhenLong`].
    pub parallel: Parallel,
}

/// Whether a window's redraws hand their work (preparing egui's meshes, painting, clearing,
/// resolving, presenting) to the threads of rayon's pool.
///
/// A paced window's pool sleeps between ticks. Waking it for a tick of a few milliseconds
/// costs more CPU than it saves, and often no time either: in egui's demo dragged at
/// 1280x800 on two cores, ticks on the pool took as long as on one thread and cost a fifth
/// to a half more CPU (docs/windows.md has the measurements and their command).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Parallel {
    /// On the pool when the last redraw that did work spent at least [`PARALLEL_FROM`] in
    /// frameless (preparing, painting, resolving, presenting), else on the runner's thread
    /// ([`on_calling_thread`](crate::on_calling_thread)). The first redraw, which paints
    /// everything, is on the pool.
    #[default]
    WhenLong,
    /// Always on the pool.
    Always,
    /// Always on the runner's thread.
    Never,
}

/// The work a redraw must have taken, with [`Parallel::WhenLong`], for the next one to go to
/// the pool: a quarter of a 60 Hz tick interval.
pub const PARALLEL_FROM: Duration = Duration::from_millis(4);

impl Parallel {
    /// Whether the next redraw goes to the pool, the last one that did work having spent
    /// `last` in frameless (`None`: none has yet).
    pub(crate) fn on_pool(self, last: Option<Duration>) -> bool {
        match self {
            Parallel::WhenLong => last.is_none_or(|last| last >= PARALLEL_FROM),
            Parallel::Always => true,
            Parallel::Never => false,
        }
    }

    /// Runs `redraw` where `self` says, after a last redraw that spent `last` in frameless;
    /// returns what it returns.
    pub(crate) fn run<R>(self, last: Option<Duration>, redraw: impl FnOnce() -> R) -> R {
        if self.on_pool(last) {
            redraw()
        } else {
            crate::on_calling_thread(redraw)
        }
    }
}

impl WindowOptions {
    /// The settings these options start the compositor with (damage tracking on, as the
    /// window runs every app).
    pub(crate) fn settings(&self, background: [u8; 4]) -> crate::Settings {
        let settings = crate::Settings::new(self.grid)
            .with_background(background)
            .with_damage_tracking(true)
            .with_auto_grid(self.auto_grid);
        match self.budget {
            Some(budget) => settings.with_budget(budget),
            None => settings,
        }
    }

    /// The budget of a window whose tick interval is `interval`: the one given, or for the
    /// automatic grid without one, half the interval.
    #[cfg(feature = "window")]
    pub(crate) fn budget_for(&self, interval: Option<Duration>) -> Option<crate::Budget> {
        match (self.budget, self.auto_grid, interval) {
            (Some(budget), _, _) => Some(budget),
            (None, true, Some(interval)) => Some(crate::Budget::Time(interval / 2)),
            _ => None,
        }
    }
}

impl Default for WindowOptions {
    fn default() -> WindowOptions {
        WindowOptions {
            title: "frameless".into(),
            size: (1280.0, 800.0),
            grid: Grid::default(),
            budget: None,
            auto_grid: false,
            exit_after_ticks: None,
            exit_after: None,
            tick_rate: TickRate::Display,
            pixels_per_point: None,
            decorations: true,
            parallel: Parallel::WhenLong,
        }
    }
}

/// What a [`run_egui`] session did, returned when the window closes.
#[derive(Debug)]
pub struct RunReport {
    /// Ticks rendered (one phase each).
    pub ticks: u64,
    /// egui frames run (the app's closure was called this many times).
    pub egui_frames: u64,
    /// Pixels copied into window buffers, over all presents: with softbuffer's buffer age
    /// this is about `1/n^2` of the window per tick.
    pub pixels_presented: u64,
    /// Pixels painted, over all ticks ([`TickReport::painted_pixels`] summed: phase pixels
    /// for phase regions, display pixels for full-resolution ones): the work the grid
    /// divides. A grid's share of full redraw's is what its painting can save at most, with
    /// every pixel costing what it does at full resolution.
    ///
    /// [`TickReport::painted_pixels`]: crate::TickReport::painted_pixels
    pub pixels_painted: u64,
    /// Of those, the pixels painted at full resolution
    /// ([`TickReport::full_resolution_pixels`]): what costs the same at every grid.
    ///
    /// [`TickReport::full_resolution_pixels`]: crate::TickReport::full_resolution_pixels
    pub pixels_painted_full: u64,
    /// The display as last presented, if anything was.
    pub display: Option<DisplayImage>,
    /// How long the run lasted: from the window's opening to its closing ([`run_offscreen`]:
    /// the time of its simulated 60 Hz clock).
    pub elapsed: Duration,
    /// The time between ticks the runner kept to at the end (`None`: unlimited).
    pub tick_interval: Option<Duration>,
    /// When the last tick started, counted from the window's opening (offscreen: on the
    /// simulated clock); `None` if nothing ticked. A run that idled ends well after it.
    pub last_tick: Option<Duration>,
    /// How long input events waited to be shown (empty offscreen, where there is no input).
    pub latency: Latency,
    /// Where the run's time went, stage by stage (wall time on the runner's thread).
    pub spent: Spent,
}

/// The wall time a run spent in each stage of its redraws, summed over the run: what a
/// window costs besides painting (offscreen, `present` is zero). Divide by
/// [`RunReport::ticks`] for a mean per tick (egui's frames and ticks need not be as many).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Spent {
    /// egui frames: the app's UI, egui's layout and tessellation.
    pub egui: Duration,
    /// Taking each egui frame into the rasterizer: its textures, meshes (prepared anew or
    /// moved) and the damage found by comparing them with the last frame's.
    pub prepare: Duration,
    /// Recording the app's content below the UI and comparing it ([`TickTimes::record`]).
    pub record: Duration,
    /// Painting ([`TickTimes::paint`]).
    pub paint: Duration,
    /// Planning, clearing and resolving ([`TickTimes::resolve`]).
    pub resolve: Duration,
    /// Copying into the window's buffer and presenting it ([`TickTimes::present`]).
    pub present: Duration,
}

impl Spent {
    /// All the stages together.
    pub fn total(&self) -> Duration {
        self.egui + self.frameless()
    }

    /// The stages of frameless's own (with the app's recording): all but egui's.
    pub fn frameless(&self) -> Duration {
        self.prepare + self.record + self.paint + self.resolve + self.present
    }

    fn add_tick(&mut self, times: &TickTimes) {
        self.record += times.record;
        self.paint += times.paint;
        self.resolve += times.resolve;
        self.present += times.present;
    }
}

impl RunReport {
    fn new() -> RunReport {
        RunReport {
            ticks: 0,
            egui_frames: 0,
            pixels_presented: 0,
            pixels_painted: 0,
            pixels_painted_full: 0,
            display: None,
            elapsed: Duration::ZERO,
            tick_interval: None,
            last_tick: None,
            latency: Latency::default(),
            spent: Spent::default(),
        }
    }

    /// Ticks per second over the run (0 for a run of no time).
    pub fn tick_rate(&self) -> f64 {
        per_second(self.ticks, self.elapsed)
    }

    /// egui frames per second over the run (0 for a run of no time).
    pub fn egui_frame_rate(&self) -> f64 {
        per_second(self.egui_frames, self.elapsed)
    }
}

fn per_second(count: u64, over: Duration) -> f64 {
    if over.is_zero() {
        0.0
    } else {
        count as f64 / over.as_secs_f64()
    }
}

/// Runs `app` (called with egui's root `Ui` each egui frame) in a window until it is closed.
///
/// Input reaches egui through egui-winit. Each redraw is one frameless tick: a new egui frame
/// is run only when egui asks for one (input, animation, a repaint request); between them the
/// same frame is painted into the remaining phases until the display has converged, and then
/// nothing is drawn at all. Ticks are paced by [`WindowOptions::tick_rate`] (by default once
/// per refresh of the monitor): input that arrives between two ticks is batched into the
/// next tick's egui frame, so there is at most one egui frame per tick. Presentation uses
/// softbuffer's buffer age, so only the phases a buffer lacks are copied. The app's viewport
/// commands (`ctx.send_viewport_cmd`: close, inner size, title, ...) are carried out as
/// eframe carries them out, except screenshot, cut, copy and paste requests.
///
/// # Errors
/// [`Error::NoDisplay`] when there is no display (set `DISPLAY`, run under `xvfb-run`, or
/// render headless with the `render` example instead); [`Error::Window`] if the window
/// cannot be opened or presented to; [`Error::TickRate`] for a fixed tick rate that is not
/// a positive, finite number of hertz in range.
///
/// # Platform dependent behavior
/// On Linux the event loop may run on any thread (tests run off the main thread); a process
/// can create only one winit event loop, so `run_egui` can be called once per process.
#[cfg(feature = "window")]
pub fn run_egui(
    options: WindowOptions,
    app: impl FnMut(&mut egui::Ui),
) -> Result<RunReport, Error> {
    run(options, UiApp(app))
}

/// Runs `app` in a window until it is closed: [`run_egui`] for apps that also paint content
/// of their own below the egui UI ([`WindowApp`]). Damage is tracked: egui's by what its
/// frames draw, the content below by [`WindowApp::damage_below`]; once everything has
/// converged (and been refined) nothing runs until input, a repaint request, a resize or an
/// animation.
///
/// # Errors
/// As [`run_egui`].
#[cfg(feature = "window")]
pub fn run(options: WindowOptions, app: impl WindowApp) -> Result<RunReport, Error> {
    let rate = options.tick_rate.validate()?;
    if let Some(ppp) = options.pixels_per_point {
        return Err(Error::PixelsPerPoint(ppp));
    }
    let mut builder = EventLoop::builder();
    #[cfg(target_os = "linux")]
    {
        winit::platform::x11::EventLoopBuilderExtX11::with_any_thread(&mut builder, true);
        winit::platform::wayland::EventLoopBuilderExtWayland::with_any_thread(&mut builder, true);
    }
    let event_loop = builder.build().map_err(|e| Error::NoDisplay(Box::new(e)))?;
    let mut runner = Runner {
        gone: false,
        deadline: options.exit_after.map(|d| Instant::now() + d),
        options,
        app,
        running: None,
        error: None,
        report: RunReport::new(),
        pacer: Pacer::new(rate),
        inputs: InputClock::default(),
        opened: None,
        close_requested: false,
        last_work: None,
    };
    // The window and what holds its objects are released in `exiting`, while the event loop
    // (which `run_app` consumes) still holds the connection to the display.
    event_loop.run_app(&mut runner).map_err(window_error)?;
    if let Some(running) = runner.running.take() {
        runner.report.display = Some(running.stage.compositor.display().clone());
    }
    runner.report.elapsed = runner.opened.map_or(Duration::ZERO, |at| at.elapsed());
    runner.report.tick_interval = runner.pacer.interval();
    runner.report.latency = runner.inputs.latency();
    match runner.error {
        Some(e) => Err(e),
        None => Ok(runner.report),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn when_long_goes_to_the_pool_first_and_after_a_long_redraw_only() {
        let ms = |m| Some(Duration::from_millis(m));
        assert!(Parallel::WhenLong.on_pool(None));
        assert!(!Parallel::WhenLong.on_pool(ms(3)));
        assert!(Parallel::WhenLong.on_pool(PARALLEL_FROM.into()));
        assert!(Parallel::WhenLong.on_pool(ms(30)));
        assert!(Parallel::Always.on_pool(ms(0)) && Parallel::Always.on_pool(None));
        assert!(!Parallel::Never.on_pool(None) && !Parallel::Never.on_pool(ms(30)));
    }
}
