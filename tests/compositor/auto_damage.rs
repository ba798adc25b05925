//! Automatic damage for tiny-skia content: a recording compared with the previous tick's finds
//! exactly the damage, so that painting only it shows what painting everything shows, a still
//! recording refines to full redraw, and then costs nothing.
#![cfg(feature = "tiny-skia")]

use frameless::tiny_skia::{
    Color, FillRule, GradientStop, LinearGradient, Mask, Paint, PathBuilder, Point, Rect,
    SpreadMode, Stroke, Transform,
};
use frameless::{Compositor, DisplayImage, Grid, Recording, Settings, SharedMask, Size};
use proptest::prelude::*;

/// A shape of the random scenes: what it is, where, and in which colour.
#[derive(Clone, Debug)]
struct Shape {
    kind: u8,
    x: f32,
    y: f32,
    w: f32,
    h: f32,
    rgba: [u8; 4],
}

impl Shape {
    fn record<'p>(&self, rec: &mut Recording<'p>) {
        let mut paint = Paint::default();
        let [r, g, b, a] = self.rgba;
        paint.set_color_rgba8(r, g, b, a);
        let id = Transform::identity();
        match self.kind % 6 {
            0 => {
                if let Some(rect) = Rect::from_xywh(self.x, self.y, self.w, self.h) {
                    rec.fill_rect(rect, &paint, id);
                }
            }
            1 => {
                let r = self.w.min(self.h) * 0.5;
                if let Some(p) = PathBuilder::from_circle(self.x + r, self.y + r, r) {
                    rec.fill_path(&p, &paint, FillRule::Winding, id);
                }
            }
            2 => {
                let mut pb = PathBuilder::new();
                pb.move_to(self.x, self.y);
                pb.cubic_to(
                    self.x + self.w,
                    self.y,
                    self.x,
                    self.y + self.h,
                    self.x + self.w,
                    self.y + self.h,
                );
                let stroke = Stroke {
                    width: 0.5 + self.h % 5.0,
                    ..Stroke::default()
                };
                if let Some(p) = pb.finish() {
                    rec.stroke_path(&p, &paint, &stroke, id);
                }
            }
            3 => {
                // Rotated about its corner: bounds through a transform.
                if let Some(rect) = Rect::from_xywh(0.0, 0.0, self.w, self.h) {
                    let ts = Transform::from_rotate(25.0).post_translate(self.x, self.y);
                    rec.fill_path(&PathBuilder::from_rect(rect), &paint, FillRule::Winding, ts);
                }
            }
            4 => {
                // A coverage mask (a line of text rasterized once), at whole pixels.
                let (w, h) = (self.w.ceil() as u32, self.h.ceil() as u32);
                let mut mask = Mask::new(w, h).unwrap();
                let ellipse = Rect::from_xywh(0.5, 0.5, self.w - 0.5, self.h - 0.5)
                    .and_then(PathBuilder::from_oval);
                if let Some(ellipse) = ellipse {
                    mask.fill_path(&ellipse, FillRule::Winding, true, id);
                }
                let at = (self.x.floor() as i32, self.y.floor() as i32);
                rec.fill_mask(
                    &SharedMask::new(mask),
                    at.0,
                    at.1,
                    Color::from_rgba8(r, g, b, a),
                );
            }
            _ => {
                // A gradient: its stops are in the fingerprint through `Debug`.
                let shader = LinearGradient::new(
                    Point::from_xy(self.x, self.y),
                    Point::from_xy(self.x + self.w, self.y + self.h),
                    vec![
                        GradientStop::new(0.0, Color::from_rgba8(r, g, b, a)),
                        GradientStop::new(1.0, Color::from_rgba8(b, r, g, 255)),
                    ],
                    SpreadMode::Pad,
                    Transform::identity(),
                );
                if let (Some(shader), Some(rect)) =
                    (shader, Rect::from_xywh(self.x, self.y, self.w, self.h))
                {
                    paint.shader = shader;
                    rec.fill_rect(rect, &paint, id);
                }
            }
        }
    }
}

/// The scene: a full-window background, then the shapes in order.
fn record(shapes: &[Shape], size: Size) -> Recording<'static> {
    let mut rec = Recording::new();
    let mut paint = Paint::default();
    paint.set_color_rgba8(236, 240, 244, 255);
    let whole = Rect::from_xywh(0.0, 0.0, size.width() as f32, size.height() as f32).unwrap();
    rec.fill_rect(whole, &paint, Transform::identity());
    for s in shapes {
        s.record(&mut rec);
    }
    rec
}

fn full_redraw(rec: &Recording, size: Size) -> DisplayImage {
    let mut c = Compositor::new(size, Settings::new(Grid::FULL));
    c.tick(|t| rec.play(&mut t.canvas()));
    c.display().clone()
}

fn shape() -> impl Strategy<Value = Shape> {
    (
        0u8..6,
        -20.0f32..200.0,
        -20.0f32..150.0,
        1.0f32..70.0,
        1.0f32..50.0,
        any::<[u8; 4]>(),
    )
        .prop_map(|(kind, x, y, w, h, rgba)| Shape {
            kind,
            x,
            y,
            w,
            h,
            rgba,
        })
}

/// One change between ticks.
#[derive(Clone, Debug)]
enum Change {
    Move(usize, f32, f32),
    Recolour(usize, [u8; 4]),
    Add(usize, Shape),
    Remove(usize),
    Raise(usize),
    Nothing,
}

fn change() -> impl Strategy<Value = Change> {
    prop_oneof![
        (any::<usize>(), -30.0f32..30.0, -30.0f32..30.0)
            .prop_map(|(i, dx, dy)| Change::Move(i, dx, dy)),
        (any::<usize>(), any::<[u8; 4]>()).prop_map(|(i, c)| Change::Recolour(i, c)),
        (any::<usize>(), shape()).prop_map(|(i, s)| Change::Add(i, s)),
        any::<usize>().prop_map(Change::Remove),
        any::<usize>().prop_map(Change::Raise),
        Just(Change::Nothing),
    ]
}

fn apply(shapes: &mut Vec<Shape>, change: &Change) {
    let len = shapes.len();
    match change.clone() {
        Change::Add(i, s) => shapes.insert(i % (len + 1), s),
        _ if len == 0 => {}
        Change::Move(i, dx, dy) => {
            shapes[i % len].x += dx;
            shapes[i % len].y += dy;
        }
        Change::Recolour(i, c) => shapes[i % len].rgba = c,
        Change::Remove(i) => {
            shapes.remove(i % len);
        }
        Change::Raise(i) => {
            let s = shapes.remove(i % len);
            shapes.push(s);
        }
        Change::Nothing => {}
    }
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Without refinement, the damage found automatically shows after every tick exactly what
    /// painting everything every tick (the paper's plain method) shows.
    #[test]
    fn found_damage_shows_what_the_plain_method_shows(
        n in 2u32..=4,
        w in 1u32..260,
        h in 1u32..200,
        shapes in proptest::collection::vec(shape(), 0..12),
        changes in proptest::collection::vec(
            (proptest::collection::vec(change(), 0..3), 0usize..20),
            1..10,
        ),
    ) {
        let size = Size::new(w, h).unwrap();
        let grid = Grid::new(n).unwrap();
        let mut auto = Compositor::new(
            size,
            Settings::new(grid).with_damage_tracking(true).with_refinement(false),
        );
        let mut plain = Compositor::new(size, Settings::new(grid));
        let mut shapes = shapes;
        // Settled first, so that damage decides what is painted; then changes, each followed
        // by a few still ticks (some tiles settle again, others still owe phases).
        let mut tick = 0;
        let mut step = |shapes: &[Shape]| {
            let rec = record(shapes, size);
            auto.tick_recording(&rec);
            plain.tick(|t| rec.play(&mut t.canvas()));
            tick += 1;
            (auto.display() == plain.display(), auto.is_settled())
        };
        while !step(&shapes).1 {}
        for (tick_changes, still) in &changes {
            tick_changes.iter().for_each(|c| apply(&mut shapes, c));
            for _ in 0..=*still {
                prop_assert!(step(&shapes).0, "tick {}: the displays differ", tick);
            }
        }
    }

    /// With refinement, once still and refined, the display is exactly full redraw.
    #[test]
    fn found_damage_then_still_is_full_redraw(
        n in 2u32..=4,
        w in 1u32..260,
        h in 1u32..200,
        shapes in proptest::collection::vec(shape(), 0..12),
        changes in proptest::collection::vec(change(), 0..12),
    ) {
        let size = Size::new(w, h).unwrap();
        let mut c = Compositor::new(size, Settings::new(Grid::new(n).unwrap()).with_damage_tracking(true));
        let mut shapes = shapes;
        for change in &changes {
            apply(&mut shapes, change);
            c.tick_recording(&record(&shapes, size));
        }
        let rec = record(&shapes, size);
        let mut guard = 0;
        while !c.is_settled() {
            c.tick_recording(&rec);
            guard += 1;
            prop_assert!(guard < 200, "never settled");
        }
        prop_assert!(c.display() == &full_redraw(&rec, size), "settled, but not to full redraw");
    }
}

#[test]
fn a_still_recording_paints_nothing_once_refined_for_ten_thousand_ticks() {
    let size = Size::new(320, 200).unwrap();
    let shapes: Vec<Shape> = (0..40)
        .map(|k| Shape {
            kind: (k % 6) as u8,
            x: (k * 37 % 300) as f32,
            y: (k * 23 % 180) as f32,
            w: 12.0 + (k % 7) as f32 * 5.0,
            h: 9.0 + (k % 5) as f32 * 4.0,
            rgba: [(k * 40) as u8, 120, (255 - k * 5) as u8, 200],
        })
        .collect();
    let mut c = Compositor::new(
        size,
        Settings::new(Grid::new(3).unwrap()).with_damage_tracking(true),
    );
    let mut ticks = 0;
    while !c.is_settled() {
        c.tick_recording(&record(&shapes, size));
        ticks += 1;
        assert!(ticks < 100, "never settled");
    }
    assert_eq!(c.display(), &full_redraw(&record(&shapes, size), size));
    for tick in 0..10_000 {
        // Recorded afresh each tick, as an application does: equal content, new allocations.
        let report = c.tick_recording(&record(&shapes, size));
        assert!(
            report.is_idle(),
            "tick {tick} after settling painted: {report:?}"
        );
    }
}

#[test]
fn a_moved_shape_damages_only_the_tiles_around_it() {
    let size = Size::new(640, 480).unwrap();
    let mut c = Compositor::new(
        size,
        Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true),
    );
    let mut shapes = vec![
        Shape {
            kind: 1,
            x: 40.0,
            y: 40.0,
            w: 30.0,
            h: 30.0,
            rgba: [200, 40, 40, 255],
        },
        Shape {
            kind: 0,
            x: 400.0,
            y: 300.0,
            w: 100.0,
            h: 80.0,
            rgba: [40, 40, 200, 255],
        },
    ];
    while !c.is_settled() {
        c.tick_recording(&record(&shapes, size));
    }
    shapes[0].x += 10.0;
    c.tick_recording(&record(&shapes, size));
    let painted: u64 = c.last_plan().regions().iter().map(|r| r.rect.area()).sum();
    // The circle's old and new bounds plus margins fit in a 2 x 2 block of 64-pixel tiles.
    assert!(
        painted > 0 && painted <= 128 * 128,
        "painted {painted} display pixels"
    );
    for region in c.last_plan().regions() {
        assert!(region.rect.x1 <= 192 && region.rect.y1 <= 192, "{region:?}");
    }
}

#[test]
fn what_the_recording_cannot_see_is_damaged_every_tick_within_its_bounds() {
    let size = Size::new(256, 256).unwrap();
    let mut c = Compositor::new(
        size,
        Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true),
    );
    let bounds = Rect::from_xywh(10.0, 10.0, 20.0, 20.0).unwrap();
    let draw = |canvas: &mut frameless::Canvas<'_>| {
        let mut paint = Paint::default();
        paint.set_color_rgba8(255, 0, 0, 255);
        canvas.fill_rect(bounds, &paint, Transform::identity());
    };
    for keyed in [false, true] {
        for tick in 0..40 {
            let mut rec = Recording::new();
            rec.draw_with(keyed.then_some(7), Some(bounds), draw);
            let report = c.tick_recording(&rec);
            if tick > 20 {
                assert_eq!(report.is_idle(), keyed, "keyed {keyed}, tick {tick}");
            }
        }
    }
    // Drawn by the closure, and exact once settled.
    assert_eq!(c.display().pixel(15, 15), Some(0x00ff_0000));
}

#[test]
fn the_damage_reaches_as_far_as_a_phase_pixel_sees() {
    // A phase pixel at n = 4 covers 4 display pixels: the one at column 64, in the next tile,
    // sees an edge at 63.4. Moving the shape must damage that tile too (with no margin on the
    // bounds it was left stale: checked).
    let size = Size::new(160, 120).unwrap();
    let grid = Grid::new(4).unwrap();
    let mut auto = Compositor::new(
        size,
        Settings::new(grid)
            .with_damage_tracking(true)
            .with_refinement(false),
    );
    let mut plain = Compositor::new(size, Settings::new(grid));
    // Settled at 20 (16 phases), then moved to 40.
    let ys = std::iter::repeat_n(20.0, 20).chain(std::iter::repeat_n(40.0, 20));
    for (tick, y) in ys.enumerate() {
        let shape = Shape {
            kind: 0,
            x: 20.0,
            y,
            w: 43.4,
            h: 30.0,
            rgba: [20, 20, 20, 255],
        };
        let rec = record(&[shape], size);
        auto.tick_recording(&rec);
        plain.tick(|t| rec.play(&mut t.canvas()));
        assert!(auto.display() == plain.display(), "tick {tick}");
    }
}

/// Tiles that only masks, solid fills covering them and solid anti-aliased rectangles (which
/// the canvas samples) reach are painted exactly at every phase: they settle to full redraw
/// with no refinement. A translucent cover keeps what lies below it, so anti-aliased edges
/// under one are still refined; an opaque cover hides them.
#[test]
fn masks_and_covering_fills_settle_without_refinement_and_what_they_do_not_hide_is_refined() {
    let size = Size::new(300, 200).unwrap();
    let whole = Rect::from_xywh(0.0, 0.0, 300.0, 200.0).unwrap();
    let solid = |rgba: [u8; 4]| {
        let mut paint = Paint::default();
        paint.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
        paint
    };
    let mut glyphs = Mask::new(40, 14).unwrap();
    let lines = PathBuilder::from_rect(Rect::from_xywh(1.5, 2.25, 36.0, 9.5).unwrap());
    glyphs.fill_path(&lines, FillRule::Winding, true, Transform::identity());
    let glyphs = SharedMask::new(glyphs);
    let id = Transform::identity();
    // Scene 0: a background and text; 1: circles under a translucent cover, and text; 2: the
    // circles under an opaque cover, and text; 3: under an opaque cover that ends 0.6 pixels
    // past a tile's edge, within a phase pixel's footprint of it; 4: rectangles on fractional
    // pixels, opaque and translucent, moving with the text.
    for scene in 0..5 {
        let record = |x: i32| {
            let mut rec = Recording::new();
            rec.fill_rect(whole, &solid([236, 240, 244, 255]), id);
            if scene == 4 {
                for k in 0..9 {
                    let (rx, ry) = (x as f32 * 1.37 + 31.3 * k as f32, 11.6 + 19.1 * k as f32);
                    let r = Rect::from_xywh(rx, ry, 40.7 - 3.1 * k as f32, 23.45).unwrap();
                    let alpha = [255, 140][k % 2];
                    rec.fill_rect(r, &solid([40 + 20 * k as u8, 120, 200, alpha]), id);
                }
            }
            if (1..4).contains(&scene) {
                for k in 0..12 {
                    let (cx, cy) = (20.0 + 23.3 * k as f32, 40.0 + 9.7 * k as f32);
                    let circle = PathBuilder::from_circle(cx, cy, 8.5).unwrap();
                    rec.fill_path(&circle, &solid([200, 40, 90, 255]), FillRule::Winding, id);
                }
                let cover = if scene == 1 { 120 } else { 255 };
                let over = match scene {
                    3 => Rect::from_xywh(0.0, 0.0, 120.6, 200.0).unwrap(),
                    _ => whole,
                };
                rec.fill_rect(over, &solid([30, 60, 200, cover]), id);
            }
            for line in 0..6 {
                let ink = Color::from_rgba8(20, 20, 30, 255);
                rec.fill_mask(&glyphs, x + 7 * line, 20 + 27 * line, ink);
            }
            rec
        };
        for n in 2..=4 {
            let settings = Settings::new(Grid::new(n).unwrap()).with_damage_tracking(true);
            let mut c = Compositor::new(size, settings);
            let mut refined = false;
            for x in [10, 13, 16, 19, 22] {
                refined |= c.tick_recording(&record(x)).refined;
            }
            let still = record(22);
            let mut guard = 0;
            while !c.is_settled() {
                refined |= c.tick_recording(&still).refined;
                guard += 1;
                assert!(guard < 300, "scene {scene}, n = {n}: never settled");
            }
            assert!(
                c.display() == &full_redraw(&still, size),
                "scene {scene}, n = {n}: not full redraw"
            );
            assert_eq!(refined, scene % 2 == 1, "scene {scene}, n = {n}: refined");
        }
    }
}
