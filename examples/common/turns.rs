//! Two grids taking turns in one window, and each one's CPU over its turns: what
//! `window_cost` compares where separate runs move with the machine.

use std::time::{Duration, Instant};

/// Two grids taking turns from a start (a drag's first press, a window's first tick), each
/// turn's CPU counted for its grid once the new grid has had its settling time to pass over
/// the display: the two are measured over the same run, a turn apart, so that what the
/// machine does over a minute weighs on both alike. Turns come in pairs, one of each grid,
/// in an order that a fixed pseudo-random sequence picks, so that something a run does
/// every other turn (an animation's period) does not fall to one grid.
pub struct Turns {
    grids: [frameless::Grid; 2],
    /// How long a turn lasts, and how much of its start is not counted: the new grid fills
    /// every block and, for content that needs it, refines it.
    turn: Duration,
    settle: Duration,
    /// The pairs of turns not counted at the start: how a run starts is not how it goes on.
    skipped: u64,
    /// The turn the last tick fell in.
    current: Option<u64>,
    /// Since when the current turn is measured: the process's CPU and the wall clock.
    measuring: Option<(cpu_time::ProcessTime, Instant)>,
    /// Each measured turn: which grid, CPU, wall time.
    measured: Vec<(usize, Duration, Duration)>,
    /// The run stopped (the pointer was released, say): nothing more is measured.
    stopped: bool,
}

impl Turns {
    /// `grids[0]` and `grids[1]` in turns of `turn`, each counted from `settle` into it,
    /// the first `skipped` pairs of turns not counted.
    pub fn new(
        grids: [frameless::Grid; 2],
        turn: Duration,
        settle: Duration,
        skipped: u64,
    ) -> Turns {
        Turns {
            grids,
            turn: turn.max(Duration::from_millis(1)),
            settle,
            skipped,
            current: None,
            measuring: None,
            measured: Vec::new(),
            stopped: false,
        }
    }

    /// The turns `--alternate-with` asks for: `grid` (`None` for `--grid auto`) and `other`
    /// (`None` for `auto`) in turns of `turn`, each counted from `settle` into it, the first
    /// pair not counted; `Ok(None)` without the flag. Refused, with what `--alternate-with`
    /// needs, unless both grids are fixed and not the same.
    pub fn for_flag(
        grid: Option<frameless::Grid>,
        other: Option<Option<frameless::Grid>>,
        turn: Duration,
        settle: Duration,
    ) -> Result<Option<Turns>, &'static str> {
        match (grid, other) {
            (_, None) => Ok(None),
            (Some(grid), Some(Some(other))) if other != grid => {
                Ok(Some(Turns::new([grid, other], turn, settle, 1)))
            }
            _ => Err(
                "--alternate-with needs a fixed --grid and another fixed grid to switch to \
                      (see --help)",
            ),
        }
    }

    /// Which of the two grids turn `k` runs: pair `k / 2` in the order that bit `k / 2` of a
    /// fixed sequence (splitmix64's) picks.
    fn grid_of(k: u64) -> usize {
        let mut z = (k / 2).wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        let flip = (z ^ (z >> 31)) & 1;
        ((k % 2) ^ flip) as usize
    }

    /// The grid for a tick at `since` the start, counting the turn that ended.
    pub fn grid_at(&mut self, since: Duration) -> frameless::Grid {
        let k = u64::try_from(since.as_nanos() / self.turn.as_nanos()).unwrap_or(u64::MAX);
        if self.current != Some(k) {
            // A new turn: the one before it, measured from its settling on, is counted.
            let measured = self.measuring.take();
            if let (Some(before), Some((cpu, wall))) = (self.current, measured)
                && before / 2 >= self.skipped
            {
                let grid = Self::grid_of(before);
                self.measured.push((grid, cpu.elapsed(), wall.elapsed()));
            }
            self.current = Some(k);
        }
        let into = since.as_nanos() % self.turn.as_nanos();
        if into >= self.settle.as_nanos() && self.measuring.is_none() && !self.stopped {
            self.measuring = cpu_time::ProcessTime::try_now()
                .ok()
                .map(|cpu| (cpu, Instant::now()));
        }
        self.grids[Self::grid_of(k)]
    }

    /// The run stopped: the turn under way is not counted, nor any after it.
    pub fn stop(&mut self) {
        self.stopped = true;
        self.measuring = None;
    }

    /// "grids in turns of T s: n = A CPU a% over s s in k turns, n = B ...; n = B / n = A r,
    /// by turns r1 r2 ... (median m)": each `ri` a turn of B against the nearest turns of A
    /// before and after it.
    pub fn summary(&self) -> String {
        let head = format!("grids in turns of {} s: ", self.turn.as_secs_f64());
        let share = |grid: usize| {
            let (cpu, wall, turns) = (self.measured.iter())
                .filter(|t| t.0 == grid)
                .fold((0.0, 0.0, 0), |(c, w, k), t| {
                    (c + t.1.as_secs_f64(), w + t.2.as_secs_f64(), k + 1)
                });
            (cpu / wall.max(1e-9), wall, turns)
        };
        let [(a, wall_a, turns_a), (b, wall_b, turns_b)] = [share(0), share(1)];
        if turns_a == 0 || turns_b == 0 {
            return format!("{head}no turn of each grid was measured (the run was too short)");
        }
        // Each turn of the second grid against the mean of the first grid's nearest turns
        // before and after it (the one there is at an end): a machine that speeds up or
        // slows down steadily weighs on both alike.
        let rate =
            |t: &(usize, Duration, Duration)| t.1.as_secs_f64() / t.2.as_secs_f64().max(1e-9);
        let turns = &self.measured;
        let ratios: Vec<f64> = (0..turns.len())
            .filter(|&k| turns[k].0 == 1)
            .map(|k| {
                let before = turns[..k].iter().rev().find(|t| t.0 == 0);
                let after = turns[k + 1..].iter().find(|t| t.0 == 0);
                let beside: Vec<f64> = before.into_iter().chain(after).map(rate).collect();
                let mean = beside.iter().sum::<f64>() / beside.len() as f64;
                rate(&turns[k]) / mean.max(1e-9)
            })
            .collect();
        let shown: Vec<String> = ratios.iter().map(|r| format!("{r:.3}")).collect();
        let [na, nb] = self.grids.map(|g| g.n());
        format!(
            "{head}n = {na} CPU {:.1}% over {wall_a:.2} s in {turns_a} turns, n = {nb} CPU \
             {:.1}% over {wall_b:.2} s in {turns_b} turns; n = {nb} / n = {na} {:.3}, by turns \
             {} (median {:.3})",
            a * 100.0,
            b * 100.0,
            b / a.max(1e-9),
            shown.join(" "),
            super::cli::median(&ratios)
        )
    }
}
