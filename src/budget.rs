//! The budget: how much a tick may spend on rendering at full resolution, and the cost model
//! that predicts what a plan costs from what the painter just cost.

use std::time::Duration;

/// What a tick may spend on painting and resolving, for
/// [`Settings::with_budget`](crate::Settings::with_budget).
///
/// Each tick the planner first plans what today's method does at the grid (the phases owed,
/// the refinement due; that is never dropped and is paid first), then spends what the budget
/// has left on rendering damaged tiles at full resolution instead: crisp and exact at once,
/// with no blur and no fade. Where everything fits, the tick shows exactly what full redraw
/// shows; where nothing beyond the phase fits, it is the plain method at the grid. The order
/// in which tiles are taken when the budget runs short is what a person looks at first: the
/// tiles damaged most recently (where things move now), then those that owe the most phases
/// (the stalest pixels), then those that owe only their refinement. While the budget takes
/// tiles, it pays for refinement this way, and the refinement that today's method does after
/// 32 ticks of waiting while something moves (up to half a full redraw in one tick) waits
/// four times as long; a budget too small to take anything refines as no budget does.
///
/// A time budget plans with room for the machine's noise: a plan must fit the budget with its
/// prediction multiplied by 1 + 1.645 standard deviations of how far recent ticks ran over
/// theirs, aiming at one tick in twenty over the budget (a spread assumed symmetric).
///
/// A budget of zero is the same as none.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Budget {
    /// Time per tick for painting and resolving, predicted from what the painter cost in the
    /// recent ticks (per pixel and per call, for each painter and each treatment); a wrong
    /// prediction is corrected in the next ticks. The choice depends on the machine's speed:
    /// for tests, use [`Budget::Pixels`].
    Time(Duration),
    /// Pixels painted per tick (display pixels at full resolution, phase pixels in a phase),
    /// the full-resolution tiles counted as the boxes they are painted in (the budget's own
    /// box, and the plan's refinement and crisp tiles):
    /// the same choices on every machine and at every thread count, for screenshot tests and
    /// benchmarks. At least the display's area, every tick is a full redraw.
    Pixels(u64),
}

impl Budget {
    /// True for a budget that allows nothing: the same as no budget.
    pub fn is_zero(&self) -> bool {
        match *self {
            Budget::Time(t) => t.is_zero(),
            Budget::Pixels(p) => p == 0,
        }
    }
}

/// The ticks that paint for which the [automatic grid](crate::Settings::auto_grid) must
/// want another grid before it switches: half a second at 60 ticks a second.
pub const AUTO_GRID_PATIENCE: u32 = 30;

/// Painting ticks without a full-resolution render after which a time budget takes one
/// tile at full resolution anyway, if the rest of its plan fits: a cost once measured too
/// high (a page fault, another process) would otherwise never be measured again. Each probe
/// that still does not fit doubles the wait, up to [`PROBE_AFTER_MOST`]: for a painter whose
/// every full-resolution call is dear (tiny-skia drawing large shapes whole, for any clip)
/// the probes become rare.
pub(crate) const PROBE_AFTER: u32 = 16;

/// The longest wait between probes (see [`PROBE_AFTER`]).
pub(crate) const PROBE_AFTER_MOST: u32 = 1024;

/// The share of its budget that the automatic grid must have to spare at a finer grid
/// before it goes finer.
const FINER_SHARE: f64 = 0.75;

/// The grid the [automatic grid](crate::Settings::auto_grid) asks for next, one step from
/// `grid`: coarser when a phase of the whole display costs more than the budget, finer when
/// at the finer grid it would cost at most [`FINER_SHARE`] of it. `share(m)` is the cost of
/// one phase of the whole display at grid size `m`, as a share of the budget (`None`:
/// unknown yet).
pub(crate) fn grid_for_budget(n: u32, share: impl Fn(u32) -> Option<f64>) -> u32 {
    match share(n) {
        Some(s) if s > 1.0 && n < 4 => n + 1,
        Some(_) if n > 1 && share(n - 1).is_some_and(|s| s <= FINER_SHARE) => n - 1,
        _ => n,
    }
}

impl std::fmt::Display for Budget {
    /// `8.3 ms a tick` or `20000 px a tick`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Budget::Time(t) => write!(f, "{} ms a tick", t.as_secs_f64() * 1e3),
            Budget::Pixels(p) => write!(f, "{p} px a tick"),
        }
    }
}

/// What a tick's plan paints: its full-resolution boxes and its phase pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Cost {
    /// Display pixels of the full-resolution boxes painted (0 for none).
    pub(crate) full_pixels: u64,
    /// Painter calls for them: one a box.
    pub(crate) full_calls: u64,
    /// Phase (and fill) pixels painted.
    pub(crate) phase_pixels: u64,
    /// Painter calls for the phase regions: those of the plan without a budget, the one a
    /// full-resolution box lies in cut into the pieces above, below and either side of it;
    /// at most `MAX_RECTS`.
    pub(crate) phase_calls: u64,
}

/// A painter's cost for one treatment, `seconds = per_pixel * pixels + per_call * calls`,
/// fitted by least squares over the recent ticks, each tick's weight falling by [`FORGET`]
/// with every newer one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct LinearFit {
    pp: f64,
    pc: f64,
    cc: f64,
    pt: f64,
    ct: f64,
    samples: u32,
}

/// The ticks a fit must have seen before its errors count towards the spread of overruns.
const WARM_SAMPLES: u32 = 8;

/// How much of the past a cost fit keeps per tick: about the last ten ticks count.
const FORGET: f64 = 0.9;

impl LinearFit {
    /// Takes one tick's measurement: `pixels` painted in `calls` calls took `seconds`.
    pub(crate) fn observe(&mut self, pixels: u64, calls: u64, seconds: f64) {
        if pixels == 0 || !seconds.is_finite() || seconds < 0.0 {
            return;
        }
        let (p, c) = (pixels as f64, calls as f64);
        let f = FORGET;
        self.pp = f * self.pp + p * p;
        self.pc = f * self.pc + p * c;
        self.cc = f * self.cc + c * c;
        self.pt = f * self.pt + p * seconds;
        self.ct = f * self.ct + c * seconds;
        self.samples = self.samples.saturating_add(1);
    }

    /// Whether the fit has seen enough ticks for its predictions to be held to: the
    /// first ticks' predictions are guesses, and their errors say nothing of the machine.
    pub(crate) fn is_warm(&self) -> bool {
        self.samples >= WARM_SAMPLES
    }

    /// `(per_pixel, per_call)` in seconds, or `None` before any measurement. Both are at
    /// least zero: where the two-parameter fit is singular or gives a negative part, the cost
    /// is taken as all per pixel.
    pub(crate) fn rates(&self) -> Option<(f64, f64)> {
        if self.samples == 0 || self.pp <= 0.0 {
            return None;
        }
        let det = self.pp * self.cc - self.pc * self.pc;
        if det > 1e-9 * self.pp * self.cc {
            let a = (self.pt * self.cc - self.ct * self.pc) / det;
            let b = (self.pp * self.ct - self.pc * self.pt) / det;
            if a >= 0.0 && b >= 0.0 {
                return Some((a, b));
            }
        }
        Some(((self.pt / self.pp).max(0.0), 0.0))
    }
}

/// One painter's cost fits, for each treatment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PainterCost {
    /// Regions painted at full resolution (one call a box of overlapping regions).
    pub(crate) full: LinearFit,
    /// Phase and fill regions.
    pub(crate) phase: LinearFit,
    /// How far ticks ran over their prediction lately: the mean of `(actual / predicted -
    /// 1)^2` over the ticks that ran over (0 for those that did not), each tick's weight
    /// falling by [`NOISE_FORGET`] with every newer one. The upper half of the spread.
    overrun: f64,
}

/// How much of the past the spread of overruns keeps per tick: about the last 30 ticks
/// count, enough to see the 1 in 20 that a 95th percentile is about.
const NOISE_FORGET: f64 = 0.97;

/// The overrun that planning leaves room for, in standard deviations of the ticks' spread
/// above their prediction: 1.645 is the normal distribution's 95th percentile.
const NOISE_SIGMAS: f64 = 1.645;

impl PainterCost {
    /// Takes one tick's prediction, made by these fits for what the tick painted, and the
    /// time it took: the spread of overruns follows.
    pub(crate) fn observe_spread(&mut self, predicted: f64, seconds: f64) {
        if !(predicted > 0.0 && seconds.is_finite() && seconds >= 0.0) {
            return;
        }
        let over = (seconds / predicted - 1.0).max(0.0);
        self.overrun = NOISE_FORGET * self.overrun + (1.0 - NOISE_FORGET) * over * over;
    }

    /// What a prediction is multiplied by before it is held against the budget, so that
    /// about one tick in twenty runs over it on a machine as noisy as lately: 1 plus
    /// [`NOISE_SIGMAS`] standard deviations of the ticks' spread above their prediction
    /// (the overruns' mean square is half the variance of a symmetric spread).
    pub(crate) fn margin(&self) -> f64 {
        1.0 + NOISE_SIGMAS * (2.0 * self.overrun).sqrt()
    }

    /// The predicted seconds of the phase regions of `cost` alone, as [`predict`] does.
    ///
    /// [`predict`]: PainterCost::predict
    pub(crate) fn predict_phases(&self, cost: &Cost) -> Option<f64> {
        let phase = self.phase.rates()?;
        Some(phase.0 * cost.phase_pixels as f64 + phase.1 * cost.phase_calls as f64)
    }

    /// The predicted seconds of painting and resolving `cost`, or `None` before the phase
    /// cost was ever measured. Until a full-resolution render has been measured, a display
    /// pixel is taken to cost what a phase pixel does.
    pub(crate) fn predict(&self, cost: &Cost) -> Option<f64> {
        let phase = self.phase.rates()?;
        let full = self.full.rates().unwrap_or(phase);
        Some(
            full.0 * cost.full_pixels as f64
                + full.1 * cost.full_calls as f64
                + phase.0 * cost.phase_pixels as f64
                + phase.1 * cost.phase_calls as f64,
        )
    }
}

/// The cost fits of every painter a compositor has ticked with, by the painter's type name
/// (a closure is a type of its own).
#[derive(Clone, Debug, Default)]
pub(crate) struct CostModel {
    painters: Vec<(&'static str, PainterCost)>,
}

impl CostModel {
    /// The fits of painter `key`, made empty when it is new.
    pub(crate) fn of(&mut self, key: &'static str) -> &mut PainterCost {
        let at = match self.painters.iter().position(|(k, _)| *k == key) {
            Some(at) => at,
            None => {
                self.painters.push((key, PainterCost::default()));
                self.painters.len() - 1
            }
        };
        &mut self.painters[at].1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fit_finds_per_pixel_and_per_call_costs_and_follows_a_change() {
        let mut fit = LinearFit::default();
        assert_eq!(fit.rates(), None);
        // 2 ns a pixel and 30 us a call, over varied ticks.
        let truth = |p: u64, c: u64| 2e-9 * p as f64 + 30e-6 * c as f64;
        for k in 0..40u64 {
            let (p, c) = (10_000 + 7_919 * (k % 13), 1 + k % 5);
            fit.observe(p, c, truth(p, c));
        }
        let (a, b) = fit.rates().unwrap();
        assert!(
            (a - 2e-9).abs() < 1e-12 && (b - 30e-6).abs() < 1e-8,
            "{a} {b}"
        );
        // The painter gets twice as slow: within a few dozen ticks the fit says so.
        for k in 0..60u64 {
            let (p, c) = (10_000 + 7_919 * (k % 13), 1 + k % 5);
            fit.observe(p, c, 2.0 * truth(p, c));
        }
        let (a, b) = fit.rates().unwrap();
        assert!(
            (a - 4e-9).abs() < 1e-11 && (b - 60e-6).abs() < 1e-7,
            "{a} {b}"
        );
    }

    #[test]
    fn a_fit_with_one_call_a_tick_or_bad_times_stays_usable() {
        let mut fit = LinearFit::default();
        fit.observe(0, 1, 1.0);
        fit.observe(100, 1, f64::NAN);
        fit.observe(100, 1, -1.0);
        assert_eq!(fit.rates(), None, "nothing usable was measured");
        for _ in 0..5 {
            fit.observe(1000, 1, 1e-3);
        }
        let (a, b) = fit.rates().unwrap();
        assert!(a >= 0.0 && b >= 0.0);
        let predicted = a * 1000.0 + b;
        assert!((predicted - 1e-3).abs() < 1e-9, "{predicted}");
    }

    #[test]
    fn the_automatic_grid_steps_to_the_finest_grid_that_keeps_the_budget() {
        // A phase of everything costs 2.0 budgets at n = 1, a quarter of that at n = 2...
        let share = |cost_at_1: f64| move |m: u32| Some(cost_at_1 / f64::from(m * m));
        assert_eq!(grid_for_budget(1, share(2.0)), 2);
        assert_eq!(
            grid_for_budget(2, share(2.0)),
            2,
            "0.5 at n = 2 fits, 2.0 at n = 1 not"
        );
        assert_eq!(
            grid_for_budget(2, share(0.7)),
            1,
            "0.7 at n = 1 leaves a quarter spare"
        );
        assert_eq!(
            grid_for_budget(2, share(0.9)),
            2,
            "0.9 at n = 1 is too tight to go finer"
        );
        assert_eq!(grid_for_budget(3, share(20.0)), 4);
        assert_eq!(
            grid_for_budget(4, share(200.0)),
            4,
            "no grid coarser than 4"
        );
        assert_eq!(
            grid_for_budget(3, |_| None),
            3,
            "nothing known, nothing changes"
        );
    }

    #[test]
    fn the_margin_grows_with_overruns_and_shrinks_when_they_stop() {
        let mut cost = PainterCost::default();
        assert_eq!(cost.margin(), 1.0, "nothing seen, no margin");
        // Ticks that alternate between their prediction and 40% over it.
        for k in 0..200 {
            cost.observe_spread(1e-3, if k % 2 == 0 { 1e-3 } else { 1.4e-3 });
        }
        let noisy = cost.margin();
        // Mean square overrun 0.08: the margin is 1 + 1.645 * 0.4.
        assert!((noisy - 1.658).abs() < 0.01, "{noisy}");
        // Ticks faster than predicted are no overrun: the margin falls back.
        for _ in 0..300 {
            cost.observe_spread(1e-3, 0.5e-3);
        }
        let calm = cost.margin();
        assert!(calm < 1.01, "{calm}");
        // Nonsense is ignored.
        cost.observe_spread(0.0, 1.0);
        cost.observe_spread(1e-3, f64::NAN);
        assert_eq!(cost.margin(), calm);
    }

    #[test]
    fn zero_budgets_are_none() {
        assert!(Budget::Pixels(0).is_zero() && Budget::Time(Duration::ZERO).is_zero());
        assert!(!Budget::Pixels(1).is_zero());
    }
}
