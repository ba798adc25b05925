//! Image diff for screenshot tests: compares two PNGs, prints PSNR, maximum channel difference
//! and the differing-pixel count, and can write an expected | diff | actual strip.
//!
//! cargo run --release --all-features --example diff -- expected.png actual.png --strip diff.png

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use frameless::testing::{RgbaImage, diff};

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

/// Compare two PNG images.
#[derive(Parser, Debug)]
#[command(
    long_about = None,
    after_help = "Exit status: 0 when the images match within --max-differing (or it is not \
                  given), 1 when more pixels differ, 2 for a usage error or an unreadable image."
)]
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
    match cli.max_differing {
        Some(limit) if comparison.differing_pixels > limit => {
            eprintln!(
                "failed: {} pixels differ, more than --max-differing {limit}",
                comparison.differing_pixels
            );
            Ok(false)
        }
        _ => Ok(true),
    }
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
