//! Huge and non-finite coordinates in SVG files: resvg 0.45 (tiny-skia 0.11) panics on some of
//! them, so the renderer's SVG scene skips what is out of range and renders the rest.

use frameless::scenes::Scene;
use frameless::{Compositor, Grid, Settings, Size};

#[path = "../examples/common/svg.rs"]
#[allow(
    dead_code,
    reason = "shared by the examples and tests, each uses a part"
)]
mod svg;

/// A yellow marker circle at (32, 24) follows the hard element, to prove the rest renders.
fn document(hard: &str) -> String {
    format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="48">
        <rect width="64" height="48" fill="#3366cc"/>{hard}
        <circle cx="32" cy="24" r="8" fill="#ffff00"/></svg>"##
    )
}

fn render(svg_text: &str, n: u32) -> Option<Compositor> {
    let mut scene = svg::SvgScene::from_data(svg_text.as_bytes(), (0.0, 0.0)).ok()?;
    let mut c = Compositor::new(
        Size::new(64, 48).unwrap(),
        Settings::new(Grid::new(n).unwrap()),
    );
    for _ in 0..n * n {
        c.tick(|t| scene.paint(t, 0.0));
    }
    Some(c)
}

const HARD: [&str; 9] = [
    // tiny-skia#167's reproduction, scaled as its odd viewBox scaled it.
    r#"<g transform="scale(3.8,35.5)"><path d="m3 6h8v-158758583"/></g>"#,
    r#"<path d="M3 6 h8 v-1e9 z" fill="red"/>"#,
    r##"<path d="M-1e9 -1e9 L 1e9 20 L 30 1e9 Z" fill="#00aa00" fill-opacity="0.3"/>"##,
    r#"<path d="M0 0 L 1e9 1e9 L 0 1e9" stroke="black" stroke-width="3" fill="none"/>"#,
    r#"<path d="M0 0 L 1e39 5 L 5 5 Z" fill="red"/>"#,
    r#"<g transform="scale(1e30)"><rect width="2" height="2" fill="red"/></g>"#,
    r#"<g transform="matrix(1e38 0 0 1e38 1e38 0)"><circle r="3" fill="red"/></g>"#,
    r#"<g transform="translate(1e9 1e9)"><rect width="4" height="4" fill="red"/></g>"#,
    r#"<rect x="-1e9" y="-1e9" width="2e9" height="2e9" fill="none" stroke="red" stroke-width="1e9"/>"#,
];

#[test]
fn huge_and_non_finite_svg_coordinates_never_panic_and_the_rest_renders() {
    for (k, hard) in HARD.iter().enumerate() {
        for n in 1..=4 {
            // A document that usvg refuses is a clear error, not a panic; here all parse.
            let c = render(&document(hard), n).unwrap_or_else(|| panic!("case {k} did not parse"));
            assert_eq!(
                c.display().pixel(32, 24),
                Some(0x00ff_ff00),
                "case {k}, n = {n}: the marker after the hard element is missing"
            );
        }
    }
}

#[test]
fn the_tiny_skia_167_file_renders_at_every_grid() {
    let file = r#"<svg height="32" viewBox="0 0 8.4.9" width="32" x="w" xmlns="http://www.w3.org/2000/svg"><g m=""><g><path d="m3 6h8v-158758583"/></g></g></svg>"#;
    for n in 1..=4 {
        let mut scene = svg::SvgScene::from_data(file.as_bytes(), (0.0, 0.0)).unwrap();
        let mut c = Compositor::new(scene.size().unwrap(), Settings::new(Grid::new(n).unwrap()));
        for _ in 0..n * n {
            c.tick(|t| scene.paint(t, 0.0));
        }
        // The out-of-range path is skipped; the document's white background remains.
        assert!(
            c.display().pixels().iter().all(|&p| p == 0x00ff_ffff),
            "n = {n}"
        );
    }
}

#[test]
fn broken_svg_files_are_errors() {
    for text in ["", "<svg", "not xml at all", "<svg><rect></svg>", "<html/>"] {
        let result = svg::SvgScene::from_data(text.as_bytes(), (0.0, 0.0));
        let message = result
            .err()
            .unwrap_or_else(|| panic!("{text:?} was accepted"));
        assert!(
            message.starts_with("not a valid SVG"),
            "{text:?}: {message}"
        );
    }
    let missing = svg::SvgScene::load(std::path::Path::new("/nonexistent.svg"), (0.0, 0.0));
    assert!(
        missing
            .err()
            .unwrap()
            .starts_with("cannot read /nonexistent.svg")
    );
}
