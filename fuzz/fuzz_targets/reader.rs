//! Reading a fuzz input as a sequence of calls: bytes, numbers, points, vectors and ids.
//! Shared by the call decoders of the `simulation`, `frames`, `mesh_edits` and `solvers`
//! targets (and, through them, by the replay tests).

use nalgebra::{Point2, Vector3};

/// The input still to read.
pub struct Reader<'a> {
    data: &'a [u8],
}

impl<'a> Reader<'a> {
    /// Read `data` from its start.
    pub fn new(data: &'a [u8]) -> Reader<'a> {
        Reader { data }
    }

    /// The next byte, if any.
    pub fn byte(&mut self) -> Option<u8> {
        let (&b, rest) = self.data.split_first()?;
        self.data = rest;
        Some(b)
    }

    /// A number: mostly from [-0.5, 1.5] in steps of 1/112 (a tag byte below 224), so
    /// the fuzzer reaches the sheet easily, otherwise any f64 bits.
    pub fn num(&mut self) -> Option<f64> {
        let tag = self.byte()?;
        if tag < 224 {
            return Some(tag as f64 / 112.0 - 0.5);
        }
        let bytes: [u8; 8] = self.data.get(..8)?.try_into().ok()?;
        self.data = &self.data[8..];
        Some(f64::from_le_bytes(bytes))
    }

    /// A point of the sheet's plane: two numbers.
    pub fn point(&mut self) -> Option<Point2<f64>> {
        Some(Point2::new(self.num()?, self.num()?))
    }

    /// A 3D vector: three numbers.
    pub fn vector(&mut self) -> Option<Vector3<f64>> {
        Some(Vector3::new(self.num()?, self.num()?, self.num()?))
    }

    /// An id, mostly within `count`, sometimes just past it or far out.
    pub fn id(&mut self, count: usize) -> Option<u32> {
        let b = self.byte()?;
        Some(match b {
            255 => u32::MAX,
            254 => count as u32,
            _ => (b as usize % count.max(1)) as u32,
        })
    }
}
