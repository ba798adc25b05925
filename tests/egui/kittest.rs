//! egui_kittest suites rendered by frameless: snapshots on the CPU, with no GPU and no display,
//! the same bytes every time. `UPDATE_SNAPSHOTS=1` regenerates `tests/snapshots/`.
#![cfg(feature = "kittest")]

use egui_kittest::kittest::Queryable as _;
use egui_kittest::{Harness, SnapshotOptions, TestRenderer as _};
use frameless::kittest::Renderer;

/// Exact: the rasterizer is deterministic, so nothing needs a tolerance.
fn exact() -> SnapshotOptions {
    SnapshotOptions::new().threshold(0.0).max_failed_pixels(0)
}

/// A counter a user might test: a button that counts its clicks.
fn counter(harness_size: [f32; 2], label: &'static str) -> Harness<'static, u32> {
    Harness::builder()
        .with_size(harness_size)
        .renderer(Renderer::new())
        .build_ui_state(
            move |ui, count: &mut u32| {
                ui.heading(label);
                if ui.button("Add one").clicked() {
                    *count += 1;
                }
                ui.label(format!("Clicked {count} times"));
            },
            0,
        )
}

#[test]
fn a_small_app_driven_by_clicks_matches_its_snapshot() {
    let mut harness = counter([240.0, 120.0], "Counter");
    harness.get_by_label("Add one").click();
    harness.run();
    harness.get_by_label("Add one").click();
    harness.run();
    assert_eq!(*harness.state(), 2);
    harness.get_by_label("Clicked 2 times");
    harness.snapshot_options("counter", &exact());
}

#[test]
fn the_same_snapshot_renders_byte_for_byte_twice_and_on_a_second_harness() {
    let mut first = counter([240.0, 120.0], "Counter");
    first.run();
    let a = first.render().unwrap();
    // A second render of a new pass, and a second harness built the same way.
    first.run();
    let b = first.render().unwrap();
    let mut second = counter([240.0, 120.0], "Counter");
    second.run();
    let c = second.render().unwrap();
    assert_eq!(a.as_raw(), b.as_raw());
    assert_eq!(a.as_raw(), c.as_raw());
}

#[test]
fn a_changed_widget_fails_with_kittests_diff_image() {
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        return; // regenerating would accept the change
    }
    let dir = std::env::temp_dir().join(format!("frameless-kittest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut original = counter([240.0, 120.0], "Counter");
    original.run();
    original
        .render()
        .unwrap()
        .save(dir.join("changed.png"))
        .unwrap();
    let mut changed = counter([240.0, 120.0], "Countr");
    changed.run();
    let result = changed.try_snapshot_options("changed", &exact().output_path(&dir));
    assert!(result.is_err(), "a changed heading passed");
    assert!(
        dir.join("changed.diff.png").exists(),
        "kittest wrote no diff image"
    );
}

/// The demos of egui_demo_lib's side panel, opened one at a time by clicking their toggle,
/// as a user would. (Extra Viewport needs a second window; Screenshot needs a GPU read-back.)
const DEMOS: [&str; 20] = [
    "〰 Band",
    "〰️ Bézier Curve",
    "⌨️ Code Editor",
    "⌨️ Code Example",
    "😀 Completion",
    "♫ Dancing Strings",
    "✋ Drag and Drop",
    "🔤 Font Book",
    "▣ Frame",
    "✨ Highlighting",
    "✨ Misc Demos",
    "💭 Modals",
    "👌 Multi Touch",
    "🖊️ Painting",
    "📰 Panels",
    "\u{2755} Popups",
    "↕️ Scrolling",
    "↔️ Sliders",
    "☰ Table",
    "✏️ TextEdit",
];

#[test]
fn every_demo_of_egui_demo_lib_opened_in_turn_matches_its_snapshot() {
    let mut demo = egui_demo_lib::DemoWindows::default();
    let mut harness = Harness::builder()
        .with_size([1100.0, 760.0])
        .renderer(Renderer::new())
        .build_ui(|ui| demo.ui(ui));
    harness.run();
    // Close what is open at start, so each snapshot shows one demo.
    for open in ["⌨️ Code Example", "🗄️ Widget Gallery"] {
        harness
            .get_by_role_and_label(egui::Role::Button, open)
            .click();
        harness.run();
    }
    let mut failures = Vec::new();
    for name in DEMOS {
        harness
            .get_by_role_and_label(egui::Role::Button, name)
            .click();
        // Some demos animate (Band, Dancing Strings) and never settle: a fixed number of
        // steps, each of kittest's fixed time step, is deterministic.
        harness.run_steps(8);
        let slug: String = name
            .chars()
            .filter(|c| c.is_ascii_alphanumeric() || *c == ' ')
            .collect::<String>()
            .trim()
            .replace(' ', "-")
            .to_lowercase();
        if let Err(e) = harness.try_snapshot_options(format!("demos/{slug}"), &exact()) {
            failures.push(format!("{name}: {e}"));
        }
        harness
            .get_by_role_and_label(egui::Role::Button, name)
            .click();
        harness.run_steps(8);
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn textures_patched_grown_and_freed_render_as_a_fresh_renderer_given_the_same_textures() {
    // Frames that patch the font atlas (new glyphs appear) and load and drop an image: the
    // long-lived renderer must show what a fresh renderer shows with the same textures.
    let ctx = egui::Context::default();
    let mut long_lived = Renderer::new();
    let mut all_deltas: Vec<egui::TexturesDelta> = Vec::new();
    let texts = [
        "abc",
        "Ünïcödé ßtring",
        "日本",
        "the quick brown fox 0123456789",
    ];
    let mut image: Option<egui::TextureHandle> = None;
    for (k, text) in texts.iter().enumerate() {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(320.0, 200.0),
            )),
            ..Default::default()
        };
        let output = ctx.run_ui(input, |ui| {
            ui.label(*text);
            if k == 1 {
                let pixels = vec![egui::Color32::from_rgb(200, 40, 90); 16 * 16];
                let img = egui::ColorImage::new([16, 16], pixels);
                image = Some(ui.ctx().load_texture("square", img, Default::default()));
            }
            if k == 3 {
                image = None; // dropped: freed in a later delta
            }
            if let Some(t) = &image {
                ui.image((t.id(), egui::vec2(16.0, 16.0)));
            }
        });
        let mut delta = output.textures_delta.clone();
        all_deltas.push(output.textures_delta.clone());
        long_lived.handle_delta(&mut delta);
        let got = long_lived.render(&ctx, &output).unwrap();
        // A fresh renderer given every delta so far.
        let mut fresh = Renderer::new();
        for d in &all_deltas {
            fresh.handle_delta(&mut d.clone());
        }
        let want = fresh.render(&ctx, &output).unwrap();
        assert_eq!(got.as_raw(), want.as_raw(), "frame {k}");
    }
}

#[test]
fn with_grid_snapshots_show_the_frameless_display_converging_to_full_resolution() {
    let app = |ui: &mut egui::Ui| {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("frameless");
            ui.label("a still UI converges in n^2 ticks");
        });
    };
    // Full resolution through the same compositor (a 1 x 1 grid), over the same background.
    let mut full = Harness::builder()
        .with_size([240.0, 100.0])
        .renderer(Renderer::with_grid(frameless::Grid::FULL))
        .build_ui(app);
    full.run();
    let want = full.render().unwrap();
    let mut framed = Harness::builder()
        .with_size([240.0, 100.0])
        .renderer(Renderer::with_grid(frameless::Grid::new(2).unwrap()))
        .build_ui(app);
    framed.run();
    let mut images = Vec::new();
    for _ in 0..4 {
        framed.step(); // a new pass, so a new render: one tick
        images.push(framed.render().unwrap());
    }
    // The first tick fills blocks (soft), the fourth is full resolution.
    assert!(
        images[0].as_raw() != want.as_raw(),
        "the first tick was already sharp"
    );
    assert!(
        images[3].as_raw() == want.as_raw(),
        "not converged after n^2 ticks"
    );
}

#[test]
fn a_pixel_budget_makes_the_first_tick_sharp_and_a_short_one_part_of_it() {
    let app = |ui: &mut egui::Ui| {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("frameless");
            ui.label("a budget renders tiles at full resolution while it lasts");
        });
    };
    let render = |renderer: Renderer| {
        let mut harness = Harness::builder()
            .with_size([240.0, 100.0])
            .renderer(renderer)
            .build_ui(app);
        harness.run();
        harness.render().unwrap()
    };
    let want = render(Renderer::with_grid(frameless::Grid::FULL));
    let n2 = || Renderer::with_grid(frameless::Grid::N2);
    // The whole display's worth: the first tick is already full resolution.
    let whole = render(n2().with_budget(frameless::Budget::Pixels(240 * 100)));
    assert!(
        whole.as_raw() == want.as_raw(),
        "a budget of the display's area is not full redraw"
    );
    // Half of that: some tiles sharp, the rest the first tick's blocks; the same bytes
    // each time, as a screenshot test needs.
    let part = || render(n2().with_budget(frameless::Budget::Pixels(240 * 100 / 2)));
    let (a, b) = (part(), part());
    assert!(
        a.as_raw() == b.as_raw(),
        "a pixel budget gave two different snapshots"
    );
    let plain = render(n2());
    let same = |x: &image::RgbaImage, y: &image::RgbaImage| {
        x.pixels().zip(y.pixels()).filter(|(p, q)| p == q).count()
    };
    assert!(a.as_raw() != want.as_raw() && a.as_raw() != plain.as_raw());
    assert!(
        same(&a, &want) > same(&plain, &want),
        "the budget made nothing sharper"
    );
}

#[test]
fn fractional_scale_factors_match_their_snapshots() {
    // egui_software_backend's users saw clipped text at 1.0833 and 1.5; vertices land off
    // the pixel grid at these scales, and glyphs are rasterized at fractional sizes.
    let mut results = egui_kittest::SnapshotResults::new();
    for ppp in [1.0833f32, 1.25, 1.5] {
        let mut harness = Harness::builder()
            .with_size([240.0, 120.0])
            .with_pixels_per_point(ppp)
            .renderer(Renderer::new())
            .build_ui_state(
                |ui, count: &mut u32| {
                    ui.heading("Counter");
                    if ui.button("Add one").clicked() {
                        *count += 1;
                    }
                    ui.label(format!("Clicked {count} times"));
                },
                0u32,
            );
        harness.get_by_label("Add one").click();
        harness.run();
        harness.snapshot_options(format!("counter-ppp-{ppp}"), &exact());
        results.extend_harness(&mut harness);
    }
    results.unwrap();
}
