//! One redraw apart from the window, the same in a window and offscreen: an egui frame when
//! one is due, then a tick of the app's content and the UI over it.

use std::time::{Duration, Instant};

use super::app::{TickTimes, WindowApp};
use crate::compositor::Compositor;
use crate::geometry::Size;
use crate::paint::egui::EguiRasterizer;
use crate::settings::Settings;

/// A painter that counts the time spent in it.
struct Timed<'a, P: ?Sized> {
    painter: &'a mut P,
    spent: Duration,
}

impl<P: crate::PhasePainter + ?Sized> crate::PhasePainter for Timed<'_, P> {
    fn paint(&mut self, target: &mut crate::PhaseTarget) {
        let start = Instant::now();
        self.painter.paint(target);
        self.spent += start.elapsed();
    }

    fn capabilities(&self) -> crate::Capabilities {
        self.painter.capabilities()
    }

    fn paint_xrgb(
        &mut self,
        pixels: &mut [u32],
        size: Size,
        grid: crate::Grid,
        phase: crate::Phase,
        region: crate::PixelRect,
        background: [u8; 4],
    ) {
        let start = Instant::now();
        self.painter
            .paint_xrgb(pixels, size, grid, phase, region, background);
        self.spent += start.elapsed();
    }
}

/// Switches the compositor to the app's `settings` (each switch keeps the display). Damage
/// tracking is on unless the app turns it off (the paper's plain method: every tick paints
/// everything, and the runner never idles). Refinement switched shows at once: everything
/// is taken as changed.
fn apply_settings(c: &mut Compositor, settings: Settings) {
    let refinement_switched = settings.refinement() != c.settings().refinement();
    c.set_settings(settings);
    if refinement_switched {
        c.damage_all();
    }
}

/// What a redraw does apart from the window, shared by [`run`](super::run) and [`run_offscreen`](super::run_offscreen): an
/// egui frame when one is due, then a tick of the app's content and the UI over it.
pub(super) struct Stage {
    pub(super) rasterizer: EguiRasterizer,
    pub(super) compositor: Compositor,
    /// The crisp rectangles in force.
    crisp: Vec<crate::PixelRect>,
}

impl Stage {
    /// A stage for a display of `size`, its compositor with `options`' settings.
    pub(super) fn new(ctx: &egui::Context, size: Size, options: &super::WindowOptions) -> Stage {
        let background = ctx.global_style().visuals.panel_fill.to_array();
        // Only what changed between egui frames is repainted; the rasterizer converges
        // exactly, so nothing needs refining, and a still UI costs nothing.
        let settings = options.settings(background);
        Stage {
            rasterizer: EguiRasterizer::new(),
            compositor: Compositor::new(size, settings),
            crisp: Vec::new(),
        }
    }

    /// Runs one egui frame of `app` on `input` (and what the app adds to it) and takes its triangles and the cells they
    /// change, adding the time of each to `spent`; returns egui's platform output and what the frame asked of its window.
    pub(super) fn egui_frame(
        &mut self,
        ctx: &egui::Context,
        mut input: egui::RawInput,
        app: &mut impl WindowApp,
        spent: &mut super::Spent,
    ) -> (egui::PlatformOutput, FrameRequests) {
        let started = Instant::now();
        app.raw_input(&mut input);
        let mut output = ctx.run_ui(input, |ui| app.ui(ui));
        let requests = output
            .viewport_output
            .remove(&egui::ViewportId::ROOT)
            .map_or(
                FrameRequests {
                    repaint_delay: Duration::MAX,
                    commands: Vec::new(),
                },
                |v| FrameRequests {
                    repaint_delay: v.repaint_delay,
                    commands: v.commands,
                },
            );
        let primitives = ctx.tessellate(output.shapes, output.pixels_per_point);
        let prepared = Instant::now();
        spent.egui += prepared - started;
        self.rasterizer.update_textures(output.textures_delta);
        self.rasterizer
            .set_frame(&primitives, output.pixels_per_point);
        // The theme's panel colour is what eframe clears to; it follows a theme switch.
        let panel = ctx.global_style().visuals.panel_fill;
        self.compositor.set_background(panel.to_array());
        for rect in self.rasterizer.frame_damage(self.compositor.size()) {
            self.compositor.damage(*rect);
        }
        spent.prepare += prepared.elapsed();
        (output.platform_output, requests)
    }

    /// Takes the app's settings, crisp rectangles and damage, and ticks unless everything is
    /// settled (then `None`): what the tick did, and its paint and resolve times.
    /// `every_tick`: a fixed number of ticks was asked for, and each paints everything.
    pub(super) fn tick(
        &mut self,
        app: &mut impl WindowApp,
        every_tick: bool,
    ) -> Option<(crate::TickReport, TickTimes)> {
        let c = &mut self.compositor;
        let settings = app.settings(c.settings());
        apply_settings(c, settings);
        let crisp = app.crisp();
        if crisp != self.crisp {
            c.set_crisp(&crisp);
            for rect in self.crisp.iter().chain(&crisp) {
                c.damage(*rect);
            }
            self.crisp = crisp;
        }
        let below = app.damage_below(c.size());
        c.add_damage(&below);
        let exact = app.exact_random_grid();
        if exact != self.rasterizer.capabilities().samples_where_resolved {
            // What was painted the other way is painted again.
            self.rasterizer.set_exact_random_grid(exact);
            c.damage_all();
        }
        if every_tick {
            c.damage_all();
        }
        let rasterizer = &mut self.rasterizer;
        let started = Instant::now();
        #[cfg(feature = "tiny-skia")]
        if app.paints_below()
            && let Some(recording) = app.record_below(c.size())
        {
            c.damage_recording(&recording);
            if c.is_settled() {
                return None;
            }
            let record = started.elapsed();
            let started = Instant::now();
            // Shared between threads: the tick's regions are painted at once. The paint
            // time is the wall time of the tick's painter calls, which may overlap.
            let nanos = std::sync::atomic::AtomicU64::new(0);
            let rasterizer = &*rasterizer;
            // The UI is painted exactly over the recording: where the recording is exact,
            // so are both.
            let report = c.tick_recorded(&recording, |target: &mut crate::PhaseTarget| {
                let start = Instant::now();
                rasterizer.paint_frame_above(target, |target| recording.play(&mut target.canvas()));
                let spent = start.elapsed().as_nanos() as u64;
                nanos.fetch_add(spent, std::sync::atomic::Ordering::Relaxed);
            });
            let paint = Duration::from_nanos(nanos.into_inner()).min(started.elapsed());
            let times = TickTimes {
                record,
                paint,
                resolve: started.elapsed().saturating_sub(paint),
                ..TickTimes::default()
            };
            return Some((report, times));
        }
        // Converged and idle: nothing to draw.
        if c.is_settled() {
            return None;
        }
        let (report, paint) = if app.paints_below() {
            // Both in one tick: the app's content, then the UI over it.
            let mut both = Timed {
                painter: &mut |target: &mut crate::PhaseTarget| {
                    rasterizer.paint_frame_above(target, |target| app.paint_below(target));
                },
                spent: Duration::ZERO,
            };
            (c.tick_with(&mut both), both.spent)
        } else {
            // On the regular grid the compositor paints straight into the display (the
            // rasterizer writes its format).
            let mut ui = Timed {
                painter: rasterizer,
                spent: Duration::ZERO,
            };
            (c.tick_with(&mut ui), ui.spent)
        };
        let times = TickTimes {
            paint,
            resolve: started.elapsed().saturating_sub(paint),
            ..TickTimes::default()
        };
        Some((report, times))
    }
}

/// What an egui frame asked of the window it runs in.
pub(super) struct FrameRequests {
    /// How soon egui wants its next frame (`Duration::MAX`: not until input comes).
    pub(super) repaint_delay: Duration,
    /// `ctx.send_viewport_cmd` commands for the root viewport (close, resize, title, ...).
    pub(super) commands: Vec<egui::ViewportCommand>,
}
