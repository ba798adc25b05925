//! Every core, the same bytes: with the `parallel` feature the egui rasterizer paints bands of
//! rows on every thread of rayon's pool, and the displays are byte-identical with 1, 2, 3 and
//! 8 threads, for egui's demo, a dragged demo with damage, every variant and random meshes.
#![cfg(all(feature = "parallel", feature = "egui", feature = "scenes"))]

use egui::epaint::{ClippedPrimitive, Primitive};
use frameless::testing::scenes::{self, Scene};
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::{Compositor, DisplayImage, EguiRasterizer, Grid, Settings, Size, Variant};
use proptest::prelude::*;

use crate::egui_scene;

use crate::support;

const THREADS: [usize; 4] = [1, 2, 3, 8];

fn in_pool<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(work)
}

/// The displays after each of `ticks` ticks of `scene` under `settings`, and what was
/// presented into a window buffer one present behind.
fn run(
    scene: &mut dyn Scene,
    size: Size,
    settings: Settings,
    ticks: u32,
) -> Vec<(DisplayImage, Vec<u32>)> {
    let mut c = Compositor::new(size, settings.with_background(scene.background()));
    let mut buffer = vec![0u32; size.area()];
    (0..ticks)
        .map(|k| {
            scenes::tick(&mut c, scene);
            c.present_into(&mut buffer, u8::from(k > 0)).unwrap();
            assert_eq!(buffer, c.display().window_words(), "tick {k}: presented");
            (c.display().clone(), buffer.clone())
        })
        .collect()
}

fn variants() -> [Variant; 5] {
    let hole = Hole {
        centre: (300.0, 200.0),
        radius: 90.0,
        mode: HoleMode::Paper,
        seed: 3,
    };
    [
        Variant::Regular,
        Variant::Random { seed: 11 },
        Variant::Semi {
            filter: TemporalFilter::Ramp,
        },
        Variant::Hole(hole),
        Variant::Hole(Hole {
            mode: HoleMode::Crisp,
            ..hole
        }),
    ]
}

#[test]
fn the_egui_demo_is_the_same_at_every_thread_count_in_every_variant() {
    let size = Size::new(640, 400).unwrap();
    for n in 1..=3 {
        for variant in variants() {
            if n == 1 && variant != Variant::Regular {
                continue;
            }
            let settings = Settings::new(Grid::new(n).unwrap()).with_variant(variant);
            let want = in_pool(1, || {
                let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Demo);
                run(&mut demo, size, settings, 6)
            });
            for threads in THREADS {
                let got = in_pool(threads, || {
                    let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Demo);
                    run(&mut demo, size, settings, 6)
                });
                assert!(got == want, "n = {n}, {variant:?}, {threads} threads");
            }
        }
    }
}

#[test]
fn a_dragged_demo_with_damage_is_the_same_at_every_thread_count() {
    let size = Size::new(1280, 720).unwrap();
    let settings = Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true);
    // Only the damaged tiles' phases are painted, and only what changed is presented.
    let drag = || {
        let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Drag);
        run(&mut demo, size, settings, 24)
    };
    let want = in_pool(1, drag);
    for threads in THREADS {
        assert!(in_pool(threads, drag) == want, "{threads} threads");
    }
}

/// A random mesh of flat and vertex-coloured triangles, some translucent.
fn random_mesh(seed: u64, count: usize, w: f32, h: f32) -> Vec<ClippedPrimitive> {
    let mut rng = support::Lcg(seed);
    let mut next = || rng.unit();
    let mut mesh = egui::Mesh::default();
    for _ in 0..count {
        let base = mesh.vertices.len() as u32;
        for _ in 0..3 {
            let colour = egui::Color32::from_rgba_unmultiplied(
                (next() * 255.0) as u8,
                (next() * 255.0) as u8,
                (next() * 255.0) as u8,
                (next() * 255.0) as u8,
            );
            let pos = egui::pos2(next() * w * 1.2 - w * 0.1, next() * h * 1.2 - h * 0.1);
            mesh.colored_vertex(pos, colour);
        }
        mesh.add_triangle(base, base + 1, base + 2);
    }
    vec![ClippedPrimitive {
        clip_rect: egui::Rect::EVERYTHING,
        primitive: Primitive::Mesh(mesh),
    }]
}

/// A rasterizer with egui's font texture (the white texel that untextured meshes sample).
fn rasterizer() -> EguiRasterizer {
    let ctx = egui::Context::default();
    let mut r = EguiRasterizer::new();
    let output = ctx.run_ui(egui::RawInput::default(), |_| {});
    r.update_textures(output.textures_delta);
    r
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random meshes on any display, at every grid, give the same phases and the same
    /// full-resolution frame at every thread count.
    #[test]
    fn random_meshes_are_the_same_at_every_thread_count(
        seed in any::<u64>(),
        count in 1usize..40,
        w in 1u32..300,
        h in 1u32..260,
        n in 1u32..=4,
    ) {
        let size = Size::new(w, h).unwrap();
        let primitives = random_mesh(seed, count, w as f32, h as f32);
        let render = || {
            let mut r = rasterizer();
            r.set_frame(&primitives, 1.0);
            let mut c = Compositor::new(size, Settings::new(Grid::new(n).unwrap()));
            let displays: Vec<DisplayImage> = (0..n * n)
                .map(|_| {
                    c.tick_with(&mut r);
                    c.display().clone()
                })
                .collect();
            let mut words = vec![0u32; size.area()];
            r.paint_frame_xrgb(&mut words, size).unwrap();
            // Over a background, from whatever the buffer held: the same as cleared first.
            let mut over = vec![0xdead_beef_u32; size.area()];
            r.paint_frame_xrgb_over(&mut over, size, [0, 0, 0, 255]).unwrap();
            prop_assert!(over == words, "over a background, not what clearing first gives");
            Ok((displays, words))
        };
        let want = in_pool(1, render)?;
        for threads in [2, 3, 8] {
            prop_assert!(in_pool(threads, render)? == want, "{} threads", threads);
        }
    }
}

/// The drag scene's recordings, with their damage found automatically: a shared painter
/// paints the damaged tiles (and refinement's bands) at once, one phase image a thread.
fn recorded_drag(size: Size, settings: Settings, ticks: u32, shared: bool) -> Vec<DisplayImage> {
    let mut scene = scenes::builtin("drag", scenes::SceneOptions::default()).unwrap();
    let mut c = Compositor::new(size, settings.with_background(scene.background()));
    (0..ticks)
        .map(|k| {
            let time = if k < 30 { f64::from(k) } else { 30.0 };
            let recording = scene.record(size, time).unwrap();
            if shared {
                c.tick_recording(&recording);
            } else {
                c.damage_recording(&recording);
                c.tick(|t| recording.play(&mut t.canvas()));
            }
            c.display().clone()
        })
        .collect()
}

#[test]
fn a_shared_tiny_skia_painter_shows_what_the_serial_one_shows_at_every_thread_count() {
    let size = Size::new(700, 420).unwrap();
    for n in [2, 3] {
        for variant in [Variant::Regular, Variant::Random { seed: 5 }] {
            let settings = Settings::new(Grid::new(n).unwrap())
                .with_variant(variant)
                .with_damage_tracking(true);
            // Moving for 30 ticks, then still: refined in bands.
            let want = in_pool(1, || recorded_drag(size, settings, 60, false));
            for threads in THREADS {
                let got = in_pool(threads, || recorded_drag(size, settings, 60, true));
                assert!(got == want, "n = {n}, {variant:?}, {threads} threads");
            }
        }
    }
}

#[test]
fn a_pixel_budget_gives_the_same_bytes_at_every_thread_count() {
    // The budget's choices are counted, not timed: the same tiles at full resolution on any
    // pool, for egui's dragged demo and a tiny-skia scene painted by a shared painter.
    let size = Size::new(640, 400).unwrap();
    let settings = Settings::new(Grid::N2)
        .with_damage_tracking(true)
        .with_budget(frameless::Budget::Pixels(size.area() as u64 / 3));
    let egui = || {
        let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Drag);
        run(&mut demo, size, settings, 16)
    };
    let drag = || {
        let mut scene = scenes::builtin("drag", scenes::SceneOptions::default()).unwrap();
        run(scene.as_mut(), size, settings, 16)
    };
    let (want_egui, want_drag) = (in_pool(1, egui), in_pool(1, drag));
    // The budget took tiles: without it the drag shows otherwise.
    let plain = {
        let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Drag);
        run(&mut demo, size, settings.without_budget(), 16)
    };
    assert!(plain != want_egui, "the budget changed nothing");
    for threads in THREADS {
        assert!(
            in_pool(threads, egui) == want_egui,
            "egui, {threads} threads"
        );
        assert!(
            in_pool(threads, drag) == want_drag,
            "drag, {threads} threads"
        );
    }
}

/// Ticks of the recorded drag on the current thread's pool with a shared painter, inside
/// `on_calling_thread` if asked: how many threads painted, and the displays.
fn shared_drag_ticks(calling_thread_only: bool) -> (usize, Vec<DisplayImage>) {
    let size = Size::new(700, 420).unwrap();
    let settings = Settings::new(Grid::N2).with_damage_tracking(true);
    let mut scene = scenes::builtin("drag", scenes::SceneOptions::default()).unwrap();
    let mut c = Compositor::new(size, settings.with_background(scene.background()));
    let threads = std::sync::Mutex::new(std::collections::HashSet::new());
    let mut displays = Vec::new();
    for k in 0..40 {
        let recording = scene.record(size, f64::from(k.min(20))).unwrap();
        let mut tick = || {
            c.damage_recording(&recording);
            c.tick_shared(|t| {
                threads.lock().unwrap().insert(std::thread::current().id());
                // Slow enough that the pool's other thread, however late it wakes (other
                // tests share the cores), takes some region while this one paints.
                std::thread::sleep(std::time::Duration::from_millis(3));
                recording.play(&mut t.canvas());
            })
        };
        if calling_thread_only {
            frameless::on_calling_thread(tick);
        } else {
            tick();
        }
        displays.push(c.display().clone());
    }
    (threads.into_inner().unwrap().len(), displays)
}

#[test]
fn on_the_calling_thread_every_region_is_painted_there_and_the_bytes_are_the_same() {
    // A shared painter on a pool of two paints the tick's regions on both threads; inside
    // `on_calling_thread` on the calling thread alone, and the displays are the same.
    let (on_pool, want) = in_pool(2, || shared_drag_ticks(false));
    let (alone, got) = in_pool(2, || shared_drag_ticks(true));
    assert_eq!(on_pool, 2, "the pool painted on both of its threads");
    assert_eq!(alone, 1, "on the calling thread only");
    assert!(got == want, "the same displays");
    // The flag is put back when the closure panics: the same thread then uses the pool.
    let after = in_pool(2, || {
        let caught = std::panic::catch_unwind(|| frameless::on_calling_thread(|| panic!("inside")));
        assert!(caught.is_err());
        shared_drag_ticks(false).0
    });
    assert_eq!(after, 2, "back on the pool after a panic");
}
