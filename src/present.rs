//! Present: copies the display into a window buffer, only the pixels the buffer lacks.

use crate::bands::{self, Cut};
use crate::display::DisplayImage;
use crate::error::Error;
use crate::geometry::PixelRect;
use crate::grid::{Grid, Lattice, Phase};
use crate::pixel::OPAQUE;

/// What one [`Compositor::present_into`](crate::Compositor::present_into) call wrote. Its
/// damage is borrowed from the compositor (so a present allocates nothing): copy it with
/// `to_vec()` to keep it past the next call.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PresentStats<'a> {
    /// Pixels written into the buffer.
    pub pixels_written: usize,
    /// True when the whole display was copied (unknown buffer contents, a resize, or more
    /// changes since the buffer's frame than are remembered).
    pub full_copy: bool,
    /// The rectangles of the buffer that were written, for the window system's damage
    /// (softbuffer's `present_with_damage`). Empty when nothing changed.
    pub damage: &'a [PixelRect],
}

/// One change to the display: a rectangle, and the phase written in it (`None`: every pixel).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Change {
    rect: PixelRect,
    phase: Option<Phase>,
}

/// Remembers which pixels changed since each of the last few presents, so that a buffer that
/// still holds an older frame (softbuffer's `age()`) is brought up to date by writing only
/// what it missed: the paper's "address remapping without overhead".
#[derive(Clone, Debug, Default)]
pub(crate) struct PresentTracker {
    pending: Vec<Change>,
    /// The changes of the last presents, newest first.
    history: [Vec<Change>; PresentTracker::DEPTH],
    /// The display was reset since the last present: everything must be copied.
    reset: bool,
    reset_history: [bool; PresentTracker::DEPTH],
    /// The rectangles the last present wrote.
    damage: Vec<PixelRect>,
}

impl PresentTracker {
    /// Buffer ages up to this many presents are served incrementally.
    const DEPTH: usize = 3;
    /// More remembered changes than this are served by one whole copy.
    const MAX_CHANGES: usize = 64;

    /// Records that `phase` of `rect` was written (or, with `None`, all of `rect`).
    /// Past [`MAX_CHANGES`](Self::MAX_CHANGES) changes a present copies everything, so one
    /// more is kept and the rest are not: the vectors never grow past their first size.
    pub(crate) fn record(&mut self, rect: PixelRect, phase: Option<Phase>) {
        if rect.is_empty() || self.pending.len() > Self::MAX_CHANGES {
            return;
        }
        if self.pending.capacity() == 0 {
            self.pending.reserve_exact(Self::MAX_CHANGES + 1);
        }
        self.pending.push(Change { rect, phase });
    }

    pub(crate) fn record_reset(&mut self) {
        self.reset = true;
    }

    pub(crate) fn present(
        &mut self,
        display: &DisplayImage,
        grid: Grid,
        buffer: &mut [u32],
        age: u8,
    ) -> Result<PresentStats<'_>, Error> {
        let size = display.size();
        if buffer.len() != size.area() {
            return Err(Error::BufferSize {
                expected: size.area(),
                actual: buffer.len(),
            });
        }
        let age = usize::from(age);
        let known = age != 0 && age <= Self::DEPTH + 1;
        let reset = !known || self.reset || self.reset_history[..age - 1].iter().any(|&r| r);
        let missed = || {
            std::iter::once(&self.pending)
                .chain(&self.history[..age - 1])
                .flatten()
        };
        let full_copy = reset || missed().count() > Self::MAX_CHANGES;
        let whole = PixelRect::of_size(size);
        let mut damage = std::mem::take(&mut self.damage);
        damage.clear();
        let pixels_written = if full_copy {
            copy_rect(display, whole, buffer);
            damage.push(whole);
            size.area()
        } else {
            let mut written = 0;
            for change in missed() {
                written += match change.phase {
                    Some(p) if grid.n() > 1 => {
                        copy_phase(display, Lattice::new(grid, p), change.rect, buffer)
                    }
                    _ => copy_rect(display, change.rect, buffer),
                };
                damage.push(change.rect);
            }
            written
        };
        // The oldest changes age out; their vector is reused for the next tick's.
        let oldest = std::mem::take(&mut self.history[Self::DEPTH - 1]);
        self.history.rotate_right(1);
        self.history[0] = std::mem::replace(&mut self.pending, oldest);
        self.pending.clear();
        self.reset_history.rotate_right(1);
        self.reset_history[0] = std::mem::take(&mut self.reset);
        self.damage = damage;
        Ok(PresentStats {
            pixels_written,
            full_copy,
            damage: &self.damage,
        })
    }
}

fn copy_rect(display: &DisplayImage, rect: PixelRect, buffer: &mut [u32]) -> usize {
    let width = display.size().width() as usize;
    let rect = rect.intersect(&PixelRect::of_size(display.size()));
    let (x0, x1) = (rect.x0 as usize, rect.x1 as usize);
    let cut = Cut::for_copy(rect.y0 as usize..rect.y1 as usize, x1 - x0);
    bands::run(buffer, width, &cut, bands::alike, |rows, band| {
        for (dst, row) in band.chunks_exact_mut(width).zip(rows.clone()) {
            let src = &display.pixels()[row * width..][..width];
            for (d, s) in dst[x0..x1].iter_mut().zip(&src[x0..x1]) {
                *d = *s | OPAQUE;
            }
        }
        (rows.len() * (x1 - x0)) as u64
    }) as usize
}

fn copy_phase(
    display: &DisplayImage,
    lattice: Lattice,
    rect: PixelRect,
    buffer: &mut [u32],
) -> usize {
    let width = display.size().width() as usize;
    let rect = rect.intersect(&PixelRect::of_size(display.size()));
    let n = lattice.n() as usize;
    let cut = Cut::for_copy(rect.y0 as usize..rect.y1 as usize, width);
    bands::run(buffer, width, &cut, bands::alike, |rows, band| {
        let mut written = 0;
        for (row, columns) in lattice.sample_rows(&rect, rows.start as u32, rows.end as u32) {
            let (row, x0, x1) = (row as usize, columns.start as usize, columns.end as usize);
            let src = &display.pixels()[row * width + x0..row * width + x1];
            let at = (row - rows.start) * width;
            let dst = &mut band[at + x0..at + x1];
            for (d, s) in dst.iter_mut().step_by(n).zip(src.iter().step_by(n)) {
                *d = *s | OPAQUE;
                written += 1;
            }
        }
        written
    }) as usize
}

#[cfg(test)]
mod tests {
    use crate::{Compositor, Grid, PixelRect, Settings, Size};

    /// A swap chain of `count` buffers presented in turn: each buffer's age is the number of
    /// presents since it was last presented. Every buffer must equal the display after its
    /// present, whatever changed in between (phases, damaged regions, refinement).
    #[test]
    fn buffers_of_every_age_are_brought_up_to_date() {
        let size = Size::new(70, 50).unwrap();
        for count in 1..=5usize {
            for n in 1..=4 {
                let settings = Settings::new(Grid::new(n).unwrap()).with_damage_tracking(true);
                let mut c = Compositor::new(size, settings);
                let mut buffers = vec![vec![0u32; size.area()]; count];
                let mut last_presented = vec![None::<u64>; count];
                for tick in 0..40u64 {
                    if tick % 7 == 0 {
                        c.damage(PixelRect::from_xywh((tick * 5 % 60) as u32, 3, 9, 30));
                    }
                    let colour = [(tick * 13) as u8, 90, (tick * 7) as u8, 255];
                    c.tick(|t| {
                        for px in t.data_mut().chunks_exact_mut(4) {
                            px.copy_from_slice(&colour);
                        }
                    });
                    let k = tick as usize % count;
                    let age = last_presented[k].map_or(0, |p| (tick - p) as u8);
                    c.present_into(&mut buffers[k], age).unwrap();
                    last_presented[k] = Some(tick);
                    assert!(
                        buffers[k] == c.display().window_words(),
                        "{count} buffers, n = {n}, tick {tick}, age {age}"
                    );
                }
            }
        }
    }
}
