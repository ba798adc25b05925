//! Tiles: what each tile of the display still owes since its last damage, and the tick plan
//! that pays it.
//!
//! A tile's life: damaged, it owes the `n^2` phases again (the frameless blur and fades);
//! once it has had them all it owes its refinement, one full-resolution render that makes it
//! exactly what full redraw shows; then it costs nothing until new damage. A crisp tile owes
//! a full-resolution render as soon as it is damaged, and no phases. A tile of a painter whose
//! phases are its full-resolution pixels that has been still for two ticks and owes more
//! phases than a full-resolution render costs is rendered once at full resolution into a
//! cache, and its phases are copied from there: the same pixels for less work.

mod spend;

use crate::budget::Cost;
use crate::geometry::{PixelRect, Size};
use crate::grid::{Grid, Phase};
use crate::plan::{Region, Treatment};

/// The side of a damage tile, in display pixels, for every grid: a multiple of 1, 2, 3 and 4,
/// so that a tile holds whole blocks (every phase of them) whatever the grid, and the egui
/// rasterizer's damage cells, which are tiles, line up with the compositor's at any `n`.
pub const TILE_SIDE: u32 = 60;

/// Refinement waits for the scene to settle (no tile owing a phase), so that a drag does not
/// refine its trail every tick; but no longer than this many ticks, so that a display with
/// something always moving (a spinner) still refines the rest.
pub(crate) const REFINE_PATIENCE: u64 = 32;
/// While a budget takes tiles at full resolution (it did within the last [`REFINE_PATIENCE`]
/// ticks), it pays for refinement too, as the last of what it takes, and the refinement of
/// [`REFINE_PATIENCE`], which does not ask the budget, waits this many times longer: a tick of
/// that refinement may cost up to [`REFINE_SHARE`] of a full redraw whatever the budget. A
/// budget too small to take anything refines as no budget does.
const BUDGETED_PATIENCE: u64 = 4;
/// A refining tick renders at most this share of the display (as the bounding box of what it
/// renders) at full resolution, beside the crisp tiles: the rest of what is owed follows in
/// the next ticks, so that no tick costs more than a full redraw.
const REFINE_SHARE: (u64, u64) = (1, 2);
/// A tile is rendered into the cache once it has been still (not damaged) for this many
/// ticks: in a window a tick without an egui frame leaves every tile still for one tick, and
/// caching the whole moving window then cost the n = 2 drag a fifth more painting.
const STILL_FOR: u64 = 2;
/// More rectangles than this in one treatment are painted as their bounding box: each
/// rectangle is one painter call.
pub(crate) const MAX_RECTS: usize = 24;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Tile {
    /// Phases still owed, a bit per phase index.
    owed: u16,
    /// Owes a full-resolution render once its phases are done (refinement).
    refine: bool,
    /// Owes a full-resolution render now (a crisp tile was damaged).
    full_now: bool,
    /// Damage makes it crisp instead of blurred.
    crisp: bool,
    /// The tick it was last damaged before (the number of the first tick to plan for it).
    damaged_at: u64,
    /// Its full-resolution render since its last damage is in the compositor's cache: the
    /// phases it owes are copied from there.
    cached: bool,
}

/// The per-tile state of one display.
#[derive(Clone, Debug)]
pub(crate) struct Tiles {
    size: Size,
    grid: Grid,
    side: u32,
    cols: u32,
    rows: u32,
    tiles: Vec<Tile>,
    /// The tick at which a tile first waited for its refinement, if any waits.
    refine_waiting_since: Option<u64>,
    /// The last refining tick stopped at its budget: the next tick goes on with the rest.
    refine_continues: bool,
    /// The last tick at which a budget took tiles at full resolution: while a budget pays,
    /// it pays for refinement too (see [`BUDGETED_PATIENCE`]).
    budget_took_at: Option<u64>,
    /// Scratch for building rectangles, kept to avoid allocating per tick: the tiles
    /// marked, their runs, and the rectangles made of them.
    marks: Vec<bool>,
    runs: Vec<(u32, u32, u32, u32)>,
    marked: Vec<PixelRect>,
    /// Scratch: the tiles rendered at full resolution this tick.
    full: Vec<bool>,
    /// Scratch: the tiles a budget may take, in the order it takes them.
    candidates: Vec<u32>,
    /// Scratch: prefix sums of the phase pixels and tiles a tick paints (see `spend`).
    phase_sums: Vec<(u64, u64)>,
    /// The number of the next tick to plan: what damage is stamped with.
    now: u64,
    /// The bounding box of what the last plan rendered at full resolution before a budget
    /// took anything (crisp tiles, refinement).
    planned_full: PixelRect,
    /// Per tile, whether this tick's content paints it exactly at every phase (a recording
    /// of masks, sampled rectangles and covering solid fills: [`Tiles::begin_exact_content`]); empty when
    /// unknown.
    exact_content: Vec<bool>,
}

impl Tiles {
    pub(crate) fn new(size: Size, grid: Grid) -> Tiles {
        let mut t = Tiles {
            size,
            grid,
            side: 0,
            cols: 0,
            rows: 0,
            tiles: Vec::new(),
            refine_waiting_since: None,
            refine_continues: false,
            budget_took_at: None,
            marks: Vec::new(),
            runs: Vec::new(),
            marked: Vec::new(),
            full: Vec::new(),
            candidates: Vec::new(),
            phase_sums: Vec::new(),
            now: 0,
            planned_full: PixelRect::default(),
            exact_content: Vec::new(),
        };
        t.reset(size, grid);
        t
    }

    /// New geometry: every tile owes everything again; crisp marks are kept by area.
    pub(crate) fn reset(&mut self, size: Size, grid: Grid) {
        self.size = size;
        self.grid = grid;
        self.side = TILE_SIDE;
        self.cols = size.width().div_ceil(self.side);
        self.rows = size.height().div_ceil(self.side);
        self.tiles.clear();
        self.tiles
            .resize((self.cols * self.rows) as usize, Tile::default());
        self.refine_waiting_since = None;
        self.refine_continues = false;
        self.budget_took_at = None;
    }

    /// Starts working out, for the next plan, which tiles the tick's content paints exactly
    /// at every phase: all of them, until [`reach_exactly`](Tiles::reach_exactly) says
    /// otherwise. A tile that has had all its phases of such content needs no refinement, as
    /// an exact painter's does not.
    pub(crate) fn begin_exact_content(&mut self) {
        self.exact_content.clear();
        self.exact_content.resize(self.tiles.len(), true);
    }

    /// A call of the content reaches the tiles that `reached` touches: they are inexact from
    /// here on, except those inside `covered`, where it paints one colour at full coverage at
    /// every phase (`opaque`: exact whatever lay below; else as they were).
    pub(crate) fn reach_exactly(
        &mut self,
        reached: &PixelRect,
        covered: Option<(PixelRect, bool)>,
    ) {
        let (cols, rows) = self.span(reached);
        for row in rows {
            for col in cols.clone() {
                let inside = covered.filter(|(c, _)| {
                    let tile = self.rect_of(col, row);
                    c.intersect(&tile) == tile
                });
                let k = (row * self.cols + col) as usize;
                match inside {
                    Some((_, true)) => self.exact_content[k] = true,
                    Some((_, false)) => {}
                    None => self.exact_content[k] = false,
                }
            }
        }
    }

    /// A call of the content paints every pixel of `rect` exactly whatever lay below: the
    /// tiles wholly inside it are exact from here on, the others as they were.
    pub(crate) fn hide_exactly(&mut self, rect: &PixelRect) {
        let (cols, rows) = self.span(rect);
        for row in rows {
            for col in cols.clone() {
                let tile = self.rect_of(col, row);
                if rect.intersect(&tile) == tile {
                    self.exact_content[(row * self.cols + col) as usize] = true;
                }
            }
        }
    }

    /// Forgets which tiles the content paints exactly (for a tick of other content).
    pub(crate) fn end_exact_content(&mut self) {
        self.exact_content.clear();
    }

    /// The side of a tile in display pixels: a whole number of blocks.
    #[cfg(test)]
    pub(crate) fn side(&self) -> u32 {
        self.side
    }

    fn all_phases(&self) -> u16 {
        ((1u32 << self.grid.phase_count()) - 1) as u16
    }

    /// The tiles a rectangle touches, as column and row ranges.
    fn span(&self, rect: &PixelRect) -> (std::ops::Range<u32>, std::ops::Range<u32>) {
        let r = rect.intersect(&PixelRect::of_size(self.size));
        if r.is_empty() {
            return (0..0, 0..0);
        }
        (
            r.x0 / self.side..r.x1.div_ceil(self.side),
            r.y0 / self.side..r.y1.div_ceil(self.side),
        )
    }

    fn rect_of(&self, col: u32, row: u32) -> PixelRect {
        PixelRect::from_xywh(col * self.side, row * self.side, self.side, self.side)
            .intersect(&PixelRect::of_size(self.size))
    }

    /// Marks the tiles that `rect` touches as changed.
    pub(crate) fn damage(&mut self, rect: &PixelRect, refine: bool) {
        let all = self.all_phases();
        // At n = 1 a phase is a full-resolution render: nothing to refine.
        let refine = refine && self.grid.n() > 1;
        let (cols, rows) = self.span(rect);
        for row in rows {
            for col in cols.clone() {
                let t = &mut self.tiles[(row * self.cols + col) as usize];
                t.damaged_at = self.now;
                t.cached = false;
                if t.crisp && self.grid.n() > 1 {
                    t.owed = 0;
                    t.refine = false;
                    t.full_now = true;
                } else {
                    t.owed = all;
                    t.refine = refine;
                }
            }
        }
    }

    /// Marks every tile as changed.
    pub(crate) fn damage_all(&mut self, refine: bool) {
        self.damage(&PixelRect::of_size(self.size), refine);
    }

    /// Marks which tiles are crisp: those that any of `rects` touches. Nothing is repainted
    /// until they are damaged.
    pub(crate) fn set_crisp(&mut self, rects: &[PixelRect]) {
        for t in &mut self.tiles {
            t.crisp = false;
        }
        for rect in rects {
            let (cols, rows) = self.span(rect);
            for row in rows {
                for col in cols.clone() {
                    self.tiles[(row * self.cols + col) as usize].crisp = true;
                }
            }
        }
        // Phases a tile owes from before it became crisp are owed at full resolution now.
        if self.grid.n() > 1 {
            for t in &mut self.tiles {
                if t.crisp && (t.owed != 0 || t.refine) {
                    *t = Tile {
                        full_now: true,
                        crisp: true,
                        ..Tile::default()
                    };
                }
            }
        }
    }

    /// True when no tile owes anything.
    pub(crate) fn is_settled(&self) -> bool {
        self.tiles
            .iter()
            .all(|t| t.owed == 0 && !t.refine && !t.full_now)
    }

    /// Plans tick `tick` at `phase` and records it as done: the regions it renders, in
    /// `regions` (cleared first). `fill`: the display was just reset, so the phase is written
    /// over whole blocks everywhere. `exact_painter`: the painter's phases converge to its
    /// full-resolution render bit for bit, so nothing needs refining. `budget`: whether a
    /// plan of that cost fits the tick's budget; with one, tiles that owe anything are taken
    /// at full resolution while it lasts (see [`Budget`](crate::Budget)), after what the plan
    /// without a budget does. `reveal`: a still tile that owes more phases than a
    /// full-resolution render costs may have them copied from a cache
    /// ([`Treatment::Cached`], [`Treatment::Revealed`]); only for a painter whose phases are
    /// its full-resolution pixels, painting straight into the display.
    #[allow(
        clippy::too_many_arguments,
        reason = "one tick's inputs, each a different kind"
    )]
    pub(crate) fn plan(
        &mut self,
        tick: u64,
        phase: Phase,
        fill: bool,
        exact_painter: bool,
        reveal: bool,
        budget: Option<&dyn Fn(&Cost) -> bool>,
        regions: &mut Vec<Region>,
    ) {
        regions.clear();
        self.now = tick.saturating_add(1);
        let bit = 1u16 << phase.index();
        // A budget or a fill paints every phase.
        let reveal = reveal && !fill && budget.is_none();
        let n2 = self.grid.phase_count();
        // A phase costs about twice its share of a full-resolution render (the egui
        // rasterizer's small primitives), so a tile still for a while that owes more than half
        // of the phases plus one is cheaper rendered once.
        let caches = |t: &Tile| {
            reveal
                && !t.cached
                && tick >= t.damaged_at + STILL_FOR
                && 2 * t.owed.count_ones() > n2 + 1
        };
        let refining = if fill {
            self.full.clear();
            self.full.resize(self.tiles.len(), false);
            None
        } else {
            let paying = budget.is_some()
                && (self.budget_took_at)
                    .is_some_and(|at| tick.saturating_sub(at) <= REFINE_PATIENCE);
            Some(self.plan_refinement(tick, paying))
        };
        if let Some(fits) = budget {
            self.planned_full = self.bounds_of_full();
            self.spend(fill, bit, fits);
        }
        let rest = if fill {
            Treatment::Fill
        } else {
            Treatment::Phase
        };
        if fill && !self.full.contains(&true) {
            // The plan without a budget: one fill of the whole display.
            regions.push(Region {
                rect: PixelRect::of_size(self.size),
                treatment: Treatment::Fill,
            });
        } else {
            // Each tile owing this phase: painted, cached or revealed.
            let how = |t: &Tile| {
                if !reveal {
                    rest
                } else if t.cached {
                    Treatment::Revealed
                } else if caches(t) {
                    Treatment::Cached
                } else {
                    Treatment::Phase
                }
            };
            for treatment in [rest, Treatment::Cached, Treatment::Revealed] {
                if treatment != rest && !reveal {
                    continue;
                }
                self.marks.clear();
                let marked = (self.tiles.iter().zip(&self.full))
                    .map(|(t, &f)| !f && (fill || t.owed & bit != 0) && how(t) == treatment);
                self.marks.extend(marked);
                for &rect in self.marked_rects() {
                    regions.push(Region { rect, treatment });
                }
            }
        }
        self.marks.clear();
        self.marks.extend_from_slice(&self.full);
        for &rect in self.marked_rects() {
            regions.push(Region {
                rect,
                treatment: Treatment::Full,
            });
        }
        let exact_content = &self.exact_content;
        for (k, (t, &full)) in self.tiles.iter_mut().zip(&self.full).enumerate() {
            if full {
                *t = Tile {
                    crisp: t.crisp,
                    damaged_at: t.damaged_at,
                    ..Tile::default()
                };
            } else {
                t.cached |= t.owed & bit != 0 && caches(t);
                t.owed &= !bit;
            }
            if t.owed == 0 || !reveal {
                // Nothing more to copy (or the next phases are painted: the cache is left).
                t.cached = false;
            }
            let exact = exact_painter || exact_content.get(k).copied().unwrap_or(false);
            if exact && t.owed == 0 {
                // Its phases are the full-resolution render already.
                t.refine = false;
            }
        }
        // Refinement cut short goes on next tick; done, it waits for patience again.
        if let Some((true, cut)) = refining {
            self.refine_continues = cut;
            if !cut {
                self.refine_waiting_since = None;
            }
        }
    }

    /// The bounding box of what the last plan with a budget rendered at full resolution
    /// without the budget's additions (crisp tiles, refinement): what a budget pays before it
    /// takes anything.
    pub(crate) fn planned_full(&self) -> PixelRect {
        self.planned_full
    }

    /// The bounding box of the tiles marked in `full`.
    fn bounds_of_full(&self) -> PixelRect {
        (self.full.iter().enumerate())
            .filter(|&(_, &f)| f)
            .fold(PixelRect::default(), |acc, (i, _)| {
                acc.union(&self.rect_of(i as u32 % self.cols, i as u32 / self.cols))
            })
    }

    /// Marks in `full` the tiles rendered at full resolution without a budget: the crisp
    /// ones damaged, and on a refining tick those waiting for their refinement. Returns
    /// whether the tick refines and whether its refinement was cut short. `budget_pays`: a
    /// budget has been taking tiles, and pays for refinement while anything moves (see
    /// [`BUDGETED_PATIENCE`]).
    fn plan_refinement(&mut self, tick: u64, budget_pays: bool) -> (bool, bool) {
        let waiting = self.tiles.iter().any(|t| t.owed == 0 && t.refine);
        if !waiting {
            self.refine_waiting_since = None;
            self.refine_continues = false;
        } else if self.refine_waiting_since.is_none() {
            self.refine_waiting_since = Some(tick);
        }
        let moving = self.tiles.iter().any(|t| t.owed != 0);
        let patience_over = self.refine_waiting_since.is_some_and(|since| {
            let patience = REFINE_PATIENCE * if budget_pays { BUDGETED_PATIENCE } else { 1 };
            tick.saturating_sub(since) >= patience
        });
        // A refining tick renders the tiles waiting for their refinement at full resolution,
        // whole tile rows of them from the top, as long as their bounding box stays within
        // REFINE_SHARE of the display; the rows after it wait for the next tick. Tiles still
        // moving inside that box keep to their phases: rendered sharp with them, they would
        // be undone at the next tick (and a moving thing flashed sharp once in 32 ticks).
        let refine_all = waiting && (!moving || patience_over || self.refine_continues);
        let waits = |t: &Tile| t.owed == 0 && t.refine;
        let most = self.size.area() as u64 * REFINE_SHARE.0 / REFINE_SHARE.1;
        let mut bounds = PixelRect::default();
        let mut cut = false;
        for row in (0..self.rows).filter(|_| refine_all) {
            let tiles = &self.tiles[(row * self.cols) as usize..][..self.cols as usize];
            let (Some(first), Some(last)) =
                (tiles.iter().position(waits), tiles.iter().rposition(waits))
            else {
                continue;
            };
            let span = self
                .rect_of(first as u32, row)
                .union(&self.rect_of(last as u32, row));
            let grown = bounds.union(&span);
            if !bounds.is_empty() && grown.area() > most {
                cut = true;
                break;
            }
            bounds = grown;
        }
        self.full.clear();
        for (i, t) in self.tiles.iter().enumerate() {
            let (col, row) = (i as u32 % self.cols, i as u32 / self.cols);
            let inside = !bounds.is_empty() && bounds.contains(&self.rect_of(col, row));
            self.full.push(t.full_now || (inside && waits(t)));
        }
        (refine_all, cut)
    }

    /// The marked tiles as few rectangles (see [`rects_of_marks`](Tiles::rects_of_marks)),
    /// made in the tiles' scratch.
    fn marked_rects(&mut self) -> &[PixelRect] {
        let (mut runs, mut out) = (
            std::mem::take(&mut self.runs),
            std::mem::take(&mut self.marked),
        );
        self.rects_of_marks(&mut runs, &mut out);
        (self.runs, self.marked) = (runs, out);
        &self.marked
    }

    /// Leaves in `out` the marked tiles as few rectangles: runs along each tile row, merged
    /// with the same run on the row below; more than [`MAX_RECTS`] become their bounding box.
    fn rects_of_marks(&self, runs: &mut Vec<(u32, u32, u32, u32)>, out: &mut Vec<PixelRect>) {
        // Runs of marked tiles: (col0, col1, row0, row1).
        let rects = runs;
        rects.clear();
        for row in 0..self.rows {
            let mut col = 0;
            while col < self.cols {
                if !self.marks[(row * self.cols + col) as usize] {
                    col += 1;
                    continue;
                }
                let start = col;
                while col < self.cols && self.marks[(row * self.cols + col) as usize] {
                    col += 1;
                }
                match rects
                    .iter_mut()
                    .find(|r| r.0 == start && r.1 == col && r.3 == row)
                {
                    Some(r) => r.3 = row + 1,
                    None => rects.push((start, col, row, row + 1)),
                }
            }
        }
        let to_pixels = |&(c0, c1, r0, r1): &(u32, u32, u32, u32)| {
            self.rect_of(c0, r0).union(&self.rect_of(c1 - 1, r1 - 1))
        };
        out.clear();
        out.extend(rects.iter().map(to_pixels));
        if out.len() > MAX_RECTS {
            let bounds = out.iter().fold(PixelRect::default(), |acc, r| acc.union(r));
            out.clear();
            out.push(bounds);
        }
    }
}

/// Whether two tile rectangles `(col0, col1, row0, row1)` share a tile.
fn overlap(a: (u32, u32, u32, u32), b: (u32, u32, u32, u32)) -> bool {
    a.0 < b.1 && b.0 < a.1 && a.2 < b.3 && b.2 < a.3
}

/// The smallest tile rectangle holding both.
fn union(a: (u32, u32, u32, u32), b: (u32, u32, u32, u32)) -> (u32, u32, u32, u32) {
    (a.0.min(b.0), a.1.max(b.1), a.2.min(b.2), a.3.max(b.3))
}

/// The tile rectangle `(col0, col1, row0, row1)` (ends excluded) grown to hold tile
/// `(col, row)`.
fn grow(bounds: Option<(u32, u32, u32, u32)>, col: u32, row: u32) -> (u32, u32, u32, u32) {
    match bounds {
        None => (col, col + 1, row, row + 1),
        Some((c0, c1, r0, r1)) => (c0.min(col), c1.max(col + 1), r0.min(row), r1.max(row + 1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(tiles: &mut Tiles, tick: u64, fill: bool) -> Vec<Region> {
        let mut regions = Vec::new();
        let phase = tiles.grid.phase(tick as u32);
        tiles.plan(tick, phase, fill, false, false, None, &mut regions);
        regions
    }

    #[test]
    fn a_damaged_tile_owes_its_phases_then_one_refinement_then_nothing() {
        let size = Size::new(300, 200).unwrap();
        let grid = Grid::new(2).unwrap();
        let mut tiles = Tiles::new(size, grid);
        tiles.damage_all(false);
        assert_eq!(plan(&mut tiles, 0, true)[0].treatment, Treatment::Fill);
        // The fill did phase 0; phases 1..4 follow, then the refinement, then nothing.
        for tick in 1..4 {
            let r = plan(&mut tiles, tick, false);
            assert_eq!(r.len(), 1, "tick {tick}: {r:?}");
            assert_eq!(r[0].treatment, Treatment::Phase);
        }
        assert!(
            plan(&mut tiles, 4, false).is_empty(),
            "no refinement was asked for"
        );
        tiles.damage(&PixelRect::from_xywh(70, 70, 10, 10), true);
        for tick in 5..9 {
            let r = plan(&mut tiles, tick, false);
            assert_eq!(r.len(), 1);
            assert_eq!(r[0].rect, PixelRect::from_xywh(60, 60, 60, 60));
            assert_eq!(r[0].treatment, Treatment::Phase);
        }
        let r = plan(&mut tiles, 9, false);
        assert_eq!(
            r,
            [Region {
                rect: PixelRect::from_xywh(60, 60, 60, 60),
                treatment: Treatment::Full
            }]
        );
        assert!(tiles.is_settled());
        for tick in 10..100 {
            assert!(plan(&mut tiles, tick, false).is_empty());
        }
    }

    #[test]
    fn a_refining_tick_renders_the_waiting_tiles_and_leaves_what_still_moves_to_its_phases() {
        // Two tiles damaged once, on either side of a spinner's tile damaged every tick:
        // their bounding box holds the spinner, which must not be rendered at full
        // resolution with them (it changes again at the next tick).
        let size = Size::new(180, 60).unwrap();
        let grid = Grid::new(2).unwrap();
        let mut tiles = Tiles::new(size, grid);
        let spinner = PixelRect::from_xywh(60, 0, 60, 60);
        let waiting = [
            PixelRect::from_xywh(0, 0, 60, 60),
            PixelRect::from_xywh(120, 0, 60, 60),
        ];
        tiles.damage_all(true);
        let mut refined = None;
        for tick in 0..200u64 {
            tiles.damage(&PixelRect::from_xywh(70, 10, 10, 10), true);
            let regions = plan(&mut tiles, tick, tick == 0);
            let full: Vec<PixelRect> = (regions.iter())
                .filter(|r| r.treatment == Treatment::Full)
                .map(|r| r.rect)
                .collect();
            if full.is_empty() {
                continue;
            }
            assert_eq!(full, waiting, "tick {tick}: {regions:?}");
            let phase = |r: &Region| r.treatment == Treatment::Phase && r.rect == spinner;
            assert!(regions.iter().any(phase), "tick {tick}: {regions:?}");
            refined = Some(tick);
            break;
        }
        let tick = refined.expect("the waiting tiles were never refined");
        assert!(tick >= REFINE_PATIENCE, "refined at tick {tick}");
        // Refined once: the two tiles owe nothing more while the spinner goes on.
        for tick in tick + 1..tick + 100 {
            tiles.damage(&PixelRect::from_xywh(70, 10, 10, 10), true);
            let regions = plan(&mut tiles, tick, false);
            assert_eq!(
                (regions.iter().map(|r| r.rect).collect::<Vec<_>>(), tick),
                (vec![spinner], tick)
            );
        }
    }

    #[test]
    fn a_budget_that_pays_refines_while_moving_later_and_one_that_cannot_as_no_budget() {
        // A spinner in the first tile damages it every tick, so something always moves; the
        // last tile is damaged once and then waits for its refinement.
        let size = Size::new(600, 60).unwrap();
        let grid = Grid::new(2).unwrap();
        let one_tile = u64::from(TILE_SIDE).pow(2);
        let refined_at = |fits: Option<&dyn Fn(&Cost) -> bool>| {
            let mut tiles = Tiles::new(size, grid);
            let mut regions = Vec::new();
            tiles.damage_all(true);
            for tick in 0..400u64 {
                tiles.damage(&PixelRect::from_xywh(0, 0, 10, 10), true);
                let phase = grid.phase(tick as u32);
                tiles.plan(tick, phase, tick == 0, false, false, fits, &mut regions);
                let last = PixelRect::from_xywh(540, 0, 60, 60);
                let full = |r: &Region| r.treatment == Treatment::Full && r.rect.contains(&last);
                if tick > 4 && regions.iter().any(full) {
                    return tick;
                }
            }
            panic!("the last tile was never refined");
        };
        let plain = refined_at(None);
        let never = |_: &Cost| false;
        assert_eq!(
            refined_at(Some(&never)),
            plain,
            "a budget that takes nothing"
        );
        // A budget of one tile at full resolution takes the spinner's tile every tick (the
        // freshest damage), so it pays, and the patience's refinement waits longer.
        let one = move |c: &Cost| c.full_pixels <= one_tile;
        let paying = refined_at(Some(&one));
        assert!(
            paying >= plain + 2 * REFINE_PATIENCE,
            "refined at {paying}, without a budget at {plain}"
        );
    }

    #[test]
    fn a_still_tile_of_an_exact_painter_is_cached_once_and_its_phases_revealed() {
        let size = Size::new(300, 200).unwrap();
        let tile = PixelRect::from_xywh(60, 60, 60, 60);
        let treatments = |tiles: &mut Tiles, tick: u64, reveal: bool| -> Vec<Treatment> {
            let mut regions = Vec::new();
            let phase = tiles.grid.phase(tick as u32);
            tiles.plan(tick, phase, false, true, reveal, None, &mut regions);
            regions.iter().map(|r| r.treatment).collect()
        };
        for n in 2..=4u32 {
            let grid = Grid::new(n).unwrap();
            let mut tiles = Tiles::new(size, grid);
            tiles.damage(&tile, false);
            // Damaged for this tick and still for the next: its phases are painted. Still for
            // two ticks, it is cached if it owes more than half of the phases plus one (not
            // at n = 2), then revealed.
            assert_eq!(
                treatments(&mut tiles, 0, true),
                [Treatment::Phase],
                "n = {n}"
            );
            let caches = |owed: u32| 2 * owed > n * n + 1;
            let cached_at = (2..n * n).find(|&k| caches(n * n - k));
            let mut seen = Vec::new();
            for tick in 1..u64::from(n * n) {
                seen.extend(treatments(&mut tiles, tick, true));
            }
            let want: Vec<Treatment> = (1..n * n)
                .map(|k| match cached_at {
                    Some(c) if k == c => Treatment::Cached,
                    Some(c) if k > c => Treatment::Revealed,
                    _ => Treatment::Phase,
                })
                .collect();
            assert_eq!(seen, want, "n = {n}");
            assert_eq!(cached_at.is_some(), n > 2, "n = {n}");
            assert!(tiles.is_settled() && treatments(&mut tiles, 99, true).is_empty());
            let after_two = match caches(n * n - 2) {
                true => Treatment::Cached,
                false => Treatment::Phase,
            };
            // Damage while revealing: painted again, and cached again once still.
            tiles.damage(&tile, false);
            assert_eq!(treatments(&mut tiles, 100, true), [Treatment::Phase]);
            assert_eq!(treatments(&mut tiles, 101, true), [Treatment::Phase]);
            assert_eq!(treatments(&mut tiles, 102, true), [after_two], "n = {n}");
            // Without reveal (another painter this tick) the phase is painted, and the cache
            // is left.
            tiles.damage(&tile, false);
            assert_eq!(treatments(&mut tiles, 103, true), [Treatment::Phase]);
            assert_eq!(treatments(&mut tiles, 104, false), [Treatment::Phase]);
            assert_eq!(treatments(&mut tiles, 105, true), [after_two], "n = {n}");
            assert_eq!(treatments(&mut tiles, 106, false), [Treatment::Phase]);
        }
    }

    #[test]
    fn rectangles_cover_exactly_the_marked_tiles() {
        let size = Size::new(1000, 700).unwrap();
        let mut tiles = Tiles::new(size, Grid::new(3).unwrap());
        // Tiles are the same 60 px at every grid: at n = 3, 20 blocks a side.
        let side = tiles.side();
        assert_eq!(side, 60);
        tiles.damage(&PixelRect::from_xywh(10, 10, 300, 5), false);
        tiles.damage(&PixelRect::from_xywh(900, 600, 500, 500), false);
        let mut regions = Vec::new();
        tiles.plan(
            0,
            Grid::new(3).unwrap().phase(0),
            false,
            false,
            false,
            None,
            &mut regions,
        );
        let covered: u64 = regions.iter().map(|r| r.rect.area()).sum();
        // Columns 10..310 reach tiles 0 to 5 of row 0; the second rectangle, cut by the
        // display, is the corner from (900, 600): parts of tiles 15, 16 and rows 10, 11.
        let want = 6 * u64::from(side) * u64::from(side) + 100 * 100;
        assert_eq!(covered, want, "{regions:?}");
    }
}
