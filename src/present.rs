//! Present: copies the display into a window buffer, only the pixels the buffer lacks.

use crate::geometry::Size;
use crate::grid::Grid;
use crate::resolve::ResolveMode;
use crate::{Display, Error};

/// What one [`Compositor::present_into`](crate::Compositor::present_into) call wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PresentStats {
    /// Pixels written into the buffer.
    pub pixels_written: usize,
    /// True when the whole display was copied (unknown buffer contents, a resize, or more
    /// ticks since the buffer's frame than there are phases).
    pub full_copy: bool,
}

/// The phases written since a present, as a bit per phase index, or everything.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
struct Written {
    phases: u16,
    all: bool,
}

impl Written {
    fn union(self, other: Written) -> Written {
        Written {
            phases: self.phases | other.phases,
            all: self.all || other.all,
        }
    }
}

/// Remembers which pixels changed since each of the last few presents, so that a buffer that
/// still holds an older frame (softbuffer's `age()`) is brought up to date by writing only the
/// phases it missed: the paper's "address remapping without overhead".
#[derive(Clone, Debug, Default)]
pub(crate) struct PresentTracker {
    pending: Written,
    history: [Written; PresentTracker::DEPTH],
}

impl PresentTracker {
    /// Buffer ages up to this many presents are served incrementally.
    const DEPTH: usize = 3;

    pub(crate) fn record_tick(&mut self, phase_index: u32, mode: ResolveMode) {
        match mode {
            ResolveMode::Scatter => self.pending.phases |= 1 << phase_index,
            _ => self.pending.all = true,
        }
    }

    pub(crate) fn record_reset(&mut self) {
        self.pending.all = true;
    }

    pub(crate) fn present(
        &mut self,
        display: &Display,
        grid: Grid,
        buffer: &mut [u32],
        age: u8,
    ) -> Result<PresentStats, Error> {
        let size = display.size();
        if buffer.len() != size.area() {
            return Err(Error::BufferSize {
                expected: size.area(),
                actual: buffer.len(),
            });
        }
        let age = usize::from(age);
        let missed = if age == 0 || age > Self::DEPTH + 1 {
            Written {
                phases: 0,
                all: true,
            }
        } else {
            self.history[..age - 1]
                .iter()
                .fold(self.pending, |acc, w| acc.union(*w))
        };
        let full_copy = missed.all || missed.phases.count_ones() >= grid.phase_count();
        let pixels_written = if full_copy {
            buffer.copy_from_slice(display.pixels());
            size.area()
        } else {
            grid.phases()
                .filter(|p| missed.phases & (1 << p.index()) != 0)
                .map(|p| copy_phase(display, size, grid.n(), p.dx(), p.dy(), buffer))
                .sum()
        };
        self.history.rotate_right(1);
        self.history[0] = self.pending;
        self.pending = Written::default();
        Ok(PresentStats {
            pixels_written,
            full_copy,
        })
    }
}

fn copy_phase(
    display: &Display,
    size: Size,
    n: u32,
    dx: u32,
    dy: u32,
    buffer: &mut [u32],
) -> usize {
    let width = size.width() as usize;
    let (n, dx) = (n as usize, dx as usize);
    let mut written = 0;
    for row in (dy as usize..size.height() as usize).step_by(n) {
        let range = row * width + dx..(row + 1) * width;
        let (Some(src), Some(dst)) = (display.pixels().get(range.clone()), buffer.get_mut(range))
        else {
            continue;
        };
        for (d, s) in dst.iter_mut().step_by(n).zip(src.iter().step_by(n)) {
            *d = *s;
            written += 1;
        }
    }
    written
}
