//! The peer's own window runner, for the window cost measurement (`window_cost`): egui 0.34's
//! demo windows in egui_software_backend 0.0.3's winit + softbuffer runner (its tile cache on,
//! its defaults), the renderer a user would pick instead of frameless.
//!
//! cargo run --release --all-features --example peer_window
//!
//! On exit it prints how many egui frames ran since the first press of a pointer button, and
//! over how long, in the words `window_cost` reads. It has no timer to close by: egui 0.34's
//! `request_repaint_after` makes that runner redraw at once (it answers every repaint request
//! with a redraw, whatever its delay), so a timer would keep it busy; close it from outside.

use std::cell::Cell;
use std::process::ExitCode;
use std::rc::Rc;
use std::time::{Duration, Instant};

use clap::Parser;
use egui_software_backend::{App, SoftwareBackend, SoftwareBackendAppConfiguration};
use egui034 as egui;

#[path = "common/cli.rs"]
#[allow(dead_code, reason = "shared by the examples, each uses a part")]
mod cli;

/// Run egui 0.34's demo in egui_software_backend's own window runner.
#[derive(Parser, Debug)]
#[command(long_about = None)]
struct Cli {
    /// The inner size in points, WIDTHxHEIGHT.
    #[arg(long, default_value = "1280x800", value_parser = cli::parse_size)]
    size: frameless::Size,
}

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

fn main() -> ExitCode {
    let cli = match cli::parse::<Cli>() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let size = egui::vec2(cli.size.width() as f32, cli.size.height() as f32);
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
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("peer_window: {e}");
            ExitCode::FAILURE
        }
    }
}
