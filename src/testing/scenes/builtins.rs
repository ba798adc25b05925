//! The built-in scenes (`still`, `drag`, `spin`, `fade`, `layers`, `dashboard`) and the
//! shapes they are drawn from.

use tiny_skia::{
    FillRule, GradientStop, PathBuilder, Point, RadialGradient, SpreadMode, Transform,
};

use super::shapes::*;
use super::{Scene, SceneOptions};
use crate::damage::Damage;
use crate::geometry::{PixelRect, Size};
use crate::paint::recording::Recording;

/// A built-in scene by name, or `None` for an unknown name:
/// - `still`: shapes, gradients, hairlines and one-pixel detail that never move;
/// - `drag`: a window dragged across a desktop, bouncing off the edges;
/// - `spin`: a propeller turning 6 degrees a tick over a still dial;
/// - `fade`: a card that pops in and out every 12 ticks, and a blinking caret;
/// - `layers`: large overlapping translucent gradients, slowly turning: pixel-bound work for
///   the benchmark;
/// - `dashboard`: a still wall of 336 cards of six small shapes each (about 2,000 calls):
///   call-bound work, for the cost of finding that nothing changed.
pub fn builtin(name: &str, options: SceneOptions) -> Option<Box<dyn Scene>> {
    let scene: Box<dyn Scene> = match name {
        "still" => Box::new(Still { options }),
        "drag" => Box::new(Drag { options }),
        "spin" => Box::new(Spin { options }),
        "fade" => Box::new(Fade { options }),
        "layers" => Box::new(Layers { options }),
        "dashboard" => Box::new(Dashboard { options }),
        _ => return None,
    };
    Some(scene)
}

struct Still {
    options: SceneOptions,
}

impl Scene for Still {
    fn damage(&mut self, _size: Size, _from: f64, _to: f64) -> Damage {
        Damage::none()
    }

    fn record(&mut self, s: Size, _time: f64) -> Option<Recording<'_>> {
        let aa = self.options.anti_alias;
        let mut rec = desktop(s, aa);
        let target = &mut rec;
        let (w, h) = (s.width() as f32, s.height() as f32);
        let u = w.min(h) / 240.0;
        let id = Transform::identity();
        // Shapes with curved, diagonal and axis-aligned edges.
        fill(
            target,
            PathBuilder::from_circle(w * 0.25, h * 0.35, 40.0 * u),
            &solid([230, 120, 60, 255], aa),
            id,
        );
        fill(
            target,
            rounded_rect(w * 0.5, h * 0.12, 90.0 * u, 60.0 * u, 12.0 * u),
            &solid([240, 240, 235, 255], aa),
            Transform::from_rotate_at(17.0, w * 0.5, h * 0.12),
        );
        let star = {
            let mut pb = PathBuilder::new();
            let (cx, cy, r) = (w * 0.78, h * 0.62, 45.0 * u);
            for k in 0..5 {
                let a = std::f32::consts::PI * (0.5 + 0.8 * k as f32);
                let (x, y) = (cx + r * a.cos(), cy - r * a.sin());
                if k == 0 {
                    pb.move_to(x, y);
                } else {
                    pb.line_to(x, y);
                }
            }
            pb.close();
            pb.finish()
        };
        if let Some(star) = star {
            target.fill_path(
                &star,
                &solid([250, 210, 70, 230], aa),
                FillRule::EvenOdd,
                id,
            );
        }
        // A curve and lines of several widths, down to hairlines.
        let mut pb = PathBuilder::new();
        pb.move_to(w * 0.08, h * 0.9);
        pb.cubic_to(w * 0.3, h * 0.5, w * 0.5, h * 1.1, w * 0.7, h * 0.78);
        stroke(
            target,
            pb.finish(),
            &solid([120, 220, 160, 255], aa),
            3.0 * u,
            id,
        );
        for (k, width) in [0.0f32, 0.5, 1.0, 1.5, 2.5].into_iter().enumerate() {
            let y = h * 0.62 + k as f32 * 7.0 * u;
            let paint = solid([255, 255, 255, 255], aa);
            stroke(
                target,
                line(w * 0.06, y, w * 0.44, y + 0.3 * u),
                &paint,
                width,
                id,
            );
            let x = w * 0.52 + k as f32 * 6.0 * u;
            stroke(
                target,
                line(x, h * 0.82, x + 2.0 * u, h * 0.97),
                &paint,
                width,
                id,
            );
        }
        // One-pixel detail: a checkerboard and scattered dots.
        let cell = 1.0;
        let (x0, y0) = ((w * 0.05).floor(), (h * 0.05).floor());
        let light = solid([255, 255, 255, 255], aa);
        for j in 0..(24.0 * u) as i32 {
            for i in 0..(24.0 * u) as i32 {
                if (i + j) % 2 == 0 {
                    let (x, y) = (x0 + i as f32 * cell, y0 + j as f32 * cell);
                    fill(target, rect_path(x, y, cell, cell), &light, id);
                }
            }
        }
        let mut rng = Rng(self.options.seed);
        let dot = solid([255, 140, 200, 255], aa);
        for _ in 0..60 {
            let (x, y) = (rng.unit() * w, rng.unit() * h * 0.5);
            let r = 0.5 + rng.unit() * 2.0;
            fill(target, PathBuilder::from_circle(x, y, r), &dot, id);
        }
        Some(rec)
    }
}

struct Drag {
    options: SceneOptions,
}

impl Scene for Drag {
    fn record(&mut self, s: Size, time: f64) -> Option<Recording<'_>> {
        let aa = self.options.anti_alias;
        let mut rec = desktop(s, aa);
        let target = &mut rec;
        let (w, h) = (s.width() as f32, s.height() as f32);
        let u = w.min(h) / 240.0;
        let id = Transform::identity();
        let icon = solid([200, 210, 230, 200], aa);
        for k in 0..((h / u - 20.0) / 40.0).max(0.0) as usize {
            fill(
                target,
                rounded_rect(
                    10.0 * u,
                    (14.0 + 40.0 * k as f32) * u,
                    24.0 * u,
                    24.0 * u,
                    5.0 * u,
                ),
                &icon,
                id,
            );
        }
        let (x, y, ww, wh) = self.window_at(s, time);
        window(target, x, y, ww, wh, u, aa);
        Some(rec)
    }

    fn damage(&mut self, size: Size, from: f64, to: f64) -> Damage {
        let u = size.width().min(size.height()) as f32 / 240.0;
        let [before, after] = [from, to].map(|t| self.window_at(size, t));
        if before == after {
            return Damage::none();
        }
        // The window and its shadow, with a pixel for anti-aliasing, where it was and is.
        // (Compared clipped, the two can be the same display rectangle while the window
        // moved inside it: a display smaller than the window.)
        let [a, b] = [before, after].map(|(x, y, ww, wh)| {
            PixelRect::covering(
                x - 2.0,
                y - 2.0,
                x + ww + 6.0 * u + 2.0,
                y + wh + 8.0 * u + 2.0,
                size,
            )
        });
        Damage::Rects(if a == b { vec![a] } else { vec![a, b] })
    }
}

impl Drag {
    /// The dragged window's rectangle at `time`.
    fn window_at(&self, s: Size, time: f64) -> (f32, f32, f32, f32) {
        let (w, h) = (s.width() as f32, s.height() as f32);
        let u = w.min(h) / 240.0;
        let (ww, wh) = self.options.window.unwrap_or((w * 0.45, h * 0.5));
        let (ww, wh) = (ww.clamp(1.0, w), wh.clamp(1.0, h));
        let (vx, vy) = self.options.velocity.unwrap_or((6.0 * u, 2.5 * u));
        let x = bounce(w * 0.1, vx, time, w - ww - 8.0 * u);
        let y = bounce(h * 0.1, vy, time, h - wh - 10.0 * u);
        (x, y, ww, wh)
    }
}

struct Spin {
    options: SceneOptions,
}

impl Scene for Spin {
    fn record(&mut self, s: Size, time: f64) -> Option<Recording<'_>> {
        let aa = self.options.anti_alias;
        let mut rec = desktop(s, aa);
        let target = &mut rec;
        let (w, h) = (s.width() as f32, s.height() as f32);
        let (cx, cy, r) = (w / 2.0, h / 2.0, w.min(h) * 0.4);
        let id = Transform::identity();
        stroke(
            target,
            PathBuilder::from_circle(cx, cy, r * 1.05),
            &solid([220, 220, 230, 255], aa),
            r * 0.03,
            id,
        );
        for k in 0..12 {
            let a = (k as f32 * 30.0).to_radians();
            let (c, si) = (a.cos(), a.sin());
            stroke(
                target,
                line(cx + c * r * 0.9, cy + si * r * 0.9, cx + c * r, cy + si * r),
                &solid([220, 220, 230, 255], aa),
                1.0,
                id,
            );
        }
        let angle = (time * 6.0).rem_euclid(360.0) as f32;
        let blade = rounded_rect(-r * 0.08, -r * 0.85, r * 0.16, r * 0.8, r * 0.08);
        for k in 0..3 {
            let ts = Transform::from_translate(cx, cy).pre_rotate(angle + 120.0 * k as f32);
            fill(target, blade.clone(), &solid([235, 110, 70, 255], aa), ts);
        }
        fill(
            target,
            PathBuilder::from_circle(cx, cy, r * 0.1),
            &solid([250, 250, 250, 255], aa),
            id,
        );
        Some(rec)
    }

    fn damage(&mut self, size: Size, from: f64, to: f64) -> Damage {
        let (w, h) = (size.width() as f32, size.height() as f32);
        let (cx, cy, r) = (w / 2.0, h / 2.0, w.min(h) * 0.4);
        // The blades turn inside a circle of 0.9 r (their tips, rounded).
        let same = (from * 6.0).rem_euclid(360.0) == (to * 6.0).rem_euclid(360.0);
        let reach = r * 0.9 + 2.0;
        Damage::Rects(if same {
            Vec::new()
        } else {
            vec![PixelRect::covering(
                cx - reach,
                cy - reach,
                cx + reach,
                cy + reach,
                size,
            )]
        })
    }
}

struct Fade {
    options: SceneOptions,
}

impl Scene for Fade {
    fn record(&mut self, s: Size, time: f64) -> Option<Recording<'_>> {
        let aa = self.options.anti_alias;
        let mut rec = desktop(s, aa);
        let target = &mut rec;
        let (w, h) = (s.width() as f32, s.height() as f32);
        let u = w.min(h) / 240.0;
        let id = Transform::identity();
        let tick = time.floor() as i64;
        // The card is shown for 12 ticks, hidden for 12: a pop, which frameless turns into
        // a fade over n^2 ticks.
        if tick.rem_euclid(24) < 12 {
            window(target, w * 0.2, h * 0.2, w * 0.6, h * 0.5, u, aa);
        }
        let text = solid([230, 230, 230, 255], aa);
        fill(
            target,
            rect_path(w * 0.2, h * 0.82, w * 0.4, 4.0 * u),
            &text,
            id,
        );
        if tick.rem_euclid(8) < 4 {
            fill(
                target,
                rect_path(w * 0.61, h * 0.79, 1.5 * u, 10.0 * u),
                &text,
                id,
            );
        }
        Some(rec)
    }

    fn damage(&mut self, size: Size, from: f64, to: f64) -> Damage {
        let (w, h) = (size.width() as f32, size.height() as f32);
        let u = w.min(h) / 240.0;
        let (a, b) = (from.floor() as i64, to.floor() as i64);
        let mut rects = Vec::new();
        if (a.rem_euclid(24) < 12) != (b.rem_euclid(24) < 12) {
            let (x, y, ww, wh) = (w * 0.2, h * 0.2, w * 0.6, h * 0.5);
            rects.push(PixelRect::covering(
                x - 2.0,
                y - 2.0,
                x + ww + 6.0 * u + 2.0,
                y + wh + 8.0 * u + 2.0,
                size,
            ));
        }
        if (a.rem_euclid(8) < 4) != (b.rem_euclid(8) < 4) {
            let (x, y) = (w * 0.61, h * 0.79);
            rects.push(PixelRect::covering(
                x - 2.0,
                y - 2.0,
                x + 1.5 * u + 2.0,
                y + 10.0 * u + 2.0,
                size,
            ));
        }
        Damage::Rects(rects)
    }
}

struct Layers {
    options: SceneOptions,
}

impl Scene for Layers {
    fn record(&mut self, s: Size, time: f64) -> Option<Recording<'_>> {
        let aa = self.options.anti_alias;
        let mut rec = desktop(s, aa);
        let target = &mut rec;
        let (w, h) = (s.width() as f32, s.height() as f32);
        let mut rng = Rng(self.options.seed);
        for k in 0..10 {
            let (cx, cy) = (rng.unit() * w, rng.unit() * h);
            let r = (0.35 + rng.unit() * 0.4) * w.max(h);
            let colour = rgba(
                (rng.next() % 256) as u8,
                (rng.next() % 256) as u8,
                (rng.next() % 256) as u8,
                150,
            );
            let shader = RadialGradient::new(
                Point::from_xy(cx, cy),
                0.0,
                Point::from_xy(cx, cy),
                r,
                vec![
                    GradientStop::new(0.0, colour),
                    GradientStop::new(1.0, rgba(0, 0, 0, 30)),
                ],
                SpreadMode::Pad,
                Transform::identity(),
            );
            let paint = shaded(shader, [128, 128, 128, 128], aa);
            let angle = (time * 0.5) as f32 + k as f32 * 9.0;
            let ts = Transform::from_rotate_at(angle, w / 2.0, h / 2.0);
            fill(
                target,
                rounded_rect(cx - r, cy - r * 0.6, 2.0 * r, 1.2 * r, r * 0.3),
                &paint,
                ts,
            );
        }
        Some(rec)
    }
}

struct Dashboard {
    options: SceneOptions,
}

impl Dashboard {
    const COLUMNS: usize = 24;
    const ROWS: usize = 14;
}

impl Scene for Dashboard {
    fn damage(&mut self, _size: Size, _from: f64, _to: f64) -> Damage {
        Damage::none()
    }

    fn record(&mut self, s: Size, _time: f64) -> Option<Recording<'_>> {
        let aa = self.options.anti_alias;
        let mut rec = desktop(s, aa);
        let target = &mut rec;
        let (w, h) = (s.width() as f32, s.height() as f32);
        let id = Transform::identity();
        let (cw, ch) = (w / Dashboard::COLUMNS as f32, h / Dashboard::ROWS as f32);
        let card = solid([236, 240, 246, 255], aa);
        let header = solid([70, 90, 130, 255], aa);
        let line = solid([40, 120, 220, 255], aa);
        let mut rng = Rng(7);
        for row in 0..Dashboard::ROWS {
            for col in 0..Dashboard::COLUMNS {
                let (x, y) = (col as f32 * cw + 3.0, row as f32 * ch + 3.0);
                let (iw, ih) = (cw - 6.0, ch - 6.0);
                fill(target, rounded_rect(x, y, iw, ih, 4.0), &card, id);
                fill(
                    target,
                    rect_path(x + 4.0, y + 4.0, iw * 0.6, 5.0),
                    &header,
                    id,
                );
                let ok = rng.unit() < 0.8;
                let status = solid(
                    if ok {
                        [60, 190, 90, 255]
                    } else {
                        [230, 80, 60, 255]
                    },
                    aa,
                );
                fill(
                    target,
                    PathBuilder::from_circle(x + iw - 7.0, y + 7.0, 3.5),
                    &status,
                    id,
                );
                let mut pb = PathBuilder::new();
                for k in 0..8 {
                    let px = x + 4.0 + (iw - 8.0) * k as f32 / 7.0;
                    let py = y + ih * (0.35 + 0.3 * rng.unit());
                    if k == 0 {
                        pb.move_to(px, py);
                    } else {
                        pb.line_to(px, py);
                    }
                }
                stroke(target, pb.finish(), &line, 1.2, id);
                for (k, colour) in [[120, 160, 230, 255], [240, 170, 60, 255]]
                    .into_iter()
                    .enumerate()
                {
                    let share = 0.2 + 0.75 * rng.unit();
                    let by = y + ih - 14.0 + 6.0 * k as f32;
                    fill(
                        target,
                        rect_path(x + 4.0, by, (iw - 8.0) * share, 4.0),
                        &solid(colour, aa),
                        id,
                    );
                }
            }
        }
        Some(rec)
    }
}
