//! The app a window runs: its egui UI, content of its own below it, and what it is told
//! after each tick.

use std::time::Duration;

use crate::geometry::Size;
use crate::settings::Settings;

/// An app that runs in a frameless window through [`run`](super::run): an egui UI on top, and
/// optionally content of its own painted below it (with the tiny-skia
/// [`Canvas`](crate::Canvas) or any painter), both in the same tick.
pub trait WindowApp {
    /// The egui part, run each egui frame (when egui asks for one: input, animation, a repaint
    /// request).
    fn ui(&mut self, ui: &mut egui::Ui);

    /// Sees, and may add to, the raw input of the next egui frame before it runs: the window's
    /// input as egui-winit gathered it (none offscreen). Push events here to drive egui's
    /// widgets from a script or a test (`egui::Event::PointerMoved`, `PointerButton`,
    /// `Key`, `Text`); they are taken exactly as real input is. Called only for frames that
    /// run, so an app that still has events to inject asks for the next frame with
    /// `ctx.request_repaint()`. Default: nothing.
    fn raw_input(&mut self, input: &mut egui::RawInput) {
        let _ = input;
    }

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

    /// What of the content below changed since the last tick, beside what a recording finds.
    /// Asked before every tick. Default: nothing ([`Damage::none`](crate::Damage::none)).
    fn damage_below(&mut self, size: Size) -> crate::Damage {
        let _ = size;
        crate::Damage::none()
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

    /// Told after every tick, after [`ticked`](WindowApp::ticked), what the tick did where:
    /// its regions and how each was rendered (phase, fill, full resolution), for showing
    /// them. Default: nothing.
    fn planned(&mut self, plan: &crate::plan::TickPlan) {
        let _ = plan;
    }
}

/// How long the parts of one tick took, as [`WindowApp::ticked`] is told.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TickTimes {
    /// Recording the app's content and finding its damage by comparing the recording with
    /// the last one ([`WindowApp::record_below`]); zero for an app that does not record.
    pub record: Duration,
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
    /// Record, paint, resolve and present together.
    pub fn total(&self) -> Duration {
        self.record + self.paint + self.resolve + self.present
    }
}

/// A borrowed app runs as the app does.
impl<A: WindowApp + ?Sized> WindowApp for &mut A {
    fn ui(&mut self, ui: &mut egui::Ui) {
        (**self).ui(ui)
    }
    fn raw_input(&mut self, input: &mut egui::RawInput) {
        (**self).raw_input(input)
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
    fn damage_below(&mut self, size: Size) -> crate::Damage {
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
    fn planned(&mut self, plan: &crate::plan::TickPlan) {
        (**self).planned(plan)
    }
    fn crisp(&self) -> Vec<crate::PixelRect> {
        (**self).crisp()
    }
    fn exact_random_grid(&self) -> bool {
        (**self).exact_random_grid()
    }
}

/// An egui UI alone as a [`WindowApp`]: what [`run_egui`](super::run_egui) runs, and how a
/// screenshot test hands the same closure to [`run_offscreen`](super::run_offscreen).
///
/// ```
/// # #[cfg(feature = "offscreen")] {
/// use frameless::window::{UiApp, WindowOptions, run_offscreen};
/// let report = run_offscreen(&WindowOptions::default(), UiApp(|ui: &mut egui::Ui| {
///     ui.label("hello");
/// }), 1_000)?;
/// assert!(report.display.is_some());
/// # }
/// # Ok::<(), frameless::Error>(())
/// ```
pub struct UiApp<F>(pub F);

impl<F: FnMut(&mut egui::Ui)> WindowApp for UiApp<F> {
    fn ui(&mut self, ui: &mut egui::Ui) {
        (self.0)(ui)
    }
}
