//! What accuracy costs in time: every method on several scenes, its time per tick against
//! full redraw (same run, alternating blocks of ticks), its error against the sharp full
//! render R(t) and against the accumulation-buffer motion blur B(t), and how a still scene
//! converges. Prints a markdown table, writes a CSV and plots (SVG and PNG).
//!
//! cargo run --release --all-features --example accuracy_cost
//! cargo run --release --all-features --example accuracy_cost -- --quick   (seconds, for CI)
//! cargo run --release --all-features --example accuracy_cost -- --size 3840x2160 --warm 90 \
//!     --no-flip --scene drag --method "full redraw" --method n=2 --method n=4 \
//!     --method "time 1/2 of n=1 auto"

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::testing::{RgbaImage, diff};
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::{Compositor, Grid, Settings, Size, Variant};

#[path = "../common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;
#[path = "../common/egui_scene.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod egui_scene;
#[path = "../common/svg.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod svg;

mod plots;
use plots::plots;

/// Run every method on every scene; print the table, write the CSV and the plots.
#[derive(Parser, Debug)]
#[command(
    long_about = None,
    after_help = "Exit status: 0 on success, 2 for a usage error, 1 when writing fails."
)]
struct Cli {
    /// A small version that runs in seconds (160x90, 16 ticks), for CI.
    #[arg(long)]
    quick: bool,
    /// Display size, WIDTHxHEIGHT. Default: 640x360 (160x90 with --quick); egui lays out its
    /// demo as on a desktop from about 550 points wide.
    #[arg(long, value_parser = cli::parse_size)]
    size: Option<Size>,
    /// Ticks per scene and method. Default: 48 (16 with --quick).
    #[arg(long, value_parser = clap::value_parser!(u32).range(8..=10_000))]
    ticks: Option<u32>,
    /// Output folder for accuracy_cost.csv, accuracy_cost.md and the plots.
    #[arg(long, default_value = "out/accuracy")]
    out: PathBuf,
    /// Only this scene (repeat the flag for several). Default: every scene but `drag`. One
    /// scene at a large size is what a run can afford: at 3840x2160 every scene takes hours
    /// here.
    #[arg(long = "scene", value_parser = SCENES)]
    scenes: Vec<String>,
    /// Only this method (repeat the flag for several; full redraw always runs, as the
    /// ratios' base). Default: every method.
    #[arg(long = "method")]
    methods: Vec<String>,
    /// Ticks every method runs before the measured ones (the same scene times for all): a
    /// budget learns its costs and an automatic grid finds its grid, as in an app that has
    /// run a while. The budget's 95th percentile is about the ticks after; a run from a cold
    /// start includes the automatic grid's search. Default: 0.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    warm: u32,
    /// Leave FLIP out (its columns show "-", the plots show PSNR against R(t)): at 3840x2160
    /// FLIP takes longer than everything else together.
    #[arg(long)]
    no_flip: bool,
}

/// Ticks timed in a row per method, before the next method's turn.
const BLOCK: u32 = 8;
/// A method keeps a time budget when its 95th percentile tick is at most this share of it.
const KEEPS: f64 = 1.2;
/// B(t) averages the full renders of this many tick times: the 2x2 grid's `n^2`.
const BLUR_TICKS: usize = 4;

/// An SVG illustration drifting across the display.
const ILLUSTRATION: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="640" height="360">
  <defs>
    <linearGradient id="sky" x1="0" y1="0" x2="0" y2="1">
      <stop offset="0" stop-color="#1d3557"/><stop offset="1" stop-color="#457b9d"/>
    </linearGradient>
    <radialGradient id="sun"><stop offset="0" stop-color="#ffd166"/><stop offset="1" stop-color="#ef476f"/></radialGradient>
  </defs>
  <rect x="-200" y="-200" width="1040" height="760" fill="url(#sky)"/>
  <circle cx="470" cy="110" r="60" fill="url(#sun)"/>
  <path d="M0 300 Q160 200 320 290 T640 270 L640 360 L0 360 Z" fill="#2a9d8f" stroke="#e9f5db" stroke-width="2"/>
  <g fill="none" stroke="#f1faee" stroke-width="1">
    <path d="M40 60 h120 M40 70 h90 M40 80 h110 M40 90 h70"/>
  </g>
  <text x="40" y="150" font-family="sans-serif" font-size="28" fill="#f1faee">frameless</text>
</svg>"##;

/// Builds scene `name` afresh (each method gets its own, since scenes keep state);
/// `drag-stops` stops at time `stop`.
fn scene(name: &str, stop: f64, anti_alias: bool) -> Box<dyn Scene> {
    let options = SceneOptions {
        anti_alias,
        ..SceneOptions::default()
    };
    match name {
        "desktop" => scenes::builtin("layers", options).expect("built in"),
        "small-shapes" => scenes::builtin("still", options).expect("built in"),
        "egui-drag" => Box::new(egui_scene::EguiScene::new(egui_scene::EguiUi::Drag)),
        "svg" => Box::new(
            svg::SvgScene::from_data(ILLUSTRATION.as_bytes(), (2.5, 1.0), anti_alias)
                .expect("the illustration parses"),
        ),
        "drag" => scenes::builtin("drag", options).expect("built in"),
        "drag-stops" => Box::new(scenes::StopsAt {
            scene: scenes::builtin("drag", options).expect("built in"),
            stop,
        }),
        _ => unreachable!("no scene {name}"),
    }
}

/// The scenes a run may choose; every one but `drag` runs by default (`drag-stops` is its first
/// half).
const SCENES: [&str; 6] = [
    "desktop",
    "small-shapes",
    "egui-drag",
    "svg",
    "drag-stops",
    "drag",
];

/// Whether scene `name` is drawn with tiny-skia (so that anti-aliasing can be turned off).
fn tiny_skia(name: &str) -> bool {
    name != "egui-drag"
}

/// One method: its name, its settings, and whether it draws without anti-aliasing.
struct Method {
    name: &'static str,
    settings: Settings,
    no_aa: bool,
}

fn methods(size: Size) -> Vec<Method> {
    let (w, h) = (size.width() as f32, size.height() as f32);
    let hole = Variant::Hole(Hole {
        centre: (w / 2.0, h / 2.0),
        radius: w.min(h) / 4.0,
        mode: HoleMode::Paper,
        seed: 1,
    });
    let g = |n| Settings::new(Grid::new(n).expect("1..=4"));
    // A pixel budget of `1/share` of the display's area, with damage tracking at n = 2.
    let budget = |share: u64| {
        g(2).with_damage_tracking(true)
            .with_budget(frameless::Budget::Pixels(size.area() as u64 / share))
    };
    let m = |name, settings, no_aa| Method {
        name,
        settings,
        no_aa,
    };
    vec![
        m("full redraw", g(1), false),
        m("n=2", g(2), false),
        m("n=3", g(3), false),
        m("n=4", g(4), false),
        m(
            "n=2 random",
            g(2).with_variant(Variant::Random { seed: 1 }),
            false,
        ),
        m(
            "n=2 semi ramp",
            g(2).with_variant(Variant::Semi {
                filter: TemporalFilter::Ramp,
            }),
            false,
        ),
        m(
            "n=2 semi gentle",
            g(2).with_variant(Variant::Semi {
                filter: TemporalFilter::Gentle,
            }),
            false,
        ),
        m("n=2 hole", g(2).with_variant(hole), false),
        m("n=2 damage+refine", g(2).with_damage_tracking(true), false),
        m(
            "n=2 damage no refine",
            g(2).with_damage_tracking(true).with_refinement(false),
            false,
        ),
        m("n=2 no AA", g(2), true),
        m("full redraw no AA", g(1), true),
        // Budgets, counted in pixels so that the rows are the same on every machine: tiles
        // at full resolution while a share of the display's area lasts, the rest at n = 2 or
        // at the grid the budget picks.
        m("budget 1/2 n=2", budget(2), false),
        m("budget 1/4 n=2", budget(4), false),
        m("budget 1/4 auto", budget(4).with_auto_grid(true), false),
        m("budget 1/8 auto", budget(8).with_auto_grid(true), false),
    ]
}

/// The errors of one displayed tick.
#[derive(Clone, Copy, Debug)]
struct Errors {
    psnr_r: f64,
    max_r: u8,
    flip_r: f32,
    psnr_b: f64,
    flip_b: f32,
}

fn flip(reference: &RgbaImage, test: &RgbaImage, on: bool) -> f32 {
    if !on {
        return f32::NAN;
    }
    let rgb = |i: &RgbaImage| -> Vec<u8> {
        i.data()
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    };
    let (w, h) = (reference.size().width(), reference.size().height());
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &rgb(test));
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&map).mean()
}

/// The mean of `images`, rounded: the accumulation-buffer motion blur.
fn mean(images: &[&RgbaImage]) -> RgbaImage {
    let first = images[0];
    let mut sum = vec![0u32; first.data().len()];
    for image in images {
        for (s, &v) in sum.iter_mut().zip(image.data()) {
            *s += u32::from(v);
        }
    }
    let k = images.len() as u32;
    let data = sum.iter().map(|&s| ((s + k / 2) / k) as u8).collect();
    RgbaImage::from_rgba8(first.size().width(), first.size().height(), data).expect("same size")
}

/// One method's run on one scene. The displays are not kept (at 3840x2160 every method's
/// ticks would not fit in memory): each is compared as it is shown, outside the timing.
struct Run {
    millis: Vec<f64>,
    /// The times of the ticks after the first of each block: a method's first tick after
    /// the others' ran finds its buffers out of the caches (at 3840x2160 it can take twice
    /// as long), which an app running one compositor does not meet. Medians and 95th
    /// percentiles are of these.
    warm: Vec<f64>,
    errors: Vec<Errors>,
    /// A hash of each tick's display, to find the tick from which it stops changing.
    hashes: Vec<u64>,
    /// Whether each tick's display equals R(t), byte for byte.
    exact: Vec<bool>,
    /// The grid size each tick ran at (the automatic grid changes it).
    grids: Vec<u32>,
}

/// A hash of a display's bytes, to tell whether it changed.
fn hash(data: &[u8]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    data.hash(&mut h);
    h.finish()
}

fn mean_of(v: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut count) = (0.0f64, 0.0f64);
    for x in v {
        sum += x;
        count += 1.0;
    }
    sum / count.max(1.0)
}

/// PSNR capped for averaging: an exact tick counts as 99 dB.
fn finite_psnr(p: f64) -> f64 {
    if p.is_finite() { p } else { 99.0 }
}

fn run(cli: &Cli) -> Result<(), String> {
    let size = cli.size.unwrap_or(if cli.quick {
        Size::new(160, 90).expect("valid")
    } else {
        Size::new(640, 360).expect("valid")
    });
    let ticks = cli.ticks.unwrap_or(if cli.quick { 16 } else { 48 });
    let mut methods = methods(size);
    let timed_names = ["time 1/2 of n=1 auto", "time 1/4 of n=1 auto"];
    for name in &cli.methods {
        if !methods.iter().any(|m| m.name == name) && !timed_names.contains(&name.as_str()) {
            let known: Vec<&str> = methods.iter().map(|m| m.name).chain(timed_names).collect();
            return Err(format!(
                "--method {name:?} is not a method; the methods are: {}",
                known.join(", ")
            ));
        }
    }
    let wanted = |name: &str| {
        cli.methods.is_empty() || name == "full redraw" || cli.methods.iter().any(|m| m == name)
    };
    methods.retain(|m| wanted(m.name));
    std::fs::create_dir_all(&cli.out)
        .map_err(|e| format!("cannot create {}: {e}", cli.out.display()))?;
    let chosen: Vec<&str> = if cli.scenes.is_empty() {
        SCENES.iter().copied().filter(|&s| s != "drag").collect()
    } else {
        SCENES
            .iter()
            .copied()
            .filter(|s| cli.scenes.iter().any(|c| c == s))
            .collect()
    };
    let timed_count = timed_names.iter().filter(|n| wanted(n)).count() as u64;
    let warm = cli.warm;
    // drag-stops stops halfway through the measured ticks.
    let stop = f64::from(warm + ticks / 2);
    let total =
        chosen.len() as u64 * (methods.len() as u64 + timed_count) * u64::from(warm + ticks);
    let bar = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} ticks {msg}")
            .expect("a valid template"),
    );
    let mut csv = String::from("scene,method,tick,ms,psnr_r,max_diff_r,flip_r,psnr_b,flip_b\n");
    let mut table = String::new();
    let mut summary: Vec<plots::Point> = Vec::new();
    let mut stop_curves: Vec<(String, Vec<f64>)> = Vec::new();
    for &scene_name in &chosen {
        bar.set_message(scene_name);
        // R(t): the sharp full render at each tick time, once per scene. The scene runs
        // through the warm-up's times too: an egui UI keeps state from frame to frame.
        let mut reference_scene = scene(scene_name, stop, true);
        let background = reference_scene.background();
        let full = Settings::default().with_background(background);
        for t in 0..warm {
            scenes::reference(reference_scene.as_mut(), size, full, f64::from(t));
        }
        let references: Vec<RgbaImage> = (0..ticks)
            .map(|t| {
                let time = f64::from(warm + t);
                let d = scenes::reference(reference_scene.as_mut(), size, full, time);
                RgbaImage::from_display(&d)
            })
            .collect();
        // Time budgets, a share of what this scene's full redraw takes here (timed over
        // its ticks first): at the same time per tick as a fixed grid, which is more exact?
        let full_ms = {
            let mut s = scene(scene_name, stop, true);
            let settings = Settings::new(Grid::FULL).with_background(s.background());
            let mut c = Compositor::new(size, settings);
            let mut ms: Vec<f64> = (0..ticks.min(16))
                .map(|_| {
                    let start = Instant::now();
                    scenes::tick(&mut c, s.as_mut());
                    start.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            ms.sort_by(f64::total_cmp);
            ms[ms.len() / 2]
        };
        let timed: Vec<Method> = timed_names
            .into_iter()
            .zip([2.0, 4.0])
            .filter(|(name, _)| wanted(name))
            .map(|(name, share)| {
                let budget = std::time::Duration::from_secs_f64(full_ms / share / 1e3);
                let settings = Settings::new(Grid::N2)
                    .with_damage_tracking(true)
                    .with_auto_grid(true)
                    .with_budget(frameless::Budget::Time(budget));
                Method {
                    name,
                    settings,
                    no_aa: false,
                }
            })
            .collect();
        // The CSV has no quoting: no method name may hold a comma.
        debug_assert!(methods.iter().chain(&timed).all(|m| !m.name.contains(',')));
        let applies = |m: &Method| !m.no_aa || tiny_skia(scene_name);
        let chosen: Vec<&Method> = methods
            .iter()
            .chain(&timed)
            .filter(|m| applies(m))
            .collect();
        let mut states: Vec<(Compositor, Box<dyn Scene>)> = chosen
            .iter()
            .map(|m| {
                let s = scene(scene_name, stop, !m.no_aa);
                let settings = m.settings.with_background(s.background());
                (Compositor::new(size, settings), s)
            })
            .collect();
        let mut runs: Vec<Run> = chosen
            .iter()
            .map(|_| Run {
                millis: Vec::new(),
                warm: Vec::new(),
                errors: Vec::new(),
                hashes: Vec::new(),
                exact: Vec::new(),
                grids: Vec::new(),
            })
            .collect();
        // The warm-up: every method runs the same first ticks, untimed.
        for (compositor, s) in &mut states {
            for t in 0..warm {
                if t > 0 {
                    s.damage(size, f64::from(t - 1), f64::from(t));
                }
                scenes::tick(compositor, s.as_mut());
                bar.inc(1);
            }
        }
        // B(t): the mean of the full renders at the last four tick times, the motion blur of
        // the paper's 2x2 grid: one target for every method, full redraw included.
        let blurs: Vec<RgbaImage> = (0..ticks as usize)
            .map(|t| {
                let shown: Vec<&RgbaImage> = (0..BLUR_TICKS)
                    .map(|j| &references[t.saturating_sub(j)])
                    .collect();
                mean(&shown)
            })
            .collect();
        // Alternating blocks: every method runs ticks b*BLOCK.. before any runs the next block.
        // Each display is compared as it is shown, outside the timing.
        let flip_on = !cli.no_flip;
        for block in 0..ticks.div_ceil(BLOCK) {
            for (k, (compositor, s)) in states.iter_mut().enumerate() {
                for t in block * BLOCK..((block + 1) * BLOCK).min(ticks) {
                    let grid = compositor.settings().grid().n();
                    // The scene's own work for this tick (an egui frame: layout, tessellation,
                    // preparation) is done before the timing, as the budget does not cover it:
                    // the timing is the renderer's alone.
                    let now = f64::from(warm + t);
                    if now > 0.0 {
                        s.damage(size, now - 1.0, now);
                    }
                    let start = Instant::now();
                    scenes::tick(compositor, s.as_mut());
                    let ms = start.elapsed().as_secs_f64() * 1e3;
                    runs[k].grids.push(grid);
                    let display = RgbaImage::from_display(compositor.display());
                    let (r, b) = (&references[t as usize], &blurs[t as usize]);
                    let cr = diff::compare(r, &display).map_err(|e| e.to_string())?;
                    let cb = diff::compare(b, &display).map_err(|e| e.to_string())?;
                    let e = Errors {
                        psnr_r: cr.psnr,
                        max_r: cr.max_channel_diff,
                        flip_r: flip(r, &display, flip_on),
                        psnr_b: cb.psnr,
                        flip_b: flip(b, &display, flip_on),
                    };
                    let run = &mut runs[k];
                    run.millis.push(ms);
                    if t > block * BLOCK {
                        run.warm.push(ms);
                    }
                    run.errors.push(e);
                    run.hashes.push(hash(display.data()));
                    run.exact.push(display.data() == r.data());
                    let _ = writeln!(
                        csv,
                        "{scene_name},{},{t},{ms:.4},{:.3},{},{:.5},{:.3},{:.5}",
                        chosen[k].name,
                        finite_psnr(e.psnr_r),
                        e.max_r,
                        e.flip_r,
                        finite_psnr(e.psnr_b),
                        e.flip_b
                    );
                    bar.inc(1);
                }
            }
        }
        let full_ms = cli::median(&runs[0].warm);
        // Errors while moving, after the first ticks (whose displays still show the fill and
        // whose B(t) reaches before tick 0).
        let moving = match scene_name {
            "drag-stops" => BLUR_TICKS..ticks as usize / 2,
            _ => BLUR_TICKS..ticks as usize,
        };
        let _ = writeln!(
            table,
            "\n### {scene_name} ({}x{}, {ticks} ticks)\n",
            size.width(),
            size.height()
        );
        let _ = writeln!(
            table,
            "| method | tick ms | / full redraw | p95 tick ms | PSNR vs R | FLIP vs R | PSNR vs B | FLIP vs B | still from | exact from | final PSNR | final max |"
        );
        let _ = writeln!(table, "|---|---|---|---|---|---|---|---|---|---|---|---|");
        for (k, m) in chosen.iter().enumerate() {
            let run = &runs[k];
            let ms = cli::median(&run.warm);
            let errs = &run.errors[moving.clone()];
            let psnr_r = mean_of(errs.iter().map(|e| finite_psnr(e.psnr_r)));
            let flip_r = mean_of(errs.iter().map(|e| f64::from(e.flip_r)));
            let psnr_b = mean_of(errs.iter().map(|e| finite_psnr(e.psnr_b)));
            let flip_b = mean_of(errs.iter().map(|e| f64::from(e.flip_b)));
            let p95 = cli::quantile(&run.warm, 0.95);
            // The first tick from which the display no longer changes, and from which it
            // equals full redraw, if any.
            let h = &run.hashes;
            let still = (0..h.len())
                .find(|&t| h[t..].iter().all(|&x| x == h[t]))
                .map_or("-".to_string(), |t| t.to_string());
            let exact = (0..h.len())
                .find(|&t| run.exact[t..].iter().all(|&x| x))
                .map_or("never".to_string(), |t| t.to_string());
            let metric = |v: f64| match v.is_nan() {
                true => "-".to_string(),
                false => format!("{v:.4}"),
            };
            let last = run.errors.last().expect("ticks ran");
            let _ = writeln!(
                table,
                "| {} | {ms:.3} | {:.3} | {p95:.3} | {psnr_r:.1} | {} | {psnr_b:.1} | {} | {still} | {exact} | {} | {} |",
                m.name,
                ms / full_ms,
                metric(flip_r),
                metric(flip_b),
                if last.psnr_r.is_finite() {
                    format!("{:.1}", last.psnr_r)
                } else {
                    "exact".into()
                },
                last.max_r
            );
            summary.push(plots::Point {
                scene: scene_name.into(),
                method: m.name.into(),
                ratio: ms / full_ms,
                flip_r,
                psnr_r,
            });
            if scene_name == "drag-stops" {
                let curve = run.errors.iter().map(|e| match flip_on {
                    true => f64::from(e.flip_r),
                    false => finite_psnr(e.psnr_r),
                });
                stop_curves.push((m.name.into(), curve.collect()));
            }
        }
        // Each time budget against the fixed grids that keep it: at the same time per tick,
        // is it at least as exact?
        for (k, m) in chosen.iter().enumerate() {
            let Some(frameless::Budget::Time(budget)) = m.settings.budget() else {
                continue;
            };
            let budget_ms = budget.as_secs_f64() * 1e3;
            let run = &runs[k];
            let psnr = |r: &Run| {
                mean_of(
                    r.errors[moving.clone()]
                        .iter()
                        .map(|e| finite_psnr(e.psnr_r)),
                )
            };
            let keeping: Vec<String> = chosen
                .iter()
                .zip(&runs)
                .filter(|(f, r)| {
                    f.settings.budget().is_none()
                        && !f.settings.damage_tracking()
                        && matches!(f.settings.variant(), Variant::Regular)
                        && !f.no_aa
                        && cli::quantile(&r.warm, 0.95) <= KEEPS * budget_ms
                })
                .map(|(f, r)| {
                    let p95 = cli::quantile(&r.warm, 0.95);
                    format!("{} {:.1} dB (p95 {p95:.2} ms)", f.name, psnr(r))
                })
                .collect();
            let grids: Vec<String> = (1..=4)
                .filter_map(|n| {
                    let count = run.grids.iter().filter(|&&g| g == n).count();
                    (count > 0).then(|| format!("n={n} {count} ticks"))
                })
                .collect();
            let _ = writeln!(
                table,
                "\n{} ({}): budget {budget_ms:.2} ms, p95 tick {:.2} ms ({:.2} of the budget), PSNR vs R {:.1} dB; the fixed grids that keep the budget too (p95 at most {KEEPS} of it): {}",
                m.name,
                grids.join(", "),
                cli::quantile(&run.warm, 0.95),
                cli::quantile(&run.warm, 0.95) / budget_ms,
                psnr(run),
                if keeping.is_empty() {
                    "none".to_string()
                } else {
                    keeping.join(", ")
                }
            );
        }
    }
    bar.finish_and_clear();
    let header = format!(
        "Accuracy and cost, {}x{}, {ticks} ticks per scene and method. R = the sharp full render \
         at the tick's time, B = the mean of the full renders at the last 4 tick times (the \
         accumulation-buffer motion blur of the paper's 2x2 grid, one target for every method). \
         Errors are means over the ticks the scene moves, from tick 4 (drag-stops stops halfway); still/exact from = the first tick from which \
         the display stops changing / equals full redraw. Methods alternate in blocks of 8 \
         ticks; tick times (median, p95) leave out each block's first tick, whose buffers the \
         other methods pushed out of the caches, and an egui scene's own frame (layout, \
         tessellation), run before each timed tick.\n",
        size.width(),
        size.height()
    );
    println!("{header}{table}");
    let write = |name: &str, text: &str| -> Result<(), String> {
        let path = cli.out.join(name);
        std::fs::File::create(&path)
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    };
    write("accuracy_cost.csv", &csv)?;
    write("accuracy_cost.md", &format!("{header}{table}"))?;
    plots(&cli.out, &chosen, &summary, &stop_curves, !cli.no_flip)?;
    println!(
        "wrote {} and the plots (pareto-*.svg/png, drag-stops-over-time.svg/png when that scene ran)",
        cli.out.join("accuracy_cost.csv").display()
    );
    Ok(())
}

fn main() -> ExitCode {
    cli::main::<Cli>(run)
}
