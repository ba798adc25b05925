//! egui_kittest renderer: frameless's egui rasterizer renders a test harness's snapshots on
//! the CPU, bit-reproducibly, with no GPU and no display.

use egui::TexturesDelta;

use crate::budget::Budget;
use crate::compositor::Compositor;
use crate::geometry::{PixelRect, Size};
use crate::grid::Grid;
use crate::paint::egui::EguiRasterizer;
use crate::settings::Settings;
use crate::target::PhaseTarget;

/// An [`egui_kittest::TestRenderer`] that renders with the [`EguiRasterizer`].
///
/// [`Renderer::new`] renders each snapshot at full resolution into a transparent image, as
/// egui_kittest's wgpu renderer does (premultiplied RGBA, cleared to transparent): exactly
/// what the compositor converges to, and the same bytes on every machine.
/// [`Renderer::with_grid`] shows what a user sees through frameless instead: each render is
/// one tick of a compositor with that grid (build the harness
/// `with_render_every_step(true)` so that every egui step is a tick), so a snapshot pins the
/// frameless blur of an animation.
///
/// ```
/// # #[cfg(feature = "kittest")] {
/// let mut harness = egui_kittest::Harness::builder()
///     .with_size([200.0, 80.0])
///     .renderer(frameless::kittest::Renderer::new())
///     .build_ui(|ui| {
///         ui.label("Hello, frameless");
///     });
/// harness.run();
/// let image = harness.render().unwrap();
/// assert_eq!(image.dimensions(), (200, 80));
/// # }
/// ```
#[derive(Debug, Default)]
pub struct Renderer {
    rasterizer: EguiRasterizer,
    grid: Option<Grid>,
    budget: Option<Budget>,
    compositor: Option<Compositor>,
}

impl Renderer {
    /// A renderer of full-resolution snapshots.
    pub fn new() -> Renderer {
        Renderer::default()
    }

    /// A renderer whose snapshots show the frameless display at `grid`, one tick per render.
    pub fn with_grid(grid: Grid) -> Renderer {
        Renderer {
            grid: Some(grid),
            ..Renderer::default()
        }
    }

    /// The same renderer with a [`Budget`] for its ticks (with a grid; see
    /// [`with_grid`](Renderer::with_grid)): tiles are rendered at full resolution while the
    /// budget lasts. Use [`Budget::Pixels`], which makes the same choices on every machine,
    /// so that a snapshot's bytes do not depend on the machine's speed.
    pub fn with_budget(mut self, budget: Budget) -> Renderer {
        self.budget = Some(budget);
        self
    }
}

impl egui_kittest::TestRenderer for Renderer {
    fn handle_delta(&mut self, delta: &mut TexturesDelta) {
        self.rasterizer.update_textures(std::mem::take(delta));
    }

    fn render(
        &mut self,
        ctx: &egui::Context,
        output: &egui::FullOutput,
    ) -> Result<image::RgbaImage, String> {
        let ppp = ctx.pixels_per_point();
        let points = ctx.content_rect().size() * ppp;
        let (w, h) = (points.x.round() as u32, points.y.round() as u32);
        let size = Size::new(w, h).map_err(|e| format!("cannot render: {e}"))?;
        let primitives = ctx.tessellate(output.shapes.clone(), ppp);
        self.rasterizer.set_frame(&primitives, ppp);
        let bytes = match self.grid {
            None => {
                let mut target = PhaseTarget::new(size, Grid::FULL);
                target.clear([0, 0, 0, 0]);
                self.rasterizer.paint_frame(&mut target);
                target.data().to_vec()
            }
            Some(grid) => {
                let background = ctx.global_style().visuals.panel_fill.to_array();
                let settings = Settings::new(grid).with_background(background);
                let settings = match self.budget {
                    Some(budget) => settings.with_budget(budget),
                    None => settings,
                };
                let compositor = self
                    .compositor
                    .get_or_insert_with(|| Compositor::new(size, settings));
                compositor.resize(size);
                compositor.damage(PixelRect::of_size(size));
                let rasterizer = &mut self.rasterizer;
                compositor.tick(|t| rasterizer.paint_frame(t));
                compositor.display().to_rgba8()
            }
        };
        image::RgbaImage::from_raw(w, h, bytes).ok_or_else(|| "image size mismatch".to_string())
    }
}
