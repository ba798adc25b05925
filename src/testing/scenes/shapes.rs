//! The shapes the built-in scenes are drawn from: paints, paths, a desktop, a window.

use tiny_skia::{
    Color, FillRule, GradientStop, LinearGradient, Paint, Path, PathBuilder, Point, Rect, Shader,
    SpreadMode, Stroke, Transform,
};

use crate::geometry::Size;
use crate::paint::recording::Recording;

pub(super) fn solid(rgba: [u8; 4], anti_alias: bool) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(rgba[0], rgba[1], rgba[2], rgba[3]);
    paint.anti_alias = anti_alias;
    paint
}

pub(super) fn shaded(
    shader: Option<Shader<'static>>,
    fallback: [u8; 4],
    anti_alias: bool,
) -> Paint<'static> {
    let mut paint = solid(fallback, anti_alias);
    if let Some(shader) = shader {
        paint.shader = shader;
    }
    paint
}

pub(super) fn vertical_gradient(
    y0: f32,
    y1: f32,
    top: Color,
    bottom: Color,
) -> Option<Shader<'static>> {
    LinearGradient::new(
        Point::from_xy(0.0, y0),
        Point::from_xy(0.0, y1),
        vec![GradientStop::new(0.0, top), GradientStop::new(1.0, bottom)],
        SpreadMode::Pad,
        Transform::identity(),
    )
}

pub(super) fn rgba(r: u8, g: u8, b: u8, a: u8) -> Color {
    Color::from_rgba8(r, g, b, a)
}

pub(super) fn rounded_rect(x: f32, y: f32, w: f32, h: f32, r: f32) -> Option<Path> {
    let r = r.min(w / 2.0).min(h / 2.0);
    let k = r * 0.552_284_8;
    let mut pb = PathBuilder::new();
    pb.move_to(x + r, y);
    pb.line_to(x + w - r, y);
    pb.cubic_to(x + w - r + k, y, x + w, y + r - k, x + w, y + r);
    pb.line_to(x + w, y + h - r);
    pb.cubic_to(x + w, y + h - r + k, x + w - r + k, y + h, x + w - r, y + h);
    pb.line_to(x + r, y + h);
    pb.cubic_to(x + r - k, y + h, x, y + h - r + k, x, y + h - r);
    pb.line_to(x, y + r);
    pb.cubic_to(x, y + r - k, x + r - k, y, x + r, y);
    pb.close();
    pb.finish()
}

pub(super) fn rect_path(x: f32, y: f32, w: f32, h: f32) -> Option<Path> {
    Rect::from_xywh(x, y, w, h).map(PathBuilder::from_rect)
}

/// A small deterministic generator (SplitMix64) for scene detail.
pub(super) struct Rng(pub(super) u64);

impl Rng {
    pub(super) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub(super) fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// Paints `path` if it could be built; scene geometry that degenerates at tiny sizes is
/// simply left out.
pub(super) fn fill(
    target: &mut Recording<'static>,
    path: Option<Path>,
    paint: &Paint<'static>,
    ts: Transform,
) {
    if let Some(path) = path {
        target.fill_path(&path, paint, FillRule::Winding, ts);
    }
}

pub(super) fn stroke(
    target: &mut Recording<'static>,
    path: Option<Path>,
    paint: &Paint<'static>,
    width: f32,
    ts: Transform,
) {
    if let Some(path) = path {
        let stroke = Stroke {
            width,
            ..Stroke::default()
        };
        target.stroke_path(&path, paint, &stroke, ts);
    }
}

pub(super) fn line(x0: f32, y0: f32, x1: f32, y1: f32) -> Option<Path> {
    let mut pb = PathBuilder::new();
    pb.move_to(x0, y0);
    pb.line_to(x1, y1);
    pb.finish()
}

/// A new recording that starts with the desktop backdrop over the whole `s` display: a
/// vertical gradient (a flat colour if the gradient cannot be made).
pub(super) fn desktop(s: Size, aa: bool) -> Recording<'static> {
    let mut target = Recording::new();
    let (w, h) = (s.width() as f32, s.height() as f32);
    let bg = shaded(
        vertical_gradient(0.0, h, rgba(38, 70, 110, 255), rgba(18, 32, 52, 255)),
        [30, 50, 80, 255],
        aa,
    );
    if let Some(rect) = Rect::from_xywh(0.0, 0.0, w, h) {
        target.fill_rect(rect, &bg, Transform::identity());
    }
    target
}

/// A window of `ww x wh` at `(x, y)`: shadow, frame, title bar, buttons and text lines.
pub(super) fn window(
    target: &mut Recording<'static>,
    x: f32,
    y: f32,
    ww: f32,
    wh: f32,
    u: f32,
    aa: bool,
) {
    let id = Transform::identity();
    let shadow = solid([0, 0, 0, 70], aa);
    fill(
        target,
        rounded_rect(x + 6.0 * u, y + 8.0 * u, ww, wh, 8.0 * u),
        &shadow,
        id,
    );
    fill(
        target,
        rounded_rect(x, y, ww, wh, 8.0 * u),
        &solid([244, 244, 240, 255], aa),
        id,
    );
    let title = shaded(
        vertical_gradient(
            y,
            y + 22.0 * u,
            rgba(90, 140, 220, 255),
            rgba(50, 95, 180, 255),
        ),
        [60, 110, 200, 255],
        aa,
    );
    fill(
        target,
        rounded_rect(x, y, ww, 22.0 * u, 8.0 * u),
        &title,
        id,
    );
    for (k, colour) in [[236, 95, 90, 255], [245, 190, 80, 255], [98, 200, 90, 255]]
        .into_iter()
        .enumerate()
    {
        let cx = x + ww - (12.0 + 14.0 * k as f32) * u;
        fill(
            target,
            PathBuilder::from_circle(cx, y + 11.0 * u, 4.5 * u),
            &solid(colour, aa),
            id,
        );
    }
    let ink = solid([60, 60, 70, 255], aa);
    for k in 0..((wh / u - 40.0) / 10.0).max(0.0) as usize {
        let len = ww - 30.0 * u - ((k * 37) % 5) as f32 * 12.0 * u;
        fill(
            target,
            rect_path(x + 12.0 * u, y + (34.0 + 10.0 * k as f32) * u, len, 3.0 * u),
            &ink,
            id,
        );
    }
}

/// Position along a bouncing path: `start + v t`, reflected into `0..=span`.
pub(super) fn bounce(start: f32, v: f32, t: f64, span: f32) -> f32 {
    if span <= 0.0 {
        return 0.0;
    }
    let p = (f64::from(start) + f64::from(v) * t).rem_euclid(2.0 * f64::from(span)) as f32;
    if p > span { 2.0 * span - p } else { p }
}
