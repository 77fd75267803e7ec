//! Tables rebuilt after a cut are refilled in the memory of the ones they replace.
//!
//! The first step after a cut rebuilds the reduced system's pattern and redoes the direct
//! solver's analysis: a dozen tables of 0.1-4 MB. Allocated afresh, each first write to
//! them is a page fault whenever the allocator hands back memory the system had taken
//! away (glibc returns large freed blocks to it): on the 50 x 50 sheet a harness that
//! reloads the simulation before every cut found a third of that step's samples in page
//! faults, all in these tables (a scratch harness). Refilled in place, they
//! touch only pages they touched before.

/// Make `table` hold `len` copies of `value`, in its own memory when that is large
/// enough. When it is not, it grows with a quarter to spare: cuts add a few percent to
/// the system at a time, and growing exactly would move the table at every cut.
pub(crate) fn refill<T: Clone>(table: &mut Vec<T>, len: usize, value: T) {
    table.clear();
    if table.capacity() < len {
        table.reserve_exact(len + len / 4);
    }
    table.resize(len, value);
}

/// Make `table` `len` long, in its own memory when that is large enough, keeping what it
/// held (new items are `value`): for a table whose every item is overwritten before it
/// is read, where refilling it would be a pass for nothing.
pub(crate) fn resized<T: Clone>(table: &mut Vec<T>, len: usize, value: T) {
    table.truncate(len);
    if table.capacity() < len {
        table.reserve_exact(len + len / 4 - table.len());
    }
    table.resize(len, value);
}

/// Empty `table` for pushes of up to `len` items, in its own memory when that is large
/// enough (with a quarter to spare when not, as for [`refill`]).
pub(crate) fn emptied<T>(table: &mut Vec<T>, len: usize) {
    table.clear();
    if table.capacity() < len {
        table.reserve_exact(len + len / 4);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refilled_table_keeps_its_memory_when_it_fits() {
        let mut table = vec![7u32; 100];
        let at = table.as_ptr();
        refill(&mut table, 80, 1);
        assert_eq!(table, vec![1; 80]);
        assert_eq!(table.as_ptr(), at);
        refill(&mut table, 200, 2);
        assert_eq!(table, vec![2; 200]);
        assert!(table.capacity() >= 250);
        resized(&mut table, 120, 3);
        assert_eq!(table, vec![2; 120]);
        resized(&mut table, 240, 3);
        assert_eq!(table[..120], [2; 120]);
        assert_eq!(table[120..], [3; 120]);
        emptied(&mut table, 240);
        assert!(table.is_empty());
        assert!(table.capacity() >= 250);
    }
}
