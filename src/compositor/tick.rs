//! One tick, stage by stage: plan what it owes, paint what is owed at full resolution, then
//! paint and resolve the phase regions (or, on the regular grid with a painter that writes
//! the display's own format, paint them all straight into the display).

use std::time::{Duration, Instant};

use super::{Compositor, full_target};
use crate::budget::{
    AUTO_GRID_PATIENCE, Budget, Cost, PROBE_AFTER, PROBE_AFTER_MOST, PainterCost, grid_for_budget,
};
use crate::geometry::PixelRect;
use crate::grid::Grid;
use crate::paint::regions::{paint_apart, paint_full_in_bands};
use crate::paint::{Capabilities, PhasePainter};
use crate::plan::{Region, Treatment};
use crate::report::TickReport;
use crate::resolve::{ResolveMode, copy_full, resolve_into};
use crate::target::Shared;
use crate::variant::Variant;

/// What a tick works with, kept from tick to tick so that a warm tick allocates nothing.
#[derive(Debug, Default)]
pub(super) struct TickScratch {
    /// Phase images a shared painter paints separate regions into at once, one a thread.
    apart: Vec<crate::target::PhaseTarget>,
    /// Full-resolution images it paints bands of rows into at once, one a thread.
    full_bands: Vec<crate::target::PhaseTarget>,
    /// The bytes of each region or band painted apart, to be copied in.
    bytes: Vec<Vec<u8>>,
    /// The tick's phase regions, for a shared painter.
    phased: Vec<PixelRect>,
    /// The bounding boxes of the clusters of overlapping full-resolution regions.
    clusters: Vec<PixelRect>,
    /// The full-resolution renders of [`Treatment::Cached`] regions, in the display's format
    /// and size, that their later [`Treatment::Revealed`] phases are copied from.
    cache: Vec<u32>,
}

impl Compositor {
    /// One tick: `painter` draws, or `shared` (the same painter, callable from several
    /// threads) where the pool has more than one thread.
    pub(super) fn run_tick<P: PhasePainter + ?Sized>(
        &mut self,
        painter: &mut P,
        shared: Option<Shared<'_>>,
    ) -> TickReport {
        let caps = painter.capabilities();
        // A painter's costs are learnt apart from other painters' (a closure is a type).
        let painter_key = std::any::type_name::<P>();
        let (mut report, regions) = self.plan_tick(caps, painter_key);
        self.target.set_phase(report.tick, report.phase);
        let (full, phases) = if self.paints_into_display(caps, &regions) {
            self.paint_display(painter, &regions, &mut report)
        } else {
            let full = self.paint_full_resolution(painter, shared, &regions, &mut report);
            let phases = self.paint_and_resolve(painter, shared, &regions, &mut report);
            (full, phases)
        };
        report.full_resolution_pixels += full.pixels;
        // Only a time budget predicts from costs. A fill follows a reset: its first touches
        // of fresh memory are not the painter's.
        let timed = matches!(self.settings.budget, Some(Budget::Time(_)));
        if timed && report.mode != ResolveMode::Fill {
            self.learn_costs(painter_key, &regions, full, phases);
        }
        self.keep_plan(report.tick, report.phase, regions);
        report.settled = !self.needs_fill && self.tiles.is_settled();
        if !report.is_idle() {
            self.follow_budget_with_grid(painter_key);
        }
        report
    }

    /// The automatic grid: after a tick that painted, the grid the budget asks for (see
    /// [`Settings::auto_grid`](crate::Settings::auto_grid)), switched to once it has asked
    /// for it [`AUTO_GRID_PATIENCE`] times in a row.
    fn follow_budget_with_grid(&mut self, painter: &'static str) {
        let (Some(budget), true) = (self.settings.budget, self.settings.auto_grid) else {
            return;
        };
        let costs = *self.costs.of(painter);
        let size = self.display.size();
        // A phase of the whole display, beside what the plan renders at full resolution
        // whatever the budget (crisp tiles, refinement), which no grid makes cheaper.
        let full = self.tiles.planned_full().area();
        let share = |m: u32| {
            let phase = size.div_ceil(m).area() as u64;
            match budget {
                Budget::Pixels(most) => Some((phase + full) as f64 / most as f64),
                Budget::Time(most) => {
                    let cost = Cost {
                        full_pixels: full,
                        full_calls: u64::from(full > 0),
                        phase_pixels: phase,
                        phase_calls: 1,
                    };
                    // The mean prediction: the margin is for what the budget takes besides.
                    costs.predict(&cost).map(|s| s / most.as_secs_f64())
                }
            }
        };
        let n = self.settings.grid.n();
        let wanted = Grid::new(grid_for_budget(n, share)).unwrap_or(self.settings.grid);
        self.grid_wanted = match self.grid_wanted {
            (grid, count) if grid == wanted => (grid, count.saturating_add(1)),
            _ => (wanted, 1),
        };
        if wanted != self.settings.grid && self.grid_wanted.1 >= AUTO_GRID_PATIENCE {
            self.set_grid(wanted);
            self.grid_wanted = (wanted, 0);
        }
    }

    /// Planning: the next phase, and the regions that the tiles owe this tick, with what the
    /// budget takes at full resolution besides (predicted from `painter`'s costs for a time
    /// budget).
    fn plan_tick(
        &mut self,
        caps: Capabilities,
        painter: &'static str,
    ) -> (TickReport, Vec<Region>) {
        let tick = self.schedule.ticks();
        let phase = self.schedule.advance();
        if !self.settings.damage_tracking {
            self.tiles.damage_all(false);
        }
        let mut regions = std::mem::take(&mut self.plan.regions);
        let fill = std::mem::take(&mut self.needs_fill);
        // The regular grid shows a strided painter's samples as they are; the randomized one
        // too, for a painter that samples where each phase pixel is resolved.
        let exact = caps.converges_exactly
            && match self.settings.variant {
                Variant::Regular => true,
                Variant::Random { .. } => caps.samples_where_resolved,
                _ => false,
            };
        let budget = self.settings.budget;
        let costs = match budget {
            Some(Budget::Time(_)) => *self.costs.of(painter),
            _ => PainterCost::default(),
        };
        // A time budget that has seen no full-resolution render for a while takes one tile
        // (if the phases fit): a cost once measured too high is measured again. Until one
        // has been measured, it takes one tile at most: a display pixel at full resolution
        // may cost many times a phase pixel.
        let probe = self.since_full >= self.probe_after;
        let one_tile = u64::from(crate::tiles::TILE_SIDE).pow(2);
        let full_known = costs.full.rates().is_some();
        let fits = |cost: &Cost| match budget {
            Some(Budget::Pixels(most)) => cost.full_pixels + cost.phase_pixels <= most,
            Some(Budget::Time(most)) => {
                // Room for the machine's noise lately (see `PainterCost::margin`).
                let most = most.as_secs_f64() / costs.margin();
                let fits = |s: Option<f64>| s.is_some_and(|s| s <= most);
                let small = cost.full_pixels <= one_tile;
                (fits(costs.predict(cost)) && (full_known || small))
                    || (probe && small && fits(costs.predict_phases(cost)))
            }
            None => false,
        };
        let spend = budget.map(|_| &fits as &dyn Fn(&Cost) -> bool);
        // A still tile's phases may be copied from its full-resolution render where that is
        // what painting them gives: an exact painter that paints straight into the display.
        let reveal = exact
            && caps.paints_xrgb
            && self.settings.variant == Variant::Regular
            && self.settings.grid.n() > 1;
        self.tiles
            .plan(tick, phase, fill, exact, reveal, spend, &mut regions);
        let mode = if fill {
            ResolveMode::Fill
        } else {
            ResolveMode::Scatter
        };
        let report = TickReport {
            tick,
            phase,
            mode,
            paint_calls: 0,
            painted_pixels: 0,
            full_resolution_pixels: 0,
            resolved_pixels: 0,
            refined: false,
            settled: false,
        };
        (report, regions)
    }

    /// Whether the tick's painter writes the display's own format on the regular grid, with
    /// no region that fills whole blocks: then it paints its regions (phase, crisp and
    /// refined ones alike) straight into the display at the pixels each samples, with no
    /// phase image and no resolve.
    fn paints_into_display(&self, caps: Capabilities, regions: &[Region]) -> bool {
        self.settings.variant == Variant::Regular
            && caps.paints_xrgb
            && !regions.is_empty()
            && regions.iter().all(|r| r.treatment != Treatment::Fill)
    }

    /// The regions straight into the display: a phase region's samples (every pixel at a
    /// 1 x 1 grid), a full-resolution region's pixels. The painter clears what it does not
    /// cover: a separate clear of the display took 0.6 ms at 1920x1080 on one thread and on
    /// two, as long as a quarter of the frame's paint; a phase image painted and copied in
    /// cost the damaged egui drag at 1280x800 a resolve of 0.6 ms a tick at n = 1 and 0.26
    /// ms at n = 2.
    ///
    /// Returns what it painted at full resolution, and the time of the phase regions.
    fn paint_display<P: PhasePainter + ?Sized>(
        &mut self,
        painter: &mut P,
        regions: &[Region],
        report: &mut TickReport,
    ) -> (FullWork, Duration) {
        let size = self.display.size();
        let (grid, phase) = (self.settings.grid, report.phase);
        let lattice = self.target.lattice();
        let (mut full, mut phases) = (FullWork::default(), Duration::ZERO);
        for region in regions {
            let (rect, start) = (region.rect, Instant::now());
            if matches!(region.treatment, Treatment::Cached | Treatment::Revealed) {
                let background = self.settings.background;
                let cache = &mut self.scratch.cache;
                if region.treatment == Treatment::Cached {
                    cache.resize(size.area(), 0);
                    let whole = Grid::FULL.phase(0);
                    painter.paint_xrgb(cache, size, Grid::FULL, whole, rect, background);
                    report.paint_calls += 1;
                    report.painted_pixels += rect.area();
                    report.full_resolution_pixels += rect.area();
                }
                let pixels = self.display.pixels_mut();
                report.resolved_pixels += copy_samples(cache, pixels, size, lattice, rect);
                self.presents.record(rect, Some(phase));
                phases += start.elapsed();
                continue;
            }
            let whole = region.treatment == Treatment::Full || grid == Grid::FULL;
            let (g, p) = match whole {
                true => (Grid::FULL, Grid::FULL.phase(0)),
                false => (grid, phase),
            };
            let background = self.settings.background;
            painter.paint_xrgb(self.display.pixels_mut(), size, g, p, rect, background);
            self.presents.record(rect, (!whole).then_some(phase));
            report.paint_calls += 1;
            if region.treatment == Treatment::Full {
                report.painted_pixels += rect.area();
                report.refined = true;
                full.pixels += rect.area();
                full.boxes += 1;
                full.time += start.elapsed();
            } else {
                report.painted_pixels += lattice.blocks_in(&rect);
                phases += start.elapsed();
            }
        }
        (full, phases)
    }

    /// The full-resolution regions (refinement, crisp tiles, what a budget takes), painted
    /// into the full-resolution image in one call a cluster of overlapping regions, over the
    /// cluster's bounding box, and each cluster's regions (only they) copied into the display.
    ///
    /// Returns what it painted, for the cost fits.
    fn paint_full_resolution<P: PhasePainter + ?Sized>(
        &mut self,
        painter: &mut P,
        shared: Option<Shared<'_>>,
        regions: &[Region],
        report: &mut TickReport,
    ) -> FullWork {
        let mut clusters = std::mem::take(&mut self.scratch.clusters);
        full_clusters(regions, &mut clusters);
        if clusters.is_empty() {
            self.scratch.clusters = clusters;
            return FullWork::default();
        }
        let start = Instant::now();
        let (size, background) = (self.display.size(), self.settings.background);
        let full = self
            .full
            .get_or_insert_with(|| full_target(size, background));
        full.set_phase(report.tick, Grid::FULL.phase(0));
        for &bounds in &clusters {
            full.clear_region(bounds, background);
            full.set_clip(bounds);
            match shared {
                Some(paint) if crate::bands::threads() > 1 => {
                    let scratch = &mut self.scratch;
                    let (targets, bytes) = (&mut scratch.full_bands, &mut scratch.bytes);
                    paint_full_in_bands(paint, full, targets, bounds, background, bytes);
                }
                _ => painter.paint(full),
            }
            report.paint_calls += 1;
            report.painted_pixels += bounds.area();
            // Copied before the next cluster is painted: a painter draws what reaches its
            // clip whole, so the next paint may draw over this cluster's pixels again.
            let inside = |r: &&Region| r.treatment == Treatment::Full && bounds.contains(&r.rect);
            for region in regions.iter().filter(inside) {
                report.resolved_pixels += copy_full(full, &mut self.display, region.rect);
                self.presents.record(region.rect, None);
            }
        }
        report.refined = true;
        let work = FullWork {
            pixels: clusters.iter().map(PixelRect::area).sum(),
            boxes: clusters.len() as u64,
            time: start.elapsed(),
        };
        self.scratch.clusters = clusters;
        work
    }

    /// Each phase region in turn, painted (a shared painter's all at once, beforehand) and
    /// resolved into the display.
    ///
    /// Returns the time it took.
    fn paint_and_resolve<P: PhasePainter + ?Sized>(
        &mut self,
        painter: &mut P,
        shared: Option<Shared<'_>>,
        regions: &[Region],
        report: &mut TickReport,
    ) -> Duration {
        // Only a tick painted straight into the display copies from the cache.
        debug_assert!(
            !regions
                .iter()
                .any(|r| matches!(r.treatment, Treatment::Cached | Treatment::Revealed)),
            "{regions:?}"
        );
        let start = Instant::now();
        let background = self.settings.background;
        // A shared painter paints the phase regions apart, all at once, beforehand.
        let mut phased = std::mem::take(&mut self.scratch.phased);
        phased.clear();
        if let Some(paint) = shared
            && crate::bands::threads() > 1
        {
            let phase_regions = regions.iter().filter(|r| r.treatment != Treatment::Full);
            phased.extend(phase_regions.map(|r| r.rect));
            if phased.len() > 1 {
                let scratch = &mut self.scratch;
                let (targets, bytes) = (&mut scratch.apart, &mut scratch.bytes);
                paint_apart(paint, &self.target, targets, &phased, background, bytes);
            } else {
                phased.clear();
            }
        }
        let mut painted_apart = self.scratch.bytes[..phased.len()].iter();
        let lattice = self.target.lattice();
        for region in regions {
            let rect = region.rect;
            // Full-resolution regions were copied as they were painted.
            let Some(mode) = ResolveMode::of(region.treatment) else {
                continue;
            };
            match painted_apart.next() {
                Some(bytes) => self.target.set_region_bytes(rect, bytes),
                None => {
                    self.target.set_clip(rect);
                    painter.paint_over(&mut self.target, background);
                }
            }
            report.paint_calls += 1;
            report.painted_pixels += lattice.blocks_in(&rect);
            let variant = self.settings.variant;
            let (written, as_phase) =
                resolve_into(&self.target, &mut self.display, mode, &variant, rect);
            report.resolved_pixels += written;
            self.presents.record(rect, as_phase.then_some(report.phase));
        }
        self.scratch.phased = phased;
        start.elapsed()
    }

    /// Takes what this tick's full-resolution and phase work cost into `painter`'s cost fits.
    fn learn_costs(
        &mut self,
        painter: &'static str,
        regions: &[Region],
        full: FullWork,
        phases: Duration,
    ) {
        let lattice = self.target.lattice();
        let (mut pixels, mut calls) = (0, 0);
        for region in regions.iter().filter(|r| r.treatment != Treatment::Full) {
            pixels += lattice.blocks_in(&region.rect);
            calls += 1;
        }
        let costs = self.costs.of(painter);
        // How far the tick ran over what these fits predict for what it painted.
        let painted = Cost {
            full_pixels: full.pixels,
            full_calls: full.boxes,
            phase_pixels: pixels,
            phase_calls: calls,
        };
        let warm = costs.phase.is_warm() && (full.boxes == 0 || costs.full.is_warm());
        if let (true, Some(predicted)) = (warm, costs.predict(&painted)) {
            costs.observe_spread(predicted, (phases + full.time).as_secs_f64());
        }
        costs.phase.observe(pixels, calls, phases.as_secs_f64());
        let (pixels_full, boxes) = (full.pixels, full.boxes);
        costs
            .full
            .observe(pixels_full, boxes, full.time.as_secs_f64());
        let costs = *costs;
        if boxes == 0 {
            self.since_full = self.since_full.saturating_add(1);
            return;
        }
        // A probe that would not fit by the costs now measured makes the next one wait longer.
        let probed = self.since_full >= self.probe_after;
        let still_dear = costs.predict(&Cost {
            full_pixels: pixels_full,
            full_calls: boxes,
            ..Cost::default()
        });
        let budget = match self.settings.budget {
            Some(Budget::Time(t)) => t.as_secs_f64(),
            _ => f64::INFINITY,
        };
        self.probe_after = match probed && still_dear.is_some_and(|s| s > budget) {
            true => (self.probe_after * 2).min(PROBE_AFTER_MOST),
            false => PROBE_AFTER,
        };
        self.since_full = 0;
    }
}

/// What a tick painted at full resolution: display pixels, boxes (a painter call each), time.
#[derive(Clone, Copy, Debug, Default)]
struct FullWork {
    pixels: u64,
    boxes: u64,
    time: Duration,
}

/// Copies the samples of `lattice`'s phase in display pixels `rect` from `from` into `to`
/// (both the display's `0x00RRGGBB` words, of `size`), and returns how many.
fn copy_samples(
    from: &[u32],
    to: &mut [u32],
    size: crate::Size,
    lattice: crate::grid::Lattice,
    rect: PixelRect,
) -> u64 {
    let width = size.width() as usize;
    let rect = rect.intersect(&PixelRect::of_size(size));
    let mut copied = 0;
    for (row, columns) in lattice.sample_rows(&rect, rect.y0, rect.y1) {
        let at = row as usize * width;
        let span = at + columns.start as usize..at + columns.end as usize;
        copied +=
            crate::raster::copy_every(&from[span.clone()], &mut to[span], lattice.n() as usize);
    }
    copied
}

/// Leaves in `boxes` the boxes the full-resolution regions are painted in, a painter call
/// each: the regions whose bounding boxes overlap share one (the plan's refinement and crisp
/// tiles and what a budget takes elsewhere are two calls, not one box over both and what lies
/// between).
fn full_clusters(regions: &[Region], boxes: &mut Vec<PixelRect>) {
    boxes.clear();
    boxes.extend(
        (regions.iter())
            .filter(|r| r.treatment == Treatment::Full)
            .map(|r| r.rect),
    );
    let mut merged = true;
    while merged {
        merged = false;
        'pairs: for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                if !boxes[i].intersect(&boxes[j]).is_empty() {
                    boxes[i] = boxes[i].union(&boxes[j]);
                    boxes.swap_remove(j);
                    merged = true;
                    break 'pairs;
                }
            }
        }
    }
}
