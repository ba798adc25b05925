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

    /// A desktop recorded below the UI: a solid background, solid rectangles on fractional
    /// pixels and a line of text as a mask; with `circle`, a path too.
    #[cfg(feature = "tiny-skia")]
    struct Desktop {
        circle: bool,
        text: crate::SharedMask,
    }

    #[cfg(feature = "tiny-skia")]
    impl WindowApp for Desktop {
        fn ui(&mut self, ui: &mut egui::Ui) {
            ui.label("Over the recording");
        }
        fn paints_below(&self) -> bool {
            true
        }
        fn record_below(&mut self, size: Size) -> Option<crate::Recording<'_>> {
            use tiny_skia::{Color, FillRule, Paint, PathBuilder, Rect, Transform};
            let id = Transform::identity();
            let solid = |rgba: [u8; 4]| {
                let mut paint = Paint::default();
                paint.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
                paint
            };
            let mut rec = crate::Recording::new();
            let (w, h) = (size.width() as f32, size.height() as f32);
            rec.fill_rect(
                Rect::from_xywh(0.0, 0.0, w, h)?,
                &solid([30, 40, 60, 255]),
                id,
            );
            rec.fill_rect(
                Rect::from_xywh(40.3, 50.7, 180.45, 120.2)?,
                &solid([240; 4]),
                id,
            );
            let shadow = solid([0, 0, 0, 90]);
            rec.fill_rect(Rect::from_xywh(200.6, 30.25, 90.0, 61.5)?, &shadow, id);
            rec.fill_mask(&self.text, 60, 80, Color::from_rgba8(20, 20, 30, 255));
            if self.circle {
                let circle = PathBuilder::from_circle(250.0, 170.0, 21.5)?;
                rec.fill_path(&circle, &solid([200, 40, 90, 255]), FillRule::Winding, id);
            }
            Some(rec)
        }
    }

    #[cfg(feature = "tiny-skia")]
    #[test]
    fn a_window_over_exact_content_settles_without_refinement_and_over_a_path_with_it() {
        // Through the window's stage, as a window runs it: tiles that the recording below the
        // UI paints exactly (solid rectangles, masks) owe no refinement; a path's do.
        let mut mask = tiny_skia::Mask::new(90, 14).unwrap();
        let glyphs = tiny_skia::PathBuilder::from_rect(
            tiny_skia::Rect::from_xywh(1.5, 2.25, 86.0, 9.5).unwrap(),
        );
        let (rule, id) = (
            tiny_skia::FillRule::Winding,
            tiny_skia::Transform::identity(),
        );
        mask.fill_path(&glyphs, rule, true, id);
        let text = crate::SharedMask::new(mask);
        for circle in [false, true] {
            let run = |n: u32| {
                let options = WindowOptions {
                    size: (320.0, 240.0),
                    pixels_per_point: Some(1.0),
                    grid: Grid::new(n).unwrap(),
                    ..WindowOptions::default()
                };
                let app = Desktop {
                    circle,
                    text: text.clone(),
                };
                run_offscreen(&options, app, 600).unwrap()
            };
            let full = run(1).display.unwrap();
            for n in [2, 3, 4] {
                let report = run(n);
                assert!(
                    report.display.as_ref() == Some(&full),
                    "circle {circle}, n = {n}: not full redraw once idle"
                );
                let refined = report.pixels_painted_full > 0;
                assert_eq!(refined, circle, "circle {circle}, n = {n}: refined");
            }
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
