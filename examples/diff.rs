//! Image diff for screenshot tests: compares two PNGs, prints PSNR, maximum channel difference
//! and the differing-pixel count, and can write an expected | diff | actual strip.
//!
//! cargo run --release --all-features --example diff -- expected.png actual.png --strip diff.png

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use frameless::{RgbaImage, diff};

#[path = "common/cli.rs"]
mod cli;

/// Compare two PNG images.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// The expected image.
    expected: PathBuf,
    /// The actual image.
    actual: PathBuf,
    /// Write expected | diff | actual side by side to this PNG.
    #[arg(long)]
    strip: Option<PathBuf>,
    /// Exit with status 1 when more than this many pixels differ.
    #[arg(long)]
    max_differing: Option<usize>,
}

fn run(cli: &Cli) -> Result<bool, String> {
    let load = |p: &PathBuf| RgbaImage::load_png(p).map_err(|e| format!("{}: {e}", p.display()));
    let (expected, actual) = (load(&cli.expected)?, load(&cli.actual)?);
    let comparison = diff::compare(&expected, &actual).map_err(|e| e.to_string())?;
    println!("{comparison}");
    if let Some(path) = &cli.strip {
        let d = diff::diff_image(&expected, &actual).map_err(|e| e.to_string())?;
        RgbaImage::side_by_side(&[&expected, &d, &actual])
            .and_then(|s| s.save_png(path))
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(cli
        .max_differing
        .is_none_or(|m| comparison.differing_pixels <= m))
}

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    match run(&cli) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}
