//! SVG through resvg: huge and non-finite coordinates (tiny-skia panics on some of them, so
//! what is out of range is clamped into the guard band), filters, text with fonts that are
//! always there, and broken files.
#![cfg(feature = "scenes")]

use frameless::testing::scenes::Scene;
use frameless::{Compositor, Grid, Settings, Size};

use crate::svg;

/// A yellow marker circle at (32, 24) follows the hard element, to prove the rest renders.
fn document(hard: &str) -> String {
    format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="48">
        <rect width="64" height="48" fill="#3366cc"/>{hard}
        <circle cx="32" cy="24" r="8" fill="#ffff00"/></svg>"##
    )
}

fn render(svg_text: &str, n: u32) -> Option<Compositor> {
    let mut scene = svg::SvgScene::from_data(svg_text.as_bytes(), (0.0, 0.0), true).ok()?;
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

/// `polygon` clipped to the box `[-m, w + m] x [-m, h + m]` (Sutherland-Hodgman in `f64`), as
/// SVG path data: what a browser draws of a huge polygon, written small.
fn clipped_path(polygon: &[(f64, f64)], w: f64, h: f64, m: f64) -> String {
    let mut points = polygon.to_vec();
    let edges: [(usize, f64, bool); 4] = [
        (0, -m, true),
        (0, w + m, false),
        (1, -m, true),
        (1, h + m, false),
    ];
    for (axis, limit, keep_above) in edges {
        let inside = |p: &(f64, f64)| {
            let v = if axis == 0 { p.0 } else { p.1 };
            if keep_above { v >= limit } else { v <= limit }
        };
        let mut out = Vec::new();
        for k in 0..points.len() {
            let (a, b) = (points[k], points[(k + 1) % points.len()]);
            let (va, vb) = if axis == 0 { (a.0, b.0) } else { (a.1, b.1) };
            if inside(&a) {
                out.push(a);
            }
            if inside(&a) != inside(&b) {
                let t = (limit - va) / (vb - va);
                out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
        points = out;
    }
    let mut d = String::new();
    for (k, (x, y)) in points.iter().enumerate() {
        d.push_str(&format!("{}{x} {y} ", if k == 0 { 'M' } else { 'L' }));
    }
    d + "Z"
}

/// Renders `svg` at `n` until converged and returns its display.
fn converged(svg_text: &str, n: u32) -> frameless::DisplayImage {
    render(svg_text, n).expect("parses").display().clone()
}

fn differing(a: &frameless::DisplayImage, b: &frameless::DisplayImage) -> usize {
    crate::support::differing(a.pixels(), b.pixels())
}

#[test]
fn huge_polygons_draw_their_visible_part_as_a_browser_does() {
    // Triangles with corners near ±6.9e8 px: one covering the middle of the view, one whose
    // edges cross it. Each must look like the same triangle clipped small by hand.
    let triangles: [&[(f64, f64)]; 3] = [
        &[(-6.9e8, -6.9e8), (6.9e8, -6.9e8), (0.0, 6.9e8)],
        &[(-6.9e8, 40.0), (6.9e8, 10.0), (30.0, 6.9e8)],
        &[(3.0, 6.0), (11.0, 6.0), (11.0, -158758583.0)],
    ];
    for (k, triangle) in triangles.iter().enumerate() {
        let huge: String = triangle
            .iter()
            .enumerate()
            .map(|(i, (x, y))| format!("{}{x} {y} ", if i == 0 { 'M' } else { 'L' }))
            .collect();
        let small = clipped_path(triangle, 64.0, 48.0, 100.0);
        for n in 1..=4 {
            let shape = |d: &str| document(&format!(r##"<path d="{d}Z" fill="#aa2200"/>"##));
            let got = converged(&shape(&huge), n);
            let want = converged(&shape(small.trim_end_matches('Z')), n);
            // Edges at ±6.9e8 px are only as exact as f32 allows: a few edge pixels may differ.
            let off = differing(&got, &want);
            assert!(
                off <= 4,
                "triangle {k}, n = {n}: {off} pixels differ from its visible part"
            );
            let red = got.pixels().iter().filter(|&&p| p >> 16 > 0x80).count();
            assert!(red >= 40, "triangle {k}, n = {n}: only {red} pixels drawn");
        }
    }
}

#[test]
fn the_tiny_skia_167_file_renders_at_every_grid() {
    let file = r#"<svg height="32" viewBox="0 0 8.4.9" width="32" x="w" xmlns="http://www.w3.org/2000/svg"><g m=""><g><path d="m3 6h8v-158758583"/></g></g></svg>"#;
    for n in 1..=4 {
        let mut scene = svg::SvgScene::from_data(file.as_bytes(), (0.0, 0.0), true).unwrap();
        let mut c = Compositor::new(scene.size().unwrap(), Settings::new(Grid::new(n).unwrap()));
        for _ in 0..n * n {
            c.tick(|t| scene.paint(t, 0.0));
        }
        // The viewBox reads as "0 0 8.4 .9", a scale of 3.8: the visible part of the path is
        // everything right of x = 3 * 3.8, as a browser draws it; left of it stays white.
        let d = c.display();
        assert_eq!(d.pixel(20, 20), Some(0), "n = {n}");
        assert_eq!(d.pixel(31, 0), Some(0), "n = {n}");
        assert_eq!(d.pixel(6, 2), Some(0x00ff_ffff), "n = {n}");
    }
}

#[test]
fn a_filter_region_larger_than_its_layer_does_not_panic() {
    // resvg 0.45 panicked in feComposite's arithmetic operator when the filter region reached
    // past the clamped layer (fixed upstream from 0.48; the renderer uses 0.50).
    let file = r##"<svg viewBox="0 0 120 90" width="120" height="90" xmlns="http://www.w3.org/2000/svg">
        <filter id="tall" filterUnits="userSpaceOnUse" x="0" y="0" width="120" height="3000">
          <feComposite in="SourceGraphic" in2="SourceGraphic" operator="arithmetic" k2="1"/>
        </filter>
        <rect x="10" y="10" width="100" height="70" fill="#2e8b57" filter="url(#tall)"/></svg>"##;
    for n in 1..=4 {
        let mut scene = svg::SvgScene::from_data(file.as_bytes(), (0.0, 0.0), true).unwrap();
        let mut c = Compositor::new(scene.size().unwrap(), Settings::new(Grid::new(n).unwrap()));
        for _ in 0..n * n {
            c.tick(|t| scene.paint(t, 0.0));
        }
        // The arithmetic operator rounds: one level off seagreen is fine.
        let p = c.display().pixel(60, 45).unwrap();
        let [_, r, g, b] = p.to_be_bytes();
        let near = |v: u8, want: u8| v.abs_diff(want) <= 1;
        assert!(
            near(r, 0x2e) && near(g, 0x8b) && near(b, 0x57),
            "n = {n}: {p:06x}"
        );
    }
}

#[test]
fn svg_text_renders_even_with_no_fonts_installed() {
    // Generic and unknown families fall back to the bundled fonts, so this draws on any
    // machine: many dark pixels where the words are, none elsewhere.
    let bundled_only = std::sync::Arc::new(svg::font_database(false));
    let databases = [svg::fonts(), bundled_only];
    for (fonts, family) in databases
        .iter()
        .flat_map(|db| ["sans-serif", "serif", "monospace", "No Such Font"].map(|f| (db, f)))
    {
        let file = format!(
            r##"<svg width="160" height="40" xmlns="http://www.w3.org/2000/svg">
            <text x="6" y="28" font-family="{family}" font-size="24" fill="#000">frameless</text></svg>"##
        );
        let mut scene =
            svg::SvgScene::with_fonts(file.as_bytes(), (0.0, 0.0), true, fonts.clone()).unwrap();
        let mut c = Compositor::new(scene.size().unwrap(), Settings::new(Grid::new(2).unwrap()));
        for _ in 0..4 {
            c.tick(|t| scene.paint(t, 0.0));
        }
        let dark = c
            .display()
            .pixels()
            .iter()
            .filter(|&&p| p & 0xff < 128)
            .count();
        assert!(
            dark > 300,
            "{family}, {} faces: only {dark} dark pixels: the text was not drawn",
            fonts.len()
        );
    }
}

#[test]
fn broken_svg_files_are_errors() {
    for text in ["", "<svg", "not xml at all", "<svg><rect></svg>", "<html/>"] {
        let result = svg::SvgScene::from_data(text.as_bytes(), (0.0, 0.0), true);
        let message = result
            .err()
            .unwrap_or_else(|| panic!("{text:?} was accepted"));
        assert!(
            message.starts_with("not a valid SVG"),
            "{text:?}: {message}"
        );
    }
    let missing = svg::SvgScene::load(std::path::Path::new("/nonexistent.svg"), (0.0, 0.0), true);
    assert!(
        missing
            .err()
            .unwrap()
            .starts_with("cannot read /nonexistent.svg")
    );
}
