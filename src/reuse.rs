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

/// A set of indices below a bound, kept between uses: inserting and asking cost O(1), and
/// clearing costs the members only, so a cut that touches a few hundred of a model's
/// vertices never pays for the model's size (a fresh table of flags would, to allocate
/// and zero it).
#[derive(Clone, Debug, Default)]
pub(crate) struct Marks {
    flags: Vec<bool>,
    members: Vec<usize>,
}

impl Marks {
    /// Empty the set, for indices below `bound` (the flags grow when it does).
    pub(crate) fn reset(&mut self, bound: usize) {
        for &i in &self.members {
            self.flags[i] = false;
        }
        self.members.clear();
        if self.flags.len() < bound {
            self.flags.resize(bound, false);
        }
    }

    /// Make the set hold indices below `bound` without growing, keeping its members; an
    /// `Err` when the memory cannot be had (the set is unchanged then).
    pub(crate) fn try_reserve(
        &mut self,
        bound: usize,
    ) -> std::result::Result<(), std::collections::TryReserveError> {
        let more = bound.saturating_sub(self.flags.len());
        self.flags.try_reserve_exact(more)?;
        self.flags.resize(self.flags.len().max(bound), false);
        Ok(())
    }

    /// Add `i` (below the last reset's bound); whether it was new.
    pub(crate) fn insert(&mut self, i: usize) -> bool {
        if self.flags[i] {
            return false;
        }
        self.flags[i] = true;
        self.members.push(i);
        true
    }

    /// Whether `i` is in the set (false for any index past the bound).
    pub(crate) fn contains(&self, i: usize) -> bool {
        self.flags.get(i).copied().unwrap_or(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_clear_their_members_only_and_answer_past_the_bound() {
        let mut marks = Marks::default();
        marks.reset(10);
        assert!(marks.insert(3) && marks.insert(7) && !marks.insert(3));
        assert!(marks.contains(3) && marks.contains(7) && !marks.contains(4));
        assert!(!marks.contains(1_000));
        marks.reset(20);
        assert!(!marks.contains(3) && !marks.contains(7));
        assert!(marks.insert(19) && marks.contains(19));
    }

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
