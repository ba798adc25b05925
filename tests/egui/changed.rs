//! A mesh that comes again with a part changed (a label's text in a window, a slider moved)
//! keeps what was made of the rest: the image is byte for byte what preparing it anew gives,
//! for egui's demo with a counter ticking in one of its windows, at every scale and in every
//! index order.
#![cfg(feature = "egui")]

use egui::epaint::ClippedPrimitive;
use frameless::{EguiRasterizer, Size};

use super::moved::{displays, reordered};

/// egui's demo windows at `ppp`, with a window of its own that shows `count` in the middle
/// of other widgets (text before and after it in the same mesh) and a slider at `count`.
fn frames(
    size: Size,
    ppp: f32,
    counts: &[u32],
    r: &mut [&mut EguiRasterizer],
) -> Vec<Vec<ClippedPrimitive>> {
    let ctx = egui::Context::default();
    ctx.set_pixels_per_point(ppp);
    let mut demo = egui_demo_lib::DemoWindows::default();
    let mut out = Vec::new();
    for (pass, &count) in std::iter::repeat_n(&0, 8).chain(counts).enumerate() {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(size.width() as f32 / ppp, size.height() as f32 / ppp),
            )),
            time: Some(pass as f64 * 0.25),
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| {
            demo.ui(ui);
            egui::Window::new("Counter")
                .default_pos([40.0, 60.0])
                .show(ui.ctx(), |ui| {
                    ui.label("Frames drawn so far:");
                    ui.heading(format!("{count} frames, {} to go", 1000 - count));
                    let mut v = count as f32;
                    ui.add(egui::Slider::new(&mut v, 0.0..=40.0).text("count"));
                    ui.label("A line after the counter, the same every frame.");
                });
        });
        for r in r.iter_mut() {
            r.update_textures(output.textures_delta.clone());
        }
        if pass >= 8 {
            out.push(ctx.tessellate(output.shapes, output.pixels_per_point));
        }
    }
    out
}

#[test]
fn a_counter_ticking_in_a_window_keeps_the_rest_of_its_mesh_and_shows_the_same_bytes() {
    let size = Size::new(480, 320).unwrap();
    let counts = [7, 8, 9, 10, 99, 100, 3, 3, 25];
    for ppp in [1.0, 1.25, 1.5, 2.0] {
        let (mut reusing, mut fresh) = (EguiRasterizer::new(), EguiRasterizer::new());
        fresh.set_reuse(false);
        let frames = frames(size, ppp, &counts, &mut [&mut reusing, &mut fresh]);
        for (turns, flip) in [(0, false), (1, true)] {
            let mut in_part = 0;
            for (k, frame) in frames.iter().enumerate() {
                let frame = reordered(frame, turns, flip);
                reusing.set_frame(&frame, ppp);
                in_part += reusing.frame_stats().meshes_in_part;
                fresh.set_frame(&frame, ppp);
                for n in [1, 2] {
                    let (got, want) = (
                        displays(&mut reusing, size, n),
                        displays(&mut fresh, size, n),
                    );
                    for (t, (g, w)) in got.iter().zip(&want).enumerate() {
                        assert!(
                            g == w,
                            "ppp {ppp}, order {turns}/{flip}, frame {k}, n = {n}, tick {t}"
                        );
                    }
                }
                // The damage found is the same too.
                assert_eq!(
                    reusing.frame_damage(size).to_vec(),
                    fresh.frame_damage(size).to_vec(),
                    "ppp {ppp}, frame {k}"
                );
            }
            // Each new count changes the counter window's mesh in part (the frames with the
            // same count as the one before change nothing).
            assert!(
                in_part >= counts.len() - 2,
                "ppp {ppp}: {in_part} meshes prepared in part"
            );
        }
    }
}
