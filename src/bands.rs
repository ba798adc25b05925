//! Dispatch: the one place work is cut into jobs and handed to threads, on every thread of
//! rayon's pool with the `parallel` feature and one after another without.
//!
//! Three kinds of work, three calls:
//! - rows of an image, cut into bands ([`Cut`], [`run`]): a phase's samples, a resolve, a
//!   clear, a copy. Work that writes each row from inputs that do not depend on the other rows
//!   gives the same bytes however the rows are cut, so the result does not depend on the
//!   number of threads. Bands are dealt dearest first to home threads
//!   ([`for_each_costliest_first`]).
//! - independent jobs of known cost ([`for_each_costliest_first`]): the meshes of a frame.
//! - independent jobs of unknown cost that each need a scratch value
//!   ([`for_each_with_scratch`]): a shared painter's regions, taken by whichever thread is
//!   free.
//!
//! None of them allocates for a tick's worth of jobs: jobs are held on the stack and threads
//! started with `rayon::join`.

use std::ops::Range;

/// Bands of painting hold at least this many pixels of work: below it a band costs more to
/// hand out (a wake-up of the pool's threads, which then spin a while before they sleep
/// again: in a window that spinning was a quarter of the app's CPU) than to do, and a small
/// display or region is done in one band on the calling thread.
#[cfg_attr(not(feature = "egui"), allow(dead_code))]
const MIN_PIXELS: usize = 64 * 1024;

/// Bands of copying (resolve, present, clear) hold at least this many pixels: a pixel copied
/// costs a fraction of a nanosecond, a tenth of one painted.
const MIN_COPY_PIXELS: usize = 512 * 1024;

/// Bands are at most this many rows, so that a thread done early takes another band.
/// Each band of the egui rasterizer walks the frame's batches once, so bands are not made
/// smaller than they need to be (the threads benchmark, `peer --only threads`, measures what
/// this limit gives).
const MAX_ROWS: usize = 128;

/// The threads work is spread over: rayon's current pool (the global one, or the one a
/// caller's `ThreadPool::install` runs in); 1 without the `parallel` feature or inside
/// [`on_calling_thread`].
pub(crate) fn threads() -> usize {
    #[cfg(feature = "parallel")]
    {
        if CALLING_THREAD_ONLY.get() {
            1
        } else {
            rayon::current_num_threads()
        }
    }
    #[cfg(not(feature = "parallel"))]
    {
        1
    }
}

#[cfg(feature = "parallel")]
thread_local! {
    /// Set inside [`on_calling_thread`]: the thread hands no work to the pool.
    static CALLING_THREAD_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with every stage of frameless that it calls (painting, mesh preparation, clear,
/// resolve, present) done on the calling thread, whatever rayon's pool holds; the bytes are
/// the same as on the pool.
///
/// For short ticks in a paced window. Handing a tick's work to the pool wakes its threads,
/// which sleep between ticks 16 ms apart, and they spin a while before sleeping again: for a
/// tick of a few milliseconds that costs more CPU than it saves, and often saves no time
/// either. The window runner (`window::run`) does this for ticks whose last one was short
/// (see `WindowOptions::parallel`); a loop of your own can do the same.
///
/// ```
/// use frameless::{Compositor, Grid, Settings, Size};
///
/// let mut compositor = Compositor::new(Size::new(64, 64).unwrap(), Settings::new(Grid::new(2).unwrap()));
/// let report = frameless::on_calling_thread(|| compositor.tick(|target| target.clear([255, 0, 0, 255])));
/// assert_eq!(report.painted_pixels, 32 * 32);
/// ```
pub fn on_calling_thread<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(feature = "parallel")]
    {
        /// Puts the flag back as it was, also when `f` panics.
        struct Restore(bool);
        impl Drop for Restore {
            fn drop(&mut self) {
                CALLING_THREAD_ONLY.set(self.0);
            }
        }
        let _restore = Restore(CALLING_THREAD_ONLY.replace(true));
        f()
    }
    #[cfg(not(feature = "parallel"))]
    {
        f()
    }
}

/// How a run of rows is cut into bands: consecutive bands of `per_band` rows from
/// `rows.start` on (the last one shorter).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Cut {
    rows: Range<usize>,
    per_band: usize,
}

impl Cut {
    /// Bands for the current pool over `rows`, each row `row_pixels` pixels of work: two
    /// bands a thread, at most [`MAX_ROWS`] rows and at least [`MIN_PIXELS`] pixels each; all
    /// of them in one band on one thread.
    #[cfg_attr(not(feature = "egui"), allow(dead_code))]
    pub(crate) fn for_pool(rows: Range<usize>, row_pixels: usize) -> Cut {
        Cut::with_least(rows, row_pixels, MIN_PIXELS)
    }

    /// [`Cut::for_pool`] with every band whole runs of `align` rows counted from row 0 (the
    /// rows of one block of an `align x align` grid are never split).
    #[cfg_attr(not(feature = "egui"), allow(dead_code))]
    pub(crate) fn for_pool_aligned(rows: Range<usize>, row_pixels: usize, align: usize) -> Cut {
        Cut::aligned_with_least(rows, row_pixels, align, MIN_PIXELS)
    }

    /// [`Cut::for_pool`] for copying, whose bands hold at least [`MIN_COPY_PIXELS`].
    pub(crate) fn for_copy(rows: Range<usize>, row_pixels: usize) -> Cut {
        Cut::with_least(rows, row_pixels, MIN_COPY_PIXELS)
    }

    fn with_least(rows: Range<usize>, row_pixels: usize, least_pixels: usize) -> Cut {
        let count = rows.len();
        let threads = threads();
        let per_band = if threads <= 1 {
            count.max(1)
        } else {
            let least = least_pixels.div_ceil(row_pixels.max(1));
            count.div_ceil(2 * threads).min(MAX_ROWS).max(least)
        };
        Cut { rows, per_band }
    }

    /// [`Cut::for_copy`] with every band whole runs of `align` rows counted from row 0 (the
    /// rows of one block of an `align x align` grid are never split): the first band starts
    /// at the aligned row at or before `rows.start`.
    pub(crate) fn aligned(rows: Range<usize>, row_pixels: usize, align: usize) -> Cut {
        Cut::aligned_with_least(rows, row_pixels, align, MIN_COPY_PIXELS)
    }

    /// Bands of at least `least_pixels` (as [`with_least`](Cut::with_least) cuts them), each
    /// whole runs of `align` rows counted from row 0, the first starting at the aligned row at
    /// or before `rows.start`.
    fn aligned_with_least(
        rows: Range<usize>,
        row_pixels: usize,
        align: usize,
        least_pixels: usize,
    ) -> Cut {
        let align = align.max(1);
        let start = rows.start / align * align;
        let cut = Cut::with_least(start..rows.end.max(start), row_pixels, least_pixels);
        Cut {
            per_band: cut.per_band.next_multiple_of(align),
            ..cut
        }
    }

    /// One band a thread of the current pool, the rows shared out evenly: for work whose
    /// every band pays a fixed cost (a painter that walks its whole scene for each band).
    pub(crate) fn one_per_thread(rows: Range<usize>) -> Cut {
        let per_band = rows.len().div_ceil(threads()).max(1);
        Cut { rows, per_band }
    }

    /// The rows of each band, in order.
    pub(crate) fn bands(&self) -> impl Iterator<Item = Range<usize>> + '_ {
        let (end, per) = (self.rows.end, self.per_band);
        self.rows
            .clone()
            .step_by(per)
            .map(move |start| start..(start + per).min(end))
    }

    /// The rows each band holds (the last one may hold fewer).
    #[cfg_attr(not(feature = "egui"), allow(dead_code))]
    pub(crate) fn per_band(&self) -> usize {
        self.per_band
    }
}

/// Runs `work(rows, band)` over the bands of `cut`, `band` being those rows of `image` (a
/// row is `row_len` elements, `image` starts at row 0), at once on the pool's threads with
/// the dearest bands by `cost(rows)` first; returns the sum of what the calls return.
///
/// Each band is a job of its own that an idle thread can take. (Left to rayon's splitting,
/// 17 bands on 2 threads became 4 runs of about 4 bands; a run once started cannot be
/// taken, and egui's demo at 1920x1080 kept one thread busy 1.5 ms and the other 0.9.)
///
/// # Panics
/// If `image` holds fewer than `cut`'s rows.
pub(crate) fn run<T: Send>(
    image: &mut [T],
    row_len: usize,
    cut: &Cut,
    cost: impl Fn(&Range<usize>) -> u64,
    work: impl Fn(Range<usize>, &mut [T]) -> u64 + Sync,
) -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    if cut.rows.is_empty() {
        return 0;
    }
    let rows = &mut image[cut.rows.start * row_len..cut.rows.end * row_len];
    if cut.per_band >= cut.rows.len() {
        return work(cut.rows.clone(), rows);
    }
    let chunk = (row_len * cut.per_band).max(1);
    let sum = AtomicU64::new(0);
    for_each_costliest_first(
        cut.bands().zip(rows.chunks_mut(chunk)),
        |(rows, _)| cost(rows),
        |(rows, band)| {
            sum.fetch_add(work(rows, band), Ordering::Relaxed);
        },
    );
    sum.into_inner()
}

/// The cost estimate of work whose bands cost alike.
pub(crate) fn alike(_: &Range<usize>) -> u64 {
    0
}

/// Jobs, their costs and the order they are dealt in are held on the stack up to this many
/// (a tick's bands and a frame's meshes, as a rule), so that handing them out allocates
/// nothing; more spill to the heap.
#[cfg(feature = "parallel")]
const INLINE: usize = 64;

/// Calls `work` on each of `jobs` at once on the pool's threads, the ones `cost` estimates
/// dearest first (longest-processing-time-first: the cheap ones, done last, even out the
/// threads' ends); one after another, in order, on one thread.
///
/// Each job has a home thread, the same one every time for the same costs: the jobs are
/// dealt out dearest first, each to the thread with the least cost so far (with no
/// estimates, in consecutive runs). A thread does its own jobs first, then takes the cheapest
/// ones left of the others'. So work on the same rows or meshes tick after tick stays with
/// one core and its caches: on a 2-core VM a cache line written by one core took about
/// 240 ns to reach the other.
///
/// Nothing is allocated for up to [`INLINE`] jobs: they are held on the stack, and the
/// threads are started with `rayon::join` (a scope's `spawn` boxes each job).
pub(crate) fn for_each_costliest_first<T: Send>(
    jobs: impl IntoIterator<Item = T>,
    cost: impl Fn(&T) -> u64,
    work: impl Fn(T) + Sync + Send,
) {
    let threads = threads();
    if threads <= 1 {
        jobs.into_iter().for_each(work);
        return;
    }
    #[cfg(feature = "parallel")]
    {
        use smallvec::SmallVec;
        use std::sync::Mutex;
        let mut slots: SmallVec<[Mutex<Option<T>>; INLINE]> = SmallVec::new();
        let mut costs: SmallVec<[u64; INLINE]> = SmallVec::new();
        for job in jobs {
            costs.push(cost(&job));
            slots.push(Mutex::new(Some(job)));
        }
        if slots.len() <= 1 {
            slots
                .into_iter()
                .filter_map(|slot| slot.into_inner().unwrap_or_else(PoisonError::into_inner))
                .for_each(work);
            return;
        }
        let (order, starts) = deal(&costs, threads);
        run_at_home(&slots, &order, &starts, work);
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = cost;
        unreachable!("one thread without the parallel feature");
    }
}

#[cfg(feature = "parallel")]
use std::sync::PoisonError;

/// The order `threads` threads start the jobs in: the indices of thread `t`'s jobs are
/// `order[starts[t]..starts[t + 1]]`, dearest first. Each job is dealt, dearest first, to the
/// first of the least loaded threads; with no estimates (all zero), in consecutive runs.
#[cfg(feature = "parallel")]
fn deal(
    costs: &[u64],
    threads: usize,
) -> (
    smallvec::SmallVec<[u32; INLINE]>,
    smallvec::SmallVec<[u32; 17]>,
) {
    use smallvec::{SmallVec, smallvec};
    let count = costs.len();
    // The jobs in the order they are dealt, and each one's thread.
    let mut dealt: SmallVec<[u32; INLINE]> = (0..count as u32).collect();
    let mut home: SmallVec<[u32; INLINE]> = smallvec![0; count];
    if costs.iter().all(|&c| c == 0) {
        for (j, h) in home.iter_mut().enumerate() {
            *h = (j * threads / count) as u32;
        }
    } else {
        // Equal estimates keep their order (an unstable sort on a unique key sorts in place).
        dealt.sort_unstable_by_key(|&j| (std::cmp::Reverse(costs[j as usize]), j));
        let mut load: SmallVec<[u64; 16]> = smallvec![0; threads];
        for &j in &dealt {
            let (least, _) = load
                .iter()
                .enumerate()
                .min_by_key(|&(_, &l)| l)
                .expect("at least one thread");
            load[least] += costs[j as usize];
            home[j as usize] = least as u32;
        }
    }
    // Grouped by thread, each thread's in the order dealt.
    let mut starts: SmallVec<[u32; 17]> = smallvec![0; threads + 1];
    for &h in &home {
        starts[h as usize + 1] += 1;
    }
    for t in 0..threads {
        starts[t + 1] += starts[t];
    }
    let mut next = starts.clone();
    let mut order: SmallVec<[u32; INLINE]> = smallvec![0; count];
    for &j in &dealt {
        let h = home[j as usize] as usize;
        order[next[h] as usize] = j;
        next[h] += 1;
    }
    (order, starts)
}

/// Runs each job of `slots` once: every thread the jobs [`deal`] gave it first, then the
/// others' from their cheap end.
#[cfg(feature = "parallel")]
fn run_at_home<T: Send>(
    slots: &[std::sync::Mutex<Option<T>>],
    order: &[u32],
    starts: &[u32],
    work: impl Fn(T) + Sync + Send,
) {
    let threads = starts.len() - 1;
    let home = |t: usize| &order[starts[t] as usize..starts[t + 1] as usize];
    let run = |j: u32| {
        let job = slots[j as usize]
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        if let Some(job) = job {
            work(job);
        }
    };
    spread(threads.min(slots.len()), &|| {
        let me = rayon::current_thread_index().unwrap_or(0) % threads;
        home(me).iter().for_each(|&j| run(j));
        for other in (1..threads).map(|k| (me + k) % threads) {
            home(other).iter().rev().for_each(|&j| run(j));
        }
    });
}

/// Runs `worker` `count` times at once on the pool's threads, by halves with `rayon::join`,
/// which keeps its jobs on the stack.
#[cfg(feature = "parallel")]
fn spread(count: usize, worker: &(impl Fn() + Sync)) {
    if count <= 1 {
        worker();
        return;
    }
    let half = count / 2;
    rayon::join(|| spread(half, worker), || spread(count - half, worker));
}

/// `work(job, scratch)` for each of `jobs`, at once on the pool's threads, each job taken by
/// whichever thread is free, in order. Each running job has a scratch value of its own, taken
/// from `spare` (made by `make` when none is left) and put back after, so that `spare` keeps
/// as many as ever ran at once. Nothing is allocated for up to [`INLINE`] jobs once `spare`
/// holds enough.
///
/// For jobs whose cost is not known beforehand (a shared painter's regions: what a region
/// costs depends on the content that reaches it). Handing each thread an equal share left
/// one thread painting the costly ones alone (the last rows of a display are often a narrow
/// remainder).
pub(crate) fn for_each_with_scratch<J: Send, S: Send>(
    jobs: impl IntoIterator<Item = J>,
    spare: &mut Vec<S>,
    make: impl Fn() -> S + Sync,
    work: impl Fn(J, &mut S) + Sync,
) {
    #[cfg(feature = "parallel")]
    if threads() > 1 {
        use smallvec::SmallVec;
        use std::sync::Mutex;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let slots: SmallVec<[Mutex<Option<J>>; INLINE]> =
            jobs.into_iter().map(|j| Mutex::new(Some(j))).collect();
        // Room for every thread's scratch, so that putting one back never allocates.
        spare.reserve(threads().min(slots.len()));
        let pool = Mutex::new(std::mem::take(spare));
        let next = AtomicUsize::new(0);
        spread(threads().min(slots.len()), &|| {
            let mut scratch = None;
            loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                let Some(slot) = slots.get(j) else { break };
                let Some(job) = slot.lock().unwrap_or_else(PoisonError::into_inner).take() else {
                    continue;
                };
                let scratch = scratch.get_or_insert_with(|| {
                    let taken = pool.lock().unwrap_or_else(PoisonError::into_inner).pop();
                    taken.unwrap_or_else(&make)
                });
                work(job, scratch);
            }
            if let Some(scratch) = scratch {
                pool.lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .push(scratch);
            }
        });
        *spare = pool.into_inner().unwrap_or_else(PoisonError::into_inner);
        return;
    }
    let mut scratch = spare.pop().unwrap_or_else(&make);
    jobs.into_iter().for_each(|job| work(job, &mut scratch));
    spare.push(scratch);
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Runs `f` in a pool of each size (once on the calling thread without `parallel`).
    fn in_pools(f: impl Fn(usize) + Sync + Send) {
        #[cfg(feature = "parallel")]
        for threads in [1, 2, 3, 8] {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| f(threads));
        }
        #[cfg(not(feature = "parallel"))]
        f(1);
    }

    #[test]
    fn every_job_runs_once_on_any_pool_with_or_without_estimates() {
        in_pools(|threads| {
            for count in [0usize, 1, 2, 5, 17, 100] {
                for costly in [false, true] {
                    let runs: Vec<AtomicUsize> = (0..count).map(|_| AtomicUsize::new(0)).collect();
                    let cost = |&j: &usize| if costly { (j * 7919 % 13) as u64 } else { 0 };
                    for_each_costliest_first(0..count, cost, |j| {
                        runs[j].fetch_add(1, Ordering::Relaxed);
                    });
                    let counts: Vec<usize> =
                        runs.iter().map(|r| r.load(Ordering::Relaxed)).collect();
                    assert_eq!(counts, vec![1; count], "{threads} threads, {count} jobs");
                }
            }
        });
    }

    #[test]
    fn every_row_is_in_one_band_with_its_own_number() {
        in_pools(|threads| {
            for rows in [1usize, 15, 16, 17, 100, 1081] {
                for start in [0usize, 1, 7] {
                    for align in [1usize, 2, 3, 4] {
                        let range = start.min(rows)..rows;
                        let cut = Cut::aligned(range.clone(), 3, align);
                        let first = cut.bands().next().map_or(range.start, |b| b.start);
                        assert!(first.is_multiple_of(align), "bands start on whole blocks");
                        assert!(cut.per_band().is_multiple_of(align));
                        for costly in [false, true] {
                            let mut data = vec![0usize; rows * 3];
                            let cost = |r: &Range<usize>| (r.start * 7919 % 13) as u64;
                            let sum = run(
                                &mut data,
                                3,
                                &cut,
                                |r| if costly { cost(r) } else { 0 },
                                |rows, band| {
                                    assert_eq!(band.len(), rows.len() * 3);
                                    for (k, v) in band.iter_mut().enumerate() {
                                        *v += rows.start * 3 + k + 1;
                                    }
                                    rows.len() as u64
                                },
                            );
                            let want: Vec<usize> = (0..rows * 3)
                                .map(|k| if k / 3 >= first { k + 1 } else { 0 })
                                .collect();
                            assert_eq!(data, want, "{threads} threads, {rows} rows from {start}");
                            assert_eq!(sum as usize, rows - first);
                        }
                    }
                }
            }
        });
    }

    #[test]
    fn one_band_a_thread_covers_the_rows_in_order() {
        in_pools(|threads| {
            for rows in [0usize, 1, 2, 3, 1080] {
                let cut = Cut::one_per_thread(5..5 + rows);
                let bands: Vec<Range<usize>> = cut.bands().collect();
                assert!(bands.len() <= threads.max(1));
                let joined: Vec<usize> = bands.into_iter().flatten().collect();
                assert_eq!(joined, (5..5 + rows).collect::<Vec<_>>());
            }
        });
    }

    #[test]
    fn scratch_jobs_each_run_once_and_keep_their_scratch() {
        in_pools(|threads| {
            let mut spare: Vec<Vec<u8>> = Vec::new();
            let made = AtomicUsize::new(0);
            for _ in 0..3 {
                let mut out = vec![0usize; 20];
                for_each_with_scratch(
                    out.iter_mut().enumerate(),
                    &mut spare,
                    || {
                        made.fetch_add(1, Ordering::Relaxed);
                        Vec::new()
                    },
                    |(j, out), scratch| {
                        scratch.push(1);
                        *out += j * 2;
                    },
                );
                assert_eq!(out, (0..20).map(|j| j * 2).collect::<Vec<_>>());
            }
            // Scratch values are made only when none is spare: at most one a running job.
            assert!(made.load(Ordering::Relaxed) <= threads.max(1));
            assert_eq!(spare.iter().map(Vec::len).sum::<usize>(), 60);
        });
    }
}
