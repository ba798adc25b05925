//! Scenes: content as a function of time, and the built-in scenes the renderer, the
//! benchmark and the tests draw.

use crate::compositor::Compositor;
use crate::damage::Damage;
use crate::display::DisplayImage;
use crate::geometry::Size;
use crate::grid::Grid;
use crate::paint::recording::Recording;
use crate::report::TickReport;
use crate::settings::Settings;
use crate::target::PhaseTarget;

mod builtins;
mod shapes;

pub use builtins::builtin;

/// Something that can paint itself at any time. Time is measured in ticks.
pub trait Scene {
    /// Paints the scene as it is at `time` into `target`, in display coordinates. Default:
    /// plays the scene's [`record`](Scene::record)ing, if it has one.
    fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
        if let Some(recording) = self.record(target.display_size(), time) {
            recording.play(&mut target.canvas());
        }
    }

    /// The scene at `time` on a display of `size` as a [`Recording`], for automatic damage
    /// ([`tick_auto`]); `None` when it draws in ways a recording does not hold. Default:
    /// `None`.
    fn record(&mut self, size: Size, time: f64) -> Option<Recording<'_>> {
        let _ = (size, time);
        None
    }

    /// The premultiplied RGBA8 colour to clear to before painting, for
    /// [`Settings::with_background`]. Default: opaque black.
    fn background(&self) -> [u8; 4] {
        [0, 0, 0, 255]
    }

    /// What the scene's painter can do beyond painting phases
    /// ([`PhasePainter::capabilities`](crate::PhasePainter::capabilities)); a scene paints
    /// phases only, so [`paints_xrgb`](crate::Capabilities::paints_xrgb) is not used.
    /// Default: [`Capabilities::NONE`](crate::Capabilities::NONE).
    fn capabilities(&self) -> crate::Capabilities {
        crate::Capabilities::NONE
    }

    /// What of a `size` display may differ between the scene at time `from` and at time `to`,
    /// for [`Compositor::add_damage`]: the rectangles, or [`Damage::All`] when unknown.
    /// Default: [`Damage::All`].
    fn damage(&mut self, size: Size, from: f64, to: f64) -> Damage {
        let _ = (size, from, to);
        Damage::All
    }
}

/// A scene behind a pointer is a scene: a boxed one, a borrowed one.
macro_rules! forward_scene {
    ($($pointer:ty),*) => {$(
        impl<S: Scene + ?Sized> Scene for $pointer {
            fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
                (**self).paint(target, time);
            }
            fn record(&mut self, size: Size, time: f64) -> Option<Recording<'_>> {
                (**self).record(size, time)
            }
            fn background(&self) -> [u8; 4] {
                (**self).background()
            }
            fn capabilities(&self) -> crate::Capabilities {
                (**self).capabilities()
            }
            fn damage(&mut self, size: Size, from: f64, to: f64) -> Damage {
                (**self).damage(size, from, to)
            }
        }
    )*};
}

forward_scene!(Box<S>, &mut S);

/// `scene` as it is up to time `stop`, and held there after: its picture at `stop`, and no
/// damage once both ends of a step are at or past it. `StopsAt { scene, stop: 0.0 }` is the
/// scene held still at its first frame; a scene that moves and then stops tests that the
/// display settles.
#[derive(Clone, Debug)]
pub struct StopsAt<S> {
    /// The scene.
    pub scene: S,
    /// The time from which it stands still.
    pub stop: f64,
}

impl<S: Scene> Scene for StopsAt<S> {
    fn paint(&mut self, target: &mut PhaseTarget, time: f64) {
        self.scene.paint(target, time.min(self.stop));
    }
    fn record(&mut self, size: Size, time: f64) -> Option<Recording<'_>> {
        self.scene.record(size, time.min(self.stop))
    }
    fn background(&self) -> [u8; 4] {
        self.scene.background()
    }
    fn capabilities(&self) -> crate::Capabilities {
        self.scene.capabilities()
    }
    fn damage(&mut self, size: Size, from: f64, to: f64) -> Damage {
        let (from, to) = (from.min(self.stop), to.min(self.stop));
        if from == to {
            return Damage::none();
        }
        self.scene.damage(size, from, to)
    }
}

/// Runs one tick of `compositor` with `scene` at the tick's own time. With damage tracking,
/// the scene's own damage since the previous tick is reported first.
pub fn tick(compositor: &mut Compositor, scene: &mut dyn Scene) -> TickReport {
    let now = compositor.next_tick();
    if compositor.settings().damage_tracking() && now > 0 {
        let (from, to) = ((now - 1) as f64, now as f64);
        let damage = scene.damage(compositor.size(), from, to);
        compositor.add_damage(&damage);
    }
    // A scene that records is recorded once for the tick and played into every region
    // (painting it region by region would record it again each time); an idle tick records
    // nothing.
    if !compositor.is_settled()
        && let Some(recording) = scene.record(compositor.size(), now as f64)
    {
        return compositor.tick_shared(|target| recording.play(&mut target.canvas()));
    }
    compositor.tick_with(&mut ScenePainter(scene))
}

/// Runs one tick of `compositor` with `scene` at the tick's own time, its damage found
/// automatically ([`Compositor::tick_recording`]) and its own reports ignored. A scene with no
/// [`record`](Scene::record)ing damages everything every tick.
pub fn tick_auto(compositor: &mut Compositor, scene: &mut dyn Scene) -> TickReport {
    let now = compositor.next_tick();
    if let Some(recording) = scene.record(compositor.size(), now as f64) {
        compositor.tick_recording(&recording)
    } else {
        compositor.damage_all();
        compositor.tick_with(&mut ScenePainter(scene))
    }
}

/// A scene painting at each tick's own time.
struct ScenePainter<'a>(&'a mut dyn Scene);

impl crate::PhasePainter for ScenePainter<'_> {
    fn paint(&mut self, target: &mut PhaseTarget) {
        let time = target.tick() as f64;
        self.0.paint(target, time);
    }

    fn capabilities(&self) -> crate::Capabilities {
        // A scene has no full-resolution path of its own.
        let mut caps = self.0.capabilities();
        caps.paints_xrgb = false;
        caps
    }
}

/// The full-resolution render of `scene` at `time`: what full redraw shows then.
pub fn reference(scene: &mut dyn Scene, size: Size, settings: Settings, time: f64) -> DisplayImage {
    let mut full = Compositor::new(size, settings.with_grid(Grid::FULL));
    full.tick(|target| scene.paint(target, time));
    full.display().clone()
}

/// Options shared by the built-in scenes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneOptions {
    /// Anti-aliased edges. Default: `true`.
    pub anti_alias: bool,
    /// Motion in display pixels per tick for the scenes that move (`drag`), or `None` for the
    /// scene's own. Default: `None`.
    pub velocity: Option<(f32, f32)>,
    /// The size in display pixels of the window that `drag` drags, or `None` for the scene's
    /// own (45% x 50% of the display). Default: `None`.
    pub window: Option<(f32, f32)>,
    /// Seed for the scenes' pseudo-random detail. Default: 1.
    pub seed: u64,
}

impl Default for SceneOptions {
    fn default() -> SceneOptions {
        SceneOptions {
            anti_alias: true,
            velocity: None,
            window: None,
            seed: 1,
        }
    }
}

/// Names of the built-in scenes, for [`builtin`].
pub const BUILTIN: [&str; 5] = ["still", "drag", "spin", "fade", "layers"];

/// Which of the [`SceneOptions`] a scene uses; the others it ignores, and a command line that
/// sets them should be refused rather than silently ignored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OptionsUsed {
    /// [`SceneOptions::anti_alias`].
    pub anti_alias: bool,
    /// [`SceneOptions::velocity`].
    pub velocity: bool,
    /// [`SceneOptions::window`].
    pub window: bool,
    /// [`SceneOptions::seed`].
    pub seed: bool,
}

/// The options built-in scene `name` uses, or `None` for an unknown name.
pub fn options_used(name: &str) -> Option<OptionsUsed> {
    let (velocity, seed) = match name {
        "still" | "layers" => (false, true),
        "drag" => (true, false),
        "spin" | "fade" | "dashboard" => (false, false),
        _ => return None,
    };
    Some(OptionsUsed {
        anti_alias: true,
        velocity,
        window: name == "drag",
        seed,
    })
}
