//! Drawing a prepared frame: into a phase, in bands of rows, or at full resolution into
//! `0x00RRGGBB` words; and where the samples go (a regular phase or permuted positions).

use std::ops::Range;

use super::*;
use crate::bands::{self, Cut};
use crate::grid::Lattice;
use crate::raster::Sparse;

impl EguiRasterizer {
    /// Rasterizes the frame given to [`set_frame`](EguiRasterizer::set_frame) into the
    /// target's phase, at the phase's sample positions only.
    pub fn paint_frame(&self, target: &mut PhaseTarget) {
        self.paint_phase(target, None);
    }

    /// Paints content of one's own with `below` (a tiny-skia `Recording` played, say),
    /// then the frame over it, into the target's phase: the same bytes as calling `below`
    /// and then [`paint_frame`](EguiRasterizer::paint_frame), with less work under an opaque
    /// panel or window. `below` is called once for each part of the target's clip that the
    /// frame's opaque fills (a panel's or a window's background) leave showing, with the
    /// clip narrowed to it (a panel along the right edge whose outermost column is blended
    /// leaves two parts, one on either side; at most four; the clip is restored after), and
    /// not at all when they cover the whole clip: nothing painted under such a fill is ever
    /// shown. Under the randomized grid `below` always gets the
    /// whole clip (the frame and the content may sample different pixels of a block).
    ///
    /// `below` must keep to the target's clip, as the tiny-skia `Canvas` does; one that
    /// paints more only works more.
    ///
    /// ```
    /// # #[cfg(all(feature = "egui", feature = "tiny-skia"))] {
    /// use frameless::{Compositor, EguiRasterizer, Grid, PixelRect, Settings, Size};
    /// use tiny_skia::{Paint, Rect, Transform};
    ///
    /// // A UI that fills the window with an opaque colour.
    /// let ctx = egui::Context::default();
    /// let input = egui::RawInput {
    ///     screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(320.0, 200.0))),
    ///     ..Default::default()
    /// };
    /// let output = ctx.run_ui(input, |ui| {
    ///     let window = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(320.0, 200.0));
    ///     ui.painter().rect_filled(window, 0.0, egui::Color32::from_gray(40));
    /// });
    /// let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
    /// let mut rasterizer = EguiRasterizer::new();
    /// rasterizer.update_textures(output.textures_delta);
    /// rasterizer.set_frame(&primitives, output.pixels_per_point);
    ///
    /// let size = Size::new(320, 200).unwrap();
    /// let settings = Settings::new(Grid::new(2).unwrap()).with_damage_tracking(true);
    /// let mut compositor = Compositor::new(size, settings);
    /// let painted_below = std::cell::Cell::new(0);
    /// let mut settle = |compositor: &mut Compositor| {
    ///     while !compositor.is_settled() {
    ///         compositor.tick(|target| {
    ///             rasterizer.paint_frame_above(target, |target| {
    ///                 painted_below.set(painted_below.get() + 1);
    ///                 let mut paint = Paint::default();
    ///                 paint.set_color_rgba8(30, 60, 120, 255);
    ///                 let whole = Rect::from_xywh(0.0, 0.0, 320.0, 200.0).unwrap();
    ///                 target.canvas().fill_rect(whole, &paint, Transform::identity());
    ///             })
    ///         });
    ///     }
    /// };
    /// settle(&mut compositor);
    /// // A tile wholly under the fill is repainted with nothing painted below it.
    /// compositor.damage(PixelRect::from_xywh(60, 60, 60, 60));
    /// let before = painted_below.get();
    /// settle(&mut compositor);
    /// assert!(before > 0 && painted_below.get() == before);
    /// assert_eq!(compositor.display().pixel(90, 90), Some(0x0028_2828));
    /// # }
    /// ```
    pub fn paint_frame_above(
        &self,
        target: &mut PhaseTarget,
        mut below: impl FnMut(&mut PhaseTarget),
    ) {
        let clip = target.clip();
        if target.permutations().is_some() {
            below(target);
        } else {
            for part in self.showing_through(clip).parts() {
                target.set_clip(part);
                below(target);
            }
            target.set_clip(clip);
        }
        self.paint_frame(target);
    }

    /// [`paint_frame`](EguiRasterizer::paint_frame), over `background` if one is given: the
    /// phase pixels of the blocks the target's clip touches are cleared to it first, each
    /// band of rows just before it is drawn.
    pub(super) fn paint_phase(&self, target: &mut PhaseTarget, background: Option<[u8; 4]>) {
        let display = target.display_size();
        let region = target.clip();
        let grid = target.grid();
        let phase = target.phase();
        let stride = target.size().width() as usize;
        let n = i64::from(grid.n());
        if n > 1
            && !self.scattered_random_grid
            && let Some(perms) = target.permutations().cloned()
        {
            // The randomized grid: each block's own pixel for this phase, exact.
            if let Some(background) = background {
                target.clear_region(region, background);
            }
            let dst = Permuted::new(target.data_mut(), stride, n, &perms, phase.index());
            self.rasterize(dst, display, region);
            return;
        }
        let (dx, dy) = (i64::from(phase.dx()), i64::from(phase.dy()));
        // The phase rows whose samples lie in the region's display rows, in bands.
        let rows = target
            .lattice()
            .rows(region.y0, region.y1.min(display.height()));
        let (first, end) = (rows.start as usize, rows.end as usize);
        // The phase pixels to clear: those of the blocks the region touches, which may take
        // in a phase row more above or below the rows whose samples lie in it (cleared here,
        // the rest in the bands).
        let clear = background.map(|background| {
            let (px0, px1, py0, py1) = target.blocks_of(region);
            if px0 >= px1 || py0 >= py1 {
                return (0..0, 0..0, background);
            }
            (px0..px1, py0 as usize..py1 as usize, background)
        });
        if let Some((columns, rows, rgba)) = &clear {
            let data = target.data_mut();
            for y in rows.clone().filter(|y| !(first..end).contains(y)) {
                let row = &mut data[4 * stride * y..4 * stride * (y + 1)];
                crate::pixel::fill_rgba(&mut row[4 * columns.start..4 * columns.end], *rgba);
            }
        }
        if first >= end {
            return;
        }
        // A band's work is the region's part of its rows, not the phase image's whole rows.
        let lattice = target.lattice();
        let columns = lattice
            .columns(region.x0, region.x1.min(display.width()))
            .len();
        let cut = Cut::for_pool(first..end, columns);
        let costs = self.row_costs(display, cut.per_band() < end - first);
        // The display row of phase row `p` (or where it would be, past the display).
        let display_row = |p: usize| lattice.display_of(0, p as u32).1;
        let band_cost = |rows: &Range<usize>| {
            costs.of(
                display_row(rows.start) as usize,
                display_row(rows.end) as usize,
            )
        };
        bands::run(
            target.data_mut(),
            4 * stride,
            &cut,
            band_cost,
            |rows, band| {
                // The display rows of the band's phase rows, within the region.
                let band_region = crate::PixelRect {
                    y0: region.y0.max(display_row(rows.start)),
                    y1: region.y1.min(display_row(rows.end)),
                    ..region
                };
                if let Some((columns, clear_rows, rgba)) = &clear {
                    // A phase row whose sample lies in the region is in a block it touches.
                    debug_assert!(
                        columns.is_empty()
                            || (clear_rows.start <= rows.start && rows.end <= clear_rows.end)
                    );
                    for row in band.chunks_exact_mut(4 * stride) {
                        crate::pixel::fill_rgba(
                            &mut row[4 * columns.start..4 * columns.end],
                            *rgba,
                        );
                    }
                }
                let dst = Strided::new(band, stride, n, dx, dy).starting_at_row(rows.start as i64);
                self.rasterize(dst, display, band_region);
                0
            },
        );
    }

    /// Rasterizes the frame given to [`set_frame`](EguiRasterizer::set_frame) at full
    /// resolution straight into `pixels`, `0x00RRGGBB` words in rows of `size.width()`, such
    /// as a softbuffer buffer: the full-resolution renderer on its own, without a phase image
    /// or a resolve. The frame is blended over what `pixels` holds, as over an opaque
    /// surface, so clear it first. The result is exactly what a [`Compositor`] with a
    /// 1 x 1 grid shows for the same frame over the same background.
    ///
    /// # Errors
    /// [`Error::BufferSize`] if `pixels` does not hold `size.area()` words; nothing is drawn.
    ///
    /// ```
    /// # #[cfg(feature = "egui")] {
    /// use frameless::{EguiRasterizer, Size};
    ///
    /// let ctx = egui::Context::default();
    /// let input = egui::RawInput {
    ///     screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(320.0, 200.0))),
    ///     ..Default::default()
    /// };
    /// let output = ctx.run_ui(input, |ui| {
    ///     egui::Frame::new().fill(egui::Color32::RED).show(ui, |ui| ui.label("Hello"));
    /// });
    /// let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
    ///
    /// let mut rasterizer = EguiRasterizer::new();
    /// rasterizer.update_textures(output.textures_delta);
    /// rasterizer.set_frame(&primitives, output.pixels_per_point);
    /// let size = Size::new(320, 200).unwrap();
    /// let mut buffer = vec![0u32; size.area()]; // black, as 0x00RRGGBB
    /// rasterizer.paint_frame_xrgb(&mut buffer, size).unwrap();
    /// assert_eq!(buffer[size.width() as usize + 1], 0x00ff_0000); // inside the red frame
    /// assert!(rasterizer.paint_frame_xrgb(&mut buffer[1..], size).is_err());
    /// # }
    /// ```
    ///
    /// [`Compositor`]: crate::Compositor
    pub fn paint_frame_xrgb(&mut self, pixels: &mut [u32], size: Size) -> Result<(), Error> {
        self.paint_xrgb_bands(pixels, size, crate::PixelRect::of_size(size), None)
    }

    /// [`paint_frame_xrgb`](EguiRasterizer::paint_frame_xrgb) over `background`
    /// (premultiplied RGBA; its alpha is not used) instead of over what `pixels` held: the
    /// same bytes as clearing `pixels` to it first, in one pass. Whatever `pixels` hold is
    /// replaced, and the pixels that an opaque fill of the frame covers (a panel's or a
    /// window's background) are not cleared at all, since nothing under such a fill shows.
    ///
    /// # Errors
    /// [`Error::BufferSize`] if `pixels` does not hold `size.area()` words; nothing is drawn.
    pub fn paint_frame_xrgb_over(
        &mut self,
        pixels: &mut [u32],
        size: Size,
        background: [u8; 4],
    ) -> Result<(), Error> {
        let word = Some(crate::pixel::rgba_to_xrgb(background));
        self.paint_xrgb_bands(pixels, size, crate::PixelRect::of_size(size), word)
    }

    /// The frame's pixels of `region` (clipped to the display) in bands of rows into
    /// `pixels`, each band's part of the region first cleared to `background` where no
    /// opaque fill covers it, if one is given; nothing outside the region is written.
    pub(super) fn paint_xrgb_bands(
        &self,
        pixels: &mut [u32],
        size: Size,
        region: crate::PixelRect,
        background: Option<u32>,
    ) -> Result<(), Error> {
        let Some(region) = region_within(pixels, size, region)? else {
            return Ok(());
        };
        let width = size.width() as usize;
        let columns = region.x0 as usize..region.x1 as usize;
        let rows = region.y0 as usize..region.y1 as usize;
        let cut = Cut::for_pool(rows.clone(), columns.len());
        let costs = self.row_costs(size, cut.per_band() < rows.len());
        let band_cost = |rows: &Range<usize>| costs.of(rows.start, rows.end);
        bands::run(pixels, width, &cut, band_cost, |rows, band| {
            if let Some(word) = background {
                let cleared = Cleared {
                    columns: columns.clone(),
                    rows: rows.clone(),
                    lattice: Lattice::of_offsets(1, 0, 0),
                };
                self.clear_uncovered(band, width, rows.start, cleared, word);
            }
            let band_region = crate::PixelRect {
                y0: rows.start as u32,
                y1: rows.end as u32,
                ..region
            };
            let dst = Strided::new(band, width, 1, 0, 0).starting_at_row(rows.start as i64);
            self.rasterize(dst, size, band_region);
            0
        });
        Ok(())
    }

    /// The samples of one phase (`lattice`) of the frame in `region` (clipped to the display)
    /// straight into `pixels` (`0x00RRGGBB`, rows of `size.width()`) at the display pixels
    /// they sample, in bands of whole block rows, each band's samples in the region first set
    /// to `background` where no opaque fill covers them, if one is given; no other pixel is
    /// written. The same words as painting the phase into a phase image and scattering it,
    /// with no phase image; at a 1 x 1 grid, [`paint_xrgb_bands`](Self::paint_xrgb_bands).
    pub(super) fn paint_xrgb_phase_bands(
        &self,
        pixels: &mut [u32],
        size: Size,
        lattice: Lattice,
        region: crate::PixelRect,
        background: Option<u32>,
    ) -> Result<(), Error> {
        let n = lattice.n() as usize;
        if n == 1 {
            return self.paint_xrgb_bands(pixels, size, region, background);
        }
        let Some(region) = region_within(pixels, size, region)? else {
            return Ok(());
        };
        let width = size.width() as usize;
        let (dx, dy) = lattice.display_of(0, 0);
        let columns = region.x0 as usize..region.x1 as usize;
        let rows = region.y0 as usize..region.y1 as usize;
        // A band's work is its share of the region's samples.
        let cut = Cut::for_pool_aligned(rows.clone(), (columns.len() / (n * n)).max(1), n);
        let costs = self.row_costs(size, cut.per_band() < rows.len());
        let band_cost = |rows: &Range<usize>| costs.of(rows.start, rows.end);
        bands::run(pixels, width, &cut, band_cost, |band_rows, band| {
            // The band's display rows within the region.
            let within = band_rows.start.max(rows.start)..band_rows.end.min(rows.end);
            if let Some(word) = background {
                let cleared = Cleared {
                    columns: columns.clone(),
                    rows: within.clone(),
                    lattice,
                };
                self.clear_uncovered(band, width, band_rows.start, cleared, word);
            }
            let band_region = crate::PixelRect {
                y0: within.start as u32,
                y1: within.end as u32,
                ..region
            };
            // The band starts at a block's first row: phase row `start / n`.
            let mut sparse = Sparse {
                words: band,
                step: n,
                offset: dy as usize * width + dx as usize,
            };
            let (n, dx, dy) = (n as i64, i64::from(dx), i64::from(dy));
            let dst = Strided::new(&mut sparse, width, n, dx, dy)
                .starting_at_row((band_rows.start as i64) / n);
            self.rasterize(dst, size, band_region);
            0
        });
        Ok(())
    }

    /// Sets the pixels `cleared` names in `band` (display rows from `first_row`, `width` words
    /// each) to `word` where no opaque fill of the frame covers them.
    fn clear_uncovered(
        &self,
        band: &mut [u32],
        width: usize,
        first_row: usize,
        cleared: Cleared,
        word: u32,
    ) {
        let (y0, y1) = (first_row as i64, (first_row + band.len() / width) as i64);
        let w = width as i64;
        thread_local! {
            /// A thread's opaque fills that reach its band, and one row's spans of them.
            static SCRATCH: std::cell::RefCell<CoverScratch> =
                const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
        }
        SCRATCH.with_borrow_mut(|(covers, spans)| {
            covers.clear();
            covers.extend(
                self.opaque
                    .iter()
                    .map(|r| PixelBox {
                        x0: r.x0.clamp(0, w),
                        x1: r.x1.clamp(0, w),
                        ..*r
                    })
                    .filter(|r| r.y0 < y1 && r.y1 > y0 && r.x0 < r.x1),
            );
            fill_uncovered(band, width, y0, cleared, word, covers, spans);
        });
    }

    /// What drawing each display row of the frame costs, roughly, for handing out the
    /// dearest bands first; nothing when the frame is drawn in one band (`banded` false).
    /// Worked out once a frame and display size (at 1920x1080 egui's demo took 0.05 ms, which
    /// every phase of a tick would otherwise pay again before its bands start).
    fn row_costs(&self, display: Size, banded: bool) -> RowCosts {
        if !banded {
            return RowCosts(None);
        }
        let mut cached = self
            .row_costs
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let (size, sums) = &mut *cached;
        if *size != Some(display) {
            // Worked out again in the last frame's allocation, which no tick holds by now.
            match std::sync::Arc::get_mut(sums) {
                Some(sums) => self.estimate_row_costs(display, sums),
                None => {
                    let mut fresh = Vec::new();
                    self.estimate_row_costs(display, &mut fresh);
                    *sums = std::sync::Arc::new(fresh);
                }
            }
            *size = Some(display);
        }
        RowCosts(Some(sums.clone()))
    }

    /// The costs of the rows before each display row: each item costs a row what it may
    /// cover of it plus a fixed setup share, in one pass over the items. (At 1920x1080, with
    /// every band a job of its own in row order, egui's demo had one thread busy 1.28 ms and
    /// the other 1.05.)
    fn estimate_row_costs(&self, display: Size, sums: &mut Vec<i64>) {
        /// The setup of an item, in pixels' worth of drawing.
        const SETUP: i64 = 16;
        let rows = display.height() as usize;
        let (w, h) = (i64::from(display.width()), rows as i64);
        // Differences first: each item adds its per-row cost at its first row and takes it
        // away after its last.
        sums.clear();
        sums.resize(rows + 1, 0);
        for batch in &self.batches {
            let clip = batch.clip;
            for (item, &[y0, y1]) in batch.items.iter().zip(&batch.rows) {
                let (x0, x1) = match item {
                    Item::Polygon(p, _) => (p.bounds().x0, p.bounds().x1),
                    Item::Triangle(t, _) => (t.bounds().x0, t.bounds().x1),
                    Item::Quad(lo, hi, _) => (lo.x.div_euclid(256), hi.x.div_euclid(256) + 1),
                };
                let (x0, x1) = (x0.max(clip.x0).max(0), x1.min(clip.x1).min(w));
                let y0 = i64::from(y0).max(clip.y0).clamp(0, h);
                let y1 = i64::from(y1).min(clip.y1).clamp(0, h);
                if x0 >= x1 || y0 >= y1 {
                    continue;
                }
                let per_row = x1 - x0 + SETUP;
                sums[y0 as usize] += per_row;
                sums[y1 as usize] -= per_row;
            }
        }
        // Then each row's cost, then the costs of all rows before each.
        let mut row = 0;
        let mut total = 0;
        for v in sums.iter_mut() {
            row += *v;
            *v = total;
            total += row;
        }
    }

    /// Only the pixels of `region` are drawn: the same samples as a whole frame, fewer of them.
    pub(super) fn rasterize(&self, mut dst: impl Samples, display: Size, region: crate::PixelRect) {
        let (dw, dh) = (i64::from(display.width()), i64::from(display.height()));
        let (rx0, ry0) = (i64::from(region.x0), i64::from(region.y0));
        let (rx1, ry1) = (i64::from(region.x1).min(dw), i64::from(region.y1).min(dh));
        for batch in &self.batches {
            let clip = PixelBox {
                x0: batch.clip.x0.clamp(rx0, rx1.max(rx0)),
                y0: batch.clip.y0.clamp(ry0, ry1.max(ry0)),
                x1: batch.clip.x1.clamp(rx0, rx1.max(rx0)),
                y1: batch.clip.y1.clamp(ry0, ry1.max(ry0)),
            };
            let misses = |[y0, y1]: [i32; 2]| i64::from(y1) <= clip.y0 || i64::from(y0) >= clip.y1;
            if clip.x0 >= clip.x1 || clip.y0 >= clip.y1 || misses(batch.all_rows) {
                continue;
            }
            debug_assert_eq!(batch.rows.len(), batch.items.len());
            // None for a texture freed since set_frame (update_textures without set_frame):
            // its flat fills are still drawn, since fills before them may count on them to
            // cover what they skipped (see hide_occluded).
            let texture = self.textures.get(&batch.texture);
            for (item, &rows) in batch.items.iter().zip(&batch.rows) {
                if misses(rows) {
                    continue;
                }
                match (item, texture) {
                    (Item::Polygon(p, colour), _) => dst.polygon(p, clip, *colour),
                    (Item::Triangle(t, s), Some(texture)) => {
                        if s.additive {
                            dst.triangle(t, clip, &Fragment::<true> { texture, s })
                        } else {
                            dst.triangle(t, clip, &Fragment::<false> { texture, s })
                        }
                    }
                    (Item::Quad(lo, hi, s), Some(texture)) => {
                        if s.additive {
                            let shade = QuadFragment::<true> { texture, s };
                            dst.quad(*lo, *hi, clip, &shade)
                        } else {
                            let shade = QuadFragment::<false> { texture, s };
                            dst.quad(*lo, *hi, clip, &shade)
                        }
                    }
                    (_, None) => {}
                }
            }
        }
    }
}

/// The estimated cost of the rows before each display row (see `estimate_row_costs`), or
/// nothing.
struct RowCosts(Option<std::sync::Arc<Vec<i64>>>);

impl RowCosts {
    /// The estimate for display rows `y0..y1` (clamped to the display); 0 without estimates.
    fn of(&self, y0: usize, y1: usize) -> u64 {
        let Some(sums) = &self.0 else {
            return 0;
        };
        let last = sums.len().saturating_sub(1);
        let at = |y: usize| sums.get(y.min(last)).copied().unwrap_or(0);
        (at(y1) - at(y0)).max(0) as u64
    }
}

/// Where the rasterizer's samples go: a regular phase (or the whole display), or the
/// randomized grid's permuted positions.
pub(super) trait Samples {
    fn polygon(&mut self, p: &mesh::ConvexPolygon, clip: PixelBox, colour: [u8; 4]);
    fn triangle<S: Shade>(&mut self, t: &mesh::Triangle, clip: PixelBox, shade: &S);
    fn quad<S: Shade>(&mut self, lo: Fixed, hi: Fixed, clip: PixelBox, shade: &S);
}

impl<P: Pixels + ?Sized> Samples for Strided<'_, P> {
    fn polygon(&mut self, p: &mesh::ConvexPolygon, clip: PixelBox, colour: [u8; 4]) {
        p.fill(self, clip, colour);
    }

    fn triangle<S: Shade>(&mut self, t: &mesh::Triangle, clip: PixelBox, shade: &S) {
        t.draw(self, clip, shade);
    }

    fn quad<S: Shade>(&mut self, lo: Fixed, hi: Fixed, clip: PixelBox, shade: &S) {
        mesh::quad(self, lo, hi, clip, shade);
    }
}

impl<P: Pixels + ?Sized> Samples for Permuted<'_, P> {
    fn polygon(&mut self, p: &mesh::ConvexPolygon, clip: PixelBox, colour: [u8; 4]) {
        p.fill_permuted(self, clip, colour);
    }

    fn triangle<S: Shade>(&mut self, t: &mesh::Triangle, clip: PixelBox, shade: &S) {
        t.draw_permuted(self, clip, shade);
    }

    fn quad<S: Shade>(&mut self, lo: Fixed, hi: Fixed, clip: PixelBox, shade: &S) {
        mesh::quad_permuted(self, lo, hi, clip, shade);
    }
}

/// A thread's scratch for [`fill_uncovered`]: the opaque fills that reach a band, and one
/// row's spans of them.
type CoverScratch = (Vec<PixelBox>, Vec<(usize, usize)>);

/// `region` clipped to a display of `size`, `None` when nothing of it is left, after checking
/// that `pixels` hold the display.
fn region_within(
    pixels: &[u32],
    size: Size,
    region: crate::PixelRect,
) -> Result<Option<crate::PixelRect>, Error> {
    if pixels.len() != size.area() {
        return Err(Error::BufferSize {
            expected: size.area(),
            actual: pixels.len(),
        });
    }
    let region = region.intersect(&crate::PixelRect::of_size(size));
    Ok((!region.is_empty()).then_some(region))
}

/// The pixels to clear before painting: `lattice`'s samples in `columns` of display `rows`
/// (every pixel of them at a 1 x 1 grid).
struct Cleared {
    columns: Range<usize>,
    rows: Range<usize>,
    lattice: Lattice,
}

/// Sets the pixels `cleared` names in the rows of `band` (display rows from `y0`, `width`
/// words each) to `word` where none of `covers` covers them (`spans` is scratch).
fn fill_uncovered(
    band: &mut [u32],
    width: usize,
    y0: i64,
    cleared: Cleared,
    word: u32,
    covers: &[PixelBox],
    spans: &mut Vec<(usize, usize)>,
) {
    let Cleared {
        columns,
        rows,
        lattice,
    } = cleared;
    let n = lattice.n() as usize;
    let (dx, dy) = lattice.display_of(0, 0);
    let end = columns.end.min(width);
    // The first sample at or after display column `x`.
    let sample_from = |x: usize| x + (dx as usize + n - x % n) % n;
    for (k, row) in band.chunks_exact_mut(width).enumerate() {
        let y = y0 + k as i64;
        if !rows.contains(&(y as usize)) || y as usize % n != dy as usize {
            continue;
        }
        spans.clear();
        spans.extend(
            covers
                .iter()
                .filter(|r| r.y0 <= y && y < r.y1)
                .map(|r| (r.x0 as usize, r.x1 as usize)),
        );
        spans.sort_unstable();
        let mut fill = |from: usize, to: usize| {
            if n == 1 {
                row[from..to].fill(word);
            } else {
                let first = sample_from(from);
                if first < to {
                    crate::raster::fill_every(&mut row[first..to], n, word);
                }
            }
        };
        let mut x = columns.start;
        for &(a, b) in spans.iter() {
            let a = a.min(end);
            if a > x {
                fill(x, a);
            }
            x = x.max(b);
        }
        if x < end {
            fill(x, end);
        }
    }
}
