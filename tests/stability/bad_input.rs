//! Bad input: clear errors from constructors and the renderer, skipped shapes while drawing,
//! never a panic, and the rest of the frame intact.
#![cfg(all(feature = "scenes", feature = "egui", feature = "png"))]

use std::process::Command;

use frameless::tiny_skia::{FillRule, Paint, Path, PathBuilder, Rect, Stroke, Transform};
use frameless::{Canvas, Compositor, Error, Grid, Settings, Size};

use crate::support;

fn paint(rgba: [u8; 4], anti_alias: bool) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
    p.anti_alias = anti_alias;
    p
}

fn rect(x: f32, y: f32, w: f32, h: f32) -> Path {
    PathBuilder::from_rect(Rect::from_xywh(x, y, w, h).unwrap())
}

/// Renders a converged frame of a small scene, with `extra` drawn between its two shapes.
fn converged(n: u32, anti_alias: bool, extra: &dyn Fn(&mut Canvas<'_>)) -> Vec<u32> {
    let mut c = Compositor::new(
        Size::new(61, 47).unwrap(),
        Settings::new(Grid::new(n).unwrap()),
    );
    for _ in 0..n * n {
        c.tick(|t| {
            let mut canvas = t.canvas();
            let id = Transform::identity();
            canvas.fill_path(
                &rect(5.0, 5.0, 30.0, 20.0),
                &paint([200, 30, 30, 255], anti_alias),
                FillRule::Winding,
                id,
            );
            extra(&mut canvas);
            canvas.fill_path(
                &rect(20.0, 15.0, 30.0, 25.0),
                &paint([30, 30, 200, 255], anti_alias),
                FillRule::Winding,
                id,
            );
        });
    }
    c.display().pixels().to_vec()
}

#[test]
fn zero_and_huge_sizes_and_bad_grids_are_clear_errors() {
    let e = Size::new(0, 10).unwrap_err();
    assert!(matches!(e, Error::ZeroSize { .. }));
    assert_eq!(
        e.to_string(),
        "size 0x10 has a zero side; both sides must be at least 1"
    );
    assert!(
        Size::new(100_000, 10)
            .unwrap_err()
            .to_string()
            .contains("at most 16384")
    );
    for n in [0, 5, 9] {
        assert_eq!(
            Grid::new(n).unwrap_err().to_string(),
            format!("grid size {n} is not supported; use 1, 2, 3 or 4")
        );
    }
}

#[test]
fn non_finite_transforms_and_widths_skip_the_shape_and_keep_the_rest() {
    for n in 1..=4 {
        for aa in [true, false] {
            let clean = converged(n, aa, &|_| {});
            let bad_transforms = [
                Transform::from_row(f32::NAN, 0.0, 0.0, 1.0, 0.0, 0.0),
                Transform::from_translate(f32::INFINITY, 0.0),
                Transform::from_scale(1.0, f32::NEG_INFINITY),
            ];
            let messy = converged(n, aa, &|canvas| {
                let shape = rect(10.0, 10.0, 20.0, 20.0);
                let green = paint([0, 255, 0, 255], aa);
                for ts in bad_transforms {
                    canvas.fill_path(&shape, &green, FillRule::Winding, ts);
                    canvas.fill_rect(Rect::from_xywh(0.0, 0.0, 9.0, 9.0).unwrap(), &green, ts);
                    canvas.stroke_path(&shape, &green, &Stroke::default(), ts);
                }
                for width in [f32::NAN, -1.0, f32::NEG_INFINITY] {
                    let stroke = Stroke {
                        width,
                        ..Stroke::default()
                    };
                    canvas.stroke_path(&shape, &green, &stroke, Transform::identity());
                }
                // A scale of 1e30 overflows f32 when applied to the coordinates.
                canvas.fill_path(
                    &shape,
                    &green,
                    FillRule::Winding,
                    Transform::from_scale(1e30, 1e30),
                );
            });
            assert_eq!(clean, messy, "n = {n}, aa = {aa}");
        }
    }
}

#[test]
fn nan_coordinates_cannot_even_form_a_path() {
    let mut pb = PathBuilder::new();
    pb.move_to(0.0, 0.0);
    pb.line_to(f32::NAN, 3.0);
    pb.line_to(4.0, 4.0);
    assert!(
        pb.finish().is_none(),
        "tiny-skia refuses non-finite paths at construction"
    );
}

fn huge_shapes(canvas: &mut Canvas<'_>, aa: bool) {
    let green = paint([0, 160, 0, 255], aa);
    // A triangle with corners 1e9 away that covers the whole display.
    let mut pb = PathBuilder::new();
    pb.move_to(-1e9, -1e9);
    pb.line_to(1e9, 20.0);
    pb.line_to(30.0, 1e9);
    pb.close();
    canvas.fill_path(
        &pb.finish().unwrap(),
        &green,
        FillRule::Winding,
        Transform::identity(),
    );
    // tiny-skia#167's own reproduction: a sliver reaching 1.6e8 above the display.
    let mut pb = PathBuilder::new();
    pb.move_to(3.0, 6.0);
    pb.line_to(11.0, 6.0);
    pb.line_to(11.0, -158_758_583.0);
    pb.close();
    canvas.fill_path(
        &pb.finish().unwrap(),
        &paint([255, 0, 0, 255], aa),
        FillRule::Winding,
        Transform::identity(),
    );
    // Curves, strokes and hairlines through 1e9.
    let mut pb = PathBuilder::new();
    pb.move_to(-1e9, 30.0);
    pb.cubic_to(-1e9, -1e9, 1e9, 1e9, 1e9, 30.0);
    let curve = pb.finish().unwrap();
    for width in [0.0, 0.5, 3.0] {
        let stroke = Stroke {
            width,
            ..Stroke::default()
        };
        canvas.stroke_path(
            &curve,
            &paint([250, 250, 0, 255], aa),
            &stroke,
            Transform::identity(),
        );
    }
    canvas.fill_path(
        &curve,
        &paint([0, 0, 0, 40], aa),
        FillRule::EvenOdd,
        Transform::identity(),
    );
    // Far away and scaled up: the same rectangle, 1e9 times larger.
    canvas.fill_rect(
        Rect::from_xywh(-1.0, -1.0, 2.0, 2.0).unwrap(),
        &green,
        Transform::from_scale(1e9, 1e9),
    );
}

#[test]
fn coordinates_of_1e9_neither_panic_nor_corrupt_the_frame() {
    for n in 1..=4 {
        for aa in [true, false] {
            let pixels = converged(n, aa, &|canvas| huge_shapes(canvas, aa));
            let w = 61;
            // The blue rectangle drawn after the huge shapes is intact.
            assert_eq!(pixels[30 * w + 40], 0x001e_1ec8, "n = {n}, aa = {aa}");
            // Away from the thin strokes, the triangle covers the background everywhere.
            assert_eq!(pixels[44 * w + 2], 0x0000_a000, "n = {n}, aa = {aa}");
        }
    }
}

fn run_render(args: &[&str]) -> (bool, String) {
    let (code, _, stderr) = run_example("render", args);
    (code == Some(0), stderr)
}

/// Runs example `name` and returns its exit code, standard output and standard error.
fn run_example(name: &str, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(support::example(name))
        .args(args)
        .output()
        .expect("run the example");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn renderer_refuses_bad_flags_and_files_in_one_line() {
    let dir = std::env::temp_dir().join(format!("frameless-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let broken = dir.join("broken.svg");
    std::fs::write(
        &broken,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"6",
    )
    .unwrap();
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--grid", "5"], "grid size 5 is not supported"),
        (vec!["--grid", "0"], "grid size 0 is not supported"),
        (vec!["--size", "0x10"], "has a zero side"),
        (vec!["--size", "99999x10"], "at most 16384"),
        (vec!["--size", "ten"], "is not WIDTHxHEIGHT"),
        (vec!["--velocity", "nan,1"], "not a finite number"),
        (vec!["--velocity", "1"], "is not DX,DY"),
        (vec!["--ticks", "0"], "--ticks"),
        (vec!["--scene", "nope"], "unknown scene 'nope'"),
        (vec!["--frobnicate"], "unexpected argument"),
        (vec!["--svg", "/nonexistent/file.svg"], "cannot read"),
        (
            vec!["--svg", broken.to_str().unwrap()],
            "is not a valid SVG",
        ),
        (
            vec!["--ticks", "100000", "--gif", "/tmp/never.gif"],
            "--gif would hold",
        ),
        // Flags that a scene would ignore are refused, not dropped.
        (
            vec!["--scene", "spin", "--velocity", "1,1"],
            "--velocity does not apply to scene 'spin'",
        ),
        (
            vec!["--scene", "still", "--velocity", "1,1"],
            "--velocity does not apply",
        ),
        (
            vec!["--scene", "egui-demo", "--no-aa"],
            "--no-aa does not apply to scene 'egui-demo'",
        ),
        (
            vec!["--scene", "drag", "--seed", "3"],
            "--seed does not apply to scene 'drag'",
        ),
        (
            vec!["--variant", "nope"],
            "[possible values: regular, random, semi, hole]",
        ),
        (
            vec!["--filter", "ramp"],
            "--filter applies to --variant semi only",
        ),
        (
            vec!["--variant", "semi", "--filter", "cubic"],
            "[possible values: box, ramp, gentle]",
        ),
        (vec!["--variant", "hole", "--hole", "1,2"], "is not X,Y,R"),
        (vec!["--variant", "hole", "--hole", "1,2,-3"], "is negative"),
        (
            vec!["--hole-mode", "crisp"],
            "applies to --variant hole only",
        ),
    ];
    for (args, message) in cases {
        let mut all = args.clone();
        all.extend(["--out", out]);
        let (code, _, stderr) = run_example("render", &all);
        // Every one of these is a usage error: one convention, exit status 2.
        assert_eq!(code, Some(2), "{args:?}: {stderr:?}");
        assert!(stderr.contains(message), "{args:?}: {stderr:?}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr:?}");
    }
    let (_, help, _) = run_example("render", &["--help"]);
    assert!(help.contains("Exit status: 0 on success, 2 for a usage error"));
}

#[test]
fn renderer_checks_its_outputs_before_rendering_and_clears_an_earlier_run() {
    let dir = std::env::temp_dir().join(format!("frameless-outputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.to_str().unwrap();
    // An earlier, longer run, and a file of the user's that must stay.
    let (ok, stderr) = run_render(&[
        "--scene", "fade", "--size", "32x24", "--ticks", "5", "--out", out,
    ]);
    assert!(ok, "{stderr}");
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let (code, stdout, stderr) = run_example(
        "render",
        &[
            "--scene", "fade", "--size", "32x24", "--ticks", "1", "--out", out,
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("wrote 1 tick of 32x24"), "{stdout}");
    assert!(
        stdout.contains("removed 5 PNGs of an earlier run"),
        "{stdout}"
    );
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["notes.txt", "tick-0000.png"]);
    // A GIF that cannot be written fails before any tick is rendered.
    let fresh = dir.join("fresh");
    let (code, _, stderr) = run_example(
        "render",
        &[
            "--scene",
            "fade",
            "--size",
            "32x24",
            "--ticks",
            "3",
            "--out",
            fresh.to_str().unwrap(),
            "--gif",
            "/nonexistent/folder/a.gif",
        ],
    );
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write /nonexistent/folder/a.gif"),
        "{stderr}"
    );
    assert!(
        !fresh.join("tick-0000.png").exists(),
        "a tick was rendered before the check"
    );
}

#[test]
fn diff_names_missing_arguments_and_an_exceeded_limit() {
    let (code, _, stderr) = run_example("diff", &["a.png"]);
    assert_eq!(code, Some(2));
    assert!(
        stderr.contains("the following required arguments were not provided: <ACTUAL>"),
        "{stderr}"
    );
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr:?}");
    let dir = std::env::temp_dir().join(format!("frameless-diff-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    let red = frameless::testing::RgbaImage::from_rgba8(2, 1, vec![255, 0, 0, 255, 255, 0, 0, 255])
        .unwrap();
    let mixed =
        frameless::testing::RgbaImage::from_rgba8(2, 1, vec![255, 0, 0, 255, 0, 0, 255, 255])
            .unwrap();
    red.save_png(&a).unwrap();
    mixed.save_png(&b).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let (code, _, stderr) = run_example("diff", &[a, b, "--max-differing", "0"]);
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("1 pixels differ, more than --max-differing 0"),
        "{stderr}"
    );
    let (code, _, _) = run_example("diff", &[a, b, "--max-differing", "1"]);
    assert_eq!(code, Some(0));
}

#[test]
fn renderer_writes_ticks_references_and_a_gif() {
    let dir = std::env::temp_dir().join(format!("frameless-render-{}", std::process::id()));
    let gif = dir.join("drag.gif");
    let (ok, stderr) = run_render(&[
        "--scene",
        "drag",
        "--size",
        "64x40",
        "--ticks",
        "3",
        "--reference",
        "--out",
        dir.to_str().unwrap(),
        "--gif",
        gif.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    for name in ["tick-0000.png", "tick-0002.png", "reference-0002.png"] {
        let img = frameless::testing::RgbaImage::load_png(dir.join(name)).unwrap();
        assert_eq!((img.size().width(), img.size().height()), (64, 40));
    }
    assert!(std::fs::read(&gif).unwrap().starts_with(b"GIF89a"));
}

/// A `stroke_path` call, on either a tiny-skia pixmap or a canvas.
type StrokeCall<'a> = dyn FnMut(&Path, &Paint, &Stroke, Transform) + 'a;

/// Draws with `draw` through frameless at n = 1 and through tiny-skia directly, and compares.
fn canvas_against_tiny_skia(
    draw: &dyn Fn(&mut StrokeCall<'_>),
) -> frameless::testing::diff::Comparison {
    use frameless::tiny_skia::Pixmap;
    let (w, h) = (80, 60);
    let mut direct = Pixmap::new(w, h).unwrap();
    direct.fill(frameless::tiny_skia::Color::BLACK);
    draw(&mut |path, paint, stroke, ts| direct.stroke_path(path, paint, stroke, ts, None));
    let mut c = Compositor::new(Size::new(w, h).unwrap(), Settings::new(Grid::FULL));
    c.tick(|t| {
        let mut canvas = t.canvas();
        draw(&mut |path, paint, stroke, ts| canvas.stroke_path(path, paint, stroke, ts));
    });
    let direct = frameless::testing::RgbaImage::from_rgba8(w, h, direct.data().to_vec()).unwrap();
    frameless::testing::diff::compare(
        &direct,
        &frameless::testing::RgbaImage::from_display(c.display()),
    )
    .unwrap()
}

/// Regression: strokes under a pure translation are stroked in display space; their gradient
/// must move with them.
#[test]
fn regression_translated_gradient_strokes_keep_their_gradient() {
    use frameless::tiny_skia::{Color, GradientStop, LinearGradient, Point, SpreadMode};
    let c = canvas_against_tiny_skia(&|stroke_path| {
        let shader = LinearGradient::new(
            Point::from_xy(0.0, 0.0),
            Point::from_xy(40.0, 0.0),
            vec![
                GradientStop::new(0.0, Color::from_rgba8(255, 0, 0, 255)),
                GradientStop::new(1.0, Color::from_rgba8(0, 0, 255, 255)),
            ],
            SpreadMode::Pad,
            Transform::identity(),
        )
        .unwrap();
        let paint = Paint {
            shader,
            ..Paint::default()
        };
        let stroke = Stroke {
            width: 9.0,
            ..Stroke::default()
        };
        let mut pb = PathBuilder::new();
        pb.move_to(0.0, 0.0);
        pb.line_to(40.0, 20.0);
        stroke_path(
            &pb.finish().unwrap(),
            &paint,
            &stroke,
            Transform::from_translate(30.0, 15.0),
        );
    });
    // Stroking in display space instead of path space rounds a few edge pixels differently.
    assert!(c.psnr > 40.0, "{c}");
}

/// Regression: a thick stroke of a line far off screen but close enough for its width to reach
/// the display must cover what tiny-skia covers (geometry was clamped before stroking).
#[test]
fn regression_thick_strokes_are_guarded_after_stroking() {
    let c = canvas_against_tiny_skia(&|stroke_path| {
        let paint = paint([255, 255, 255, 255], true);
        let stroke = Stroke {
            width: 400.0,
            ..Stroke::default()
        };
        let mut pb = PathBuilder::new();
        pb.move_to(-1e7, -170.0);
        pb.line_to(1e7, -170.0);
        stroke_path(
            &pb.finish().unwrap(),
            &paint,
            &stroke,
            Transform::identity(),
        );
    });
    // The stroke covers rows up to y = 30: about half the display is white.
    assert!(c.differing_pixels <= 80, "{c}");
}

#[test]
fn egui_scenes_default_to_a_desktop_size_where_windows_are_dragged() {
    let dir = std::env::temp_dir().join(format!("frameless-egui-drag-{}", std::process::id()));
    let (ok, stderr) = run_render(&[
        "--scene",
        "egui-drag",
        "--ticks",
        "24",
        "--grid",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let first = frameless::testing::RgbaImage::load_png(dir.join("tick-0000.png")).unwrap();
    let last = frameless::testing::RgbaImage::load_png(dir.join("tick-0023.png")).unwrap();
    assert_eq!((first.size().width(), first.size().height()), (1280, 720));
    // In egui's desktop layout the scripted drag moves a window: the frames differ.
    let c = frameless::testing::diff::compare(&first, &last).unwrap();
    assert!(c.differing_pixels > 1000, "nothing was dragged: {c}");
}

#[test]
fn renderer_damage_stats_show_a_still_scene_settling_to_no_work() {
    let dir = std::env::temp_dir().join(format!("frameless-stats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("stats.csv");
    let (ok, stderr) = run_render(&[
        "--scene",
        "still",
        "--size",
        "120x60",
        "--ticks",
        "12",
        "--damage",
        "--stats",
        csv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("tick,painted_pixels,resolved_pixels,paint_calls,presented_pixels,refined")
    );
    let rows: Vec<Vec<u64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 12);
    // Four phases, one refinement, then nothing at all. (The display is one row of two
    // 60 px tiles: a refining tick renders half the display or one row of tiles, whichever
    // is more, so one tick refines it all.)
    assert_eq!(rows.iter().filter(|r| r[5] == 1).count(), 1, "{text}");
    for row in &rows[5..] {
        assert_eq!(&row[1..], &[0, 0, 0, 0, 0], "{text}");
    }
    // Found automatically, the same columns and the same life: the still scene's recording
    // matches the last tick's, so nothing is damaged after the first tick.
    let auto_csv = dir.join("auto.csv");
    let (ok, stderr) = run_render(&[
        "--scene",
        "still",
        "--size",
        "120x60",
        "--ticks",
        "12",
        "--damage",
        "auto",
        "--stats",
        auto_csv.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert_eq!(std::fs::read_to_string(&auto_csv).unwrap(), text);
    let (code, _, stderr) = run_example("render", &["--no-refine", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, Some(2), "--no-refine needs --damage: {stderr}");
    for (args, says) in [
        (&["--damage", "sometimes"][..], "sometimes"),
        (
            &["--scene", "egui-demo", "--damage", "auto"],
            "--damage auto",
        ),
    ] {
        let mut all = args.to_vec();
        all.extend(["--out", dir.to_str().unwrap()]);
        let (code, _, stderr) = run_example("render", &all);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

#[test]
fn renderer_renders_every_variant() {
    let dir = std::env::temp_dir().join(format!("frameless-variants-{}", std::process::id()));
    for args in [
        &["--variant", "random", "--seed", "4"][..],
        &["--variant", "semi", "--filter", "gentle"],
        &[
            "--variant",
            "hole",
            "--hole",
            "30,20,12",
            "--hole-mode",
            "crisp",
        ],
    ] {
        let out = dir.join(args[1]);
        let mut all = vec![
            "--scene",
            "drag",
            "--size",
            "64x40",
            "--ticks",
            "5",
            "--out",
            out.to_str().unwrap(),
        ];
        all.extend_from_slice(args);
        let (ok, stderr) = run_render(&all);
        assert!(ok, "{args:?}: {stderr}");
        assert!(out.join("tick-0004.png").exists());
    }
}

#[test]
fn budget_flags_are_checked_and_a_budget_renders() {
    let dir = std::env::temp_dir().join(format!("frameless-budget-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    for (args, says) in [
        (&["--grid", "auto"][..], "--grid auto"),
        (&["--grid", "five"], "'five'"),
        (&["--budget-ms", "-3"], "-3"),
        (&["--budget-ms", "NaN"], "NaN"),
        (&["--budget-pixels", "0"], "0"),
        (
            &["--budget-ms", "4", "--budget-pixels", "100"],
            "cannot be used with",
        ),
    ] {
        let mut all = args.to_vec();
        all.extend(["--ticks", "1", "--out", out]);
        let (code, _, stderr) = run_example("render", &all);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
    let (code, _, stderr) = run_example("bench", &["--grid", "3", "--samples", "3"]);
    assert_eq!(code, Some(1), "--grid without a budget: {stderr}");
    assert!(stderr.contains("--budget-ms"), "{stderr}");
    // Refinement on two pools plays a recording; an egui scene has none, and is refused before
    // anything is measured.
    let (code, stdout, stderr) = run_example("bench", &["--scene", "egui-demo", "--threads"]);
    assert_eq!(code, Some(1), "--threads on egui: {stderr}");
    assert!(stderr.contains("does not record"), "{stderr}");
    assert!(stdout.is_empty(), "measured before refusing: {stdout}");
    // accuracy_cost names its methods when given one it does not have.
    let (code, _, stderr) = run_example("accuracy_cost", &["--quick", "--method", "n=5"]);
    assert_eq!(code, Some(1), "an unknown method: {stderr}");
    assert!(
        stderr.contains("\"n=5\" is not a method") && stderr.contains("time 1/2 of n=1 auto"),
        "{stderr}"
    );
    // A pixel budget as large as the display renders full redraw from the first tick, and
    // the automatic grid with a budget renders too.
    for grid in ["2", "auto"] {
        let (code, stdout, stderr) = run_example(
            "render",
            &[
                "--scene",
                "drag",
                "--size",
                "96x64",
                "--ticks",
                "3",
                "--grid",
                grid,
                "--budget-pixels",
                "6144",
                "--reference",
                "--out",
                out,
            ],
        );
        assert_eq!(code, Some(0), "{stderr}");
        assert_eq!(
            stdout.matches(": 0 of 6144 pixels differ").count(),
            3,
            "--grid {grid}: {stdout}"
        );
    }
}

#[test]
fn the_window_examples_refuse_a_parallel_choice_they_do_not_know_before_opening_a_window() {
    for name in ["egui_demo", "shell"] {
        let (code, _, stderr) = run_example(name, &["--parallel", "sometimes"]);
        assert_eq!(code, Some(2), "{name}: {stderr}");
        assert!(
            stderr.contains("'sometimes' is not 'when-long', 'always' or 'never'"),
            "{name}: {stderr}"
        );
    }
}

#[test]
fn the_window_examples_refuse_grids_in_turns_that_cannot_apply_before_opening_a_window() {
    // Grids in turns are timed by the wall clock (not offscreen's 60 Hz clock), between two
    // fixed grids.
    for name in ["egui_demo", "shell"] {
        for (args, message) in [
            (
                vec!["--headless", "--alternate-with", "2"],
                "cannot be used with",
            ),
            (
                vec!["--grid", "auto", "--alternate-with", "2"],
                "needs a fixed --grid",
            ),
            (
                vec!["--grid", "2", "--alternate-with", "2"],
                "another fixed grid",
            ),
            (vec!["--alternate-with", "auto"], "needs a fixed --grid"),
            (vec!["--alternate-with", "9"], "9"),
        ] {
            let (code, _, stderr) = run_example(name, &args);
            assert_eq!(code, Some(2), "{name} {args:?}: {stderr}");
            assert!(stderr.contains(message), "{name} {args:?}: {stderr}");
            assert_eq!(
                stderr.trim_end().lines().count(),
                1,
                "{name} {args:?}: {stderr:?}"
            );
        }
    }
}

#[test]
fn egui_demo_drags_headless_and_refuses_what_a_headless_run_cannot_take() {
    // The scripted drag needs the offscreen clock; a window's pacing and decorations do not
    // apply to it. Usage errors, one line, before any window is asked for.
    for (args, message) in [
        (vec!["--drag"], "--headless"),
        (
            vec!["--headless", "--tick-rate", "30"],
            "cannot be used with",
        ),
        (
            vec!["--headless", "--no-decorations"],
            "cannot be used with",
        ),
    ] {
        let (code, _, stderr) = run_example("egui_demo", &args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr:?}");
    }
    // Two seconds of the clock: a second still, then the drag, an egui frame and a tick of
    // the dragged window's region every tick of the second.
    let (code, stdout, stderr) = run_example(
        "egui_demo",
        &["--headless", "--drag", "--seconds", "2", "--grid", "2"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("120 egui frames"), "{stdout}");
    // From the press on, a tick for each pointer event but the last.
    let ticks: u64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("since the first press: "))
        .and_then(|l| l.split(" ticks").next()?.parse().ok())
        .unwrap_or_else(|| panic!("no drag in {stdout}"));
    assert!((55..=60).contains(&ticks), "{stdout}");
    let painted = stdout
        .lines()
        .find_map(|l| l.strip_prefix("painted per tick: "))
        .and_then(|l| l.split_whitespace().next()?.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no pixels painted in {stdout}"));
    // The dragged window's region at n = 2, not the display's quarter (256,000).
    assert!(painted > 20_000.0 && painted < 200_000.0, "{stdout}");
}

#[cfg(feature = "window")]
#[test]
fn window_cost_refuses_bad_rounds_seconds_and_rates_before_opening_a_window() {
    // Usage errors, checked before the X server is asked for.
    for (args, message) in [
        (vec!["--rounds", "0"], "0 is not in 1..=20"),
        (vec!["--rounds", "21"], "21 is not in 1..=20"),
        (
            vec!["--seconds", "0"],
            "0 is not more than 0 and at most 600",
        ),
        (
            vec!["--seconds", "inf"],
            "inf is not more than 0 and at most 600",
        ),
        (vec!["--rate", "NaN"], "NaN is not from 1 to 1000"),
        (vec!["--rate", "fast"], "'fast' is not a number"),
    ] {
        let (code, _, stderr) = run_example("window_cost", &args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr:?}");
    }
}
