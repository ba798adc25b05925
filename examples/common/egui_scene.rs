//! egui_demo_lib's UI as a frameless scene: the demo windows still, the widget gallery alone,
//! or the demo windows with scripted pointer drags. Shared by the examples and the tests
//! (`#[path]`-included).

use egui_demo_lib::Demo as _;
use frameless::testing::scenes::{self, Scene, SceneOptions};
use frameless::{EguiRasterizer, PhaseTarget};

/// A scene by name: a built-in one, or `egui-demo`, `egui-gallery`, `egui-drag`.
pub fn by_name(name: &str, options: SceneOptions) -> Result<Box<dyn Scene>, String> {
    let Some(ui) = EguiUi::by_name(name) else {
        options_used(name)?;
        return Ok(scenes::builtin(name, options).expect("a known built-in scene"));
    };
    Ok(Box::new(EguiScene::new(ui)))
}

/// The options scene `name` uses (the egui scenes use none), or an error naming the scenes.
pub fn options_used(name: &str) -> Result<scenes::OptionsUsed, String> {
    if EguiUi::by_name(name).is_some() {
        return Ok(scenes::OptionsUsed {
            anti_alias: false,
            velocity: false,
            window: false,
            seed: false,
        });
    }
    scenes::options_used(name).ok_or_else(|| {
        format!(
            "unknown scene '{name}'; choose one of {}, egui-demo, egui-gallery, egui-drag",
            scenes::BUILTIN.join(", ")
        )
    })
}

/// Refuses a flag that scene `name` would ignore, in one line that says which scenes take it.
/// `given` lists the flags set on the command line with whether each is set:
/// `("--no-aa", set)` and so on, for the flags `--no-aa`, `--velocity`, `--window` and
/// `--seed`.
pub fn refuse_ignored_flags(name: &str, given: &[(&str, bool)]) -> Result<(), String> {
    let used = options_used(name)?;
    for &(flag, set) in given {
        let (applies, takers) = match flag {
            "--no-aa" => (used.anti_alias, "the tiny-skia scenes and --svg"),
            "--velocity" => (used.velocity, "drag and --svg"),
            "--window" => (used.window, "drag"),
            "--seed" => (used.seed, "still and layers, and --variant random or hole"),
            _ => unreachable!("no such scene flag {flag}"),
        };
        if set && !applies {
            return Err(format!(
                "{flag} does not apply to scene '{name}'; it applies to {takers}"
            ));
        }
    }
    Ok(())
}

/// Which UI and input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EguiUi {
    /// egui_demo_lib's demo windows (About, Code Example, Widget Gallery), still.
    Demo,
    /// The widget gallery alone in a window, still.
    Gallery,
    /// The demo windows, with the pointer dragging windows around.
    Drag,
}

impl EguiUi {
    /// The UI of scene `name` (`egui-demo`, `egui-gallery`, `egui-drag`), or `None`.
    pub fn by_name(name: &str) -> Option<EguiUi> {
        match name {
            "egui-demo" => Some(EguiUi::Demo),
            "egui-gallery" => Some(EguiUi::Gallery),
            "egui-drag" => Some(EguiUi::Drag),
            _ => None,
        }
    }
}

/// One egui frame: when and at what size it was run, and what it drew.
struct Frame {
    time: f64,
    size: (u32, u32),
    primitives: Vec<egui::ClippedPrimitive>,
    pixels_per_point: f32,
}

/// An egui UI driven at scene time. The UI is run once per distinct time (so a reference
/// render at the same time reuses the frame) and, when still, only once.
pub struct EguiScene {
    ui: EguiUi,
    ctx: egui::Context,
    demo: egui_demo_lib::DemoWindows,
    gallery: egui_demo_lib::WidgetGallery,
    rasterizer: EguiRasterizer,
    frame: Option<Frame>,
    pointer_down: bool,
    grab: Option<egui::Pos2>,
    /// The damage of the last step asked for, `(from, to, rects)`.
    last_damage: Option<(f64, f64, Vec<frameless::PixelRect>)>,
}

impl EguiScene {
    /// A scene showing `ui`.
    pub fn new(ui: EguiUi) -> EguiScene {
        EguiScene {
            ui,
            ctx: egui::Context::default(),
            demo: egui_demo_lib::DemoWindows::default(),
            gallery: egui_demo_lib::WidgetGallery::default(),
            rasterizer: EguiRasterizer::default(),
            frame: None,
            pointer_down: false,
            grab: None,
            last_damage: None,
        }
    }

    /// The same scene with its rasterizer sampling the randomized grid's regular phase, for
    /// the resolve to scatter (the paper's way), instead of each block's own pixel
    /// ([`EguiRasterizer::set_exact_random_grid`]).
    pub fn scattering_random_grid(mut self) -> EguiScene {
        self.rasterizer.set_exact_random_grid(false);
        self
    }

    /// The same scene with every mesh prepared anew each frame
    /// ([`EguiRasterizer::set_reuse`]`(false)`): for checking that reuse changes nothing.
    pub fn preparing_anew(mut self) -> EguiScene {
        self.rasterizer.set_reuse(false);
        self
    }

    /// How the current frame was prepared (after at least one paint).
    pub fn frame_stats(&self) -> frameless::stages::FrameStats {
        self.rasterizer.frame_stats()
    }

    /// The primitives of the current frame (after at least one paint).
    pub fn primitives(&self) -> &[egui::ClippedPrimitive] {
        self.frame.as_ref().map_or(&[], |f| &f.primitives)
    }

    /// Scripted input at `time` (ticks): the pointer grabs the Widget Gallery's title bar and
    /// drags it around a circle, letting go after 110 ticks and grabbing it again where it
    /// is at the next multiple of 120.
    fn events(&mut self, time: f64, size: (u32, u32)) -> Vec<egui::Event> {
        if self.ui != EguiUi::Drag {
            return Vec::new();
        }
        let (w, h) = (size.0 as f32, size.1 as f32);
        let phase = (time % 120.0) as f32;
        // The Widget Gallery's title bar, found once where egui placed the window.
        let grab = *self.grab.get_or_insert_with(|| {
            // `egui::Window::new(title)` keys its area by the title's text as an `Option`.
            let id = egui::Id::unique(Some(egui_demo_lib::WidgetGallery::default().name()));
            let rect = self.ctx.memory(|m| m.area_rect(id));
            rect.map_or(egui::pos2(w * 0.5, 60.0), |r| {
                egui::pos2(r.center().x, r.min.y + 12.0)
            })
        });
        let angle = phase / 120.0 * std::f32::consts::TAU;
        let radius = (w.min(h) * 0.18).min(200.0);
        let at = grab + egui::vec2(radius * angle.sin(), radius * (1.0 - angle.cos()) * 0.6);
        let mut events = vec![egui::Event::PointerMoved(at)];
        let want_down = phase < 110.0;
        if want_down != self.pointer_down {
            events.push(egui::Event::PointerButton {
                pos: at,
                button: egui::PointerButton::Primary,
                pressed: want_down,
                modifiers: egui::Modifiers::NONE,
            });
            self.pointer_down = want_down;
        }
        if !want_down {
            // Let go: the next grab finds the title bar where the window is now.
            self.grab = None;
        }
        events
    }

    fn run(&mut self, time: f64, size: (u32, u32)) {
        let still = self.ui != EguiUi::Drag;
        let time = if still { 0.0 } else { time };
        if let Some(f) = &self.frame
            && f.time == time
            && f.size == size
        {
            return;
        }
        let screen =
            egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size.0 as f32, size.1 as f32));
        // The first frame settles over a few passes: egui sizes windows before showing them,
        // and fades them in over a fraction of a second, so those passes advance the clock.
        let passes = if self.frame.is_none() { 8 } else { 1 };
        let mut last = None;
        for pass in 0..passes {
            // Input only once the windows exist (the last pass).
            let events = if pass + 1 == passes {
                self.events(time, size)
            } else {
                Vec::new()
            };
            let seconds = time / 60.0 + f64::from(pass + 1 - passes) * 0.25;
            let input = egui::RawInput {
                screen_rect: Some(screen),
                time: Some(seconds),
                predicted_dt: 1.0 / 60.0,
                events,
                ..Default::default()
            };
            let (ui, demo, gallery) = (self.ui, &mut self.demo, &mut self.gallery);
            let output = self.ctx.run_ui(input, |root| match ui {
                EguiUi::Demo | EguiUi::Drag => demo.ui(root),
                EguiUi::Gallery => {
                    egui::Window::new("Widget Gallery")
                        .default_pos([16.0, 16.0])
                        .show(root.ctx(), |ui| {
                            use egui_demo_lib::View as _;
                            gallery.ui(ui);
                        });
                }
            });
            self.rasterizer.update_textures(output.textures_delta);
            last = Some((output.shapes, output.pixels_per_point));
        }
        let (shapes, ppp) = last.expect("at least one pass");
        let primitives = self.ctx.tessellate(shapes, ppp);
        self.rasterizer.set_frame(&primitives, ppp);
        self.frame = Some(Frame {
            time,
            size,
            primitives,
            pixels_per_point: ppp,
        });
    }
}

impl EguiScene {
    /// Has the rasterizer draw `primitives` in place of the current frame's (the same frame
    /// with its indices reordered, say), until the UI runs again. Needs a frame shown first.
    pub fn replace_primitives(&mut self, primitives: &[egui::ClippedPrimitive]) {
        if let Some(f) = &self.frame {
            self.rasterizer.set_frame(primitives, f.pixels_per_point);
        }
    }

    /// Renders the scene at `time` at full resolution straight into `pixels` (`0x00RRGGBB`
    /// words, whatever they held) over the background, with no phase image and no resolve
    /// ([`EguiRasterizer::paint_frame_xrgb_over`]).
    pub fn paint_xrgb(
        &mut self,
        pixels: &mut [u32],
        size: frameless::Size,
        time: f64,
    ) -> Result<(), frameless::Error> {
        self.run(time, (size.width(), size.height()));
        let background = self.background();
        self.rasterizer
            .paint_frame_xrgb_over(pixels, size, background)
    }
    /// One tick of `compositor` at the tick's own time with the rasterizer itself as the
    /// painter (which [`scenes::tick`] hides behind a painter of phases), its damage reported
    /// as there: on the regular grid it paints straight into the display.
    pub fn tick_straight(
        &mut self,
        compositor: &mut frameless::Compositor,
    ) -> frameless::TickReport {
        let now = compositor.next_tick();
        let size = compositor.size();
        if compositor.settings().damage_tracking() && now > 0 {
            let damage = self.damage(size, (now - 1) as f64, now as f64);
            compositor.add_damage(&damage);
        }
        self.run(now as f64, (size.width(), size.height()));
        compositor.tick_with(&mut self.rasterizer)
    }

    /// What changed between the egui frames at `from` and `to`: `None` when unknown.
    fn changed(
        &mut self,
        size: frameless::Size,
        from: f64,
        to: f64,
    ) -> Option<Vec<frameless::PixelRect>> {
        let dims = (size.width(), size.height());
        let shown = self.frame.as_ref().is_some_and(|f| f.size == dims);
        if self.ui != EguiUi::Drag {
            return shown.then(Vec::new);
        }
        if let Some((f, t, rects)) = &self.last_damage
            && (*f, *t) == (from, to)
            && self
                .frame
                .as_ref()
                .is_some_and(|fr| fr.time == to && fr.size == dims)
        {
            return Some(rects.clone()); // asked again for the same step
        }
        if !self
            .frame
            .as_ref()
            .is_some_and(|f| f.time == from && f.size == dims)
        {
            return None;
        }
        self.run(to, dims);
        let rects = self.rasterizer.frame_damage(size).to_vec();
        self.last_damage = Some((from, to, rects.clone()));
        Some(rects)
    }
}

impl Scene for EguiScene {
    /// The egui rasterizer samples exact pixel centres, so nothing needs refining, and where
    /// the randomized grid resolves each phase pixel (unless made to scatter:
    /// [`EguiScene::scattering_random_grid`]).
    fn capabilities(&self) -> frameless::Capabilities {
        self.rasterizer.capabilities()
    }

    /// Exactly what changed between the egui frames at `from` and `to`
    /// ([`EguiRasterizer::frame_damage`]); a still UI changes nothing once shown.
    fn damage(&mut self, size: frameless::Size, from: f64, to: f64) -> frameless::Damage {
        self.changed(size, from, to).into()
    }
    /// The panel colour, which eframe clears to.
    fn background(&self) -> [u8; 4] {
        self.ctx.global_style().visuals.panel_fill.to_array()
    }

    fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
        let d = target.display_size();
        self.run(time, (d.width(), d.height()));

        self.rasterizer.paint_frame(target);
    }
}
