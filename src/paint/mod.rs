//! Paint adapters: how existing painters draw into a [`PhaseTarget`](crate::PhaseTarget).

use crate::target::PhaseTarget;

/// Something that draws a tick into a [`PhaseTarget`]: any `FnMut(&mut PhaseTarget)`, the
/// [`EguiRasterizer`](crate::EguiRasterizer) (`&mut rasterizer`), or a type of yours.
///
/// A tick may call [`paint`](Painter::paint) several times, once per region that needs work,
/// each time with [`PhaseTarget::clip`] set to that region, and with a full-resolution target
/// (a 1 x 1 grid) for regions that are refined or crisp. It must draw the same scene each time
/// within one tick.
pub trait Painter {
    /// Draws the scene, as it is at [`PhaseTarget::tick`], into `target`.
    fn paint(&mut self, target: &mut PhaseTarget);

    /// True when this painter's phases converge bit for bit to its full-resolution render,
    /// as a strided rasterizer's do (it samples exactly the display pixel centres): the
    /// compositor then skips refining what it painted. Default: `false` (tiny-skia's offset
    /// method converges to a softer image, and refinement makes it exact).
    fn converges_exactly(&self) -> bool {
        false
    }

    /// True when this painter shades each phase pixel as the display pixel
    /// [`PhaseTarget::resolved_position`] names, rather than at the regular phase's
    /// position: under the randomized grid its samples are then exact, and with
    /// [`converges_exactly`](Painter::converges_exactly) nothing needs refining there either.
    /// Default: `false` (the regular phase is painted and scattered, the paper's method).
    fn samples_where_resolved(&self) -> bool {
        false
    }

    /// True when this painter can also draw a whole frame at full resolution straight into
    /// `0x00RRGGBB` words ([`paint_xrgb`](Painter::paint_xrgb)): a 1 x 1 grid then paints
    /// whole-display ticks that way, with no phase image and no resolve. Default: `false`.
    fn paints_xrgb(&self) -> bool {
        false
    }

    /// Draws the scene at full resolution over `pixels` (`0x00RRGGBB`, rows of
    /// `size.width()`, already cleared to the background). Called only when
    /// [`paints_xrgb`](Painter::paints_xrgb) is true.
    fn paint_xrgb(&mut self, pixels: &mut [u32], size: crate::geometry::Size) {
        let _ = (pixels, size);
    }
}

impl<F: FnMut(&mut PhaseTarget)> Painter for F {
    fn paint(&mut self, target: &mut PhaseTarget) {
        self(target)
    }
}

#[cfg(feature = "egui")]
pub(crate) mod egui;
#[cfg(feature = "tiny-skia")]
pub(crate) mod guard;
#[cfg(feature = "tiny-skia")]
pub(crate) mod recording;
#[cfg(feature = "tiny-skia")]
pub(crate) mod tiny_skia;
