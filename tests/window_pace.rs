//! Paced ticks in a real window (under Xvfb in CI): the runner ticks at most once per tick
//! interval while there is work, not at all while idle, and shows input within two intervals;
//! two grids in turns count each one's seconds of a drag, and of the shell animating.
//! Counted, not timed: each check has an upper or lower bound with room for a loaded machine.
#![cfg(all(feature = "window", feature = "tiny-skia"))]

use std::process::{Command, Output};
use std::sync::Mutex;
use std::time::Duration;

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

#[path = "../examples/common/x11_drive.rs"]
#[allow(dead_code, reason = "shared with window_cost, each uses a part")]
mod x11_drive;

/// One window at a time: two apps ticking at once would share the machine's two cores.
static ONE_WINDOW: Mutex<()> = Mutex::new(());

/// Runs example `name` with `args` to its end and checks that it exited cleanly.
fn run(name: &str, args: &[&str]) -> String {
    let out: Output = Command::new(support::example(name))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{name} {args:?}: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The number before `word` in the output, as the window examples print it ("180 ticks,",
/// "p99 17.2 ms", "last tick at 0.27 s").
fn number_before(out: &str, word: &str) -> f64 {
    let words: Vec<&str> = out.split_whitespace().collect();
    let k = words
        .iter()
        .position(|w| w.trim_end_matches([',', ';']) == word)
        .unwrap_or_else(|| panic!("no '{word}' in {out}"));
    words[k - 1].parse().unwrap()
}

/// The number after `word` ("p99 17.2").
fn number_after(out: &str, word: &str) -> f64 {
    let words: Vec<&str> = out.split_whitespace().collect();
    let k = words
        .iter()
        .position(|w| *w == word)
        .unwrap_or_else(|| panic!("no '{word}' in {out}"));
    words[k + 1].parse().unwrap()
}

#[test]
fn an_animating_shell_ticks_at_its_rate_not_faster() {
    if !support::has_display() {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let out = run(
        "shell",
        &["--grid", "2", "--tick-rate", "60", "--seconds", "3"],
    );
    let ticks = number_before(&out, "ticks");
    println!("paced at 60 Hz for 3 s: {ticks} ticks");
    // 3 s at 60 Hz is 180 ticks; 1.15 times that is the most a paced runner may run.
    assert!(ticks <= 207.0, "{ticks} ticks in 3 s at 60 Hz: {out}");
    // The animations need ticks: a runner that paced them away would show a still dock.
    assert!(
        ticks >= 90.0,
        "only {ticks} ticks in 3 s of animation: {out}"
    );
}

#[test]
fn unlimited_ticks_run_more() {
    if !support::has_display() {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let out = run(
        "shell",
        &["--grid", "2", "--tick-rate", "unlimited", "--seconds", "3"],
    );
    let ticks = number_before(&out, "ticks");
    println!("unlimited for 3 s: {ticks} ticks");
    assert!(ticks > 207.0, "unlimited ran only {ticks} ticks: {out}");
}

#[test]
fn a_paused_shell_stops_ticking() {
    if !support::has_display() {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let out = run("shell", &["--grid", "2", "--paused", "--seconds", "3"]);
    let last = number_after(&out, "at");
    let elapsed = number_before(&out, "s:");
    println!("paused: last tick at {last} s of {elapsed} s");
    // It lays out and converges (a few egui frames, n^2 ticks each), then nothing runs.
    assert!(elapsed >= 2.9, "{out}");
    assert!(last < 1.5, "a paused shell still ticked at {last} s: {out}");
}

#[test]
fn a_drag_is_shown_within_two_tick_intervals() {
    if !support::has_display() {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let x11 = x11_drive::X11::connect().unwrap();
    let (app, window) = x11
        .start(
            &support::example("egui_demo"),
            &["--app", "lone", "--grid", "2", "--seconds", "5"],
            &[],
        )
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    let (ox, oy) = x11.origin(window).unwrap();
    // The lone window's title bar, dragged round a circle at 60 pointer events a second.
    let sent = x11
        .drag_circle((ox + 150, oy + 57), 60.0, Duration::from_secs(2), 60.0)
        .unwrap();
    let out = app.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let events = number_after(&stdout, "over");
    let p99 = number_after(&stdout, "p99");
    let interval = number_after(&stdout, "interval");
    println!("{sent} pointer events sent; {stdout}");
    assert!(
        events >= sent as f64 * 0.9,
        "only {events} of {sent} events measured: {stdout}"
    );
    // An input waits at most one interval for its tick, then the tick's own work.
    assert!(
        p99 < 2.0 * interval,
        "latency p99 {p99} ms is not below two tick intervals ({interval} ms): {stdout}"
    );
}

#[test]
fn two_grids_in_turns_each_count_the_seconds_they_ran_of_a_drag() {
    if !support::has_display() {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let x11 = x11_drive::X11::connect().unwrap();
    let (app, window) = x11
        .start(
            &support::example("egui_demo"),
            &[
                "--app",
                "lone",
                "--grid",
                "1",
                "--alternate-with",
                "2",
                "--seconds",
                "10",
            ],
            &[],
        )
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    let (ox, oy) = x11.origin(window).unwrap();
    // 6.6 s of drag: the first pair of turns is not counted, then two pairs (one turn of
    // each grid) end before the release, and the seventh turn does not.
    x11.drag_circle((ox + 150, oy + 57), 60.0, Duration::from_millis(6600), 60.0)
        .unwrap();
    let out = app.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_two_turns_of_each_grid(&stdout, 1);
}

/// An app that ran grids 1 and 2 in turns of `turn` seconds printed two turns of each, 0.6 s
/// measured of each (a tick's lateness either side), with their CPU, and a ratio for each
/// turn of n = 2 with the median.
fn assert_two_turns_of_each_grid(out: &str, turn: u32) {
    let line = out
        .lines()
        .find_map(|l| l.strip_prefix(&format!("grids in turns of {turn} s: ")))
        .unwrap_or_else(|| panic!("no turns in {out}"));
    println!("{line}");
    let (first, second) = line.split_once(", n = 2 ").unwrap();
    for part in [first, second] {
        assert!(part.contains("in 2 turns"), "{line}");
        let wall = number_before(part, "s");
        assert!((1.0..=1.4).contains(&wall), "{wall} s measured: {line}");
        let cpu: f64 = part
            .split("CPU ")
            .nth(1)
            .and_then(|r| r.split('%').next()?.parse().ok())
            .unwrap_or_else(|| panic!("no CPU in {line}"));
        assert!(cpu > 0.0 && cpu < 200.0, "{line}");
    }
    let turns = line.split("by turns ").nth(1).unwrap();
    assert_eq!(turns.split_whitespace().count(), 4, "two turns: {line}");
}

#[test]
fn the_shell_in_turns_counts_the_seconds_each_grid_animated() {
    if !support::has_display() {
        return;
    }
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    // 12.5 s: the first pair of 2 s turns is not counted, then two pairs (one turn of each
    // grid) end before the window closes, and the seventh turn does not.
    let out = run(
        "shell",
        &["--grid", "1", "--alternate-with", "2", "--seconds", "12.5"],
    );
    assert_two_turns_of_each_grid(&out, 2);
}
