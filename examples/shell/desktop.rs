//! The shell's desktop, below the egui UI: a wallpaper, windows with real text that the user
//! drags, and a dock of things that move by themselves, recorded each tick so that frameless
//! finds what changed by itself.

use frameless::tiny_skia::{
    Color, FillRule, GradientStop, LinearGradient, Paint, PathBuilder, Point, Rect, SpreadMode,
    Transform,
};
use frameless::{PixelRect, Recording, Size};

use crate::text::Font;

/// The title bar's height, and how far a window's shadow reaches.
pub const TITLE: f32 = 26.0;
const SHADOW: f32 = 10.0;

/// A desktop window: drawn with tiny-skia, dragged by its title bar.
pub struct DeskWindow {
    pub title: &'static str,
    pub rect: (f32, f32, f32, f32),
    colour: [u8; 3],
}

impl DeskWindow {
    /// What it covers on the display, shadow and anti-aliasing included.
    pub fn bounds(&self, size: Size) -> PixelRect {
        let (x, y, w, h) = self.rect;
        PixelRect::covering(
            x - 2.0,
            y - 2.0,
            x + w + SHADOW + 2.0,
            y + h + SHADOW + 2.0,
            size,
        )
    }

    pub fn on_title(&self, p: egui::Pos2) -> bool {
        let (x, y, w, _) = self.rect;
        p.x >= x && p.x < x + w && p.y >= y && p.y < y + TITLE
    }

    pub fn contains(&self, p: egui::Pos2) -> bool {
        let (x, y, w, h) = self.rect;
        p.x >= x && p.x < x + w && p.y >= y && p.y < y + h
    }
}

const NOTES: &str = "Practically frameless rendering redraws one phase-shifted grid of the \
    pixels each tick. A still screen reaches full resolution after n squared ticks, and then \
    costs nothing; what moves gets motion blur and fades for free. This text is rasterized \
    once per line into a coverage mask, as a glyph cache does, and each phase samples it at \
    its own pixels, so a phase of it costs a quarter of its area at n = 2. Drag a window over \
    it and watch it blur, then sharpen.";

const LOG: [&str; 12] = [
    "$ cargo run --example shell",
    "   Compiling frameless v0.1.0",
    "    Finished release in 41.2s",
    "tick 1204: 2 regions, 61440 px",
    "tick 1205: idle",
    "tick 1206: refined 4096 px",
    "damage: 3 calls moved",
    "damage: 0 calls changed",
    "present: 8192 px, age 1",
    "settled after 9 ticks",
    "$ weston --backend=headless",
    "$ xdotool mousemove 400 300",
];

/// The animated widgets' rectangle (the dock at the bottom).
pub fn dock(size: Size) -> (f32, f32, f32, f32) {
    let (w, h) = (size.width() as f32, size.height() as f32);
    (w * 0.04, h - 120.0, w * 0.56, 100.0)
}

/// The desktop's windows, back to front, and its fonts.
pub struct Desktop {
    pub windows: Vec<DeskWindow>,
    sans: Font,
    mono: Font,
}

fn solid(rgb: [u8; 3], a: u8) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(rgb[0], rgb[1], rgb[2], a);
    p
}

fn rect(x: f32, y: f32, w: f32, h: f32) -> Option<Rect> {
    Rect::from_xywh(x, y, w.max(0.5), h.max(0.5))
}

impl Desktop {
    pub fn new() -> Desktop {
        Desktop {
            windows: vec![
                DeskWindow {
                    title: "Notes",
                    rect: (70.0, 70.0, 360.0, 260.0),
                    colour: [60, 110, 200],
                },
                DeskWindow {
                    title: "Photos",
                    rect: (300.0, 200.0, 320.0, 220.0),
                    colour: [200, 90, 60],
                },
                DeskWindow {
                    title: "Terminal",
                    rect: (520.0, 90.0, 300.0, 200.0),
                    colour: [60, 160, 100],
                },
            ],
            sans: Font::sans(),
            mono: Font::mono(),
        }
    }

    /// Draws `text` with its baseline starting at `(x, y)`.
    fn text(
        font: &mut Font,
        rec: &mut Recording<'static>,
        text: &str,
        px: f32,
        x: f32,
        y: f32,
        ink: Color,
    ) {
        if let Some((mask, mx, my)) = font.line(text, px, x, y) {
            rec.fill_mask(mask, mx, my, ink);
        }
    }

    /// The desktop at `t` seconds of the animation clock, on a display of `size`.
    pub fn record(&mut self, size: Size, t: f32) -> Recording<'static> {
        let mut rec = Recording::new();
        let (w, h) = (size.width() as f32, size.height() as f32);
        let id = Transform::identity();
        // Wallpaper.
        let mut sky = solid([30, 50, 80], 255);
        if let Some(shader) = LinearGradient::new(
            Point::from_xy(0.0, 0.0),
            Point::from_xy(0.0, h),
            vec![
                GradientStop::new(0.0, Color::from_rgba8(40, 72, 118, 255)),
                GradientStop::new(1.0, Color::from_rgba8(16, 28, 48, 255)),
            ],
            SpreadMode::Pad,
            Transform::identity(),
        ) {
            sky.shader = shader;
        }
        if let Some(r) = rect(0.0, 0.0, w, h) {
            rec.fill_rect(r, &sky, id);
        }
        // Windows, back to front.
        let white = Color::WHITE;
        for win in &self.windows {
            let (x, y, ww, wh) = win.rect;
            let terminal = win.title == "Terminal";
            if let Some(r) = rect(x + SHADOW, y + SHADOW, ww, wh) {
                rec.fill_rect(r, &solid([0, 0, 0], 70), id);
            }
            let body = if terminal {
                [28, 30, 36]
            } else {
                [244, 244, 240]
            };
            if let Some(r) = rect(x, y, ww, wh) {
                rec.fill_rect(r, &solid(body, 255), id);
            }
            if let Some(r) = rect(x, y, ww, TITLE) {
                rec.fill_rect(r, &solid(win.colour, 255), id);
            }
            Desktop::text(
                &mut self.sans,
                &mut rec,
                win.title,
                15.0,
                x + 12.0,
                y + 18.0,
                white,
            );
            let lines = ((wh - TITLE - 12.0) / 18.0).max(0.0) as usize;
            match win.title {
                "Notes" => {
                    let ink = Color::from_rgba8(40, 40, 48, 255);
                    let wrapped = self.sans.wrap(NOTES, 14.0, ww - 28.0);
                    for (k, line) in wrapped.iter().take(lines).enumerate() {
                        let by = y + TITLE + 20.0 + 18.0 * k as f32;
                        Desktop::text(&mut self.sans, &mut rec, line, 14.0, x + 14.0, by, ink);
                    }
                }
                "Terminal" => {
                    // A log that scrolls a line every half second.
                    let ink = Color::from_rgba8(120, 230, 140, 255);
                    let first = (t * 2.0).max(0.0) as usize;
                    for k in 0..lines {
                        let line = LOG[(first + k) % LOG.len()];
                        let by = y + TITLE + 18.0 + 18.0 * k as f32;
                        Desktop::text(&mut self.mono, &mut rec, line, 12.0, x + 10.0, by, ink);
                    }
                }
                _ => {
                    // Photos: tiles with captions.
                    let ink = Color::from_rgba8(60, 60, 70, 255);
                    for k in 0..6 {
                        let (col, row) = ((k % 3) as f32, (k / 3) as f32);
                        let (tx, ty) = (
                            x + 14.0 + col * ((ww - 28.0) / 3.0),
                            y + TITLE + 12.0 + row * 90.0,
                        );
                        let shade = [90 + 25 * k as u8, 140, 200 - 20 * k as u8];
                        if let Some(r) = rect(tx, ty, (ww - 28.0) / 3.0 - 8.0, 60.0) {
                            rec.fill_rect(r, &solid(shade, 255), id);
                        }
                        Desktop::text(
                            &mut self.sans,
                            &mut rec,
                            &format!("IMG_{:04}", 2041 + k),
                            12.0,
                            tx,
                            ty + 76.0,
                            ink,
                        );
                    }
                }
            }
        }
        // The dock: things that move by themselves.
        let (dx, dy, dw, dh) = dock(size);
        if let Some(r) = rect(dx, dy, dw, dh) {
            rec.fill_rect(r, &solid([20, 24, 34], 230), id);
        }
        // A spinner.
        let (cx, cy) = (dx + 50.0, dy + 50.0);
        for k in 0..12 {
            let a = t * 4.0 + k as f32 * std::f32::consts::TAU / 12.0;
            let alpha = 40 + (k * 18) as u8;
            if let Some(p) = PathBuilder::from_circle(cx + 28.0 * a.cos(), cy + 28.0 * a.sin(), 5.0)
            {
                rec.fill_path(&p, &solid([240, 240, 250], alpha), FillRule::Winding, id);
            }
        }
        // A progress bar and its percentage.
        let progress = (t * 0.15).fract();
        if let Some(r) = rect(dx + 100.0, dy + 20.0, 200.0, 14.0) {
            rec.fill_rect(r, &solid([60, 60, 70], 255), id);
        }
        if let Some(r) = rect(dx + 100.0, dy + 20.0, 200.0 * progress, 14.0) {
            rec.fill_rect(r, &solid([80, 200, 120], 255), id);
        }
        let label = format!("{:.0}%", progress * 100.0);
        Desktop::text(
            &mut self.sans,
            &mut rec,
            &label,
            13.0,
            dx + 308.0,
            dy + 32.0,
            white,
        );
        // A ticker scrolling by.
        for k in 0..12 {
            let x = dx + 100.0 + ((k as f32 * 40.0 - t * 60.0).rem_euclid(480.0)) - 40.0;
            if x > dx + 90.0
                && x < dx + 330.0
                && let Some(r) = rect(x, dy + 50.0, 30.0, 8.0)
            {
                rec.fill_rect(r, &solid([200, 200, 90], 255), id);
            }
        }
        // A blinking caret after a word.
        Desktop::text(
            &mut self.sans,
            &mut rec,
            "frameless",
            16.0,
            dx + 100.0,
            dy + 84.0,
            white,
        );
        let caret_x = dx + 104.0 + self.sans.width("frameless", 16.0);
        if (t * 2.0) as i64 % 2 == 0
            && let Some(r) = rect(caret_x, dy + 68.0, 2.0, 20.0)
        {
            rec.fill_rect(r, &solid([250, 250, 250], 255), id);
        }
        // A notification that fades in and out.
        let phase = (t * 0.25).fract();
        let alpha = (255.0 * (1.0 - (phase * 2.0 - 1.0).abs())) as u8;
        if let Some(r) = rect(dx + 350.0, dy + 12.0, dw - 370.0, 36.0) {
            rec.fill_rect(r, &solid([250, 180, 60], alpha), id);
        }
        let ink = Color::from_rgba8(40, 30, 20, alpha);
        Desktop::text(
            &mut self.sans,
            &mut rec,
            "Update ready",
            14.0,
            dx + 362.0,
            dy + 35.0,
            ink,
        );
        // An object that changes level of detail every two seconds: a pop that frameless
        // turns into a fade.
        let sides = if (t * 0.5) as i64 % 2 == 0 { 5 } else { 24 };
        let (ox, oy, or) = (dx + 400.0, dy + 72.0, 20.0);
        let mut pb = PathBuilder::new();
        for k in 0..sides {
            let a = k as f32 * std::f32::consts::TAU / sides as f32;
            let (px, py) = (ox + or * a.cos(), oy + or * a.sin());
            if k == 0 {
                pb.move_to(px, py);
            } else {
                pb.line_to(px, py);
            }
        }
        pb.close();
        if let Some(p) = pb.finish() {
            rec.fill_path(&p, &solid([120, 180, 250], 255), FillRule::Winding, id);
        }
        rec
    }
}
