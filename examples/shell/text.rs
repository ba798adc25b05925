//! Text on the shell's desktop: glyph outlines of a bundled font, laid out along a line and
//! rasterized once per line, size and quarter-pixel position into a coverage mask, which the
//! canvas samples at each phase's pixels (a text engine's glyph cache, in one line's piece).

use std::collections::HashMap;
use std::rc::Rc;

use frameless::SharedMask;
use frameless::tiny_skia::{FillRule, Mask, Path, PathBuilder, Transform};

/// A font face, the lines already rasterized and the texts already wrapped (the desktop is
/// recorded every tick, with mostly the same text).
pub struct Font {
    face: ttf_parser::Face<'static>,
    /// By size (the bits of `px`) and quarter-pixel offset, then text: looked up by `&str`,
    /// with no key made.
    lines: HashMap<(u32, u8, u8), HashMap<String, Option<Line>>>,
    /// By size and width (their bits), then text.
    wrapped: HashMap<(u32, u32), HashMap<String, Wrapped>>,
}

/// A text's lines, wrapped.
type Wrapped = Rc<[String]>;

/// A line of text rasterized: its coverage, and where the mask's top-left pixel lies from the
/// whole pixel that holds the pen's start on the baseline.
pub struct Line {
    pub mask: SharedMask,
    pub left: i32,
    pub top: i32,
}

/// Positions are kept to a quarter of a pixel, as glyph caches do: a line is rasterized at
/// most 16 ways, however its window is dragged at a fractional scale factor.
const SUBPIXEL: f32 = 4.0;

/// Builds a tiny-skia path from glyph outlines: font units scaled to pixels, y pointing
/// down, the pen at `x`.
struct Outline<'a> {
    pb: &'a mut PathBuilder,
    scale: f32,
    x: f32,
}

impl ttf_parser::OutlineBuilder for Outline<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        self.pb.move_to(self.x + x * self.scale, -y * self.scale);
    }
    fn line_to(&mut self, x: f32, y: f32) {
        self.pb.line_to(self.x + x * self.scale, -y * self.scale);
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let s = self.scale;
        self.pb
            .quad_to(self.x + x1 * s, -y1 * s, self.x + x * s, -y * s);
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let s = self.scale;
        self.pb.cubic_to(
            self.x + x1 * s,
            -y1 * s,
            self.x + x2 * s,
            -y2 * s,
            self.x + x * s,
            -y * s,
        );
    }
    fn close(&mut self) {
        self.pb.close();
    }
}

impl Font {
    /// egui's bundled proportional font (Ubuntu Light).
    pub fn sans() -> Font {
        Font::from(epaint_default_fonts::UBUNTU_LIGHT)
    }

    /// egui's bundled monospace font (Hack).
    pub fn mono() -> Font {
        Font::from(epaint_default_fonts::HACK_REGULAR)
    }

    fn from(data: &'static [u8]) -> Font {
        Font {
            face: ttf_parser::Face::parse(data, 0).expect("egui's bundled fonts parse"),
            lines: HashMap::new(),
            wrapped: HashMap::new(),
        }
    }

    /// How wide `text` is at `px` pixels to the em.
    pub fn width(&self, text: &str, px: f32) -> f32 {
        advance(&self.face, text, px)
    }

    /// `text` at `px` pixels to the em with the pen's start on the baseline at `(x, y)`: its
    /// mask, and the display pixel of the mask's top-left corner; `None` when it draws
    /// nothing (spaces alone). Rasterized once per line, size and quarter-pixel offset, and
    /// shared by every recording that draws it.
    pub fn line(&mut self, text: &str, px: f32, x: f32, y: f32) -> Option<(&SharedMask, i32, i32)> {
        let (ix, qx) = split(x);
        let (iy, qy) = split(y);
        let sized = self.lines.entry((px.to_bits(), qx, qy)).or_default();
        if !sized.contains_key(text) {
            let offset = (f32::from(qx) / SUBPIXEL, f32::from(qy) / SUBPIXEL);
            let line = outline(&self.face, text, px).and_then(|path| rasterize(&path, offset));
            sized.insert(text.to_string(), line);
        }
        let line = sized[text].as_ref()?;
        Some((&line.mask, ix + line.left, iy + line.top))
    }

    /// `text` broken into lines no wider than `width` at `px`, at spaces; worked out once
    /// per text, size and width.
    pub fn wrap(&mut self, text: &str, px: f32, width: f32) -> Rc<[String]> {
        let face = &self.face;
        let sized = self
            .wrapped
            .entry((px.to_bits(), width.to_bits()))
            .or_default();
        if !sized.contains_key(text) {
            sized.insert(text.to_string(), wrap(face, text, px, width).into());
        }
        sized[text].clone()
    }
}

/// `text` at `px` pixels to the em in `face` as one path (see [`Font::line`]).
fn outline(face: &ttf_parser::Face<'_>, text: &str, px: f32) -> Option<Path> {
    let scale = px / f32::from(face.units_per_em());
    let mut pb = PathBuilder::new();
    let mut x = 0.0;
    for c in text.chars() {
        let Some(glyph) = face.glyph_index(c) else {
            continue;
        };
        let mut outline = Outline {
            pb: &mut pb,
            scale,
            x,
        };
        face.outline_glyph(glyph, &mut outline);
        x += f32::from(face.glyph_hor_advance(glyph).unwrap_or(0)) * scale;
    }
    pb.finish()
}

/// `v` as a whole pixel and the quarter pixels past it.
fn split(v: f32) -> (i32, u8) {
    let quarters = (f64::from(v) * f64::from(SUBPIXEL)).round();
    let whole = (quarters / f64::from(SUBPIXEL)).floor();
    let rest = (quarters - whole * f64::from(SUBPIXEL)) as u8;
    (
        whole.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32,
        rest,
    )
}

/// `path` (a line with the pen's start at the origin) moved by `offset` and rasterized with
/// anti-aliasing into a mask a pixel larger than it on every side.
fn rasterize(path: &Path, offset: (f32, f32)) -> Option<Line> {
    let b = path.bounds();
    let left = (b.left() + offset.0).floor() as i32 - 1;
    let top = (b.top() + offset.1).floor() as i32 - 1;
    let right = (b.right() + offset.0).ceil() as i32 + 1;
    let bottom = (b.bottom() + offset.1).ceil() as i32 + 1;
    let mut mask = Mask::new((right - left) as u32, (bottom - top) as u32)?;
    let to_mask = Transform::from_translate(offset.0 - left as f32, offset.1 - top as f32);
    mask.fill_path(path, FillRule::Winding, true, to_mask);
    Some(Line {
        mask: SharedMask::new(mask),
        left,
        top,
    })
}

/// `text` broken into lines no wider than `width` at `px` in `face`, at spaces.
fn wrap(face: &ttf_parser::Face<'_>, text: &str, px: f32, width: f32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if advance(face, &candidate, px) > width && !line.is_empty() {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        } else {
            line = candidate;
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// How far `text` at `px` pixels to the em in `face` moves the pen.
fn advance(face: &ttf_parser::Face<'_>, text: &str, px: f32) -> f32 {
    let scale = px / f32::from(face.units_per_em());
    text.chars()
        .filter_map(|c| face.glyph_index(c))
        .filter_map(|g| face.glyph_hor_advance(g))
        .map(|a| f32::from(a) * scale)
        .sum()
}
