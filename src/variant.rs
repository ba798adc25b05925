//! The variants: which of the paper's mappings from phase image to display a compositor
//! uses (paper section 5), and their parameters.

/// Which of the paper's mappings from phase image to display the resolve step uses (paper
/// section 5). All are chosen at run time, between any two ticks.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[non_exhaustive]
pub enum Variant {
    /// Each phase pixel writes its one pixel of the block at the phase's offset (section 3).
    #[default]
    Regular,
    /// Locally randomized grid (section 5.1): each block has its own phase-to-pixel
    /// permutation, drawn from `seed`. Every pixel is still written once per cycle. Painters
    /// render the regular phase and each block's sample lands on its permuted pixel, so a
    /// still display converges to a slightly scrambled image; refinement (with damage
    /// tracking) makes it exact.
    Random {
        /// Seed of the permutations.
        seed: u64,
    },
    /// Semi-transparent grid (section 5.2): the sample overwrites its pixel, and the block's
    /// other pixels move toward it by `filter`'s weights.
    Semi {
        /// The temporal filter.
        filter: TemporalFilter,
    },
    /// Grid with a centroid bleeding hole (section 5.3).
    Hole(Hole),
}

/// How far the semi-transparent grid moves a block's other pixels toward each new sample, by
/// how many ticks remain until that pixel is sampled itself: a weight in 256ths for each
/// distance `d` in phase order (`d = 0`: the sampled pixel, always overwritten; `d = 1`: the
/// pixel sampled next tick, which it would be wasted work to blend).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum TemporalFilter {
    /// No blending: the plain grid, a temporal box filter.
    Box,
    /// The paper's ramp: for `n = 2`, distance 2 moves halfway, distance 3 a quarter, and the
    /// pixel sampled next stays; for larger grids each further distance halves again.
    #[default]
    Ramp,
    /// Half the ramp's weights: a gentler blend, closer to the box filter.
    Gentle,
}

impl TemporalFilter {
    /// The names accepted by [`TemporalFilter::from_name`].
    pub const NAMES: [&'static str; 3] = ["box", "ramp", "gentle"];

    /// The filter called `name` (`box`, `ramp`, `gentle`).
    pub fn from_name(name: &str) -> Option<TemporalFilter> {
        match name {
            "box" => Some(TemporalFilter::Box),
            "ramp" => Some(TemporalFilter::Ramp),
            "gentle" => Some(TemporalFilter::Gentle),
            _ => None,
        }
    }

    /// The weight, in 256ths, for a pixel `d` phases ahead of the sampled one (`d` in
    /// `0..n^2`).
    pub fn weight(self, d: u32) -> u32 {
        match (self, d) {
            (_, 0) => 256,
            (TemporalFilter::Box, _) | (_, 1) => 0,
            (TemporalFilter::Ramp, d) => 256 >> (d - 1).min(9),
            (TemporalFilter::Gentle, d) => 256 >> d.min(9),
        }
    }
}

/// The centroid bleeding hole: a circle where every phase sample writes its whole block, so
/// nothing inside blurs, with a border that diffuses stochastically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hole {
    /// Centre, in display pixels.
    pub centre: (f32, f32),
    /// Radius, in display pixels.
    pub radius: f32,
    /// What is done inside.
    pub mode: HoleMode,
    /// Seed of the border's diffusion.
    pub seed: u64,
}

/// What the bleeding hole does inside its circle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum HoleMode {
    /// The paper's: each phase sample writes its whole block (phase resolution, no blur).
    #[default]
    Paper,
    /// Full resolution whenever damaged (every tick without damage tracking): the hole's
    /// tiles are crisp.
    Crisp,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_ramp() {
        let f = TemporalFilter::Ramp;
        assert_eq!([0, 1, 2, 3].map(|d| f.weight(d)), [256, 0, 128, 64]);
        assert_eq!(
            [0, 1, 2, 3].map(|d| TemporalFilter::Box.weight(d)),
            [256, 0, 0, 0]
        );
    }
}
