//! The paper's variants (section 5): the locally randomized grid, the semi-transparent grid
//! and the centroid bleeding hole, with their guarantees checked without goldens.
#![cfg(all(feature = "scenes", feature = "egui"))]

use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::{Compositor, DisplayImage, Grid, PhaseTarget, Settings, Size, Variant};

use crate::egui_scene;
use crate::support::long;

fn settings(n: u32, variant: Variant) -> Settings {
    Settings::new(Grid::new(n).unwrap()).with_variant(variant)
}

/// A colour unique to tick `k`, as premultiplied RGBA and as the display's `0x00RRGGBB`.
fn tick_colour(k: u32) -> ([u8; 4], u32) {
    // Wrapping, as a release build computes it (a debug build overflowed from tick 19 on).
    let (r, g, b) = (
        (10 + 13 * k) as u8,
        200u32.wrapping_sub(7 * k) as u8,
        (3 * k) as u8,
    );
    ([r, g, b, 255], u32::from_be_bytes([0, r, g, b]))
}

fn flood(t: &mut PhaseTarget, rgba: [u8; 4]) {
    for px in t.data_mut().chunks_exact_mut(4) {
        px.copy_from_slice(&rgba);
    }
}

#[test]
fn the_randomized_grid_writes_every_pixel_once_per_cycle() {
    for (w, h) in [(1, 1), (3, 5), (1921, 1081), (64, 48)] {
        let size = Size::new(w, h).unwrap();
        for n in 1..=4 {
            for seed in [0, 1, 99, u64::MAX] {
                let mut c = Compositor::new(size, settings(n, Variant::Random { seed }));
                c.tick(|t| flood(t, [0, 0, 0, 255])); // the first tick fills every block
                let count = n * n;
                for k in 1..=count {
                    c.tick(|t| flood(t, tick_colour(k).0));
                }
                // Every pixel shows one of the cycle's ticks, and within each whole block each
                // tick exactly once.
                let d = c.display();
                for by in 0..h / n {
                    for bx in 0..w / n {
                        let mut seen: Vec<u32> = (0..n * n)
                            .map(|i| d.pixel(bx * n + i % n, by * n + i / n).unwrap())
                            .collect();
                        seen.sort();
                        let mut want: Vec<u32> = (1..=count).map(|k| tick_colour(k).1).collect();
                        want.sort();
                        assert_eq!(seen, want, "{w}x{h} n={n} seed {seed} block ({bx},{by})");
                    }
                }
                if w * h > 100_000 {
                    break; // one seed is enough at 1921x1081
                }
            }
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_display_and_another_seed_another() {
    let size = Size::new(96, 64).unwrap();
    let run = |seed| {
        let mut scene = scenes::builtin("drag", SceneOptions::default()).unwrap();
        let mut c = Compositor::new(size, settings(2, Variant::Random { seed }));
        for _ in 0..9 {
            scenes::tick(&mut c, scene.as_mut());
        }
        c.display().clone()
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

/// Settles a tracked compositor on a still `scene` and returns its display.
fn settled(scene: &mut dyn Scene, size: Size, s: Settings) -> DisplayImage {
    let mut c = Compositor::new(size, s.with_damage_tracking(true));
    let mut ticks = 0;
    while !c.is_settled() {
        scenes::tick(&mut c, scene);
        ticks += 1;
        assert!(ticks < 200);
    }
    c.display().clone()
}

#[test]
fn the_egui_demo_converges_exactly_under_the_randomized_grid_with_no_refinement() {
    // The egui rasterizer samples each block's own pixel for the phase: after n^2 ticks the
    // display is full redraw byte for byte, with no refining tick, at any size and seed.
    let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Demo);
    let bg = demo.background();
    for (w, h) in [(640, 400), (643, 401)] {
        let size = Size::new(w, h).unwrap();
        let full = scenes::reference(
            &mut demo,
            size,
            Settings::default().with_background(bg),
            0.0,
        );
        for n in 2..=4 {
            for seed in [1, 99] {
                let s = settings(n, Variant::Random { seed }).with_background(bg);
                let mut plain = Compositor::new(size, s);
                for _ in 0..n * n {
                    scenes::tick(&mut plain, &mut demo);
                }
                assert!(plain.display() == &full, "{w}x{h}, n = {n}, seed {seed}");
                let mut tracked = Compositor::new(size, s.with_damage_tracking(true));
                let mut ticks = 0;
                while !tracked.is_settled() {
                    let report = scenes::tick(&mut tracked, &mut demo);
                    assert!(!report.refined, "{w}x{h}, n = {n}, seed {seed}: refined");
                    ticks += 1;
                }
                assert_eq!(ticks, n * n);
                assert!(tracked.display() == &full, "{w}x{h}, n = {n}, seed {seed}");
            }
        }
    }
}

#[test]
fn the_egui_demo_scattered_under_the_randomized_grid_needs_refining_and_then_is_exact() {
    // The paper's way (`set_exact_random_grid(false)`): the regular phase is sampled and
    // the resolve scatters it, so after n^2 ticks each pixel shows a sample from its block,
    // not its own; damage tracking refines it to full redraw byte for byte.
    let size = Size::new(640, 400).unwrap();
    let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Demo).scattering_random_grid();
    let bg = demo.background();
    let full = scenes::reference(
        &mut demo,
        size,
        Settings::default().with_background(bg),
        0.0,
    );
    for n in [2, 4] {
        let s = settings(n, Variant::Random { seed: 7 }).with_background(bg);
        let mut plain = Compositor::new(size, s);
        for _ in 0..n * n {
            scenes::tick(&mut plain, &mut demo);
        }
        let wrong = crate::support::differing(plain.display().pixels(), full.pixels());
        assert!(
            wrong > 1000,
            "n = {n}: only {wrong} pixels off before refining"
        );
        let mut tracked = Compositor::new(size, s.with_damage_tracking(true));
        let mut refined = false;
        while !tracked.is_settled() {
            refined |= scenes::tick(&mut tracked, &mut demo).refined;
        }
        assert!(refined, "n = {n}: settled without refining");
        assert!(tracked.display() == &full, "n = {n}");
    }
}

#[test]
fn every_variant_refines_to_full_redraw_bit_for_bit_egui_and_tiny_skia() {
    let size = Size::new(640, 400).unwrap();
    let hole = Hole {
        centre: (300.0, 200.0),
        radius: 90.0,
        mode: HoleMode::Paper,
        seed: 3,
    };
    let variants = [
        Variant::Random { seed: 11 },
        Variant::Semi {
            filter: TemporalFilter::Ramp,
        },
        Variant::Semi {
            filter: TemporalFilter::Gentle,
        },
        Variant::Hole(hole),
        Variant::Hole(Hole {
            mode: HoleMode::Crisp,
            ..hole
        }),
    ];
    let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Demo);
    let mut still = scenes::builtin("still", SceneOptions::default()).unwrap();
    for scene in [&mut demo as &mut dyn Scene, still.as_mut()] {
        let bg = scene.background();
        let full = scenes::reference(scene, size, Settings::default().with_background(bg), 0.0);
        for n in 2..=4 {
            for v in variants {
                let got = settled(scene, size, settings(n, v).with_background(bg));
                assert!(got == full, "n = {n}, {v:?}: not full redraw");
            }
        }
    }
}

#[test]
fn the_semi_transparent_grid_settles_into_an_exact_cycle() {
    // A still scene: displays repeat with period n^2, bit for bit, for 10,000 ticks at n = 2
    // and 2,000 at n = 3 and 4 (ten times as many under FRAMELESS_LONG=1). The display and
    // the phase are all the state a tick reads, so a period that repeats once repeats forever;
    // the long run is there to catch state that is not supposed to exist.
    let size = Size::new(24, 18).unwrap();
    for n in 2..=4 {
        for filter in [TemporalFilter::Ramp, TemporalFilter::Gentle] {
            let mut scene = scenes::builtin("still", SceneOptions::default()).unwrap();
            let mut c = Compositor::new(
                size,
                settings(n, Variant::Semi { filter }).with_background(scene.background()),
            );
            let period = (n * n) as usize;
            for _ in 0..2 * period {
                c.tick(|t| scene.paint(t, 0.0));
            }
            let cycle: Vec<DisplayImage> = (0..period)
                .map(|_| {
                    c.tick(|t| scene.paint(t, 0.0));
                    c.display().clone()
                })
                .collect();
            let ticks = if n == 2 { 10_000 } else { 2_000 } * if long() { 10 } else { 1 };
            for k in 0..ticks {
                c.tick(|t| scene.paint(t, 0.0));
                assert!(
                    c.display() == &cycle[k % period],
                    "n = {n}, {filter:?}: drifted at tick {k}"
                );
            }
        }
    }
}

#[test]
fn a_uniform_region_keeps_its_exact_colour_under_every_filter_and_box_is_the_plain_grid() {
    let size = Size::new(40, 30).unwrap();
    for n in 1..=4 {
        for filter in [
            TemporalFilter::Box,
            TemporalFilter::Ramp,
            TemporalFilter::Gentle,
        ] {
            let mut c = Compositor::new(size, settings(n, Variant::Semi { filter }));
            for _ in 0..3 * n * n {
                c.tick(|t| flood(t, [77, 140, 201, 255]));
            }
            assert!(
                c.display().pixels().iter().all(|&p| p == 0x004d_8cc9),
                "n = {n} {filter:?}"
            );
        }
        // box is the plain grid, tick for tick, on a moving scene.
        let mut scene = scenes::builtin("drag", SceneOptions::default()).unwrap();
        let bg = scene.background();
        let mut plain = Compositor::new(size, settings(n, Variant::Regular).with_background(bg));
        let mut boxed = Compositor::new(
            size,
            settings(
                n,
                Variant::Semi {
                    filter: TemporalFilter::Box,
                },
            )
            .with_background(bg),
        );
        for tick in 0..20 {
            scenes::tick(&mut plain, scene.as_mut());
            scenes::tick(&mut boxed, scene.as_mut());
            assert_eq!(plain.display(), boxed.display(), "n = {n}, tick {tick}");
        }
    }
}

#[test]
fn the_bleeding_hole_writes_every_pixel_inside_every_tick_and_its_border_is_seeded() {
    let size = Size::new(120, 90).unwrap();
    for n in 2..=4 {
        let hole = Hole {
            centre: (60.0, 45.0),
            radius: 20.0,
            mode: HoleMode::Paper,
            seed: 9,
        };
        let mut c = Compositor::new(size, settings(n, Variant::Hole(hole)));
        c.tick(|t| flood(t, [0, 0, 0, 255]));
        let mut previous = c.display().clone();
        for k in 1..=2 * n * n {
            let (rgba, xrgb) = tick_colour(k);
            c.tick(|t| flood(t, rgba));
            let d = c.display();
            for y in 0..90 {
                for x in 0..120 {
                    let (dx, dy) = (x as f32 + 0.5 - 60.0, y as f32 + 0.5 - 45.0);
                    let p = d.pixel(x, y).unwrap();
                    if (dx * dx + dy * dy).sqrt() < 20.0 - 2.0 * n as f32 {
                        assert_eq!(
                            p, xrgb,
                            "n = {n}: ({x},{y}) inside was not written at tick {k}"
                        );
                    } else if (dx * dx + dy * dy).sqrt() > 20.0 + 25.0 {
                        // Outside the border: the plain grid, one pixel per block.
                        let phase_pixel = (x % n, y % n)
                            == (c.last_plan().phase().dx(), c.last_plan().phase().dy());
                        let want = if phase_pixel {
                            xrgb
                        } else {
                            previous.pixel(x, y).unwrap()
                        };
                        assert_eq!(p, want, "n = {n}: ({x},{y}) outside at tick {k}");
                    }
                }
            }
            previous = d.clone();
        }
    }
    // The border's diffusion is the same for the same seed, and differs for another.
    let run = |seed| {
        let hole = Hole {
            centre: (60.0, 45.0),
            radius: 20.0,
            mode: HoleMode::Paper,
            seed,
        };
        let mut c = Compositor::new(size, settings(2, Variant::Hole(hole)));
        for k in 0..6 {
            c.tick(|t| flood(t, tick_colour(k).0));
        }
        c.display().clone()
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1), run(2));
}

#[test]
fn switching_variants_mid_run_shows_only_old_pixels_or_new_samples() {
    // Every pixel that changes in a tick lies, channel by channel, between its old value and
    // the colour painted this tick (a sample overwrites; the semi grid blends toward it).
    let size = Size::new(50, 40).unwrap();
    let hole = Hole {
        centre: (25.0, 20.0),
        radius: 10.0,
        mode: HoleMode::Paper,
        seed: 1,
    };
    let variants = [
        Variant::Regular,
        Variant::Random { seed: 4 },
        Variant::Semi {
            filter: TemporalFilter::Ramp,
        },
        Variant::Hole(hole),
        Variant::Semi {
            filter: TemporalFilter::Gentle,
        },
        Variant::Random { seed: 5 },
        Variant::Hole(Hole {
            mode: HoleMode::Crisp,
            ..hole
        }),
    ];
    for n in 2..=4 {
        let mut c = Compositor::new(size, settings(n, Variant::Regular));
        for k in 0..40u32 {
            c.set_variant(variants[k as usize % variants.len()]);
            let before = c.display().clone();
            let (rgba, xrgb) = tick_colour(k % 16);
            c.tick(|t| flood(t, rgba));
            for (i, (&new, &old)) in c.display().pixels().iter().zip(before.pixels()).enumerate() {
                for shift in [0, 8, 16] {
                    let (o, s, v) = (
                        (old >> shift) & 0xff,
                        (xrgb >> shift) & 0xff,
                        (new >> shift) & 0xff,
                    );
                    assert!(
                        (o.min(s)..=o.max(s)).contains(&v),
                        "n = {n}, tick {k}, pixel {i}: {new:06x} is neither {old:06x} nor toward {xrgb:06x}"
                    );
                }
            }
        }
    }
}
