//! egui_demo_lib's demo windows in a real window, rendered through frameless.
//!
//! cargo run --release --all-features --example egui_demo -- --grid 2
//! (without a display: xvfb-run -a cargo run --release --all-features --example egui_demo -- --exit-after-ticks 120,
//! or headless, its Widget Gallery dragged: cargo run --release --all-features --example egui_demo -- --headless --drag --seconds 8)
//!
//! `--alternate-with 2` (with `--grid 1`) switches between the two grids every second from
//! the first press on and prints each grid's CPU over the same drag: what `window_cost`
//! compares where separate runs move with the machine by more than the difference.

use std::process::ExitCode;

use clap::Parser;
use std::time::Instant;

use frameless::window::{TickTimes, WindowApp, WindowOptions, run, run_offscreen};

#[path = "common/window_exit.rs"]
mod window_exit;

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

#[path = "common/turns.rs"]
mod turns;
use turns::Turns;

/// Run egui's demo app through practically frameless rendering.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// Grid size n: each tick renders 1/n^2 of the pixels (1 = full redraw), or auto: the grid
    /// that keeps to the budget (without --budget-ms, half the tick interval).
    #[arg(long, default_value = "2", value_parser = cli::parse_grid_arg)]
    grid: cli::GridArg,
    #[command(flatten)]
    budget: cli::BudgetArgs,
    /// The window's inner size in logical points, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x800", value_parser = cli::parse_size)]
    size: frameless::Size,
    /// Close after this many ticks and print what was done (ticks continuously until then).
    #[arg(long)]
    exit_after_ticks: Option<u64>,
    /// Close after this many seconds and print what was done (ticking only as needed).
    #[arg(long, value_parser = window_exit::parse_seconds)]
    seconds: Option<std::time::Duration>,
    /// How often to tick while there is work: `display` (the monitor's refresh rate),
    /// `unlimited`, or a rate in Hz.
    #[arg(long, default_value = "display", value_parser = window_exit::parse_tick_rate)]
    tick_rate: frameless::window::TickRate,
    /// Where a redraw's work runs: `when-long` (on rayon's pool after a redraw of 4 ms or
    /// more, else on the window's thread), `always` (on the pool) or `never`.
    #[arg(long, default_value = "when-long", value_parser = window_exit::parse_parallel)]
    parallel: frameless::window::Parallel,
    /// What to show: `demo` (egui_demo_lib's demo windows) or `lone` (one small window with a
    /// label and a button: an app whose own work is small, for measuring the runner).
    #[arg(long, default_value = "demo", value_parser = ["demo", "lone"])]
    app: String,
    /// Open the window without a title bar and borders.
    #[arg(long)]
    no_decorations: bool,
    /// Save the last displayed frame as PNG when the window closes.
    #[arg(long)]
    screenshot: Option<std::path::PathBuf>,
    /// Run without a window (`window::run_offscreen`): the same egui frames and ticks on a
    /// 60 Hz clock of its own, until idle, or for --seconds of that clock.
    #[arg(long, conflicts_with_all = ["tick_rate", "no_decorations"])]
    headless: bool,
    /// With --headless: drag the Widget Gallery by its title bar round an ellipse, one
    /// pointer event a tick (as `window_cost` drags it in a window at 60 events a second),
    /// from the clock's first second on. Its cost a tick is steady enough to count in
    /// instructions (valgrind), where a window's CPU moves with the machine.
    #[arg(long, requires = "headless")]
    drag: bool,
    /// From the first pointer press on, switch between --grid and this grid every second
    /// (in pairs of turns, one of each, in an order a fixed sequence picks), and print each
    /// grid's CPU (the process's, as a share of one core) over the turns it ran, each from
    /// 0.4 s after its switch (the new grid's first pass over the display), without the
    /// first two seconds, until the pointer is released: two grids measured over the same
    /// drag, each turn beside the other's. Fixed grids only.
    /// (In a window only: offscreen, time is the 60 Hz clock's, not the CPU's.)
    #[arg(long, value_parser = cli::parse_grid_arg, conflicts_with = "headless")]
    alternate_with: Option<cli::GridArg>,
}

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let grid = cli.grid.grid();
    let auto_grid = cli.grid == cli::GridArg::Auto;
    let alternation = match Turns::for_flag(
        (!auto_grid).then_some(grid),
        cli.alternate_with
            .map(|g| (g != cli::GridArg::Auto).then(|| g.grid())),
        std::time::Duration::from_secs(1),
        std::time::Duration::from_millis(400),
    ) {
        Ok(turns) => turns,
        Err(e) => {
            eprintln!("egui_demo: {e}");
            return ExitCode::from(2);
        }
    };
    let options = WindowOptions {
        title: match auto_grid {
            true => "frameless: egui demo, automatic grid".to_string(),
            false => format!("frameless: egui demo, n = {}", grid.n()),
        },
        grid,
        budget: cli.budget.budget(),
        auto_grid,
        exit_after_ticks: cli.exit_after_ticks,
        size: (f64::from(cli.size.width()), f64::from(cli.size.height())),
        exit_after: cli.seconds,
        tick_rate: cli.tick_rate,
        parallel: cli.parallel,
        decorations: !cli.no_decorations,
        ..WindowOptions::default()
    };
    let mut demo = Demo {
        demo: (cli.app == "demo").then(egui_demo_lib::DemoWindows::default),
        first_press: None,
        ticks: 0,
        settled: 0,
        frames: 0,
        drag: cli.drag.then_some(0),
        grab: None,
        alternation,
    };
    let result = if cli.headless {
        // An hour of the 60 Hz clock at most, or --seconds of it.
        let ticks = cli
            .seconds
            .map_or(216_000, |s| (s.as_secs_f64() * 60.0).ceil() as u64);
        let options = WindowOptions {
            exit_after: None,
            ..options
        };
        run_offscreen(&options, &mut demo, ticks)
    } else {
        run(options, &mut demo)
    };
    if let Some(alternation) = &demo.alternation {
        println!("{}", alternation.summary());
    }
    if let Some(at) = demo.first_press {
        println!(
            "since the first press: {} ticks, {} settled, {} egui frames in {:.3} s",
            demo.ticks,
            demo.settled,
            demo.frames,
            at.elapsed().as_secs_f64()
        );
    }
    window_exit::finish(result, cli.screenshot.as_deref())
}

/// egui's demo, counting what runs once a pointer button is first pressed (the start of a
/// scripted drag: `window_cost` reads the line this prints).
struct Demo {
    /// egui's demo windows, or `None` for the lone window.
    demo: Option<egui_demo_lib::DemoWindows>,
    first_press: Option<Instant>,
    ticks: u64,
    /// Of those ticks, the ones after which the display showed exactly what full redraw
    /// shows (nothing owed: [`TickReport::settled`](frameless::TickReport::settled)).
    settled: u64,
    frames: u64,
    /// The scripted drag's egui frames so far, if there is one (`--drag`).
    drag: Option<u32>,
    /// Where the drag grabs: the middle of the dragged window's title bar, found where egui
    /// placed the window once it has settled.
    grab: Option<egui::Pos2>,
    /// Two grids taking turns from the first press on (`--alternate-with`).
    alternation: Option<Turns>,
}

impl WindowApp for Demo {
    fn raw_input(&mut self, input: &mut egui::RawInput) {
        let Some(frame) = self.drag.as_mut() else {
            return;
        };
        *frame += 1;
        // A second to settle, then the pointer presses on the dragged window's title bar
        // and drags it round an ellipse 130 points wide, a turn every two seconds, in whole
        // points as a pointer moves (as `window_cost` drags it).
        let (Some(k), Some(grab)) = (frame.checked_sub(60), self.grab) else {
            return;
        };
        let (x, y) = (grab.x, grab.y);
        let a = k as f32 / 120.0 * std::f32::consts::TAU;
        let at = egui::pos2(
            (x + 130.0 * a.sin()).floor(),
            (y + 130.0 * (1.0 - a.cos()) * 0.6).floor(),
        );
        input.events.push(egui::Event::PointerMoved(at));
        if k == 0 {
            input.events.push(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed: true,
                modifiers: egui::Modifiers::NONE,
            });
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui) {
        // Whether this frame's input has a pointer button going down (or up).
        let button = |down: bool| {
            ui.input(|i| {
                (i.events.iter()).any(
                    |e| matches!(e, egui::Event::PointerButton { pressed, .. } if *pressed == down),
                )
            })
        };
        if self.first_press.is_none() && button(true) {
            self.first_press = Some(Instant::now());
        }
        // Grids in turns stop counting at the release.
        if let (Some(_), Some(alternation)) = (self.first_press, &mut self.alternation)
            && button(false)
        {
            alternation.stop();
        }
        self.frames += u64::from(self.first_press.is_some());
        if let Some(frame) = self.drag {
            // A frame every tick: the scripted pointer moves every tick.
            ui.ctx().request_repaint();
            if frame == 59 {
                // The Widget Gallery's (or the lone window's) title bar, as egui keys a
                // window's area: by its title as an `Option`.
                let title = match self.demo {
                    Some(_) => egui_demo_lib::Demo::name(&egui_demo_lib::WidgetGallery::default()),
                    None => "Lone",
                };
                let id = egui::Id::unique(Some(title));
                let rect = ui.ctx().memory(|m| m.area_rect(id));
                self.grab = rect.map(|r| egui::pos2(r.center().x, r.min.y + 12.0));
            }
        }
        match &mut self.demo {
            Some(demo) => demo.ui(ui),
            None => {
                egui::Window::new("Lone")
                    .default_pos([40.0, 40.0])
                    .show(ui.ctx(), |ui| {
                        ui.label("A window alone: drag it by its title");
                        let _ = ui.button("Press");
                    });
            }
        }
    }

    fn settings(&mut self, current: frameless::Settings) -> frameless::Settings {
        match (&mut self.alternation, self.first_press) {
            (Some(alternation), Some(at)) => current.with_grid(alternation.grid_at(at.elapsed())),
            _ => current,
        }
    }

    fn ticked(&mut self, report: &frameless::TickReport, _times: &TickTimes) {
        let counting = self.first_press.is_some();
        self.ticks += u64::from(counting);
        self.settled += u64::from(counting && report.settled);
    }
}
