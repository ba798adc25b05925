//! Benchmark: what automatic damage costs and what it saves, against damage the scene reports
//! by hand and against none, measured in one run.
//!
//! cargo run --release --all-features --example auto_damage
//! cargo run --release --all-features --example auto_damage -- --size 1280x720 --rounds 9
//!
//! - The still dashboard (about 2,000 calls): the time of an unchanged tick once everything is
//!   refined, with automatic damage (recording the scene and comparing it with the last tick's)
//!   and with reported damage (the scene says nothing changed), against a full redraw.
//! - The drag scene: display pixels painted over a run of ticks with each kind of damage,
//!   and the time per tick.
//!
//! The methods alternate in rounds; each figure is the median over rounds.

use std::time::Instant;

use clap::Parser;
use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::{Compositor, Grid, Settings, Size, TickReport};

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

/// Automatic damage against reported damage and none.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// Display size, WIDTHxHEIGHT.
    #[arg(long, default_value = "1920x1080", value_parser = cli::parse_size)]
    size: Size,
    /// Grid size n.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=4))]
    grid: u32,
    /// Rounds; each times every method once, in turn.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=1000))]
    rounds: u32,
    /// Ticks of the drag scene per round.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    ticks: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Damage {
    /// Every tick paints a phase of everything (the paper's plain method).
    None,
    /// The scene's own reports.
    Reported,
    /// Found by comparing recordings.
    Auto,
}

fn tick(c: &mut Compositor, scene: &mut dyn Scene, damage: Damage) -> TickReport {
    match damage {
        Damage::Auto => scenes::tick_auto(c, scene),
        Damage::None | Damage::Reported => scenes::tick(c, scene),
    }
}

fn compositor(size: Size, grid: Grid, damage: Damage) -> Compositor {
    Compositor::new(
        size,
        Settings::new(grid)
            .with_background([30, 50, 80, 255])
            .with_damage_tracking(damage != Damage::None),
    )
}

fn run(cli: &Cli) -> Result<(), String> {
    let grid = Grid::new(cli.grid).map_err(|e| e.to_string())?;
    let size = cli.size;
    let mut dashboard =
        scenes::builtin("dashboard", SceneOptions::default()).ok_or("no dashboard scene")?;
    let calls = dashboard
        .record(size, 0.0)
        .map(|r| r.len())
        .ok_or("the dashboard records")?;

    // The still dashboard: full redraw, and unchanged ticks once settled.
    let methods = [Damage::Reported, Damage::Auto];
    let mut settled: Vec<Compositor> = methods
        .iter()
        .map(|&d| {
            let mut c = compositor(size, grid, d);
            while !c.is_settled() {
                tick(&mut c, dashboard.as_mut(), d);
            }
            c
        })
        .collect();
    let mut full = compositor(size, Grid::FULL, Damage::None);
    let (mut full_ms, mut still_ms) = (Vec::new(), vec![Vec::<f64>::new(); methods.len()]);
    const STILL_TICKS: u32 = 50;
    for _ in 0..cli.rounds {
        let start = Instant::now();
        tick(&mut full, dashboard.as_mut(), Damage::None);
        full_ms.push(start.elapsed().as_secs_f64() * 1e3);
        for (k, &d) in methods.iter().enumerate() {
            let start = Instant::now();
            for _ in 0..STILL_TICKS {
                let report = tick(&mut settled[k], dashboard.as_mut(), d);
                if !report.is_idle() {
                    return Err(format!("{d:?}: a still tick painted: {report:?}"));
                }
            }
            still_ms[k].push(start.elapsed().as_secs_f64() * 1e3 / f64::from(STILL_TICKS));
        }
    }
    let full_ms = cli::median(&full_ms);
    let still: Vec<f64> = still_ms.iter().map(|v| cli::median(v)).collect();

    // The drag scene: painted pixels and time per tick, from the same start.
    let drag_methods = [Damage::None, Damage::Reported, Damage::Auto];
    let mut painted = [0u64; 3];
    let mut drag_ms = vec![Vec::<f64>::new(); 3];
    for _ in 0..cli.rounds {
        for (k, &d) in drag_methods.iter().enumerate() {
            let mut scene = scenes::builtin("drag", SceneOptions::default()).ok_or("no drag")?;
            let mut c = compositor(size, grid, d);
            // Settled first: the tiles' first phases are the same for all.
            let mut settle = 0;
            while d != Damage::None && !c.is_settled() && settle < 64 {
                tick(&mut c, scene.as_mut(), d);
                settle += 1;
            }
            let mut pixels = 0;
            let start = Instant::now();
            for _ in 0..cli.ticks {
                pixels += tick(&mut c, scene.as_mut(), d).painted_pixels;
            }
            drag_ms[k].push(start.elapsed().as_secs_f64() * 1e3 / f64::from(cli.ticks));
            painted[k] = pixels;
        }
    }
    let drag: Vec<f64> = drag_ms.iter().map(|v| cli::median(v)).collect();

    // Refinement on every core: the dashboard damaged everywhere, then ticked until settled,
    // in pools of 1 and 2 threads. Phase ticks paint one region (the whole phase, one
    // thread); refining ticks paint bands of rows at once.
    let mut scene = scenes::builtin("dashboard", SceneOptions::default()).ok_or("no dashboard")?;
    let recording = scene.record(size, 0.0).ok_or("the dashboard records")?;
    let pools: Vec<rayon::ThreadPool> = [1, 2]
        .iter()
        .map(|&k| rayon::ThreadPoolBuilder::new().num_threads(k).build())
        .collect::<Result<_, _>>()
        .map_err(|e| e.to_string())?;
    let mut refine_ms = [Vec::new(), Vec::new()];
    let mut phase_ms = [Vec::new(), Vec::new()];
    let mut displays = Vec::new();
    for _ in 0..cli.rounds {
        for (k, pool) in pools.iter().enumerate() {
            let mut c = compositor(size, grid, Damage::Auto);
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

    println!(
        "Automatic damage at {}x{}, n = {}, median of {} rounds:\n",
        size.width(),
        size.height(),
        grid.n(),
        cli.rounds
    );
    println!("| still dashboard ({calls} calls) | per tick | share of a full redraw |");
    println!("|---|---|---|");
    println!("| full redraw (n = 1) | {full_ms:.2} ms | 100% |");
    for (k, name) in ["reported damage (none)", "automatic damage"]
        .iter()
        .enumerate()
    {
        println!(
            "| unchanged tick, {name} | {:.3} ms | {:.1}% |",
            still[k],
            100.0 * still[k] / full_ms
        );
    }
    println!();
    println!(
        "| drag, {} ticks | painted pixels per tick | against reported | time per tick |",
        cli.ticks
    );
    println!("|---|---|---|---|");
    for (k, name) in ["no damage (plain)", "reported damage", "automatic damage"]
        .iter()
        .enumerate()
    {
        println!(
            "| {name} | {:.0} | {:.2}x | {:.2} ms |",
            painted[k] as f64 / f64::from(cli.ticks),
            painted[k] as f64 / painted[1].max(1) as f64,
            drag[k]
        );
    }
    println!();
    println!("| dashboard damaged everywhere, until settled | 1 thread | 2 threads | speed-up |");
    println!("|---|---|---|---|");
    println!(
        "| the n^2 phase ticks (one region each) | {phase1:.2} ms | {phase2:.2} ms | {:.2}x |",
        phase1 / phase2
    );
    println!(
        "| the refining ticks (bands of rows at once) | {refine1:.2} ms | {refine2:.2} ms | {:.2}x |",
        refine1 / refine2
    );
    println!("identical displays at 1 and 2 threads: true");
    Ok(())
}

fn main() -> std::process::ExitCode {
    cli::main::<Cli>(run)
}
