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
mod panel;
mod text;

use desktop::Desktop;
use panel::Meter;

#[path = "../common/window_exit.rs"]
mod window_exit;

#[path = "../common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

/// A small desktop rendered through practically frameless rendering.
#[derive(Parser, Debug)]
#[command(
    long_about = None,
    after_help = "Keys: 1-4 grid, V variant, F filter, X egui exact or scattered under the \
                  randomized grid, H bleeding hole (follows the pointer), D damage tracking, R refinement, C crisp Notes window, P pause the \
                  animations, S split view (full \
                  redraw left, frameless right), F1 or ? help.\n\
                  Exit status: 0 on success, 2 for a usage error, 1 when the window fails."
)]
struct Cli {
    /// Grid size n to start with (1 = full redraw).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=4))]
    grid: u32,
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
    /// Save what the window showed last as PNG when it closes.
    #[arg(long)]
    screenshot: Option<std::path::PathBuf>,
    /// Start with the animations paused.
    #[arg(long)]
    paused: bool,
    /// Replay pointer and key input from FILE, one action a line: `TICK move X Y`,
    /// `TICK down`, `TICK up` or `TICK key K` (K: 1-4, v, f, x, h, r, d, c, p, s, ?). Lines
    /// starting with `#` are comments.
    #[arg(long, value_name = "FILE")]
    script: Option<std::path::PathBuf>,
    /// Render without a window (`window::run_offscreen`): the same frames and ticks until
    /// idle (or --ticks), with no input but the script's; save them with --screenshot.
    #[arg(long)]
    headless: bool,
}

/// One scripted input.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Action {
    Move(f32, f32),
    Down,
    Up,
    Key(char),
}

/// The keys the shell answers to, as the script names them.
const KEYS: &str = "1234vfxhrdcps?";

/// Parses a script: `(tick, action)` in tick order, or a message naming the bad line.
fn parse_script(text: &str) -> Result<Vec<(u64, Action)>, String> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let bad = |why: &str| format!("script line {}: {why}: '{line}'", k + 1);
        let words: Vec<&str> = line.split_whitespace().collect();
        let tick: u64 = words[0]
            .parse()
            .map_err(|_| bad("the first word must be a tick number"))?;
        let number = |w: Option<&&str>| -> Result<f32, String> {
            w.and_then(|w| w.parse::<f32>().ok())
                .filter(|v| v.is_finite() && (-1e5..1e5).contains(v))
                .ok_or_else(|| bad("move needs two finite coordinates"))
        };
        let action = match (words.get(1).copied(), words.len()) {
            (Some("move"), 4) => Action::Move(number(words.get(2))?, number(words.get(3))?),
            (Some("down"), 2) => Action::Down,
            (Some("up"), 2) => Action::Up,
            (Some("key"), 3) => {
                let mut chars = words[2].chars();
                match (chars.next().map(|c| c.to_ascii_lowercase()), chars.next()) {
                    (Some(c), None) if KEYS.contains(c) => Action::Key(c),
                    _ => return Err(bad(&format!("key must be one of {KEYS}"))),
                }
            }
            _ => return Err(bad("expected 'move X Y', 'down', 'up' or 'key K'")),
        };
        if out.last().is_some_and(|&(t, _)| t > tick) {
            return Err(bad("ticks must not go back"));
        }
        out.push((tick, action));
    }
    Ok(out)
}

/// Everything the control panel switches.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Controls {
    grid: u32,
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
    /// The egui window's state.
    volume: f32,
    wifi: bool,
    text: String,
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
            volume: 0.6,
            wifi: true,
            text: "drawn by frameless".into(),
        }
    }

    /// Applies what the script says for the ticks up to now. Its pointer reaches egui's
    /// widgets too, as `events`, the way real input does.
    fn replay(&mut self, events: &mut Vec<egui::Event>) {
        while let Some(&(tick, action)) = self.script.front() {
            if tick > self.ticks {
                break;
            }
            self.script.pop_front();
            let (at, down) = self.scripted.get_or_insert((self.pointer, false));
            let button = |pos, pressed| egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            };
            match action {
                Action::Move(x, y) => {
                    *at = egui::pos2(x, y);
                    events.push(egui::Event::PointerMoved(*at));
                }
                Action::Down => {
                    *down = true;
                    events.push(button(*at, true));
                }
                Action::Up => {
                    *down = false;
                    events.push(button(*at, false));
                }
                Action::Key(c) => self.key(c),
            }
        }
    }

    /// Does what key `c` (one of [`KEYS`]) switches.
    fn key(&mut self, c: char) {
        let before = self.controls;
        let k = &mut self.controls;
        match c {
            '1'..='4' => k.grid = c as u32 - '0' as u32,
            'v' => k.variant = k.variant.next(),
            'f' => k.filter = (k.filter + 1) % FILTERS.len(),
            'x' => k.random_exact = !k.random_exact,
            'h' => {
                k.variant = if k.variant == VariantChoice::Hole {
                    VariantChoice::Regular
                } else {
                    VariantChoice::Hole
                }
            }
            'r' => k.refinement = !k.refinement,
            'c' => k.crisp_windows[0] = !k.crisp_windows[0],
            'd' => k.damage_tracking = !k.damage_tracking,
            'p' => k.paused = !k.paused,
            's' => k.split = !k.split,
            _ => k.help = !k.help,
        }
        if self.controls != before {
            self.damage.push(PixelRect::of_size(self.size));
        }
    }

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

    fn keys(&mut self, ui: &egui::Ui) {
        let keys = [
            (egui::Key::Num1, '1'),
            (egui::Key::Num2, '2'),
            (egui::Key::Num3, '3'),
            (egui::Key::Num4, '4'),
            (egui::Key::V, 'v'),
            (egui::Key::F, 'f'),
            (egui::Key::X, 'x'),
            (egui::Key::H, 'h'),
            (egui::Key::R, 'r'),
            (egui::Key::C, 'c'),
            (egui::Key::D, 'd'),
            (egui::Key::P, 'p'),
            (egui::Key::S, 's'),
            (egui::Key::F1, '?'),
            (egui::Key::Questionmark, '?'),
        ];
        // Not while typing into the egui window's text field.
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let pressed: Vec<char> = ui.input(|i| {
            keys.iter()
                .filter(|(key, _)| i.key_pressed(*key))
                .map(|&(_, c)| c)
                .collect()
        });
        for c in pressed {
            self.key(c);
        }
    }

    /// Drags desktop windows by their title bars (where the pointer is not over the panel),
    /// raising a window when it is clicked.
    fn pointer(&mut self, ui: &egui::Ui) {
        let ctx = ui.ctx().clone();
        let over_ui = ctx.is_pointer_over_egui();
        let (pos, pressed, down) = match self.scripted {
            // Replayed input: a press is the button going down since the last frame.
            Some((at, down)) => (
                Some(at),
                down && self.drag.is_none() && !self.was_down,
                down,
            ),
            None => ctx.input(|i| {
                (
                    i.pointer.hover_pos(),
                    i.pointer.primary_pressed(),
                    i.pointer.primary_down(),
                )
            }),
        };
        self.was_down = down;
        let over_ui = match self.scripted {
            Some((at, _)) => self.ui_rects.iter().any(|r| r.contains(at)),
            None => over_ui,
        };
        let Some(pos) = pos else { return };
        if pos != self.pointer && self.controls.variant == VariantChoice::Hole {
            // The hole follows the pointer: its old and new places change.
            self.damage.push(PixelRect::covering(
                self.pointer.x - 130.0,
                self.pointer.y - 130.0,
                self.pointer.x + 130.0,
                self.pointer.y + 130.0,
                self.size,
            ));
            self.damage.push(PixelRect::covering(
                pos.x - 130.0,
                pos.y - 130.0,
                pos.x + 130.0,
                pos.y + 130.0,
                self.size,
            ));
        }
        self.pointer = pos;
        if pressed && !over_ui {
            // The topmost window under the pointer comes to the front.
            if let Some(k) = (0..self.desktop.windows.len())
                .rev()
                .find(|&k| self.desktop.windows[k].contains(pos))
            {
                let w = self.desktop.windows.remove(k);
                let grab = w
                    .on_title(pos)
                    .then(|| pos - egui::pos2(w.rect.0, w.rect.1));
                self.desktop.windows.push(w);
                self.drag = grab.map(|g| (self.desktop.windows.len() - 1, g));
            }
        }
        if !down {
            self.drag = None;
        }
        if let Some((k, grab)) = self.drag {
            // What moved is found by comparing the desktop's recordings.
            let to = pos - grab;
            self.desktop.windows[k].rect.0 = to.x;
            self.desktop.windows[k].rect.1 = to.y;
        }
    }
}

impl Shell {
    fn split_x(&self) -> u32 {
        let n = self.controls.grid;
        let tile = 64u32.div_ceil(n) * n;
        (self.size.width() / 2 / tile * tile).max(tile)
    }

    /// Times a full redraw of the desktop (what `--grid 1` does each tick) on the content
    /// of the tick just shown.
    fn time_full_redraw(&mut self) {
        let size = self.size;
        let mut reference = match self.reference.take() {
            Some(c) if c.size() == size => c,
            _ => frameless::Compositor::new(size, Settings::new(Grid::FULL)),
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
        current
            .with_grid(Grid::new(self.controls.grid).expect("1..=4"))
            .with_variant(self.variant())
            .with_refinement(self.controls.refinement)
            .with_damage_tracking(self.controls.damage_tracking)
    }

    fn ticked(&mut self, report: &TickReport, times: &TickTimes) {
        self.ticks += 1;
        self.times = *times;
        self.meter.ticked(times.latency);
        let took = times.paint + times.resolve;
        if self.ticks % 60 == 1 && !self.controls.paused {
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
    let controls = Controls {
        grid: cli.grid,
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
        grid: Grid::new(cli.grid).expect("range checked by the parser"),
        exit_after_ticks: cli.ticks,
        exit_after: cli.seconds,
        tick_rate: cli.tick_rate.unwrap_or_default(),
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
    window_exit::finish(result, cli.screenshot.as_deref())
}
