//! The shell's egui parts: the control panel (every switch of frameless and the live
//! statistics), the egui window on the desktop, and the meter of ticks, CPU and latency.

use super::*;

impl Shell {
    /// A desktop window holding an egui UI, drawn by the frameless egui rasterizer in the
    /// same tick as the tiny-skia desktop under it; egui drags it by its title bar.
    pub(super) fn egui_window(&mut self, ui: &mut egui::Ui) {
        let shown = egui::Window::new("Settings (egui)")
            .default_pos([560.0, 330.0])
            .default_width(220.0)
            .resizable(false)
            .show(ui.ctx(), |ui| {
                ui.add(egui::Slider::new(&mut self.volume, 0.0..=1.0).text("volume"));
                ui.checkbox(&mut self.wifi, "Wi-Fi");
                ui.text_edit_singleline(&mut self.text);
                ui.add(egui::ProgressBar::new(self.volume).show_percentage());
            });
        if let Some(shown) = shown {
            self.ui_rects.push(shown.response.rect);
        }
        if self.controls.split {
            let size = self.size;
            let painter = ui.ctx().layer_painter(egui::LayerId::new(
                egui::Order::Foreground,
                egui::Id::unique("split"),
            ));
            let mid = self.split_x() as f32;
            let h = size.height() as f32;
            painter.line_segment(
                [egui::pos2(mid, 0.0), egui::pos2(mid, h)],
                egui::Stroke::new(1.0, egui::Color32::WHITE),
            );
            for (x, text) in [(mid - 8.0, "full redraw"), (mid + 8.0, "frameless")] {
                let align = if x < mid {
                    egui::Align2::RIGHT_TOP
                } else {
                    egui::Align2::LEFT_TOP
                };
                painter.text(
                    egui::pos2(x, 8.0),
                    align,
                    text,
                    egui::FontId::proportional(14.0),
                    egui::Color32::WHITE,
                );
            }
        }
    }

    /// Where the split view divides: the middle, down to whole tiles of the compositor (64
    /// display pixels rounded up to whole blocks), since crisp is granted by the tile.
    pub(super) fn panel(&mut self, ui: &mut egui::Ui) {
        let before = self.controls;
        let full_ms = {
            let mut t: Vec<f32> = self.full_redraw.iter().copied().collect();
            t.sort_by(f32::total_cmp);
            t.get(t.len() / 2).copied()
        };
        let panel = egui::Panel::right("controls")
            .resizable(false)
            .exact_size(250.0)
            .show(ui, |ui| {
                ui.heading("frameless");
                let c = &mut self.controls;
                ui.horizontal(|ui| {
                    ui.label("grid");
                    for n in 1..=4 {
                        ui.selectable_value(&mut c.grid, n, format!("{n}"));
                    }
                });
                ui.horizontal_wrapped(|ui| {
                    ui.label("variant");
                    for v in VariantChoice::ALL {
                        ui.selectable_value(&mut c.variant, v, v.name());
                    }
                });
                ui.add_enabled_ui(c.variant == VariantChoice::Semi, |ui| {
                    ui.horizontal(|ui| {
                        ui.label("filter");
                        for (k, name) in ["box", "ramp", "gentle"].iter().enumerate() {
                            ui.selectable_value(&mut c.filter, k, *name);
                        }
                    });
                });
                ui.add_enabled_ui(c.variant == VariantChoice::Random, |ui| {
                    ui.checkbox(
                        &mut c.random_exact,
                        "egui exact at each block's pixel (off: scattered, as the paper) (X)",
                    );
                });
                ui.add_enabled_ui(c.variant == VariantChoice::Hole, |ui| {
                    ui.checkbox(&mut c.hole_crisp, "hole at full resolution (crisp)");
                });
                ui.checkbox(
                    &mut c.damage_tracking,
                    "damage tracking (off: the plain method)",
                );
                ui.add_enabled_ui(c.damage_tracking, |ui| {
                    ui.checkbox(&mut c.refinement, "refine still regions (exact)");
                });
                ui.horizontal(|ui| {
                    ui.label("crisp");
                    for (k, title) in WINDOW_TITLES.iter().enumerate() {
                        ui.checkbox(&mut c.crisp_windows[k], *title);
                    }
                });
                ui.checkbox(&mut c.paused, "pause the animations");
                ui.checkbox(&mut c.split, "split: full redraw left, frameless right");
                ui.separator();
                let last = self.history.back().copied().unwrap_or(0.0);
                let mut sorted: Vec<f32> = self.history.iter().copied().collect();
                sorted.sort_by(f32::total_cmp);
                let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
                ui.label(format!("tick {last:.2} ms, median {median:.2}"));
                let ms = |d: Duration| d.as_secs_f64() * 1e3;
                ui.label(format!(
                    "paint {:.2} · resolve {:.2} · present {:.2} ms",
                    ms(self.times.paint),
                    ms(self.times.resolve),
                    ms(self.times.present)
                ));
                ui.label(format!("painted {} px last tick", self.painted));
                ui.label(self.meter.summary());
                match full_ms {
                    Some(full) if median > 0.0 => ui.label(format!(
                        "full redraw of this desktop {full:.2} ms: {:.1}x the median tick",
                        full / median
                    )),
                    _ => ui.label("full redraw: timed once things move"),
                };
                ui.label(format!("{} ticks, {} refining", self.ticks, self.refined));
                let (rect, _) =
                    ui.allocate_exact_size(egui::vec2(230.0, 60.0), egui::Sense::hover());
                let painter = ui.painter_at(rect);
                painter.rect_filled(rect, 2.0, egui::Color32::from_gray(24));
                let top = sorted.last().copied().unwrap_or(1.0).max(0.5);
                let points: Vec<egui::Pos2> = self
                    .history
                    .iter()
                    .enumerate()
                    .map(|(k, &ms)| {
                        egui::pos2(
                            rect.left() + k as f32 * rect.width() / 120.0,
                            rect.bottom() - ms / top * rect.height(),
                        )
                    })
                    .collect();
                painter.add(egui::Shape::line(
                    points,
                    egui::Stroke::new(1.5, egui::Color32::LIGHT_GREEN),
                ));
                ui.label("tick times, last 120 ticks");
                if c.help {
                    ui.separator();
                    ui.label(
                        "1-4 grid · V variant · F filter · X egui exact or scattered (random) · \
                         H hole (follows the pointer) · \
                         D damage tracking · R refinement · C crisp Notes · P pause · S split \
                         view · F1/? this help. Drag the desktop windows by their title bars.",
                    );
                } else {
                    ui.label("F1 or ? for the keys");
                }
            });
        self.ui_rects.clear();
        self.ui_rects.push(panel.response.rect);
        self.egui_window(ui);
        if self.controls != before {
            self.damage.push(PixelRect::of_size(self.size));
        }
    }
}

/// What a person meets while the shell ticks: ticks per second, the process's CPU time per
/// second (user and system, all threads) and how long input waits to be shown, over the last
/// half second or more.
pub(super) struct Meter {
    since: Instant,
    cpu_since: Option<cpu_time::ProcessTime>,
    ticks: u32,
    /// The last completed window's ticks per second and CPU share of one core.
    rate: f64,
    cpu: Option<f64>,
    /// Recent input latencies, in ms.
    latency: VecDeque<f64>,
}

impl Meter {
    pub(super) fn new() -> Meter {
        Meter {
            since: Instant::now(),
            cpu_since: cpu_time::ProcessTime::try_now().ok(),
            ticks: 0,
            rate: 0.0,
            cpu: None,
            latency: VecDeque::new(),
        }
    }

    pub(super) fn ticked(&mut self, latency: Option<Duration>) {
        self.ticks += 1;
        if let Some(l) = latency {
            self.latency.push_back(l.as_secs_f64() * 1e3);
            if self.latency.len() > 100 {
                self.latency.pop_front();
            }
        }
        let wall = self.since.elapsed();
        if wall >= Duration::from_millis(500) {
            let cpu_now = cpu_time::ProcessTime::try_now().ok();
            self.cpu = match (self.cpu_since, cpu_now) {
                (Some(before), Some(now)) => {
                    Some(now.duration_since(before).as_secs_f64() / wall.as_secs_f64())
                }
                _ => None,
            };
            self.rate = f64::from(self.ticks) / wall.as_secs_f64();
            self.ticks = 0;
            self.since = Instant::now();
            self.cpu_since = cpu_now;
        }
    }

    pub(super) fn summary(&self) -> String {
        let cpu = self.cpu.map_or("CPU -".to_string(), |c| {
            format!("CPU {:.0}% of a core", c * 100.0)
        });
        let mut recent: Vec<f64> = self.latency.iter().copied().collect();
        recent.sort_by(f64::total_cmp);
        let latency = recent
            .get(recent.len() / 2)
            .map_or("input latency -".to_string(), |m| {
                format!("input latency {m:.1} ms")
            });
        // Painting and resolving use rayon's pool (frameless's `parallel` feature).
        let threads = rayon::current_num_threads();
        format!(
            "{:.0} ticks/s · {cpu} · {latency} · {threads} thread{}",
            self.rate,
            if threads == 1 { "" } else { "s" }
        )
    }
}
