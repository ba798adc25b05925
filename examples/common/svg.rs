//! An SVG document as a frameless scene, rendered by resvg with a guard against huge
//! coordinates. Shared by the renderer example and the tests (`#[path]`-included).

use frameless::scenes::Scene;
use frameless::tiny_skia;
use frameless::{PhaseTarget, Size};
use resvg::tiny_skia as ts11;
use resvg::usvg;

/// Device coordinates beyond this are refused: tiny-skia 0.11 (inside resvg 0.45) shifts path
/// bounds left by 2 in `i32` for anti-aliasing and overflows past 2^29; 2^24 keeps a wide
/// margin while no real display comes near it.
const SAFE_DEVICE_COORDINATE: f32 = (1 << 24) as f32;

/// An SVG document moving at a constant velocity, rendered by resvg (which links tiny-skia
/// 0.11: it gets a 0.11 pixmap over the same phase-image bytes).
pub struct SvgScene {
    tree: usvg::Tree,
    velocity: (f32, f32),
}

impl SvgScene {
    /// Parses SVG bytes.
    pub fn from_data(data: &[u8], velocity: (f32, f32)) -> Result<SvgScene, String> {
        let tree = usvg::Tree::from_data(data, &usvg::Options::default())
            .map_err(|e| format!("not a valid SVG: {e}"))?;
        Ok(SvgScene { tree, velocity })
    }

    /// Reads and parses an SVG file.
    pub fn load(path: &std::path::Path, velocity: (f32, f32)) -> Result<SvgScene, String> {
        let data =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        SvgScene::from_data(&data, velocity).map_err(|e| format!("{} is {e}", path.display()))
    }

    /// The document's own size, rounded up to whole pixels.
    pub fn size(&self) -> Result<Size, String> {
        let s = self.tree.size();
        let (w, h) = (s.width().ceil(), s.height().ceil());
        Size::new(w as u32, h as u32).map_err(|e| format!("the SVG's own size: {e}; give --size"))
    }
}

impl Scene for SvgScene {
    fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
        target.canvas().fill(tiny_skia::Color::WHITE);
        let shift = tiny_skia::Transform::from_translate(
            (f64::from(self.velocity.0) * time) as f32,
            (f64::from(self.velocity.1) * time) as f32,
        );
        let t = target.tiny_skia_transform(shift);
        let t = ts11::Transform::from_row(t.sx, t.ky, t.kx, t.sy, t.tx, t.ty);
        let size = target.size();
        let Some(mut pixmap) =
            ts11::PixmapMut::from_bytes(target.data_mut(), size.width(), size.height())
        else {
            return;
        };
        render_guarded(&self.tree, t, &mut pixmap);
    }
}

fn is_safe(bbox: Option<ts11::NonZeroRect>, t: ts11::Transform) -> bool {
    let Some(b) = bbox.and_then(|b| b.transform(t)) else {
        return false;
    };
    [b.left(), b.top(), b.right(), b.bottom()]
        .iter()
        .all(|v| v.abs() <= SAFE_DEVICE_COORDINATE)
}

/// Renders `tree` with `t`, skipping (with a warning) every element whose device-space bounds
/// reach beyond ±2^24 pixels. A document within bounds is rendered by `resvg::render` as is.
/// Otherwise groups are opened until what is left is either safe or a single element; a group
/// that had to be opened loses its own opacity, mask and filter.
pub fn render_guarded(tree: &usvg::Tree, t: ts11::Transform, pixmap: &mut ts11::PixmapMut) {
    if is_safe(Some(tree.root().abs_layer_bounding_box()), t) {
        resvg::render(tree, t, pixmap);
        return;
    }
    for node in tree.root().children() {
        render_node_guarded(node, ts11::Transform::identity(), t, pixmap);
    }
}

fn render_node_guarded(
    node: &usvg::Node,
    parent: ts11::Transform,
    t: ts11::Transform,
    pixmap: &mut ts11::PixmapMut,
) {
    let bbox = node.abs_layer_bounding_box();
    if is_safe(bbox, t) {
        if let Some(b) = bbox {
            // render_node renders the node alone, translated by minus its layer box.
            let ts = t.pre_concat(parent).pre_translate(b.x(), b.y());
            resvg::render_node(node, ts, pixmap);
        }
    } else if let usvg::Node::Group(group) = node {
        for child in group.children() {
            render_node_guarded(child, group.abs_transform(), t, pixmap);
        }
    } else {
        eprintln!(
            "warning: skipped an SVG element '{}' reaching beyond ±2^24 pixels",
            node.id()
        );
    }
}
