//! What frameless costs in a real window, as a person meets it: process CPU time per second
//! (the app's and the X server's), ticks and egui frames per second, and input latency, for
//! a scripted drag in egui's demo (frameless at n = 1, 2, 4 and the automatic grid, against
//! egui_software_backend's own runner and eframe with glow on Mesa's llvmpipe) and for the
//! shell's animations (n = 1, 2, 4, auto); and n = 1 and 2 with every redraw on rayon's pool
//! (`--parallel=always`) against the default that keeps short redraws on the window's
//! thread. One run per row, all in one sitting; `--rounds N` runs every row N times, a round
//! of all rows after another, and gives each ratio round by round with its median (the
//! upper one of an even count, as the benchmarks take it). Two rows run n = 1 and 2, then 2
//! and 4, in one window taking turns a second at a time over a drag twice as long
//! (`egui_demo --alternate-with`), and one the shell's n = 1 and 2 in turns of two seconds
//! for four times as long (`shell --alternate-with`): each turn of one grid is measured
//! beside the other's, so the ratio does not move with what the machine does over a
//! minute; it is given over all turns and as the median over the second grid's turns, each
//! against the first grid's nearest turns before and after it. "ticks settled" is the share of
//! the drag's ticks after which the window showed exactly what full redraw shows. A second
//! table gives
//! each frameless row's time per tick by stage, as the app's `RunReport::spent` counts it,
//! and from it the ceiling of what n = 2 can save against n = 1: its ratio if its paint,
//! resolve and present were exactly a quarter of n = 1's, with the rest as measured, and
//! the floor below which no painter can take it: its ratio if they took no time at all; and
//! each row's pixels painted a tick (`RunReport::pixels_painted`), with the ceiling they set:
//! n = 2's ratio if each of its pixels cost what one of n = 1's does.
//!
//! cargo build --release --all-features --examples
//! env -u WAYLAND_DISPLAY xvfb-run -a -s "-screen 0 1280x1024x24" cargo run --release --all-features --example window_cost
//!
//! The drag: the Widget Gallery's title bar pressed and moved round a circle (one turn every
//! two seconds) by XTEST pointer events at `--rate` a second for `--seconds`. CPU is measured
//! from the press to the release; rates from the press to the close; latency is what the
//! frameless runner reports (the peers do not measure it). Latency from outside is measured
//! the same way for every app, in a start of its own: 20 moves of the window by 12 pixels,
//! 300 ms apart, each timed from sending it to the X server's first report (DAMAGE) that the
//! window's pixels changed.

use std::process::{Child, ExitCode};
use std::time::{Duration, Instant};

use clap::Parser;

#[path = "../common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

mod software_backend;

#[path = "../common/x11_drive.rs"]
mod x11_drive;

use x11_drive::X11;

/// Measure CPU and latency of frameless in a real window against full redraw and the peer.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// How long each drag and each animation is measured, in seconds.
    #[arg(long, default_value_t = 8.0, value_parser = seconds)]
    seconds: f64,
    /// Pointer events a second during the drag.
    #[arg(long, default_value_t = 60.0, value_parser = rate)]
    rate: f64,
    /// Which runs: `all`, `drag` (egui's demo and the peer) or `shell`.
    #[arg(long, default_value = "all", value_parser = ["all", "drag", "shell"])]
    only: String,
    /// How many times to run every row, one round of all rows after the other (so the
    /// methods alternate); with more than one, each ratio is printed for every round with
    /// its median (the upper one of an even count).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=20))]
    rounds: u32,
    /// Arguments passed on to every frameless app (for example `--tick-rate=unlimited`).
    #[arg(long, allow_hyphen_values = true)]
    app_args: Vec<String>,
    /// Be the subject of a row instead of measuring: `software-backend` runs egui 0.34's demo
    /// in egui_software_backend's own runner (window_cost starts itself so for the peer's
    /// row).
    #[arg(long, value_parser = ["software-backend"])]
    subject: Option<String>,
}

/// Where the drag presses: on the Widget Gallery's title bar, in window coordinates, at the
/// default 1280x800 size (the same place in egui 0.34's and 0.37's demos).
const PRESS: (i16, i16) = (880, 57);
/// The circle's radius in pixels.
const RADIUS: f32 = 130.0;
/// Time for a new window to lay out and fade in before measuring.
const SETTLE: Duration = Duration::from_millis(1500);
/// Latency from outside: this many single moves of the dragged window, ...
const MOVES: usize = 20;
/// ... this far apart (an n = 4 display settles within 16 ticks, 267 ms at 60 Hz) ...
const MOVE_GAP: Duration = Duration::from_millis(300);
/// ... each this many pixels.
const MOVE_STEP: i16 = 12;

/// One measured run.
struct Row {
    run: String,
    app_cpu: f64,
    x_cpu: Option<f64>,
    ticks: Option<f64>,
    /// The share of ticks after which the screen showed full redraw's pixels (nothing owed).
    settled: Option<f64>,
    frames: Option<f64>,
    latency: Option<String>,
    /// Latency seen from outside, the same for every app: "p50 / p99" in ms, or why not.
    outside: Option<String>,
    /// The app's own account of a tick's wall time by stage, ms: egui, prepare, record,
    /// paint, resolve, present (frameless apps only; over the whole run, start-up included).
    spent: Option<[f64; 6]>,
    /// Pixels the app painted a tick (phase pixels in phases, display pixels at full
    /// resolution; frameless apps only, over the whole run).
    pixels: Option<f64>,
    /// Two grids in turns (`--alternate-with`): the second's CPU over the first's, over all
    /// their turns, and the median over the second's turns, each against the first's nearest
    /// turns before and after it.
    turns: Option<(f64, f64)>,
}

fn main() -> ExitCode {
    cli::main::<Cli>(|cli| {
        if cli.subject.is_some() {
            // The peer's row: this program, started by itself, runs the peer's window.
            return software_backend::run(egui034::vec2(1280.0, 800.0));
        }
        let x11 = X11::connect()?;
        let x_pid = x11_drive::x_server_pid();
        if x_pid.is_none() {
            eprintln!("note: the X server's process was not found; its CPU is not measured");
        }
        if cli.only != "shell" && program(EFRAME).is_err() {
            eprintln!(
                "note: {EFRAME} is not built, so eframe's row is left out; build it with \
                 `cargo build --release --manifest-path peers/eframe_glow/Cargo.toml \
                 --target-dir target`"
            );
        }
        let length = Duration::from_secs_f64(cli.seconds);
        let mut rounds = Vec::new();
        for round in 1..=cli.rounds {
            if cli.rounds > 1 {
                eprintln!("round {round} of {}", cli.rounds);
            }
            rounds.push(one_round(cli, &x11, x_pid, length)?);
        }
        print_tables(&rounds);
        Ok(())
    })
}

/// `--seconds`: more than 0, at most 600.
fn seconds(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    (v > 0.0 && v <= 600.0)
        .then_some(v)
        .ok_or_else(|| format!("{s} is not more than 0 and at most 600"))
}

/// `--rate`: from 1 to 1000 events a second.
fn rate(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    (1.0..=1000.0)
        .contains(&v)
        .then_some(v)
        .ok_or_else(|| format!("{s} is not from 1 to 1000"))
}

/// A flag's value as a number.
fn number(s: &str) -> Result<f64, String> {
    s.parse().map_err(|_| format!("'{s}' is not a number"))
}

/// Every row once, in order.
fn one_round(
    cli: &Cli,
    x11: &X11,
    x_pid: Option<u32>,
    length: Duration,
) -> Result<Vec<Row>, String> {
    let mut rows = Vec::new();
    if cli.only != "shell" {
        // The fixed grids, then the automatic grid with half the tick interval, then
        // with a budget below what full redraw takes here; then n = 1 and 2 with every
        // redraw on rayon's pool, against the default that keeps short ones on the
        // window's thread; then two grids in one window, taking turns a second at a time
        // over a drag twice as long: each second of one beside a second of the other.
        let single = [
            "1",
            "2",
            "4",
            "auto",
            "auto --budget-ms=1",
            "1 --parallel=always",
            "2 --parallel=always",
        ]
        .map(|grid| (grid.to_string(), format!("--grid {grid}"), length));
        let turns = [("1", "2"), ("2", "4")].map(|(grid, other)| {
            (
                format!("{grid} --alternate-with={other}"),
                format!("--grid {grid} and {other} in turns"),
                length * 2,
            )
        });
        for (grid, name, length) in single.into_iter().chain(turns) {
            let args = app_args(&grid, &cli.app_args);
            let run = format!("egui demo, drag, frameless {name}");
            rows.push(drag(
                x11,
                x_pid,
                &run,
                "egui_demo",
                &args,
                length,
                cli.rate,
            )?);
        }
        let run = "egui 0.34 demo, drag, egui_software_backend's runner".to_string();
        rows.push(drag(
            x11,
            x_pid,
            &run,
            "window_cost",
            &[SUBJECT.to_string()],
            length,
            cli.rate,
        )?);
        // What an egui user without a GPU runs: eframe with glow on Mesa's llvmpipe, a
        // crate of its own (peers/eframe_glow), built beside the examples' directory.
        if program(EFRAME).is_ok() {
            rows.push(drag(x11, x_pid, EFRAME_RUN, EFRAME, &[], length, cli.rate)?);
        }
    }
    if cli.only != "drag" {
        let single = [
            "1",
            "2",
            "4",
            "auto",
            "1 --parallel=always",
            "2 --parallel=always",
        ]
        .map(|grid| (grid.to_string(), format!("--grid {grid}"), length));
        // n = 1 and 2 in turns of 2 s in one window, for four times as long.
        let turns = (
            "1 --alternate-with=2".to_string(),
            "--grid 1 and 2 in turns".to_string(),
            length * 4,
        );
        for (grid, name, length) in single.into_iter().chain([turns]) {
            let args = app_args(&grid, &cli.app_args);
            let run = format!("shell, animating, frameless {name}");
            rows.push(animate(x11, x_pid, &run, &args, length)?);
        }
    }
    Ok(rows)
}

/// A frameless app's arguments for a row: `--grid=` and the rest of `row` ("2
/// --parallel=always"), then what `--app-args` adds to every app.
fn app_args(row: &str, every_app: &[String]) -> Vec<String> {
    let mut args: Vec<String> = format!("--grid={row}")
        .split(' ')
        .map(str::to_string)
        .collect();
    args.extend(every_app.iter().cloned());
    args
}

/// The eframe peer's program, and its row's name.
const EFRAME: &str = "eframe_glow_peer";
/// The flag that makes this program the peer's runner (`--subject`).
const SUBJECT: &str = "--subject=software-backend";
const EFRAME_RUN: &str = "egui demo, drag, eframe 0.37 (glow on llvmpipe)";

/// The program `name`: an example built beside this one, or a binary in the directory above
/// (the peers' crates, built with `--target-dir target`).
fn program(name: &str) -> Result<std::path::PathBuf, String> {
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let file = format!("{name}{}", std::env::consts::EXE_SUFFIX);
    let beside = exe.with_file_name(&file);
    let above = exe.parent().and_then(|d| d.parent()).map(|d| d.join(&file));
    [Some(beside.clone()), above]
        .into_iter()
        .flatten()
        .find(|p| p.exists())
        .ok_or_else(|| {
            format!(
                "{} is not built; run `cargo build --release --all-features --examples` first",
                beside.display()
            )
        })
}

/// Starts example `name` and waits for its window.
fn open(x11: &X11, name: &str, args: &[String]) -> Result<(Child, u32), String> {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    x11.start(&program(name)?, &args, &[])
}

/// Closes the window and returns what the app printed.
fn close(x11: &X11, mut child: Child, window: u32, name: &str) -> Result<String, String> {
    x11.close(window)?;
    let deadline = Instant::now() + Duration::from_secs(15);
    while child.try_wait().map_err(|e| e.to_string())?.is_none() {
        if Instant::now() > deadline {
            child.kill().ok();
            return Err(format!(
                "{name} did not close within 15 s of WM_DELETE_WINDOW"
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!(
            "{name} exited with {}: {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// CPU seconds of the app and the X server so far.
fn cpu(app: u32, x: Option<u32>) -> Result<(Duration, Option<Duration>), String> {
    let app = x11_drive::cpu_time(app).ok_or("cannot read the app's CPU time")?;
    Ok((app, x.and_then(x11_drive::cpu_time)))
}

fn drag(
    x11: &X11,
    x_pid: Option<u32>,
    run: &str,
    name: &str,
    args: &[String],
    length: Duration,
    rate: f64,
) -> Result<Row, String> {
    eprintln!("{run} ...");
    let (child, window) = open(x11, name, args)?;
    std::thread::sleep(SETTLE);
    let (ox, oy) = x11.origin(window)?;
    let (app0, x0) = cpu(child.id(), x_pid)?;
    let began = Instant::now();
    x11.drag_circle((ox + PRESS.0, oy + PRESS.1), RADIUS, length, rate)?;
    let wall = began.elapsed().as_secs_f64();
    let (app1, x1) = cpu(child.id(), x_pid)?;
    let out = close(x11, child, window, name)?;
    // "since the first press: T ticks, E settled, F egui frames in S s" (the peers: "F egui
    // frames in S s").
    let since = out
        .lines()
        .find_map(|l| l.strip_prefix("since the first press: "))
        .ok_or_else(|| format!("{name} printed no count since the press: {out}"))?;
    let words: Vec<&str> = since.split_whitespace().collect();
    let number = |before: &str| -> Option<f64> {
        let k = words
            .iter()
            .position(|w| w.trim_end_matches(',') == before)?;
        words.get(k.checked_sub(1)?)?.parse().ok()
    };
    let seconds = words
        .iter()
        .rev()
        .nth(1)
        .and_then(|w| w.parse::<f64>().ok())
        .filter(|&s| s > 0.0)
        .ok_or_else(|| format!("{name}: no duration in '{since}'"))?;
    Ok(Row {
        run: run.to_string(),
        app_cpu: (app1 - app0).as_secs_f64() / wall,
        x_cpu: x0.zip(x1).map(|(a, b)| (b - a).as_secs_f64() / wall),
        ticks: number("ticks").map(|t| t / seconds),
        settled: number("ticks")
            .zip(number("settled"))
            .map(|(t, e)| e / t.max(1.0)),
        frames: number("egui").map(|f| f / seconds),
        latency: latency(&out),
        // (Not for grids in turns: which grid a move meets depends on the second it falls in.)
        outside: (!args.iter().any(|a| a.starts_with("--alternate-with")))
            .then(|| outside_latency(x11, name, args)),
        spent: spent(&out),
        pixels: pixels(&out),
        turns: turns(&out),
    })
}

/// From an app that ran two grids in turns, "... n = B / n = A r, by turns ... (median m)":
/// `(r, m)`.
fn turns(out: &str) -> Option<(f64, f64)> {
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix("grids in turns of ")?.split_once(": "))?
        .1;
    let (_, ratio) = line.split_once("; ")?;
    let overall = ratio
        .split_once(", by turns")?
        .0
        .rsplit(' ')
        .next()?
        .parse()
        .ok()?;
    let median = line.rsplit_once("(median ")?.1.trim_end_matches(')');
    Some((overall, median.parse().ok()?))
}

/// Input latency seen from outside ([`X11::move_latency`]), in a start of the app of its own
/// so that the drag's counts are left as they were: "p50 / p99" in ms, or why it could not
/// be told.
fn outside_latency(x11: &X11, name: &str, args: &[String]) -> String {
    let measure = || -> Result<Vec<Duration>, String> {
        let (child, window) = open(x11, name, args)?;
        std::thread::sleep(SETTLE);
        let (ox, oy) = x11.origin(window)?;
        let start = (ox + PRESS.0, oy + PRESS.1);
        let samples = x11.move_latency(window, start, MOVE_STEP, MOVES, MOVE_GAP);
        close(x11, child, window, name)?;
        samples
    };
    match measure().map(frameless::window::Latency::from_samples) {
        Ok(latency) => {
            let ms = |d: Option<Duration>| d.map_or(f64::NAN, |d| d.as_secs_f64() * 1e3);
            format!("{:.1} / {:.1}", ms(latency.p50()), ms(latency.p99()))
        }
        Err(why) => {
            eprintln!("note: {name}: no latency from outside: {why}");
            "-".to_string()
        }
    }
}

fn animate(
    x11: &X11,
    x_pid: Option<u32>,
    run: &str,
    args: &[String],
    length: Duration,
) -> Result<Row, String> {
    eprintln!("{run} ...");
    let (child, window) = open(x11, "shell", args)?;
    // Park the pointer outside the window, so that only the animations run.
    x11.move_to(1279, 1023)?;
    std::thread::sleep(SETTLE);
    let (app0, x0) = cpu(child.id(), x_pid)?;
    let began = Instant::now();
    std::thread::sleep(length);
    let wall = began.elapsed().as_secs_f64();
    let (app1, x1) = cpu(child.id(), x_pid)?;
    let out = close(x11, child, window, "shell")?;
    // "N ticks, M egui frames, P pixels presented", then "S s: R ticks/s, F egui frames/s; ..."
    let rates = out
        .lines()
        .find(|l| l.contains(" ticks/s, "))
        .ok_or_else(|| format!("the shell printed no rates: {out}"))?;
    let rate_of = |unit: &str| -> Option<f64> {
        let words: Vec<&str> = rates.split_whitespace().collect();
        let k = words
            .iter()
            .position(|w| w.trim_end_matches([',', ';']) == unit)?;
        words.get(k.checked_sub(1)?)?.parse().ok()
    };
    Ok(Row {
        run: run.to_string(),
        app_cpu: (app1 - app0).as_secs_f64() / wall,
        x_cpu: x0.zip(x1).map(|(a, b)| (b - a).as_secs_f64() / wall),
        ticks: rate_of("ticks/s"),
        settled: None,
        frames: rate_of("frames/s"),
        latency: None,
        outside: None,
        spent: spent(&out),
        pixels: pixels(&out),
        turns: turns(&out),
    })
}

/// "p50 / p99 / max" from a frameless app's printed latency line.
fn latency(out: &str) -> Option<String> {
    let line = out.lines().find(|l| l.contains("input latency over"))?;
    let value = |key: &str| -> Option<String> {
        let rest = line.split(key).nth(1)?;
        Some(rest.split_whitespace().next()?.to_string())
    };
    Some(format!(
        "{} / {} / {}",
        value("p50 ")?,
        value("p99 ")?,
        value("max ")?
    ))
}

/// What `coarse`'s app CPU over `full`'s would be if `coarse` spent exactly `share` of
/// `full`'s paint, resolve and present per tick, with the rest of its CPU per tick and its
/// ticks a second as measured. With `1 / n^2` for a run at grid `n`: the most the grid's
/// sampling could save with everything else as it is; with its share of `full`'s pixels
/// painted: what it would cost if each of its pixels cost what one of `full`'s does.
/// None where that comes out below zero: the stage times are over the whole run, start-up
/// included, and in a short run start-up can outweigh the CPU measured.
fn ideal_ratio(coarse: &Row, full: &Row, share: f64) -> Option<f64> {
    let divided = |r: &Row| r.spent.map(|s| s[3] + s[4] + s[5]);
    let ticks = coarse.ticks.filter(|&t| t > 0.0)?;
    let per_tick = coarse.app_cpu * 1e3 / ticks;
    let ideal = per_tick - divided(coarse)? + divided(full)? * share;
    (full.app_cpu > 0.0 && ideal >= 0.0).then(|| ideal * ticks / 1e3 / full.app_cpu)
}

/// `coarse`'s pixels painted a tick over `full`'s.
fn pixel_share(coarse: &Row, full: &Row) -> Option<f64> {
    let (c, f) = (coarse.pixels?, full.pixels?);
    (f > 0.0).then(|| c / f)
}

/// The pixels a tick from a frameless app's "painted per tick" line.
fn pixels(out: &str) -> Option<f64> {
    out.lines()
        .find_map(|l| l.strip_prefix("painted per tick: "))?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// The stage times from a frameless app's "spent per tick" line.
fn spent(out: &str) -> Option<[f64; 6]> {
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix("spent per tick, ms: "))?;
    let mut values = line.split(", ").map(|part| {
        part.split_whitespace()
            .nth(1)
            .and_then(|v| v.parse::<f64>().ok())
    });
    let mut next = || values.next().flatten();
    Some([next()?, next()?, next()?, next()?, next()?, next()?])
}

/// Prints the rows of every round (each row's round after its name when there are several),
/// then the ratios: each one round by round, with the median of the rounds.
fn print_tables(rounds: &[Vec<Row>]) {
    let several = rounds.len() > 1;
    let label = |r: &Row, k: usize| match several {
        true => format!("{} (round {})", r.run, k + 1),
        false => r.run.clone(),
    };
    let pct = |v: f64| format!("{:.0}%", v * 100.0);
    let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("-".to_string(), f);
    println!(
        "| run | app CPU (of one core) | X server CPU | ticks/s | ticks settled | egui frames/s | input latency p50 / p99 / max, ms | latency from outside p50 / p99, ms |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (k, rows) in rounds.iter().enumerate() {
        for r in rows {
            println!(
                "| {} | {} | {} | {} | {} | {} | {} | {} |",
                label(r, k),
                pct(r.app_cpu),
                opt(r.x_cpu, &pct),
                opt(r.ticks, &|v| format!("{v:.0}")),
                opt(r.settled, &pct),
                opt(r.frames, &|v| format!("{v:.0}")),
                r.latency.as_deref().unwrap_or("-"),
                r.outside.as_deref().unwrap_or("-"),
            );
        }
    }
    println!();
    println!(
        "Where a frameless tick's time went (ms per tick, wall time on the runner's thread, \
         over the whole run; CPU per tick is the app's CPU over the drag divided by its ticks):"
    );
    println!();
    println!(
        "| run | egui frame | preparing it | recording | paint | resolve | present | together | app CPU per tick | pixels painted a tick |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (k, rows) in rounds.iter().enumerate() {
        for r in rows {
            if let Some(spent) = r.spent {
                let cpu = r.ticks.filter(|&t| t > 0.0).map(|t| r.app_cpu * 1e3 / t);
                println!(
                    "| {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {} |",
                    label(r, k),
                    spent[0],
                    spent[1],
                    spent[2],
                    spent[3],
                    spent[4],
                    spent[5],
                    spent.iter().sum::<f64>(),
                    opt(cpu, &|v| format!("{v:.2}")),
                    opt(r.pixels, &|v| format!("{v:.0}")),
                );
            }
        }
    }
    println!();
    println!("CPU ratios (the app's; against the peers, the app's and the X server's):");
    // One line: the value in each round that has it, and their median when there are several.
    // A round without it shows "-".
    let line = |label: &str, value: &dyn Fn(&[Row]) -> Option<f64>| {
        let each: Vec<Option<f64>> = rounds.iter().map(|rows| value(rows)).collect();
        let values: Vec<f64> = each.iter().flatten().copied().collect();
        if values.is_empty() {
            return;
        }
        let shown: Vec<String> = (each.iter())
            .map(|v| v.map_or("-".to_string(), |v| format!("{v:.2}")))
            .collect();
        if each.len() == 1 {
            println!("- {label}: {}", shown[0]);
        } else {
            println!(
                "- {label}: {} (median {:.2})",
                shown.join(", "),
                cli::median(&values)
            );
        }
    };
    let find = |rows: &[Row], run: &str| rows.iter().position(|r| r.run == run);
    let ratio = |a: String, b: String, label: &str, with_x: bool| {
        let cpu = |r: &Row| r.app_cpu + if with_x { r.x_cpu.unwrap_or(0.0) } else { 0.0 };
        line(label, &|rows: &[Row]| {
            let (a, b) = (&rows[find(rows, &a)?], &rows[find(rows, &b)?]);
            (cpu(b) > 0.0).then(|| cpu(a) / cpu(b))
        });
    };
    let drag = |grid: &str| format!("egui demo, drag, frameless --grid {grid}");
    let shell = |grid: &str| format!("shell, animating, frameless --grid {grid}");
    let peer = || "egui 0.34 demo, drag, egui_software_backend's runner".to_string();
    let eframe = || EFRAME_RUN.to_string();
    ratio(drag("2"), drag("1"), "drag, n = 2 / n = 1", false);
    ratio(
        drag("1"),
        drag("1 --parallel=always"),
        "drag, n = 1, short redraws on the window's thread / all on the pool",
        false,
    );
    ratio(
        drag("2"),
        drag("2 --parallel=always"),
        "drag, n = 2, short redraws on the window's thread / all on the pool",
        false,
    );
    ratio(drag("4"), drag("2"), "drag, n = 4 / n = 2", false);
    // A row of two grids in turns: the ratio over all turns and the median over turns.
    let in_turns = |run: String, what: &str| {
        let turns = |rows: &[Row]| rows[find(rows, &run)?].turns;
        line(
            &format!("{what}, in turns in one window, over all turns"),
            &|rows: &[Row]| turns(rows).map(|t| t.0),
        );
        line(
            &format!(
                "{what}, in turns in one window, median over turns (each against the turns \
                 either side)"
            ),
            &|rows: &[Row]| turns(rows).map(|t| t.1),
        );
    };
    for (grid, other) in [("1", "2"), ("2", "4")] {
        in_turns(
            drag(&format!("{grid} and {other} in turns")),
            &format!("drag, n = {other} / n = {grid}"),
        );
    }
    ratio(
        drag("2"),
        peer(),
        "drag, n = 2 / egui_software_backend (app + X)",
        true,
    );
    ratio(
        drag("2"),
        eframe(),
        "drag, n = 2 / eframe on llvmpipe (app + X)",
        true,
    );
    ratio(
        drag("1"),
        eframe(),
        "drag, n = 1 / eframe on llvmpipe (app + X)",
        true,
    );
    ratio(drag("auto"), drag("1"), "drag, auto / n = 1", false);
    ratio(
        drag("auto --budget-ms=1"),
        drag("2"),
        "drag, auto with 1 ms / n = 2",
        false,
    );
    ratio(shell("2"), shell("1"), "shell, n = 2 / n = 1", false);
    in_turns(shell("1 and 2 in turns"), "shell, n = 2 / n = 1");
    for (coarse, full, what) in [
        (drag("2"), drag("1"), "drag"),
        (shell("2"), shell("1"), "shell"),
    ] {
        let pair = |rows: &[Row]| Some((find(rows, &coarse)?, find(rows, &full)?));
        line(
            &format!(
                "{what}, n = 2 / n = 1 if n = 2's paint, resolve and present per tick were \
                 exactly a quarter of n = 1's (the rest of its CPU per tick and its ticks a \
                 second as measured)"
            ),
            &|rows: &[Row]| {
                let (c, f) = pair(rows)?;
                ideal_ratio(&rows[c], &rows[f], 0.25)
            },
        );
        line(
            &format!(
                "{what}, n = 2 / n = 1 if n = 2's paint, resolve and present took no time at \
                 all (the floor no faster painter goes below: the rest of its CPU per tick and \
                 its ticks a second as measured)"
            ),
            &|rows: &[Row]| {
                let (c, f) = pair(rows)?;
                ideal_ratio(&rows[c], &rows[f], 0.0)
            },
        );
        line(
            &format!("{what}, pixels painted a tick, n = 2 / n = 1"),
            &|rows: &[Row]| {
                let (c, f) = pair(rows)?;
                pixel_share(&rows[c], &rows[f])
            },
        );
        line(
            &format!(
                "{what}, n = 2 / n = 1 if each pixel n = 2 paints cost what one of n = 1's \
                 does (its paint, resolve and present n = 1's times that share, the rest as \
                 measured)"
            ),
            &|rows: &[Row]| {
                let (c, f) = pair(rows)?;
                let share = pixel_share(&rows[c], &rows[f])?;
                ideal_ratio(&rows[c], &rows[f], share)
            },
        );
    }
    ratio(shell("auto"), shell("1"), "shell, auto / n = 1", false);
    ratio(
        shell("2"),
        shell("2 --parallel=always"),
        "shell, n = 2, short redraws on the window's thread / all on the pool",
        false,
    );
}
