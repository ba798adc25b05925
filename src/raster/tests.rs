//! The scan converter's tests: exact coverage in every phase, and the arithmetic helpers.

use super::*;

/// Adds 1 to red wherever it covers: an additive colour.
struct Count;
impl Shade for Count {
    fn flat(&self) -> Option<[u8; 4]> {
        None
    }
    const ADDITIVE: bool = true;
    fn shade(&self, _: [f32; 3], _: i64, _: i64) -> [u8; 4] {
        [1, 0, 0, 0]
    }
}

fn coverage(w: usize, h: usize, n: i64, tris: &[[(f32, f32); 3]]) -> Vec<u8> {
    // Counts, per display pixel, how many triangles covered it, over all phases of n.
    let mut total = vec![0u8; w * h];
    for dy in 0..n {
        for dx in 0..n {
            let pw = (w as i64 + n - 1) / n;
            let ph = (h as i64 + n - 1) / n;
            let mut data = vec![0u8; (pw * ph * 4) as usize];
            let clip = PixelBox {
                x0: 0,
                y0: 0,
                x1: w as i64,
                y1: h as i64,
            };
            for t in tris {
                let v = t.map(|(x, y)| Fixed::snap(x, y).unwrap());
                let mut dst = Strided::new(data.as_mut_slice(), pw as usize, n, dx, dy);
                triangle(&mut dst, v, clip, &Count);
            }
            for py in 0..ph {
                for px in 0..pw {
                    let (x, y) = (n * px + dx, n * py + dy);
                    if x < w as i64 && y < h as i64 {
                        total[y as usize * w + x as usize] += data[((py * pw + px) * 4) as usize];
                    }
                }
            }
        }
    }
    total
}

#[test]
fn triangles_sharing_an_edge_cover_their_union_exactly_once_in_every_phase() {
    // A quad split along a diagonal through pixel centres and along edges on centres:
    // the hardest case for a fill rule.
    let quads = [
        [(1.0, 1.0), (9.0, 1.5), (8.5, 7.0), (1.5, 6.5)],
        [(0.5, 0.5), (8.5, 0.5), (8.5, 6.5), (0.5, 6.5)],
        [(2.5, 0.5), (9.5, 3.5), (4.5, 7.5), (0.5, 3.5)],
    ];
    for q in quads {
        for n in 1..=4 {
            let both = coverage(10, 8, n, &[[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
            let reversed = coverage(10, 8, n, &[[q[0], q[2], q[1]], [q[3], q[2], q[0]]]);
            assert!(
                both.iter().all(|&k| k <= 1),
                "n = {n}: a pixel covered twice"
            );
            assert_eq!(both, reversed, "winding must not matter");
            // The union is the same set as at full resolution.
            assert_eq!(
                both,
                coverage(10, 8, 1, &[[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            );
        }
    }
}

#[test]
fn a_convex_polygon_covers_exactly_what_its_fan_covers_in_every_phase() {
    // Rounded-rectangle-like and circle-like rims, with vertices on pixel centres and
    // edges through them, in both windings.
    let mut rims: Vec<Vec<(f32, f32)>> = vec![
        vec![
            (0.5, 2.5),
            (2.5, 0.5),
            (12.5, 0.5),
            (14.5, 2.5),
            (14.5, 9.5),
            (12.5, 11.5),
            (2.5, 11.5),
            (0.5, 9.5),
        ],
        (0..24)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 24.0;
                (7.3 + 6.1 * a.cos(), 6.2 + 5.4 * a.sin())
            })
            .collect(),
        vec![(1.0, 1.0), (14.0, 3.5), (9.5, 11.5)],
        vec![(3.5, 0.5), (11.5, 0.5), (11.5, 10.5), (3.5, 10.5)],
        // Long vertical sides, off the pixel grid and on it (rows a vertical edge bounds
        // alike), and a hexagon whose vertical sides meet slanted ones mid-row.
        vec![(2.3, 0.7), (13.7, 0.7), (13.7, 12.4), (2.3, 12.4)],
        vec![(4.0, 1.0), (12.0, 1.0), (12.0, 12.0), (4.0, 12.0)],
        vec![
            (8.0, 0.25),
            (14.5, 3.3),
            (14.5, 9.6),
            (8.0, 12.9),
            (1.5, 9.6),
            (1.5, 3.3),
        ],
    ];
    let reversed: Vec<_> = rims
        .iter()
        .map(|r| r.iter().rev().copied().collect())
        .collect();
    rims.extend(reversed);
    for rim in &rims {
        let fan: Vec<_> = (1..rim.len() - 1)
            .map(|i| [rim[0], rim[i], rim[i + 1]])
            .collect();
        let fixed: Vec<_> = rim
            .iter()
            .map(|&(x, y)| Fixed::snap(x, y).unwrap())
            .collect();
        let polygon = ConvexPolygon::new(&fixed).expect("convex");
        for n in 1..=4 {
            let by_fan = coverage(16, 13, n, &fan);
            let mut by_polygon = vec![0u8; 16 * 13];
            for dy in 0..n {
                for dx in 0..n {
                    let (pw, ph) = ((16 + n - 1) / n, (13 + n - 1) / n);
                    let mut data = vec![0u8; (pw * ph * 4) as usize];
                    let mut dst = Strided::new(data.as_mut_slice(), pw as usize, n, dx, dy);
                    polygon.fill(
                        &mut dst,
                        PixelBox {
                            x0: 0,
                            y0: 0,
                            x1: 16,
                            y1: 13,
                        },
                        [1, 0, 0, 0],
                    );
                    for py in 0..ph {
                        for px in 0..pw {
                            let (x, y) = (n * px + dx, n * py + dy);
                            if x < 16 && y < 13 {
                                by_polygon[(y * 16 + x) as usize] +=
                                    data[((py * pw + px) * 4) as usize];
                            }
                        }
                    }
                }
            }
            assert_eq!(by_polygon, by_fan, "n = {n}, rim {rim:?}");
        }
    }
    // Not convex: refused.
    let dart =
        [(0.0, 0.0), (10.0, 5.0), (0.0, 10.0), (4.0, 5.0)].map(|(x, y)| Fixed::snap(x, y).unwrap());
    assert!(ConvexPolygon::new(&dart).is_none());
}

/// Per display pixel of a `w x h` display, how often `polygon` filled it, over all
/// phases of `n`.
fn polygon_coverage(polygon: &ConvexPolygon, w: i64, h: i64, n: i64) -> Vec<u8> {
    let mut total = vec![0u8; (w * h) as usize];
    for dy in 0..n {
        for dx in 0..n {
            let (pw, ph) = ((w + n - 1) / n, (h + n - 1) / n);
            let mut data = vec![0u8; (pw * ph * 4) as usize];
            let mut dst = Strided::new(data.as_mut_slice(), pw as usize, n, dx, dy);
            let clip = PixelBox {
                x0: 0,
                y0: 0,
                x1: w,
                y1: h,
            };
            polygon.fill(&mut dst, clip, [1, 0, 0, 1]);
            for py in 0..ph {
                for px in 0..pw {
                    let (x, y) = (n * px + dx, n * py + dy);
                    if x < w && y < h {
                        total[(y * w + x) as usize] += data[((py * pw + px) * 4) as usize];
                    }
                }
            }
        }
    }
    total
}

#[test]
fn an_inscribed_rectangle_is_covered_and_hidden_pixels_are_skipped_in_every_phase() {
    let (w, h) = (40i64, 30i64);
    // Rounded rectangles of several radii, a circle, a thin sliver and a triangle, some
    // reaching past the display.
    let rounded = |x0: f32, y0: f32, x1: f32, y1: f32, r: f32| -> Vec<(f32, f32)> {
        let corners = [
            (x1 - r, y1 - r, 0.0),
            (x0 + r, y1 - r, 1.0),
            (x0 + r, y0 + r, 2.0),
        ];
        let mut rim = Vec::new();
        for (cx, cy, quarter) in corners.into_iter().chain([(x1 - r, y0 + r, 3.0)]) {
            for k in 0..=4 {
                let a = (quarter + k as f32 / 4.0) * std::f32::consts::FRAC_PI_2;
                rim.push((cx + r * a.cos(), cy + r * a.sin()));
            }
        }
        rim.dedup();
        rim
    };
    let rims = vec![
        rounded(2.3, 1.7, 35.2, 27.9, 4.0),
        rounded(-5.0, -3.0, 45.0, 12.0, 1.5),
        rounded(10.5, 10.5, 24.5, 20.5, 3.0),
        (0..32)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 32.0;
                (20.1 + 12.7 * a.cos(), 15.3 + 12.2 * a.sin())
            })
            .collect(),
        vec![(1.0, 1.0), (39.0, 2.0), (1.0, 3.2)],
        vec![(3.0, 2.0), (37.0, 8.0), (12.0, 28.0)],
    ];
    let mut tested = 0;
    for rim in &rims {
        let fixed: Vec<_> = rim
            .iter()
            .map(|&(x, y)| Fixed::snap(x, y).unwrap())
            .collect();
        let Some(polygon) = ConvexPolygon::new(&fixed) else {
            panic!("not convex: {rim:?}");
        };
        let full = polygon_coverage(&polygon, w, h, 1);
        let Some(r) = polygon.inscribed() else {
            continue;
        };
        tested += 1;
        for y in r.y0.max(0)..r.y1.min(h) {
            for x in r.x0.max(0)..r.x1.min(w) {
                assert_eq!(full[(y * w + x) as usize], 1, "({x},{y}) of {r:?}, {rim:?}");
            }
        }
        let mut hiding = polygon.clone();
        hiding.hide(r);
        hiding.hide(PixelBox {
            x0: 5,
            y0: 4,
            x1: 9,
            y1: 30,
        });
        let hidden = |x: i64, y: i64| {
            (r.x0..r.x1).contains(&x) && (r.y0..r.y1).contains(&y)
                || (5..9).contains(&x) && (4..30).contains(&y)
        };
        for n in 1..=4 {
            let got = polygon_coverage(&hiding, w, h, n);
            for y in 0..h {
                for x in 0..w {
                    let want = if hidden(x, y) {
                        0
                    } else {
                        full[(y * w + x) as usize]
                    };
                    assert_eq!(got[(y * w + x) as usize], want, "n {n} ({x},{y}) {rim:?}");
                }
            }
        }
    }
    assert!(
        tested >= 5,
        "only {tested} polygons had an inscribed rectangle"
    );
}

#[test]
fn a_fan_around_a_centre_on_a_pixel_centre_covers_each_pixel_once() {
    let c = (5.5, 4.5);
    let ring = [
        (0.5, 0.5),
        (5.5, 0.25),
        (10.0, 0.5),
        (10.0, 4.5),
        (10.0, 8.0),
        (5.5, 8.0),
        (0.5, 8.0),
        (0.5, 4.5),
    ];
    let tris: Vec<_> = (0..ring.len())
        .map(|k| [c, ring[k], ring[(k + 1) % ring.len()]])
        .collect();
    for n in 1..=4 {
        let cov = coverage(11, 9, n, &tris);
        assert!(cov.iter().all(|&k| k <= 1), "n = {n}");
    }
}

#[test]
fn snapping_refuses_non_finite_and_far_vertices() {
    assert!(Fixed::snap(f32::NAN, 0.0).is_none());
    assert!(Fixed::snap(0.0, f32::INFINITY).is_none());
    assert!(Fixed::snap(3e6, 0.0).is_none());
    assert_eq!(Fixed::snap(1.5, -2.0), Some(Fixed { x: 384, y: -512 }));
}

#[test]
fn packed_over_matches_the_per_channel_formula() {
    for sa in [0u32, 1, 77, 128, 254] {
        for d in [0u32, 1, 100, 200, 255] {
            for sc in [0, sa / 2, sa] {
                let s = u32::from_le_bytes([sc as u8, 0, sc as u8, sa as u8]);
                let dst = u32::from_le_bytes([d as u8, 255, (255 - d) as u8, d as u8]);
                let got = over(s, dst, 255 - sa).to_le_bytes();
                let want: Vec<u8> = dst
                    .to_le_bytes()
                    .iter()
                    .zip(s.to_le_bytes())
                    .map(|(&dc, sc)| sc + mul_div_255(u32::from(dc), 255 - sa) as u8)
                    .collect();
                assert_eq!(got.to_vec(), want, "sa {sa} d {d} sc {sc}");
            }
        }
    }
}

#[test]
fn span_blending_matches_pixel_blending() {
    for src in [
        [10u8, 20, 30, 40],
        [0, 0, 0, 96],
        [200, 100, 50, 254],
        [1, 1, 1, 1],
        // Additive: channels above alpha.
        [50, 0, 0, 0],
        [200, 100, 250, 10],
    ] {
        let mut span: Vec<u8> = (0..4 * 23).map(|k| (k * 37 % 256) as u8).collect();
        let mut each = span.clone();
        blend_span(&mut span, src);
        for px in each.chunks_exact_mut(4) {
            blend_any(px, src);
        }
        assert_eq!(span, each, "{src:?}");
    }
}

#[test]
fn word_saturating_add_matches_bytes() {
    let values = [0u8, 1, 5, 100, 127, 128, 129, 200, 254, 255];
    for &a in &values {
        for &b in &values {
            let (x, y) = (
                u32::from_le_bytes([a, b, a, 0]),
                u32::from_le_bytes([b, b, 255 - a, 0]),
            );
            let want = u32::from_le_bytes([
                a.saturating_add(b),
                b.saturating_add(b),
                a.saturating_add(255 - a),
                0,
            ]);
            assert_eq!(add_saturating(x, y), want, "{a} {b}");
        }
    }
}

#[test]
fn div_small_is_exact_over_its_whole_range() {
    for n in 1..=4i64 {
        for a in 0..1i64 << 24 {
            assert_eq!(div_small(a, reciprocal(n)), a / n, "{a} / {n}");
        }
    }
}

#[test]
fn first_inside_is_the_exact_ceiling() {
    for v in [-1i64, -255, -256, -257, -1 << 40, -(1 << 61) + 7, 0, 5] {
        for step in [1i64, 3, 256, 1024, 1 << 20] {
            let k = first_inside(v, step, 1.0 / step as f64);
            assert!(v + k * step >= 0, "v {v} step {step}");
            assert!(k == 0 || v + (k - 1) * step < 0, "v {v} step {step}");
        }
    }
}

#[test]
fn floor_and_round_match_the_library() {
    for x in [
        -2.5f32,
        -1.0,
        -0.5,
        -0.25,
        0.0,
        0.25,
        0.5,
        1.5,
        2.49,
        1e6 + 0.5,
        -7.75,
    ] {
        assert_eq!(floor(x), x.floor() as i64, "{x}");
        assert_eq!(round(x), (x + 0.5).floor() as i64, "{x}");
    }
}

#[test]
fn blend_is_source_over_premultiplied() {
    let mut d = [200, 100, 0, 255];
    blend(&mut d, [0, 0, 128, 128]);
    assert_eq!(d, [100, 50, 128, 255]);
    blend(&mut d, [1, 2, 3, 255]);
    assert_eq!(d, [1, 2, 3, 255]);
    // Additive colours add and saturate.
    let mut d = [200, 100, 0, 255];
    blend_any(&mut d, [100, 50, 20, 0]);
    assert_eq!(d, [255, 150, 20, 255]);
    let mut words = [0x00c8_6400u32];
    words.blend_any(0, [100, 50, 20, 0]);
    assert_eq!(words[0], 0x00ff_9614);
    assert_eq!(mul_div_255(255, 255), 255);
    assert_eq!(mul_div_255(128, 255), 128);
    assert_eq!(mul_div_255(0, 200), 0);
}
