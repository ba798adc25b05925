//! Scheduling: which phase the next tick renders, with a tick counter that cannot wrap.

use crate::grid::{Grid, Phase};

/// Hands out one phase per tick in the grid's order.
///
/// The position in the cycle is kept on its own, modulo `n^2`, so the phase sequence never
/// glitches however long the program runs; the total tick count saturates at `u64::MAX`
/// instead of wrapping (2^64 is not a multiple of 9, so a wrapping counter would skip phases
/// for `n = 3`).
#[derive(Clone, Debug)]
pub struct Schedule {
    grid: Grid,
    position: u32,
    ticks: u64,
}

impl Schedule {
    /// A schedule that starts at the first phase of `grid`'s order.
    pub fn new(grid: Grid) -> Schedule {
        Schedule::starting_at(grid, 0)
    }

    /// A schedule whose tick counter starts at `tick`, at the phase that tick would have.
    pub fn starting_at(grid: Grid, tick: u64) -> Schedule {
        Schedule {
            grid,
            position: (tick % u64::from(grid.phase_count())) as u32,
            ticks: tick,
        }
    }

    /// The grid this schedule walks.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// Ticks handed out so far (plus the start value); saturates at `u64::MAX`.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The phase the next tick will render.
    pub fn peek(&self) -> Phase {
        self.grid.phase(self.position)
    }

    /// Returns the phase for this tick and moves on to the next.
    pub fn advance(&mut self) -> Phase {
        let phase = self.peek();
        self.position = (self.position + 1) % self.grid.phase_count();
        self.ticks = self.ticks.saturating_add(1);
        phase
    }

    /// Switches to another grid; the next tick starts that grid's order from its first phase.
    pub fn set_grid(&mut self, grid: Grid) {
        if grid != self.grid {
            self.grid = grid;
            self.position = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counter_near_its_maximum_keeps_the_phase_order() {
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            let mut s = Schedule::starting_at(grid, u64::MAX - 20);
            let mut last = s.peek().index();
            for _ in 0..100 {
                let p = s.advance();
                assert_eq!(p.index(), last);
                last = (last + 1) % grid.phase_count();
                assert_eq!(s.peek().index(), last);
            }
            assert_eq!(s.ticks(), u64::MAX);
        }
    }

    #[test]
    fn a_million_ticks_visit_every_phase_equally() {
        let grid = Grid::new(3).unwrap();
        let mut s = Schedule::new(grid);
        let mut counts = [0u32; 9];
        for _ in 0..1_000_000 {
            counts[s.advance().index() as usize] += 1;
        }
        // 1_000_000 = 9 * 111_111 + 1: phase 0 gets the one extra tick.
        assert_eq!(counts[0], 111_112);
        assert!(counts[1..].iter().all(|&c| c == 111_111));
        assert_eq!(s.ticks(), 1_000_000);
    }
}
