//! egui 0.37's demo windows in eframe 0.37's own runner with glow (OpenGL; on a machine
//! without a GPU, Mesa's llvmpipe), for `window_cost`: the renderer an egui user without a
//! GPU runs today.
//!
//! cargo build --release --manifest-path peers/eframe_glow/Cargo.toml
//!
//! On exit it prints how many egui frames ran since the first press of a pointer button, and
//! over how long, in the words `window_cost` reads (as `window_cost`'s own runner of egui_software_backend does).

use std::cell::Cell;
use std::rc::Rc;
use std::time::{Duration, Instant};

struct Demo {
    demo: egui_demo_lib::DemoWindows,
    /// When a pointer button was first pressed, and the egui frames since.
    since_press: Rc<Cell<(Option<Instant>, u64)>>,
}

impl eframe::App for Demo {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let pressed = ui.input(|i| {
            i.events
                .iter()
                .any(|e| matches!(e, egui::Event::PointerButton { pressed: true, .. }))
        });
        let (first, frames) = self.since_press.get();
        match first {
            Some(_) => self.since_press.set((first, frames + 1)),
            None if pressed => self.since_press.set((Some(Instant::now()), 1)),
            None => {}
        }
        self.demo.ui(ui);
    }
}

fn main() -> std::process::ExitCode {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("eframe (glow): egui demo"),
        renderer: eframe::Renderer::Glow,
        ..Default::default()
    };
    let since_press = Rc::new(Cell::new((None, 0)));
    let shared = since_press.clone();
    let result = eframe::run_native(
        "eframe (glow): egui demo",
        options,
        Box::new(move |_cc| {
            Ok(Box::new(Demo {
                demo: egui_demo_lib::DemoWindows::default(),
                since_press: shared,
            }))
        }),
    );
    let (first, frames) = since_press.get();
    let since = first.map_or(Duration::ZERO, |at| at.elapsed());
    println!(
        "since the first press: {frames} egui frames in {:.3} s",
        since.as_secs_f64()
    );
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
