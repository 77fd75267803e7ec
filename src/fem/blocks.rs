//! A symmetric matrix of 3 x 3 blocks keyed by vertex pairs, with stable slots: the
//! fixed sparse pattern of the global stiffness. Elements hold the slots of their blocks, so
//! refreshing the values each step is a scatter, and a cut only acquires blocks for new
//! vertex pairs and releases those no element uses any more (thesis 3.20).

use nalgebra::Matrix3;
use rustc_hash::FxHashMap;

/// Upper-triangular block storage (block `(i, j)` with `i <= j`; the lower half is its
/// transpose), each block counted by the elements that use it.
#[derive(Clone, Debug, Default)]
pub struct SymmetricBlocks {
    index: FxHashMap<(u32, u32), u32>,
    keys: Vec<(u32, u32)>,
    values: Vec<Matrix3<f64>>,
    users: Vec<u32>,
    free: Vec<u32>,
}

impl SymmetricBlocks {
    /// The slot of block `(i, j)` (either order), made if missing, with one more user.
    pub fn acquire(&mut self, i: u32, j: u32) -> u32 {
        let key = (i.min(j), i.max(j));
        let slot = match self.index.get(&key) {
            Some(&s) => s,
            None => {
                let s = match self.free.pop() {
                    Some(s) => {
                        self.keys[s as usize] = key;
                        self.values[s as usize] = Matrix3::zeros();
                        s
                    }
                    None => {
                        self.keys.push(key);
                        self.values.push(Matrix3::zeros());
                        self.users.push(0);
                        (self.keys.len() - 1) as u32
                    }
                };
                self.index.insert(key, s);
                s
            }
        };
        self.users[slot as usize] += 1;
        slot
    }

    /// Reserve room for this many more blocks (`Err` when it cannot be had).
    pub fn reserve(&mut self, blocks: usize) -> Result<(), std::collections::TryReserveError> {
        self.index.try_reserve(blocks)?;
        self.keys.try_reserve(blocks)?;
        self.values.try_reserve(blocks)?;
        self.users.try_reserve(blocks)
    }

    /// One user fewer of `slot`; the block leaves the pattern when none is left.
    pub fn release(&mut self, slot: u32) {
        let s = slot as usize;
        // A slot this matrix never handed out, or one already free: nothing to release.
        if self.users.get(s).is_none_or(|&u| u == 0) {
            return;
        }
        self.users[s] -= 1;
        if self.users[s] == 0 {
            self.index.remove(&self.keys[s]);
            self.values[s] = Matrix3::zeros();
            self.free.push(slot);
        }
    }

    /// Add `block` (the `(i, j)` block as the element sees it) into `slot`, transposing
    /// when the element's order is the lower half.
    pub fn add(&mut self, slot: u32, i: u32, j: u32, block: &Matrix3<f64>) {
        let Some(v) = self.values.get_mut(slot as usize) else {
            return;
        };
        if i <= j {
            *v += block;
        } else {
            *v += block.transpose();
        }
    }

    /// Overwrite the value in `slot` (as stored: the `i <= j` orientation); nothing for a
    /// slot this matrix does not have.
    pub fn set(&mut self, slot: u32, block: &Matrix3<f64>) {
        if let Some(v) = self.values.get_mut(slot as usize) {
            *v = *block;
        }
    }

    /// Subtract what [`SymmetricBlocks::add`] added.
    pub fn subtract(&mut self, slot: u32, i: u32, j: u32, block: &Matrix3<f64>) {
        let Some(v) = self.values.get_mut(slot as usize) else {
            return;
        };
        if i <= j {
            *v -= block;
        } else {
            *v -= block.transpose();
        }
    }

    /// Zero every value, keeping the pattern.
    pub fn zero_values(&mut self) {
        self.values.fill(Matrix3::zeros());
    }

    /// The live blocks: `((i, j), value, slot)` with `i <= j`.
    pub fn iter(&self) -> impl Iterator<Item = ((u32, u32), &Matrix3<f64>, u32)> + '_ {
        self.index
            .values()
            .map(|&s| (self.keys[s as usize], &self.values[s as usize], s))
    }

    /// The live blocks in slot order: `((i, j), slot)` with `i <= j`. The same set as
    /// [`SymmetricBlocks::iter`], read straight down the slot table instead of through
    /// the hash index (the order the system's pattern build wants: no cache misses).
    pub fn slots(&self) -> impl Iterator<Item = ((u32, u32), u32)> + '_ {
        self.keys
            .iter()
            .zip(&self.users)
            .enumerate()
            .filter(|(_, (_, users))| **users > 0)
            .map(|(s, (&key, _))| (key, s as u32))
    }

    /// Entry `index % 9` (column-major) of the block in slot `index / 9` (zero for a slot
    /// this matrix does not have): the flat view the system's refill gathers from.
    #[inline]
    pub fn entry(&self, index: usize) -> f64 {
        self.values
            .get(index / 9)
            .map_or(0.0, |block| block[index % 9])
    }

    /// Slots handed out so far, live or free: every slot id is below this.
    pub(crate) fn slot_count(&self) -> usize {
        self.keys.len()
    }

    /// Live blocks in the pattern.
    pub fn len(&self) -> usize {
        self.index.len()
    }
}

#[cfg(test)]
mod tests {
    use crate::fem::assembly::Assembly;
    use crate::{Material, Mesh};

    /// An entry past the table reads zero: a reduced system built for another assembly
    /// gathers through this.
    #[test]
    fn an_entry_past_the_table_reads_zero() {
        let square = Mesh::grid(4, 4, 1.0, 1.0).unwrap();
        let assembly = Assembly::new(&square, &Material::default(), square.positions()).unwrap();
        let k = assembly.stiffness();
        assert_eq!(k.entry(usize::MAX), 0.0);
        assert_eq!(k.entry(9 * k.slot_count()), 0.0);
    }
}
