//! The offscreen clock: an app's egui frames and ticks run on a fixed 60 Hz clock with no
//! window, through the same stage a window runs ([`Stage`]), for screenshot tests.

use std::time::Duration;

use super::stage::Stage;
use super::{RunReport, TickRate, WindowApp, WindowOptions};
use crate::error::Error;
use crate::geometry::Size;

/// Runs `app` as [`run`](super::run) does, without a window: the same egui frames, ticks and damage, at
/// `options.size` in points, times `options.pixels_per_point` (default 1) in pixels, as a
/// window of that logical size on a monitor of that scale factor; with egui's clock at 60
/// ticks a second and no input. It stops once idle (the display settled, nothing animating, no egui frame
/// asked for), after the tick of a frame that sent `ViewportCommand::Close`, or after `options.exit_after_ticks` ticks (each painting everything, as
/// [`run`](super::run) does then), or after `max_ticks` ticks of that clock. `report.display` is what a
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
    if options.auto_grid && options.budget.is_none() {
        return Err(Error::AutoGridNeedsBudget);
    }
    let mut stage = Stage::new(&ctx, size, options);
    let mut report = RunReport::new();
    let clock = Offscreen {
        ppp,
        max_ticks,
        every_tick: options.exit_after_ticks.is_some(),
        last: options
            .exit_after_ticks
            .map_or(max_ticks, |n| n.min(max_ticks)),
        parallel: options.parallel,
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
    /// Where each step's work runs.
    parallel: super::Parallel,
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
        // What the last step that did any spent in frameless (`WindowOptions::parallel`).
        let mut last_work = None;
        while clock < self.max_ticks && report.ticks < self.last {
            let before = report.spent.frameless();
            let go_on = self.parallel.run(last_work, || {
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
                    let (_, requests) = stage.egui_frame(ctx, input, app, &mut report.spent);
                    let delay = requests.repaint_delay;
                    closing |= requests.commands.contains(&egui::ViewportCommand::Close);
                    report.egui_frames += 1;
                    frame_due = (delay < Duration::from_secs(3600))
                        .then(|| clock + ((delay.as_secs_f64() * 60.0).ceil() as u64).max(1));
                }
                if let Some((tick, times)) = stage.tick(app, self.every_tick) {
                    app.ticked(&tick, &times);
                    app.planned(stage.compositor.last_plan());
                    report.spent.add_tick(&times);
                    report.pixels_painted += tick.painted_pixels;
                    report.pixels_painted_full += tick.full_resolution_pixels;
                    report.ticks += 1;
                    report.last_tick = Some(Duration::from_secs_f64(clock as f64 / 60.0));
                } else if frame_due.is_none() && !app.animating() {
                    return false;
                }
                clock += 1;
                !closing
            });
            let work = report.spent.frameless().saturating_sub(before);
            if !work.is_zero() {
                last_work = Some(work);
            }
            if !go_on {
                break;
            }
        }
        clock
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Grid;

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
    fn the_pixels_painted_are_a_phase_of_the_display_a_tick_when_every_tick_paints_everything() {
        // `exit_after_ticks` paints everything every tick: n = 1 paints the display each
        // tick, n = 2 and 4 a phase of it (a quarter, a sixteenth of its pixels).
        for n in [1u32, 2, 4] {
            let options = WindowOptions {
                size: (320.0, 240.0),
                pixels_per_point: Some(1.0),
                grid: Grid::new(n).unwrap(),
                exit_after_ticks: Some(12),
                ..WindowOptions::default()
            };
            let report = run_offscreen(&options, Panel, 600).unwrap();
            assert_eq!(report.ticks, 12, "n = {n}");
            let phase = 320 * 240 / u64::from(n * n);
            assert_eq!(report.pixels_painted, 12 * phase, "n = {n}");
            assert_eq!(report.pixels_painted_full, 0, "n = {n}: nothing is crisp");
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
                parallel: crate::window::Parallel::WhenLong,
            };
            let ctx = egui::Context::default();
            let mut stage = Stage::new(&ctx, physical(from), &WindowOptions::default());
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
