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
use crate::error::Error;
use crate::geometry::Size;
use crate::grid::Grid;

mod app;
mod pace;
#[cfg(feature = "window")]
mod runner;
mod stage;

pub use app::{TickTimes, UiApp, WindowApp};
#[cfg(feature = "window")]
use pace::{InputClock, Pacer};
pub use pace::{Latency, TickRate};
#[cfg(feature = "window")]
use runner::{Runner, window_error};
use stage::Stage;

/// How [`run_egui`] opens its window.
#[derive(Clone, Debug)]
pub struct WindowOptions {
    /// The window title. Default: `"frameless"`.
    pub title: String,
    /// The inner size in logical points. Default: 1280 x 800.
    pub size: (f64, f64),
    /// The grid. Default: 2x2.
    pub grid: Grid,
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
}

impl Default for WindowOptions {
    fn default() -> WindowOptions {
        WindowOptions {
            title: "frameless".into(),
            size: (1280.0, 800.0),
            grid: Grid::default(),
            exit_after_ticks: None,
            exit_after: None,
            tick_rate: TickRate::Display,
            pixels_per_point: None,
            decorations: true,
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
}

impl RunReport {
    fn new() -> RunReport {
        RunReport {
            ticks: 0,
            egui_frames: 0,
            pixels_presented: 0,
            display: None,
            elapsed: Duration::ZERO,
            tick_interval: None,
            last_tick: None,
            latency: Latency::default(),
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

/// Runs `app` as [`run`] does, without a window: the same egui frames, ticks and damage, at
/// `options.size` in points, times `options.pixels_per_point` (default 1) in pixels, as a
/// window of that logical size on a monitor of that scale factor; with egui's clock at 60
/// ticks a second and no input. It stops once idle (the display settled, nothing animating, no egui frame
/// asked for), after the tick of a frame that sent `ViewportCommand::Close`, or after `options.exit_after_ticks` ticks (each painting everything, as
/// [`run`] does then), or after `max_ticks` ticks of that clock. `report.display` is what a
/// window would show: for screenshot tests of an app and for checking what a window showed.
///
/// # Errors
/// [`Error::ZeroSize`] or [`Error::TooLarge`] when `options.size` times the scale (rounded;
/// not finite counts as zero) is not a display size; [`Error::PixelsPerPoint`] for a scale
/// outside 0.25 to 8.
pub fn run_offscreen(
    options: &WindowOptions,
    mut app: impl WindowApp,
    max_ticks: u64,
) -> Result<RunReport, Error> {
    let ppp = options.pixels_per_point.unwrap_or(1.0);
    if !(0.25..=8.0).contains(&ppp) {
        return Err(Error::PixelsPerPoint(ppp));
    }
    let (w, h) = options.size;
    // As winit turns a logical size into a physical one: rounded.
    let side = |v: f64| {
        let v = v * f64::from(ppp);
        if v.is_finite() {
            v.round().clamp(0.0, 1e9) as u32
        } else {
            0
        }
    };
    let size = Size::new(side(w), side(h))?;
    let ctx = egui::Context::default();
    let mut stage = Stage::new(&ctx, size, options.grid);
    let mut report = RunReport::new();
    let clock = Offscreen {
        ppp,
        max_ticks,
        every_tick: options.exit_after_ticks.is_some(),
        last: options
            .exit_after_ticks
            .map_or(max_ticks, |n| n.min(max_ticks)),
    }
    .run(&ctx, &mut stage, &mut app, 0, &mut report);
    report.display = Some(stage.compositor.display().clone());
    report.elapsed = Duration::from_secs_f64(clock as f64 / 60.0);
    report.tick_interval = TickRate::Hz(60.0).interval(None);
    Ok(report)
}

/// How [`run_offscreen`] runs: egui's scale, and when it stops.
struct Offscreen {
    /// egui's pixels per point, as a window's scale factor gives it.
    ppp: f32,
    /// Ticks of the clock at most.
    max_ticks: u64,
    /// A fixed number of ticks was asked for: each paints everything.
    every_tick: bool,
    /// Ticks at most.
    last: u64,
}

impl Offscreen {
    /// Runs egui frames and ticks of `app` on `stage` from tick `start` of a 60 Hz clock until
    /// idle, closed or out of ticks (see [`run_offscreen`]), counting them in `report`; returns
    /// the clock's tick at the end.
    fn run(
        &self,
        ctx: &egui::Context,
        stage: &mut Stage,
        app: &mut impl WindowApp,
        start: u64,
        report: &mut RunReport,
    ) -> u64 {
        let size = stage.compositor.size();
        let ppp = self.ppp;
        // The clock's tick at which egui wants its next frame, if any.
        let mut frame_due = Some(start);
        // egui's screen in points, as egui-winit makes it from the physical size.
        let screen = egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(size.width() as f32, size.height() as f32) / ppp,
        );
        let mut clock = start;
        // The app sent `ViewportCommand::Close`: its frame's tick is the last.
        let mut closing = false;
        while clock < self.max_ticks && report.ticks < self.last {
            if frame_due.is_some_and(|due| due <= clock) {
                let mut input = egui::RawInput {
                    screen_rect: Some(screen),
                    time: Some(clock as f64 / 60.0),
                    predicted_dt: 1.0 / 60.0,
                    ..Default::default()
                };
                input
                    .viewports
                    .entry(egui::ViewportId::ROOT)
                    .or_default()
                    .native_pixels_per_point = Some(ppp);
                let (_, requests) = stage.egui_frame(ctx, input, app);
                let delay = requests.repaint_delay;
                closing |= requests.commands.contains(&egui::ViewportCommand::Close);
                report.egui_frames += 1;
                frame_due = (delay < Duration::from_secs(3600))
                    .then(|| clock + ((delay.as_secs_f64() * 60.0).ceil() as u64).max(1));
            }
            if let Some((tick, times)) = stage.tick(app, self.every_tick) {
                app.ticked(&tick, &times);
                report.ticks += 1;
                report.last_tick = Some(Duration::from_secs_f64(clock as f64 / 60.0));
            } else if frame_due.is_none() && !app.animating() {
                break;
            }
            clock += 1;
            if closing {
                break;
            }
        }
        clock
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Text, a button, a slider and a frame: shapes whose geometry follows the scale.
    struct Panel;

    impl WindowApp for Panel {
        fn ui(&mut self, ui: &mut egui::Ui) {
            ui.heading("Scale factor");
            ui.label("Text is laid out again at the new scale, in whole pixels.");
            let _ = ui.button("A button");
            let mut v = 0.4f32;
            ui.add(egui::Slider::new(&mut v, 0.0..=1.0));
        }
    }

    #[test]
    fn a_scale_change_while_running_settles_to_what_starting_at_that_scale_shows() {
        // What the runner does when the window moves to a monitor of another scale: winit
        // sends ScaleFactorChanged (egui-winit takes the new pixels per point) and Resized
        // (the surface and the display take the new physical size), and the next egui frame
        // is laid out at the new scale. Once idle the display must be the one a start at
        // that scale shows, pixel for pixel.
        for (from, to) in [(1.0f32, 1.5f32), (2.0, 1.25), (1.25, 1.0)] {
            let points = (400.0, 240.0);
            let physical = |ppp: f32| {
                Size::new(
                    (points.0 * ppp).round() as u32,
                    (points.1 * ppp).round() as u32,
                )
                .unwrap()
            };
            let run = |ppp| Offscreen {
                ppp,
                max_ticks: 600,
                every_tick: false,
                last: 600,
            };
            let ctx = egui::Context::default();
            let mut stage = Stage::new(&ctx, physical(from), Grid::new(2).unwrap());
            let mut report = RunReport::new();
            let clock = run(from).run(&ctx, &mut stage, &mut Panel, 0, &mut report);
            let before = stage.compositor.display().clone();
            stage.compositor.resize(physical(to));
            let ticks_before = report.ticks;
            run(to).run(&ctx, &mut stage, &mut Panel, clock, &mut report);
            assert!(
                report.ticks > ticks_before,
                "{from} -> {to}: no tick after the change"
            );
            let options = WindowOptions {
                size: (f64::from(points.0), f64::from(points.1)),
                pixels_per_point: Some(to),
                grid: Grid::new(2).unwrap(),
                ..WindowOptions::default()
            };
            let fresh = run_offscreen(&options, Panel, 600)
                .unwrap()
                .display
                .unwrap();
            assert_eq!(stage.compositor.display().size(), physical(to));
            assert!(
                stage.compositor.display() == &fresh,
                "{from} -> {to}: the display differs from a start at {to}"
            );
            assert!(before != fresh, "{from} -> {to}: the scale changed nothing");
        }
    }
}
