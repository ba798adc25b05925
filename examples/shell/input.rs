//! The shell's input: the script's events, the panel's keys, and windows dragged with the
//! pointer.

use frameless::PixelRect;

use super::script::Action;
use super::{FILTERS, Shell, VariantChoice};

impl Shell {
    /// Applies what the script says for the ticks up to now. Its pointer reaches egui's
    /// widgets too, as `events`, the way real input does. Says on stdout when the script's
    /// last event has been applied.
    pub(super) fn replay(&mut self, events: &mut Vec<egui::Event>) {
        let scripted = !self.script.is_empty();
        while let Some(&(tick, action)) = self.script.front() {
            if tick > self.ticks {
                break;
            }
            self.script.pop_front();
            let (at, down) = self.scripted.get_or_insert((self.pointer, false));
            let button = |pos, pressed| egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            };
            match action {
                Action::Move(x, y) => {
                    *at = egui::pos2(x, y);
                    events.push(egui::Event::PointerMoved(*at));
                }
                Action::Down => {
                    *down = true;
                    events.push(button(*at, true));
                }
                Action::Up => {
                    *down = false;
                    events.push(button(*at, false));
                }
                Action::Key(c) => self.key(c),
            }
        }
        if scripted && self.script.is_empty() {
            println!("script done at tick {}", self.ticks);
        }
    }

    /// Does what key `c` (one of [`KEYS`]) switches.
    pub(super) fn key(&mut self, c: char) {
        let before = self.controls;
        let k = &mut self.controls;
        match c {
            '1'..='4' => {
                k.grid = c as u32 - '0' as u32;
                k.auto_grid = false;
            }
            'a' => {
                k.auto_grid = !k.auto_grid;
                if k.auto_grid && k.budget.is_none() {
                    k.budget = Some(frameless::Budget::Time(std::time::Duration::from_secs_f64(
                        1.0 / 120.0,
                    )));
                }
            }
            't' => k.tiles = !k.tiles,
            'v' => k.variant = k.variant.next(),
            'f' => k.filter = (k.filter + 1) % FILTERS.len(),
            'x' => k.random_exact = !k.random_exact,
            'h' => {
                k.variant = if k.variant == VariantChoice::Hole {
                    VariantChoice::Regular
                } else {
                    VariantChoice::Hole
                }
            }
            'r' => k.refinement = !k.refinement,
            'c' => k.crisp_windows[0] = !k.crisp_windows[0],
            'd' => k.damage_tracking = !k.damage_tracking,
            'p' => k.paused = !k.paused,
            's' => k.split = !k.split,
            _ => k.help = !k.help,
        }
        if self.controls != before {
            self.damage.push(PixelRect::of_size(self.size));
        }
    }

    pub(super) fn keys(&mut self, ui: &egui::Ui) {
        let keys = [
            (egui::Key::Num1, '1'),
            (egui::Key::Num2, '2'),
            (egui::Key::Num3, '3'),
            (egui::Key::Num4, '4'),
            (egui::Key::A, 'a'),
            (egui::Key::T, 't'),
            (egui::Key::V, 'v'),
            (egui::Key::F, 'f'),
            (egui::Key::X, 'x'),
            (egui::Key::H, 'h'),
            (egui::Key::R, 'r'),
            (egui::Key::C, 'c'),
            (egui::Key::D, 'd'),
            (egui::Key::P, 'p'),
            (egui::Key::S, 's'),
            (egui::Key::F1, '?'),
            (egui::Key::Questionmark, '?'),
        ];
        // Not while typing into the egui window's text field.
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let pressed: Vec<char> = ui.input(|i| {
            keys.iter()
                .filter(|(key, _)| i.key_pressed(*key))
                .map(|&(_, c)| c)
                .collect()
        });
        for c in pressed {
            self.key(c);
        }
    }

    /// Drags desktop windows by their title bars (where the pointer is not over the panel),
    /// raising a window when it is clicked.
    pub(super) fn pointer(&mut self, ui: &egui::Ui) {
        let ctx = ui.ctx().clone();
        let over_ui = ctx.is_pointer_over_egui();
        let (pos, pressed, down) = match self.scripted {
            // Replayed input: a press is the button going down since the last frame.
            Some((at, down)) => (
                Some(at),
                down && self.drag.is_none() && !self.was_down,
                down,
            ),
            None => ctx.input(|i| {
                (
                    i.pointer.hover_pos(),
                    i.pointer.primary_pressed(),
                    i.pointer.primary_down(),
                )
            }),
        };
        self.was_down = down;
        let over_ui = match self.scripted {
            Some((at, _)) => self.ui_rects.iter().any(|r| r.contains(at)),
            None => over_ui,
        };
        let Some(pos) = pos else { return };
        if pos != self.pointer && self.controls.variant == VariantChoice::Hole {
            // The hole follows the pointer: its old and new places change.
            self.damage.push(PixelRect::covering(
                self.pointer.x - 130.0,
                self.pointer.y - 130.0,
                self.pointer.x + 130.0,
                self.pointer.y + 130.0,
                self.size,
            ));
            self.damage.push(PixelRect::covering(
                pos.x - 130.0,
                pos.y - 130.0,
                pos.x + 130.0,
                pos.y + 130.0,
                self.size,
            ));
        }
        self.pointer = pos;
        if pressed && !over_ui {
            // The topmost window under the pointer comes to the front.
            if let Some(k) = (0..self.desktop.windows.len())
                .rev()
                .find(|&k| self.desktop.windows[k].contains(pos))
            {
                let w = self.desktop.windows.remove(k);
                let grab = w
                    .on_title(pos)
                    .then(|| pos - egui::pos2(w.rect.0, w.rect.1));
                self.desktop.windows.push(w);
                self.drag = grab.map(|g| (self.desktop.windows.len() - 1, g));
            }
        }
        if !down {
            self.drag = None;
        }
        if let Some((k, grab)) = self.drag {
            // What moved is found by comparing the desktop's recordings.
            let to = pos - grab;
            self.desktop.windows[k].rect.0 = to.x;
            self.desktop.windows[k].rect.1 = to.y;
        }
    }
}
