//! Sorting ids and packed words by a radix sort where that pays, by a comparison sort
//! where the list is short.
//!
//! A radix sort's cost per call is its histograms, 256 counts per key byte zeroed and
//! scanned whatever the list's length: for the few dozen ids a short stretch of a
//! progressive cut sorts at a time, two thirds of the sorts' instructions were those
//! histograms' zeroing (callgrind over a 60-frame progressive cut). Long lists (a cut
//! made at once, a refinement's changed triangles) keep the radix sort.

/// Below this many items a comparison sort is the cheaper (a few instructions per item
/// and level against the histograms' fixed cost of a few thousand per key byte).
const RADIX_SORT_MIN_ITEMS: usize = 256;

/// Sort `items` by `key`, which must be the whole of each item's identity (an id's
/// number, a word packing every field compared): items with equal keys are then equal,
/// so the order is the same whichever sort runs, and deterministic.
pub(crate) fn sort_by_whole_key<T, K, F>(items: &mut [T], key: F)
where
    K: radsort::Key + Ord,
    F: FnMut(&T) -> K,
{
    if items.len() < RADIX_SORT_MIN_ITEMS {
        items.sort_unstable_by_key(key);
    } else {
        radsort::sort_by_key(items, key);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_and_long_lists_sort_alike() {
        for len in [
            0,
            1,
            7,
            RADIX_SORT_MIN_ITEMS - 1,
            RADIX_SORT_MIN_ITEMS,
            3000,
        ] {
            // A fixed scramble with repeats (each value up to a third of the length).
            let items: Vec<u64> = (0..len as u64)
                .map(|i| (i * 2_654_435_761) % (len as u64 / 3 + 1))
                .collect();
            let mut ours = items.clone();
            sort_by_whole_key(&mut ours, |&x| x);
            let mut expected = items;
            expected.sort_unstable();
            assert_eq!(ours, expected, "length {len}");
        }
    }
}
