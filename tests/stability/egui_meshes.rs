//! Hard cases for the egui rasterizer: random meshes converge exactly for every grid, and
//! huge or non-finite vertices never panic and leave the rest of the frame intact.
//!
//! `PROPTEST_CASES=2000 cargo test --release --all-features --test stability` runs longer.
#![cfg(feature = "egui")]

use egui::epaint::{self, ClippedPrimitive, Color32, Mesh, Primitive, Vertex};
use frameless::testing::{RgbaImage, diff};
use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
}

fn textures() -> epaint::textures::TexturesDelta {
    // A 4x4 texture with distinct texels, so that sampling errors show; texel (0, 0) is white,
    // as egui's WHITE_UV expects.
    let pixels = (0..16u8)
        .map(|k| {
            if k == 0 {
                Color32::WHITE
            } else {
                Color32::from_rgba_premultiplied(k * 16, 255 - k * 16, 128, 255)
            }
        })
        .collect();
    let mut delta = epaint::textures::TexturesDelta::default();
    delta.set.insert(
        epaint::TextureId::Managed(0),
        [epaint::ImageDelta::full(
            epaint::ColorImage::new([4, 4], pixels),
            epaint::textures::TextureOptions::LINEAR,
        )]
        .into(),
    );
    delta
}

fn render(primitives: &[ClippedPrimitive], size: Size, n: u32) -> RgbaImage {
    let mut r = EguiRasterizer::new();
    r.update_textures(textures());
    r.set_frame(primitives, 1.0);
    let mut c = Compositor::new(size, Settings::new(Grid::new(n).unwrap()));
    for _ in 0..n * n {
        c.tick(|t| r.paint_frame(t));
    }
    RgbaImage::from_display(c.display())
}

fn vertex() -> impl Strategy<Value = Vertex> {
    (
        -8.0f32..72.0,
        -8.0f32..56.0,
        0.0f32..1.0,
        0.0f32..1.0,
        any::<[u8; 4]>(),
    )
        .prop_map(|(x, y, u, v, c)| {
            let a = c[3];
            Vertex {
                pos: egui::pos2(x, y),
                uv: egui::pos2(u, v),
                color: Color32::from_rgba_premultiplied(c[0].min(a), c[1].min(a), c[2].min(a), a),
            }
        })
}

/// Random meshes, including shared vertices (so edges are shared) and quads.
fn mesh() -> impl Strategy<Value = Mesh> {
    (
        prop::collection::vec(vertex(), 3..24),
        prop::collection::vec(any::<prop::sample::Index>(), 3..60),
    )
        .prop_map(|(vertices, picks)| {
            let mut indices: Vec<u32> = picks
                .iter()
                .map(|i| i.index(vertices.len()) as u32)
                .collect();
            indices.truncate(indices.len() / 3 * 3);
            Mesh {
                indices,
                vertices,
                texture_id: epaint::TextureId::Managed(0),
            }
        })
}

fn clip() -> impl Strategy<Value = egui::Rect> {
    (-10.0f32..40.0, -10.0f32..30.0, 10.0f32..90.0, 10.0f32..70.0)
        .prop_map(|(x, y, w, h)| egui::Rect::from_min_size(egui::pos2(x, y), egui::vec2(w, h)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn random_meshes_converge_exactly_for_every_grid(
        meshes in prop::collection::vec((mesh(), clip()), 1..4),
        w in 1u32..70,
        h in 1u32..50,
    ) {
        let primitives: Vec<_> = meshes
            .into_iter()
            .map(|(m, clip_rect)| ClippedPrimitive { clip_rect, primitive: Primitive::Mesh(m) })
            .collect();
        let size = Size::new(w, h).unwrap();
        let full = render(&primitives, size, 1);
        for n in 2..=4 {
            let c = diff::compare(&full, &render(&primitives, size, n)).unwrap();
            prop_assert!(c.is_identical(), "n = {}: {}", n, c);
        }
    }

    #[test]
    fn huge_and_non_finite_vertices_never_panic(
        mut m in mesh(),
        bad in prop::collection::vec((any::<prop::sample::Index>(), prop_oneof![
            Just(f32::NAN), Just(f32::INFINITY), Just(-f32::INFINITY), Just(1e9f32), Just(-1e9f32), Just(3e38f32),
        ], any::<bool>()), 1..4),
        n in 1u32..=4,
    ) {
        for (i, value, on_x) in bad {
            let at = i.index(m.vertices.len());
            let v = &mut m.vertices[at];
            if on_x { v.pos.x = value } else { v.uv.y = value }
        }
        let screen = egui::Rect::from_min_max(egui::pos2(-1e10, -1e10), egui::pos2(1e10, 1e10));
        let mut marker = Mesh::default();
        marker.add_colored_rect(egui::Rect::from_min_max(egui::pos2(50.0, 30.0), egui::pos2(60.0, 40.0)), Color32::BLUE);
        let primitives = vec![
            ClippedPrimitive { clip_rect: screen, primitive: Primitive::Mesh(m) },
            ClippedPrimitive { clip_rect: screen, primitive: Primitive::Mesh(marker) },
        ];
        let image = render(&primitives, Size::new(64, 48).unwrap(), n);
        prop_assert_eq!(image.pixel(55, 35), Some([0, 0, 255, 255]));
    }
}
