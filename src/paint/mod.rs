//! Paint adapters: how existing painters draw into a [`PhaseTarget`](crate::PhaseTarget).

use crate::target::PhaseTarget;

/// What a painter can do beyond drawing the scene, as one value: the compositor reads it once
/// a tick and leaves out the work it makes unnecessary. The default, [`Capabilities::NONE`],
/// is the paper's offset method (tiny-skia's case): phases are painted and scattered, and a
/// still display is refined to full resolution.
///
/// The struct may gain fields; start from a constant and set what applies:
/// ```
/// let mut caps = frameless::Capabilities::NONE;
/// caps.converges_exactly = true;
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct Capabilities {
    /// The painter's phases converge bit for bit to its full-resolution render, as a strided
    /// rasterizer's do (it samples exactly the display pixel centres): what it painted is not
    /// refined.
    pub converges_exactly: bool,
    /// The painter shades each phase pixel as the display pixel
    /// [`PhaseTarget::resolved_position`] names, rather than at the regular phase's position:
    /// under the randomized grid its samples are then exact, and with
    /// [`converges_exactly`](Capabilities::converges_exactly) nothing needs refining there
    /// either.
    pub samples_where_resolved: bool,
    /// The painter can draw a phase, or the frame at full resolution, straight into the
    /// display's `0x00RRGGBB` words at the pixels it samples ([`PhasePainter::paint_xrgb`]):
    /// the regular grid then paints its phase, crisp and refined regions that way, with no
    /// phase image and no resolve (a tick that fills whole blocks still paints a phase image).
    pub paints_xrgb: bool,
}

impl Capabilities {
    /// Nothing beyond painting phases: the paper's offset method.
    pub const NONE: Capabilities = Capabilities {
        converges_exactly: false,
        samples_where_resolved: false,
        paints_xrgb: false,
    };

    /// A strided rasterizer that samples the display pixel centres where they are resolved
    /// and writes the display's format: the [`EguiRasterizer`](crate::EguiRasterizer)'s.
    pub const STRIDED: Capabilities = Capabilities {
        converges_exactly: true,
        samples_where_resolved: true,
        paints_xrgb: true,
    };
}

/// Something that draws a tick into a [`PhaseTarget`]: any `FnMut(&mut PhaseTarget)`, the
/// [`EguiRasterizer`](crate::EguiRasterizer), or a type of yours, ticked by
/// [`Compositor::tick_with`](crate::Compositor::tick_with).
///
/// A tick may call [`paint`](PhasePainter::paint) several times, once per region that needs
/// work, each time with [`PhaseTarget::clip`] set to that region, and with a full-resolution
/// target (a 1 x 1 grid) for regions that are refined or crisp; or, for a painter that writes
/// the display's format, [`paint_xrgb`](PhasePainter::paint_xrgb) instead. It must draw the
/// same scene each time within one tick.
pub trait PhasePainter {
    /// Draws the scene, as it is at [`PhaseTarget::tick`], into `target`.
    fn paint(&mut self, target: &mut PhaseTarget);

    /// What this painter can do beyond [`paint`](PhasePainter::paint). Default:
    /// [`Capabilities::NONE`].
    fn capabilities(&self) -> Capabilities {
        Capabilities::NONE
    }

    /// Draws the scene into `target`'s phase within its clip over `background`
    /// (premultiplied RGBA): the same pixels as clearing the phase pixels of every block the
    /// clip touches to `background` and then [`paint`](PhasePainter::paint), which is what
    /// the default does. A painter that clears each part of the phase just before it paints
    /// it saves a pass over the phase image.
    fn paint_over(&mut self, target: &mut PhaseTarget, background: [u8; 4]) {
        target.clear_region(target.clip(), background);
        self.paint(target);
    }

    /// Draws the scene over `background` (premultiplied RGBA) into the pixels of `region`
    /// (within the display) of `pixels` (`0x00RRGGBB`, rows of `size.width()`) that `phase`
    /// of `grid` samples, display pixel `(n x + dx, n y + dy)` for each block `(x, y)`
    /// (every pixel of the region at a 1 x 1 grid): it writes every one of them, and no
    /// other pixel. They hold what the last ticks showed, not the background (so the painter
    /// may skip clearing what it covers opaquely). Each is shaded as the display pixel it
    /// is, so the samples are those [`paint`](PhasePainter::paint) gives the phase image's
    /// pixels. Called only when [`Capabilities::paints_xrgb`] is set.
    fn paint_xrgb(
        &mut self,
        pixels: &mut [u32],
        size: crate::geometry::Size,
        grid: crate::grid::Grid,
        phase: crate::grid::Phase,
        region: crate::geometry::PixelRect,
        background: [u8; 4],
    ) {
        let _ = (pixels, size, grid, phase, region, background);
    }
}

impl<F: FnMut(&mut PhaseTarget)> PhasePainter for F {
    fn paint(&mut self, target: &mut PhaseTarget) {
        self(target)
    }
}

#[cfg(feature = "egui")]
pub(crate) mod egui;
#[cfg(feature = "tiny-skia")]
pub(crate) mod guard;
#[cfg(feature = "tiny-skia")]
pub(crate) mod mask;
#[cfg(feature = "tiny-skia")]
pub(crate) mod recording;
#[cfg(feature = "tiny-skia")]
pub(crate) mod rect;
pub(crate) mod regions;
#[cfg(feature = "tiny-skia")]
pub(crate) mod tiny_skia;
