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
        use rayon::prelude::*;
        let mut bands: Vec<(usize, &mut [T])> = data
            .chunks_mut(chunk)
            .enumerate()
            .map(|(k, band)| (k * rows_per_band, band))
            .collect();
        // A stable sort: with no estimate (all zero) the bands stay in order.
        bands.sort_by_cached_key(|&(row, _)| std::cmp::Reverse(cost(row)));
        bands
            .into_par_iter()
            .with_max_len(1)
            .for_each(|(row, band)| work(row, band));
    }
    #[cfg(not(feature = "parallel"))]
    {
        let _ = cost;
        for (k, band) in data.chunks_mut(chunk).enumerate() {
            work(k * rows_per_band, band);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
