//! An egui app in a window through frameless, as eframe users write one.
//! `cargo run --release --features window --example egui_window`
use frameless::window::{WindowOptions, run_egui};

fn main() -> Result<(), frameless::Error> {
    let options = WindowOptions {
        title: "frameless + egui".into(),
        size: (640.0, 400.0),
        ..WindowOptions::default()
    };
    let mut clicks = 0;
    let report = run_egui(options, move |ui| {
        egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("Hello from frameless");
            if ui.button("Click me").clicked() {
                clicks += 1;
            }
            ui.label(format!("Clicked {clicks} times"));
        });
    })?;
    println!("{} ticks, {} egui frames", report.ticks, report.egui_frames);
    Ok(())
}
