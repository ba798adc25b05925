//! A mesh that comes again moved by whole display pixels keeps its preparation, moved: the
//! image is byte for byte what preparing the moved mesh anew gives, at every scale and in
//! every index order, and a move by a fraction of a pixel is prepared anew.
#![cfg(feature = "egui")]

use egui::epaint::{ClippedPrimitive, Primitive};
use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};
use proptest::prelude::*;

/// The scales tested, each with the smallest offset in points that is whole display pixels
/// and exact in `f32` (1.25 points a pixel: 4 points are 5 pixels).
const SCALES: [(f32, f32); 4] = [(1.0, 1.0), (1.25, 4.0), (1.5, 2.0), (2.0, 0.5)];

/// The primitives moved by `d` points, their clip rectangles with them.
fn moved(primitives: &[ClippedPrimitive], d: egui::Vec2) -> Vec<ClippedPrimitive> {
    let mut out = primitives.to_vec();
    for p in &mut out {
        if p.clip_rect != egui::Rect::EVERYTHING {
            p.clip_rect = p.clip_rect.translate(d);
        }
        if let Primitive::Mesh(m) = &mut p.primitive {
            for v in &mut m.vertices {
                v.pos += d;
            }
        }
    }
    out
}

/// Each triangle's indices rotated `turns` times, and flipped if `flip`.
pub(crate) fn reordered(
    primitives: &[ClippedPrimitive],
    turns: usize,
    flip: bool,
) -> Vec<ClippedPrimitive> {
    let mut out = primitives.to_vec();
    for p in &mut out {
        if let Primitive::Mesh(m) = &mut p.primitive {
            for t in m.indices.chunks_exact_mut(3) {
                t.rotate_left(turns % 3);
                if flip {
                    t.swap(1, 2);
                }
            }
        }
    }
    out
}

/// egui_demo_lib's demo windows at `ppp` on a display of `size`, with their textures loaded
/// into each of `rasterizers`.
fn demo_frame(
    size: Size,
    ppp: f32,
    rasterizers: &mut [&mut EguiRasterizer],
) -> Vec<ClippedPrimitive> {
    let ctx = egui::Context::default();
    ctx.set_pixels_per_point(ppp);
    let mut demo = egui_demo_lib::DemoWindows::default();
    let mut last = None;
    for pass in 0..8 {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(size.width() as f32 / ppp, size.height() as f32 / ppp),
            )),
            time: Some(f64::from(pass) * 0.25),
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| demo.ui(ui));
        for r in rasterizers.iter_mut() {
            r.update_textures(output.textures_delta.clone());
        }
        last = Some((output.shapes, output.pixels_per_point));
    }
    let (shapes, ppp) = last.unwrap();
    ctx.tessellate(shapes, ppp)
}

/// Every tick's display over one cycle of grid `n`, for the frame set last.
pub(crate) fn displays(r: &mut EguiRasterizer, size: Size, n: u32) -> Vec<frameless::DisplayImage> {
    let mut c = Compositor::new(
        size,
        Settings::new(Grid::new(n).unwrap()).with_background([27, 27, 27, 255]),
    );
    (0..n * n)
        .map(|_| {
            c.tick_with(r);
            c.display().clone()
        })
        .collect()
}

/// `frame` then `next` through a rasterizer that reuses, against `next` prepared anew: the
/// same displays at grids 1 and 2. Returns how many meshes came moved.
fn assert_moving_changes_nothing(
    reusing: &mut EguiRasterizer,
    fresh: &mut EguiRasterizer,
    frame: &[ClippedPrimitive],
    next: &[ClippedPrimitive],
    ppp: f32,
    size: Size,
    what: &str,
) -> usize {
    reusing.set_frame(frame, ppp);
    reusing.set_frame(next, ppp);
    let moved = reusing.frame_stats().meshes_moved;
    fresh.set_frame(next, ppp);
    for n in [1, 2] {
        let (got, want) = (displays(reusing, size, n), displays(fresh, size, n));
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!(g == w, "{what}, n = {n}, tick {k}: moved meshes differ");
        }
    }
    moved
}

#[test]
fn the_demo_moved_by_whole_pixels_is_moved_not_prepared_and_shows_the_same_bytes() {
    let size = Size::new(640, 400).unwrap();
    for (ppp, step) in SCALES {
        let (mut reusing, mut fresh) = (EguiRasterizer::new(), EguiRasterizer::new());
        fresh.set_reuse(false);
        let frame = demo_frame(size, ppp, &mut [&mut reusing, &mut fresh]);
        let meshes = frame.len();
        for (turns, flip) in [(0, false), (1, false), (2, true)] {
            let frame = reordered(&frame, turns, flip);
            for (kx, ky) in [(3.0, -2.0), (-5.0, 7.0), (0.0, 1.0)] {
                let d = egui::vec2(kx * step, ky * step);
                let next = moved(&frame, d);
                let what = format!("ppp {ppp}, order {turns}/{flip}, moved {d:?}");
                let count = assert_moving_changes_nothing(
                    &mut reusing,
                    &mut fresh,
                    &frame,
                    &next,
                    ppp,
                    size,
                    &what,
                );
                // Nearly all the demo's meshes move exactly (one whose offset would not
                // add exactly to one of its vertices is prepared anew).
                assert!(
                    count * 10 >= meshes * 9,
                    "{what}: {count} of {meshes} moved"
                );
            }
            // A third of a pixel: every mesh prepared anew, the same bytes.
            let next = moved(&frame, egui::vec2(1.0 / (3.0 * ppp), 0.0));
            let what = format!("ppp {ppp}, order {turns}/{flip}, a third of a pixel");
            let count = assert_moving_changes_nothing(
                &mut reusing,
                &mut fresh,
                &frame,
                &next,
                ppp,
                size,
                &what,
            );
            assert_eq!(count, 0, "{what}");
        }
    }
}

/// A rasterizer with egui's font texture (the white texel and glyphs) loaded.
fn with_font(rasterizers: &mut [&mut EguiRasterizer]) {
    let ctx = egui::Context::default();
    let output = ctx.run_ui(egui::RawInput::default(), |_| {});
    for r in rasterizers {
        r.update_textures(output.textures_delta.clone());
    }
}

/// Random meshes: flat and vertex-coloured triangles, flat fans, rectangles of a colour or a
/// gradient, textured rectangles sampling the font texture, some clipped.
fn random_meshes(seed: u64) -> Vec<ClippedPrimitive> {
    let mut rng = crate::support::Lcg(seed);
    let mut next = || rng.unit();
    let mut out = Vec::new();
    for _ in 0..4 {
        let mut mesh = egui::Mesh::default();
        let colour = |a: f32, b: f32, c: f32, alpha: f32| {
            egui::Color32::from_rgba_unmultiplied(
                (a * 255.0) as u8,
                (b * 255.0) as u8,
                (c * 255.0) as u8,
                (alpha * 255.0) as u8,
            )
        };
        for _ in 0..6 {
            let base = mesh.vertices.len() as u32;
            match (next() * 4.0) as u32 {
                0 => {
                    for _ in 0..3 {
                        let at = egui::pos2(next() * 120.0, next() * 80.0);
                        mesh.colored_vertex(at, colour(next(), next(), next(), next()));
                    }
                    mesh.add_triangle(base, base + 1, base + 2);
                }
                1 => {
                    let (cx, cy, radius) = (next() * 120.0, next() * 80.0, 3.0 + next() * 25.0);
                    let c = colour(next(), next(), next(), 1.0);
                    let sides = 3 + (next() * 9.0) as u32;
                    for k in 0..sides {
                        let a = k as f32 / sides as f32 * std::f32::consts::TAU;
                        mesh.colored_vertex(
                            egui::pos2(cx + radius * a.cos(), cy + radius * a.sin()),
                            c,
                        );
                    }
                    for k in 1..sides - 1 {
                        mesh.add_triangle(base, base + k, base + k + 1);
                    }
                }
                2 => {
                    let rect = egui::Rect::from_min_size(
                        egui::pos2(next() * 120.0, next() * 80.0),
                        egui::vec2(1.0 + next() * 40.0, 1.0 + next() * 30.0),
                    );
                    mesh.add_colored_rect(rect, colour(next(), next(), next(), next()));
                }
                _ => {
                    let rect = egui::Rect::from_min_size(
                        egui::pos2((next() * 120.0).round(), (next() * 80.0).round()),
                        egui::vec2((2.0 + next() * 12.0).round(), (2.0 + next() * 12.0).round()),
                    );
                    let uv = egui::Rect::from_min_size(
                        egui::pos2(next() * 0.5, next() * 0.5),
                        egui::vec2(next() * 0.1, next() * 0.1),
                    );
                    mesh.add_rect_with_uv(rect, uv, colour(next(), next(), next(), 1.0));
                }
            }
        }
        let clip_rect = if next() < 0.5 {
            egui::Rect::EVERYTHING
        } else {
            egui::Rect::from_min_size(
                egui::pos2(next() * 60.0, next() * 40.0),
                egui::vec2(20.0 + next() * 80.0, 20.0 + next() * 60.0),
            )
        };
        out.push(ClippedPrimitive {
            clip_rect,
            primitive: Primitive::Mesh(mesh),
        });
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_meshes_moved_show_what_preparing_them_anew_shows(
        seed in any::<u64>(),
        scale in 0usize..4,
        (kx, ky) in (-12i32..12, -12i32..12),
        fraction in prop_oneof![Just(0.0f32), Just(0.5), Just(0.1)],
        turns in 0usize..3,
        flip in any::<bool>(),
    ) {
        let size = Size::new(140, 100).unwrap();
        let (ppp, step) = SCALES[scale];
        let (mut reusing, mut fresh) = (EguiRasterizer::new(), EguiRasterizer::new());
        fresh.set_reuse(false);
        with_font(&mut [&mut reusing, &mut fresh]);
        let frame = reordered(&random_meshes(seed), turns, flip);
        let d = egui::vec2(kx as f32 * step + fraction, ky as f32 * step);
        let next = moved(&frame, d);
        let what = format!("ppp {ppp}, moved {d:?}");
        let count = assert_moving_changes_nothing(&mut reusing, &mut fresh, &frame, &next, ppp, size, &what);
        let whole = (d.x * ppp).fract() == 0.0 && (d.y * ppp).fract() == 0.0;
        if !whole {
            prop_assert_eq!(count, 0, "{}", what);
        } else if d != egui::Vec2::ZERO {
            prop_assert!(count > 0, "{}: nothing moved", what);
        }
    }
}

#[cfg(feature = "scenes")]
#[test]
fn egui_s_dragged_window_comes_moved_and_shows_what_preparing_it_anew_shows() {
    use crate::egui_scene::{EguiScene, EguiUi};
    let size = Size::new(1280, 800).unwrap();
    let settings = Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true);
    let (mut reusing, mut fresh) = (
        EguiScene::new(EguiUi::Drag),
        EguiScene::new(EguiUi::Drag).preparing_anew(),
    );
    let (mut a, mut b) = (
        Compositor::new(size, settings),
        Compositor::new(size, settings),
    );
    let mut moved_frames = 0;
    for tick in 0..40 {
        frameless::testing::scenes::tick(&mut a, &mut reusing);
        frameless::testing::scenes::tick(&mut b, &mut fresh);
        assert!(a.display() == b.display(), "tick {tick}");
        // The moved meshes' damage, their old and new bounds, is what hashing the moved
        // meshes anew finds: the gallery's triangles touch every cell of its bounds.
        if tick > 0 {
            use frameless::testing::scenes::Scene as _;
            let step = (f64::from(tick - 1), f64::from(tick));
            assert_eq!(
                reusing.damage(size, step.0, step.1),
                fresh.damage(size, step.0, step.1),
                "tick {tick}: damage"
            );
        }
        let stats = reusing.frame_stats();
        if tick > 1 {
            // Every mesh but two is kept, moved or not: the gallery's animated part, and on
            // some ticks a small mesh of the dragged gallery whose text changes (six of its
            // forty vertices take other glyphs' UVs), which is new content.
            assert!(
                stats.meshes_reused + 2 >= stats.meshes,
                "tick {tick}: {stats:?}"
            );
        }
        moved_frames += usize::from(stats.meshes_moved > 0);
    }
    assert!(
        moved_frames >= 35,
        "meshes came moved in {moved_frames} of 40 frames"
    );
}
