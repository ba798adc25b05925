//! Pacing: when the window runner may tick (at most once per refresh interval) and how long
//! input waits to be shown (input latency).
//!
//! A tick that no refresh of the screen shows is work nobody sees. softbuffer has no vsync,
//! so the runner cannot wait for the refresh itself; it keeps to the refresh *rate* instead:
//! a tick starts as soon as the interval since the previous one allows, and the event loop
//! sleeps until then. Input that arrives in between waits for that tick and is handed to egui
//! in one frame, so a drag at any pointer rate costs one egui frame per tick.

use std::time::Duration;
#[cfg(feature = "window")]
use std::time::Instant;

use crate::error::Error;

/// How often the window runner may tick while there is work (an unsettled display, an
/// animation, input). An idle window never ticks, whatever the rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum TickRate {
    /// Once per refresh of the monitor the window is on (winit's
    /// `MonitorHandle::refresh_rate_millihertz`, followed when the window moves or its scale
    /// changes), or 60 Hz where the monitor does not say. The default.
    #[default]
    Display,
    /// A fixed rate in hertz, from [`TickRate::MIN_HZ`] to [`TickRate::MAX_HZ`]; any other
    /// value makes [`run`](super::run) return [`Error::TickRate`].
    Hz(f32),
    /// As fast as the machine can: a tick starts as soon as the last one is presented. Ticks
    /// that no screen shows, for benchmarks of throughput only.
    Unlimited,
}

impl TickRate {
    /// The lowest rate [`TickRate::Hz`] takes.
    pub const MIN_HZ: f32 = 0.1;
    /// The highest rate [`TickRate::Hz`] takes (above it, ask for [`TickRate::Unlimited`]).
    pub const MAX_HZ: f32 = 1000.0;
    /// The rate where a monitor does not report its own.
    pub const FALLBACK_HZ: f32 = 60.0;

    /// Checks a fixed rate.
    ///
    /// # Errors
    /// [`Error::TickRate`] for a rate that is not finite or lies outside
    /// [`MIN_HZ`](TickRate::MIN_HZ)`..=`[`MAX_HZ`](TickRate::MAX_HZ).
    pub fn validate(self) -> Result<TickRate, Error> {
        match self {
            TickRate::Hz(hz) if !(Self::MIN_HZ..=Self::MAX_HZ).contains(&hz) => {
                Err(Error::TickRate {
                    hz,
                    min: Self::MIN_HZ,
                    max: Self::MAX_HZ,
                })
            }
            rate => Ok(rate),
        }
    }

    /// The time between ticks, given the monitor's refresh rate in millihertz if it has one;
    /// `None` for [`TickRate::Unlimited`]. A rate outside the valid range is clamped into it.
    pub fn interval(self, monitor_millihertz: Option<u32>) -> Option<Duration> {
        let hz = match self {
            TickRate::Unlimited => return None,
            TickRate::Hz(hz) if hz.is_nan() => Self::FALLBACK_HZ,
            TickRate::Hz(hz) => hz,
            TickRate::Display => monitor_millihertz
                .filter(|&mhz| mhz > 0)
                .map_or(Self::FALLBACK_HZ, |mhz| mhz as f32 / 1000.0),
        };
        let hz = hz.clamp(Self::MIN_HZ, Self::MAX_HZ);
        Some(Duration::from_secs_f64(1.0 / f64::from(hz)))
    }
}

/// Decides when the next tick may start. Ticks keep to a schedule of whole intervals, so
/// that a wake-up that comes a little late does not slow the rate; after a pause longer than
/// an interval the schedule starts again from the tick that ends it.
#[cfg(feature = "window")]
#[derive(Debug)]
pub(super) struct Pacer {
    rate: TickRate,
    interval: Option<Duration>,
    /// When the next tick may start; `None` before the first.
    next: Option<Instant>,
}

#[cfg(feature = "window")]
impl Pacer {
    /// A pacer at `rate` (checked by the caller) with no monitor rate known yet.
    pub(super) fn new(rate: TickRate) -> Pacer {
        Pacer {
            rate,
            interval: rate.interval(None),
            next: None,
        }
    }

    /// The window is now on a monitor refreshing at `millihertz` (if it says).
    pub(super) fn set_monitor(&mut self, millihertz: Option<u32>) {
        let interval = self.rate.interval(millihertz);
        if interval != self.interval {
            log::debug!("tick interval {interval:?} (monitor at {millihertz:?} mHz)");
        }
        self.interval = interval;
    }

    /// The time between ticks; `None` when unlimited.
    pub(super) fn interval(&self) -> Option<Duration> {
        self.interval
    }

    /// When the next tick may start (`None`: at once).
    pub(super) fn next_tick(&self) -> Option<Instant> {
        self.next
    }

    /// True when a tick may start at `now`.
    pub(super) fn due(&self, now: Instant) -> bool {
        self.next.is_none_or(|at| now >= at)
    }

    /// A tick started at `now`: the next may start one interval after its scheduled time,
    /// or one interval after `now` when it started more than an interval late.
    pub(super) fn started(&mut self, now: Instant) {
        let Some(interval) = self.interval else {
            self.next = None;
            return;
        };
        let base = match self.next {
            Some(scheduled) if now.saturating_duration_since(scheduled) < interval => scheduled,
            _ => now,
        };
        self.next = Some(base + interval);
    }
}

/// Input latency over a run: for each input event, the time from its arrival to the end of
/// the first present that showed an egui frame (or a [`WindowApp`](super::WindowApp) tick)
/// that saw it. An input whose egui frame changed nothing on screen counts to the end of that
/// frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Latency {
    /// Every sample, sorted.
    samples: Vec<Duration>,
}

impl Latency {
    /// A summary of `samples` (in any order).
    pub fn from_samples(mut samples: Vec<Duration>) -> Latency {
        samples.sort_unstable();
        Latency { samples }
    }

    /// How many input events were measured.
    pub fn count(&self) -> usize {
        self.samples.len()
    }

    /// The latency that `fraction` (0 to 1) of the inputs did not exceed, by the nearest-rank
    /// method; `None` when no input was measured.
    pub fn percentile(&self, fraction: f64) -> Option<Duration> {
        let n = self.samples.len();
        if n == 0 {
            return None;
        }
        let rank = (fraction.clamp(0.0, 1.0) * n as f64).ceil() as usize;
        Some(self.samples[rank.clamp(1, n) - 1])
    }

    /// The median.
    pub fn p50(&self) -> Option<Duration> {
        self.percentile(0.5)
    }

    /// The 99th percentile.
    pub fn p99(&self) -> Option<Duration> {
        self.percentile(0.99)
    }

    /// The longest.
    pub fn max(&self) -> Option<Duration> {
        self.samples.last().copied()
    }
}

/// Follows input events from their arrival to the present that shows them.
#[cfg(feature = "window")]
#[derive(Debug, Default)]
pub(super) struct InputClock {
    /// Arrived, not yet seen by an egui frame.
    waiting: Vec<Instant>,
    /// Seen by the last egui frame, not yet presented.
    seen: Vec<Instant>,
    samples: Vec<Duration>,
}

#[cfg(feature = "window")]
impl InputClock {
    /// An input event arrived at `at`.
    pub(super) fn arrived(&mut self, at: Instant) {
        self.waiting.push(at);
    }

    /// An egui frame ran: it saw every input that had arrived.
    pub(super) fn frame_ran(&mut self) {
        self.seen.append(&mut self.waiting);
    }

    /// What the last egui frame saw is on screen at `now` (presented, or it changed nothing):
    /// the longest wait among those inputs, if any.
    pub(super) fn shown(&mut self, now: Instant) -> Option<Duration> {
        let longest = self.seen.iter().map(|&at| now - at).max();
        self.samples.extend(
            self.seen
                .drain(..)
                .map(|at| now.saturating_duration_since(at)),
        );
        longest
    }

    /// Everything measured so far.
    pub(super) fn latency(&self) -> Latency {
        Latency::from_samples(self.samples.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn rates_become_intervals() {
        assert_eq!(TickRate::Unlimited.interval(Some(60_000)), None);
        assert_eq!(
            TickRate::Display.interval(Some(120_000)),
            Some(Duration::from_secs_f64(1.0 / 120.0))
        );
        // Unknown or zero: 60 Hz.
        for unknown in [None, Some(0)] {
            assert_eq!(
                TickRate::Display.interval(unknown),
                Some(Duration::from_secs_f64(1.0 / 60.0))
            );
        }
        assert_eq!(
            TickRate::Hz(30.0).interval(Some(144_000)),
            Some(Duration::from_secs_f64(1.0 / 30.0))
        );
    }

    #[test]
    fn bad_rates_are_refused() {
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY, 1e6, 0.01] {
            let e = TickRate::Hz(bad).validate().unwrap_err();
            assert!(matches!(e, Error::TickRate { .. }), "{bad}: {e}");
            assert!(e.to_string().contains("Hz"), "{e}");
        }
        for good in [TickRate::Hz(60.0), TickRate::Display, TickRate::Unlimited] {
            assert_eq!(good.validate().unwrap(), good);
        }
    }

    #[cfg(feature = "window")]
    #[test]
    fn ticks_keep_to_the_schedule() {
        let mut pacer = Pacer::new(TickRate::Hz(100.0));
        let t0 = Instant::now();
        assert!(pacer.due(t0), "the first tick starts at once");
        pacer.started(t0);
        assert!(!pacer.due(t0 + 9 * MS));
        assert!(pacer.due(t0 + 10 * MS));
        // Woken 3 ms late: the next is still due 10 ms after the scheduled time.
        pacer.started(t0 + 13 * MS);
        assert_eq!(pacer.next_tick(), Some(t0 + 20 * MS));
        // After a pause, the schedule starts again from the tick that ends it.
        pacer.started(t0 + 500 * MS);
        assert_eq!(pacer.next_tick(), Some(t0 + 510 * MS));
    }

    #[cfg(feature = "window")]
    #[test]
    fn unlimited_ticks_are_always_due() {
        let mut pacer = Pacer::new(TickRate::Unlimited);
        let t0 = Instant::now();
        pacer.started(t0);
        assert!(pacer.due(t0));
        assert_eq!(pacer.interval(), None);
    }

    #[cfg(feature = "window")]
    #[test]
    fn the_monitor_sets_the_display_rate() {
        let mut pacer = Pacer::new(TickRate::Display);
        pacer.set_monitor(Some(144_000));
        assert_eq!(pacer.interval(), Some(Duration::from_secs_f64(1.0 / 144.0)));
        // A fixed rate ignores the monitor.
        let mut fixed = Pacer::new(TickRate::Hz(50.0));
        fixed.set_monitor(Some(144_000));
        assert_eq!(fixed.interval(), Some(20 * MS));
    }

    #[cfg(feature = "window")]
    #[test]
    fn latency_runs_from_arrival_to_the_present_after_the_frame_that_saw_it() {
        let mut clock = InputClock::default();
        let t0 = Instant::now();
        clock.arrived(t0);
        clock.arrived(t0 + 4 * MS);
        clock.frame_ran();
        // Arrives after the frame: waits for the next one.
        clock.arrived(t0 + 6 * MS);
        assert_eq!(clock.shown(t0 + 10 * MS), Some(10 * MS));
        assert_eq!(clock.shown(t0 + 11 * MS), None, "nothing new was seen");
        clock.frame_ran();
        assert_eq!(clock.shown(t0 + 26 * MS), Some(20 * MS));
        let latency = clock.latency();
        assert_eq!(latency.count(), 3);
        assert_eq!(latency.p50(), Some(10 * MS));
        assert_eq!(latency.max(), Some(20 * MS));
    }

    #[test]
    fn percentiles_by_nearest_rank() {
        let latency = Latency::from_samples((1..=100).rev().map(|k| k * MS).collect());
        assert_eq!(latency.p50(), Some(50 * MS));
        assert_eq!(latency.p99(), Some(99 * MS));
        assert_eq!(latency.percentile(0.0), Some(MS));
        assert_eq!(latency.max(), Some(100 * MS));
        assert_eq!(Latency::default().p99(), None);
    }
}
