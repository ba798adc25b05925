//! The shell's egui parts: the control panel (every switch of frameless and the live
//! statistics), the egui window on the desktop, and the meter of ticks, CPU and latency.

use super::*;

impl Shell {
    /// A desktop window holding an egui UI, drawn by the frameless egui rasterizer in the
    /// same tick as the tiny-skia desktop under it; egui drags it by its title bar.
    /// Outlines the last tick's regions over everything: green at full resolution (crisp
    /// and exact), orange in the grid's phase, blue filled over whole blocks. The outlines
    /// are egui's, so they damage what they cross, as any UI does.
    pub(super) fn tile_overlay(&self, ui: &egui::Ui) {
        use frameless::stages::Treatment;
        let layer = egui::LayerId::new(egui::Order::Foreground, egui::Id::unique("tiles"));
        let painter = ui.ctx().layer_painter(layer);
        let ppp = ui.ctx().pixels_per_point();
        for region in &self.plan {
            let r = region.rect;
            let rect = egui::Rect::from_min_max(
                egui::pos2(r.x0 as f32, r.y0 as f32) / ppp,
                egui::pos2(r.x1 as f32, r.y1 as f32) / ppp,
            )
            .shrink(1.0);
            let colour = match region.treatment {
                Treatment::Full => egui::Color32::from_rgb(60, 220, 90),
                Treatment::Fill => egui::Color32::from_rgb(80, 140, 255),
                _ => egui::Color32::from_rgb(255, 160, 40),
            };
            let stroke = egui::Stroke::new(2.0, colour);
            painter.rect_stroke(rect, 0.0, stroke, egui::StrokeKind::Inside);
        }
    }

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
                        let chosen = !c.auto_grid && c.grid == n;
                        if ui.selectable_label(chosen, format!("{n}")).clicked() {
                            (c.grid, c.auto_grid) = (n, false);
                        }
                    }
                    if ui.selectable_label(c.auto_grid, "auto").clicked() {
                        c.auto_grid = true;
                    }
                    if c.auto_grid {
                        ui.label(format!("now {}", self.grid_now));
                    }
                });
                ui.horizontal(|ui| {
                    // A time budget in ms (0: none); a pixel budget given on the command line
                    // is shown as it is.
                    match c.budget {
                        Some(frameless::Budget::Pixels(p)) => {
                            ui.label(format!("budget {p} px a tick"));
                        }
                        _ => {
                            let mut ms = match c.budget {
                                Some(frameless::Budget::Time(t)) => t.as_secs_f32() * 1e3,
                                _ => 0.0,
                            };
                            ui.label("budget");
                            ui.add(egui::Slider::new(&mut ms, 0.0..=33.0).suffix(" ms"));
                            c.budget = (ms > 0.0).then(|| {
                                frameless::Budget::Time(Duration::from_secs_f32(ms / 1e3))
                            });
                        }
                    }
                });
                if c.auto_grid && c.budget.is_none() {
                    c.budget = Some(frameless::Budget::Time(Duration::from_secs_f64(1.0 / 120.0)));
                }
                ui.checkbox(&mut c.tiles, "show each tile's treatment (T)");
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
                        "1-4 grid · A auto grid · T tile overlay · V variant · F filter · X egui exact or scattered (random) · \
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
        if self.controls.tiles {
            self.tile_overlay(ui);
        }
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
    /// Where the window's redraws run (`--parallel`).
    pub(super) parallel: frameless::window::Parallel,
}

impl Meter {
    pub(super) fn new() -> Meter {
        Meter {
            parallel: frameless::window::Parallel::default(),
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
        // Painting and resolving use rayon's pool (frameless's `parallel` feature) for the
        // redraws that `--parallel` sends there.
        use frameless::window::{PARALLEL_FROM, Parallel};
        let threads = rayon::current_num_threads();
        let plural = if threads == 1 { "" } else { "s" };
        let threads = match self.parallel {
            Parallel::Always => format!("{threads} thread{plural}"),
            Parallel::Never => "1 thread".to_string(),
            Parallel::WhenLong => format!(
                "{threads} thread{plural} after a redraw of {} ms, else 1",
                PARALLEL_FROM.as_millis()
            ),
        };
        format!("{:.0} ticks/s · {cpu} · {latency} · {threads}", self.rate)
    }
}
