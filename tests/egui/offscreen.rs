//! `window::run_offscreen`: a window app rendered with no window, as the window would show it
//! once idle; no display needed.
#![cfg(all(feature = "offscreen", feature = "tiny-skia"))]

use frameless::tiny_skia::{FillRule, Paint, PathBuilder, Transform};
use frameless::window::{WindowApp, WindowOptions, run_offscreen};
use frameless::{Error, Grid, PhaseTarget};

/// Anti-aliased tiny-skia content below an egui window with text and a slider.
struct App {
    value: f32,
}

impl WindowApp for App {
    fn ui(&mut self, ui: &mut egui::Ui) {
        egui::Window::new("offscreen")
            .default_pos([40.0, 30.0])
            .show(ui.ctx(), |ui| {
                ui.label("egui over tiny-skia, no window");
                ui.add(egui::Slider::new(&mut self.value, 0.0..=1.0));
            });
    }

    fn paint_below(&mut self, target: &mut PhaseTarget) {
        let mut paint = Paint::default();
        paint.set_color_rgba8(220, 120, 40, 200);
        paint.anti_alias = true;
        if let Some(circle) = PathBuilder::from_circle(150.0, 110.0, 77.3) {
            target
                .canvas()
                .fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
        }
    }

    fn paints_below(&self) -> bool {
        true
    }
}

fn options(n: u32) -> WindowOptions {
    WindowOptions {
        size: (320.0, 240.0),
        grid: Grid::new(n).unwrap(),
        ..WindowOptions::default()
    }
}

#[test]
fn once_idle_every_grid_shows_exactly_what_full_redraw_shows() {
    let full = run_offscreen(&options(1), App { value: 0.3 }, 10_000).unwrap();
    assert!(full.ticks > 0 && full.egui_frames > 0);
    let full = full.display.unwrap();
    for n in 2..=4 {
        let report = run_offscreen(&options(n), App { value: 0.3 }, 10_000).unwrap();
        // It stopped by itself: idle long before the clock's limit.
        assert!(report.ticks < 1_000, "n = {n}: {} ticks", report.ticks);
        assert!(
            report.ticks >= u64::from(n * n),
            "n = {n}: {} ticks",
            report.ticks
        );
        assert_eq!(report.display.unwrap(), full, "n = {n}");
    }
}

#[test]
fn a_pixel_budget_of_the_display_is_full_redraw_from_the_first_tick() {
    // Two ticks of egui's app and the circle below it: with the budget, the first one is
    // already what full redraw shows; without, it is the blocky fill.
    let two = |options: WindowOptions| {
        let options = WindowOptions {
            exit_after_ticks: Some(1),
            ..options
        };
        run_offscreen(&options, App { value: 0.3 }, 10_000)
            .unwrap()
            .display
            .unwrap()
    };
    let full = two(options(1));
    for n in 2..=4 {
        for auto_grid in [false, true] {
            let budgeted = WindowOptions {
                budget: Some(frameless::Budget::Pixels(320 * 240)),
                auto_grid,
                ..options(n)
            };
            assert_eq!(two(budgeted), full, "n = {n}, auto grid {auto_grid}");
        }
        assert_ne!(
            two(options(n)),
            full,
            "n = {n}: the fill was sharp without a budget"
        );
    }
    // The automatic grid offscreen needs a budget: there is no refresh interval to take one.
    let auto = WindowOptions {
        auto_grid: true,
        ..options(2)
    };
    let refused = run_offscreen(&auto, App { value: 0.3 }, 10);
    assert!(
        matches!(refused, Err(Error::AutoGridNeedsBudget)),
        "{refused:?}"
    );
}

#[test]
fn a_fixed_tick_count_is_kept() {
    let mut o = options(2);
    o.exit_after_ticks = Some(7);
    let report = run_offscreen(&o, App { value: 0.3 }, 10_000).unwrap();
    assert_eq!(report.ticks, 7);
}

#[test]
fn sizes_that_are_no_display_are_errors() {
    for size in [
        (0.0, 10.0),
        (f64::NAN, 10.0),
        (10.0, f64::INFINITY),
        (1e6, 10.0),
    ] {
        let o = WindowOptions {
            size,
            ..WindowOptions::default()
        };
        let r = run_offscreen(&o, App { value: 0.3 }, 10);
        assert!(
            matches!(r, Err(Error::ZeroSize { .. } | Error::TooLarge { .. })),
            "{size:?}: {r:?}"
        );
    }
}

/// An egui window alone, under the randomized grid, sampled exactly or scattered.
struct RandomGrid {
    exact: bool,
}

impl WindowApp for RandomGrid {
    fn ui(&mut self, ui: &mut egui::Ui) {
        egui::Window::new("randomized")
            .default_pos([20.0, 20.0])
            .show(ui.ctx(), |ui| {
                ui.label("egui under the randomized grid");
                let _ = ui.button("a button");
            });
    }

    fn settings(&mut self, current: frameless::Settings) -> frameless::Settings {
        current.with_variant(frameless::Variant::Random { seed: 3 })
    }

    fn exact_random_grid(&self) -> bool {
        self.exact
    }
}

#[test]
fn the_randomized_grid_scattered_settles_later_to_the_same_pixels() {
    let full = run_offscreen(&options(1), RandomGrid { exact: true }, 10_000).unwrap();
    for n in [2, 4] {
        let exact = run_offscreen(&options(n), RandomGrid { exact: true }, 10_000).unwrap();
        let scattered = run_offscreen(&options(n), RandomGrid { exact: false }, 10_000).unwrap();
        assert_eq!(exact.display, full.display, "n = {n}, exact");
        assert_eq!(scattered.display, full.display, "n = {n}, scattered");
        // Scattered, the display is only exact once refined: more ticks to idle.
        assert!(
            scattered.ticks > exact.ticks,
            "n = {n}: {} ticks scattered, {} exact",
            scattered.ticks,
            exact.ticks
        );
    }
}

/// A button clicked by events the app injects through `raw_input`, then a close command.
struct Clicker {
    clicks: u32,
    frames: u32,
    button: Option<egui::Rect>,
}

impl WindowApp for Clicker {
    fn raw_input(&mut self, input: &mut egui::RawInput) {
        self.frames += 1;
        let Some(at) = self.button.map(|r| r.center()) else {
            return;
        };
        // Frame 3 presses on the button and frame 4 releases: a click, as egui-winit
        // would report one.
        let press = |pressed| egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        match self.frames {
            3 => input
                .events
                .extend([egui::Event::PointerMoved(at), press(true)]),
            4 => input.events.push(press(false)),
            _ => {}
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui) {
        let response = ui.button(format!("clicked {}", self.clicks));
        self.button = Some(response.rect);
        if response.clicked() {
            self.clicks += 1;
        }
        if self.frames >= 6 {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        } else {
            ui.ctx().request_repaint();
        }
    }
}

#[test]
fn injected_input_clicks_a_button_and_a_close_command_ends_the_run() {
    let mut app = Clicker {
        clicks: 0,
        frames: 0,
        button: None,
    };
    let report = run_offscreen(&options(2), &mut app, 10_000).unwrap();
    assert_eq!(
        app.clicks, 1,
        "the injected press and release are one click"
    );
    assert_eq!(report.egui_frames, 6, "the close command ended the run");
}

#[test]
fn every_parallel_choice_shows_the_same_and_the_run_says_where_its_time_went() {
    use frameless::window::Parallel;
    let run = |parallel| {
        let options = WindowOptions {
            parallel,
            ..options(2)
        };
        run_offscreen(&options, App { value: 0.7 }, 10_000).unwrap()
    };
    let want = run(Parallel::Always);
    for parallel in [Parallel::WhenLong, Parallel::Never] {
        let got = run(parallel);
        assert_eq!(got.ticks, want.ticks, "{parallel:?}");
        assert_eq!(got.display, want.display, "{parallel:?}");
    }
    // Each stage that ran took time; offscreen nothing is presented.
    let spent = want.spent;
    assert!(
        !spent.egui.is_zero() && !spent.prepare.is_zero(),
        "{spent:?}"
    );
    assert!(
        !spent.paint.is_zero() && !spent.resolve.is_zero(),
        "{spent:?}"
    );
    assert!(spent.present.is_zero(), "{spent:?}");
    assert_eq!(spent.total(), spent.egui + spent.frameless());
}
