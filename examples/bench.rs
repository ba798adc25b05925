//! Benchmark: time per tick of full redraw (n = 1) and of n = 2, 3, 4 on one scene, measured
//! side by side in one run, with the resolve step included and also timed on its own; on
//! request damage tracking (the scene's own reports against damage found by comparing
//! recordings, and none), the paper's variants, a budget, and refinement at 1 and 2 threads.
//!
//! cargo run --release --all-features --example bench
//! cargo run --release --all-features --example bench -- --scene drag --samples 100
//! cargo run --release --all-features --example bench -- --scene dashboard --damage --threads

use std::hint::black_box;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use frameless::stages::{ResolveMode, resolve};
use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::testing::{RgbaImage, diff};
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::{Compositor, Grid, Settings, Size, Variant};

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

#[path = "common/egui_scene.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod egui_scene;

/// Measure what a tick costs at each grid size, against full redraw.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// Scene to render: a built-in one (layers is pixel-bound), egui-demo, egui-gallery or
    /// egui-drag.
    #[arg(long, default_value = "layers")]
    scene: String,
    /// Display size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1920x1080", value_parser = cli::parse_size)]
    size: Size,
    /// Timed ticks per method (in rounds of 8 consecutive ticks per method).
    #[arg(long, default_value_t = 96, value_parser = clap::value_parser!(u32).range(3..=100_000))]
    samples: u32,
    /// The size of the window that the drag scene drags, WIDTHxHEIGHT (drag only).
    #[arg(long, value_parser = cli::parse_size)]
    window: Option<Size>,
    /// Draw without anti-aliasing.
    #[arg(long)]
    no_aa: bool,
    /// Also measure damage tracking, in the same run: on the scene's motion, the scene's own
    /// damage and (for a scene that records) damage found by comparing recordings, with
    /// refinement, against full redraw and against frameless without damage (median, worst
    /// and refining tick, painted pixels); on the scene held still, what an unchanged tick
    /// costs once refined.
    #[arg(long)]
    damage: bool,
    /// Also measure refinement at 1 and 2 threads: the scene held still, damaged everywhere
    /// and ticked until settled, its phase ticks and refining ticks timed apart; the
    /// displays must be identical.
    #[arg(long)]
    threads: bool,
    /// Also measure the paper's variants (randomized, semi-transparent, bleeding hole)
    /// against the regular grid and full redraw, in the same run.
    #[arg(long)]
    variants: bool,
    /// With a budget: the grid of the budget's row where the budget runs out, 1 to 4, or auto
    /// (the compositor picks it).
    #[arg(long, default_value = "2", value_parser = cli::parse_grid_arg)]
    grid: cli::GridArg,
    /// A budget to time beside the fixed grids, in the same rounds: its row, and a last line
    /// `budget T ms: p95 tick X ms, full redraw median F ms` for scripts.
    #[command(flatten)]
    budget: cli::BudgetArgs,
}

/// Ticks timed in a row per method and round.
const BLOCK: u32 = 8;
/// Ticks run before those of a block are timed (to bring the method's buffers in).
const WARM: u32 = 2;

fn run(cli: &Cli) -> Result<(), String> {
    let size = cli.size;
    egui_scene::refuse_ignored_flags(
        &cli.scene,
        &[("--no-aa", cli.no_aa), ("--window", cli.window.is_some())],
    )?;
    let options = SceneOptions {
        anti_alias: !cli.no_aa,
        window: cli.window.map(|s| (s.width() as f32, s.height() as f32)),
        ..SceneOptions::default()
    };
    let mut scene = egui_scene::by_name(&cli.scene, options)?;
    if cli.threads && scene.record(size, 0.0).is_none() {
        // Refused before anything is measured; threads_table says why.
        return threads_table(cli, scene.as_mut(), size);
    }
    let grids: Vec<Grid> = (1..=4).map(|n| Grid::new(n).expect("1..=4")).collect();
    let mut compositors: Vec<Compositor> = grids
        .iter()
        .map(|&g| Compositor::new(size, Settings::new(g).with_background(scene.background())))
        .collect();
    if cli.grid != cli::GridArg::Fixed(Grid::N2) && cli.budget.budget().is_none() {
        return Err("--grid sets the budget's row: give --budget-ms or --budget-pixels".into());
    }
    // The budget's row: the same scene, every tile damaged every tick as in the other rows.
    let budgeted = match cli.budget.budget() {
        Some(_) => {
            let settings = Settings::default().with_background(scene.background());
            compositors.push(Compositor::new(size, cli.budget.apply(settings, cli.grid)?));
            true
        }
        None => false,
    };

    // Warm up, and check the workload: every method must converge to an image close to full
    // redraw, and that image must not be blank, or the timings below would measure nothing.
    for c in &mut compositors {
        // The budget's row learns its costs, and an automatic grid settles on its grid.
        let warm = match c.settings().budget() {
            Some(_) => 3 * frameless::AUTO_GRID_PATIENCE,
            None => 2 * c.settings().grid().phase_count(),
        };
        for _ in 0..warm {
            scenes::tick(c, scene.as_mut());
        }
    }
    // Accuracy on a still frame (time frozen at 0): each method after n^2 ticks.
    let settings = Settings::default().with_background(scene.background());
    let full = RgbaImage::from_display(&scenes::reference(scene.as_mut(), size, settings, 0.0));
    let first = full.data()[..4].to_vec();
    if full.data().chunks_exact(4).all(|p| p == first.as_slice()) {
        return Err("the scene rendered a blank display; nothing would be measured".into());
    }
    let mut psnrs = Vec::new();
    for &grid in &grids {
        let mut c = Compositor::new(size, settings.with_grid(grid));
        for _ in 0..grid.phase_count() {
            c.tick(|t| scene.paint(t, 0.0));
        }
        let converged = RgbaImage::from_display(c.display());
        psnrs.push(
            diff::compare(&full, &converged)
                .map_err(|e| e.to_string())?
                .psnr,
        );
    }

    // Each round times every method once, so slow drifts of the machine hit all alike.
    let mut ticks = vec![Vec::new(); compositors.len()];
    let mut resolves = vec![Vec::new(); grids.len()];
    let mut copies = Vec::new();
    let mut buffer = vec![0u32; size.area()];
    let mut display = compositors[0].display().clone();
    let targets: Vec<_> = grids
        .iter()
        .map(|&g| {
            let mut t = frameless::PhaseTarget::new(size, g);
            t.set_phase(0, g.phase(1));
            t
        })
        .collect();
    // Each round times every method over a block of consecutive ticks, as an app runs one
    // compositor, so each runs with its own buffers warm; rounds alternate the methods, so
    // slow drifts of the machine hit all alike. The first ticks of a block are not timed.
    let rounds = cli.samples.div_ceil(BLOCK);
    let timed = |sample: u32| sample >= WARM;
    for _ in 0..rounds {
        for (k, c) in compositors.iter_mut().enumerate() {
            for sample in 0..WARM + BLOCK {
                let start = Instant::now();
                scenes::tick(c, scene.as_mut());
                let elapsed = start.elapsed();
                black_box(c.display().pixels()[0]);
                if timed(sample) {
                    ticks[k].push(elapsed);
                }
            }
        }
        for (k, t) in targets.iter().enumerate() {
            for sample in 0..WARM + BLOCK {
                let start = Instant::now();
                resolve(t, &mut display, ResolveMode::Scatter);
                let elapsed = start.elapsed();
                black_box(display.pixels()[size.area() / 2]);
                if timed(sample) {
                    resolves[k].push(elapsed);
                }
            }
        }
        for sample in 0..WARM + BLOCK {
            let start = Instant::now();
            buffer.copy_from_slice(black_box(compositors[0].display().pixels()));
            let elapsed = start.elapsed();
            black_box(buffer[size.area() / 3]);
            if timed(sample) {
                copies.push(elapsed);
            }
        }
    }

    let copy = cli::median_ms(&copies);
    let full_tick = cli::median_ms(&ticks[0]);
    println!(
        "scene {}, {}x{}, anti-aliasing {}, {} samples per method, medians on this machine",
        cli.scene,
        size.width(),
        size.height(),
        if cli.no_aa { "off" } else { "on" },
        cli.samples
    );
    println!(
        "{:<18} {:>10} {:>9} {:>13} {:>15} {:>12}",
        "method", "tick ms", "speed-up", "resolve ms", "resolve/copy", "PSNR dB"
    );
    for (k, grid) in grids.iter().enumerate() {
        let tick = cli::median_ms(&ticks[k]);
        let res = cli::median_ms(&resolves[k]);
        let psnr = psnrs[k];
        let name = if grid.n() == 1 {
            "full redraw (n=1)".to_string()
        } else {
            format!("frameless n={}", grid.n())
        };
        println!(
            "{name:<18} {tick:>10.3} {:>8.2}x {res:>13.3} {:>15.2} {:>12}",
            full_tick / tick,
            res / copy,
            if psnr.is_infinite() {
                "exact".to_string()
            } else {
                format!("{psnr:.1}")
            },
        );
    }
    let budget_line = budgeted.then(|| {
        let c = compositors.last().expect("the budget's row");
        let k = compositors.len() - 1;
        let tick = cli::median_ms(&ticks[k]);
        let ms: Vec<f64> = ticks[k].iter().map(|t| t.as_secs_f64() * 1e3).collect();
        let p95 = cli::quantile(&ms, 0.95);
        let settings = c.settings();
        let budget = settings.budget().expect("a budget");
        let grid = match settings.auto_grid() {
            true => format!("auto grid, at n={} now", settings.grid().n()),
            false => format!("n={} where it runs out", settings.grid().n()),
        };
        println!(
            "{:<18} {tick:>10.3} {:>8.2}x    (p95 {p95:.3} ms; {budget}, {grid})",
            "budget",
            full_tick / tick,
        );
        let spend = match budget {
            frameless::Budget::Time(t) => format!("{} ms", t.as_secs_f64() * 1e3),
            frameless::Budget::Pixels(p) => format!("{p} px"),
            _ => unreachable!("the budgets the flags make"),
        };
        format!("budget {spend}: p95 tick {p95:.3} ms, full redraw median {full_tick:.3} ms")
    });
    println!("copying the whole display once: {copy:.3} ms");
    if let Some(ui) = egui_scene::EguiUi::by_name(&cli.scene) {
        // The rasterizer on its own at full resolution, straight into 0x00RRGGBB words, as a
        // renderer into a softbuffer buffer would run: one buffer, frame after frame.
        let mut egui = egui_scene::EguiScene::new(ui);
        let mut words = vec![0u32; size.area()];
        let mut direct = Vec::new();
        for sample in 0..cli.samples + 3 {
            let start = Instant::now();
            egui.paint_xrgb(&mut words, size, 0.0)
                .map_err(|e| e.to_string())?;
            if sample >= 3 {
                direct.push(start.elapsed());
            }
            black_box(words[size.area() / 2]);
        }
        let differing = words
            .iter()
            .zip(compositors[0].display().pixels())
            .filter(|(a, b)| a != b)
            .count();
        if differing != 0 && ui != egui_scene::EguiUi::Drag {
            return Err(format!(
                "the direct render differs from full redraw in {differing} pixels"
            ));
        }
        let direct = cli::median_ms(&direct);
        // The drag's n = 1 ticks above also run egui's frame of each tick; this loop repaints
        // one frame: not comparable.
        let against = if ui == egui_scene::EguiUi::Drag {
            "one frame repainted; the n=1 ticks above also run egui's frames".to_string()
        } else {
            format!("{} than the n=1 tick", cli::speed_ratio(full_tick, direct))
        };
        println!(
            "egui at full resolution straight into 0x00RRGGBB words (clear + paint, no phase \
             image, no resolve; {} frames in a row): {direct:.3} ms, {against}",
            cli.samples,
        );
        index_orders(&mut egui, &mut words, size, cli.samples)?;
        straight_table(cli, ui, size, &grids, compositors[0].display())?;
    }
    println!(
        "tick = clear + paint + resolve; PSNR: a still frame after n^2 ticks against full redraw"
    );
    if cli.damage {
        damage_table(cli, scene.as_mut(), size)?;
        still_table(cli, scene.as_mut(), size)?;
    }
    if cli.threads {
        threads_table(cli, scene.as_mut(), size)?;
    }
    if cli.variants {
        variant_table(cli, scene.as_mut(), size)?;
    }
    if let Some(line) = budget_line {
        // Last, for scripts.
        println!("{line}");
    }
    Ok(())
}

/// The same egui frame ticked at each grid as the window runner ticks it: the rasterizer
/// painting each phase straight into the display at its samples (no phase image, no
/// resolve), in rounds that alternate the grids. Its n = 1 must show full redraw's pixels.
fn straight_table(
    cli: &Cli,
    ui: egui_scene::EguiUi,
    size: Size,
    grids: &[Grid],
    full: &frameless::DisplayImage,
) -> Result<(), String> {
    let mut runs: Vec<(Compositor, egui_scene::EguiScene)> = grids
        .iter()
        .map(|&g| {
            let scene = egui_scene::EguiScene::new(ui);
            let settings = Settings::new(g).with_background(scenes::Scene::background(&scene));
            (Compositor::new(size, settings), scene)
        })
        .collect();
    let mut ticks = vec![Vec::new(); runs.len()];
    for (c, scene) in &mut runs {
        for _ in 0..2 * c.settings().grid().phase_count() {
            scene.tick_straight(c);
        }
    }
    if ui != egui_scene::EguiUi::Drag && runs[0].0.display().pixels() != full.pixels() {
        return Err("egui painted straight into the display differs from full redraw".into());
    }
    for _ in 0..cli.samples.div_ceil(BLOCK) {
        for (k, (c, scene)) in runs.iter_mut().enumerate() {
            for sample in 0..WARM + BLOCK {
                let start = Instant::now();
                scene.tick_straight(c);
                let elapsed = start.elapsed();
                black_box(c.display().pixels()[0]);
                if sample >= WARM {
                    ticks[k].push(elapsed);
                }
            }
        }
    }
    // A still frame damaged everywhere and ticked until it settles, with damage tracking:
    // what one change of a still UI costs in all at each grid.
    let mut settles = vec![Vec::new(); runs.len()];
    if ui != egui_scene::EguiUi::Drag {
        for (c, _) in &mut runs {
            c.set_damage_tracking(true);
        }
        for _ in 0..cli.samples.div_ceil(BLOCK) {
            for (k, (c, scene)) in runs.iter_mut().enumerate() {
                c.damage_all();
                let start = Instant::now();
                while !c.is_settled() {
                    scene.tick_straight(c);
                }
                settles[k].push(start.elapsed());
                black_box(c.display().pixels()[0]);
            }
        }
    }
    println!("egui painted straight into the display at each grid, as in a window (tick = paint):");
    let first = cli::median_ms(&ticks[0]);
    for (k, grid) in grids.iter().enumerate() {
        let tick = cli::median_ms(&ticks[k]);
        let settle = match settles[k].is_empty() {
            true => String::new(),
            false => format!(
                "; settling after a change {:.3} ms",
                cli::median_ms(&settles[k])
            ),
        };
        println!(
            "  n={}  {tick:.3} ms a tick, {:.2}x the n=1 tick's speed{settle}",
            grid.n(),
            first / tick
        );
    }
    Ok(())
}

/// Times the paper's variants against the regular grid and full redraw, in one run.
fn variant_table(cli: &Cli, scene: &mut dyn scenes::Scene, size: Size) -> Result<(), String> {
    let background = scene.background();
    let (w, h) = (size.width() as f32, size.height() as f32);
    let hole = Hole {
        centre: (w / 2.0, h / 2.0),
        radius: w.min(h) / 4.0,
        mode: HoleMode::Paper,
        seed: 1,
    };
    let mut methods = vec![Method::new(
        "full redraw (n=1)".to_string(),
        Settings::new(Grid::FULL).with_background(background),
    )];
    let egui = egui_scene::EguiUi::by_name(&cli.scene).is_some();
    for n in [2, 4] {
        let grid = Grid::new(n).expect("1..=4");
        for (name, variant) in [
            ("regular", Variant::Regular),
            ("random", Variant::Random { seed: 1 }),
            (
                "semi ramp",
                Variant::Semi {
                    filter: TemporalFilter::Ramp,
                },
            ),
            ("hole", Variant::Hole(hole)),
        ] {
            let settings = Settings::new(grid)
                .with_background(background)
                .with_variant(variant);
            methods.push(Method::new(format!("n={n} {name}"), settings));
            if egui && name == "random" {
                // The paper's way: the regular phase sampled, scattered by the resolve.
                methods.push(Method {
                    scattered_random_grid: true,
                    ..Method::new(format!("n={n} random, scattered"), settings)
                });
            }
        }
    }
    time_methods(cli, scene, size, "the paper's variants", &methods)
}

/// The same frame with each triangle's indices rotated, and with its winding flipped, timed
/// against the natural order (alternating blocks), full resolution straight into words: the
/// fast paths must not depend on the index order a tessellator happens to emit.
fn index_orders(
    egui: &mut egui_scene::EguiScene,
    words: &mut [u32],
    size: Size,
    samples: u32,
) -> Result<(), String> {
    let natural = egui.primitives().to_vec();
    let reorder = |f: fn([u32; 3]) -> [u32; 3]| {
        let mut p = natural.clone();
        for prim in &mut p {
            if let egui::epaint::Primitive::Mesh(m) = &mut prim.primitive {
                for t in m.indices.chunks_exact_mut(3) {
                    t.copy_from_slice(&f([t[0], t[1], t[2]]));
                }
            }
        }
        p
    };
    let orders = [
        ("natural order", natural.clone()),
        ("indices rotated", reorder(|[a, b, c]| [b, c, a])),
        ("winding flipped", reorder(|[a, b, c]| [a, c, b])),
        // epaint 0.34 emitted its fans as (rim_i, apex, rim_i+1); 0.37 as (apex, rim_i, ..).
        ("epaint 0.34 order", reorder(|[a, b, c]| [b, a, c])),
    ];
    let mut times = vec![Vec::new(); orders.len()];
    let mut images: Vec<Vec<u32>> = vec![Vec::new(); orders.len()];
    for _ in 0..samples.div_ceil(BLOCK) {
        for (k, (_, p)) in orders.iter().enumerate() {
            egui.replace_primitives(p);
            for sample in 0..WARM + BLOCK {
                let start = Instant::now();
                egui.paint_xrgb(words, size, 0.0)
                    .map_err(|e| e.to_string())?;
                if sample >= WARM {
                    times[k].push(start.elapsed());
                }
                black_box(words[size.area() / 2]);
            }
            images[k] = words.to_vec();
        }
    }
    egui.replace_primitives(&natural);
    if images.iter().any(|i| i != &images[0]) {
        return Err("an index order changed the image".into());
    }
    let natural_ms = cli::median_ms(&times[0]);
    for (k, (name, _)) in orders.iter().enumerate() {
        let ms = cli::median_ms(&times[k]);
        println!(
            "  {name:<16} {ms:.3} ms a frame ({:+.1}% against the natural order; image identical)",
            100.0 * (ms / natural_ms - 1.0)
        );
    }
    Ok(())
}

/// Times full redraw, frameless and frameless with damage tracking (and refinement) on the
/// scene's own motion, alternating blocks of ticks, each method over the same tick times:
/// the scene's reported damage, and for a scene that records, damage found by comparing
/// recordings.
fn damage_table(cli: &Cli, scene: &mut dyn scenes::Scene, size: Size) -> Result<(), String> {
    let background = scene.background();
    let records = scene.record(size, 0.0).is_some();
    let mut methods = Vec::new();
    for n in [1, 2, 4] {
        let grid = Grid::new(n).expect("1..=4");
        let plain = Settings::new(grid).with_background(background);
        if n == 1 {
            methods.push(Method::new("full redraw (n=1)".to_string(), plain));
            // What a window runs at n = 1: only the damaged tiles, at full resolution.
            let tracked = plain.with_damage_tracking(true);
            methods.push(Method::new("n=1 + damage".to_string(), tracked));
            continue;
        }
        methods.push(Method::new(format!("frameless n={n}"), plain));
        let tracked = plain.with_damage_tracking(true);
        methods.push(Method::new(format!("n={n} + damage"), tracked));
        if records {
            methods.push(Method {
                found_damage: true,
                ..Method::new(format!("n={n} + found damage"), tracked)
            });
        }
    }
    time_methods(
        cli,
        scene,
        size,
        "damage tracking on the scene's own motion",
        &methods,
    )?;
    if records {
        println!("damage: the scene's own reports; found damage: recordings compared each tick");
    } else {
        println!("found damage: not measured, the scene does not record (egui finds its own)");
    }
    Ok(())
}

/// One tick of `scene`, its damage found by comparing recordings when `found`, else as the
/// scene reports it.
fn tick_damage(c: &mut Compositor, scene: &mut dyn Scene, found: bool) -> frameless::TickReport {
    match found {
        true => scenes::tick_auto(c, scene),
        false => scenes::tick(c, scene),
    }
}

/// Ticks of a still scene timed per round in [`still_table`].
const STILL_TICKS: u32 = 50;

/// What an unchanged tick costs once everything is refined, with reported damage (the scene
/// says nothing changed) and with found damage (recording the scene and comparing it with the
/// last tick's), against a full redraw of the same frame: rounds alternate the methods.
fn still_table(cli: &Cli, scene: &mut dyn scenes::Scene, size: Size) -> Result<(), String> {
    // The scene held at its first frame, reporting no damage.
    let mut still = scenes::StopsAt { scene, stop: 0.0 };
    let calls = still.record(size, 0.0).map(|r| r.len());
    let settings = Settings::new(Grid::N2).with_background(still.background());
    let mut methods: Vec<(&str, bool, Compositor)> = vec![(
        "unchanged tick, reported damage (none)",
        false,
        Compositor::new(size, settings.with_damage_tracking(true)),
    )];
    if calls.is_some() {
        methods.push((
            "unchanged tick, found damage",
            true,
            Compositor::new(size, settings.with_damage_tracking(true)),
        ));
    }
    for (name, found, c) in &mut methods {
        let mut ticks = 0;
        while !c.is_settled() {
            tick_damage(c, &mut still, *found);
            ticks += 1;
            if ticks > 64 {
                return Err(format!(
                    "{name}: the still scene did not settle in 64 ticks"
                ));
            }
        }
    }
    let mut full = Compositor::new(size, settings.with_grid(Grid::FULL));
    let mut full_ms = Vec::new();
    let mut still_ms = vec![Vec::new(); methods.len()];
    let rounds = cli.samples.div_ceil(BLOCK);
    for _ in 0..rounds {
        let start = Instant::now();
        scenes::tick(&mut full, &mut still);
        full_ms.push(start.elapsed().as_secs_f64() * 1e3);
        for (k, (name, found, c)) in methods.iter_mut().enumerate() {
            let start = Instant::now();
            for _ in 0..STILL_TICKS {
                let report = tick_damage(c, &mut still, *found);
                if !report.is_idle() {
                    return Err(format!("{name}: a still tick painted: {report:?}"));
                }
            }
            still_ms[k].push(start.elapsed().as_secs_f64() * 1e3 / f64::from(STILL_TICKS));
        }
    }
    let full_ms = cli::median(&full_ms);
    println!();
    let calls = calls.map_or(String::new(), |c| format!(", {c} calls"));
    println!("the scene held still{calls}, n = 2, median of {rounds} rounds:");
    println!("{:<40} {:>10} {:>12}", "method", "tick ms", "/ full tick");
    println!(
        "{:<40} {full_ms:>10.3} {:>11.1}%",
        "full redraw (n=1)", 100.0
    );
    for (k, (name, _, _)) in methods.iter().enumerate() {
        let ms = cli::median(&still_ms[k]);
        println!("{name:<40} {ms:>10.3} {:>11.1}%", 100.0 * ms / full_ms);
    }
    Ok(())
}

/// Refinement on every core: the scene held still, damaged everywhere, then ticked until
/// settled, in pools of 1 and 2 threads, rounds alternating the pools. Phase ticks and
/// refining ticks are timed apart; the displays must be identical.
fn threads_table(cli: &Cli, scene: &mut dyn scenes::Scene, size: Size) -> Result<(), String> {
    let settings = Settings::new(Grid::N2)
        .with_background(scene.background())
        .with_damage_tracking(true);
    let Some(recording) = scene.record(size, 0.0) else {
        return Err(format!(
            "--threads plays the scene's recording on each pool, and {} does not record; \
             egui's threads are measured by `peer --only threads`",
            cli.scene
        ));
    };
    let pools: Vec<rayon::ThreadPool> = [1, 2]
        .iter()
        .map(|&k| rayon::ThreadPoolBuilder::new().num_threads(k).build())
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mut refine_ms = [Vec::new(), Vec::new()];
    let mut phase_ms = [Vec::new(), Vec::new()];
    let mut displays = Vec::new();
    let rounds = cli.samples.div_ceil(BLOCK).min(15);
    for _ in 0..rounds {
        for (k, pool) in pools.iter().enumerate() {
            let mut c = Compositor::new(size, settings);
            c.tick_recording(&recording);
            let (mut refining, mut phases) = (0.0, 0.0);
            pool.install(|| {
                c.damage_all();
                while !c.is_settled() {
                    let start = Instant::now();
                    let report = c.tick_recording(&recording);
                    let ms = start.elapsed().as_secs_f64() * 1e3;
                    if report.refined {
                        refining += ms;
                    } else {
                        phases += ms;
                    }
                }
            });
            refine_ms[k].push(refining);
            phase_ms[k].push(phases);
            displays.push(c.display().clone());
        }
    }
    if displays.iter().any(|d| d != &displays[0]) {
        return Err("the refined display changed with the thread count".into());
    }
    let [refine1, refine2] = refine_ms.map(|v| cli::median(&v));
    let [phase1, phase2] = phase_ms.map(|v| cli::median(&v));
    println!();
    println!(
        "the scene held still, damaged everywhere, ticked until settled, n = 2, median of \
         {rounds} rounds (displays identical at 1 and 2 threads):"
    );
    println!(
        "{:<44} {:>10} {:>10} {:>9}",
        "ticks", "1 thread", "2 threads", "speed-up"
    );
    for (name, one, two) in [
        ("the n^2 phase ticks, ms in all", phase1, phase2),
        ("the refining ticks, ms in all", refine1, refine2),
    ] {
        let speed = match two > 0.0 {
            true => format!("{:.2}x", one / two),
            false => "-".to_string(),
        };
        println!("{name:<44} {one:>10.2} {two:>10.2} {speed:>9}");
    }
    Ok(())
}

/// A method timed by [`time_methods`].
struct Method {
    name: String,
    settings: Settings,
    /// An egui scene samples the randomized grid's regular phase, scattered by the resolve
    /// (`EguiRasterizer::set_exact_random_grid(false)`), instead of each block's own pixel.
    scattered_random_grid: bool,
    /// Damage found by comparing the scene's recordings ([`scenes::tick_auto`]), its own
    /// reports ignored.
    found_damage: bool,
}

impl Method {
    fn new(name: String, settings: Settings) -> Method {
        Method {
            name,
            settings,
            scattered_random_grid: false,
            found_damage: false,
        }
    }
}

/// Times each method on `scene`, alternating blocks of ticks, each method over the same
/// tick times, and prints median, worst and refining ticks against the first method.
fn time_methods(
    cli: &Cli,
    scene: &mut dyn scenes::Scene,
    size: Size,
    title: &str,
    methods: &[Method],
) -> Result<(), String> {
    // Each method gets its own scene: scenes keep state (an egui UI, its input), and methods
    // tick at their own times.
    let _ = scene;
    let options = SceneOptions {
        anti_alias: !cli.no_aa,
        window: cli.window.map(|s| (s.width() as f32, s.height() as f32)),
        ..SceneOptions::default()
    };
    let mut compositors: Vec<(Compositor, Box<dyn scenes::Scene>)> = methods
        .iter()
        .map(|m| {
            let scene: Box<dyn scenes::Scene> = match egui_scene::EguiUi::by_name(&cli.scene) {
                Some(ui) if m.scattered_random_grid => {
                    Box::new(egui_scene::EguiScene::new(ui).scattering_random_grid())
                }
                _ => egui_scene::by_name(&cli.scene, options)?,
            };
            Ok((Compositor::new(size, m.settings), scene))
        })
        .collect::<Result<_, String>>()?;
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); methods.len()];
    let mut worst = vec![Duration::ZERO; methods.len()];
    let mut refining: Vec<Vec<Duration>> = vec![Vec::new(); methods.len()];
    let mut painted = vec![0u64; methods.len()];
    // Warm up past the first fill and the first convergence.
    for (k, (c, scene)) in compositors.iter_mut().enumerate() {
        for _ in 0..2 * BLOCK {
            tick_damage(c, scene.as_mut(), methods[k].found_damage);
        }
    }
    let rounds = cli.samples.div_ceil(BLOCK);
    for _ in 0..rounds {
        for (k, (c, scene)) in compositors.iter_mut().enumerate() {
            for _ in 0..BLOCK {
                // The scene's own work for this tick (an egui frame: layout and tessellation)
                // is done before the timing, so that the timing is the renderer's alone.
                let now = c.next_tick() as f64;
                if now > 0.0 {
                    scene.damage(size, now - 1.0, now);
                }
                let start = Instant::now();
                let report = tick_damage(c, scene.as_mut(), methods[k].found_damage);
                let elapsed = start.elapsed();
                black_box(c.display().pixels()[0]);
                times[k].push(elapsed);
                worst[k] = worst[k].max(elapsed);
                painted[k] += report.painted_pixels;
                if report.refined {
                    refining[k].push(elapsed);
                }
            }
        }
    }
    let full = cli::median_ms(&times[0]);
    println!();
    println!(
        "{title} ({} ticks per method, alternating blocks):",
        times[0].len()
    );
    println!(
        "{:<22} {:>10} {:>12} {:>14} {:>16} {:>16}",
        "method", "tick ms", "/ full tick", "worst tick ms", "refining tick ms", "painted px/tick"
    );
    for (k, Method { name, .. }) in methods.iter().enumerate() {
        let tick = cli::median_ms(&times[k]);
        let refine = if refining[k].is_empty() {
            "-".to_string()
        } else {
            format!("{:.3}", cli::median_ms(&refining[k]))
        };
        println!(
            "{name:<22} {tick:>10.3} {:>11.1}% {:>14.3} {refine:>16} {:>16}",
            100.0 * tick / full,
            worst[k].as_secs_f64() * 1e3,
            painted[k] / times[k].len() as u64
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::main::<Cli>(run)
}
