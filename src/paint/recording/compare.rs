//! The comparison of two recordings' calls: an order-preserving matching of identical calls,
//! whose unmatched calls' bounds are the damage (the argument is in the parent module's
//! documentation).

use super::{Bounds, Signature};

/// What [`diff`] works with, kept from comparison to comparison: each side's calls that can
/// match, as `(fingerprint, index)` sorted, to find a call's next identical one.
#[derive(Debug, Default)]
pub(crate) struct DiffScratch {
    in_prev: Vec<(u64, u32)>,
    in_cur: Vec<(u64, u32)>,
}

/// Calls `damage` with the bounds of every call of `previous` and `current` that is not
/// matched by an identical call of the other, in an order-preserving matching (see the
/// module's documentation). Returns early with [`Bounds::Everywhere`] when one is.
pub(crate) fn diff(
    previous: &[Signature],
    current: &[Signature],
    scratch: &mut DiffScratch,
    mut damage: impl FnMut(Bounds),
) {
    let mut start = 0;
    while start < previous.len().min(current.len()) && previous[start].matches(&current[start]) {
        start += 1;
    }
    let (mut end_p, mut end_c) = (previous.len(), current.len());
    while end_p > start && end_c > start && previous[end_p - 1].matches(&current[end_c - 1]) {
        end_p -= 1;
        end_c -= 1;
    }
    let (prev, cur) = (&previous[start..end_p], &current[start..end_c]);
    if prev.is_empty() || cur.is_empty() {
        prev.iter().chain(cur).for_each(|s| damage(s.bounds));
        return;
    }
    let positions = |list: &[Signature], out: &mut Vec<(u64, u32)>| {
        out.clear();
        let seen = list.iter().enumerate().filter(|(_, s)| s.seen);
        out.extend(seen.map(|(i, s)| (s.key, i as u32)));
        // Unique pairs: the order does not depend on the sort.
        out.sort_unstable();
    };
    positions(prev, &mut scratch.in_prev);
    positions(cur, &mut scratch.in_cur);
    let (in_prev, in_cur) = (&scratch.in_prev[..], &scratch.in_cur[..]);
    // The distance from `from` to the next identical call in `list`, if any.
    let next = |map: &[(u64, u32)], list: &[Signature], s: &Signature, from: usize| {
        let first = map.partition_point(|&(k, i)| (k, i as usize) < (s.key, from));
        map[first..]
            .iter()
            .take_while(|&&(k, _)| k == s.key)
            .find(|&&(_, i)| list[i as usize].matches(s))
            .map(|&(_, i)| i as usize - from)
    };
    let (mut i, mut j) = (0, 0);
    while i < prev.len() && j < cur.len() {
        if prev[i].matches(&cur[j]) {
            i += 1;
            j += 1;
            continue;
        }
        // Skip whichever side reaches a match sooner: the calls skipped are unmatched.
        match (
            next(in_prev, prev, &cur[j], i),
            next(in_cur, cur, &prev[i], j),
        ) {
            (None, None) => {
                damage(prev[i].bounds);
                damage(cur[j].bounds);
                i += 1;
                j += 1;
            }
            (Some(dp), dc) if dc.is_none_or(|dc| dp <= dc) => {
                prev[i..i + dp].iter().for_each(|s| damage(s.bounds));
                i += dp;
            }
            (_, Some(dc)) => {
                cur[j..j + dc].iter().for_each(|s| damage(s.bounds));
                j += dc;
            }
            (Some(_), None) => unreachable!("the guard above takes it"),
        }
    }
    prev[i..]
        .iter()
        .chain(&cur[j..])
        .for_each(|s| damage(s.bounds));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sig(key: u64) -> Signature {
        Signature {
            key,
            seen: true,
            bounds: Bounds::Rect(
                tiny_skia::Rect::from_ltrb(key as f32, 0.0, key as f32 + 1.0, 1.0).unwrap(),
            ),
        }
    }

    fn damaged(prev: &[u64], cur: &[u64]) -> Vec<u64> {
        let (p, c): (Vec<_>, Vec<_>) = (
            prev.iter().map(|&k| sig(k)).collect(),
            cur.iter().map(|&k| sig(k)).collect(),
        );
        let mut out = Vec::new();
        diff(&p, &c, &mut DiffScratch::default(), |b| match b {
            Bounds::Rect(r) => out.push(r.left() as u64),
            other => panic!("{other:?}"),
        });
        out.sort();
        out
    }

    #[test]
    fn unmatched_calls_are_all_the_damage() {
        assert_eq!(damaged(&[1, 2, 3], &[1, 2, 3]), Vec::<u64>::new());
        // Changed in place: old and new.
        assert_eq!(damaged(&[1, 2, 3], &[1, 9, 3]), vec![2, 9]);
        // Added and removed in the middle: just that call.
        assert_eq!(damaged(&[1, 2, 3], &[1, 2, 7, 3]), vec![7]);
        assert_eq!(damaged(&[1, 2, 3, 4], &[1, 3, 4]), vec![2]);
        // Raised to the top, or sent to the bottom: only the one that moved in the order.
        assert_eq!(damaged(&[1, 2, 3, 4, 5], &[1, 3, 4, 5, 2]), vec![2, 2]);
        assert_eq!(damaged(&[1, 2, 3, 4, 5], &[5, 1, 2, 3, 4]), vec![5, 5]);
        // Everything replaced.
        assert_eq!(damaged(&[1, 2], &[3, 4, 5]), vec![1, 2, 3, 4, 5]);
        assert_eq!(damaged(&[], &[3]), vec![3]);
        // Duplicates keep their order.
        assert_eq!(damaged(&[1, 1, 2], &[1, 2, 1]), vec![1, 1]);
    }

    #[test]
    fn a_call_it_cannot_see_never_matches() {
        let mut unseen = sig(4);
        unseen.seen = false;
        let mut out = Vec::new();
        diff(
            &[sig(1), unseen, sig(3)],
            &[sig(1), unseen, sig(3)],
            &mut DiffScratch::default(),
            |b| out.push(b),
        );
        assert_eq!(out, vec![unseen.bounds, unseen.bounds]);
    }
}
