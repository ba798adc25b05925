//! The phase target: the `1/n^2` phase image every painter draws into, with its sample grid.

use std::sync::Arc;

use crate::bands::{self, Cut};
use crate::geometry::{PixelRect, Size};
use crate::grid::{Grid, Lattice, Phase};
use crate::permutations::Permutations;

/// Maps display coordinates to phase-image coordinates for one phase (the offset method,
/// paper section 4.1).
///
/// Phase pixel `(x, y)` of phase `(dx, dy)` has its centre at `(x + 0.5, y + 0.5)` and must
/// sample display pixel `(n*x + dx, n*y + dy)` at its centre `(n*x + dx + 0.5, n*y + dy + 0.5)`.
/// Solving for the map gives `p = (d + (n-1)/2 - offset) / n` on each axis, i.e.
/// `scale(1/n) * translate((n-1)/2 - dx, (n-1)/2 - dy)`, put *after* the scene's own
/// transform. The values are kept in `f64` and composed with a scene transform in `f64`, so
/// the sub-pixel offset survives the composition as well as `f32` allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseTransform {
    n: f64,
    offset_x: f64,
    offset_y: f64,
}

impl PhaseTransform {
    /// The transform for `phase` of `grid`.
    pub fn new(grid: Grid, phase: Phase) -> PhaseTransform {
        let n = f64::from(grid.n());
        let centre = (n - 1.0) / 2.0;
        PhaseTransform {
            n,
            offset_x: centre - f64::from(phase.dx()),
            offset_y: centre - f64::from(phase.dy()),
        }
    }

    /// The scale from display to phase pixels, `1/n`.
    pub fn scale(&self) -> f64 {
        1.0 / self.n
    }

    /// The translation in phase pixels, applied after the scale:
    /// `((n-1)/2 - dx) / n` on x and likewise on y.
    pub fn translation(&self) -> (f64, f64) {
        (self.offset_x / self.n, self.offset_y / self.n)
    }

    /// Maps a display-space point into the phase image.
    pub fn apply(&self, x: f64, y: f64) -> (f64, f64) {
        ((x + self.offset_x) / self.n, (y + self.offset_y) / self.n)
    }

    /// The affine matrix `[sx, ky, kx, sy, tx, ty]` (tiny-skia's `from_row` order) of this
    /// transform applied after `scene`, which is given in the same order. Computed in `f64`.
    pub fn after(&self, scene: [f64; 6]) -> [f64; 6] {
        let [sx, ky, kx, sy, tx, ty] = scene;
        let n = self.n;
        [
            sx / n,
            ky / n,
            kx / n,
            sy / n,
            (tx + self.offset_x) / n,
            (ty + self.offset_y) / n,
        ]
    }
}

/// The image one tick renders: `ceil(W/n) x ceil(H/n)` premultiplied RGBA8 pixels, and the
/// display pixel each of them stands for.
///
/// Painters draw into it either through [`PhaseTarget::transform`] (the offset method: any
/// painter that takes a transform, as the tiny-skia [`Canvas`](crate::Canvas) does) or by
/// evaluating their coverage at the display pixel each phase pixel stands for,
/// [`PhaseTarget::sample_position`] (the strided method, as the
/// [`EguiRasterizer`](crate::EguiRasterizer) does through its own scan converter; a painter
/// of yours can use it per pixel). Phase pixels whose
/// display pixel falls outside the display (when `n` does not divide the size) are discarded
/// by the resolve step.
#[derive(Clone, Debug)]
pub struct PhaseTarget {
    display: Size,
    size: Size,
    grid: Grid,
    phase: Phase,
    tick: u64,
    clip: PixelRect,
    data: Vec<u8>,
    /// The randomized grid's permutations while that variant is in use: where each phase
    /// pixel is resolved into.
    permutations: Option<Arc<Permutations>>,
}

impl PhaseTarget {
    /// A phase target for a display of `display` pixels and `grid`, at the grid's first phase.
    /// The [`Compositor`](crate::Compositor) owns one; build your own only to drive the
    /// stages by hand (see [`resolve`](crate::stages::resolve())).
    pub fn new(display: Size, grid: Grid) -> PhaseTarget {
        let size = display.div_ceil(grid.n());
        PhaseTarget {
            display,
            size,
            grid,
            phase: grid.phase(0),
            tick: 0,
            clip: PixelRect::of_size(display),
            data: vec![0; size.area() * 4],
            permutations: None,
        }
    }

    /// Reshapes for a new display size or grid, keeping the allocation where it fits.
    pub(crate) fn reshape(&mut self, display: Size, grid: Grid) {
        self.display = display;
        self.grid = grid;
        self.size = display.div_ceil(grid.n());
        self.clip = PixelRect::of_size(display);
        self.data.resize(self.size.area() * 4, 0);
    }

    /// Sets the display pixels that the next paint call must get right; see
    /// [`PhaseTarget::clip`].
    pub(crate) fn set_clip(&mut self, clip: PixelRect) {
        self.clip = clip.intersect(&PixelRect::of_size(self.display));
    }

    /// The phase pixels of every block `rect` touches, whichever of its pixels this phase
    /// samples (under the randomized grid that differs from block to block): columns
    /// `px0..px1` and rows `py0..py1`.
    pub(crate) fn blocks_of(&self, rect: PixelRect) -> (usize, usize, u32, u32) {
        let blocks = self.lattice().blocks(&rect);
        let px1 = blocks.x1.min(self.size.width()) as usize;
        let py1 = blocks.y1.min(self.size.height());
        (blocks.x0 as usize, px1, blocks.y0, py1)
    }

    /// Takes `other`'s geometry (made anew if it differs), phase, tick and permutations: a
    /// scratch target that paints what `other` would.
    pub(crate) fn follow(&mut self, other: &PhaseTarget) {
        if self.display != other.display || self.grid != other.grid {
            *self = PhaseTarget::new(other.display, other.grid);
        }
        self.phase = other.phase;
        self.tick = other.tick;
        self.permutations.clone_from(&other.permutations);
    }

    /// The bytes of the phase pixels of `rect`'s blocks, row after row.
    #[cfg(test)]
    pub(crate) fn region_bytes(&self, rect: PixelRect) -> Vec<u8> {
        let mut out = Vec::new();
        self.region_bytes_into(rect, &mut out);
        out
    }

    /// Leaves in `out` (in its allocation) the bytes of the phase pixels of `rect`'s blocks,
    /// row after row.
    pub(crate) fn region_bytes_into(&self, rect: PixelRect, out: &mut Vec<u8>) {
        let (px0, px1, py0, py1) = self.blocks_of(rect);
        let stride = self.size.width() as usize * 4;
        out.clear();
        for py in py0..py1 {
            out.extend_from_slice(&self.data[py as usize * stride..][px0 * 4..px1 * 4]);
        }
    }

    /// Writes back what [`region_bytes_into`](PhaseTarget::region_bytes_into) took from a target of the
    /// same geometry.
    pub(crate) fn set_region_bytes(&mut self, rect: PixelRect, bytes: &[u8]) {
        let (px0, px1, py0, py1) = self.blocks_of(rect);
        let stride = self.size.width() as usize * 4;
        let row = (px1.saturating_sub(px0)) * 4;
        for (py, src) in (py0..py1).zip(bytes.chunks_exact(row.max(1))) {
            self.data[py as usize * stride..][px0 * 4..px1 * 4].copy_from_slice(src);
        }
    }

    /// Clears the phase pixels of the blocks that `rect` touches (see
    /// [`blocks_of`](PhaseTarget::blocks_of)) to one premultiplied RGBA8 colour.
    pub(crate) fn clear_region(&mut self, rect: PixelRect, premultiplied_rgba: [u8; 4]) {
        let (px0, px1, py0, py1) = self.blocks_of(rect);
        if py0 >= py1 || px0 >= px1 {
            return;
        }
        let stride = self.size.width() as usize * 4;
        let cut = Cut::for_copy(py0 as usize..py1 as usize, px1 - px0);
        bands::run(&mut self.data, stride, &cut, bands::alike, |_, band| {
            for row in band.chunks_exact_mut(stride) {
                crate::pixel::fill_rgba(&mut row[px0 * 4..px1 * 4], premultiplied_rgba);
            }
            0
        });
    }

    #[cfg(test)]
    pub(crate) fn begin(&mut self, tick: u64, phase: Phase, background: [u8; 4]) {
        self.set_phase(tick, phase);
        self.clip = PixelRect::of_size(self.display);
        self.clear(background);
    }

    /// Sets the tick number and the phase to render, leaving the pixels as they are.
    ///
    /// # Panics
    /// If `phase` is not a phase of this target's grid (its offsets are `n` or more).
    pub fn set_phase(&mut self, tick: u64, phase: Phase) {
        let n = self.grid.n();
        assert!(
            phase.dx() < n && phase.dy() < n,
            "phase {phase:?} does not belong to a {n}x{n} grid"
        );
        self.tick = tick;
        self.phase = phase;
    }

    /// The size of the display this target resolves into.
    pub fn display_size(&self) -> Size {
        self.display
    }

    /// The size of the phase image, `ceil(W/n) x ceil(H/n)`.
    pub fn size(&self) -> Size {
        self.size
    }

    /// The grid in use.
    pub fn grid(&self) -> Grid {
        self.grid
    }

    /// The number of the tick being rendered, counting from 0: the scene time of this tick.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// The phase this tick renders.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The display pixels this paint call must get right. A tick may paint a target several
    /// times, once per region that needs work; outside the clip the pixels are not used, so
    /// a painter may skip whatever misses it (the [`Canvas`](crate::Canvas) and the egui
    /// rasterizer do) but must draw everything that touches it exactly as it would unclipped.
    /// The whole display unless the compositor tracks damage.
    pub fn clip(&self) -> PixelRect {
        self.clip
    }

    /// The display-to-phase transform to put after the scene's own transform.
    pub fn transform(&self) -> PhaseTransform {
        PhaseTransform::new(self.grid, self.phase)
    }

    /// The display pixel that phase pixel `(x, y)` samples; it may lie outside the display
    /// (right or bottom edge, when `n` does not divide the size), and then it is discarded.
    pub fn sample_position(&self, x: u32, y: u32) -> (u32, u32) {
        self.lattice().display_of(x, y)
    }

    /// Where this tick's phase pixels lie on the display.
    pub(crate) fn lattice(&self) -> Lattice {
        Lattice::new(self.grid, self.phase)
    }

    /// The display pixel that phase pixel `(x, y)` is resolved into: its
    /// [`sample_position`](PhaseTarget::sample_position), except under the randomized grid
    /// ([`Variant::Random`](crate::Variant)), where it is the pixel of its block that this
    /// phase writes. A painter that shades each phase pixel as the display pixel at this
    /// position (and says so with
    /// [`Capabilities::samples_where_resolved`](crate::Capabilities::samples_where_resolved), as the
    /// egui rasterizer does) converges exactly under that grid too.
    pub fn resolved_position(&self, x: u32, y: u32) -> (u32, u32) {
        match &self.permutations {
            Some(p) => {
                let n = self.grid.n();
                let (dx, dy) = crate::permutations::split(p.row(self.phase.index(), y)[x as usize]);
                (n * x + dx, n * y + dy)
            }
            None => self.sample_position(x, y),
        }
    }

    /// The permutations phase pixels are resolved through, under the randomized grid (shared,
    /// so that a painter can hold them while it writes the phase image).
    pub(crate) fn permutations(&self) -> Option<&Arc<Permutations>> {
        self.permutations.as_ref()
    }

    /// Sets the permutations phase pixels are resolved through (`None`: the regular grid's
    /// positions).
    pub(crate) fn set_permutations(&mut self, permutations: Option<Arc<Permutations>>) {
        self.permutations = permutations;
    }

    /// The phase image: premultiplied RGBA8, row-major, `4 * width` bytes a row.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// The phase image, writable: premultiplied RGBA8, row-major, `4 * width` bytes a row.
    pub fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// Fills the whole phase image with one premultiplied RGBA8 colour.
    pub fn clear(&mut self, premultiplied_rgba: [u8; 4]) {
        crate::pixel::fill_rgba(&mut self.data, premultiplied_rgba);
    }
}

/// A painter that can be called from several threads at once.
pub(crate) type Shared<'a> = &'a (dyn Fn(&mut PhaseTarget) + Sync);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_pixel_centres_map_to_their_display_pixel_centres() {
        for n in 1..=4 {
            let grid = Grid::new(n).unwrap();
            for phase in grid.phases() {
                let t = PhaseTransform::new(grid, phase);
                for (x, y) in [(0u32, 0u32), (3, 7), (100, 1)] {
                    let dx = f64::from(n * x + phase.dx()) + 0.5;
                    let dy = f64::from(n * y + phase.dy()) + 0.5;
                    let (px, py) = t.apply(dx, dy);
                    assert_eq!((px, py), (f64::from(x) + 0.5, f64::from(y) + 0.5));
                }
            }
        }
    }

    #[test]
    fn n2_translation_is_a_quarter_minus_half_the_offset() {
        let grid = Grid::new(2).unwrap();
        let got: Vec<_> = grid
            .phases()
            .map(|p| PhaseTransform::new(grid, p).translation())
            .collect();
        assert_eq!(
            got,
            [(0.25, 0.25), (-0.25, -0.25), (-0.25, 0.25), (0.25, -0.25)]
        );
    }

    #[test]
    fn composing_after_a_far_translation_keeps_the_offset_in_f64() {
        let grid = Grid::new(2).unwrap();
        let t = PhaseTransform::new(grid, grid.phase(0));
        let m = t.after([1.0, 0.0, 0.0, 1.0, -1e7, 0.0]);
        assert_eq!(m[4], (-1e7 + 0.5) / 2.0);
        assert_eq!(m[0], 0.5);
    }

    #[test]
    fn phase_image_rounds_up_and_samples_may_fall_outside() {
        let t = PhaseTarget::new(Size::new(3, 5).unwrap(), Grid::new(2).unwrap());
        assert_eq!(t.size(), Size::new(2, 3).unwrap());
        assert_eq!(t.data().len(), 2 * 3 * 4);
        assert_eq!(t.sample_position(1, 2), (2, 4));
    }
}
