//! Benchmark: time per tick of full redraw (n = 1) and of n = 2, 3, 4 on one scene, measured
//! side by side in one run, with the resolve step included and also timed on its own.
//!
//! cargo run --release --all-features --example bench
//! cargo run --release --all-features --example bench -- --scene drag --samples 100

use std::hint::black_box;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use frameless::scenes::{self, SceneOptions};
use frameless::{Compositor, Grid, ResolveMode, RgbaImage, Settings, Size, diff, resolve};

#[path = "common/cli.rs"]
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
    /// Display width.
    #[arg(long, default_value_t = 1920)]
    width: u32,
    /// Display height.
    #[arg(long, default_value_t = 1080)]
    height: u32,
    /// Timed ticks per method (rounds; each round times every method once).
    #[arg(long, default_value_t = 40, value_parser = clap::value_parser!(u32).range(3..=100_000))]
    samples: u32,
    /// Draw without anti-aliasing.
    #[arg(long)]
    no_aa: bool,
}

fn median(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1e3
}

fn run(cli: &Cli) -> Result<(), String> {
    let size = Size::new(cli.width, cli.height).map_err(|e| e.to_string())?;
    let options = SceneOptions {
        anti_alias: !cli.no_aa,
        ..SceneOptions::default()
    };
    let mut scene = egui_scene::by_name(&cli.scene, options)?;
    let grids: Vec<Grid> = (1..=4).map(|n| Grid::new(n).expect("1..=4")).collect();
    let mut compositors: Vec<Compositor> = grids
        .iter()
        .map(|&g| Compositor::new(size, Settings::new(g).with_background(scene.background())))
        .collect();

    // Warm up, and check the workload: every method must converge to an image close to full
    // redraw, and that image must not be blank, or the timings below would measure nothing.
    for c in &mut compositors {
        for _ in 0..2 * c.settings().grid().phase_count() {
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
    let mut ticks = vec![Vec::new(); grids.len()];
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
    for _ in 0..cli.samples {
        for (k, c) in compositors.iter_mut().enumerate() {
            let start = Instant::now();
            scenes::tick(c, scene.as_mut());
            ticks[k].push(start.elapsed());
            black_box(c.display().pixels()[0]);
        }
        for (k, t) in targets.iter().enumerate() {
            let start = Instant::now();
            resolve(t, &mut display, ResolveMode::Scatter);
            resolves[k].push(start.elapsed());
            black_box(display.pixels()[size.area() / 2]);
        }
        let start = Instant::now();
        buffer.copy_from_slice(black_box(compositors[0].display().pixels()));
        copies.push(start.elapsed());
        black_box(buffer[size.area() / 3]);
    }

    let copy = median(copies);
    let full_tick = median(ticks[0].clone());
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
        let tick = median(ticks[k].clone());
        let res = median(resolves[k].clone());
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
    println!("copying the whole display once: {copy:.3} ms");
    println!(
        "tick = clear + paint + resolve; PSNR: a still frame after n^2 ticks against full redraw"
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
