//! Strided scan conversion: triangles and axis-aligned quads evaluated only at one phase's
//! sample positions, with exact integer edge functions so every grid converges bit-exactly.
//!
//! Vertices are snapped to 1/256 of a display pixel. Edge functions are then exact `i64`
//! values, and a pixel centre's edge values are the same whether the scan visits every pixel
//! (`n = 1`) or every n-th (a phase): the strided method of paper section 4.2, exact for any
//! sample pattern. The fill rule is top-left: a centre on an edge belongs to the triangle only
//! if the edge is a top or left edge, so triangles sharing an edge cover each pixel once.

/// Sub-pixel precision: 8 bits, 1/256 of a display pixel.
const SUBPIXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;
/// Vertices beyond this many display pixels from the origin are refused: the edge function
/// products then stay below 2^61 and cannot overflow.
pub(crate) const MAX_COORDINATE: f32 = (1 << 21) as f32;

/// A display-space vertex snapped to fixed point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Fixed {
    pub x: i64,
    pub y: i64,
}

impl Fixed {
    /// Snaps a display-space position, or `None` if it is not finite or too far out.
    pub(crate) fn snap(x: f32, y: f32) -> Option<Fixed> {
        let ok = |v: f32| v.is_finite() && v.abs() <= MAX_COORDINATE;
        (ok(x) && ok(y)).then(|| Fixed {
            x: round(x * ONE as f32),
            y: round(y * ONE as f32),
        })
    }
}

/// A rectangle of display pixels, end exclusive, already intersected with the display.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PixelBox {
    pub x0: i64,
    pub y0: i64,
    pub x1: i64,
    pub y1: i64,
}

/// A row-major store of pixels that premultiplied RGBA8 colours are blended over, source-over
/// in gamma space, as egui's backends blend.
///
/// Two stores: the phase image's premultiplied RGBA8 bytes (`[u8]`, four a pixel), and a
/// display's `0x00RRGGBB` words (`[u32]`, an opaque surface: alpha is not kept). The colour
/// channels come out the same in both, so a frame rasterized straight into a display equals
/// the same frame rasterized into a phase image and resolved.
pub(crate) trait Pixels {
    /// Blends `src`, plain premultiplied (no channel above alpha), over pixel `i`.
    fn blend(&mut self, i: usize, src: [u8; 4]);
    /// Blends any `src` over pixel `i`: channels above alpha (egui's additive colours) add
    /// and saturate.
    fn blend_any(&mut self, i: usize, src: [u8; 4]);
    /// Blends any `src` over pixels `run`.
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]);
}

impl Pixels for [u8] {
    #[inline(always)]
    fn blend(&mut self, i: usize, src: [u8; 4]) {
        blend(&mut self[4 * i..4 * i + 4], src);
    }

    #[inline(always)]
    fn blend_any(&mut self, i: usize, src: [u8; 4]) {
        blend_any(&mut self[4 * i..4 * i + 4], src);
    }

    #[inline(always)]
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]) {
        blend_span(&mut self[4 * run.start..4 * run.end], src);
    }
}

impl Pixels for [u32] {
    #[inline(always)]
    fn blend(&mut self, i: usize, src: [u8; 4]) {
        debug_assert!(is_premultiplied(src), "{src:?} is additive");
        let inv = 255 - u32::from(src[3]);
        let s = xrgb(src);
        let d = &mut self[i];
        *d = if inv == 0 { s } else { over(s, *d, inv) };
    }

    #[inline(always)]
    fn blend_any(&mut self, i: usize, src: [u8; 4]) {
        if is_premultiplied(src) {
            self.blend(i, src);
        } else {
            self[i] = xrgb_over_saturating(src, self[i]);
        }
    }

    #[inline(always)]
    fn blend_run(&mut self, run: std::ops::Range<usize>, src: [u8; 4]) {
        let inv = 255 - u32::from(src[3]);
        let s = xrgb(src);
        let words = &mut self[run];
        if inv == 0 {
            words.fill(s);
        } else if src[3] == 0 {
            // Purely additive (egui's striped rows): a saturating add of each channel.
            for d in words {
                *d = add_saturating(*d, s);
            }
        } else if !is_premultiplied(src) {
            for d in words {
                *d = xrgb_over_saturating(src, *d);
            }
        } else {
            for d in words {
                *d = over(s, *d, inv);
            }
        }
    }
}

/// The bytes of `a` and `b` added, each saturating at 255, in one word (SWAR).
#[inline(always)]
fn add_saturating(a: u32, b: u32) -> u32 {
    const LOW: u32 = 0x7f7f_7f7f;
    const HIGH: u32 = 0x8080_8080;
    // Each byte's low seven bits added, then its top bit: no carry crosses a byte.
    let sum = ((a & LOW) + (b & LOW)) ^ ((a ^ b) & HIGH);
    // A byte overflowed where both top bits were set, or one was and the sum's is not.
    let overflow = ((a & b) | ((a | b) & !sum)) & HIGH;
    // 0x80 in a byte becomes 0xff.
    sum | (overflow << 1).wrapping_sub(overflow >> 7)
}

/// [`over_saturating`] onto a `0x00RRGGBB` word.
fn xrgb_over_saturating(src: [u8; 4], d: u32) -> u32 {
    let [b, g, r, _] = d.to_le_bytes();
    xrgb(over_saturating(src, [r, g, b, 255]))
}

/// The colour channels of a premultiplied RGBA8 colour as a `0x00RRGGBB` word.
#[inline(always)]
fn xrgb(src: [u8; 4]) -> u32 {
    u32::from_le_bytes([src[2], src[1], src[0], 0])
}

/// A pixel store seen as a sparse view of the display: the pixels at one offset of every
/// `n x n` block (all of them for `n = 1`).
pub(crate) struct Strided<'a, P: ?Sized> {
    pub data: &'a mut P,
    pub stride: usize,
    pub n: i64,
    pub dx: i64,
    pub dy: i64,
    /// `2^32 / n` rounded up, for [`div_small`].
    recip: u64,
}

/// The reciprocal [`div_small`] multiplies by to divide by `n`.
fn reciprocal(n: i64) -> u64 {
    (1u64 << 32) / n as u64 + 1
}

/// `a / n` for `0 <= a < 2^24` and `n` in `1..=4`, by a multiply with `recip`, the
/// [`reciprocal`] of `n` (exact in that range; a 64-bit division costs tens of cycles, and
/// spans are found several times per item and tick).
#[inline(always)]
fn div_small(a: i64, recip: u64) -> i64 {
    debug_assert!((0..1 << 24).contains(&a));
    ((a as u64 * recip) >> 32) as i64
}

impl<'a, P: Pixels + ?Sized> Strided<'a, P> {
    /// The phase at offset `(dx, dy)` of an `n x n` grid, in `data` with rows of `stride`
    /// pixels.
    pub(crate) fn new(data: &'a mut P, stride: usize, n: i64, dx: i64, dy: i64) -> Self {
        debug_assert!((1..=4).contains(&n) && (0..n).contains(&dx) && (0..n).contains(&dy));
        Strided {
            data,
            stride,
            n,
            dx,
            dy,
            recip: reciprocal(n),
        }
    }

    /// The phase columns (or rows) whose display pixel lies in `lo..hi`, for
    /// `0 <= lo <= hi <= 2^24 - n` (clipped to the display).
    #[inline]
    fn span(&self, lo: i64, hi: i64, offset: i64) -> std::ops::Range<i64> {
        let first = div_small(lo - offset + self.n - 1, self.recip);
        let end = div_small(hi - offset + self.n - 1, self.recip);
        first..end.max(first)
    }

    /// The phase columns and rows of the samples in display pixels `bounds` and `clip`
    /// (`clip` inside the display), or `None` if there are none.
    #[inline]
    fn spans_in(
        &self,
        bounds: PixelBox,
        clip: PixelBox,
    ) -> Option<(std::ops::Range<i64>, std::ops::Range<i64>)> {
        let (x0, x1) = (bounds.x0.max(clip.x0), bounds.x1.min(clip.x1));
        let (y0, y1) = (bounds.y0.max(clip.y0), bounds.y1.min(clip.y1));
        if x0 >= x1 || y0 >= y1 {
            return None;
        }
        let cols = self.span(x0, x1, self.dx);
        let rows = self.span(y0, y1, self.dy);
        (!cols.is_empty() && !rows.is_empty()).then_some((cols, rows))
    }

    /// The index of phase pixel `(x, y)`.
    #[inline]
    fn index(&self, x: i64, y: i64) -> usize {
        y as usize * self.stride + x as usize
    }

    /// The indices of phase pixels `x0..x1` of row `y`.
    #[inline]
    fn run(&self, y: i64, x0: i64, x1: i64) -> std::ops::Range<usize> {
        let row = y as usize * self.stride;
        row + x0 as usize..row + x1 as usize
    }
}

/// What colour a covered sample gets. `weights` are the barycentric weights of the three
/// vertices (for quads: the sample's fractional position across the quad).
pub(crate) trait Shade {
    /// The colour of every sample, when it does not vary: lets spans be filled in one go.
    fn flat(&self) -> Option<[u8; 4]>;
    /// Whether shaded colours may have a channel above alpha (egui's additive colours).
    /// Otherwise [`shade`](Shade::shade) returns plain premultiplied colours, blended the
    /// fast way. A constant, so that the fast loops are compiled without the check.
    const ADDITIVE: bool = false;
    fn shade(&self, weights: [f32; 3], px: i64, py: i64) -> [u8; 4];
    /// Blends one row of an axis-aligned quad, the samples at display pixels `px0`,
    /// `px0 + n`, ... of row `py`, when the shader has a faster way than one [`shade`] call
    /// a sample; returns whether it did.
    ///
    /// [`shade`]: Shade::shade
    fn blend_quad_row<P: Pixels + ?Sized>(
        &self,
        _dst: &mut P,
        _run: std::ops::Range<usize>,
        _px0: i64,
        _n: i64,
        _py: i64,
    ) -> bool {
        false
    }
}

/// Blends one colour over a run of phase pixels.
#[inline(always)]
fn blend_span(row: &mut [u8], src: [u8; 4]) {
    if src[3] == 255 {
        for px in row.chunks_exact_mut(4) {
            px.copy_from_slice(&src);
        }
    } else if src[3] == 0 {
        // Purely additive (egui's striped rows): a saturating add, which vectorizes.
        for px in row.chunks_exact_mut(4) {
            for (d, s) in px.iter_mut().zip(src) {
                *d = d.saturating_add(s);
            }
        }
    } else if !is_premultiplied(src) {
        for px in row.chunks_exact_mut(4) {
            let d = [px[0], px[1], px[2], px[3]];
            px.copy_from_slice(&over_saturating(src, d));
        }
    } else {
        // Four pixels a step in 16-bit lanes: the loop compiles to SSE2 multiplies.
        let inv = 255 - u16::from(src[3]);
        let pattern: [u8; 16] = std::array::from_fn(|k| src[k % 4]);
        let mut chunks = row.chunks_exact_mut(16);
        for chunk in &mut chunks {
            for k in 0..16 {
                let t = u16::from(chunk[k]) * inv + 128;
                chunk[k] = pattern[k] + ((t + (t >> 8)) >> 8) as u8;
            }
        }
        let s = u32::from_le_bytes(src);
        for px in chunks.into_remainder().chunks_exact_mut(4) {
            let d = u32::from_le_bytes([px[0], px[1], px[2], px[3]]);
            px.copy_from_slice(&over(s, d, u32::from(inv)).to_le_bytes());
        }
    }
}

/// Whether no colour channel is above alpha: plain premultiplied, with no additive part, so
/// that [`over`] cannot carry out of a channel.
#[inline(always)]
pub(crate) fn is_premultiplied(c: [u8; 4]) -> bool {
    c[0] <= c[3] && c[1] <= c[3] && c[2] <= c[3]
}

/// Source-over for a colour with an additive part (a channel above alpha, as egui's
/// `Color32::additive` and `from_additive_luminance` make: alpha 0 adds the colour): each
/// channel saturates at 255, as a GPU's framebuffer does. The rare path.
#[inline(never)]
fn over_saturating(s: [u8; 4], d: [u8; 4]) -> [u8; 4] {
    let inv = 255 - u32::from(s[3]);
    std::array::from_fn(|k| (u32::from(s[k]) + mul_div_255(u32::from(d[k]), inv)).min(255) as u8)
}

/// Makes a colour plain premultiplied (no channel above alpha): rounding in interpolation can
/// put a channel a level above alpha, where egui's colours are not additive.
#[inline(always)]
pub(crate) fn premultiplied(c: [u8; 4]) -> [u8; 4] {
    [c[0].min(c[3]), c[1].min(c[3]), c[2].min(c[3]), c[3]]
}

/// `s + d * inv / 255` on all four channels at once, two 16-bit lanes at a time; the same
/// rounding as [`mul_div_255`] per channel. `s` must be plain premultiplied
/// ([`is_premultiplied`]).
#[inline(always)]
fn over(s: u32, d: u32, inv: u32) -> u32 {
    let lanes = |x: u32| {
        let t = x * inv + 0x0080_0080;
        ((t + ((t >> 8) & 0x00ff_00ff)) >> 8) & 0x00ff_00ff
    };
    let rb = lanes(d & 0x00ff_00ff);
    let ag = lanes((d >> 8) & 0x00ff_00ff);
    s + (rb | (ag << 8))
}

/// Source-over for any RGBA8 colour: [`blend`], or for channels above alpha (egui's
/// additive colours) [`over_saturating`].
#[inline(always)]
pub(crate) fn blend_any(dst: &mut [u8], src: [u8; 4]) {
    if is_premultiplied(src) {
        blend(dst, src);
    } else {
        let d = [dst[0], dst[1], dst[2], dst[3]];
        dst.copy_from_slice(&over_saturating(src, d));
    }
}

/// Source-over for plain premultiplied RGBA8, in gamma space, as egui's backends blend.
#[inline(always)]
pub(crate) fn blend(dst: &mut [u8], src: [u8; 4]) {
    debug_assert!(is_premultiplied(src), "{src:?} is additive");
    let inv = 255 - u32::from(src[3]);
    if inv == 0 {
        dst.copy_from_slice(&src);
        return;
    }
    let d = u32::from_le_bytes([dst[0], dst[1], dst[2], dst[3]]);
    dst.copy_from_slice(&over(u32::from_le_bytes(src), d, inv).to_le_bytes());
}

/// `a * b / 255`, rounded, for `a, b <= 255`.
#[inline(always)]
pub(crate) fn mul_div_255(a: u32, b: u32) -> u32 {
    let x = a * b + 128;
    (x + (x >> 8)) >> 8
}

/// `x` in `0.0..=255.0` rounded to the nearest level (ties to even), by the float adder: with
/// 2^23 added, the units are the low mantissa bits. Unlike `x as u8` this needs no
/// saturating conversion, so four channels compile to a few vector instructions. NaN gives 0.
#[inline(always)]
pub(crate) fn level_of(x: f32) -> u8 {
    debug_assert!(
        x.is_nan() || (0.0..=255.0).contains(&x),
        "{x} is not a level"
    );
    (x + 8_388_608.0).to_bits() as u8
}

/// `floor(x)` for finite `x` within `i64`, without a library call (the baseline x86-64
/// target has no rounding instruction).
#[inline(always)]
pub(crate) fn floor(x: f32) -> i64 {
    let i = x as i64;
    i - i64::from((i as f32) > x)
}

/// `x` rounded half up, for finite `x`.
#[inline(always)]
pub(crate) fn round(x: f32) -> i64 {
    floor(x + 0.5)
}

/// The least `k >= 0` with `v + k * step >= 0`, for `step > 0`: `ceil(-v / step)`, estimated
/// in `f64` (a multiply, not a 64-bit division) and then corrected exactly in integers.
/// For `step < 0` callers pass `(-v - 1, -step)`, which turns `v + k * step >= 0` into
/// `k < first_inside(-v - 1, -step)`.
#[inline(always)]
fn first_inside(v: i64, step: i64, inv_step: f64) -> i64 {
    if v >= 0 {
        return 0;
    }
    let estimate = -(v as f64) * inv_step;
    let mut k = estimate as i64;
    while v + k * step < 0 {
        k += 1;
    }
    while k > 0 && v + (k - 1) * step >= 0 {
        k -= 1;
    }
    k
}

/// Triangles at most this many phase columns wide are scanned by testing every column of a
/// row, not by solving for the run's ends (cheaper for a few columns).
const NARROW: i64 = 8;

/// One edge's function `(q - p) x (s - p)` in the form `origin + step_x * s.x + step_y * s.y`,
/// positive inside, and the top-left rule's bias (`-1` on edges that exclude their centres).
#[derive(Clone, Copy, Debug)]
struct Edge {
    step_x: i64,
    step_y: i64,
    origin: i64,
    bias: i64,
    /// `1 / (step_x * ONE)`, 0 for a horizontal edge: divided by `n` it estimates where the
    /// edge crosses a row, in phase columns, without a division per tick.
    inv_step: f64,
}

/// A triangle ready to scan: everything that does not depend on the phase, worked out once.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Triangle {
    edges: [Edge; 3],
    /// Display pixels whose centres may be inside, end exclusive (not clipped).
    bounds: PixelBox,
    inv_area: f32,
    /// The second and third vertices were swapped to make the area positive: the shader's
    /// weights are swapped back, so that each weight belongs to the vertex it was given for.
    swapped: bool,
}

impl Triangle {
    /// Sets up a triangle, or `None` for a degenerate (zero-area) one. Either winding works.
    pub(crate) fn new(v: [Fixed; 3]) -> Option<Triangle> {
        let [a, mut b, mut c] = v;
        let mut area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if area == 0 {
            return None;
        }
        let swapped = area < 0;
        if swapped {
            // egui does not keep one winding order; make every triangle positive.
            std::mem::swap(&mut b, &mut c);
            area = -area;
        }
        // Top-left rule: an edge is inclusive when it goes up (dy < 0), or is horizontal going
        // right (with positive area and y down, that is the top edge).
        let edge = edge_of;
        let (min_x, max_x) = (a.x.min(b.x).min(c.x), a.x.max(b.x).max(c.x));
        let (min_y, max_y) = (a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y));
        // Pixel X has its centre at X*ONE + HALF; it can be inside when min <= centre <= max.
        let first = |min: i64| (min - HALF + ONE - 1).div_euclid(ONE);
        let end = |max: i64| (max - HALF).div_euclid(ONE) + 1;
        Some(Triangle {
            edges: [edge(b, c), edge(c, a), edge(a, b)],
            bounds: PixelBox {
                x0: first(min_x),
                y0: first(min_y),
                x1: end(max_x),
                y1: end(max_y),
            },
            inv_area: 1.0 / area as f32,
            swapped,
        })
    }

    /// Draws the triangle into the phase, shading covered samples inside `clip`.
    pub(crate) fn draw<P: Pixels + ?Sized, S: Shade>(
        &self,
        dst: &mut Strided<'_, P>,
        clip: PixelBox,
        shade: &S,
    ) {
        let Some((cols, rows)) = dst.spans_in(self.bounds, clip) else {
            return;
        };
        let edges = &self.edges;
        let inv_area = self.inv_area;
        let n = dst.n;
        let flat = shade.flat();
        let sample = |col: i64, offset: i64| (n * col + offset) * ONE + HALF;
        let step = [
            edges[0].step_x * n * ONE,
            edges[1].step_x * n * ONE,
            edges[2].step_x * n * ONE,
        ];
        let inv_n = 1.0 / n as f64;
        let inv_step = [0, 1, 2].map(|k| edges[k].inv_step * inv_n);
        let px0 = sample(cols.start, dst.dx);
        // Edge values at (px0, 0); each row adds step_y * py.
        let base = [
            edges[0].origin + edges[0].step_x * px0,
            edges[1].origin + edges[1].step_x * px0,
            edges[2].origin + edges[2].step_x * px0,
        ];
        let width = cols.end - cols.start;
        for y in rows {
            let py = sample(y, dst.dy);
            let e0 = [
                base[0] + edges[0].step_y * py,
                base[1] + edges[1].step_y * py,
                base[2] + edges[2].step_y * py,
            ];
            // The samples inside all three edges form one run of columns; find it exactly.
            // Column cols.start + k is inside edge i when e0[i] + bias[i] + k * step[i] >= 0.
            let (lo, hi) = if width <= NARROW {
                // Few columns (egui's feathering strips): test each, three adds a column.
                let mut v = [0, 1, 2].map(|k| e0[k] + edges[k].bias);
                let (mut lo, mut hi) = (width, 0);
                for k in 0..width {
                    if (v[0] | v[1] | v[2]) >= 0 {
                        lo = lo.min(k);
                        hi = k + 1;
                    }
                    v = [v[0] + step[0], v[1] + step[1], v[2] + step[2]];
                }
                (lo, hi)
            } else {
                let mut lo = 0i64;
                let mut hi = width; // exclusive
                for k in 0..3 {
                    let v = e0[k] + edges[k].bias;
                    let st = step[k];
                    if st > 0 {
                        lo = lo.max(first_inside(v, st, inv_step[k]));
                    } else if st < 0 {
                        hi = hi.min(first_inside(-v - 1, -st, -inv_step[k]));
                    } else if v < 0 {
                        hi = lo;
                    }
                }
                (lo, hi)
            };
            if lo >= hi {
                continue;
            }
            let (x0, x1) = (cols.start + lo, cols.start + hi);
            if let Some(colour) = flat {
                let run = dst.run(y, x0, x1);
                dst.data.blend_run(run, colour);
                continue;
            }
            let mut e = [
                e0[0] + lo * step[0],
                e0[1] + lo * step[1],
                e0[2] + lo * step[2],
            ];
            // Edge (b, c) weighs a, (c, a) weighs b, (a, b) weighs c, after the swap.
            let (wb, wc) = if self.swapped { (2, 1) } else { (1, 2) };
            for x in x0..x1 {
                let weights = [
                    e[0] as f32 * inv_area,
                    e[wb] as f32 * inv_area,
                    e[wc] as f32 * inv_area,
                ];
                let colour = shade.shade(weights, n * x + dst.dx, n * y + dst.dy);
                let i = dst.index(x, y);
                if S::ADDITIVE {
                    dst.data.blend_any(i, colour);
                } else {
                    dst.data.blend(i, colour);
                }
                e[0] += step[0];
                e[1] += step[1];
                e[2] += step[2];
            }
        }
    }
}

/// The most rectangles a [`ConvexPolygon`] skips as hidden.
pub(crate) const MAX_HIDDEN: usize = 3;

/// A boundary edge of a convex polygon with the rows (pixel centres) it spans.
#[derive(Clone, Copy, Debug)]
struct ChainEdge {
    edge: Edge,
    /// Fixed-point y where the edge starts (its top).
    y0: i64,
    /// Fixed-point y where it ends (its bottom).
    y1: i64,
}

/// A flat-coloured convex polygon (what egui's fan of a rounded rectangle or circle fill is),
/// scanned a row at a time from its active boundary edges instead of once per fan triangle.
/// It uses exactly the fan's boundary edge functions and biases, so it covers exactly the
/// pixels the fan's triangles cover.
#[derive(Clone, Debug)]
pub(crate) struct ConvexPolygon {
    /// Edges going up (inside to their right: lower bounds on x), by y.
    left: Vec<ChainEdge>,
    /// Edges going down (upper bounds on x), by y.
    right: Vec<ChainEdge>,
    /// Horizontal edges: each row is wholly inside or outside them.
    level: Vec<Edge>,
    bounds: PixelBox,
    /// Display pixels that a later opaque item overwrites whatever is under them: not
    /// drawn (see [`ConvexPolygon::hide`]).
    hidden: Vec<PixelBox>,
}

impl ConvexPolygon {
    /// The polygon through `v` (a fan's apex first, then its rim), or `None` unless it is
    /// strictly convex with one winding (then the caller draws the triangles instead).
    pub(crate) fn new(v: &[Fixed]) -> Option<ConvexPolygon> {
        let k = v.len();
        if k < 3 {
            return None;
        }
        let cross =
            |a: Fixed, b: Fixed, c: Fixed| (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        let sign = cross(v[0], v[1], v[2]).signum();
        if sign == 0 {
            return None;
        }
        for i in 0..k {
            if cross(v[i], v[(i + 1) % k], v[(i + 2) % k]).signum() != sign {
                return None;
            }
        }
        // Turning must sum to one revolution: a strictly convex, simple polygon.
        let mut angle = 0.0f64;
        for i in 0..k {
            let (a, b, c) = (v[i], v[(i + 1) % k], v[(i + 2) % k]);
            let (d1, d2) = (
                ((b.x - a.x) as f64, (b.y - a.y) as f64),
                ((c.x - b.x) as f64, (c.y - b.y) as f64),
            );
            angle += (d1.0 * d2.1 - d1.1 * d2.0).atan2(d1.0 * d2.0 + d1.1 * d2.1);
        }
        if (angle.abs() - std::f64::consts::TAU).abs() > 1e-3 {
            return None;
        }
        let mut polygon = ConvexPolygon {
            left: Vec::new(),
            right: Vec::new(),
            level: Vec::new(),
            bounds: PixelBox {
                x0: 0,
                y0: 0,
                x1: 0,
                y1: 0,
            },
            hidden: Vec::new(),
        };
        let (mut min_x, mut max_x, mut min_y, mut max_y) = (i64::MAX, i64::MIN, i64::MAX, i64::MIN);
        for i in 0..k {
            // Walk so that the area is positive, as Triangle does.
            let (p, q) = if sign > 0 {
                (v[i], v[(i + 1) % k])
            } else {
                (v[(i + 1) % k], v[i])
            };
            let edge = edge_of(p, q);
            let chain = ChainEdge {
                edge,
                y0: p.y.min(q.y),
                y1: p.y.max(q.y),
            };
            match edge.step_x {
                s if s > 0 => polygon.left.push(chain),
                s if s < 0 => polygon.right.push(chain),
                _ => polygon.level.push(edge),
            }
            min_x = min_x.min(p.x);
            max_x = max_x.max(p.x);
            min_y = min_y.min(p.y);
            max_y = max_y.max(p.y);
        }
        polygon.left.sort_by_key(|e| e.y0);
        polygon.right.sort_by_key(|e| e.y0);
        polygon.bounds = PixelBox {
            x0: (min_x - HALF + ONE - 1).div_euclid(ONE),
            y0: (min_y - HALF + ONE - 1).div_euclid(ONE),
            x1: (max_x - HALF).div_euclid(ONE) + 1,
            y1: (max_y - HALF).div_euclid(ONE) + 1,
        };
        Some(polygon)
    }

    /// Display pixels whose centres may be inside, end exclusive.
    pub(crate) fn bounds(&self) -> PixelBox {
        self.bounds
    }

    /// Whether the centre of display pixel `(x, y)` is inside, by the fill rule.
    fn covers(&self, x: i64, y: i64) -> bool {
        let (cx, cy) = (x * ONE + HALF, y * ONE + HALF);
        let inside = |e: &Edge| e.origin + e.step_x * cx + e.step_y * cy + e.bias >= 0;
        self.left.iter().all(|c| inside(&c.edge))
            && self.right.iter().all(|c| inside(&c.edge))
            && self.level.iter().all(inside)
    }

    /// A rectangle of display pixels that the polygon covers entirely, found by shrinking
    /// its bounds evenly until all four corner pixels are covered (the polygon is convex, so
    /// then every pixel between them is), or `None`.
    pub(crate) fn inscribed(&self) -> Option<PixelBox> {
        let b = self.bounds;
        let shrunk = |k: i64| PixelBox {
            x0: b.x0 + k,
            y0: b.y0 + k,
            x1: b.x1 - k,
            y1: b.y1 - k,
        };
        let fits = |r: PixelBox| {
            r.x0 < r.x1
                && r.y0 < r.y1
                && [
                    (r.x0, r.y0),
                    (r.x1 - 1, r.y0),
                    (r.x0, r.y1 - 1),
                    (r.x1 - 1, r.y1 - 1),
                ]
                .iter()
                .all(|&(x, y)| self.covers(x, y))
        };
        // Fitting is monotonic in the shrink: search for the least that fits, up to the most
        // that leaves a pixel.
        let (mut lo, mut hi) = (0, ((b.x1 - b.x0).min(b.y1 - b.y0) - 1) / 2);
        if !fits(shrunk(hi)) {
            return None;
        }
        while lo < hi {
            let mid = (lo + hi) / 2;
            if fits(shrunk(mid)) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        Some(shrunk(lo))
    }

    /// Marks display pixels `rect` as overwritten by a later opaque item: they are skipped,
    /// which changes nothing that is shown (an opaque colour replaces whatever is under it)
    /// and saves blending them. At most [`MAX_HIDDEN`] rectangles are kept; returns whether
    /// this one was.
    pub(crate) fn hide(&mut self, rect: PixelBox) -> bool {
        let room = self.hidden.len() < MAX_HIDDEN;
        if room {
            self.hidden.push(rect);
        }
        room
    }

    /// Forgets the hidden rectangles (to compare against drawing everything).
    #[cfg(test)]
    pub(crate) fn unhide(&mut self) {
        self.hidden.clear();
    }

    /// Fills the polygon with one colour in the phase, inside `clip`.
    pub(crate) fn fill<P: Pixels + ?Sized>(
        &self,
        dst: &mut Strided<'_, P>,
        clip: PixelBox,
        colour: [u8; 4],
    ) {
        if self.left.is_empty() || self.right.is_empty() {
            return;
        }
        let Some((cols, rows)) = dst.spans_in(self.bounds, clip) else {
            return;
        };
        let n = dst.n;
        let px0 = (n * cols.start + dst.dx) * ONE + HALF;
        let width = cols.end - cols.start;
        let column_step = n * ONE;
        // The bound one edge puts on the run of columns in row `py`.
        let inv_n = 1.0 / n as f64;
        let bound = |e: &Edge, py: i64, lo: &mut i64, hi: &mut i64| {
            let v = e.origin + e.step_x * px0 + e.step_y * py + e.bias;
            let st = e.step_x * column_step;
            if st > 0 {
                *lo = (*lo).max(first_inside(v, st, e.inv_step * inv_n));
            } else {
                *hi = (*hi).min(first_inside(-v - 1, -st, -e.inv_step * inv_n));
            }
        };
        // The hidden rectangles in phase columns, with their display rows.
        let mut hidden: [(std::ops::Range<i64>, std::ops::Range<i64>); MAX_HIDDEN] =
            Default::default();
        let mut count = 0;
        for h in &self.hidden {
            let (x0, x1) = (h.x0.clamp(clip.x0, clip.x1), h.x1.clamp(clip.x0, clip.x1));
            let (rows, cols) = (h.y0..h.y1, dst.span(x0, x1.max(x0), dst.dx));
            if !rows.is_empty() && !cols.is_empty() {
                hidden[count] = (rows, cols);
                count += 1;
            }
        }
        let hidden = &hidden[..count];
        let (mut li, mut ri) = (0usize, 0usize);
        // Per side, a vertical active edge's index and the bound it puts on every row.
        let mut cached = [(usize::MAX, 0i64); 2];
        for y in rows {
            let py = (n * y + dst.dy) * ONE + HALF;
            if self
                .level
                .iter()
                .any(|e| e.origin + e.step_y * py + e.bias < 0)
            {
                continue;
            }
            // The active edge on each side is the last that starts at or above this row; its
            // neighbours are checked too, for rows that pass exactly through a vertex.
            while li + 1 < self.left.len() && self.left[li + 1].y0 <= py {
                li += 1;
            }
            while ri + 1 < self.right.len() && self.right[ri + 1].y0 <= py {
                ri += 1;
            }
            let (mut lo, mut hi) = (0i64, width);
            for (side, chain, at) in [(0, &self.left, li), (1, &self.right, ri)] {
                let active = &chain[at];
                if active.y0 < py && py < active.y1 {
                    // Strictly between the active edge's ends, it alone bounds the row: every
                    // other edge's line passes on the outside of it (the polygon is strictly
                    // convex). A vertical edge bounds every row alike.
                    if active.edge.step_y == 0 && cached[side].0 == at {
                        let b = cached[side].1;
                        if side == 0 {
                            lo = lo.max(b)
                        } else {
                            hi = hi.min(b)
                        }
                        continue;
                    }
                    let (mut l, mut h) = (0, width);
                    bound(&active.edge, py, &mut l, &mut h);
                    if active.edge.step_y == 0 {
                        cached[side] = (at, if side == 0 { l } else { h });
                    }
                    (lo, hi) = (lo.max(l), hi.min(h));
                    continue;
                }
                // Through a vertex: the active edge's neighbours are checked too.
                for e in &chain[at.saturating_sub(1)..(at + 2).min(chain.len())] {
                    bound(&e.edge, py, &mut lo, &mut hi);
                }
            }
            if lo < hi {
                let py = n * y + dst.dy;
                blend_run_except(dst, y, py, cols.start + lo..cols.start + hi, hidden, colour);
            }
        }
    }
}

/// Blends `colour` over phase columns `run` of phase row `y` (display row `py`), except where
/// a hidden rectangle (display rows, phase columns) covers them.
fn blend_run_except<P: Pixels + ?Sized>(
    dst: &mut Strided<'_, P>,
    y: i64,
    py: i64,
    run: std::ops::Range<i64>,
    hidden: &[(std::ops::Range<i64>, std::ops::Range<i64>)],
    colour: [u8; 4],
) {
    if run.is_empty() {
        return;
    }
    match hidden.split_first() {
        None => {
            let run = dst.run(y, run.start, run.end);
            dst.data.blend_run(run, colour);
        }
        Some(((rows, cols), rest)) => {
            if !rows.contains(&py) || cols.end <= run.start || run.end <= cols.start {
                blend_run_except(dst, y, py, run, rest, colour);
            } else {
                let (left, right) = (run.start..cols.start, cols.end..run.end);
                blend_run_except(dst, y, py, left, rest, colour);
                blend_run_except(dst, y, py, right, rest, colour);
            }
        }
    }
}

/// The edge function of `p -> q` with the top-left rule's bias, for a positive-area walk.
fn edge_of(p: Fixed, q: Fixed) -> Edge {
    let (ex, ey) = (q.x - p.x, q.y - p.y);
    let inclusive = ey < 0 || (ey == 0 && ex > 0);
    Edge {
        step_x: -ey,
        step_y: ex,
        origin: -ex * p.y + ey * p.x,
        bias: if inclusive { 0 } else { -1 },
        inv_step: if ey == 0 {
            0.0
        } else {
            1.0 / (-ey * ONE) as f64
        },
    }
}

/// Draws one triangle into the phase, shading covered samples inside `clip`.
/// Degenerate (zero-area) triangles draw nothing.
#[cfg(test)]
pub(crate) fn triangle<P: Pixels + ?Sized>(
    dst: &mut Strided<'_, P>,
    v: [Fixed; 3],
    clip: PixelBox,
    shade: &impl Shade,
) {
    if let Some(t) = Triangle::new(v) {
        t.draw(dst, clip, shade);
    }
}

/// The display pixels an axis-aligned quad from `lo` to `hi` covers, end exclusive.
pub(crate) fn quad_bounds(lo: Fixed, hi: Fixed) -> PixelBox {
    // Pixel X is inside when lo.x <= X*ONE + HALF < hi.x.
    let first = |v: i64| (v - HALF + ONE - 1).div_euclid(ONE);
    PixelBox {
        x0: first(lo.x),
        y0: first(lo.y),
        x1: first(hi.x),
        y1: first(hi.y),
    }
}

/// Draws an axis-aligned quad `[x0, x1) x [y0, y1)` (fixed point; the half-open edges are
/// exactly what the top-left rule gives its two triangles), shading with weights
/// `[fx, fy, 0]`: the sample's fractional position across the quad.
pub(crate) fn quad<P: Pixels + ?Sized, S: Shade>(
    dst: &mut Strided<'_, P>,
    lo: Fixed,
    hi: Fixed,
    clip: PixelBox,
    shade: &S,
) {
    let Some((cols, rows)) = dst.spans_in(quad_bounds(lo, hi), clip) else {
        return;
    };
    let (w, h) = ((hi.x - lo.x) as f32, (hi.y - lo.y) as f32);
    let n = dst.n;
    if let Some(colour) = shade.flat() {
        for y in rows {
            let run = dst.run(y, cols.start, cols.end);
            dst.data.blend_run(run, colour);
        }
        return;
    }
    let px0 = n * cols.start + dst.dx;
    for y in rows {
        let py = n * y + dst.dy;
        if shade.blend_quad_row(dst.data, dst.run(y, cols.start, cols.end), px0, n, py) {
            continue;
        }
        let fy = ((py * ONE + HALF) - lo.y) as f32 / h;
        for x in cols.clone() {
            let px = n * x + dst.dx;
            let fx = ((px * ONE + HALF) - lo.x) as f32 / w;
            let colour = shade.shade([fx, fy, 0.0], px, py);
            let i = dst.index(x, y);
            if S::ADDITIVE {
                dst.data.blend_any(i, colour);
            } else {
                dst.data.blend(i, colour);
            }
        }
    }
}

#[cfg(test)]
mod tests {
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
                            total[y as usize * w + x as usize] +=
                                data[((py * pw + px) * 4) as usize];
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
        let dart = [(0.0, 0.0), (10.0, 5.0), (0.0, 10.0), (4.0, 5.0)]
            .map(|(x, y)| Fixed::snap(x, y).unwrap());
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
}
