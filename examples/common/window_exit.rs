//! What the window examples share (`#[path]`-included): the `--tick-rate` and `--parallel` flags, and how a
//! run ends: print what it did, save the last display if asked, or say in one line why the
//! window could not run.

use std::process::ExitCode;

use frameless::window::{RunReport, TickRate};

/// Parses `--tick-rate`: `display` (the monitor's refresh rate), `unlimited`, or a rate in
/// hertz.
pub fn parse_tick_rate(s: &str) -> Result<TickRate, String> {
    match s {
        "display" => Ok(TickRate::Display),
        "unlimited" => Ok(TickRate::Unlimited),
        hz => hz
            .parse::<f32>()
            .ok()
            .map(TickRate::Hz)
            .ok_or_else(|| format!("'{hz}' is not 'display', 'unlimited' or a rate in Hz"))
            .and_then(|rate| rate.validate().map_err(|e| e.to_string())),
    }
}

/// Parses `--parallel`: `when-long` (the default), `always` or `never`.
pub fn parse_parallel(s: &str) -> Result<frameless::window::Parallel, String> {
    use frameless::window::Parallel;
    match s {
        "when-long" => Ok(Parallel::WhenLong),
        "always" => Ok(Parallel::Always),
        "never" => Ok(Parallel::Never),
        other => Err(format!("'{other}' is not 'when-long', 'always' or 'never'")),
    }
}

/// `--seconds`: a finite, positive number of seconds, at most a day.
pub fn parse_seconds(s: &str) -> Result<std::time::Duration, String> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite() && *v > 0.0 && *v <= 86_400.0)
        .map(std::time::Duration::from_secs_f64)
        .ok_or_else(|| format!("'{s}' is not a number of seconds from 0 to 86400"))
}

/// The report's rates and input latency in one line.
fn rates(report: &RunReport) -> String {
    let ms = |d: Option<std::time::Duration>| {
        d.map_or("-".to_string(), |d| format!("{:.1}", d.as_secs_f64() * 1e3))
    };
    let secs = |d: Option<std::time::Duration>| {
        d.map_or("-".to_string(), |d| format!("{:.3}", d.as_secs_f64()))
    };
    format!(
        "{:.1} s: {:.1} ticks/s, {:.1} egui frames/s; tick interval {} ms; last tick at {} s; \
         input latency over {} events: p50 {} ms, p99 {} ms, max {} ms",
        report.elapsed.as_secs_f64(),
        report.tick_rate(),
        report.egui_frame_rate(),
        ms(report.tick_interval),
        secs(report.last_tick),
        report.latency.count(),
        ms(report.latency.p50()),
        ms(report.latency.p99()),
        ms(report.latency.max()),
    )
}

/// The report's time per tick in each stage in one line.
fn spent(report: &RunReport) -> String {
    let per_tick = |d: std::time::Duration| d.as_secs_f64() * 1e3 / report.ticks.max(1) as f64;
    let s = &report.spent;
    format!(
        "spent per tick, ms: egui {:.3}, prepare {:.3}, record {:.3}, paint {:.3}, resolve {:.3}, \
         present {:.3}, total {:.3}",
        per_tick(s.egui),
        per_tick(s.prepare),
        per_tick(s.record),
        per_tick(s.paint),
        per_tick(s.resolve),
        per_tick(s.present),
        per_tick(s.total()),
    )
}

/// The exit status of a window run: its report printed and, with `screenshot`, the last
/// display saved as PNG; with no display, the headless command to run instead.
pub fn finish(
    result: Result<RunReport, frameless::Error>,
    screenshot: Option<&std::path::Path>,
) -> ExitCode {
    match result {
        Ok(report) => {
            println!(
                "{} ticks, {} egui frames, {} pixels presented",
                report.ticks, report.egui_frames, report.pixels_presented
            );
            println!("{}", rates(&report));
            println!("{}", spent(&report));
            let per_tick = |pixels: u64| pixels as f64 / report.ticks.max(1) as f64;
            println!(
                "painted per tick: {:.0} pixels (phase pixels in phases, display pixels at full \
                 resolution), {:.0} of them at full resolution",
                per_tick(report.pixels_painted),
                per_tick(report.pixels_painted_full)
            );
            if let (Some(path), Some(display)) = (screenshot, &report.display)
                && let Err(e) = frameless::testing::RgbaImage::from_display(display).save_png(path)
            {
                eprintln!("error: cannot write {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(frameless::Error::NoDisplay(_)) => {
            eprintln!(
                "error: no display to open a window on; run under `xvfb-run -a`, or render \
                 headless: cargo run --release --all-features --example render -- --scene drag"
            );
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
