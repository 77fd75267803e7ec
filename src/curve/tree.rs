//! A box hierarchy over a path's segments, in their order along it: which segments can
//! meet an edge, found by a walk that skips every stretch of the path whose box misses
//! the edge (logarithmic in the path's length for an edge near one stretch of it).
//!
//! Every crossing test of an edge with a path looked at each segment's box in turn; a
//! polyline drawn with many points (the thesis's flower has 72) made the crossing tests
//! the largest part of a cut (31% of the flower's instructions, mostly that loop; the
//! tree took 16% off the cut), and one of a thousand points would cost a thousand box
//! tests per edge. The segments of a path follow each
//! other, so ranges of consecutive segments have tight boxes: a balanced tree over index
//! ranges, walked left first, yields the candidates in increasing order, the order the
//! crossings were always reported in.

use std::ops::Range;

use nalgebra::Point2;

use super::segment::Aabb;

/// At most this many segments share a leaf: below it one box test per segment costs no
/// more than walking further down.
const LEAF: usize = 4;

/// One node: the box of segments `lo..hi`, and where the walk goes when it skips the
/// node's subtree (the next node in preorder after it).
#[derive(Copy, Clone, Debug, PartialEq)]
struct Node {
    bbox: Aabb,
    lo: u32,
    hi: u32,
    skip: u32,
}

/// The nodes in preorder: each node's children follow it, the left one first, so the
/// walk is a loop over the array that jumps past a subtree whose box misses the query
/// (no recursion and no stack: a recursive walk took 8% of a flower's cut). A
/// range of at most [`LEAF`] segments is a leaf.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SegmentTree {
    nodes: Vec<Node>,
    len: usize,
}

/// A box no other box overlaps (its minimum above its maximum).
fn empty() -> Aabb {
    Aabb {
        min: Point2::new(f64::INFINITY, f64::INFINITY),
        max: Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    }
}

fn union(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb {
        min: a.min.inf(&b.min),
        max: a.max.sup(&b.max),
    }
}

impl SegmentTree {
    /// The tree over the segments' boxes, `boxes[i]` holding everything of segment `i`
    /// that a crossing test looks at (a node's box holds its segments' boxes). Nodes
    /// hold `u32` indices: a path of more segments (more than memory holds) is one leaf.
    pub(crate) fn new(boxes: &[Aabb]) -> SegmentTree {
        let len = boxes.len();
        let mut tree = SegmentTree {
            nodes: Vec::new(),
            len,
        };
        if len > LEAF && u32::try_from(len).is_ok() {
            tree.nodes.reserve(2 * len.div_ceil(LEAF));
            tree.push(0..len, boxes);
        }
        tree
    }

    /// A tree of one leaf over `len` segments, whatever their number: every query
    /// gets them all (the reference the tree's answers are compared with).
    #[cfg(test)]
    pub(crate) fn one_leaf(len: usize) -> SegmentTree {
        SegmentTree {
            nodes: Vec::new(),
            len,
        }
    }

    /// Append the subtree over `boxes[range]` in preorder; its box.
    fn push(&mut self, range: Range<usize>, boxes: &[Aabb]) -> Aabb {
        let at = self.nodes.len();
        self.nodes.push(Node {
            bbox: empty(),
            lo: range.start as u32,
            hi: range.end as u32,
            skip: 0,
        });
        let bbox = if range.len() <= LEAF {
            boxes[range].iter().fold(empty(), |u, b| union(&u, b))
        } else {
            let mid = range.start + range.len() / 2;
            let left = self.push(range.start..mid, boxes);
            let right = self.push(mid..range.end, boxes);
            union(&left, &right)
        };
        self.nodes[at].bbox = bbox;
        self.nodes[at].skip = self.nodes.len() as u32;
        bbox
    }

    /// The segments from the first to the last leaf whose box, and whose ancestors'
    /// boxes, overlap `query` (all of them when the path is one leaf): one range of
    /// indices holding every segment whose own box overlaps it (and the segments
    /// between, which the caller's own cull tests as before). One range, not a list: a
    /// list's iteration took a circle's crossing tests 2% more instructions. A query near
    /// two far parts of the path gets the stretch between them: no worse than testing
    /// every segment.
    pub(crate) fn near(&self, query: &Aabb) -> Range<usize> {
        // A path of a few segments (a circle's four arcs) is one leaf: the caller's cull
        // tests each of them, as it always did.
        if self.nodes.is_empty() {
            return 0..self.len;
        }
        let (mut first, mut last) = (usize::MAX, 0);
        let mut i = 0;
        while let Some(node) = self.nodes.get(i) {
            if !node.bbox.overlaps(query) {
                i = node.skip as usize;
                continue;
            }
            if (node.hi - node.lo) as usize <= LEAF {
                first = first.min(node.lo as usize);
                last = node.hi as usize;
                i = node.skip as usize;
            } else {
                i += 1;
            }
        }
        if first < last { first..last } else { 0..0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn aabb(x0: f64, y0: f64, x1: f64, y1: f64) -> Aabb {
        Aabb {
            min: Point2::new(x0.min(x1), y0.min(y1)),
            max: Point2::new(x0.max(x1), y0.max(y1)),
        }
    }

    proptest! {
        /// The tree's range lies within the path and holds every segment whose box
        /// overlaps the query (random boxes, not a path's: the tree assumes nothing of
        /// their layout).
        #[test]
        fn the_range_holds_every_overlapping_segment(
            raw in prop::collection::vec((-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64,
                -10.0..10.0f64), 1..200),
            q in (-12.0..12.0f64, -12.0..12.0f64, -12.0..12.0f64, -12.0..12.0f64),
        ) {
            let boxes: Vec<Aabb> = raw.iter().map(|&(a, b, c, d)| aabb(a, b, c, d)).collect();
            let query = aabb(q.0, q.1, q.2, q.3);
            let range = SegmentTree::new(&boxes).near(&query);
            prop_assert!(range.end <= boxes.len());
            for (i, b) in boxes.iter().enumerate() {
                if b.overlaps(&query) {
                    prop_assert!(range.contains(&i), "segment {i} missed by {range:?}");
                }
            }
        }
    }

    #[test]
    fn a_long_path_far_from_the_query_visits_nothing() {
        let boxes: Vec<Aabb> = (0..1000)
            .map(|i| aabb(i as f64, 0.0, i as f64 + 1.0, 1.0))
            .collect();
        let tree = SegmentTree::new(&boxes);
        let seen: Vec<usize> = tree.near(&aabb(500.2, 0.2, 500.4, 0.4)).collect();
        // Only the leaf holding segment 500 is visited.
        assert!(seen.contains(&500) && seen.len() <= LEAF, "{seen:?}");
        assert!(tree.near(&aabb(0.0, 5.0, 1000.0, 6.0)).is_empty());
    }
}
