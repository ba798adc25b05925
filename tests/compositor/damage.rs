//! Damage tracking and refinement: only what changed is painted, a still display becomes
//! exactly full redraw for every painter, and then costs nothing at all.
#![cfg(all(feature = "scenes", feature = "egui"))]

use frameless::stages::Treatment;
use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::{Compositor, DisplayImage, Grid, PixelRect, Settings, Size};

use crate::svg;

use crate::egui_scene;

use crate::support;

use support::SplitMix64 as Rng;

fn tracked(size: Size, n: u32, background: [u8; 4]) -> Compositor {
    let settings = Settings::new(Grid::new(n).unwrap())
        .with_background(background)
        .with_damage_tracking(true);
    Compositor::new(size, settings)
}

fn reference(scene: &mut dyn Scene, size: Size, background: [u8; 4]) -> DisplayImage {
    scenes::reference(
        scene,
        size,
        Settings::default().with_background(background),
        0.0,
    )
}

/// Random damage for `ticks` ticks (the scene stays still), then ticks until settled; returns
/// the display and how many ticks settling took.
fn settle_after_random_damage(scene: &mut dyn Scene, c: &mut Compositor, seed: u64) -> u64 {
    let size = c.size();
    let mut rng = Rng(seed);
    for _ in 0..rng.below(12) {
        for _ in 0..rng.below(3) {
            let (x, y) = (rng.below(size.width()), rng.below(size.height()));
            let rect = PixelRect::from_xywh(x, y, rng.below(200) + 1, rng.below(120) + 1);
            c.damage(rect);
        }
        c.tick(|t| scene.paint(t, 0.0));
    }
    let mut ticks = 0;
    while !c.is_settled() {
        let report = c.tick(|t| scene.paint(t, 0.0));
        assert!(
            report.painted_pixels <= size.area() as u64,
            "a tick cost more than a full redraw"
        );
        ticks += 1;
        assert!(ticks < 200, "never settled");
    }
    ticks
}

fn assert_exact(scene: &mut dyn Scene, name: &str, size: Size, background: [u8; 4]) {
    let full = reference(scene, size, background);
    for n in 2..=4 {
        for seed in 0..3 {
            let mut c = tracked(size, n, background);
            settle_after_random_damage(scene, &mut c, seed);
            let off = crate::support::differing(c.display().pixels(), full.pixels());
            assert_eq!(
                off, 0,
                "{name}, n = {n}, seed {seed}: {off} pixels differ from full redraw"
            );
        }
    }
}

#[test]
fn refined_still_displays_equal_full_redraw_bit_for_bit() {
    let size = Size::new(320, 200).unwrap();
    // The anti-aliased `still` scene: converged without refinement it is only 26.6 dB.
    let mut still = scenes::builtin("still", SceneOptions::default()).unwrap();
    let background = still.background();
    assert_exact(still.as_mut(), "still", size, background);
    // An anti-aliased SVG with a full-window background (the light ring of the plain method).
    let doc = br##"<svg xmlns="http://www.w3.org/2000/svg" width="320" height="200">
        <rect width="320" height="200" fill="#204060"/>
        <circle cx="160" cy="100" r="70" fill="#e0a030" stroke="#fff" stroke-width="1.5"/>
        <text x="20" y="40" font-size="18" fill="#fff">frameless</text></svg>"##;
    let mut svg = svg::SvgScene::from_data(doc, (0.0, 0.0), true).unwrap();
    let background = svg.background();
    assert_exact(&mut svg, "svg", size, background);
}

#[test]
fn the_egui_demo_converges_exactly_with_damage_and_needs_no_refinement() {
    let size = Size::new(960, 600).unwrap();
    let mut demo = egui_scene::EguiScene::new(egui_scene::EguiUi::Demo);
    let background = demo.background();
    assert_exact(&mut demo, "egui-demo", size, background);
    // Ticked as the exact painter it is, it converges with no refinement at all.
    let full = reference(&mut demo, size, background);
    for n in 2..=4 {
        let mut c = tracked(size, n, background);
        let mut ticks = 0;
        while !c.is_settled() {
            let report = scenes::tick(&mut c, &mut demo);
            assert!(!report.refined, "n = {n}: refined exact content");
            ticks += 1;
        }
        assert_eq!(ticks, n * n, "n = {n}: settled after its n^2 phases");
        assert_eq!(c.display(), &full, "n = {n}");
    }
}

#[test]
fn egui_s_dragged_demo_at_n_1_with_damage_shows_full_redraw_s_bytes_on_every_tick() {
    // At n = 1 the rasterizer paints the damaged tiles straight into the display; every tick
    // shows what repainting the whole display shows, while painting less of it.
    let size = Size::new(1280, 800).unwrap();
    let (mut damaged, mut whole) = (
        egui_scene::EguiScene::new(egui_scene::EguiUi::Drag),
        egui_scene::EguiScene::new(egui_scene::EguiUi::Drag),
    );
    let background = damaged.background();
    let mut tracked = tracked(size, 1, background);
    let mut full = Compositor::new(size, Settings::new(Grid::FULL).with_background(background));
    let mut painted_less = 0;
    for tick in 0..30 {
        let report = damaged.tick_straight(&mut tracked);
        scenes::tick(&mut full, &mut whole);
        assert!(tracked.display() == full.display(), "tick {tick}");
        painted_less += u32::from(report.painted_pixels < size.area() as u64);
    }
    assert!(
        painted_less >= 25,
        "{painted_less} of 30 ticks painted only damage"
    );
}

#[test]
fn egui_s_dragged_demo_painted_straight_into_the_display_shows_what_its_phase_images_show() {
    // On the regular grid the rasterizer paints each phase's damaged tiles straight into the
    // display at the pixels they sample; every tick shows what painting phase images and
    // resolving them shows, with nothing resolved.
    let size = Size::new(1280, 800).unwrap();
    for n in 2..=4 {
        let (mut straight, mut phased) = (
            egui_scene::EguiScene::new(egui_scene::EguiUi::Drag),
            egui_scene::EguiScene::new(egui_scene::EguiUi::Drag),
        );
        let background = straight.background();
        let (mut direct, mut through_images) =
            (tracked(size, n, background), tracked(size, n, background));
        let (mut cached, mut revealed) = (0, 0);
        for tick in 0..24 {
            let report = straight.tick_straight(&mut direct);
            scenes::tick(&mut through_images, &mut phased);
            assert!(
                direct.display() == through_images.display(),
                "n = {n}, tick {tick}"
            );
            // At n = 3 and 4 the drag's trail (tiles the window left) is rendered once into
            // the cache and its phases copied from there; nothing else is resolved but the
            // first tick, which fills whole blocks through a phase image.
            let count = |t: Treatment| {
                let regions = direct.last_plan().regions();
                regions.iter().filter(|r| r.treatment == t).count()
            };
            cached += count(Treatment::Cached);
            revealed += count(Treatment::Revealed);
            let copies = count(Treatment::Cached) + count(Treatment::Revealed);
            assert!(
                tick == 0 || copies > 0 || report.resolved_pixels == 0,
                "n = {n}, tick {tick}"
            );
        }
        // At n = 2 a still tile never owes enough for the cache to pay.
        let copied = cached > 0 && revealed > 0;
        assert_eq!(copied, n > 2, "n = {n}: {cached}, {revealed}");
    }
}

#[test]
fn a_still_scene_costs_nothing_once_refined() {
    let size = Size::new(240, 160).unwrap();
    let mut still = scenes::builtin("still", SceneOptions::default()).unwrap();
    for n in 2..=4 {
        let mut c = tracked(size, n, still.background());
        let mut buffer = vec![0u32; size.area()];
        let (mut refines, mut refined_pixels) = (0, 0);
        while !c.is_settled() {
            let report = scenes::tick(&mut c, still.as_mut());
            if report.refined {
                // Half the display a tick at most (or one row of 64-px tiles, if more).
                let most = (size.area() as u64 / 2).max(u64::from(size.width()) * 66);
                assert!(report.painted_pixels <= most, "n = {n}: {report:?}");
                refines += 1;
                refined_pixels += report.painted_pixels;
            }
            c.present_into(&mut buffer, 1).unwrap();
        }
        // 240 x 160: tile rows of 64, 64 and 32 px, and half the display is 1.25 rows.
        assert!(
            (2..=3).contains(&refines),
            "n = {n}: {refines} refining ticks"
        );
        assert_eq!(
            refined_pixels,
            size.area() as u64,
            "n = {n}: each pixel refined once"
        );
        let settled = c.display().clone();
        for _ in 0..10_000 {
            let report = scenes::tick(&mut c, still.as_mut());
            assert!(report.is_idle(), "n = {n}: {report:?}");
            assert_eq!((report.paint_calls, report.resolved_pixels), (0, 0));
            let presented = c.present_into(&mut buffer, 1).unwrap();
            assert_eq!(presented.pixels_written, 0, "n = {n}");
            assert!(presented.damage.is_empty());
        }
        assert_eq!(c.display(), &settled);
        assert_eq!(
            buffer,
            settled.window_words(),
            "the window buffer holds the display"
        );
    }
}

#[test]
fn damage_never_changes_a_pixel_outside_its_tiles() {
    let size = Size::new(400, 300).unwrap();
    let mut still = scenes::builtin("still", SceneOptions::default()).unwrap();
    for n in 2..=4 {
        let mut c = tracked(size, n, still.background());
        while !c.is_settled() {
            c.tick(|t| still.paint(t, 0.0));
        }
        let before = c.display().clone();
        let damaged = PixelRect::from_xywh(200, 140, 30, 20);
        c.damage(damaged);
        // The damaged tiles are those of the tile grid the rectangle touches; here, at most
        // 3 x 3 tiles of up to 66 px around it.
        let near = PixelRect::from_xywh(200 - 132, 140 - 132, 30 + 264, 20 + 264);
        loop {
            let report = c.tick(|t| still.paint(t, 0.0));
            for y in 0..300 {
                for x in 0..400 {
                    if !near.contains(&PixelRect::from_xywh(x, y, 1, 1)) {
                        assert_eq!(
                            c.display().pixel(x, y),
                            before.pixel(x, y),
                            "n = {n} ({x},{y})"
                        );
                    }
                }
            }
            if report.is_idle() {
                break;
            }
        }
        assert_eq!(
            c.display(),
            &before,
            "n = {n}: refined back to the same pixels"
        );
    }
}

/// Ticks `scene` for `ticks` ticks at grid `n` twice, painting everything (the plain method)
/// and painting only its damage without refinement, and checks that both show the same after
/// every tick; returns the phase pixels the damaged run painted and the plain run's total.
fn damage_shows_what_the_plain_method_shows(
    scene: &mut dyn Scene,
    name: &str,
    size: Size,
    n: u32,
    ticks: u32,
) -> (u64, u64) {
    let plain_settings = Settings::new(Grid::new(n).unwrap()).with_background(scene.background());
    let mut plain = Compositor::new(size, plain_settings);
    let mut damaged = Compositor::new(
        size,
        plain_settings
            .with_damage_tracking(true)
            .with_refinement(false),
    );
    let mut painted = 0u64;
    for tick in 0..ticks {
        scenes::tick(&mut plain, scene);
        painted += scenes::tick(&mut damaged, scene).painted_pixels;
        assert!(
            damaged.display() == plain.display(),
            "{name}, n = {n}, tick {tick}: damage tracking shows other pixels"
        );
    }
    let everything = u64::from(ticks)
        * u64::from(size.width().div_ceil(n))
        * u64::from(size.height().div_ceil(n));
    (painted, everything)
}

#[test]
fn without_refinement_damage_tracking_shows_what_the_plain_method_shows() {
    // The drag scene reports its own damage; painting only that (and whatever still tiles
    // owe) must give, tick for tick, the display of painting a phase of everything.
    let size = Size::new(360, 240).unwrap();
    for name in ["drag", "fade", "spin"] {
        for n in 2..=4 {
            let mut scene = scenes::builtin(name, SceneOptions::default()).unwrap();
            let (painted, everything) =
                damage_shows_what_the_plain_method_shows(scene.as_mut(), name, size, n, 40);
            println!("{name}, n = {n}: painted {painted} of {everything} phase pixels");
            assert!(
                painted < everything,
                "{name}, n = {n}: damage saved nothing"
            );
        }
    }
}

#[test]
fn crisp_regions_show_full_redraw_at_every_tick_and_the_rest_blurs_on_any_grid() {
    // The fade scene's card pops every 12 ticks and its caret blinks every 4. Crisp, the left
    // half shows exactly what full redraw shows at each tick; the right half still fades.
    let size = Size::new(360, 240).unwrap();
    for n in 2..=4 {
        let mut scene = scenes::builtin("fade", SceneOptions::default()).unwrap();
        let background = scene.background();
        let mut c = tracked(size, n, background);
        let crisp = PixelRect::from_xywh(0, 0, 128, 240);
        c.set_crisp(&[crisp]);
        let mut blurred_ticks = 0;
        for tick in 0..30u32 {
            if tick == 15 {
                // Crisp stays crisp on another grid (its tiles are new).
                c.set_grid(Grid::new(if n == 4 { 2 } else { n + 1 }).unwrap());
            }
            scenes::tick(&mut c, scene.as_mut());
            if tick == 0 || tick == 15 {
                continue; // the first tick of a grid fills every block
            }
            let full = scenes::reference(
                scene.as_mut(),
                size,
                Settings::default().with_background(background),
                f64::from(tick),
            );
            let mut right_differs = false;
            for y in 0..240 {
                for x in 0..360 {
                    let (got, want) = (c.display().pixel(x, y), full.pixel(x, y));
                    if x < 128 {
                        assert_eq!(got, want, "n = {n}, tick {tick}, ({x},{y}) is crisp");
                    } else {
                        right_differs |= got != want;
                    }
                }
            }
            blurred_ticks += u32::from(right_differs);
        }
        assert!(
            blurred_ticks > 0,
            "n = {n}: the blurred half never differed from full redraw"
        );
    }
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn cases() -> u32 {
        std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(48)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(cases()))]

        /// After any sequence of damage, of any size and at any time (with motion in between:
        /// the drag scene moving, then stopping), the display once settled equals full redraw
        /// at the final time, bit for bit.
        #[test]
        fn any_damage_then_still_is_full_redraw(
            n in 2u32..=4,
            w in 1u32..400,
            h in 1u32..300,
            steps in proptest::collection::vec((0u32..220, 0u32..160, 1u32..90, 1u32..90, 0u8..3), 0..12),
            moving in 0u64..10,
        ) {
            let size = Size::new(w, h).unwrap();
            // Fast enough to cross tiles in one tick.
            let options = SceneOptions { velocity: Some((37.0, 23.0)), ..SceneOptions::default() };
            let mut scene = scenes::builtin("drag", options).unwrap();
            let background = scene.background();
            let mut c = tracked(size, n, background);
            // Settled at time 0, then the scene moves for `moving` ticks (each reporting the
            // scene's own damage since the last), then stops at time `stop`.
            let mut guard = 0;
            while !c.is_settled() {
                c.tick(|t| scene.paint(t, 0.0));
                guard += 1;
                prop_assert!(guard < 100, "never settled");
            }
            for time in 1..=moving {
                let time = time as f64;
                let damage = scene.damage(size, time - 1.0, time);
                prop_assert!(damage != frameless::Damage::All, "the SVG knows its damage");
                c.add_damage(&damage);
                c.tick(|t| scene.paint(t, time));
            }
            let stop = moving as f64;
            for &(x, y, dw, dh, ticks) in &steps {
                c.damage(PixelRect::from_xywh(x, y, dw, dh));
                for _ in 0..ticks {
                    c.tick(|t| scene.paint(t, stop));
                }
            }
            let mut guard = 0;
            while !c.is_settled() {
                c.tick(|t| scene.paint(t, stop));
                guard += 1;
                prop_assert!(guard < 100, "never settled");
            }
            let full = scenes::reference(scene.as_mut(), size, Settings::default().with_background(background), stop);
            prop_assert_eq!(c.display(), &full);
        }
    }
}

/// Regression (found by `any_damage_then_still_is_full_redraw` in CI): on a display smaller
/// than the drag scene's window, the window's clipped rectangles before and after a move were
/// the same display rectangle, and the scene reported no damage although its pixels changed.
#[test]
fn regression_a_window_moving_across_a_tiny_display_damages_it() {
    let size = Size::new(1, 3).unwrap();
    let options = SceneOptions {
        velocity: Some((37.0, 23.0)),
        ..SceneOptions::default()
    };
    let mut scene = scenes::builtin("drag", options).unwrap();
    let background = scene.background();
    let mut c = tracked(size, 2, background);
    while !c.is_settled() {
        c.tick(|t| scene.paint(t, 0.0));
    }
    let frameless::Damage::Rects(damage) = scene.damage(size, 0.0, 1.0) else {
        panic!("the drag scene knows its damage");
    };
    assert!(!damage.is_empty(), "the window moved: {damage:?}");
    for rect in damage {
        c.damage(rect);
    }
    c.tick(|t| scene.paint(t, 1.0));
    while !c.is_settled() {
        c.tick(|t| scene.paint(t, 1.0));
    }
    let full = scenes::reference(
        scene.as_mut(),
        size,
        Settings::default().with_background(background),
        1.0,
    );
    assert_eq!(c.display(), &full);
}

/// A real SVG, not written for these tests: a plot plotters drew for the README (a white
/// full-window background, anti-aliased lines and text).
const PLOT_SVG: &[u8] = include_bytes!("../../docs/accuracy/pareto-svg.svg");

/// One tick of a scene, its damage found one way or another.
type SceneTick = fn(&mut Compositor, &mut dyn Scene) -> frameless::TickReport;

#[test]
fn a_still_svg_finds_no_damage_and_refines_to_full_redraw() {
    // The renderer's routes: `render --svg F --damage` (the scene's own damage through
    // `scenes::tick`) and `--damage auto` (the document one keyed call of its recording, the
    // page under it another). Before the SVG scene reported damage, every tick damaged
    // everything and a still SVG never refined (33 dB after 16 ticks).
    let mut scene = svg::SvgScene::from_data(PLOT_SVG, (0.0, 0.0), true).unwrap();
    let size = scene.size().unwrap();
    let full = scenes::reference(&mut scene, size, Settings::default(), 0.0);
    let routes: [(&str, SceneTick); 2] = [("reported", scenes::tick), ("auto", scenes::tick_auto)];
    for (route, tick) in routes {
        for n in 2..=4 {
            let mut c = Compositor::new(
                size,
                Settings::new(Grid::new(n).unwrap()).with_damage_tracking(true),
            );
            let mut ticks = 0;
            while !c.is_settled() {
                tick(&mut c, &mut scene);
                ticks += 1;
                assert!(ticks < 100, "{route}, n = {n}: never settled");
            }
            assert!(
                c.display() == &full,
                "{route}, n = {n}: settled after {ticks} ticks, but not to full redraw"
            );
            for _ in 0..20 {
                let report = tick(&mut c, &mut scene);
                assert!(report.is_idle(), "{route}, n = {n}: a still SVG painted");
            }
        }
    }
}

#[test]
fn a_moving_svg_damages_what_it_covered_and_covers() {
    // Without refinement, painting only the SVG's own damage shows, tick for tick, what
    // painting everything shows. It moves further than a 64-pixel tile each tick, so what it
    // covered is in tiles of its own (reporting the new bounds alone fails here: checked).
    let doc = br##"<svg xmlns="http://www.w3.org/2000/svg" width="90" height="60">
        <circle cx="45" cy="30" r="26" fill="#e0a030" stroke="#203040" stroke-width="1.5"/>
        <path d="M5 55 L85 5" stroke="#c02020" stroke-width="0.7"/></svg>"##;
    let mut scene = svg::SvgScene::from_data(doc, (70.0, 45.0), true).unwrap();
    let size = Size::new(900, 600).unwrap();
    for n in [2, 3] {
        let (painted, everything) =
            damage_shows_what_the_plain_method_shows(&mut scene, "moving svg", size, n, 12);
        assert!(painted < everything, "n = {n}: damage saved nothing");
    }
}
