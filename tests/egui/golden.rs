//! The egui backend: exact convergence on egui_demo_lib's UI, a golden screenshot of the
//! widget gallery, textures, and bad input.
#![cfg(all(feature = "egui", feature = "scenes"))]

use std::path::{Path, PathBuf};

use egui::epaint::{self, ClippedPrimitive, Color32, Mesh, Primitive, Vertex};
use frameless::testing::scenes::{self, Scene};
use frameless::testing::{RgbaImage, diff};
use frameless::{Compositor, EguiRasterizer, Grid, Settings, Size};

use crate::egui_scene;
use egui_scene::{EguiScene, EguiUi};

fn settings(n: u32, scene: &dyn Scene) -> Settings {
    Settings::new(Grid::new(n).unwrap()).with_background(scene.background())
}

use crate::support::differing;

fn converged(scene: &mut EguiScene, size: Size, n: u32) -> RgbaImage {
    let mut c = Compositor::new(size, settings(n, scene));
    for _ in 0..n * n {
        scenes::tick(&mut c, scene);
    }
    RgbaImage::from_display(c.display())
}

#[test]
fn the_still_demo_converges_byte_for_byte_to_full_resolution() {
    let size = Size::new(1024, 768).unwrap();
    let mut scene = EguiScene::new(EguiUi::Demo);
    let full = converged(&mut scene, size, 1);
    assert!(scene.primitives().len() > 5, "the demo drew almost nothing");
    for n in 2..=4 {
        let c = diff::compare(&full, &converged(&mut scene, size, n)).unwrap();
        assert!(c.is_identical(), "n = {n}: {c}");
    }
}

#[test]
fn odd_sizes_converge_exactly_too() {
    let mut scene = EguiScene::new(EguiUi::Gallery);
    for (w, h) in [(401, 623), (333, 577)] {
        let size = Size::new(w, h).unwrap();
        let full = converged(&mut scene, size, 1);
        for n in 2..=4 {
            let c = diff::compare(&full, &converged(&mut scene, size, n)).unwrap();
            assert!(c.is_identical(), "{w}x{h}, n = {n}: {c}");
        }
    }
}

#[test]
fn rendering_straight_into_xrgb_words_equals_the_one_by_one_grid() {
    // The full-resolution renderer without a phase image or resolve must show exactly what
    // the compositor shows at n = 1, still and while windows are dragged.
    for (ui, w, h, times) in [
        (EguiUi::Demo, 1024, 768, vec![0.0]),
        (EguiUi::Gallery, 333, 577, vec![0.0]),
        (EguiUi::Drag, 640, 480, vec![30.0, 31.0, 75.0]),
    ] {
        let size = Size::new(w, h).unwrap();
        let mut scene = EguiScene::new(ui);
        for time in times {
            let mut c = Compositor::new(size, settings(1, &scene));
            c.tick(|t| scene.paint(t, time));
            let mut words = vec![0xdead_beef; size.area()];
            scene.paint_xrgb(&mut words, size, time).unwrap();
            let differing = differing(c.display().pixels(), &words);
            assert_eq!(differing, 0, "{ui:?} {w}x{h} at {time}: pixels differ");
        }
    }
}

#[test]
fn rendering_into_a_buffer_of_the_wrong_length_is_an_error_and_draws_nothing() {
    let size = Size::new(64, 48).unwrap();
    let mut rasterizer = EguiRasterizer::new();
    rasterizer.update_textures(white_texture());
    let quad = quad_mesh(0.0, 0.0, 64.0, 48.0, Color32::RED);
    rasterizer.set_frame(&[primitive(quad, screen())], 1.0);
    let mut short = vec![7u32; size.area() - 1];
    let err = rasterizer.paint_frame_xrgb(&mut short, size).unwrap_err();
    assert!(err.to_string().contains("3071"), "{err}");
    assert!(
        short.iter().all(|&p| p == 7),
        "a rejected buffer was drawn into"
    );
    let mut words = vec![7u32; size.area()];
    rasterizer.paint_frame_xrgb(&mut words, size).unwrap();
    assert!(
        words.iter().all(|&p| p == 0x00ff_0000),
        "a red quad over the whole buffer"
    );
}

/// Compares `actual` with the golden image `name` under `tests/golden/`. With
/// `UPDATE_SNAPSHOTS=1` the golden is rewritten instead. On a mismatch the expected, diff and
/// actual images are written side by side to `target/snapshot-failures/NAME`.
fn assert_matches_golden(actual: &RgbaImage, name: &str) {
    let golden: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        actual.save_png(&golden).unwrap();
        return;
    }
    let expected = RgbaImage::load_png(&golden).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run with UPDATE_SNAPSHOTS=1 to create it",
            golden.display()
        )
    });
    let same_size = expected.size() == actual.size();
    let comparison = same_size.then(|| diff::compare(&expected, actual).unwrap());
    if comparison.is_some_and(|c| c.is_identical()) {
        return;
    }
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/snapshot-failures");
    std::fs::create_dir_all(&out).unwrap();
    let strip = out.join(name);
    if same_size {
        let d = diff::diff_image(&expected, actual).unwrap();
        RgbaImage::side_by_side(&[&expected, &d, actual])
            .unwrap()
            .save_png(&strip)
            .unwrap();
    } else {
        RgbaImage::side_by_side(&[&expected, actual])
            .unwrap()
            .save_png(&strip)
            .unwrap();
    }
    panic!(
        "{name} differs from its golden ({}); expected | diff | actual written to {}",
        comparison.map_or("different size".to_string(), |c| c.to_string()),
        strip.display()
    );
}

#[test]
fn the_widget_gallery_matches_its_golden_screenshot() {
    let mut scene = EguiScene::new(EguiUi::Gallery);
    let image = converged(&mut scene, Size::new(400, 620).unwrap(), 1);
    assert_matches_golden(&image, "egui-widget-gallery.png");
    // And frameless at n = 2 reaches the same image.
    let image2 = converged(&mut scene, Size::new(400, 620).unwrap(), 2);
    assert_matches_golden(&image2, "egui-widget-gallery.png");
}

#[test]
fn dragged_windows_blur_while_moving_and_converge_once_let_go() {
    let size = Size::new(800, 500).unwrap();
    // The pointer lets go at tick 110 and the scene is held there (the pointer would go on
    // moving, and egui animates what it hovers).
    let mut scene = scenes::StopsAt {
        scene: EguiScene::new(EguiUi::Drag),
        stop: 111.0,
    };
    let mut c = Compositor::new(size, settings(2, &scene));
    let mut moving_diff = 0;
    for tick in 0..120u64 {
        scenes::tick(&mut c, &mut scene);
        let full_settings = settings(1, &scene);
        let full = RgbaImage::from_display(&scenes::reference(
            &mut scene,
            size,
            full_settings,
            tick as f64,
        ));
        let cmp = diff::compare(&full, &RgbaImage::from_display(c.display())).unwrap();
        if (20..100).contains(&tick) {
            moving_diff = moving_diff.max(cmp.differing_pixels);
        }
        // Held from tick 111: four ticks later n = 2 shows full redraw exactly.
        if tick >= 115 {
            assert!(cmp.is_identical(), "tick {tick}: {cmp}");
        }
    }
    assert!(
        moving_diff > 1000,
        "the drag did not move anything ({moving_diff} pixels differ)"
    );
}

#[test]
fn the_drag_scene_moves_the_gallery_at_every_display_size() {
    // The scene grabs the Widget Gallery's title bar where egui placed it; a grab that misses
    // (egui keys a window's area by its title as an `Option`) drags nothing, and every
    // benchmark of the drag at that size would measure a still frame.
    for (w, h) in [(640, 360), (1920, 1080), (3840, 2160)] {
        let size = Size::new(w, h).unwrap();
        let mut scene = EguiScene::new(EguiUi::Drag);
        let at = |scene: &mut EguiScene, time: f64| {
            let mut words = vec![0u32; size.area()];
            scene.paint_xrgb(&mut words, size, time).unwrap();
            words
        };
        let first = at(&mut scene, 0.0);
        let later = at(&mut scene, 10.0);
        let moved = differing(&first, &later);
        assert!(
            moved > 1000,
            "{w}x{h}: {moved} pixels changed in 10 ticks of the drag"
        );
    }
}

/// A texture delta setting texture `Managed(0)` to `pixels` (square).
fn texture(
    pixels: Vec<Color32>,
    options: epaint::textures::TextureOptions,
) -> epaint::textures::TexturesDelta {
    let side = (pixels.len() as f64).sqrt() as usize;
    let mut delta = epaint::textures::TexturesDelta::default();
    let image = epaint::ColorImage::new([side, side], pixels);
    delta.set.insert(
        epaint::TextureId::Managed(0),
        [epaint::ImageDelta::full(image, options)].into(),
    );
    delta
}

fn white_texture() -> epaint::textures::TexturesDelta {
    texture(
        vec![Color32::WHITE; 4],
        epaint::textures::TextureOptions::LINEAR,
    )
}

fn quad_mesh(x0: f32, y0: f32, x1: f32, y1: f32, colour: Color32) -> Mesh {
    let mut mesh = Mesh::default();
    mesh.add_colored_rect(
        egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1)),
        colour,
    );
    mesh
}

fn primitive(mesh: Mesh, clip: egui::Rect) -> ClippedPrimitive {
    ClippedPrimitive {
        clip_rect: clip,
        primitive: Primitive::Mesh(mesh),
    }
}

fn screen() -> egui::Rect {
    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(64.0, 48.0))
}

#[test]
fn egui_and_tiny_skia_draw_into_one_phase_in_one_tick() {
    // A tiny-skia rectangle, then a translucent egui rectangle over half of it, then a
    // tiny-skia square over the egui rectangle: each painter blends over what the other drew,
    // and every grid converges to full redraw. (Whole-pixel rectangles, so that tiny-skia's
    // own rounding at the phase's resolution does not come in; see tests/compositor/convergence.rs.)
    use tiny_skia::{FillRule, Paint, PathBuilder, Transform};
    let size = Size::new(64, 48).unwrap();
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    let red = Color32::from_rgba_premultiplied(128, 0, 0, 128);
    r.set_frame(
        &[primitive(quad_mesh(32.0, 0.0, 64.0, 48.0, red), screen())],
        1.0,
    );
    let under = PathBuilder::from_rect(tiny_skia::Rect::from_xywh(8.0, 8.0, 40.0, 32.0).unwrap());
    let square = PathBuilder::from_rect(tiny_skia::Rect::from_xywh(50.0, 2.0, 10.0, 10.0).unwrap());
    let (mut blue, mut green) = (Paint::default(), Paint::default());
    blue.set_color_rgba8(0, 0, 255, 255);
    green.set_color_rgba8(0, 255, 0, 255);
    blue.anti_alias = false;
    green.anti_alias = false;
    let converged = |n: u32| {
        let grid = Grid::new(n).unwrap();
        let settings = Settings::new(grid).with_background([0, 0, 0, 255]);
        let mut c = Compositor::new(size, settings);
        for _ in 0..grid.phase_count() {
            c.tick(|t| {
                t.canvas()
                    .fill_path(&under, &blue, FillRule::Winding, Transform::identity());
                r.paint_frame(t);
                t.canvas()
                    .fill_path(&square, &green, FillRule::Winding, Transform::identity());
            });
        }
        c.display().clone()
    };
    let full = converged(1);
    // Red at half over blue, red at half over black, green over red, blue alone.
    assert_eq!(full.pixel(40, 24), Some(0x0080_007f));
    assert_eq!(full.pixel(62, 40), Some(0x0080_0000));
    assert_eq!(full.pixel(55, 5), Some(0x0000_ff00));
    assert_eq!(full.pixel(20, 24), Some(0x0000_00ff));
    for n in 2..=4 {
        let c = diff::compare(
            &RgbaImage::from_display(&full),
            &RgbaImage::from_display(&converged(n)),
        )
        .unwrap();
        assert!(c.is_identical(), "n = {n}: {c}");
    }
}

/// Paints `bad` and then a marker rectangle; returns the converged display.
fn paint_with(bad: Vec<ClippedPrimitive>, n: u32) -> RgbaImage {
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    let mut primitives = bad;
    primitives.push(primitive(
        quad_mesh(40.0, 30.0, 60.0, 44.0, Color32::from_rgb(0, 0, 255)),
        screen(),
    ));
    r.set_frame(&primitives, 1.0);
    let mut c = Compositor::new(
        Size::new(64, 48).unwrap(),
        Settings::new(Grid::new(n).unwrap()),
    );
    for _ in 0..n * n {
        c.tick(|t| r.paint_frame(t));
    }
    RgbaImage::from_display(c.display())
}

#[test]
fn bad_meshes_are_skipped_and_the_rest_renders() {
    let v = |x: f32, y: f32| Vertex {
        pos: egui::pos2(x, y),
        uv: epaint::WHITE_UV,
        color: Color32::RED,
    };
    let tri = |a: Vertex, b: Vertex, c: Vertex| Mesh {
        indices: vec![0, 1, 2],
        vertices: vec![a, b, c],
        ..Default::default()
    };
    let far = egui::Rect::from_min_max(egui::pos2(-1e9, -1e9), egui::pos2(1e9, 1e9));
    let bad = vec![
        primitive(tri(v(f32::NAN, 1.0), v(10.0, 1.0), v(5.0, 9.0)), screen()),
        primitive(
            tri(v(f32::INFINITY, 1.0), v(10.0, 1.0), v(5.0, 9.0)),
            screen(),
        ),
        primitive(tri(v(-1e9, -1e9), v(1e9, 5.0), v(5.0, 1e9)), far),
        // Degenerate: a line and a point.
        primitive(tri(v(1.0, 1.0), v(20.0, 20.0), v(39.0, 39.0)), screen()),
        primitive(tri(v(3.0, 3.0), v(3.0, 3.0), v(3.0, 3.0)), screen()),
        // A sliver thinner than a thousandth of a pixel.
        primitive(
            tri(v(0.0, 10.0), v(38.0, 10.0001), v(0.0, 10.0002)),
            screen(),
        ),
        // Indices out of range, and not a multiple of three.
        primitive(
            Mesh {
                indices: vec![0, 1, 7],
                vertices: vec![v(0.0, 0.0), v(9.0, 0.0)],
                ..Default::default()
            },
            screen(),
        ),
        primitive(
            Mesh {
                indices: vec![0, 1],
                vertices: vec![v(0.0, 0.0), v(9.0, 0.0)],
                ..Default::default()
            },
            screen(),
        ),
        // An unknown texture.
        primitive(
            Mesh {
                texture_id: epaint::TextureId::User(99),
                ..quad_mesh(0.0, 0.0, 30.0, 30.0, Color32::RED)
            },
            screen(),
        ),
        // Clip rectangles outside the screen, inverted, and NaN.
        primitive(
            quad_mesh(0.0, 0.0, 30.0, 30.0, Color32::RED),
            egui::Rect::from_min_max(egui::pos2(100.0, 100.0), egui::pos2(200.0, 200.0)),
        ),
        primitive(
            quad_mesh(0.0, 0.0, 30.0, 30.0, Color32::RED),
            egui::Rect::from_min_max(egui::pos2(30.0, 30.0), egui::pos2(0.0, 0.0)),
        ),
        primitive(
            quad_mesh(0.0, 0.0, 30.0, 30.0, Color32::RED),
            egui::Rect::from_min_max(egui::pos2(f32::NAN, 0.0), egui::pos2(30.0, f32::NAN)),
        ),
    ];
    for n in 1..=4 {
        let got = paint_with(bad.clone(), n);
        let clean = paint_with(Vec::new(), n);
        let c = diff::compare(&clean, &got).unwrap();
        // Only the sliver may add pixels (it covers no pixel centre, so nothing at all).
        assert!(c.is_identical(), "n = {n}: {c}");
        assert_eq!(got.pixel(50, 37), Some([0, 0, 255, 255]), "n = {n}");
    }
}

#[test]
fn bad_pixels_per_point_paints_nothing_and_does_not_panic() {
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    let prims = vec![primitive(
        quad_mesh(0.0, 0.0, 10.0, 10.0, Color32::RED),
        screen(),
    )];
    let mut c = Compositor::new(Size::new(16, 16).unwrap(), Settings::new(Grid::FULL));
    for ppp in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        c.tick(|t| r.paint_primitives(t, &prims, ppp));
        assert!(c.display().pixels().iter().all(|&p| p == 0), "ppp {ppp}");
    }
    c.tick(|t| r.paint_primitives(t, &prims, 1.0));
    assert_eq!(c.display().pixel(5, 5), Some(0x00ff_0000));
}

#[test]
fn textures_are_set_patched_and_freed_a_frame_late() {
    let id = epaint::TextureId::Managed(0);
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    assert_eq!(r.texture_count(), 1);
    // A patch outside the texture is refused; one inside changes a texel.
    let mut delta = epaint::textures::TexturesDelta::default();
    let patch = epaint::ColorImage::new([1, 1], vec![Color32::from_rgb(0, 255, 0)]);
    let options = epaint::textures::TextureOptions::NEAREST;
    delta.set.insert(
        id,
        [epaint::ImageDelta::partial([5, 5], patch.clone(), options)].into(),
    );
    delta
        .set
        .get_mut(&id)
        .unwrap()
        .push(epaint::ImageDelta::partial([1, 1], patch, options));
    r.update_textures(delta);
    // Texel (1,1) is green now: a quad sampling only it shows green.
    let mut mesh = Mesh::default();
    mesh.add_rect_with_uv(
        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(8.0, 8.0)),
        egui::Rect::from_min_max(egui::pos2(0.6, 0.6), egui::pos2(0.9, 0.9)),
        Color32::WHITE,
    );
    let prims = vec![primitive(mesh, screen())];
    let mut c = Compositor::new(Size::new(8, 8).unwrap(), Settings::new(Grid::FULL));
    c.tick(|t| r.paint_primitives(t, &prims, 1.0));
    assert_eq!(c.display().pixel(4, 4), Some(0x0000_ff00));
    // Freed in this frame's delta: still there for this frame's ticks, gone at the next frame.
    let mut delta = epaint::textures::TexturesDelta::default();
    delta.free.insert(id);
    r.update_textures(delta);
    assert_eq!(r.texture_count(), 1);
    r.update_textures(epaint::textures::TexturesDelta::default());
    assert_eq!(r.texture_count(), 0);
}

/// Regression (found when colour planes replaced barycentric weights): the rasterizer swaps two
/// vertices of a clockwise triangle to scan it, and handed the shader weights in the swapped
/// order, so a reversed triangle's second and third vertex colours were exchanged. egui emits
/// both windings; its feathered outlines came out shifted by a pixel.
#[test]
fn regression_additive_colours_add_and_saturate() {
    // egui's additive colours (alpha 0, from Color32::additive, from_additive_luminance: the
    // demo's Dancing Strings in dark mode) add to what is under them, as on a GPU. They used
    // to be clamped to valid premultiplied, which drew nothing.
    let size = Size::new(64, 48).unwrap();
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    r.set_frame(
        &[
            primitive(quad_mesh(0.0, 0.0, 32.0, 48.0, Color32::RED), screen()),
            primitive(quad_mesh(32.0, 0.0, 64.0, 48.0, Color32::WHITE), screen()),
            primitive(
                quad_mesh(16.0, 0.0, 48.0, 24.0, Color32::from_rgb_additive(0, 0, 255)),
                screen(),
            ),
            primitive(
                quad_mesh(
                    16.0,
                    24.0,
                    48.0,
                    48.0,
                    Color32::from_additive_luminance(100),
                ),
                screen(),
            ),
        ],
        1.0,
    );
    let mut words = vec![0u32; size.area()];
    r.paint_frame_xrgb(&mut words, size).unwrap();
    let at = |x: usize, y: usize| words[y * 64 + x];
    assert_eq!(at(20, 10), 0x00ff_00ff, "blue added to red");
    assert_eq!(at(40, 10), 0x00ff_ffff, "blue added to white saturates");
    assert_eq!(at(20, 30), 0x00ff_6464, "grey added to red");
    assert_eq!(at(8, 10), 0x00ff_0000, "red alone");
    for n in 1..=4 {
        let grid = Grid::new(n).unwrap();
        let mut c = Compositor::new(size, Settings::new(grid).with_background([0, 0, 0, 255]));
        for _ in 0..grid.phase_count() {
            c.tick(|t| r.paint_frame(t));
        }
        assert_eq!(differing(c.display().pixels(), &words), 0, "n = {n}");
    }
}

#[test]
fn regression_reversed_triangles_keep_their_vertex_colours() {
    let white = || {
        let texels = vec![
            Color32::WHITE,
            Color32::from_rgb(255, 0, 0),
            Color32::WHITE,
            Color32::WHITE,
        ];
        texture(texels, epaint::textures::TextureOptions::NEAREST)
    };
    let v = |x: f32, y: f32, c: Color32, u: f32| Vertex {
        pos: egui::pos2(x, y),
        uv: egui::pos2(u, 0.0),
        color: c,
    };
    let (red, blue) = (Color32::from_rgb(255, 0, 0), Color32::from_rgb(0, 0, 255));
    // Constant texture coordinates (the colour-plane path) and varying ones (barycentric).
    for u in [[0.1, 0.1, 0.1], [0.1, 0.2, 0.3]] {
        let corners = [
            v(0.0, 0.0, Color32::WHITE, u[0]),
            v(16.0, 0.0, red, u[1]),
            v(0.0, 16.0, blue, u[2]),
        ];
        let render = |order: [u32; 3]| {
            let mut r = EguiRasterizer::new();
            r.update_textures(white());
            let mesh = Mesh {
                indices: order.to_vec(),
                vertices: corners.to_vec(),
                texture_id: epaint::TextureId::Managed(0),
            };
            let prims = vec![primitive(mesh, egui::Rect::EVERYTHING)];
            let mut c = Compositor::new(Size::new(16, 16).unwrap(), Settings::new(Grid::FULL));
            c.tick(|t| r.paint_primitives(t, &prims, 1.0));
            RgbaImage::from_display(c.display())
        };
        let forward = render([0, 1, 2]);
        let reversed = render([0, 2, 1]);
        let c = diff::compare(&forward, &reversed).unwrap();
        assert!(c.is_identical(), "uv {u:?}: {c}");
        // Near the red corner the pixel is mostly red, near the blue one mostly blue.
        let [r, _, b, _] = forward.pixel(13, 1).unwrap();
        assert!(
            r > 150 && b < 60,
            "uv {u:?}: near red {:?}",
            forward.pixel(13, 1)
        );
        let [r, _, b, _] = forward.pixel(1, 13).unwrap();
        assert!(
            b > 150 && r < 60,
            "uv {u:?}: near blue {:?}",
            forward.pixel(1, 13)
        );
    }
}

#[test]
fn frame_damage_is_the_cells_that_changed_once_asked_for() {
    let size = Size::new(256, 192).unwrap();
    let whole = vec![frameless::PixelRect::of_size(size)];
    let clip = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(256.0, 192.0));
    // A red square, and a blue one that moves from cell (2, 1) to cell (3, 2) (60 px cells).
    let frame = |x: f32, y: f32| {
        vec![
            primitive(quad_mesh(4.0, 4.0, 40.0, 40.0, Color32::RED), clip),
            primitive(quad_mesh(x, y, x + 20.0, y + 20.0, Color32::BLUE), clip),
        ]
    };
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    // Never asked, nothing is worked out: the first answer is the whole display, and so is
    // the next (its frame was prepared before anyone asked).
    r.set_frame(&frame(140.0, 80.0), 1.0);
    r.set_frame(&frame(140.0, 80.0), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), whole);
    r.set_frame(&frame(140.0, 80.0), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), whole);
    // From then on, exact: the same frame again changes nothing.
    r.set_frame(&frame(140.0, 80.0), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), vec![]);
    // A move damages the cells the square left and the ones it entered (one pixel of slack),
    // nothing else.
    r.set_frame(&frame(200.0, 140.0), 1.0);
    // A damage cell is one of the compositor's tiles.
    let side = frameless::TILE_SIDE;
    let cell = |c: u32, row: u32| frameless::PixelRect::from_xywh(c * side, row * side, side, side);
    assert_eq!(r.frame_damage(size).to_vec(), vec![cell(2, 1), cell(3, 2)]);
    // A texture's new contents damage every cell that samples it.
    r.update_textures(texture(
        vec![Color32::GRAY; 4],
        epaint::textures::TextureOptions::LINEAR,
    ));
    r.set_frame(&frame(200.0, 140.0), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), vec![cell(0, 0), cell(3, 2)]);
}

#[test]
fn a_moved_mesh_damages_its_old_and_new_bounds_and_nothing_while_it_stays() {
    // One mesh of two squares at opposite corners of a box of 3 x 3 cells (60 px): moved by
    // whole pixels, its damage is every cell of the box where it was and where it is, the
    // middle cell that neither square touches included, without its keys being looked at;
    // kept where it is, nothing; changed, at least the cells it changed.
    let size = Size::new(256, 192).unwrap();
    let clip = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(256.0, 192.0));
    let frame = |dx: f32, colour: Color32| {
        let mut mesh = quad_mesh(10.0 + dx, 10.0, 30.0 + dx, 30.0, Color32::RED);
        mesh.append(quad_mesh(140.0 + dx, 130.0, 160.0 + dx, 150.0, colour));
        vec![primitive(mesh, clip)]
    };
    let side = frameless::TILE_SIDE;
    let cell = |c: u32, row: u32| frameless::PixelRect::from_xywh(c * side, row * side, side, side);
    let rows = |r: std::ops::Range<u32>, c: std::ops::Range<u32>| -> Vec<frameless::PixelRect> {
        r.flat_map(|row| c.clone().map(move |col| cell(col, row)))
            .map(|rect| rect.intersect(&frameless::PixelRect::of_size(size)))
            .collect()
    };
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    let _ = r.frame_damage(size);
    for _ in 0..3 {
        r.set_frame(&frame(0.0, Color32::BLUE), 1.0);
        let _ = r.frame_damage(size);
    }
    r.set_frame(&frame(0.0, Color32::BLUE), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), vec![]);
    for dx in [1.0, 2.0, 40.0] {
        r.set_frame(&frame(dx, Color32::BLUE), 1.0);
        assert_eq!(r.frame_stats().meshes_moved, 1, "moved by {dx}");
        let expected = match dx {
            // From x 9..161 to 10..162 (with a pixel of slack), then 11..163: columns 0 to 2.
            1.0 | 2.0 => rows(0..3, 0..3),
            // From 11..163 to 49..201: columns 0 to 3.
            _ => rows(0..3, 0..4),
        };
        assert_eq!(r.frame_damage(size).to_vec(), expected, "moved by {dx}");
    }
    r.set_frame(&frame(40.0, Color32::BLUE), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), vec![], "kept where it was");
    r.set_frame(&frame(40.0, Color32::BLUE), 1.0);
    assert_eq!(r.frame_damage(size).to_vec(), vec![], "kept again");
    // A square recoloured: its cell changes, and the cells of the box are worked out from the
    // keys again (a superset of what changed, as damage may be).
    r.set_frame(&frame(40.0, Color32::GREEN), 1.0);
    let damage = r.frame_damage(size).to_vec();
    assert!(damage.contains(&cell(3, 2)), "{damage:?}");
    r.set_frame(&frame(40.0, Color32::GREEN), 1.0);
    assert_eq!(
        r.frame_damage(size).to_vec(),
        vec![],
        "kept after the change"
    );
    // A mesh prepared before damage was first asked for, then moving: its bounds were never
    // worked out, so its cells are worked out from its keys, and from then on its bounds
    // damage (a regression: such a mesh once added no cells while it moved).
    let mut r = EguiRasterizer::new();
    r.update_textures(white_texture());
    r.set_frame(&frame(0.0, Color32::BLUE), 1.0);
    let _ = r.frame_damage(size);
    r.set_frame(&frame(1.0, Color32::BLUE), 1.0);
    let _ = r.frame_damage(size);
    for dx in [2.0, 3.0] {
        r.set_frame(&frame(dx, Color32::BLUE), 1.0);
        assert_eq!(
            r.frame_damage(size).to_vec(),
            rows(0..3, 0..3),
            "moved to {dx}"
        );
    }
}

#[test]
fn egui_damage_cells_are_the_compositors_tiles_at_every_grid() {
    // A changed cell damages exactly its own tile: the tick paints the cells the square left
    // and entered, and not a pixel more (with 64 px cells and 66 px tiles at n = 3, each
    // cell reached four tiles).
    let size = Size::new(400, 300).unwrap();
    let clip = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(400.0, 300.0));
    let frame = |x: f32| {
        vec![primitive(
            quad_mesh(x, 130.0, x + 20.0, 150.0, Color32::BLUE),
            clip,
        )]
    };
    for n in 1..=4 {
        let mut r = EguiRasterizer::new();
        r.update_textures(white_texture());
        let settings = Settings::new(Grid::new(n).unwrap()).with_damage_tracking(true);
        let mut c = Compositor::new(size, settings);
        let _ = r.frame_damage(size);
        for x in [130.0, 130.0, 130.0] {
            r.set_frame(&frame(x), 1.0);
            c.add_damage(&frameless::Damage::Rects(r.frame_damage(size).to_vec()));
            while !c.is_settled() {
                c.tick_with(&mut r);
            }
        }
        r.set_frame(&frame(250.0), 1.0);
        let damage = r.frame_damage(size).to_vec();
        assert_eq!(damage.len(), 2, "n = {n}: {damage:?}");
        c.add_damage(&frameless::Damage::Rects(damage.clone()));
        c.tick_with(&mut r);
        let mut painted: Vec<frameless::PixelRect> = c
            .last_plan()
            .regions()
            .iter()
            .map(|region| region.rect)
            .collect();
        painted.sort_by_key(|rect| (rect.y0, rect.x0));
        assert_eq!(
            painted, damage,
            "n = {n}: the tick paints other tiles than the cells"
        );
    }
}

/// A flat convex fill as egui emits one: a fan over the rim of an ellipse.
fn ellipse_mesh(cx: f32, cy: f32, rx: f32, ry: f32, colour: Color32) -> Mesh {
    let mut mesh = Mesh::default();
    for i in 0..24 {
        let a = i as f32 * std::f32::consts::TAU / 24.0;
        mesh.colored_vertex(egui::pos2(cx + rx * a.cos(), cy + ry * a.sin()), colour);
    }
    for i in 1..23 {
        mesh.add_triangle(0, i, i + 1);
    }
    mesh
}

/// A 2x2 texture `Managed(0)` whose texel (1, 1) is `corner`.
fn four_texels(corner: Color32) -> epaint::textures::TexturesDelta {
    texture(
        vec![Color32::WHITE, Color32::WHITE, Color32::WHITE, corner],
        epaint::textures::TextureOptions::NEAREST,
    )
}

/// Frames drawn by a rasterizer that reuses the last frame's meshes and by one that prepares
/// every mesh anew, with the same textures: the same pixels.
fn assert_reuse_changes_nothing(frames: &[(Vec<ClippedPrimitive>, f32, Option<Color32>)]) {
    let size = Size::new(96, 64).unwrap();
    let (mut reusing, mut fresh) = (EguiRasterizer::new(), EguiRasterizer::new());
    fresh.set_reuse(false);
    for r in [&mut reusing, &mut fresh] {
        r.update_textures(four_texels(Color32::RED));
    }
    for (k, (primitives, ppp, corner)) in frames.iter().enumerate() {
        let mut images = Vec::new();
        for r in [&mut reusing, &mut fresh] {
            if let Some(c) = corner {
                r.update_textures(four_texels(*c));
            }
            r.set_frame(primitives, *ppp);
            let mut pixels = vec![0x0010_2030u32; size.area()];
            r.paint_frame_xrgb(&mut pixels, size).unwrap();
            images.push(pixels);
        }
        assert_eq!(
            differing(&images[0], &images[1]),
            0,
            "frame {k}: reused meshes painted differently"
        );
    }
}

#[test]
fn reused_meshes_paint_what_preparing_them_anew_paints() {
    let clip = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(96.0, 64.0));
    let half = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(48.0, 64.0));
    // A window (opaque, large enough to hide what is under it) over its shadow.
    let shadow = primitive(
        ellipse_mesh(48.0, 32.0, 46.0, 31.0, Color32::from_black_alpha(90)),
        clip,
    );
    let window = primitive(
        ellipse_mesh(48.0, 32.0, 40.0, 26.0, Color32::DARK_GRAY),
        clip,
    );
    // A rectangle sampling texel (1, 1) alone: its colour is worked out when prepared.
    let mut textured = Mesh::default();
    let texel = egui::pos2(0.75, 0.75);
    textured.add_rect_with_uv(
        egui::Rect::from_min_max(egui::pos2(60.0, 8.0), egui::pos2(90.0, 40.0)),
        egui::Rect::from_min_max(texel, texel),
        Color32::WHITE,
    );
    let textured = primitive(textured, clip);
    let in_half = |p: &ClippedPrimitive| ClippedPrimitive {
        clip_rect: half,
        ..p.clone()
    };
    let all = vec![shadow.clone(), window.clone(), textured.clone()];
    assert_reuse_changes_nothing(&[
        (all.clone(), 1.0, None),
        // The same frame: everything reused.
        (all.clone(), 1.0, None),
        // The window that hid most of the shadow is gone: the reused shadow shows whole.
        (vec![shadow.clone(), textured.clone()], 1.0, None),
        // The window back on top; then the shadow over it (an order the cache must follow).
        (all.clone(), 1.0, None),
        (
            vec![window.clone(), shadow.clone(), textured.clone()],
            1.0,
            None,
        ),
        // The texture's texel changes: the same mesh must show its new colour.
        (all.clone(), 1.0, Some(Color32::BLUE)),
        // Another scale, then another clip for the same meshes.
        (all.clone(), 1.5, None),
        (
            vec![in_half(&shadow), window.clone(), in_half(&textured)],
            1.5,
            None,
        ),
        // The same mesh twice in one frame.
        (
            vec![textured.clone(), textured.clone(), shadow.clone()],
            1.0,
            None,
        ),
        (vec![], 1.0, None),
        (all, 1.0, None),
    ]);
}

#[test]
fn the_reused_demo_paints_every_frame_as_a_fresh_preparation_would() {
    // egui's demo with the pointer pressed and moved: most meshes come again.
    let size = Size::new(800, 500).unwrap();
    let (mut reusing, mut fresh) = (EguiRasterizer::new(), EguiRasterizer::new());
    fresh.set_reuse(false);
    let ctx = egui::Context::default();
    let mut demo = egui_demo_lib::DemoWindows::default();
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 500.0));
    let mut reused_frames = 0;
    for frame in 0..24 {
        // A press on the first window's title bar (where egui put it), then a drag.
        let grab = egui::pos2(420.0, 40.0);
        let at = grab + egui::vec2(6.0 * frame.max(8) as f32 - 48.0, 0.0);
        let mut events = vec![egui::Event::PointerMoved(at)];
        if frame == 8 {
            events.push(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed: true,
                modifiers: egui::Modifiers::NONE,
            });
        }
        let input = egui::RawInput {
            screen_rect: Some(screen),
            time: Some(f64::from(frame) * 0.25),
            events,
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| demo.ui(ui));
        let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
        let mut images = Vec::new();
        for r in [&mut reusing, &mut fresh] {
            r.update_textures(output.textures_delta.clone());
            r.set_frame(&primitives, output.pixels_per_point);
            let mut pixels = vec![0u32; size.area()];
            r.paint_frame_xrgb(&mut pixels, size).unwrap();
            images.push(pixels);
        }
        assert_eq!(differing(&images[0], &images[1]), 0, "frame {frame}");
        let (reused, meshes) = {
            let s = reusing.frame_stats();
            (s.meshes_reused, s.meshes)
        };
        let fresh_stats = fresh.frame_stats();
        assert_eq!((fresh_stats.meshes_reused, fresh_stats.meshes), (0, meshes));
        reused_frames += usize::from(reused > 0);
        // Every mesh but at most one (one that changes) is kept.
        if frame > 9 {
            assert!(
                reused + 1 >= meshes,
                "frame {frame}: {reused} of {meshes} kept"
            );
        }
    }
    assert!(
        reused_frames > 12,
        "meshes were reused in only {reused_frames} frames"
    );
}
