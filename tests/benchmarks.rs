//! The benchmarks run and show what they promise: the accuracy/cost benchmark's `--quick` run
//! (its table's structure and the invariants every method must show: full redraw has no error;
//! refinement is exact; ratios are positive and finite; frameless is closer to the motion blur
//! B(t) than full redraw is), and the peer benchmark against egui_software_backend.
#![cfg(all(feature = "scenes", feature = "egui", feature = "png"))]

use std::collections::HashMap;
use std::process::Command;

#[path = "common/support.rs"]
#[allow(dead_code, reason = "shared by the tests, each uses a part")]
mod support;

struct Row {
    ms: f64,
    psnr_r: f64,
    max_r: u32,
    flip_r: f64,
    flip_b: f64,
}

#[test]
fn the_quick_run_shows_what_the_methods_promise() {
    let out = std::env::temp_dir().join(format!("frameless-accuracy-{}", std::process::id()));
    let run = Command::new(support::example("accuracy_cost"))
        .args(["--quick", "--out", out.to_str().unwrap()])
        .output()
        .expect("run the accuracy_cost example (built by cargo test)");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}\n{}",
        stdout,
        String::from_utf8_lossy(&run.stderr)
    );

    // The table: one section per scene, a header and a row per method.
    for scene in ["desktop", "small-shapes", "egui-drag", "svg", "drag-stops"] {
        assert!(
            stdout.contains(&format!("### {scene} (160x90, 16 ticks)")),
            "{scene}"
        );
    }
    assert_eq!(
        stdout
            .matches("| method | tick ms | / full redraw |")
            .count(),
        5
    );
    for file in [
        "accuracy_cost.csv",
        "accuracy_cost.md",
        "pareto-svg.png",
        "pareto-desktop.svg",
        "drag-stops-over-time.png",
    ] {
        assert!(out.join(file).exists(), "{file} was not written");
    }

    // The CSV: per scene, method and tick.
    let csv = std::fs::read_to_string(out.join("accuracy_cost.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("scene,method,tick,ms,psnr_r,max_diff_r,flip_r,psnr_b,flip_b")
    );
    let mut rows: HashMap<(String, String), Vec<Row>> = HashMap::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 9, "{line}");
        let num = |i: usize| f[i].parse::<f64>().unwrap_or_else(|_| panic!("{line}"));
        rows.entry((f[0].to_string(), f[1].to_string()))
            .or_default()
            .push(Row {
                ms: num(3),
                psnr_r: num(4),
                max_r: num(5) as u32,
                flip_r: num(6),
                flip_b: num(8),
            });
    }
    let get = |scene: &str, method: &str| &rows[&(scene.to_string(), method.to_string())];
    let mean = |v: &[Row], f: fn(&Row) -> f64| v.iter().map(f).sum::<f64>() / v.len() as f64;

    for ((scene, method), ticks) in &rows {
        assert_eq!(ticks.len(), 16, "{scene} {method}");
        for r in ticks {
            assert!(
                r.ms.is_finite() && r.ms >= 0.0,
                "{scene} {method}: {} ms",
                r.ms
            );
        }
        let full = mean(get(scene, "full redraw"), |r| r.ms);
        let ratio = mean(ticks, |r| r.ms) / full;
        assert!(
            ratio.is_finite() && ratio > 0.0,
            "{scene} {method}: ratio {ratio}"
        );
    }
    for scene in ["desktop", "small-shapes", "egui-drag", "svg", "drag-stops"] {
        // Full redraw is R(t): no error at any tick.
        for r in get(scene, "full redraw") {
            assert_eq!((r.max_r, r.flip_r), (0, 0.0), "{scene}");
        }
    }
    // Refinement is exact once still; without it the anti-aliased converged image is soft.
    for scene in ["small-shapes", "drag-stops"] {
        let last = get(scene, "n=2 damage+refine").last().unwrap();
        assert_eq!(last.max_r, 0, "{scene}: refined, yet not exact");
        let plain = get(scene, "n=2 damage no refine").last().unwrap();
        assert!(
            plain.max_r > 0 && plain.psnr_r < 40.0,
            "{scene}: the plain method converged exactly?"
        );
    }
    // While things move (from tick 4, past the first fill), frameless is nearer the motion
    // blur B(t) than full redraw is. (At 160x90 egui lays its demo out as on a phone and the
    // scripted drag moves nothing; its full-size numbers are in the README.)
    for (scene, moving) in [("svg", 4..16), ("drag-stops", 4..8)] {
        let part = |v: &[Row]| v[moving.clone()].iter().map(|r| r.flip_b).sum::<f64>();
        let (f, r) = (part(get(scene, "n=2")), part(get(scene, "full redraw")));
        assert!(f < r, "{scene}: n=2 is {f} from B(t), full redraw {r}");
    }
}

/// The benchmark against egui_software_backend (the `peer` example) runs, every order gives
/// frameless the same image, and the two renderers agree within 8 levels almost everywhere.
#[test]
fn the_peer_benchmark_runs_and_every_order_draws_the_same_image() {
    let run = std::process::Command::new(support::example("peer"))
        .args(["--size", "480x300", "--rounds", "1", "--frames", "20"])
        .output()
        .expect("run the peer example (built by cargo test)");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains("frameless's images identical in every order: true"),
        "{stdout}"
    );
    for row in [
        "| natural (epaint 0.34) |",
        "| epaint 0.37's fan order |",
        "| frameless n = 4 + damage |",
    ] {
        assert!(stdout.contains(row), "{row} missing:\n{stdout}");
    }
    let far: usize = stdout
        .split("more than 8 levels: ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("the count of pixels that differ");
    assert!(
        far < 480 * 300 / 100,
        "{far} pixels differ by more than 8 levels"
    );
}
