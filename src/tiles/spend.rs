//! Spending a budget: which owing tiles a tick renders at full resolution, freshest damage
//! first, for as long as the budget lasts.

use super::*;

impl Tiles {
    /// Takes more tiles at full resolution (marks them in `full`) while `fits` says the plan
    /// still fits the budget: every tile that owes anything is a candidate, the most recently
    /// damaged first, then those owing the most phases, then those owing only their
    /// refinement (each group in raster order). A candidate that does not fit is passed over
    /// for the next, which may. The tiles taken are painted as their bounding box (merged with
    /// today's full-resolution box if the two overlap, a call of its own if not), so every
    /// candidate inside it is taken with it, and its phase pixels are saved.
    pub(super) fn spend(&mut self, fill: bool, bit: u16, fits: &dyn Fn(&Cost) -> bool) {
        let owes = |t: &Tile| fill || t.owed != 0 || t.refine;
        let phased = |t: &Tile| fill || t.owed & bit != 0;
        let lattice = crate::grid::Lattice::new(self.grid, self.grid.phase(0));
        // Prefix sums over the tile grid of the phase pixels and tiles the phase paints
        // now: the phase work that a box of full-resolution tiles saves, at once.
        let (cols, rows) = (self.cols as usize, self.rows as usize);
        let mut sums = std::mem::take(&mut self.phase_sums);
        sums.clear();
        sums.resize((cols + 1) * (rows + 1), (0, 0));
        // Today's full-resolution tiles' box (tile columns and rows, ends excluded).
        let mut planned: Option<(u32, u32, u32, u32)> = None;
        for row in 0..rows {
            for col in 0..cols {
                let i = row * cols + col;
                let (t, full) = (&self.tiles[i], self.full[i]);
                let here = if !full && phased(t) {
                    (lattice.blocks_in(&self.rect_of(col as u32, row as u32)), 1)
                } else {
                    (0, 0)
                };
                if full {
                    planned = Some(grow(planned, col as u32, row as u32));
                }
                let at = |r: usize, c: usize| sums[r * (cols + 1) + c];
                let (up, left, corner) = (at(row, col + 1), at(row + 1, col), at(row, col));
                sums[(row + 1) * (cols + 1) + col + 1] = (
                    here.0 + up.0 + left.0 - corner.0,
                    here.1 + up.1 + left.1 - corner.1,
                );
            }
        }
        let mut candidates = std::mem::take(&mut self.candidates);
        candidates.clear();
        candidates.extend(
            (0..self.tiles.len() as u32)
                .filter(|&i| !self.full[i as usize] && owes(&self.tiles[i as usize])),
        );
        candidates.sort_by_key(|&i| {
            let t = &self.tiles[i as usize];
            let phases = if fill { 16 } else { t.owed.count_ones() };
            (
                std::cmp::Reverse(t.damaged_at),
                std::cmp::Reverse(phases),
                i,
            )
        });
        let total = sums[(rows + 1) * (cols + 1) - 1];
        // The calls of the plan without a budget.
        self.marks.clear();
        let base = (self.tiles.iter().zip(&self.full)).map(|(t, &f)| !f && phased(t));
        self.marks.extend(base);
        let base_calls = self.marked_rects().len() as u64;
        let area = |b: (u32, u32, u32, u32)| {
            let first = self.rect_of(b.0, b.2);
            first.union(&self.rect_of(b.1 - 1, b.3 - 1)).area()
        };
        // The box the budget takes, as the paint stage paints it: with today's box as one
        // call if the two overlap, as a call of its own if not.
        let painted = |b: (u32, u32, u32, u32)| match planned {
            Some(p) if overlap(b, p) => (union(b, p), None),
            other => (b, other),
        };
        let cost_of = |b: (u32, u32, u32, u32)| {
            let (b, apart) = painted(b);
            let (c0, c1, r0, r1) = (b.0 as usize, b.1 as usize, b.2 as usize, b.3 as usize);
            let at = |r: usize, c: usize| sums[r * (cols + 1) + c];
            let inside = (
                at(r1, c1).0 + at(r0, c0).0 - at(r0, c1).0 - at(r1, c0).0,
                at(r1, c1).1 + at(r0, c0).1 - at(r0, c1).1 - at(r1, c0).1,
            );
            // The box cuts the phase regions it lies in into the pieces above, below and
            // either side of it: one region becomes as many as there are pieces.
            let phase_tiles = total.1 - inside.1;
            let pieces = u64::from(b.2 > 0)
                + u64::from(b.3 < self.rows)
                + u64::from(b.0 > 0)
                + u64::from(b.1 < self.cols);
            let calls = match (phase_tiles, inside.1) {
                (0, _) => 0,
                (_, 0) => base_calls,
                _ => (base_calls + pieces).saturating_sub(1).max(1),
            };
            Cost {
                full_pixels: area(b) + apart.map_or(0, area),
                full_calls: 1 + u64::from(apart.is_some()),
                phase_pixels: total.0 - inside.0,
                phase_calls: calls.min(MAX_RECTS as u64).min(phase_tiles),
            }
        };
        // Grown from the first tile taken, not from today's box: the freshest damage, not
        // what lies next to a crisp panel, decides where the box is.
        let mut taken: Option<(u32, u32, u32, u32)> = None;
        for &i in &candidates {
            let grown = grow(taken, i % self.cols, i / self.cols);
            if taken != Some(grown) && fits(&cost_of(grown)) {
                taken = Some(grown);
            }
        }
        // Every owing tile in what is painted comes with it (today's plan as it is when the
        // budget takes nothing).
        if taken.is_some() {
            self.budget_took_at = Some(self.now.saturating_sub(1));
        }
        if let Some((c0, c1, r0, r1)) = taken.map(|b| painted(b).0) {
            for &i in &candidates {
                let (col, row) = (i % self.cols, i / self.cols);
                if (c0..c1).contains(&col) && (r0..r1).contains(&row) {
                    self.full[i as usize] = true;
                }
            }
        }
        self.candidates = candidates;
        self.phase_sums = sums;
    }
}
