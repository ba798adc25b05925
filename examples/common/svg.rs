//! An SVG document as a frameless scene, rendered by resvg with fonts that are always there and
//! a guard against huge coordinates. Shared by the renderer example and the tests
//! (`#[path]`-included).

use std::sync::{Arc, OnceLock};

use frameless::testing::scenes::Scene;
use frameless::tiny_skia::{self, Transform};
use frameless::{Canvas, PhaseTarget, PixelRect, Recording, Size};
use resvg::usvg;

/// Device coordinates beyond this are not given to resvg: tiny-skia shifts path bounds left by
/// 2 in `i32` for anti-aliasing and overflows past 2^29 (linebender/tiny-skia#167); 2^24 keeps
/// a wide margin while no real display comes near it. Paths beyond it are clamped into the
/// `Canvas`'s guard band instead, which is exact for what is visible.
const SAFE_DEVICE_COORDINATE: f32 = (1 << 24) as f32;

/// The font database every SVG uses: the system's fonts, and egui's bundled Ubuntu Light and
/// Hack, so that text renders on a machine with no fonts installed too. A generic family
/// (`serif`, `sans-serif`, `monospace`, ...) that names no installed font falls back to the
/// bundled ones. Loaded once per process.
pub fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS.get_or_init(|| Arc::new(font_database(true))).clone()
}

/// A font database with the bundled fonts, and the system's when `system` is true; see
/// [`fonts`].
pub fn font_database(system: bool) -> usvg::fontdb::Database {
    let mut db = usvg::fontdb::Database::new();
    if system {
        db.load_system_fonts();
    }
    db.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
    db.load_font_data(epaint_default_fonts::HACK_REGULAR.to_vec());
    let has = |db: &usvg::fontdb::Database, family: &str| {
        db.faces()
            .any(|f| f.families.iter().any(|(name, _)| name == family))
    };
    let generics: [(usvg::fontdb::Family, &str); 5] = [
        (usvg::fontdb::Family::Serif, "Ubuntu"),
        (usvg::fontdb::Family::SansSerif, "Ubuntu"),
        (usvg::fontdb::Family::Cursive, "Ubuntu"),
        (usvg::fontdb::Family::Fantasy, "Ubuntu"),
        (usvg::fontdb::Family::Monospace, "Hack"),
    ];
    for (generic, bundled) in generics {
        if has(&db, db.family_name(&generic)) {
            continue;
        }
        let bundled = bundled.to_owned();
        match generic {
            usvg::fontdb::Family::Serif => db.set_serif_family(bundled),
            usvg::fontdb::Family::SansSerif => db.set_sans_serif_family(bundled),
            usvg::fontdb::Family::Cursive => db.set_cursive_family(bundled),
            usvg::fontdb::Family::Fantasy => db.set_fantasy_family(bundled),
            _ => db.set_monospace_family(bundled),
        }
    }
    db
}

/// An SVG document moving at a constant velocity, rendered by resvg into the phase image.
pub struct SvgScene {
    tree: usvg::Tree,
    velocity: (f32, f32),
    /// Stands for the document and its rendering options in recordings' keys.
    document: u64,
}

impl SvgScene {
    /// Parses SVG bytes. `anti_alias: false` renders shapes and text with crisp edges, unless
    /// an element asks otherwise with its own `shape-rendering` or `text-rendering`.
    pub fn from_data(
        data: &[u8],
        velocity: (f32, f32),
        anti_alias: bool,
    ) -> Result<SvgScene, String> {
        SvgScene::with_fonts(data, velocity, anti_alias, fonts())
    }

    /// [`SvgScene::from_data`] with the fonts of `fontdb`.
    pub fn with_fonts(
        data: &[u8],
        velocity: (f32, f32),
        anti_alias: bool,
        fontdb: Arc<usvg::fontdb::Database>,
    ) -> Result<SvgScene, String> {
        let mut options = usvg::Options {
            fontdb,
            ..usvg::Options::default()
        };
        if !anti_alias {
            options.shape_rendering = usvg::ShapeRendering::CrispEdges;
            options.text_rendering = usvg::TextRendering::OptimizeSpeed;
        }
        let tree =
            usvg::Tree::from_data(data, &options).map_err(|e| format!("not a valid SVG: {e}"))?;
        let document = {
            use std::hash::{Hash, Hasher};
            let mut h = std::hash::DefaultHasher::new();
            (data, anti_alias).hash(&mut h);
            h.finish()
        };
        Ok(SvgScene {
            tree,
            velocity,
            document,
        })
    }

    /// Reads and parses an SVG file.
    pub fn load(
        path: &std::path::Path,
        velocity: (f32, f32),
        anti_alias: bool,
    ) -> Result<SvgScene, String> {
        let data =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        SvgScene::from_data(&data, velocity, anti_alias)
            .map_err(|e| format!("{} is {e}", path.display()))
    }

    /// The document's own size, rounded up to whole pixels.
    pub fn size(&self) -> Result<Size, String> {
        let s = self.tree.size();
        let (w, h) = (s.width().ceil(), s.height().ceil());
        Size::new(w as u32, h as u32).map_err(|e| format!("the SVG's own size: {e}; give --size"))
    }

    /// The parsed document.
    pub fn tree(&self) -> &usvg::Tree {
        &self.tree
    }
}

impl SvgScene {
    /// Where the document is drawn at `time`: moved by its velocity.
    fn shift(&self, time: f64) -> Transform {
        Transform::from_translate(
            (f64::from(self.velocity.0) * time) as f32,
            (f64::from(self.velocity.1) * time) as f32,
        )
    }
}

/// How far past a shape's bounds a grid's anti-aliasing reaches: a phase pixel's footprint
/// is `n` display pixels wide (`n` at most 4), plus one for rounding.
const DAMAGE_MARGIN: f32 = 5.0;

impl Scene for SvgScene {
    fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
        let mut canvas = target.canvas();
        canvas.fill(tiny_skia::Color::WHITE);
        render_guarded(&self.tree, self.shift(time), &mut canvas);
    }

    /// A white page and the document as one call that the recording cannot look into, keyed
    /// by the document and where it is, within its painted bounds there.
    fn record(&mut self, _size: Size, time: f64) -> Option<Recording<'_>> {
        let shift = self.shift(time);
        let key =
            self.document ^ (u64::from(shift.tx.to_bits()) << 32 | u64::from(shift.ty.to_bits()));
        let bounds = self
            .tree
            .root()
            .abs_layer_bounding_box()
            .and_then(|b| b.transform(shift));
        let mut recording = Recording::new();
        recording.fill(tiny_skia::Color::WHITE);
        let tree = &self.tree;
        match bounds {
            Some(b) => recording.draw_with(Some(key), Some(b.to_rect()), move |canvas| {
                render_guarded(tree, shift, canvas)
            }),
            // Nothing is drawn, or where cannot be worked out: changed everywhere, every tick.
            None if self.tree.root().abs_layer_bounding_box().is_none() => {}
            None => recording.draw_with(None, None, move |canvas| {
                render_guarded(tree, shift, canvas)
            }),
        }
        Some(recording)
    }

    /// A still document changes nothing. A moving one changes what it covered at `from` and
    /// covers at `to`: its painted bounds (strokes, filters and all) at both times; the white
    /// under it stays.
    fn damage(&mut self, size: Size, from: f64, to: f64) -> frameless::Damage {
        self.moved(size, from, to).into()
    }
}

impl SvgScene {
    /// What [`Scene::damage`] reports, `None` when unknown.
    fn moved(&self, size: Size, from: f64, to: f64) -> Option<Vec<PixelRect>> {
        if self.velocity == (0.0, 0.0) {
            return Some(Vec::new());
        }
        let Some(bounds) = self.tree.root().abs_layer_bounding_box() else {
            return Some(Vec::new()); // Nothing is drawn.
        };
        let at = |time: f64| {
            let moved = bounds.transform(self.shift(time))?;
            Some(PixelRect::covering(
                moved.left() - DAMAGE_MARGIN,
                moved.top() - DAMAGE_MARGIN,
                moved.right() + DAMAGE_MARGIN,
                moved.bottom() + DAMAGE_MARGIN,
                size,
            ))
        };
        // A shift that cannot be worked out (not finite): everything, to be safe.
        Some(vec![at(from)?, at(to)?])
    }
}

fn is_safe(bbox: Option<tiny_skia::NonZeroRect>, t: Transform) -> bool {
    let Some(b) = bbox.and_then(|b| b.transform(t)) else {
        return false;
    };
    [b.left(), b.top(), b.right(), b.bottom()]
        .iter()
        .all(|v| v.abs() <= SAFE_DEVICE_COORDINATE)
}

/// Renders `tree` moved by `scene` (in display space) into `target`. A document within
/// ±2^24 device pixels is rendered by `resvg::render` as it is. Otherwise groups are opened
/// until what is left is either within range or a single element; a path out of range is
/// clamped into the guard band by the [`Canvas`] (exact for what is visible); anything else
/// out of range (an image) is skipped with a warning. A group that had to be opened loses its
/// own opacity, mask and filter.
pub fn render_guarded(tree: &usvg::Tree, scene: Transform, canvas: &mut Canvas<'_>) {
    let device = canvas.tiny_skia_transform(scene);
    if is_safe(tree.root().abs_layer_bounding_box(), device) {
        resvg::render(tree, device, canvas.pixmap());
        return;
    }
    for node in tree.root().children() {
        render_node_guarded(node, Transform::identity(), scene, canvas);
    }
}

fn render_node_guarded(
    node: &usvg::Node,
    parent: Transform,
    scene: Transform,
    canvas: &mut Canvas<'_>,
) {
    let device = canvas.tiny_skia_transform(scene);
    let bbox = node.abs_layer_bounding_box();
    if is_safe(bbox, device) {
        if let Some(b) = bbox {
            // render_node renders the node alone, translated by minus its layer box.
            let ts = device.pre_concat(parent).pre_translate(b.x(), b.y());
            resvg::render_node(node, ts, canvas.pixmap());
        }
        return;
    }
    match node {
        usvg::Node::Group(group) => {
            for child in group.children() {
                render_node_guarded(child, group.abs_transform(), scene, canvas);
            }
        }
        usvg::Node::Text(text) => {
            for child in text.flattened().children() {
                render_node_guarded(child, text.flattened().abs_transform(), scene, canvas);
            }
        }
        usvg::Node::Path(path) => {
            let transform = scene.pre_concat(path.abs_transform());
            draw_path_clamped(path, transform, canvas);
        }
        usvg::Node::Image(_) => eprintln!(
            "warning: skipped an SVG image '{}' reaching beyond ±2^24 pixels",
            node.id()
        ),
    }
}

/// Draws an SVG path through the `Canvas`, which clamps it into the guard band: the same
/// fill and stroke as resvg, in the same order. Patterns need resvg's own renderer and are
/// skipped with a warning.
fn draw_path_clamped(path: &usvg::Path, transform: Transform, canvas: &mut Canvas<'_>) {
    if !path.is_visible() {
        return;
    }
    let anti_alias = path.rendering_mode().use_shape_antialiasing();
    let fill = |canvas: &mut Canvas<'_>| {
        let Some(fill) = path.fill() else { return };
        let Some(paint) = paint(fill.paint(), fill.opacity(), anti_alias, path) else {
            return;
        };
        let rule = match fill.rule() {
            usvg::FillRule::NonZero => tiny_skia::FillRule::Winding,
            usvg::FillRule::EvenOdd => tiny_skia::FillRule::EvenOdd,
        };
        canvas.fill_path(path.data(), &paint, rule, transform);
    };
    let stroke = |canvas: &mut Canvas<'_>| {
        let Some(stroke) = path.stroke() else { return };
        let Some(paint) = paint(stroke.paint(), stroke.opacity(), anti_alias, path) else {
            return;
        };
        canvas.stroke_path(path.data(), &paint, &stroke.to_tiny_skia(), transform);
    };
    if path.paint_order() == usvg::PaintOrder::FillAndStroke {
        fill(canvas);
        stroke(canvas);
    } else {
        stroke(canvas);
        fill(canvas);
    }
}

/// resvg's conversion of a paint server, for colours and gradients.
fn paint(
    server: &usvg::Paint,
    opacity: usvg::Opacity,
    anti_alias: bool,
    path: &usvg::Path,
) -> Option<tiny_skia::Paint<'static>> {
    let mut paint = tiny_skia::Paint {
        anti_alias,
        ..tiny_skia::Paint::default()
    };
    fn stops(
        g: &usvg::BaseGradient,
        opacity: usvg::Opacity,
    ) -> (tiny_skia::SpreadMode, Vec<tiny_skia::GradientStop>) {
        let mode = match g.spread_method() {
            usvg::SpreadMethod::Pad => tiny_skia::SpreadMode::Pad,
            usvg::SpreadMethod::Reflect => tiny_skia::SpreadMode::Reflect,
            usvg::SpreadMethod::Repeat => tiny_skia::SpreadMode::Repeat,
        };
        let stops = g
            .stops()
            .iter()
            .map(|s| {
                let c = s.color();
                let alpha = (s.opacity() * opacity).to_u8();
                let color = tiny_skia::Color::from_rgba8(c.red, c.green, c.blue, alpha);
                tiny_skia::GradientStop::new(s.offset().get(), color)
            })
            .collect();
        (mode, stops)
    }
    match server {
        usvg::Paint::Color(c) => paint.set_color_rgba8(c.red, c.green, c.blue, opacity.to_u8()),
        usvg::Paint::LinearGradient(g) => {
            let (mode, stops) = stops(g, opacity);
            paint.shader = tiny_skia::LinearGradient::new(
                (g.x1(), g.y1()).into(),
                (g.x2(), g.y2()).into(),
                stops,
                mode,
                g.transform(),
            )?;
        }
        usvg::Paint::RadialGradient(g) => {
            let (mode, stops) = stops(g, opacity);
            paint.shader = tiny_skia::RadialGradient::new(
                (g.fx(), g.fy()).into(),
                g.fr().get(),
                (g.cx(), g.cy()).into(),
                g.r().get(),
                stops,
                mode,
                g.transform(),
            )?;
        }
        usvg::Paint::Pattern(_) => {
            eprintln!(
                "warning: skipped the pattern of SVG path '{}' reaching beyond ±2^24 pixels",
                path.id()
            );
            return None;
        }
    }
    Some(paint)
}
