//! The peer's own window runner, the subject of `window_cost`'s row for it (run as
//! `window_cost --subject software-backend`): egui 0.34's demo windows in
//! egui_software_backend 0.0.3's winit + softbuffer runner (its tile cache on, its defaults),
//! the renderer a user would pick instead of frameless.
//!
//! On exit it prints how many egui frames ran since the first press of a pointer button, and
//! over how long, in the words `window_cost` reads. It has no timer to close by: egui 0.34's
//! `request_repaint_after` makes that runner redraw at once (it answers every repaint request
//! with a redraw, whatever its delay), so a timer would keep it busy; close it from outside.

use std::cell::Cell;
use std::rc::Rc;
use std::time::{Duration, Instant};

use egui_software_backend::{App, SoftwareBackend, SoftwareBackendAppConfiguration};
use egui034 as egui;

struct Demo {
    demo: egui_demo_lib034::DemoWindows,
    /// When a pointer button was first pressed, and the egui frames since (read after the runner
    /// returns: closing by a viewport command skips `App::on_exit`).
    since_press: Rc<Cell<(Option<Instant>, u64)>>,
}

impl App for Demo {
    fn ui(&mut self, ui: &mut egui::Ui, _backend: &mut SoftwareBackend) {
        let input = ui.input(|i| {
            i.events
                .iter()
                .any(|e| matches!(e, egui::Event::PointerButton { pressed: true, .. }))
        });
        let (first, frames) = self.since_press.get();
        match first {
            Some(_) => self.since_press.set((first, frames + 1)),
            None if input => self.since_press.set((Some(Instant::now()), 1)),
            None => {}
        }
        self.demo.ui(ui);
    }
}

/// Runs egui 0.34's demo in egui_software_backend's own window runner, `size` points inside,
/// until its window is closed.
pub fn run(size: egui::Vec2) -> Result<(), String> {
    let settings = SoftwareBackendAppConfiguration::new()
        .inner_size(Some(size))
        .title(Some("egui_software_backend: egui demo".into()));
    let since_press = Rc::new(Cell::new((None, 0)));
    let result = egui_software_backend::run_app_with_software_backend(settings, |_ctx| Demo {
        demo: egui_demo_lib034::DemoWindows::default(),
        since_press: since_press.clone(),
    });
    let (first, frames) = since_press.get();
    let since = first.map_or(Duration::ZERO, |at| at.elapsed());
    println!(
        "since the first press: {frames} egui frames in {:.3} s",
        since.as_secs_f64()
    );
    result.map_err(|e| format!("egui_software_backend's runner: {e}"))
}
