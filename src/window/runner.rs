//! The winit + softbuffer runner: the window, its events, its surface, and when it ticks.

use std::num::NonZeroU32;
use std::rc::Rc;
use std::time::{Duration, Instant};

use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::window::{Window, WindowId};

use super::app::WindowApp;
use super::pace::{InputClock, Pacer};
use super::stage::Stage;
use super::{RunReport, WindowOptions};
use crate::error::Error;
use crate::geometry::Size;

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

/// A windowing error, with its cause kept as the source.
pub(super) fn window_error(e: impl std::error::Error + Send + Sync + 'static) -> Error {
    Error::Window(Box::new(e))
}

/// softbuffer's errors hold raw window handles, which are not `Send`: their text is kept.
fn softbuffer_error(e: softbuffer::SoftBufferError) -> Error {
    Error::Window(format!("softbuffer: {e}").into())
}

pub(super) struct Running {
    pub(super) window: Rc<Window>,
    pub(super) surface: softbuffer::Surface<winit::event_loop::OwnedDisplayHandle, Rc<Window>>,
    pub(super) _context: softbuffer::Context<winit::event_loop::OwnedDisplayHandle>,
    pub(super) egui: egui_winit::State,
    pub(super) stage: Stage,
    /// egui wants a new frame (input arrived, or its repaint time came).
    pub(super) wants_frame: bool,
    pub(super) repaint_at: Option<Instant>,
    /// The window has a zero side (minimized): nothing is drawn, the last frame stays.
    pub(super) hidden: bool,
    /// What egui knows of the window, and the events its viewport commands raised.
    pub(super) viewport: egui::ViewportInfo,
    /// The rectangles of the last present, for softbuffer (kept: a present allocates nothing).
    pub(super) damage: Vec<softbuffer::Rect>,
    /// The window's state may have changed since `viewport` was read (it opened, moved,
    /// resized, changed focus or scale). Reading it costs several round trips to the X
    /// server, so it is read again only then, not every egui frame.
    pub(super) viewport_stale: bool,
    /// The theme the window's decorations were last given (a new window follows the system).
    pub(super) theme: egui::SystemTheme,
    /// The scale factor winit last announced, and how the zoom is corrected while
    /// `Window::scale_factor()` still answers another (see [`follow_announced_scale`]).
    pub(super) scale: ScaleFollower,
}

/// winit 0.30.13 under X11 announces a new scale factor (`ScaleFactorChanged`, after an
/// XSETTINGS `Xft/DPI` change) and resizes the window, but `Window::scale_factor()` keeps
/// the old one, with or without a window manager (tested with none and under openbox).
/// egui-winit takes each frame's pixels per point, screen size
/// and pointer positions from `Window::scale_factor()` times egui's zoom factor, so while the
/// two disagree the zoom is multiplied by their ratio: egui then lays out, draws and places
/// input at the announced scale. A zoom step from the keyboard (egui multiplies the zoom it
/// has) is kept apart and multiplied in; a zoom an app sets with `set_zoom_factor` while the
/// two disagree is taken as the whole zoom, correction included, since the two cannot be
/// told apart.
#[derive(Debug)]
pub(super) struct ScaleFollower {
    /// The scale factor winit announced last (or gave when the window opened).
    announced: f64,
    /// The ratio the zoom is multiplied by now: 1 while winit's answer is right.
    correction: f32,
    /// The zoom factor without the correction.
    app_zoom: f32,
    /// The zoom factor as last set here, to notice the app changing it.
    set: f32,
}

impl ScaleFollower {
    pub(super) fn new(window: &Window, ctx: &egui::Context) -> ScaleFollower {
        let zoom = ctx.zoom_factor();
        ScaleFollower {
            announced: window.scale_factor(),
            correction: 1.0,
            app_zoom: zoom,
            set: zoom,
        }
    }
}

/// Follows the scale factor winit announced (see [`ScaleFollower`]); true if the zoom
/// changed. Call with every window event, before egui-winit sees it.
pub(super) fn follow_announced_scale(r: &mut Running, event: &WindowEvent) -> bool {
    let ctx = r.egui.egui_ctx().clone();
    let f = &mut r.scale;
    if let WindowEvent::ScaleFactorChanged { scale_factor, .. } = event {
        f.announced = *scale_factor;
    }
    // The app may have zoomed since the zoom was set here.
    let zoom = ctx.zoom_factor();
    if zoom != f.set {
        f.app_zoom = zoom / f.correction;
        f.set = zoom;
    }
    let correction = (f.announced / r.window.scale_factor()) as f32;
    if correction == f.correction || !correction.is_finite() || correction <= 0.0 {
        return false;
    }
    f.correction = correction;
    f.set = if correction == 1.0 {
        f.app_zoom
    } else {
        f.app_zoom * correction
    };
    // Written straight into the options, not by `set_zoom_factor`, which waits for the next
    // frame: egui-winit converts this event's positions with the zoom as it is now.
    ctx.options_mut(|o| o.zoom_factor = f.set);
    true
}

pub(super) struct Runner<A> {
    pub(super) options: WindowOptions,
    /// The window was destroyed from outside while we queried it.
    pub(super) gone: bool,
    /// When to close, from `exit_after`.
    pub(super) deadline: Option<Instant>,
    pub(super) app: A,
    pub(super) running: Option<Running>,
    pub(super) error: Option<Error>,
    pub(super) report: RunReport,
    /// When the next tick may start.
    pub(super) pacer: Pacer,
    /// Input from its arrival to its present.
    pub(super) inputs: InputClock,
    /// When the window opened.
    pub(super) opened: Option<Instant>,
    /// The app sent `ViewportCommand::Close`.
    pub(super) close_requested: bool,
    /// What the last redraw that did any spent in frameless (`WindowOptions::parallel`).
    pub(super) last_work: Option<Duration>,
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
            .with_decorations(self.options.decorations)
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
        let stage = Stage::new(egui.egui_ctx(), size, &self.options);
        let scale = ScaleFollower::new(&window, egui.egui_ctx());
        let mut running = Running {
            window,
            surface,
            _context: context,
            egui,
            stage,
            wants_frame: true,
            repaint_at: None,
            hidden: inner.width == 0 || inner.height == 0,
            viewport: egui::ViewportInfo::default(),
            damage: Vec::new(),
            viewport_stale: true,
            theme: egui::SystemTheme::SystemDefault,
            scale,
        };
        resize_surface(&mut running, inner.width, inner.height)?;
        Ok(running)
    }

    /// A redraw on the pool or on this thread, as `WindowOptions::parallel` says.
    fn redraw(&mut self) -> Result<(), Error> {
        let before = self.report.spent.frameless();
        let result = self
            .options
            .parallel
            .run(self.last_work, || self.redraw_here());
        let work = self.report.spent.frameless().saturating_sub(before);
        if !work.is_zero() {
            self.last_work = Some(work);
        }
        result
    }

    fn redraw_here(&mut self) -> Result<(), Error> {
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
            let ctx = r.egui.egui_ctx().clone();
            let Some(input) = window_query(|| {
                if std::mem::take(&mut r.viewport_stale) {
                    egui_winit::update_viewport_info(&mut r.viewport, &ctx, &r.window, false);
                }
                let mut input = r.egui.take_egui_input(&r.window);
                input
                    .viewports
                    .insert(egui::ViewportId::ROOT, r.viewport.clone());
                input
            }) else {
                self.gone = true;
                return Ok(());
            };
            let (platform, requests) =
                r.stage
                    .egui_frame(&ctx, input, &mut self.app, &mut self.report.spent);
            self.inputs.frame_ran();
            framed = true;
            self.report.egui_frames += 1;
            // egui sends `SetTheme` in its first frame, though the window follows the system
            // already. Passed on, it redraws winit's Wayland decorations, and Weston 10's
            // pixman renderer then crashed (a segfault in `pixman_image_composite32`) for most
            // window sizes and placements, taking every client with it. A theme that is the
            // window's already is not passed on.
            let commands: Vec<_> = requests
                .commands
                .into_iter()
                .filter(|command| match command {
                    egui::ViewportCommand::SetTheme(theme) => {
                        std::mem::replace(&mut r.theme, *theme) != *theme
                    }
                    _ => true,
                })
                .collect();
            let answered = window_query(|| {
                r.egui.handle_platform_output(&r.window, platform);
                // Close, resize, title and the rest, as eframe answers them. Screenshot,
                // cut, copy and paste requests are not answered.
                let mut actions = Vec::new();
                egui_winit::process_viewport_commands(
                    &ctx,
                    &mut r.viewport,
                    commands,
                    &r.window,
                    &mut actions,
                );
                r.window.inner_size()
            });
            let Some(inner) = answered else {
                self.gone = true;
                return Ok(());
            };
            if r.viewport.events.contains(&egui::ViewportEvent::Close) {
                self.close_requested = true;
            }
            r.viewport.events.clear();
            let delay = requests.repaint_delay;
            r.repaint_at = (delay < Duration::from_secs(3600)).then(|| Instant::now() + delay);
            // A size the app asked for may apply at once, with no `Resized` event (winit on
            // Wayland and X11 returns it from `request_inner_size`).
            let size = r.stage.compositor.size();
            if (inner.width, inner.height) != (size.width(), size.height()) {
                resize_surface(r, inner.width, inner.height)?;
                return Ok(());
            }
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
        r.damage.clear();
        r.damage.extend(stats.damage.iter().filter_map(|d| {
            Some(softbuffer::Rect {
                x: d.x0,
                y: d.y0,
                width: NonZeroU32::new(d.width())?,
                height: NonZeroU32::new(d.height())?,
            })
        }));
        // On Wayland this asks the compositor for a frame callback with the commit, and
        // winit holds the next `RedrawRequested` until it comes: a window the compositor
        // does not show (hidden, on another workspace) gets no callback and runs no tick.
        // Elsewhere it does nothing.
        r.window.pre_present_notify();
        buffer
            .present_with_damage(&r.damage)
            .map_err(softbuffer_error)?;
        times.present = presenting.elapsed();
        times.latency = self.inputs.shown(Instant::now());
        self.report.spent.add_tick(&times);
        self.report.pixels_painted += report.painted_pixels;
        self.report.pixels_painted_full += report.full_resolution_pixels;
        self.app.ticked(&report, &times);
        self.app.planned(r.stage.compositor.last_plan());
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
    r.viewport_stale = true;
    let size = Size::new(width, height)?;
    r.surface.resize(w, h).map_err(softbuffer_error)?;
    r.stage.compositor.resize(size);
    r.wants_frame = true;
    Ok(())
}

/// The automatic grid with no budget of its own keeps to half the tick interval, which
/// follows the window's monitor.
fn follow_interval(options: &WindowOptions, pacer: &Pacer, running: &mut Running) {
    if options.budget.is_none() && options.auto_grid {
        let budget = options.budget_for(pacer.interval());
        running.stage.compositor.set_budget(budget);
    }
}

impl<A: WindowApp> ApplicationHandler for Runner<A> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(mut running) => {
                self.pacer.set_monitor(monitor_rate(&running.window));
                follow_interval(&self.options, &self.pacer, &mut running);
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
        if follow_announced_scale(r, &event) {
            r.viewport_stale = true;
            r.wants_frame = true;
        }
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
        if matches!(
            event,
            WindowEvent::Moved(_)
                | WindowEvent::Resized(_)
                | WindowEvent::ScaleFactorChanged { .. }
                | WindowEvent::Focused(_)
                | WindowEvent::Occluded(_)
        ) {
            r.viewport_stale = true;
        }
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Moved(_) | WindowEvent::ScaleFactorChanged { .. } => {
                // Perhaps on another monitor now, refreshing at another rate.
                self.pacer.set_monitor(monitor_rate(&r.window));
                follow_interval(&self.options, &self.pacer, r);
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
        if self.close_requested {
            event_loop.exit();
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
