//! Automatic damage for tiny-skia content: a [`Recording`] of drawing calls, each with its
//! device bounds and a fingerprint of what it draws, compared with the previous tick's.
//!
//! A pixel's final colour depends only on the calls whose bounds contain it, in their order.
//! If every call whose bounds contain a pixel is matched, in order, by an identical call of the
//! previous recording, the pixel is unchanged. So any order-preserving matching of identical
//! calls is correct: the bounds of the unmatched calls (the removed ones where they were, the
//! added ones where they are) are all the damage there is. [`diff`](compare::diff) finds such a matching
//! greedily, which is exact for moved, changed, added, removed and reordered calls, and at
//! worst damages more than needed, never less.

use tiny_skia::{
    Color, FillRule, LineJoin, Mask, Paint, Path, PixmapPaint, PixmapRef, Rect, Stroke, Transform,
};

use std::sync::Arc;

use crate::Canvas;

mod compare;
mod fingerprint;

pub(crate) use compare::{DiffScratch, diff};
use fingerprint::Fingerprint;

/// Drawing calls recorded for one tick, to be compared with the previous tick's and played
/// into the regions the compositor plans ([`Compositor::tick_recording`]).
///
/// The calls are those of [`Canvas`], with the same arguments, in display coordinates: code
/// that draws into a `Canvas` records by drawing into a `Recording` instead. Each call keeps
/// its device bounds and a 64-bit fingerprint of everything that decides its pixels (the
/// geometry, the paint, the fill rule, the transform, the stroke). Paths are copied and
/// read, except a [`SharedPath`]'s, whose reading was done once when it was made (for text and
/// icons drawn again every tick: [`fill_shared_path`](Recording::fill_shared_path)); a pixmap
/// drawn with [`draw_pixmap`](Recording::draw_pixmap) is borrowed for `'p` and its pixels go
/// into the fingerprint.
///
/// What a recording cannot see is damaged every tick: a fill whose shader is a
/// `Pattern` (its pixmap is private to tiny-skia), within its bounds; a
/// [`draw_with`](Recording::draw_with) call without a key, within the bounds it names or
/// everywhere. Drawing straight into [`PhaseTarget::pixmap`](crate::PhaseTarget::pixmap) or
/// [`Canvas::pixmap`] bypasses recordings altogether: report that damage with
/// [`Compositor::damage`].
///
/// [`Compositor::tick_recording`]: crate::Compositor::tick_recording
/// [`Compositor::damage`]: crate::Compositor::damage
///
/// ```
/// use frameless::{Compositor, Grid, Recording, Settings, Size};
/// use frameless::tiny_skia::{FillRule, Paint, PathBuilder, Transform};
///
/// let settings = Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true);
/// let mut compositor = Compositor::new(Size::new(256, 256).unwrap(), settings);
/// let mut paint = Paint::default();
/// paint.set_color_rgba8(30, 144, 255, 255);
/// for x in [40.0, 40.0, 40.0, 40.0, 40.0, 40.0, 90.0] {
///     let mut recording = Recording::new();
///     let circle = PathBuilder::from_circle(x, 60.0, 20.0).unwrap();
///     recording.fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
///     compositor.tick_recording(&recording);
/// }
/// // The circle moved: only the tiles around where it was and is are painted.
/// let painted = compositor.last_plan().regions().iter().map(|r| r.rect.area()).sum::<u64>();
/// assert!(painted < 256 * 256 / 2);
/// ```
#[derive(Default)]
pub struct Recording<'p> {
    calls: Vec<Call<'p>>,
}

impl std::fmt::Debug for Recording<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recording")
            .field("calls", &self.calls.len())
            .finish_non_exhaustive()
    }
}

struct Call<'p> {
    op: Op<'p>,
    signature: Signature,
    /// Where it paints one opaque colour at full coverage, hiding every call before it
    /// (see [`Recording::play`]).
    hides: Bounds,
}

enum Op<'p> {
    Fill(Color),
    FillPath {
        path: Shape,
        paint: Paint<'p>,
        fill_rule: FillRule,
        transform: Transform,
    },
    FillRect {
        rect: Rect,
        paint: Paint<'p>,
        transform: Transform,
    },
    StrokePath {
        path: Shape,
        paint: Paint<'p>,
        stroke: Stroke,
        transform: Transform,
    },
    DrawPixmap {
        x: i32,
        y: i32,
        pixmap: PixmapRef<'p>,
        paint: PixmapPaint,
        transform: Transform,
    },
    FillMask {
        mask: Arc<Mask>,
        x: i32,
        y: i32,
        color: Color,
    },
    With(Box<dyn Fn(&mut Canvas<'_>) + Sync + 'p>),
}

/// A recorded call's path: its own copy, or a [`SharedPath`]'s.
enum Shape {
    Owned(Path),
    Shared(Arc<Path>),
}

impl std::ops::Deref for Shape {
    type Target = Path;

    fn deref(&self) -> &Path {
        match self {
            Shape::Owned(path) => path,
            Shape::Shared(path) => path,
        }
    }
}

/// A path to record in many ticks (a line of text, an icon), with what recording it needs
/// worked out once: [`Recording::fill_shared_path`] and
/// [`Recording::stroke_shared_path`] then record it without copying or reading its points.
/// Cloning one shares the path.
#[derive(Clone)]
pub struct SharedPath {
    path: Arc<Path>,
    /// The path's part of a call's fingerprint.
    key: u64,
}

impl SharedPath {
    /// Takes `path`, reading its points once.
    pub fn new(path: Path) -> SharedPath {
        let key = fingerprint::path_key(&path);
        SharedPath {
            path: Arc::new(path),
            key,
        }
    }

    /// The path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl From<Path> for SharedPath {
    fn from(path: Path) -> SharedPath {
        SharedPath::new(path)
    }
}

impl std::fmt::Debug for SharedPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SharedPath")
            .field("bounds", &self.path.bounds())
            .field("points", &self.path.len())
            .finish()
    }
}

/// A full-resolution coverage mask to record in many ticks (a line of text or an icon,
/// rasterized once), with its fingerprint worked out once: [`Recording::fill_mask`] records it
/// at the cost of a pointer copy. Cloning one shares the mask.
#[derive(Clone)]
pub struct SharedMask {
    mask: Arc<Mask>,
    /// The mask's part of a call's fingerprint.
    key: u64,
}

impl SharedMask {
    /// Takes `mask`, reading its pixels once.
    pub fn new(mask: Mask) -> SharedMask {
        let mut f = Fingerprint::new(10);
        f.word(u64::from(mask.width()) << 32 | u64::from(mask.height()));
        f.bytes(mask.data());
        SharedMask {
            key: f.finish(),
            mask: Arc::new(mask),
        }
    }

    /// The mask.
    pub fn mask(&self) -> &Mask {
        &self.mask
    }
}

impl From<Mask> for SharedMask {
    fn from(mask: Mask) -> SharedMask {
        SharedMask::new(mask)
    }
}

impl std::fmt::Debug for SharedMask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SharedMask")
            .field("width", &self.mask.width())
            .field("height", &self.mask.height())
            .finish()
    }
}

/// What the comparison keeps of one call: its fingerprint, whether the fingerprint covers
/// everything the call draws, and where it draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Signature {
    key: u64,
    /// False when the fingerprint cannot see all of the call's pixels: it never matches.
    seen: bool,
    pub(crate) bounds: Bounds,
}

impl Signature {
    fn matches(&self, other: &Signature) -> bool {
        self.seen && other.seen && self.key == other.key && self.bounds == other.bounds
    }
}

/// What a call does to whether the pixels it reaches are painted exactly at every phase of
/// the regular grid (the phase pixel of each takes the value full resolution gives it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Exactness {
    /// Exact wherever it draws, leaving exact what was (each phase pixel takes its display
    /// pixel's value at full resolution: a mask, a sampled solid rectangle), and inside
    /// `hides` (display pixels: an opaque sampled rectangle's fully covered ones) exact
    /// whatever was.
    Keeps {
        hides: Option<crate::geometry::PixelRect>,
    },
    /// Every pixel becomes exact: a `fill`.
    Resets,
    /// One colour at full coverage inside `rect` (device space), where an opaque one makes
    /// pixels exact and a translucent one leaves them as they were; inexact at its edges.
    Covers { rect: Rect, opaque: bool },
    /// Inexact wherever it reaches: a path's edge, a gradient (a phase evaluates its shader
    /// through a differently rounded transform), a pixmap, a closure.
    Breaks,
}

/// Where a call draws, in display coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Bounds {
    /// Nothing (a degenerate or non-finite call, which the canvas skips).
    Nothing,
    /// Within this rectangle, before anti-aliasing and phase footprints.
    Rect(Rect),
    /// Anywhere.
    Everywhere,
}

impl<'p> Recording<'p> {
    /// An empty recording.
    pub fn new() -> Recording<'p> {
        Recording { calls: Vec::new() }
    }

    /// The number of calls recorded.
    pub fn len(&self) -> usize {
        self.calls.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.calls.is_empty()
    }

    /// Forgets the calls, keeping the allocation.
    pub fn clear(&mut self) {
        self.calls.clear();
    }

    /// Records [`Canvas::fill`]: the whole display changes when the colour does.
    pub fn fill(&mut self, color: Color) {
        let mut f = Fingerprint::new(1);
        f.color(color);
        self.push(Op::Fill(color), f.finish(), true, Bounds::Everywhere);
    }

    /// Records [`Canvas::fill_path`].
    pub fn fill_path(
        &mut self,
        path: &Path,
        paint: &Paint<'p>,
        fill_rule: FillRule,
        transform: Transform,
    ) {
        let shape = Shape::Owned(path.clone());
        self.push_fill(
            shape,
            fingerprint::path_key(path),
            paint,
            fill_rule,
            transform,
        );
    }

    /// Records [`Canvas::fill_path`] of a path recorded again and again (a line of text, an
    /// icon): the same call as [`fill_path`](Recording::fill_path) with the same path, without
    /// copying or reading its points.
    ///
    /// ```
    /// use frameless::{Compositor, Grid, Recording, Settings, SharedPath, Size};
    /// use frameless::tiny_skia::{FillRule, Paint, PathBuilder, Transform};
    ///
    /// // Made once, say when a line of text is laid out.
    /// let glyphs = SharedPath::new(PathBuilder::from_circle(20.0, 20.0, 8.0).unwrap());
    /// let paint = Paint::default();
    /// let settings = Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true);
    /// let mut compositor = Compositor::new(Size::new(64, 64).unwrap(), settings);
    /// let mut first = Recording::new();
    /// first.fill_path(glyphs.path(), &paint, FillRule::Winding, Transform::identity());
    /// while !compositor.is_settled() {
    ///     compositor.tick_recording(&first);
    /// }
    /// // Each frame after: a pointer copy, and the comparison sees the same call.
    /// let mut next = Recording::new();
    /// next.fill_shared_path(&glyphs, &paint, FillRule::Winding, Transform::identity());
    /// assert!(compositor.tick_recording(&next).is_idle());
    /// ```
    pub fn fill_shared_path(
        &mut self,
        path: &SharedPath,
        paint: &Paint<'p>,
        fill_rule: FillRule,
        transform: Transform,
    ) {
        let shape = Shape::Shared(Arc::clone(&path.path));
        self.push_fill(shape, path.key, paint, fill_rule, transform);
    }

    fn push_fill(
        &mut self,
        path: Shape,
        path_key: u64,
        paint: &Paint<'p>,
        fill_rule: FillRule,
        transform: Transform,
    ) {
        let mut f = Fingerprint::new(2);
        f.word(path_key);
        let seen = f.paint(paint);
        f.word(fill_rule as u64);
        f.transform(transform);
        let bounds = device_bounds(path.bounds(), 0.0, transform);
        let op = Op::FillPath {
            path,
            paint: paint.clone(),
            fill_rule,
            transform,
        };
        self.push(op, f.finish(), seen, bounds);
    }

    /// Records [`Canvas::fill_rect`].
    pub fn fill_rect(&mut self, rect: Rect, paint: &Paint<'p>, transform: Transform) {
        let mut f = Fingerprint::new(3);
        f.floats(&[rect.left(), rect.top(), rect.right(), rect.bottom()]);
        let seen = f.paint(paint);
        f.transform(transform);
        let bounds = device_bounds(rect, 0.0, transform);
        let op = Op::FillRect {
            rect,
            paint: paint.clone(),
            transform,
        };
        self.push(op, f.finish(), seen, bounds);
    }

    /// Records [`Canvas::stroke_path`].
    pub fn stroke_path(
        &mut self,
        path: &Path,
        paint: &Paint<'p>,
        stroke: &Stroke,
        transform: Transform,
    ) {
        let shape = Shape::Owned(path.clone());
        self.push_stroke(shape, fingerprint::path_key(path), paint, stroke, transform);
    }

    /// Records [`Canvas::stroke_path`] of a path recorded again and again, like
    /// [`fill_shared_path`](Recording::fill_shared_path).
    pub fn stroke_shared_path(
        &mut self,
        path: &SharedPath,
        paint: &Paint<'p>,
        stroke: &Stroke,
        transform: Transform,
    ) {
        let shape = Shape::Shared(Arc::clone(&path.path));
        self.push_stroke(shape, path.key, paint, stroke, transform);
    }

    fn push_stroke(
        &mut self,
        path: Shape,
        path_key: u64,
        paint: &Paint<'p>,
        stroke: &Stroke,
        transform: Transform,
    ) {
        let mut f = Fingerprint::new(4);
        f.word(path_key);
        let seen = f.paint(paint);
        f.floats(&[stroke.width, stroke.miter_limit]);
        f.word(stroke.line_cap as u64);
        f.word(stroke.line_join as u64);
        if let Some(dash) = &stroke.dash {
            f.debug(dash);
        }
        f.transform(transform);
        // How far a stroke's outline reaches beyond its centre line: half the width, times the
        // miter limit for mitered joins, times the square cap's diagonal otherwise.
        let width = if stroke.width.is_finite() {
            stroke.width.max(0.0)
        } else {
            f32::INFINITY
        };
        let reach = match stroke.line_join {
            LineJoin::Miter | LineJoin::MiterClip => stroke.miter_limit.max(1.5),
            LineJoin::Round | LineJoin::Bevel => 1.5,
        };
        let bounds = device_bounds(path.bounds(), width * 0.5 * reach, transform);
        let op = Op::StrokePath {
            path,
            paint: paint.clone(),
            stroke: stroke.clone(),
            transform,
        };
        self.push(op, f.finish(), seen, bounds);
    }

    /// Records [`Canvas::draw_pixmap`]; the pixmap's pixels are part of the fingerprint.
    pub fn draw_pixmap(
        &mut self,
        x: i32,
        y: i32,
        pixmap: PixmapRef<'p>,
        paint: &PixmapPaint,
        transform: Transform,
    ) {
        let mut f = Fingerprint::new(5);
        f.word(u64::from(x as u32) << 32 | u64::from(y as u32));
        f.word(u64::from(pixmap.width()) << 32 | u64::from(pixmap.height()));
        f.bytes(pixmap.data());
        f.floats(&[paint.opacity]);
        f.word(paint.blend_mode as u64);
        f.word(paint.quality as u64);
        f.transform(transform);
        let (x0, y0) = (x as f32, y as f32);
        let (x1, y1) = (x0 + pixmap.width() as f32, y0 + pixmap.height() as f32);
        let bounds = Rect::from_ltrb(x0, y0, x1, y1)
            .map_or(Bounds::Everywhere, |r| device_bounds(r, 0.0, transform));
        let op = Op::DrawPixmap {
            x,
            y,
            pixmap,
            paint: *paint,
            transform,
        };
        self.push(op, f.finish(), true, bounds);
    }

    /// Records [`Canvas::fill_mask`] of a shared mask: `color` through `mask`, its top-left
    /// pixel on display pixel `(x, y)`.
    ///
    /// ```
    /// use frameless::{Compositor, Grid, Recording, Settings, SharedMask, Size};
    /// use frameless::tiny_skia::{Color, FillRule, Mask, PathBuilder, Transform};
    ///
    /// // Rasterized once, say when a line of text is laid out.
    /// let mut mask = Mask::new(16, 16).unwrap();
    /// let circle = PathBuilder::from_circle(8.0, 8.0, 6.0).unwrap();
    /// mask.fill_path(&circle, FillRule::Winding, true, Transform::identity());
    /// let dot = SharedMask::new(mask);
    ///
    /// let settings = Settings::new(Grid::new(2)?).with_damage_tracking(true);
    /// let mut compositor = Compositor::new(Size::new(64, 64)?, settings);
    /// let ink = Color::from_rgba8(30, 144, 255, 255);
    /// let record = || {
    ///     let mut recording = Recording::new();
    ///     recording.fill_mask(&dot, 20, 30, ink); // a pointer copy
    ///     recording
    /// };
    /// while !compositor.is_settled() {
    ///     compositor.tick_recording(&record());
    /// }
    /// // The same mask again is the same call: nothing to do.
    /// assert!(compositor.tick_recording(&record()).is_idle());
    /// # Ok::<(), frameless::Error>(())
    /// ```
    pub fn fill_mask(&mut self, mask: &SharedMask, x: i32, y: i32, color: Color) {
        let mut f = Fingerprint::new(9);
        f.word(mask.key);
        f.word(u64::from(x as u32) << 32 | u64::from(y as u32));
        f.color(color);
        let (w, h) = (f64::from(mask.mask.width()), f64::from(mask.mask.height()));
        let (x0, y0) = (f64::from(x), f64::from(y));
        // Rounded outwards, so that the bounds hold every pixel far from the origin too.
        let bounds = Rect::from_ltrb(down(x0), down(y0), up(x0 + w), up(y0 + h))
            .map_or(Bounds::Nothing, Bounds::Rect);
        let op = Op::FillMask {
            mask: Arc::clone(&mask.mask),
            x,
            y,
            color,
        };
        self.push(op, f.finish(), true, bounds);
    }

    /// Records drawing that the recording cannot look into (an SVG renderer, a text engine
    /// drawing into [`Canvas::pixmap`]): `draw` is called with the canvas of every region,
    /// possibly from several threads at once (see [`Compositor::tick_shared`]).
    ///
    /// [`Compositor::tick_shared`]: crate::Compositor::tick_shared
    ///
    /// `key` stands for everything that decides its pixels (a hash of the document and its
    /// transform, a version number): the call counts as unchanged while the key and the
    /// bounds stay the same. `bounds` are the display-space rectangle it draws within. Without
    /// a key, the call is taken as changed every tick; without bounds, it may draw anywhere.
    pub fn draw_with(
        &mut self,
        key: Option<u64>,
        bounds: Option<Rect>,
        draw: impl Fn(&mut Canvas<'_>) + Sync + 'p,
    ) {
        let mut f = Fingerprint::new(6);
        f.word(key.unwrap_or(0));
        let bounds = match bounds {
            Some(r) => Bounds::Rect(r),
            None => Bounds::Everywhere,
        };
        self.push(Op::With(Box::new(draw)), f.finish(), key.is_some(), bounds);
    }

    fn push(&mut self, op: Op<'p>, key: u64, seen: bool, bounds: Bounds) {
        let hides = match &op {
            // A fill sets every pixel, whatever its colour's alpha.
            Op::Fill(_) => Bounds::Everywhere,
            Op::FillRect {
                rect,
                paint,
                transform,
            } => match super::rect::solid_fill(*rect, paint, *transform) {
                Some((rect, color)) if color.is_opaque() => Bounds::Rect(rect),
                _ => Bounds::Nothing,
            },
            _ => Bounds::Nothing,
        };
        self.calls.push(Call {
            op,
            signature: Signature { key, seen, bounds },
            hides,
        });
    }

    /// Plays every call with tiny-skia's own `PixmapMut` calls, in order, with nothing of
    /// frameless in between: the same drawing in plain tiny-skia, the reference that a full
    /// redraw (`n = 1`) of the recording is tested against. Returns `false`, after drawing
    /// the other calls, when the recording holds a [`draw_with`](Recording::draw_with) call,
    /// which draws only through a [`Canvas`].
    pub fn play_into_pixmap(&self, pixmap: &mut tiny_skia::PixmapMut<'_>) -> bool {
        let mut all = true;
        for call in &self.calls {
            match &call.op {
                Op::Fill(color) => pixmap.fill(*color),
                Op::FillPath {
                    path,
                    paint,
                    fill_rule,
                    transform,
                } => pixmap.fill_path(path, paint, *fill_rule, *transform, None),
                Op::FillRect {
                    rect,
                    paint,
                    transform,
                } => pixmap.fill_rect(*rect, paint, *transform, None),
                Op::StrokePath {
                    path,
                    paint,
                    stroke,
                    transform,
                } => pixmap.stroke_path(path, paint, stroke, *transform, None),
                Op::DrawPixmap {
                    x,
                    y,
                    pixmap: source,
                    paint,
                    transform,
                } => pixmap.draw_pixmap(*x, *y, *source, paint, *transform, None),
                Op::FillMask { mask, x, y, color } => {
                    let (width, height) = (pixmap.width(), pixmap.height());
                    let whole = crate::geometry::PixelRect::from_xywh(0, 0, width, height);
                    let lattice = crate::grid::Lattice::of_offsets(1, 0, 0);
                    let data = pixmap.data_mut();
                    super::mask::fill_mask(data, width, lattice, whole, mask, *x, *y, *color);
                }
                Op::With(_) => all = false,
            }
        }
        all
    }

    /// Draws every call into `canvas`, in order. A call whose recorded bounds miss the
    /// canvas's clip is skipped before its path is mapped: the canvas would skip it all the
    /// same, by the same rule, after mapping it (the recorded bounds hold the mapped ones).
    /// A region or band of a tick pays for the calls that reach it, not for every call.
    ///
    /// Nor does it pay for what is hidden: play starts at the last call that paints every
    /// pixel the clip reads one opaque colour at full coverage (a `fill`, or a `fill_rect` of
    /// an opaque solid colour drawn source over, without skew, that holds the clip with a
    /// margin wider than a pixel's footprint and its anti-aliasing): a window's background
    /// under a damaged region of the window hides the wallpaper and the shadows beneath. The
    /// clip's pixels come out the same bytes, since each of them is that colour whatever was
    /// drawn before (tested against playing every call).
    pub fn play(&self, canvas: &mut Canvas<'_>) {
        let shown = self.calls.iter().rposition(|call| match call.hides {
            Bounds::Everywhere => true,
            Bounds::Rect(rect) => canvas.hides_clip(rect),
            Bounds::Nothing => false,
        });
        self.play_from(canvas, shown.unwrap_or(0));
    }

    /// Draws the calls from `first` on into `canvas`, skipping those that miss its clip.
    fn play_from(&self, canvas: &mut Canvas<'_>, first: usize) {
        for call in &self.calls[first..] {
            if let Bounds::Rect(bounds) = call.signature.bounds
                && canvas.misses_clip(bounds)
            {
                continue;
            }
            match &call.op {
                Op::Fill(color) => canvas.fill(*color),
                Op::FillPath {
                    path,
                    paint,
                    fill_rule,
                    transform,
                } => canvas.fill_path(path, paint, *fill_rule, *transform),
                Op::FillRect {
                    rect,
                    paint,
                    transform,
                } => canvas.fill_rect(*rect, paint, *transform),
                Op::StrokePath {
                    path,
                    paint,
                    stroke,
                    transform,
                } => canvas.stroke_path(path, paint, stroke, *transform),
                Op::DrawPixmap {
                    x,
                    y,
                    pixmap,
                    paint,
                    transform,
                } => canvas.draw_pixmap(*x, *y, *pixmap, paint, *transform),
                Op::FillMask { mask, x, y, color } => canvas.fill_mask(mask, *x, *y, *color),
                Op::With(draw) => draw(canvas),
            }
        }
    }

    /// What each call, in order, does to whether a pixel is painted exactly at every phase
    /// of the regular grid (see [`Exactness`]) of a display of `size` (`n > 1`), with where
    /// it draws.
    pub(crate) fn exactness(
        &self,
        size: crate::geometry::Size,
    ) -> impl Iterator<Item = (Bounds, Exactness)> + '_ {
        let (w, h) = (size.width(), size.height());
        self.calls.iter().map(move |call| {
            let how = match &call.op {
                Op::Fill(_) => Exactness::Resets,
                Op::FillMask { .. } => Exactness::Keeps { hides: None },
                Op::FillRect {
                    rect,
                    paint,
                    transform,
                } => match super::rect::sampled(*rect, paint, *transform, w, h) {
                    Some((coverage, color)) => Exactness::Keeps {
                        hides: coverage.filter(|_| color.is_opaque()).map(|c| c.whole()),
                    },
                    None => super::rect::solid_fill(*rect, paint, *transform).map_or(
                        Exactness::Breaks,
                        |(rect, color)| Exactness::Covers {
                            rect,
                            opaque: color.is_opaque(),
                        },
                    ),
                },
                _ => Exactness::Breaks,
            };
            (call.signature.bounds, how)
        })
    }

    /// The signatures, in order, for [`diff`].
    pub(crate) fn signatures(&self) -> impl Iterator<Item = Signature> + '_ {
        self.calls.iter().map(|c| c.signature)
    }
}

/// `v` rounded down to an `f32`.
fn down(v: f64) -> f32 {
    let r = v as f32;
    if f64::from(r) > v { r.next_down() } else { r }
}

/// `v` rounded up to an `f32`.
fn up(v: f64) -> f32 {
    let r = v as f32;
    if f64::from(r) < v { r.next_up() } else { r }
}

/// `r` grown by `outset` on every side, mapped by `transform`: the bounding box of its four
/// corners, computed in `f64`.
fn device_bounds(r: Rect, outset: f32, transform: Transform) -> Bounds {
    if !transform.is_finite() {
        // The canvas skips the call.
        return Bounds::Nothing;
    }
    let [l, t, rr, b] = [r.left(), r.top(), r.right(), r.bottom()].map(f64::from);
    let o = f64::from(outset);
    let (l, t, rr, b) = (l - o, t - o, rr + o, b + o);
    let ts = [
        transform.sx,
        transform.ky,
        transform.kx,
        transform.sy,
        transform.tx,
        transform.ty,
    ]
    .map(f64::from);
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for (x, y) in [(l, t), (rr, t), (l, b), (rr, b)] {
        let dx = ts[0] * x + ts[2] * y + ts[4];
        let dy = ts[1] * x + ts[3] * y + ts[5];
        x0 = x0.min(dx);
        y0 = y0.min(dy);
        x1 = x1.max(dx);
        y1 = y1.max(dy);
    }
    if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
        // Overflowed: an outline so large it may reach anywhere.
        return Bounds::Everywhere;
    }
    let clamp = |v: f64| v.clamp(-1e30, 1e30) as f32;
    // Finite and ordered, so always a rectangle; were it not, anywhere is the safe answer.
    Rect::from_ltrb(clamp(x0), clamp(y0), clamp(x1), clamp(y1))
        .map_or(Bounds::Everywhere, Bounds::Rect)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fingerprints_tell_one_word_apart() {
        let key = |words: &[u64]| {
            let mut f = Fingerprint::new(7);
            words.iter().for_each(|&w| f.word(w));
            f.finish()
        };
        let base = [1u64, 2, 3, 4];
        for at in 0..4 {
            for delta in [1u64, 1 << 31, 1 << 63] {
                let mut other = base;
                other[at] ^= delta;
                assert_ne!(key(&base), key(&other), "word {at}, delta {delta:#x}");
            }
        }
    }

    #[test]
    fn a_shared_path_is_recorded_as_its_copy_would_be() {
        let circle = tiny_skia::PathBuilder::from_circle(30.0, 20.0, 9.5).unwrap();
        let moved = tiny_skia::PathBuilder::from_circle(30.0, 20.5, 9.5).unwrap();
        let shared = SharedPath::new(circle.clone());
        let (paint, ts) = (Paint::default(), Transform::from_scale(1.5, 2.0));
        let stroke = Stroke::default();
        let mut rec = Recording::new();
        rec.fill_path(&circle, &paint, FillRule::EvenOdd, ts);
        rec.fill_shared_path(&shared, &paint, FillRule::EvenOdd, ts);
        rec.fill_shared_path(&moved.clone().into(), &paint, FillRule::EvenOdd, ts);
        rec.stroke_path(&circle, &paint, &stroke, ts);
        rec.stroke_shared_path(&shared, &paint, &stroke, ts);
        rec.stroke_shared_path(&moved.into(), &paint, &stroke, ts);
        let s: Vec<Signature> = rec.signatures().collect();
        // The same path gives the same call, shared or not; another path, another call.
        assert!(s[0].matches(&s[1]) && s[3].matches(&s[4]));
        assert!(!s[1].matches(&s[2]) && !s[4].matches(&s[5]) && !s[0].matches(&s[3]));
        // And it is played as the same path.
        for (a, b) in [(0, 1), (3, 4)] {
            let [
                Op::FillPath { path: p, .. } | Op::StrokePath { path: p, .. },
                Op::FillPath { path: q, .. } | Op::StrokePath { path: q, .. },
            ] = [&rec.calls[a].op, &rec.calls[b].op]
            else {
                panic!("paths");
            };
            assert_eq!(**p, **q);
        }
    }

    #[test]
    fn a_mask_call_is_its_pixels_place_and_colour_and_its_bounds_hold_it() {
        let mask = |last: u8| {
            let mut m = Mask::new(9, 7).unwrap();
            m.data_mut().fill(90);
            *m.data_mut().last_mut().unwrap() = last;
            SharedMask::new(m)
        };
        let (a, same, other) = (mask(0), mask(0), mask(1));
        let ink = Color::from_rgba8(40, 30, 20, 255);
        let mut rec = Recording::new();
        rec.fill_mask(&a, 3, 4, ink);
        rec.fill_mask(&same, 3, 4, ink);
        rec.fill_mask(&other, 3, 4, ink);
        rec.fill_mask(&a, 3, 5, ink);
        rec.fill_mask(&a, 3, 4, Color::from_rgba8(40, 30, 21, 255));
        let s: Vec<Signature> = rec.signatures().collect();
        // Equal pixels match; one pixel, the place or the colour changed do not.
        assert!(s[0].matches(&s[1]));
        for k in 2..5 {
            assert!(!s[0].matches(&s[k]), "call {k}");
        }
        // Far from the origin the bounds still hold every pixel.
        rec.fill_mask(&a, 16_777_217, -16_777_219, ink);
        let Bounds::Rect(b) = rec.calls[5].signature.bounds else {
            panic!("bounded");
        };
        assert!(f64::from(b.left()) <= 16_777_217.0 && f64::from(b.right()) >= 16_777_226.0);
        assert!(f64::from(b.top()) <= -16_777_219.0 && f64::from(b.bottom()) >= -16_777_212.0);
    }

    #[test]
    fn bounds_cover_strokes_and_transforms() {
        let path =
            tiny_skia::PathBuilder::from_rect(Rect::from_xywh(10.0, 10.0, 20.0, 0.5).unwrap());
        let mut rec = Recording::new();
        let paint = Paint::default();
        let stroke = Stroke {
            width: 4.0,
            ..Stroke::default()
        };
        rec.stroke_path(&path, &paint, &stroke, Transform::from_scale(2.0, 2.0));
        let Bounds::Rect(bounds) = rec.calls[0].signature.bounds else {
            panic!("bounded");
        };
        let (l, t, r, b) = (bounds.left(), bounds.top(), bounds.right(), bounds.bottom());
        // Half the width times the miter limit (4), scaled by 2: 16 beyond the box.
        assert!(l <= 20.0 - 16.0 && t <= 20.0 - 16.0, "{l} {t}");
        assert!(r >= 60.0 + 16.0 && b >= 21.0 + 16.0, "{r} {b}");
        rec.fill_path(
            &path,
            &paint,
            FillRule::Winding,
            Transform::from_row(f32::NAN, 0.0, 0.0, 1.0, 0.0, 0.0),
        );
        assert_eq!(rec.calls[1].signature.bounds, Bounds::Nothing);
    }
}

#[cfg(all(test, feature = "parallel"))]
mod cull_tests {
    use super::*;
    use crate::geometry::{PixelRect, Size};
    use crate::grid::Grid;
    use crate::target::PhaseTarget;
    use tiny_skia::{Paint, PathBuilder, Rect, Stroke};

    /// Shapes on and around the clip's edges: anti-aliased fills, a thin and a wide stroke,
    /// a hairline, and shapes just outside every side.
    fn recording() -> Recording<'static> {
        let mut rec = Recording::new();
        let mut paint = Paint {
            anti_alias: true,
            ..Paint::default()
        };
        for (k, (x, y)) in [(37.3, 20.6), (61.9, 44.2), (80.5, 70.1), (18.2, 83.7)]
            .into_iter()
            .enumerate()
        {
            paint.set_color_rgba8(40 * k as u8, 200, 90, 180);
            if let Some(circle) = PathBuilder::from_circle(x, y, 6.7) {
                rec.fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
                let stroke = Stroke {
                    width: [0.0, 0.6, 3.5, 9.0][k],
                    ..Stroke::default()
                };
                rec.stroke_path(&circle, &paint, &stroke, Transform::from_scale(1.1, 0.9));
            }
        }
        if let Some(r) = Rect::from_xywh(29.5, 29.5, 41.0, 0.5) {
            rec.fill_rect(r, &paint, Transform::identity());
        }
        rec
    }

    /// One call of a random recording: `kind` picks what, the rest say where and how.
    fn random_call(rec: &mut Recording<'static>, kind: u8, r: (f32, f32, f32, f32), alpha: u8) {
        let mut paint = Paint {
            anti_alias: kind.is_multiple_of(2),
            ..Paint::default()
        };
        paint.set_color_rgba8(30 + kind * 25, 160 - kind * 9, 90, alpha);
        let Some(rect) = Rect::from_xywh(r.0, r.1, r.2, r.3) else {
            return;
        };
        match kind {
            // Rectangles, opaque or not, and through a scale.
            0..=2 => rec.fill_rect(rect, &paint, Transform::identity()),
            3 => rec.fill_rect(
                rect,
                &paint,
                Transform::from_row(1.5, 0.0, 0.0, 0.75, 3.3, -2.1),
            ),
            4 => {
                paint.shader = tiny_skia::LinearGradient::new(
                    tiny_skia::Point::from_xy(0.0, r.1),
                    tiny_skia::Point::from_xy(0.0, r.1 + r.3),
                    vec![
                        tiny_skia::GradientStop::new(0.0, Color::from_rgba8(40, 72, 118, 255)),
                        tiny_skia::GradientStop::new(1.0, Color::from_rgba8(16, 28, 48, 255)),
                    ],
                    tiny_skia::SpreadMode::Pad,
                    Transform::identity(),
                )
                .unwrap_or(paint.shader);
                rec.fill_rect(rect, &paint, Transform::identity());
            }
            5 => {
                if let Some(circle) = PathBuilder::from_circle(r.0, r.1, r.2.min(r.3)) {
                    rec.fill_path(&circle, &paint, FillRule::Winding, Transform::identity());
                    let stroke = Stroke {
                        width: r.3 % 4.0,
                        ..Stroke::default()
                    };
                    rec.stroke_path(&circle, &paint, &stroke, Transform::identity());
                }
            }
            6 => rec.fill(Color::from_rgba8(200, 20, 120, alpha)),
            _ => {
                let mut mask = Mask::new(7, 5).unwrap();
                for (k, v) in mask.data_mut().iter_mut().enumerate() {
                    *v = (k * 37 % 256) as u8;
                }
                let color = Color::from_rgba8(250, 240, 10, alpha);
                rec.fill_mask(&SharedMask::new(mask), r.0 as i32, r.1 as i32, color);
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(384))]

        /// Playing from the last call that hides the clip gives the clip's samples the bytes
        /// of playing every call: random recordings of opaque and translucent rectangles
        /// (fractional, scaled, reaching off the display), gradients, paths, fills and
        /// masks, random clips, at every grid and phase.
        #[test]
        fn a_played_recording_skips_only_calls_the_clip_cannot_show(
            (w, h) in (1u32..=120, 1u32..=100),
            n in 1u32..=4,
            k in 0u32..16,
            calls in proptest::collection::vec(
                (0u8..8, (-40.0f32..120.0, -40.0f32..100.0, 0.5f32..200.0, 0.5f32..160.0),
                 proptest::sample::select(vec![255u8, 255, 200, 0])),
                1..10,
            ),
            clip in (0u32..120, 0u32..100, 1u32..120, 1u32..100),
        ) {
            let size = Size::new(w, h).unwrap();
            let grid = Grid::new(n).unwrap();
            let phase = grid.phase(k % grid.phase_count());
            let (x0, y0) = (clip.0 % w, clip.1 % h);
            let clip = PixelRect::from_xywh(x0, y0, 1 + clip.2 % (w - x0), 1 + clip.3 % (h - y0));
            let mut rec = Recording::new();
            for &(kind, r, alpha) in &calls {
                random_call(&mut rec, kind, r, alpha);
            }
            let play = |all: bool| {
                let mut t = PhaseTarget::new(size, grid);
                t.begin(0, phase, [9, 9, 9, 255]);
                t.set_clip(clip);
                if all {
                    rec.play_from(&mut t.canvas(), 0);
                } else {
                    rec.play(&mut t.canvas());
                }
                t.region_bytes(clip)
            };
            proptest::prop_assert!(play(false) == play(true));
        }
    }

    #[test]
    fn a_call_hidden_under_an_opaque_rectangle_is_not_played() {
        let size = Size::new(200, 160).unwrap();
        let played = std::sync::atomic::AtomicBool::new(false);
        let mut rec = Recording::new();
        rec.draw_with(None, None, |_| {
            played.store(true, std::sync::atomic::Ordering::Relaxed);
        });
        let mut paint = Paint::default();
        paint.set_color_rgba8(28, 30, 36, 255);
        let body = Rect::from_xywh(20.5, 20.5, 150.0, 120.0).unwrap();
        rec.fill_rect(body, &paint, Transform::identity());
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            let margin = 2 * n + 2;
            // A clip inside the body by the margin hides the call below; one pixel further
            // out it does not.
            for (inset, hidden) in [(margin + 1, true), (margin, false)] {
                let d = 20 + inset;
                let clip = PixelRect::from_xywh(d, d, 171 - 2 * d, 141 - 2 * d);
                played.store(false, std::sync::atomic::Ordering::Relaxed);
                let mut t = PhaseTarget::new(size, grid);
                t.set_phase(0, grid.phase(0));
                t.set_clip(clip);
                rec.play(&mut t.canvas());
                let was_played = played.load(std::sync::atomic::Ordering::Relaxed);
                assert_eq!(was_played, !hidden, "n = {n}, clip {clip:?}");
            }
        }
        // A translucent body hides nothing.
        paint.set_color_rgba8(28, 30, 36, 254);
        let mut rec = Recording::new();
        rec.draw_with(None, None, |_| {
            played.store(true, std::sync::atomic::Ordering::Relaxed);
        });
        rec.fill_rect(body, &paint, Transform::identity());
        played.store(false, std::sync::atomic::Ordering::Relaxed);
        let mut t = PhaseTarget::new(size, Grid::new(2).unwrap());
        t.set_clip(PixelRect::from_xywh(60, 60, 20, 20));
        rec.play(&mut t.canvas());
        assert!(played.load(std::sync::atomic::Ordering::Relaxed));
    }

    #[test]
    fn a_played_recording_skips_only_calls_that_cannot_reach_a_clip_of_whole_blocks() {
        let size = Size::new(100, 100).unwrap();
        let rec = recording();
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            for phase in grid.phases() {
                // Whole blocks, as the compositor's tiles are: one in the middle, one beside
                // it, and a strip along the bottom edge.
                for (x, y, w, h) in [(8, 8, 10, 10), (9, 7, 7, 12), (0, 23, 25, 2)] {
                    let clip = PixelRect::from_xywh(x * n, y * n, w * n, h * n)
                        .intersect(&PixelRect::of_size(size));
                    let mut whole = PhaseTarget::new(size, grid);
                    whole.set_phase(0, phase);
                    rec.play(&mut whole.canvas());
                    let mut clipped = PhaseTarget::new(size, grid);
                    clipped.set_phase(0, phase);
                    clipped.set_clip(clip);
                    rec.play(&mut clipped.canvas());
                    assert!(
                        clipped.region_bytes(clip) == whole.region_bytes(clip),
                        "n = {n}, {phase:?}, clip {clip:?}"
                    );
                }
            }
        }
    }
}
