//! The demo desktop: windows to drag, widgets that move by themselves, and a control panel
//! that switches every trade-off of frameless while you watch, with live tick statistics.
//! The desktop (`desktop.rs`, text in `text.rs`) is recorded each tick; frameless finds what
//! changed by itself.
//!
//! cargo run --release --all-features --example shell
//! (without a display: xvfb-run -a cargo run --release --all-features --example shell -- --ticks 200 --screenshot shell.png,
//! or headless: cargo run --release --all-features --example render -- --scene drag)

use std::collections::VecDeque;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::window::{TickTimes, WindowApp, WindowOptions, run, run_offscreen};
use frameless::{Damage, Grid, PixelRect, Recording, Settings, Size, TickReport, Variant};

mod desktop;
mod input;
mod panel;
mod script;
mod text;

use desktop::Desktop;
use panel::Meter;
use script::{Action, parse_script};

#[path = "../common/window_exit.rs"]
mod window_exit;

#[path = "../common/turns.rs"]
#[allow(
    dead_code,
    reason = "the shell runs until closed: it never stops the turns early"
)]
mod turns;

#[path = "../common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

/// A small desktop rendered through practically frameless rendering.
#[derive(Parser, Debug)]
#[command(
    long_about = None,
    after_help = "Keys: 1-4 grid, A automatic grid (keeps to the budget), T tile overlay, V variant, F filter, X egui exact or scattered under the \
                  randomized grid, H bleeding hole (follows the pointer), D damage tracking, R refinement, C crisp Notes window, P pause the \
                  animations, S split view (full \
                  redraw left, frameless right), F1 or ? help.\n\
                  Exit status: 0 on success, 2 for a usage error, 1 when the window fails."
)]
struct Cli {
    /// Grid size n to start with (1 = full redraw), or auto: the compositor picks the grid
    /// that keeps to the budget (by default half a 60 Hz tick, 8.3 ms).
    #[arg(long, default_value = "2", value_parser = cli::parse_grid_arg)]
    grid: cli::GridArg,
    #[command(flatten)]
    budget: cli::BudgetArgs,
    /// Render this many ticks (ticking continuously), then close.
    #[arg(long)]
    ticks: Option<u64>,
    /// Close after this many seconds (ticking only as needed) and print what was done.
    #[arg(long, value_parser = window_exit::parse_seconds)]
    seconds: Option<Duration>,
    /// How often to tick while there is work: `display` (the monitor's refresh rate),
    /// `unlimited`, or a rate in Hz.
    /// (Default: display. A window's flag: --headless runs a 60 Hz clock of its own.)
    #[arg(long, value_parser = window_exit::parse_tick_rate)]
    tick_rate: Option<frameless::window::TickRate>,
    /// Where a redraw's work runs: `when-long` (on rayon's pool after a redraw of 4 ms or
    /// more, else on the window's thread), `always` (on the pool) or `never`.
    #[arg(long, default_value = "when-long", value_parser = window_exit::parse_parallel)]
    parallel: frameless::window::Parallel,
    /// Save what the window showed last as PNG when it closes.
    #[arg(long)]
    screenshot: Option<std::path::PathBuf>,
    /// Start with the animations paused.
    #[arg(long)]
    paused: bool,
    /// Replay pointer and key input from FILE, one action a line: `TICK move X Y`,
    /// `TICK down`, `TICK up` or `TICK key K` (K: 1-4, a, v, f, x, h, r, d, c, p, s, t, ?). Lines
    /// starting with `#` are comments.
    #[arg(long, value_name = "FILE")]
    script: Option<std::path::PathBuf>,
    /// Render without a window (`window::run_offscreen`): the same frames and ticks until
    /// idle (or --ticks), with no input but the script's; save them with --screenshot.
    #[arg(long)]
    headless: bool,
    /// Switch between --grid and this grid every two seconds from the window's start on (in
    /// pairs of turns, one of each, in an order a fixed sequence picks), and print each
    /// grid's CPU (the process's, as a share of one core) over the turns it ran, each from
    /// 1.4 s after its switch (the new grid paints the desktop in phases and refines it),
    /// without the first four seconds: two grids measured over the same animations, each
    /// turn beside the other's. Fixed grids only; in a window only (offscreen, time is the
    /// 60 Hz clock's).
    #[arg(long, value_parser = cli::parse_grid_arg, conflicts_with = "headless")]
    alternate_with: Option<cli::GridArg>,
}

/// Everything the control panel switches.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Controls {
    grid: u32,
    /// The compositor picks the grid to keep to the budget (`grid` is where it starts).
    auto_grid: bool,
    /// What a tick may spend on full-resolution tiles; `None`: the plain method at the grid.
    budget: Option<frameless::Budget>,
    /// Each tile's treatment of the last tick drawn over the display.
    tiles: bool,
    variant: VariantChoice,
    filter: usize,
    hole_crisp: bool,
    /// Under the randomized grid, egui sampled at each block's own pixel (off: scattered).
    random_exact: bool,
    refinement: bool,
    damage_tracking: bool,
    /// Crisp (full resolution when damaged) per desktop window, by title.
    crisp_windows: [bool; 3],
    paused: bool,
    help: bool,
    /// Left half full redraw (crisp), right half frameless.
    split: bool,
}

/// Ticks between two timings of full redraw for the panel. One a second cost the animating
/// shell a tenth of its CPU at n = 2 (a whole redraw of the desktop, 10 to 17 ms here, beside
/// ticks of 2 ms); the desktop, and so the number, changes little from one to the next.
const FULL_REDRAW_EVERY: u64 = 600;

/// The desktop windows, in the order of `Controls::crisp_windows`.
const WINDOW_TITLES: [&str; 3] = ["Notes", "Photos", "Terminal"];

/// The paper's variants, as the panel and the V and H keys choose them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum VariantChoice {
    Regular,
    Random,
    Semi,
    Hole,
}

impl VariantChoice {
    /// In the panel's order, which V steps through.
    const ALL: [VariantChoice; 4] = [
        VariantChoice::Regular,
        VariantChoice::Random,
        VariantChoice::Semi,
        VariantChoice::Hole,
    ];

    /// The panel's name for it.
    fn name(self) -> &'static str {
        match self {
            VariantChoice::Regular => "regular",
            VariantChoice::Random => "random",
            VariantChoice::Semi => "semi",
            VariantChoice::Hole => "hole",
        }
    }

    /// The next in [`VariantChoice::ALL`], round to the first.
    fn next(self) -> VariantChoice {
        let at = VariantChoice::ALL
            .iter()
            .position(|&v| v == self)
            .unwrap_or(0);
        VariantChoice::ALL[(at + 1) % VariantChoice::ALL.len()]
    }
}
const FILTERS: [TemporalFilter; 3] = [
    TemporalFilter::Box,
    TemporalFilter::Ramp,
    TemporalFilter::Gentle,
];

struct Shell {
    desktop: Desktop,
    drag: Option<(usize, egui::Vec2)>,
    controls: Controls,
    pointer: egui::Pos2,
    size: Size,
    /// Damage since the last tick, from drags and the panel.
    damage: Vec<PixelRect>,
    started: Instant,
    /// The animation clock in seconds (paused: frozen); with --ticks, ticks / 60.
    clock: f64,
    fixed_step: bool,
    ticks: u64,
    /// Recent tick times in ms, and painted pixels of the last tick.
    history: VecDeque<f32>,
    /// The last tick's paint, resolve and present times.
    times: TickTimes,
    /// Ticks per second, the process's CPU use and input latency, as the panel shows them.
    meter: Meter,
    painted: u64,
    refined: u64,
    /// Scripted input still to come, and the scripted pointer (position, button down).
    script: std::collections::VecDeque<(u64, Action)>,
    scripted: Option<(egui::Pos2, bool)>,
    was_down: bool,
    /// Where egui drew last frame (the panel, the egui window): scripted presses there are
    /// not the desktop's.
    ui_rects: Vec<egui::Rect>,
    /// Full redraw of the same desktop, timed now and then beside the ticks: a compositor
    /// at n = 1 without damage tracking, and its recent times in ms.
    reference: Option<frameless::Compositor>,
    full_redraw: VecDeque<f32>,
    /// The last tick's regions and how each was rendered, for the tile overlay, and its grid.
    plan: Vec<frameless::stages::Region>,
    grid_now: u32,
    /// The egui window's state.
    volume: f32,
    wifi: bool,
    text: String,
    /// Two grids in turns (`--alternate-with`).
    turns: Option<turns::Turns>,
}

impl Shell {
    fn new(controls: Controls, fixed_step: bool) -> Shell {
        Shell {
            desktop: Desktop::new(),
            drag: None,
            controls,
            pointer: egui::pos2(400.0, 300.0),
            size: Size::new(1, 1).expect("valid"),
            damage: Vec::new(),
            started: Instant::now(),
            clock: 0.0,
            fixed_step,
            ticks: 0,
            history: VecDeque::new(),
            times: TickTimes::default(),
            meter: Meter::new(),
            painted: 0,
            refined: 0,
            script: Default::default(),
            scripted: None,
            was_down: false,
            ui_rects: Vec::new(),
            reference: None,
            full_redraw: VecDeque::new(),
            plan: Vec::new(),
            grid_now: controls.grid,
            volume: 0.6,
            wifi: true,
            text: "drawn by frameless".into(),
            turns: None,
        }
    }
}

impl Shell {
    fn variant(&self) -> Variant {
        match self.controls.variant {
            VariantChoice::Random => Variant::Random { seed: 7 },
            VariantChoice::Semi => Variant::Semi {
                filter: FILTERS[self.controls.filter],
            },
            VariantChoice::Hole => Variant::Hole(Hole {
                centre: (self.pointer.x, self.pointer.y),
                radius: 90.0,
                mode: if self.controls.hole_crisp {
                    HoleMode::Crisp
                } else {
                    HoleMode::Paper
                },
                seed: 7,
            }),
            VariantChoice::Regular => Variant::Regular,
        }
    }

    /// Where the split view divides: the middle, down to whole tiles of the compositor, since
    /// crisp is granted by the tile.
    fn split_x(&self) -> u32 {
        let tile = frameless::TILE_SIDE;
        (self.size.width() / 2 / tile * tile).max(tile)
    }

    /// Times a full redraw of the desktop (what `--grid 1` does each tick) on the content
    /// of the tick just shown.
    fn time_full_redraw(&mut self) {
        let size = self.size;
        let mut reference = match self.reference.take() {
            Some(c) if c.size() == size => c,
            _ => {
                // Its first tick touches fresh memory, which full redraw does not pay.
                let mut fresh = frameless::Compositor::new(size, Settings::new(Grid::FULL));
                let recording = self.desktop.record(size, self.clock as f32);
                fresh.tick(|target| recording.play(&mut target.canvas()));
                fresh
            }
        };
        // Recording included: full redraw records and plays the desktop once.
        let start = Instant::now();
        let recording = self.desktop.record(size, self.clock as f32);
        reference.tick(|target| recording.play(&mut target.canvas()));
        self.full_redraw
            .push_back(start.elapsed().as_secs_f32() * 1e3);
        if self.full_redraw.len() > 15 {
            self.full_redraw.pop_front();
        }
        self.reference = Some(reference);
    }
}

impl WindowApp for Shell {
    fn raw_input(&mut self, input: &mut egui::RawInput) {
        self.replay(&mut input.events);
    }

    fn ui(&mut self, ui: &mut egui::Ui) {
        if !self.script.is_empty() {
            // An egui frame every tick until the script is done.
            ui.ctx().request_repaint();
        }
        self.keys(ui);
        self.panel(ui);
        self.pointer(ui);
        if !self.controls.paused {
            // The live statistics: a new egui frame ten times a second while things move.
            ui.ctx().request_repaint_after(Duration::from_millis(100));
        }
    }

    fn paints_below(&self) -> bool {
        true
    }

    fn crisp(&self) -> Vec<PixelRect> {
        let mut crisp: Vec<PixelRect> = self
            .desktop
            .windows
            .iter()
            .filter(|w| {
                let k = WINDOW_TITLES.iter().position(|t| *t == w.title);
                k.is_some_and(|k| self.controls.crisp_windows[k])
            })
            .map(|w| w.bounds(self.size))
            .collect();
        // The panel's live numbers stay readable: crisp, not blurred over n^2 ticks.
        if let Some(panel) = self.ui_rects.first() {
            crisp.push(PixelRect::covering(
                panel.min.x,
                panel.min.y,
                panel.max.x,
                panel.max.y,
                self.size,
            ));
        }
        if self.controls.split {
            // Full resolution whenever it changes: what full redraw shows.
            crisp.push(PixelRect::from_xywh(
                0,
                0,
                self.split_x(),
                self.size.height(),
            ));
        }
        crisp
    }

    fn animating(&self) -> bool {
        !self.controls.paused
    }

    fn damage_below(&mut self, size: Size) -> Damage {
        if size != self.size {
            self.size = size;
            return Damage::All;
        }
        // The desktop's own changes are found by comparing its recordings; what is left is
        // the display's, not the content's: the hole moving, the panel's switches.
        Damage::Rects(std::mem::take(&mut self.damage))
    }

    fn exact_random_grid(&self) -> bool {
        self.controls.random_exact
    }

    fn settings(&mut self, current: Settings) -> Settings {
        if let Some(turns) = &mut self.turns {
            // The panel shows the grid of the turn.
            self.controls.grid = turns.grid_at(self.started.elapsed()).n();
        }
        let c = &self.controls;
        let settings = current
            .with_grid(Grid::new(c.grid).expect("1..=4"))
            .with_variant(self.variant())
            .with_refinement(c.refinement)
            .with_damage_tracking(c.damage_tracking)
            .with_auto_grid(c.auto_grid);
        match c.budget {
            Some(budget) => settings.with_budget(budget),
            None => settings.without_budget(),
        }
    }

    fn planned(&mut self, plan: &frameless::stages::TickPlan) {
        self.plan.clear();
        self.plan.extend_from_slice(plan.regions());
        self.grid_now = plan.grid().n();
    }

    fn ticked(&mut self, report: &TickReport, times: &TickTimes) {
        self.ticks += 1;
        self.times = *times;
        self.meter.ticked(times.latency);
        let took = times.record + times.paint + times.resolve;
        if self.ticks % FULL_REDRAW_EVERY == 1 && !self.controls.paused {
            self.time_full_redraw();
        }
        self.painted = report.painted_pixels;
        self.refined += u64::from(report.refined);
        self.history.push_back(took.as_secs_f32() * 1e3);
        if self.history.len() > 120 {
            self.history.pop_front();
        }
        if !self.controls.paused {
            self.clock = if self.fixed_step {
                self.clock + 1.0 / 60.0
            } else {
                self.started.elapsed().as_secs_f64()
            };
        }
    }

    fn record_below(&mut self, size: Size) -> Option<Recording<'_>> {
        Some(self.desktop.record(size, self.clock as f32))
    }
}

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let auto_grid = cli.grid == cli::GridArg::Auto;
    // The automatic grid without a budget of its own keeps to half a 60 Hz tick.
    let budget = cli
        .budget
        .budget()
        .or(
            auto_grid.then_some(frameless::Budget::Time(Duration::from_secs_f64(
                1.0 / 120.0,
            ))),
        );
    let controls = Controls {
        grid: cli.grid.grid().n(),
        auto_grid,
        budget,
        tiles: false,
        variant: VariantChoice::Regular,
        filter: 1,
        hole_crisp: false,
        random_exact: true,
        refinement: true,
        damage_tracking: true,
        crisp_windows: [false; 3],
        paused: cli.paused,
        help: false,
        split: false,
    };
    let mut shell = Shell::new(controls, cli.ticks.is_some() || cli.headless);
    // Two seconds a turn, 1.4 s of it to settle: after a switch the shell's desktop is
    // painted in phases and then refined, which 0.4 s does not cover (1 s turns gave
    // n = 2 / n = 1 0.76 and 0.79 where 2 s turns gave 0.61 and 0.63).
    match turns::Turns::for_flag(
        (!auto_grid).then(|| cli.grid.grid()),
        cli.alternate_with
            .map(|g| (g != cli::GridArg::Auto).then(|| g.grid())),
        Duration::from_secs(2),
        Duration::from_millis(1400),
    ) {
        Ok(turns) => shell.turns = turns,
        Err(e) => {
            eprintln!("shell: {e}");
            return ExitCode::from(2);
        }
    }
    shell.meter.parallel = cli.parallel;
    if let Some(path) = &cli.script {
        let script = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read script {}: {e}", path.display()))
            .and_then(|text| parse_script(&text));
        match script {
            Ok(script) => shell.script = script.into(),
            Err(message) => {
                eprintln!("shell: {message}");
                return ExitCode::from(2);
            }
        }
    }
    let options = WindowOptions {
        title: "frameless shell".into(),
        size: (1100.0, 720.0),
        grid: cli.grid.grid(),
        budget,
        auto_grid,
        exit_after_ticks: cli.ticks,
        exit_after: cli.seconds,
        tick_rate: cli.tick_rate.unwrap_or_default(),
        parallel: cli.parallel,
        ..WindowOptions::default()
    };
    let result = if cli.headless {
        if cli.tick_rate.is_some() {
            eprintln!(
                "shell: --tick-rate paces a window; --headless runs its own 60 Hz clock \
                 (use --seconds or --ticks there)"
            );
            return ExitCode::from(2);
        }
        // An hour of the 60 Hz clock at most (or --seconds of it): the animations run
        // unless paused.
        let ticks = cli
            .seconds
            .map_or(216_000, |s| (s.as_secs_f64() * 60.0).ceil() as u64);
        run_offscreen(&options, &mut shell, ticks)
    } else {
        run(options, &mut shell)
    };
    if let Some(turns) = &shell.turns {
        println!("{}", turns.summary());
    }
    window_exit::finish(result, cli.screenshot.as_deref())
}
