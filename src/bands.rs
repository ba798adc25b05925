//! Bands of rows: the rows of an image cut into consecutive bands that are worked on at once,
//! on every thread of rayon's pool with the `parallel` feature, one after another without.
//!
//! Work that writes each row from inputs that do not depend on the other rows (a phase's
//! samples, a resolve, a copy) gives the same bytes however the rows are cut, so the result
//! does not depend on the number of threads.

/// Bands hold at least this many pixels of work: below it a band costs more to hand out (a
/// wake-up of the pool's threads) than to do, and a small display or region is done in one
/// band on the calling thread.
const MIN_PIXELS: usize = 16 * 1024;

/// Bands are at most this many rows, so that a thread done early takes another band.
/// Each band of the egui rasterizer walks the frame's batches once, so bands are not made
/// smaller than they need to be (the README's thread table, from `peer --only threads`,
/// measures what this limit gives).
const MAX_ROWS: usize = 128;

/// The rows per band for `rows` rows of `row_pixels` pixels of work each: two bands a thread
/// of the current pool (rayon's global one, or the one a caller's `ThreadPool::install` runs
/// in), at most [`MAX_ROWS`] rows and at least [`MIN_PIXELS`] pixels each; all of them in one
/// band without the `parallel` feature or with one thread.
pub(crate) fn rows_per_band(rows: usize, row_pixels: usize) -> usize {
    let threads = threads();
    if threads <= 1 {
        return rows.max(1);
    }
    let least = MIN_PIXELS.div_ceil(row_pixels.max(1));
    rows.div_ceil(2 * threads).min(MAX_ROWS).max(least)
}

/// The threads work is spread over.
pub(crate) fn threads() -> usize {
    #[cfg(feature = "parallel")]
    {
        rayon::current_num_threads()
    }
    #[cfg(not(feature = "parallel"))]
    {
        1
    }
}

/// Calls `work(first_row, band)` for consecutive bands of `rows_per_band` rows of `data`, a
/// row being `row_len` elements: at once on the pool's threads with the `parallel` feature.
///
/// Each band is a job of its own that an idle thread can take. (Left to rayon's splitting,
/// 17 bands on 2 threads became 4 runs of about 4 bands; a run once started cannot be
/// taken, and egui's demo at 1920x1080 kept one thread busy 1.5 ms and the other 0.9.)
pub(crate) fn for_each_band<T: Send>(
    data: &mut [T],
    row_len: usize,
    rows_per_band: usize,
    work: impl Fn(usize, &mut [T]) + Sync,
) {
    for_each_band_costliest_first(data, row_len, rows_per_band, |_| 0, work);
}

/// [`for_each_band`], starting the bands that `cost(first_row)` estimates dearest first:
/// the cheap ones, done last, even out the threads' ends (longest-processing-time-first
/// scheduling). The order changes when a band is drawn, never what it holds.
pub(crate) fn for_each_band_costliest_first<T: Send>(
    data: &mut [T],
    row_len: usize,
    rows_per_band: usize,
    cost: impl Fn(usize) -> u64,
    work: impl Fn(usize, &mut [T]) + Sync,
) {
    let chunk = (row_len * rows_per_band).max(1);
    if data.len() <= chunk {
        work(0, data);
        return;
    }
    #[cfg(feature = "parallel")]
    {
        let bands: Vec<(usize, &mut [T])> = data
            .chunks_mut(chunk)
            .enumerate()
            .map(|(k, band)| (k * rows_per_band, band))
            .collect();
        for_each_costliest_first(bands, |&(row, _)| cost(row), |(row, band)| work(row, band));
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = cost;
        for (k, band) in data.chunks_mut(chunk).enumerate() {
            work(k * rows_per_band, band);
        }
    }
}

/// Calls `work` on each of `jobs` at once on the pool's threads, the ones `cost` estimates
/// dearest first (longest-processing-time-first: the cheap ones, done last, even out the
/// threads' ends).
///
/// Each job has a home thread, the same one every time for the same costs: the jobs are
/// dealt out dearest first, each to the thread with the least cost so far (with no
/// estimates, in consecutive runs). A thread does its own jobs first, then takes the cheapest
/// ones left of the others'. So work on the same rows or meshes tick after tick stays with
/// one core and its caches: on this machine a cache line written by one core takes about
/// 240 ns to reach the other.
#[cfg(feature = "parallel")]
pub(crate) fn for_each_costliest_first<T: Send>(
    jobs: Vec<T>,
    cost: impl Fn(&T) -> u64,
    work: impl Fn(T) + Sync + Send,
) {
    use std::sync::{Mutex, PoisonError};
    let threads = rayon::current_num_threads();
    if threads <= 1 || jobs.len() <= 1 {
        jobs.into_iter().for_each(work);
        return;
    }
    let costs: Vec<u64> = jobs.iter().map(&cost).collect();
    let count = jobs.len();
    let mut homes: Vec<Vec<usize>> = vec![Vec::new(); threads];
    if costs.iter().all(|&c| c == 0) {
        for j in 0..count {
            homes[j * threads / count].push(j);
        }
    } else {
        // A stable sort: equal estimates keep their order.
        let mut order: Vec<usize> = (0..count).collect();
        order.sort_by_key(|&j| std::cmp::Reverse(costs[j]));
        let mut load = vec![0u64; threads];
        for &j in &order {
            // The first of the least loaded threads.
            let (least, _) = load
                .iter()
                .enumerate()
                .min_by_key(|&(_, &l)| l)
                .expect("at least two threads");
            load[least] += costs[j];
            homes[least].push(j);
        }
    }
    let slots: Vec<Mutex<Option<T>>> = jobs.into_iter().map(|j| Mutex::new(Some(j))).collect();
    let run = |j: usize| {
        let job = slots[j]
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        if let Some(job) = job {
            work(job);
        }
    };
    rayon::scope(|scope| {
        for _ in 0..threads.min(count) {
            scope.spawn(|_| {
                let me = rayon::current_thread_index().unwrap_or(0) % threads;
                homes[me].iter().for_each(|&j| run(j));
                for other in (1..threads).map(|k| (me + k) % threads) {
                    homes[other].iter().rev().for_each(|&j| run(j));
                }
            });
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "parallel")]
    #[test]
    fn every_job_runs_once_on_any_pool_with_or_without_estimates() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        for threads in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for count in [0usize, 1, 2, 5, 17, 100] {
                for costly in [false, true] {
                    let runs: Vec<AtomicUsize> = (0..count).map(|_| AtomicUsize::new(0)).collect();
                    let cost = |&j: &usize| if costly { (j * 7919 % 13) as u64 } else { 0 };
                    pool.install(|| {
                        for_each_costliest_first((0..count).collect(), cost, |j| {
                            runs[j].fetch_add(1, Ordering::Relaxed);
                        })
                    });
                    let counts: Vec<usize> =
                        runs.iter().map(|r| r.load(Ordering::Relaxed)).collect();
                    assert_eq!(counts, vec![1; count], "{threads} threads, {count} jobs");
                }
            }
        }
    }

    #[test]
    fn every_row_is_in_one_band_with_its_own_number() {
        for rows in [1usize, 15, 16, 17, 100, 1081] {
            for per_band in [1usize, 16, 40, rows] {
                let mut data = vec![0usize; rows * 3];
                for_each_band(&mut data, 3, per_band, |first, band| {
                    for (k, v) in band.iter_mut().enumerate() {
                        *v += first * 3 + k + 1;
                    }
                });
                let want: Vec<usize> = (1..=rows * 3).collect();
                assert_eq!(data, want, "{rows} rows, {per_band} a band");
                // In any order of cost, each band still gets its own rows.
                let mut data = vec![0usize; rows * 3];
                let cost = |row: usize| (row * 7919 % 13) as u64;
                for_each_band_costliest_first(&mut data, 3, per_band, cost, |first, band| {
                    for (k, v) in band.iter_mut().enumerate() {
                        *v += first * 3 + k + 1;
                    }
                });
                assert_eq!(data, want, "{rows} rows, {per_band} a band, by cost");
            }
        }
    }
}
