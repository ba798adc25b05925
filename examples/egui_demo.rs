//! egui_demo_lib's demo windows in a real window, rendered through frameless.
//!
//! cargo run --release --all-features --example egui_demo -- --grid 2
//! (without a display: xvfb-run -a cargo run --release --all-features --example egui_demo -- --exit-after-ticks 120,
//! or headless: cargo run --release --all-features --example render -- --scene egui-demo)

use std::process::ExitCode;

use clap::Parser;
use frameless::Grid;
use frameless::window::{WindowOptions, run_egui};

#[path = "common/window_exit.rs"]
mod window_exit;

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

/// Run egui's demo app through practically frameless rendering.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// Grid size n: each tick renders 1/n^2 of the pixels (1 = full redraw).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=4))]
    grid: u32,
    /// Close after this many ticks and print what was done (ticks continuously until then).
    #[arg(long)]
    exit_after_ticks: Option<u64>,
    /// Save the last displayed frame as PNG when the window closes.
    #[arg(long)]
    screenshot: Option<std::path::PathBuf>,
}

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let grid = Grid::new(cli.grid).expect("range checked by the parser");
    let options = WindowOptions {
        title: format!("frameless: egui demo, n = {}", grid.n()),
        grid,
        exit_after_ticks: cli.exit_after_ticks,
        ..WindowOptions::default()
    };
    let mut demo = egui_demo_lib::DemoWindows::default();
    window_exit::finish(
        run_egui(options, |ui| demo.ui(ui)),
        cli.screenshot.as_deref(),
    )
}
