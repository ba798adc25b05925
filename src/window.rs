//! Window: runs an app (egui, and content of its own below it) in a winit + softbuffer window,
//! presented through frameless, in the spirit of eframe's `run_native`.

use std::num::NonZeroU32;
use std::rc::Rc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use crate::compositor::{Compositor, Settings};
use crate::display::Display;
use crate::error::Error;
use crate::geometry::Size;
use crate::grid::Grid;
use crate::paint::egui::EguiRasterizer;

mod pace;

use pace::{InputClock, Pacer};
pub use pace::{Latency, TickRate};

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
    pub display: Option<Display>,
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
/// softbuffer's buffer age, so only the phases a buffer lacks are copied.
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
pub fn run_egui(
    options: WindowOptions,
    app: impl FnMut(&mut egui::Ui),
) -> Result<RunReport, Error> {
    run(options, EguiOnly(app))
}

/// An app that runs in a frameless window through [`run`]: an egui UI on top, and
/// optionally content of its own painted below it (with the tiny-skia
/// [`Canvas`](crate::Canvas) or any painter), both in the same tick.
pub trait WindowApp {
    /// The egui part, run each egui frame (when egui asks for one: input, animation, a repaint
    /// request).
    fn ui(&mut self, ui: &mut egui::Ui);

    /// Paints the content below the UI into `target` for the tick at `target.tick()`.
    /// Default: nothing (an egui-only app).
    fn paint_below(&mut self, target: &mut crate::PhaseTarget) {
        let _ = target;
    }

    /// True when [`paint_below`](WindowApp::paint_below) draws something; then refinement
    /// covers it and the full-redraw fast path (which draws egui alone) is not used.
    /// Default: `false`.
    fn paints_below(&self) -> bool {
        false
    }

    /// The content below as a [`Recording`](crate::Recording), for damage found by itself:
    /// when this gives one, it is compared with the last tick's and played below the UI,
    /// and [`paint_below`](WindowApp::paint_below) is not called. Asked before every tick
    /// that may paint. Default: `None` (the content below is painted by `paint_below`, its
    /// damage reported by [`damage_below`](WindowApp::damage_below)).
    #[cfg(feature = "tiny-skia")]
    fn record_below(&mut self, size: Size) -> Option<crate::Recording<'_>> {
        let _ = size;
        None
    }

    /// The display rectangles of the content below that changed since the last tick, or
    /// `None` for all of it, beside what a recording finds. Asked before every tick.
    /// Default: nothing changed.
    fn damage_below(&mut self, size: Size) -> Option<Vec<crate::PixelRect>> {
        let _ = size;
        Some(Vec::new())
    }

    /// True while the content below keeps changing by itself (an animation): the runner keeps
    /// ticking. Default: `false`, so a still window costs nothing.
    fn animating(&self) -> bool {
        false
    }

    /// The settings to render with from the next tick, given the current ones (to switch
    /// grid, variant or refinement at run time). Default: unchanged.
    fn settings(&mut self, current: Settings) -> Settings {
        current
    }

    /// Under the randomized grid, whether the egui UI is sampled exactly, at each block's own
    /// pixel (the default), or painted as the regular phase for the resolve to scatter, the
    /// paper's way: cheaper, exact once refined (see
    /// [`EguiRasterizer::set_exact_random_grid`](crate::EguiRasterizer::set_exact_random_grid)).
    /// Asked before every tick; a change repaints the display. Default: `true`.
    fn exact_random_grid(&self) -> bool {
        true
    }

    /// The display rectangles that are crisp: rendered at full resolution whenever damaged,
    /// with no blur (see [`Compositor::set_crisp`](crate::Compositor::set_crisp)). Asked
    /// before every tick. Default: none.
    fn crisp(&self) -> Vec<crate::PixelRect> {
        Vec::new()
    }

    /// Told after every tick (once it is presented) what it did and how long each part took,
    /// for live statistics. Default: nothing.
    fn ticked(&mut self, report: &crate::TickReport, times: &TickTimes) {
        let _ = (report, times);
    }
}

/// How long the parts of one tick took, as [`WindowApp::ticked`] is told.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TickTimes {
    /// Painting: the app's content and the egui UI, every region. Where regions are painted
    /// on several threads at once, the threads' painting times added up, at most the tick's
    /// time.
    pub paint: Duration,
    /// The rest of the tick: planning, clearing and resolving into the display.
    pub resolve: Duration,
    /// Copying into the window's buffer and presenting it (zero offscreen).
    pub present: Duration,
    /// The longest any input event shown for the first time by this tick's present waited,
    /// from its arrival to the end of the present; `None` when it showed no new input.
    pub latency: Option<Duration>,
}

impl TickTimes {
    /// Paint, resolve and present together.
    pub fn total(&self) -> Duration {
        self.paint + self.resolve + self.present
    }
}

/// A painter that counts the time spent in it.
struct Timed<'a, P: ?Sized> {
    painter: &'a mut P,
    spent: Duration,
}

impl<P: crate::Painter + ?Sized> crate::Painter for Timed<'_, P> {
    fn paint(&mut self, target: &mut crate::PhaseTarget) {
        let start = Instant::now();
        self.painter.paint(target);
        self.spent += start.elapsed();
    }

    fn converges_exactly(&self) -> bool {
        self.painter.converges_exactly()
    }

    fn samples_where_resolved(&self) -> bool {
        self.painter.samples_where_resolved()
    }

    fn paints_xrgb(&self) -> bool {
        self.painter.paints_xrgb()
    }

    fn paint_xrgb(&mut self, pixels: &mut [u32], size: Size) {
        let start = Instant::now();
        self.painter.paint_xrgb(pixels, size);
        self.spent += start.elapsed();
    }
}

/// A borrowed app runs as the app does.
impl<A: WindowApp + ?Sized> WindowApp for &mut A {
    fn ui(&mut self, ui: &mut egui::Ui) {
        (**self).ui(ui)
    }
    fn paint_below(&mut self, target: &mut crate::PhaseTarget) {
        (**self).paint_below(target)
    }
    #[cfg(feature = "tiny-skia")]
    fn record_below(&mut self, size: Size) -> Option<crate::Recording<'_>> {
        (**self).record_below(size)
    }
    fn paints_below(&self) -> bool {
        (**self).paints_below()
    }
    fn damage_below(&mut self, size: Size) -> Option<Vec<crate::PixelRect>> {
        (**self).damage_below(size)
    }
    fn animating(&self) -> bool {
        (**self).animating()
    }
    fn settings(&mut self, current: Settings) -> Settings {
        (**self).settings(current)
    }
    fn ticked(&mut self, report: &crate::TickReport, times: &TickTimes) {
        (**self).ticked(report, times)
    }
    fn crisp(&self) -> Vec<crate::PixelRect> {
        (**self).crisp()
    }
    fn exact_random_grid(&self) -> bool {
        (**self).exact_random_grid()
    }
}

/// An egui UI alone, as [`run_egui`] runs it.
struct EguiOnly<F>(F);

impl<F: FnMut(&mut egui::Ui)> WindowApp for EguiOnly<F> {
    fn ui(&mut self, ui: &mut egui::Ui) {
        (self.0)(ui)
    }
}

/// Runs `app` in a window until it is closed: [`run_egui`] for apps that also paint content
/// of their own below the egui UI ([`WindowApp`]). Damage is tracked: egui's by what its
/// frames draw, the content below by [`WindowApp::damage_below`]; once everything has
/// converged (and been refined) nothing runs until input, a repaint request, a resize or an
/// animation.
///
/// # Errors
/// As [`run_egui`].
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
/// asked for), or after `options.exit_after_ticks` ticks (each painting everything, as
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
    let every_tick = options.exit_after_ticks.is_some();
    let last = options
        .exit_after_ticks
        .map_or(max_ticks, |n| n.min(max_ticks));
    // The clock's tick at which egui wants its next frame, if any.
    let mut frame_due = Some(0u64);
    // egui's screen in points, as egui-winit makes it from the physical size.
    let screen = egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(size.width() as f32, size.height() as f32) / ppp,
    );
    let mut clock = 0u64;
    while clock < max_ticks && report.ticks < last {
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
            let (_, delay) = stage.egui_frame(&ctx, input, &mut app);
            report.egui_frames += 1;
            frame_due = (delay < Duration::from_secs(3600))
                .then(|| clock + ((delay.as_secs_f64() * 60.0).ceil() as u64).max(1));
        }
        if let Some((tick, times)) = stage.tick(&mut app, every_tick) {
            app.ticked(&tick, &times);
            report.ticks += 1;
            report.last_tick = Some(Duration::from_secs_f64(clock as f64 / 60.0));
        } else if frame_due.is_none() && !app.animating() {
            break;
        }
        clock += 1;
    }
    report.display = Some(stage.compositor.display().clone());
    report.elapsed = Duration::from_secs_f64(clock as f64 / 60.0);
    report.tick_interval = TickRate::Hz(60.0).interval(None);
    Ok(report)
}

thread_local! {
    /// Set while a window query runs under [`window_query`]: its panic is expected.
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs a query of the window system (egui-winit reading the window's size and state), or
/// `None` if it panicked. winit panics on X11 when the window was destroyed from outside
/// between two events (`GetGeometry` fails with `BadWindow`); there is no fallible call to use
/// instead, so the panic is caught here, kept off stderr, and the run ends cleanly. The app's
/// own code never runs inside, so its panics are not hidden.
fn window_query<T>(query: impl FnOnce() -> T) -> Option<T> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(std::cell::Cell::get) {
                previous(info);
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(query));
    QUIET.with(|q| q.set(false));
    result.ok()
}

/// Switches the compositor to `settings` where they differ (each switch keeps the display).
fn apply_settings(c: &mut Compositor, settings: Settings) {
    let current = c.settings();
    if settings.grid() != current.grid() {
        c.set_grid(settings.grid());
    }
    if settings.variant() != current.variant() {
        c.set_variant(settings.variant());
    }
    // Damage tracking is on unless the app turns it off (the paper's plain method: every
    // tick paints everything, and the runner never idles).
    if settings.damage_tracking() != current.damage_tracking() {
        c.set_damage_tracking(settings.damage_tracking());
    }
    if settings.refinement() != current.refinement() {
        c.set_refinement(settings.refinement());
        c.damage_all();
    }
}

/// A windowing error, with its cause kept as the source.
fn window_error(e: impl std::error::Error + Send + Sync + 'static) -> Error {
    Error::Window(Box::new(e))
}

/// softbuffer's errors hold raw window handles, which are not `Send`: their text is kept.
fn softbuffer_error(e: softbuffer::SoftBufferError) -> Error {
    Error::Window(format!("softbuffer: {e}").into())
}

struct Running {
    window: Rc<Window>,
    surface: softbuffer::Surface<winit::event_loop::OwnedDisplayHandle, Rc<Window>>,
    _context: softbuffer::Context<winit::event_loop::OwnedDisplayHandle>,
    egui: egui_winit::State,
    stage: Stage,
    /// egui wants a new frame (input arrived, or its repaint time came).
    wants_frame: bool,
    repaint_at: Option<Instant>,
    /// The window has a zero side (minimized): nothing is drawn, the last frame stays.
    hidden: bool,
}

/// What a redraw does apart from the window, shared by [`run`] and [`run_offscreen`]: an
/// egui frame when one is due, then a tick of the app's content and the UI over it.
struct Stage {
    rasterizer: EguiRasterizer,
    compositor: Compositor,
    /// The crisp rectangles in force.
    crisp: Vec<crate::PixelRect>,
}

impl Stage {
    fn new(ctx: &egui::Context, size: Size, grid: Grid) -> Stage {
        let background = ctx.global_style().visuals.panel_fill.to_array();
        // Only what changed between egui frames is repainted; the rasterizer converges
        // exactly, so nothing needs refining, and a still UI costs nothing.
        let settings = Settings::new(grid)
            .with_background(background)
            .with_damage_tracking(true);
        Stage {
            rasterizer: EguiRasterizer::new(),
            compositor: Compositor::new(size, settings),
            crisp: Vec::new(),
        }
    }

    /// Runs one egui frame of `app` on `input` and takes its triangles and the cells they
    /// change; returns egui's platform output and how soon egui wants its next frame.
    fn egui_frame(
        &mut self,
        ctx: &egui::Context,
        input: egui::RawInput,
        app: &mut impl WindowApp,
    ) -> (egui::PlatformOutput, Duration) {
        let output = ctx.run_ui(input, |ui| app.ui(ui));
        let delay = output
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .map_or(Duration::MAX, |v| v.repaint_delay);
        self.rasterizer.update_textures(output.textures_delta);
        let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
        self.rasterizer
            .set_frame(&primitives, output.pixels_per_point);
        // The theme's panel colour is what eframe clears to; it follows a theme switch.
        let panel = ctx.global_style().visuals.panel_fill;
        self.compositor.set_background(panel.to_array());
        for rect in self.rasterizer.frame_damage(self.compositor.size()) {
            self.compositor.damage(rect);
        }
        (output.platform_output, delay)
    }

    /// Takes the app's settings, crisp rectangles and damage, and ticks unless everything is
    /// settled (then `None`): what the tick did, and its paint and resolve times.
    /// `every_tick`: a fixed number of ticks was asked for, and each paints everything.
    fn tick(
        &mut self,
        app: &mut impl WindowApp,
        every_tick: bool,
    ) -> Option<(crate::TickReport, TickTimes)> {
        let c = &mut self.compositor;
        let settings = app.settings(c.settings());
        apply_settings(c, settings);
        let crisp = app.crisp();
        if crisp != self.crisp {
            c.set_crisp(&crisp);
            for rect in self.crisp.iter().chain(&crisp) {
                c.damage(*rect);
            }
            self.crisp = crisp;
        }
        match app.damage_below(c.size()) {
            Some(rects) => rects.iter().for_each(|d| c.damage(*d)),
            None => c.damage_all(),
        }
        let exact = app.exact_random_grid();
        if exact != crate::Painter::samples_where_resolved(&self.rasterizer) {
            // What was painted the other way is painted again.
            self.rasterizer.set_exact_random_grid(exact);
            c.damage_all();
        }
        if every_tick {
            c.damage_all();
        }
        let rasterizer = &mut self.rasterizer;
        let started = Instant::now();
        #[cfg(feature = "tiny-skia")]
        if app.paints_below()
            && let Some(recording) = app.record_below(c.size())
        {
            c.damage_recording(&recording);
            if c.is_settled() {
                return None;
            }
            let started = Instant::now();
            // Shared between threads: the tick's regions are painted at once. The paint
            // time is the wall time of the tick's painter calls, which may overlap.
            let nanos = std::sync::atomic::AtomicU64::new(0);
            let rasterizer = &*rasterizer;
            let report = c.tick_shared(|target: &mut crate::PhaseTarget| {
                let start = Instant::now();
                recording.play(&mut target.canvas());
                rasterizer.paint_frame(target);
                let spent = start.elapsed().as_nanos() as u64;
                nanos.fetch_add(spent, std::sync::atomic::Ordering::Relaxed);
            });
            let paint = Duration::from_nanos(nanos.into_inner()).min(started.elapsed());
            let times = TickTimes {
                paint,
                resolve: started.elapsed().saturating_sub(paint),
                ..TickTimes::default()
            };
            return Some((report, times));
        }
        // Converged and idle: nothing to draw.
        if c.is_settled() {
            return None;
        }
        let (report, paint) = if app.paints_below() {
            // Both in one tick: the app's content, then the UI over it.
            let mut both = Timed {
                painter: &mut |target: &mut crate::PhaseTarget| {
                    app.paint_below(target);
                    rasterizer.paint_frame(target);
                },
                spent: Duration::ZERO,
            };
            (c.tick_with(&mut both), both.spent)
        } else {
            // At a 1 x 1 grid the compositor paints whole-display ticks straight into the
            // display (the rasterizer writes its format).
            let mut ui = Timed {
                painter: rasterizer,
                spent: Duration::ZERO,
            };
            (c.tick_with(&mut ui), ui.spent)
        };
        let times = TickTimes {
            paint,
            resolve: started.elapsed().saturating_sub(paint),
            ..TickTimes::default()
        };
        Some((report, times))
    }
}

struct Runner<A> {
    options: WindowOptions,
    /// The window was destroyed from outside while we queried it.
    gone: bool,
    /// When to close, from `exit_after`.
    deadline: Option<Instant>,
    app: A,
    running: Option<Running>,
    error: Option<Error>,
    report: RunReport,
    /// When the next tick may start.
    pacer: Pacer,
    /// Input from its arrival to its present.
    inputs: InputClock,
    /// When the window opened.
    opened: Option<Instant>,
}

impl<A: WindowApp> Runner<A> {
    /// The window was destroyed under us: keep the last display for the report and stop.
    fn close_gone(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(running) = self.running.take() {
            self.report.display = Some(running.stage.compositor.display().clone());
        }
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Running, Error> {
        let attributes = Window::default_attributes()
            .with_title(self.options.title.clone())
            .with_inner_size(winit::dpi::LogicalSize::new(
                self.options.size.0,
                self.options.size.1,
            ));
        let window = Rc::new(event_loop.create_window(attributes).map_err(window_error)?);
        let context = softbuffer::Context::new(event_loop.owned_display_handle())
            .map_err(softbuffer_error)?;
        let surface =
            softbuffer::Surface::new(&context, window.clone()).map_err(softbuffer_error)?;
        let ctx = egui::Context::default();
        let egui = egui_winit::State::new(
            ctx,
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        let inner = window.inner_size();
        let size = Size::new(inner.width.max(1), inner.height.max(1))?;
        let stage = Stage::new(egui.egui_ctx(), size, self.options.grid);
        let mut running = Running {
            window,
            surface,
            _context: context,
            egui,
            stage,
            wants_frame: true,
            repaint_at: None,
            hidden: inner.width == 0 || inner.height == 0,
        };
        resize_surface(&mut running, inner.width, inner.height)?;
        Ok(running)
    }

    fn redraw(&mut self) -> Result<(), Error> {
        let Some(r) = self.running.as_mut() else {
            return Ok(());
        };
        let now = Instant::now();
        // A redraw the window system asks for between two ticks waits for the next one.
        if r.hidden || !self.pacer.due(now) {
            return Ok(());
        }
        if r.repaint_at.is_some_and(|at| now >= at) {
            r.wants_frame = true;
            r.repaint_at = None;
        }
        let mut framed = false;
        if r.wants_frame {
            r.wants_frame = false;
            let Some(input) = window_query(|| r.egui.take_egui_input(&r.window)) else {
                self.gone = true;
                return Ok(());
            };
            let ctx = r.egui.egui_ctx().clone();
            let (platform, delay) = r.stage.egui_frame(&ctx, input, &mut self.app);
            self.inputs.frame_ran();
            framed = true;
            self.report.egui_frames += 1;
            if window_query(|| r.egui.handle_platform_output(&r.window, platform)).is_none() {
                self.gone = true;
                return Ok(());
            }
            r.repaint_at = (delay < Duration::from_secs(3600)).then(|| Instant::now() + delay);
        }
        let every_tick = self.options.exit_after_ticks.is_some();
        let Some((report, mut times)) = r.stage.tick(&mut self.app, every_tick) else {
            if framed {
                // The frame changed nothing: what it saw is on screen already, and the next
                // frame waits for the next tick all the same.
                self.pacer.started(now);
                self.inputs.shown(Instant::now());
            }
            return Ok(());
        };
        self.pacer.started(now);
        self.report.ticks += 1;
        self.report.last_tick = self.opened.map(|at| now - at);
        let presenting = Instant::now();
        let mut buffer = r.surface.buffer_mut().map_err(softbuffer_error)?;
        let age = buffer.age();
        let stats = r.stage.compositor.present_into(&mut buffer, age)?;
        self.report.pixels_presented += stats.pixels_written as u64;
        let damage: Vec<softbuffer::Rect> = stats
            .damage
            .iter()
            .filter_map(|d| {
                Some(softbuffer::Rect {
                    x: d.x0,
                    y: d.y0,
                    width: NonZeroU32::new(d.width())?,
                    height: NonZeroU32::new(d.height())?,
                })
            })
            .collect();
        buffer
            .present_with_damage(&damage)
            .map_err(softbuffer_error)?;
        times.present = presenting.elapsed();
        times.latency = self.inputs.shown(Instant::now());
        self.app.ticked(&report, &times);
        Ok(())
    }
}

fn resize_surface(r: &mut Running, width: u32, height: u32) -> Result<(), Error> {
    let (Some(w), Some(h)) = (NonZeroU32::new(width), NonZeroU32::new(height)) else {
        // Minimized or zero-sized: keep the last good frame and draw nothing.
        r.hidden = true;
        return Ok(());
    };
    r.hidden = false;
    let size = Size::new(width, height)?;
    r.surface.resize(w, h).map_err(softbuffer_error)?;
    r.stage.compositor.resize(size);
    r.wants_frame = true;
    Ok(())
}

impl<A: WindowApp> ApplicationHandler for Runner<A> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(running) => {
                self.pacer.set_monitor(monitor_rate(&running.window));
                self.opened = Some(Instant::now());
                running.window.request_redraw();
                self.running = Some(running);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.gone {
            return;
        }
        if matches!(event, WindowEvent::Destroyed) {
            // Destroyed from outside (`xdotool windowclose`, a killed client): the X window
            // is gone, and any query on it would panic inside winit. Keep the last display
            // for the report and stop touching the window.
            if let Some(running) = self.running.take() {
                self.report.display = Some(running.stage.compositor.display().clone());
            }
            event_loop.exit();
            return;
        }
        let Some(r) = self.running.as_mut() else {
            return;
        };
        let arrived = Instant::now();
        let Some(response) = window_query(|| r.egui.on_window_event(&r.window, &event)) else {
            self.gone = true;
            self.close_gone(event_loop);
            return;
        };
        // egui-winit asks for a repaint on every RedrawRequested; those are ours (a tick),
        // and answering them with a new egui frame would never let the display settle.
        if response.repaint && !matches!(event, WindowEvent::RedrawRequested) {
            r.wants_frame = true;
            if is_input(&event) {
                self.inputs.arrived(arrived);
            }
        }
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Moved(_) | WindowEvent::ScaleFactorChanged { .. } => {
                // Perhaps on another monitor now, refreshing at another rate.
                self.pacer.set_monitor(monitor_rate(&r.window));
                Ok(())
            }
            WindowEvent::Resized(size) => resize_surface(r, size.width, size.height),
            WindowEvent::RedrawRequested => self.redraw(),
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.error = Some(e);
            event_loop.exit();
            return;
        }
        if self.gone {
            self.close_gone(event_loop);
            return;
        }
        if self
            .options
            .exit_after_ticks
            .is_some_and(|n| self.report.ticks >= n)
        {
            event_loop.exit();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // The order matters: on Wayland, egui-winit's clipboard runs a thread with its own
        // queue on the event loop's display connection, and the softbuffer surface and the
        // window hold objects of it too. `EventLoop::run_app` drops the connection when it
        // returns; anything of it destroyed later destroys its proxies on a closed display
        // (smithay-clipboard's thread segfaulted in `wl_proxy_destroy` at every exit). So
        // everything of the window goes here, while the connection is still open.
        if let Some(running) = self.running.take() {
            self.report.display = Some(running.stage.compositor.display().clone());
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(r) = self.running.as_ref() else {
            return;
        };
        let now = Instant::now();
        if self.deadline.is_some_and(|at| now >= at) {
            event_loop.exit();
            return;
        }
        let frame_due = r.wants_frame || r.repaint_at.is_some_and(|at| now >= at);
        let busy = frame_due
            || !r.stage.compositor.is_settled()
            || self.app.animating()
            || self.options.exit_after_ticks.is_some();
        // Only times still to come: a repaint time that has passed is work for the next tick,
        // and waiting until a past time would spin the loop until then.
        let mut wake = [r.repaint_at, self.deadline]
            .into_iter()
            .flatten()
            .filter(|&at| at > now)
            .min();
        if busy && !r.hidden {
            if self.pacer.due(now) {
                r.window.request_redraw();
            } else {
                // Sleep until the interval since the last tick has passed.
                wake = wake.into_iter().chain(self.pacer.next_tick()).min();
            }
        }
        event_loop.set_control_flow(match wake {
            Some(at) => ControlFlow::WaitUntil(at),
            None => ControlFlow::Wait,
        });
    }
}

/// The refresh rate of the monitor `window` is on, in millihertz, if it says.
fn monitor_rate(window: &Window) -> Option<u32> {
    window_query(|| window.current_monitor())
        .flatten()
        .and_then(|m| m.refresh_rate_millihertz())
}

/// True for the events a person causes (pointer, keys, touch): the ones whose latency counts.
fn is_input(event: &WindowEvent) -> bool {
    matches!(
        event,
        WindowEvent::KeyboardInput { .. }
            | WindowEvent::Ime(_)
            | WindowEvent::CursorMoved { .. }
            | WindowEvent::MouseWheel { .. }
            | WindowEvent::MouseInput { .. }
            | WindowEvent::Touch(_)
            | WindowEvent::PinchGesture { .. }
            | WindowEvent::PanGesture { .. }
            | WindowEvent::RotationGesture { .. }
            | WindowEvent::DoubleTapGesture { .. }
    )
}
