//! Practically frameless rendering for 2D user interfaces.
//!
//! The display is cut into `n x n` blocks. Each [`Compositor::tick`] renders one *phase*, the
//! pixel at one offset of every block, into a phase image of `1/n^2` the size, and resolves it
//! into the persistent display. A still scene reaches full resolution after `n^2` ticks;
//! anything that moves is shown at `n^2` tick times at once, a free motion blur, and painting
//! costs up to `n^2` times less per tick. `n = 1` is ordinary full redraw. The method is that of
//! Wloka, Zeleznik and Miller, *Practically Frameless Rendering* (Brown University, 1995).
//!
//! A tick flows through one module per stage: [`schedule`](stages::Schedule) picks the phase, the
//! [`PhaseTarget`] holds the phase image and its sample grid, painters draw into it (tiny-skia
//! through [`Canvas`]), the resolve step scatters it into the [`DisplayImage`], and
//! [`Compositor::present_into`] copies what a window buffer lacks.
//!
//! # How the modules layer
//! Each module imports only from the lines above its own, never from beside or below it, so
//! there is no circle (modules on one line do not import each other; a unit test in
//! `src/layers.rs` reads every import, `use` groups across lines and `super::` paths included,
//! and checks it against this list):
//! 1. `error`, `pixel` (formats), `bands` (work cut into jobs and handed to threads),
//!    `budget` (what a tick may spend, and what painting costs)
//! 2. `geometry` (sizes, rectangles), then `grid` (blocks, phases and where they lie)
//! 3. `display`, `damage` (what changed), `permutations` (the randomized grid's sample in
//!    each block)
//! 4. `schedule` (which phase), `plan` (what a tick does where), `variant` (which of the
//!    paper's mappings), then `tiles` (which tiles owe what)
//! 5. `target` (the phase image), then `present`, then `resolve` (with `regular`, `permuted`,
//!    `blended`, `hole`), then `report` (what a tick did) and `raster` (the strided scan
//!    converter)
//! 6. `settings`, then `paint` (the tiny-skia canvas and recording, the egui rasterizer, and
//!    a shared painter's regions painted at once)
//! 7. `compositor`, which runs a tick through all of the above, stage by stage (`tick.rs`)
//! 8. tools and runners: `testing` (images, `diff`, `scenes`), `kittest`, `window`
//!
//! ```
//! # #[cfg(feature = "tiny-skia")] {
//! use frameless::{Compositor, Grid, Settings, Size};
//! use tiny_skia::{FillRule, Paint, PathBuilder, Transform};
//!
//! let mut compositor = Compositor::new(
//!     Size::new(320, 240).unwrap(),
//!     Settings::new(Grid::new(2).unwrap()),
//! );
//! let square = PathBuilder::from_rect(tiny_skia::Rect::from_xywh(40.0, 30.0, 100.0, 80.0).unwrap());
//! let mut paint = Paint::default();
//! paint.set_color_rgba8(30, 144, 255, 255);
//! for _ in 0..4 {
//!     compositor.tick(|target| {
//!         // Existing tiny-skia code, drawing in display coordinates:
//!         target.canvas().fill_path(&square, &paint, FillRule::Winding, Transform::identity());
//!     });
//! }
//! let pixels: &[u32] = compositor.display().pixels(); // 0x00RRGGBB, ready for softbuffer
//! assert_eq!(pixels[50 * 320 + 50], 0x001e_90ff);
//! # }
//! ```
//!
//! # Features
//! - `tiny-skia` (default): [`PhaseTarget::pixmap`] and [`PhaseTarget::canvas`].
//! - `parallel` (default): the stages of a tick (the egui rasterizer's paint and mesh
//!   preparation, a shared tiny-skia painter's regions, clear, resolve, present) on every
//!   thread of rayon's pool (the global one, or yours inside `ThreadPool::install`); the same
//!   bytes at every thread count.
//! - `scenes`: the built-in demo scenes (`testing::scenes`) of the renderer, benchmarks and tests.
//! - `png` (default): PNG files for [`testing::RgbaImage`].
//! - `egui`: the strided egui mesh rasterizer, `EguiRasterizer`.
//! - `offscreen`: `window::run_offscreen` and `window::WindowApp`: an egui app (and content of
//!   its own) run through frameless with no window, no winit and no softbuffer.
//! - `window` (includes `offscreen`): `window::run_egui` and `window::run`, a winit +
//!   softbuffer window for unmodified egui apps.
//! - `kittest`: `kittest::Renderer`, CPU snapshots for egui_kittest test suites.
#![forbid(unsafe_code)]
// A link to an item behind a feature resolves only with that feature on: every link is
// checked in the build with all of them (what docs.rs shows, and CI's `cargo doc
// --all-features`), and a build with fewer lets those links fall back to plain text.
#![cfg_attr(
    not(all(
        feature = "tiny-skia",
        feature = "scenes",
        feature = "egui",
        feature = "window",
        feature = "kittest"
    )),
    allow(rustdoc::broken_intra_doc_links)
)]

mod bands;
mod budget;
mod compositor;
mod damage;
mod display;
mod error;
mod geometry;
mod grid;
#[cfg(feature = "kittest")]
pub mod kittest;
#[cfg(test)]
mod layers;
mod paint;
mod permutations;
mod pixel;
mod plan;
mod present;
// The strided scan converter is general; without the egui rasterizer nothing uses it yet.
#[cfg_attr(not(feature = "egui"), allow(dead_code, unused_imports))]
mod raster;
mod report;
mod resolve;
mod schedule;
mod settings;
mod target;
pub mod testing;
mod tiles;
pub mod variant;
#[cfg(feature = "offscreen")]
pub mod window;

pub use bands::on_calling_thread;
pub use budget::{AUTO_GRID_PATIENCE, Budget};
pub use compositor::Compositor;
pub use damage::Damage;
pub use display::DisplayImage;
pub use error::Error;
pub use geometry::{PixelRect, Size};
pub use grid::{Grid, Phase};
#[cfg(feature = "egui")]
pub use paint::egui::EguiRasterizer;
#[cfg(feature = "tiny-skia")]
pub use paint::recording::{Recording, SharedMask, SharedPath};
#[cfg(feature = "tiny-skia")]
pub use paint::tiny_skia::Canvas;
pub use paint::{Capabilities, PhasePainter};
pub use pixel::Rgba;
pub use present::PresentStats;
pub use report::TickReport;
pub use settings::Settings;
pub use target::PhaseTarget;
pub use tiles::TILE_SIDE;
pub use variant::Variant;

/// The stages of a tick and what they produce, for driving and measuring them one by one (the
/// benchmarks time `resolve` alone) and for inspecting what a tick did
/// ([`Compositor::last_plan`]). An app does not need them: the [`Compositor`] runs every
/// stage for you.
pub mod stages {
    #[cfg(feature = "egui")]
    pub use crate::paint::egui::FrameStats;
    pub use crate::plan::{Region, TickPlan, Treatment};
    pub use crate::resolve::{ResolveMode, resolve};
    pub use crate::schedule::Schedule;
    pub use crate::target::PhaseTransform;
}

/// The README's and the guide's Rust snippets, compiled by `cargo test --doc` (and run, but
/// those marked `no_run`, which need a window): a snippet that drifts from the API fails.
#[cfg(all(doctest, feature = "window", feature = "kittest", feature = "scenes"))]
mod guide {
    #[doc = include_str!("../README.md")]
    struct Readme;
    #[doc = include_str!("../docs/library.md")]
    struct Library;
    #[doc = include_str!("../docs/damage.md")]
    struct Damage;
    #[doc = include_str!("../docs/screenshots.md")]
    struct Screenshots;
}

/// The tiny-skia this crate draws with, re-exported so callers use the same version.
#[cfg(feature = "tiny-skia")]
pub use tiny_skia;
