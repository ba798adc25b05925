//! The budget: full redraw wherever it fits, the plain method where nothing does, and every
//! still scene exact in between, over random scenes, grids, variants and damage.
#![cfg(feature = "scenes")]

use frameless::testing::scenes::{self, SceneOptions};
use frameless::variant::{Hole, HoleMode, TemporalFilter};
use frameless::{Budget, Compositor, Grid, PixelRect, Settings, Size, Variant};
use proptest::prelude::*;

const SCENES: [&str; 4] = ["drag", "spin", "fade", "still"];

fn variant(k: u8) -> Variant {
    match k {
        0 => Variant::Regular,
        1 => Variant::Random { seed: 7 },
        2 => Variant::Semi {
            filter: TemporalFilter::Ramp,
        },
        _ => Variant::Hole(Hole {
            centre: (40.0, 30.0),
            radius: 18.0,
            mode: HoleMode::Crisp,
            seed: 3,
        }),
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(32)
}

/// A compositor and what it is given: `settings` with the scene's background.
fn compositor(size: Size, settings: Settings, background: [u8; 4]) -> Compositor {
    Compositor::new(size, settings.with_background(background))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// With a pixel budget of at least the display's area, every tick shows what full redraw
    /// shows at that tick's time, byte for byte: moving, fading, spinning or still, with
    /// damage tracking or without, under every variant, with random damage besides.
    #[test]
    fn a_budget_of_the_whole_display_is_full_redraw_every_tick(
        scene in 0usize..SCENES.len(),
        n in 2u32..=4,
        w in 1u32..200,
        h in 1u32..150,
        tracking in any::<bool>(),
        refine in any::<bool>(),
        k in 0u8..4,
        extra in 0u64..3,
        damage in proptest::collection::vec((0u32..200, 0u32..150, 1u32..80, 1u32..80), 0..6),
    ) {
        let size = Size::new(w, h).unwrap();
        let mut scene = scenes::builtin(SCENES[scene], SceneOptions::default()).unwrap();
        let background = scene.background();
        let settings = Settings::new(Grid::new(n).unwrap())
            .with_damage_tracking(tracking)
            .with_refinement(refine)
            .with_variant(variant(k))
            .with_budget(Budget::Pixels(size.area() as u64 + extra));
        let mut c = compositor(size, settings, background);
        for tick in 0..10u64 {
            if let Some(&(x, y, dw, dh)) = damage.get(tick as usize) {
                c.damage(PixelRect::from_xywh(x, y, dw, dh));
            }
            scenes::tick(&mut c, scene.as_mut());
            let full = scenes::reference(scene.as_mut(), size, Settings::default().with_background(background), tick as f64);
            prop_assert!(c.display() == &full, "tick {tick} differs from full redraw");
        }
    }

    /// A budget that nothing fits (zero, or one pixel, which no tile's work is within) plans
    /// and shows exactly what no budget does, tick by tick, refinement included.
    #[test]
    fn a_budget_nothing_fits_is_the_plain_method(
        scene in 0usize..SCENES.len(),
        n in 2u32..=4,
        w in 1u32..200,
        h in 1u32..150,
        tracking in any::<bool>(),
        k in 0u8..4,
        which in 0u8..3,
        damage in proptest::collection::vec((0u32..200, 0u32..150, 1u32..80, 1u32..80), 0..6),
    ) {
        let size = Size::new(w, h).unwrap();
        let budget = match which {
            0 => Budget::Pixels(0),
            1 => Budget::Time(std::time::Duration::ZERO),
            _ => Budget::Pixels(1),
        };
        let mut a_scene = scenes::builtin(SCENES[scene], SceneOptions::default()).unwrap();
        let mut b_scene = scenes::builtin(SCENES[scene], SceneOptions::default()).unwrap();
        let background = a_scene.background();
        let settings = Settings::new(Grid::new(n).unwrap())
            .with_damage_tracking(tracking)
            .with_variant(variant(k));
        let mut plain = compositor(size, settings, background);
        let mut budgeted = compositor(size, settings.with_budget(budget), background);
        for tick in 0..48u64 {
            if let Some(&(x, y, dw, dh)) = damage.get(tick as usize / 4) {
                plain.damage(PixelRect::from_xywh(x, y, dw, dh));
                budgeted.damage(PixelRect::from_xywh(x, y, dw, dh));
            }
            let a = scenes::tick(&mut plain, a_scene.as_mut());
            let b = scenes::tick(&mut budgeted, b_scene.as_mut());
            prop_assert_eq!(a, b);
            prop_assert_eq!(plain.last_plan(), budgeted.last_plan(), "tick {}", tick);
            prop_assert!(plain.display() == budgeted.display(), "tick {tick}");
        }
    }

    /// With any budget in between, a scene that moves and then stops still settles, and then
    /// is full redraw exactly: what a tile owes is never dropped, only paid sooner.
    #[test]
    fn in_between_a_still_scene_converges_to_full_redraw_exactly(
        n in 2u32..=4,
        w in 1u32..300,
        h in 1u32..200,
        share in 1u64..100,
        moving in 0u64..12,
        k in 0u8..4,
        damage in proptest::collection::vec((0u32..300, 0u32..200, 1u32..90, 1u32..90), 0..6),
    ) {
        let size = Size::new(w, h).unwrap();
        let options = SceneOptions { velocity: Some((23.0, 11.0)), ..SceneOptions::default() };
        let mut scene = scenes::builtin("drag", options).unwrap();
        let background = scene.background();
        let budget = (size.area() as u64 * share / 100).max(1);
        let settings = Settings::new(Grid::new(n).unwrap())
            .with_damage_tracking(true)
            .with_variant(variant(k))
            .with_budget(Budget::Pixels(budget));
        let mut c = compositor(size, settings, background);
        let stop = moving as f64;
        for tick in 0..moving {
            let time = tick as f64;
            if tick > 0 {
                c.add_damage(&scene.damage(size, time - 1.0, time));
            }
            c.tick(|t| scene.paint(t, time));
        }
        c.add_damage(&scene.damage(size, (moving.max(1) - 1) as f64, stop));
        for &(x, y, dw, dh) in &damage {
            c.damage(PixelRect::from_xywh(x, y, dw, dh));
            c.tick(|t| scene.paint(t, stop));
        }
        let mut guard = 0;
        while !c.is_settled() {
            c.tick(|t| scene.paint(t, stop));
            guard += 1;
            prop_assert!(guard < 200, "never settled");
        }
        let full = scenes::reference(scene.as_mut(), size, Settings::default().with_background(background), stop);
        prop_assert!(c.display() == &full, "settled, but not full redraw");
    }
}

/// The budget takes the freshest damage first: with room for one full-resolution tile and
/// the phase of another, the tile damaged last is rendered at full resolution, though an
/// older one, earlier in raster order, still owes its phases.
#[test]
fn a_short_budget_takes_the_freshest_damage_first() {
    let size = Size::new(240, 120).unwrap();
    let side = frameless::TILE_SIDE;
    let tile = |col: u32| PixelRect::from_xywh(col * side, 0, side, side);
    let mut c = Compositor::new(size, Settings::new(Grid::N2).with_damage_tracking(true));
    let mut painter = |_: &mut frameless::PhaseTarget| {};
    while !c.is_settled() {
        c.tick(&mut painter);
    }
    // Tile 1 is damaged and gets one phase of its four with no budget...
    c.damage(tile(1));
    c.tick(&mut painter);
    // ...then tile 3 is damaged, and the budget has room for one tile at full resolution
    // beside the other's phase pixels (a quarter of a tile).
    c.damage(tile(3));
    let room = side * side + side * side / 4;
    c.set_budget(Some(Budget::Pixels(u64::from(room))));
    c.tick(&mut painter);
    let of = |treatment| -> Vec<PixelRect> {
        let regions = c.last_plan().regions().iter();
        regions
            .filter(|r| r.treatment == treatment)
            .map(|r| r.rect)
            .collect()
    };
    use frameless::stages::Treatment;
    assert_eq!(of(Treatment::Full), [tile(3)], "{:?}", c.last_plan());
    assert_eq!(of(Treatment::Phase), [tile(1)], "{:?}", c.last_plan());
}

/// egui's demo with a window dragged across it: with a budget of the display's area, each
/// tick of the 2 x 2 grid (damage tracking on, as a window runs it) is what full redraw shows
/// at the same tick, byte for byte, and the drag is never shown as a comb of copies.
#[cfg(feature = "egui")]
#[test]
fn a_dragged_egui_demo_within_budget_is_full_redraw_every_tick() {
    use crate::egui_scene::{EguiScene, EguiUi};
    let size = Size::new(640, 400).unwrap();
    let mut framed = EguiScene::new(EguiUi::Drag);
    let mut full = EguiScene::new(EguiUi::Drag);
    let background = scenes::Scene::background(&framed);
    let settings = Settings::new(Grid::N2)
        .with_background(background)
        .with_damage_tracking(true);
    let mut budgeted = Compositor::new(
        size,
        settings.with_budget(Budget::Pixels(size.area() as u64)),
    );
    let mut reference = Compositor::new(size, settings.with_grid(Grid::FULL));
    let mut phased = 0;
    for tick in 0..40 {
        let report = scenes::tick(&mut budgeted, &mut framed);
        scenes::tick(&mut reference, &mut full);
        assert!(
            budgeted.display() == reference.display(),
            "tick {tick} differs from full redraw"
        );
        phased += budgeted
            .last_plan()
            .regions()
            .iter()
            .filter(|r| r.treatment != frameless::stages::Treatment::Full)
            .count();
        assert!(report.tick == tick);
        // Shown as full redraw shows it, and said so.
        assert!(report.settled, "tick {tick} is full redraw but not settled");
    }
    assert_eq!(
        phased, 0,
        "within the budget, no region is left to the phases"
    );
    // Without a budget, a drag owes phases: the ticks that move a window are not settled.
    let mut plain = Compositor::new(size, settings);
    let mut scene = EguiScene::new(EguiUi::Drag);
    let settled = (0..40)
        .filter(|_| scenes::tick(&mut plain, &mut scene).settled)
        .count();
    assert!(settled < 10, "{settled} of 40 drag ticks settled at n = 2");
}

/// The automatic grid picks the finest grid at which a phase of the whole display keeps to
/// the budget, after the same choice held for AUTO_GRID_PATIENCE painting ticks, one step at
/// a time, and an idle display changes nothing.
#[test]
fn the_automatic_grid_follows_a_pixel_budget() {
    let size = Size::new(400, 300).unwrap();
    let mut painter = |_: &mut frameless::PhaseTarget| {};
    let patience = u64::from(frameless::AUTO_GRID_PATIENCE);
    // A tenth of the display: a phase of it is 30,000 px at n = 2, 13,400 at n = 3, 7,500 at 4.
    for (budget, want) in [(12_000, 4), (240_000, 1), (40_000, 2)] {
        let settings = Settings::new(Grid::N2)
            .with_auto_grid(true)
            .with_budget(Budget::Pixels(budget));
        let mut c = Compositor::new(size, settings);
        for _ in 0..patience - 1 {
            c.tick(&mut painter);
        }
        assert_eq!(
            c.settings().grid(),
            Grid::N2,
            "{budget}: switched before its patience"
        );
        for _ in 0..3 * patience {
            c.tick(&mut painter);
        }
        assert_eq!(c.settings().grid().n(), want, "budget {budget}");
        // Settings that name the grid it started from keep the grid it picked.
        c.set_settings(settings);
        assert_eq!(c.settings().grid().n(), want, "budget {budget}");
    }
    // With damage tracking and nothing damaged, no tick paints and nothing is chosen.
    let settings = Settings::new(Grid::N2)
        .with_damage_tracking(true)
        .with_auto_grid(true)
        .with_budget(Budget::Pixels(1_000));
    let mut c = Compositor::new(size, settings);
    while !c.is_settled() {
        c.tick(&mut painter);
    }
    for _ in 0..3 * patience {
        c.tick(&mut painter);
    }
    assert_eq!(c.settings().grid(), Grid::N2);
}
