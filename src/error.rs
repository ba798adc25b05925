//! Errors: what a constructor, a resize or a file operation can refuse, and why.

use std::fmt;

/// Everything that can go wrong outside the per-tick drawing path.
///
/// Drawing itself never fails: a shape that cannot be drawn is skipped and logged, and the rest
/// of the frame still renders. Errors come only from constructors, resizes and file I/O, and
/// each one says what was wrong and what is allowed.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// A width or height of zero.
    ZeroSize {
        /// The width that was asked for.
        width: u32,
        /// The height that was asked for.
        height: u32,
    },
    /// A width or height above [`Size::MAX_DIMENSION`](crate::Size::MAX_DIMENSION).
    TooLarge {
        /// The width that was asked for.
        width: u32,
        /// The height that was asked for.
        height: u32,
        /// The largest side allowed.
        max: u32,
    },
    /// A grid size outside `1..=4`.
    GridSize(u32),
    /// A pixel buffer whose length does not match the size it claims.
    BufferSize {
        /// Elements expected (`width * height` pixels, times 4 for RGBA bytes).
        expected: usize,
        /// Elements given.
        actual: usize,
    },
    /// Two images of different sizes were compared.
    SizeMismatch {
        /// The size of the first image.
        left: (u32, u32),
        /// The size of the second image.
        right: (u32, u32),
    },
    /// Reading or writing a file failed.
    Io(std::io::Error),
    /// A PNG file could not be decoded or encoded; the png crate's error is the
    /// [`source`](std::error::Error::source).
    #[cfg(feature = "png")]
    Png(Box<dyn std::error::Error + Send + Sync>),
    /// There is no display to open a window on (no X server or Wayland compositor); the
    /// windowing system's error is the source.
    #[cfg(feature = "window")]
    NoDisplay(Box<dyn std::error::Error + Send + Sync>),
    /// A window could not be opened or presented to; the windowing system's error is the
    /// source.
    #[cfg(feature = "window")]
    Window(Box<dyn std::error::Error + Send + Sync>),
    /// A tick rate that is not a positive, finite number of hertz (see
    /// [`TickRate::Hz`](crate::window::TickRate::Hz)).
    #[cfg(feature = "offscreen")]
    TickRate {
        /// The rate that was asked for.
        hz: f32,
        /// The slowest rate allowed.
        min: f32,
        /// The fastest rate allowed.
        max: f32,
    },
    /// A scale factor for [`run_offscreen`](crate::window::run_offscreen) outside 0.25 to 8
    /// (or not finite), or one given to a window, whose monitor decides its own.
    #[cfg(feature = "offscreen")]
    PixelsPerPoint(f32),
    /// The automatic grid was asked for offscreen without a budget: offscreen there is no
    /// refresh interval to take one from.
    #[cfg(feature = "offscreen")]
    AutoGridNeedsBudget,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::ZeroSize { width, height } => {
                write!(
                    f,
                    "size {width}x{height} has a zero side; both sides must be at least 1"
                )
            }
            Error::TooLarge { width, height, max } => write!(
                f,
                "size {width}x{height} is too large; each side must be at most {max}"
            ),
            Error::GridSize(n) => write!(f, "grid size {n} is not supported; use 1, 2, 3 or 4"),
            Error::BufferSize { expected, actual } => {
                write!(
                    f,
                    "buffer holds {actual} elements, but the size needs {expected}"
                )
            }
            Error::SizeMismatch { left, right } => write!(
                f,
                "images differ in size: {}x{} against {}x{}",
                left.0, left.1, right.0, right.1
            ),
            Error::Io(e) => write!(f, "{e}"),
            #[cfg(feature = "png")]
            Error::Png(e) => write!(f, "PNG: {e}"),
            #[cfg(feature = "window")]
            Error::NoDisplay(e) => write!(
                f,
                "no display to open a window on ({e}); set DISPLAY, run under `xvfb-run -a`, \
                 or render headless: cargo run --release --all-features --example render"
            ),
            #[cfg(feature = "window")]
            Error::Window(e) => write!(f, "window: {e}"),
            #[cfg(feature = "offscreen")]
            Error::TickRate { hz, min, max } => write!(
                f,
                "tick rate {hz} Hz is not a positive, finite rate; use a rate from {min} to {max} \
                 Hz, TickRate::Display or TickRate::Unlimited"
            ),
            #[cfg(feature = "offscreen")]
            Error::PixelsPerPoint(ppp) => write!(
                f,
                "pixels per point {ppp}: offscreen, the scale must be from 0.25 to 8; a \
                 window takes its monitor's scale factor, so leave pixels_per_point at None"
            ),
            #[cfg(feature = "offscreen")]
            Error::AutoGridNeedsBudget => write!(
                f,
                "the automatic grid keeps to a budget, and offscreen there is no refresh                  interval to take one from: set WindowOptions::budget (Budget::Pixels gives the                  same bytes on every machine)"
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io(e) => Some(e),
            #[cfg(feature = "png")]
            Error::Png(e) => Some(e.as_ref()),
            #[cfg(feature = "window")]
            Error::NoDisplay(e) | Error::Window(e) => Some(e.as_ref()),
            _ => None,
        }
    }
}

impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::Io(e)
    }
}
