//! egui fast paths depend on geometry, not on one epaint version's index order: the same
//! triangles in any rotation of each triangle's indices, either winding, give the same image
//! byte for byte, at full resolution and in every phase, and take the same fast paths.
#![cfg(feature = "egui")]

use egui::epaint::{ClippedPrimitive, Primitive};
use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};
use proptest::prelude::*;

/// How each triangle's three indices are rewritten.
#[derive(Clone, Copy, Debug)]
enum Order {
    Natural,
    RotatedOnce,
    RotatedTwice,
    Flipped,
    FlippedRotated,
    /// epaint 0.34's fan order `(rim_i, apex, rim_i+1)`, from 0.37's `(apex, rim_i, rim_i+1)`.
    Epaint034,
}

const ORDERS: [Order; 6] = [
    Order::Natural,
    Order::RotatedOnce,
    Order::RotatedTwice,
    Order::Flipped,
    Order::FlippedRotated,
    Order::Epaint034,
];

fn reorder(primitives: &[ClippedPrimitive], order: Order) -> Vec<ClippedPrimitive> {
    let mut out = primitives.to_vec();
    for p in &mut out {
        if let Primitive::Mesh(m) = &mut p.primitive {
            for t in m.indices.chunks_exact_mut(3) {
                let [a, b, c] = [t[0], t[1], t[2]];
                let new = match order {
                    Order::Natural => [a, b, c],
                    Order::RotatedOnce => [b, c, a],
                    Order::RotatedTwice => [c, a, b],
                    Order::Flipped => [a, c, b],
                    Order::FlippedRotated => [c, b, a],
                    Order::Epaint034 => [b, a, c],
                };
                t.copy_from_slice(&new);
            }
        }
    }
    out
}

/// egui_demo_lib's demo windows at 1280x800, with the textures they need.
fn demo_frame() -> (EguiRasterizer, Vec<ClippedPrimitive>, f32) {
    let ctx = egui::Context::default();
    let mut demo = egui_demo_lib::DemoWindows::default();
    let mut rasterizer = EguiRasterizer::new();
    let mut last = None;
    for pass in 0..8 {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1280.0, 800.0),
            )),
            time: Some(f64::from(pass) * 0.25),
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| demo.ui(ui));
        rasterizer.update_textures(output.textures_delta);
        last = Some((output.shapes, output.pixels_per_point));
    }
    let (shapes, ppp) = last.unwrap();
    let primitives = ctx.tessellate(shapes, ppp);
    (rasterizer, primitives, ppp)
}

/// Every tick's display over one cycle of grid `n`, for these primitives.
fn displays(
    r: &mut EguiRasterizer,
    p: &[ClippedPrimitive],
    ppp: f32,
    size: Size,
    n: u32,
) -> Vec<frameless::DisplayImage> {
    r.set_frame(p, ppp);
    let mut c = Compositor::new(
        size,
        Settings::new(Grid::new(n).unwrap()).with_background([27, 27, 27, 255]),
    );
    (0..n * n)
        .map(|_| {
            c.tick(|t| r.paint_frame(t));
            c.display().clone()
        })
        .collect()
}

#[test]
fn the_demo_frame_is_the_same_in_every_index_order_and_takes_the_same_fast_paths() {
    let (mut r, natural, ppp) = demo_frame();
    let size = Size::new(1280, 800).unwrap();
    r.set_frame(&natural, ppp);
    let natural_stats = r.frame_stats();
    assert!(
        natural_stats.polygons >= 40 && natural_stats.quads > 500,
        "{natural_stats:?}"
    );
    for n in [1, 2, 4] {
        let want = displays(&mut r, &natural, ppp, size, n);
        for order in ORDERS {
            let p = reorder(&natural, order);
            let got = displays(&mut r, &p, ppp, size, n);
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_eq!(g, w, "{order:?}, n = {n}, tick {k}");
            }
            r.set_frame(&p, ppp);
            // The same fast paths (how many meshes were kept from the frame before differs).
            let stats = r.frame_stats();
            assert_eq!(
                (stats.triangles, stats.polygons, stats.quads, stats.meshes),
                (
                    natural_stats.triangles,
                    natural_stats.polygons,
                    natural_stats.quads,
                    natural_stats.meshes
                ),
                "{order:?}: fell off a fast path"
            );
        }
    }
}

/// A rasterizer with egui's font texture, whose white texel every untextured mesh samples.
fn untextured_rasterizer() -> EguiRasterizer {
    let ctx = egui::Context::default();
    let mut r = EguiRasterizer::new();
    let output = ctx.run_ui(egui::RawInput::default(), |_| {});
    r.update_textures(output.textures_delta);
    r
}

/// A random flat convex fan (a regular polygon, jittered) and quads, as one mesh.
fn random_mesh(seed: u64, sides: usize) -> Vec<ClippedPrimitive> {
    let mut rng = crate::support::Lcg(seed);
    let mut next = || rng.unit();
    let mut mesh = egui::Mesh::default();
    for _ in 0..3 {
        let (cx, cy, radius) = (
            20.0 + next() * 80.0,
            15.0 + next() * 50.0,
            5.0 + next() * 30.0,
        );
        let colour = egui::Color32::from_rgba_premultiplied(
            (next() * 200.0) as u8,
            (next() * 200.0) as u8,
            (next() * 200.0) as u8,
            255,
        );
        let base = mesh.vertices.len() as u32;
        for k in 0..sides {
            let a = k as f32 / sides as f32 * std::f32::consts::TAU + next() * 0.1;
            mesh.colored_vertex(
                egui::pos2(cx + radius * a.cos(), cy + radius * a.sin()),
                colour,
            );
        }
        for k in 1..sides as u32 - 1 {
            mesh.add_triangle(base, base + k, base + k + 1);
        }
        let rect = egui::Rect::from_min_size(
            egui::pos2(next() * 100.0, next() * 60.0),
            egui::vec2(3.0 + next() * 30.0, 3.0 + next() * 20.0),
        );
        mesh.add_colored_rect(rect, colour.gamma_multiply(0.5));
    }
    vec![ClippedPrimitive {
        clip_rect: egui::Rect::EVERYTHING,
        primitive: Primitive::Mesh(mesh),
    }]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_fans_and_quads_are_the_same_in_every_index_order(seed in any::<u64>(), sides in 3usize..12, n in 1u32..=4) {
        let size = Size::new(130, 90).unwrap();
        let mut r = untextured_rasterizer();
        let natural = random_mesh(seed, sides);
        let want = displays(&mut r, &natural, 1.0, size, n);
        r.set_frame(&natural, 1.0);
        let stats = r.frame_stats();
        for order in ORDERS {
            let p = reorder(&natural, order);
            let got = displays(&mut r, &p, 1.0, size, n);
            prop_assert!(got == want, "{:?}, n = {}", order, n);
            r.set_frame(&p, 1.0);
            prop_assert_eq!(r.frame_stats(), stats);
        }
    }

    #[test]
    fn random_meshes_in_any_order_converge_exactly_under_the_randomized_grid(seed in any::<u64>(), grid_seed in any::<u64>(), sides in 3usize..12, n in 2u32..=4) {
        // Permuted sampling: each block's own pixel, exact, whatever the index order.
        let size = Size::new(130, 90).unwrap();
        let mut r = untextured_rasterizer();
        let natural = random_mesh(seed, sides);
        let full = displays(&mut r, &natural, 1.0, size, 1).pop().unwrap();
        for order in ORDERS {
            r.set_frame(&reorder(&natural, order), 1.0);
            let settings = Settings::new(Grid::new(n).unwrap())
                .with_background([27, 27, 27, 255])
                .with_variant(frameless::Variant::Random { seed: grid_seed });
            let mut c = Compositor::new(size, settings);
            for _ in 0..n * n {
                c.tick_with(&mut r);
            }
            prop_assert!(c.display() == &full, "{:?}, n = {}", order, n);
        }
    }
}
