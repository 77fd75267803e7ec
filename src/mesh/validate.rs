//! Validating an index replacement before it touches the tables: each parent listed once,
//! its children tiling it, and no edge afterwards traversed twice in one direction (a
//! third triangle on an edge always repeats a direction, so this also keeps every edge
//! to two triangles).
//!
//! Only the children's edges are counted, each with the untouched triangles on it:
//! counting every directed edge around the children in two hash maps (2,600 of them for
//! the punch of docs/performance.md) was 0.10 ms of that cut's 1.45 ms in a scratch
//! harness. The children's own directed edges go into one set (about 900 for the punch;
//! sorting them instead was 1.6% of the punch's instructions, callgrind); only a
//! replacement that fails runs the sorted form, which names the first offender.

use rustc_hash::FxHashSet;

use super::{Mesh, TriangleId, VertexId};
use crate::{Error, Result};

/// Relative tolerance for children tiling their parent's area.
const TILING_TOLERANCE: f64 = 1e-9;

/// Rounding allowed in each child's doubled area, in units of [`rounding_scale`]: its
/// edge vectors are differences of coordinates, each rounded to the coordinates' size,
/// so a small triangle far from the origin, or a sliver, knows its area to far fewer
/// digits than its own size suggests (a triangle 3e-7 across on a sphere of radius 0.5,
/// made by refinement beside a vertex, missed the relative tolerance by rounding alone).
const TILING_ROUNDING: f64 = 64.0 * f64::EPSILON;

/// Child `name`'s edge from `a` to `b` as one sortable word: the pair of its ends,
/// smaller first, in the high half (so the entries of one edge sort together), whether it
/// runs from the larger end to the smaller, and the child. One integer compares faster
/// than a tuple (the sort was most of this check).
fn edge_key(a: VertexId, b: VertexId, name: u32) -> u128 {
    let (lo, hi) = (a.0.min(b.0) as u128, a.0.max(b.0) as u128);
    (lo << 96) | (hi << 64) | (u128::from(a.0 > b.0) << 32) | name as u128
}

impl Mesh {
    /// Check a replacement for [`Mesh::replace_triangles`] without changing anything.
    pub(super) fn validate_replacements<C: AsRef<[[VertexId; 3]]>>(
        &self,
        replacements: &[(TriangleId, C)],
    ) -> Result<()> {
        let mut replaced: Vec<TriangleId> = Vec::with_capacity(replacements.len());
        for (t, _) in replacements {
            self.check_triangle(*t)?;
            replaced.push(*t);
        }
        replaced.sort_unstable();
        if let Some(w) = replaced.windows(2).find(|w| w[0] == w[1]) {
            return Err(Error::edit(
                format!("triangle {}", w[0]),
                "replaced twice in one edit",
            ));
        }
        let mut new_count = self.triangles.len();
        for (t, children) in replacements {
            let children = children.as_ref();
            if children.is_empty() {
                return Err(Error::edit(format!("triangle {t}"), "no children given"));
            }
            new_count += children.len() - 1;
            self.check_tiling(*t, children)?;
        }
        if new_count >= (u32::MAX - 1) as usize {
            return Err(Error::edit("triangle table", "would overflow u32 ids"));
        }
        self.check_edge_counts(replacements, &replaced)
    }

    /// The children of `t` use valid, distinct vertices, each counter-clockwise about the
    /// parent's normal with positive area, their areas summing to the parent's.
    fn check_tiling(&self, t: TriangleId, children: &[[VertexId; 3]]) -> Result<()> {
        let parent_normal = self.normal_vector(self.corners_of(t));
        let parent_area = parent_normal.norm();
        let mut area_sum = 0.0;
        let mut rounding = TILING_ROUNDING * rounding_scale(&self.corners_of(t));
        for (k, child) in children.iter().enumerate() {
            let item = || format!("triangle {t} child {k}");
            for &v in child {
                self.check_vertex(v)?;
            }
            if child[0] == child[1] || child[1] == child[2] || child[0] == child[2] {
                return Err(Error::edit(item(), "repeats a vertex"));
            }
            let n = self.normal_vector(child.map(|v| self.positions[v.index()]));
            if !(n.dot(&parent_normal) > 0.0) {
                return Err(Error::edit(
                    item(),
                    "zero area or clockwise about its parent's normal",
                ));
            }
            let corners = child.map(|v| self.positions[v.index()]);
            if super::quality::is_flat(n.norm(), &corners) {
                return Err(Error::edit(item(), "would be flat (no height to speak of)"));
            }
            area_sum += n.norm();
            rounding += TILING_ROUNDING * rounding_scale(&corners);
        }
        if !((area_sum - parent_area).abs() <= TILING_TOLERANCE * parent_area + rounding) {
            return Err(Error::edit(
                format!("triangle {t}"),
                format!(
                    "children's area {} differs from the parent's {}",
                    area_sum / 2.0,
                    parent_area / 2.0
                ),
            ));
        }
        Ok(())
    }

    /// The directed edges after the edit appear once each, and each undirected edge at
    /// most twice. Only an edge of a child can break this (the untouched triangles are
    /// the mesh's own, which keeps it): the children's edges are sorted, and each is
    /// counted with the untouched triangles on it, found in the star of one of its ends.
    /// `replaced` is sorted.
    pub(super) fn check_edge_counts<C: AsRef<[[VertexId; 3]]>>(
        &self,
        replacements: &[(TriangleId, C)],
        replaced: &[TriangleId],
    ) -> Result<()> {
        if self.edge_counts_hold(replacements, replaced) {
            return Ok(());
        }
        self.edge_count_error(replacements, replaced)
    }

    /// The same property as [`Mesh::edge_count_error`] checks, without sorting: each
    /// child's directed edge entered in a set once, and counted with the untouched
    /// triangles on it, found in the star of its first end. Only when it fails does the
    /// sorted check run, to name the same offender as before.
    pub(super) fn edge_counts_hold<C: AsRef<[[VertexId; 3]]>>(
        &self,
        replacements: &[(TriangleId, C)],
        replaced: &[TriangleId],
    ) -> bool {
        let n = replacements.iter().map(|(_, c)| 3 * c.as_ref().len()).sum();
        let mut seen: FxHashSet<u64> = FxHashSet::with_capacity_and_hasher(n, Default::default());
        for (_, children) in replacements {
            for child in children.as_ref() {
                for i in 0..3 {
                    let (a, b) = (child[i], child[(i + 1) % 3]);
                    if !seen.insert((u64::from(a.0) << 32) | u64::from(b.0)) {
                        return false;
                    }
                    // The untouched triangles on the edge: none may run a -> b, and at
                    // most one b -> a.
                    let mut reverse = 0;
                    for &s in &self.stars[a.index()] {
                        let v = self.triangles[s.index()].vertices;
                        let Some(k) = v.iter().position(|&w| w == b) else {
                            continue;
                        };
                        if replaced.binary_search(&s).is_ok() {
                            continue;
                        }
                        // Corner k is `b`: the triangle runs b -> a when a follows it.
                        if v[(k + 1) % 3] == a {
                            reverse += 1;
                            if reverse > 1 {
                                return false;
                            }
                        } else {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    /// The sorted form of the check, naming the first offending child and edge.
    pub(super) fn edge_count_error<C: AsRef<[[VertexId; 3]]>>(
        &self,
        replacements: &[(TriangleId, C)],
        replaced: &[TriangleId],
    ) -> Result<()> {
        let mut names: Vec<(TriangleId, usize)> = Vec::new();
        let mut edges: Vec<u128> = Vec::new();
        for (t, children) in replacements {
            for (k, child) in children.as_ref().iter().enumerate() {
                let name = names.len() as u32;
                names.push((*t, k));
                for i in 0..3 {
                    edges.push(edge_key(child[i], child[(i + 1) % 3], name));
                }
            }
        }
        edges.sort_unstable();
        for run in edges.chunk_by(|x, y| x >> 64 == y >> 64) {
            let (lo, hi) = (
                VertexId((run[0] >> 96) as u32),
                VertexId((run[0] >> 64) as u32),
            );
            // Triangles on the edge each way: the children's, then the untouched ones'.
            let mut ways = [0usize; 2];
            for &key in run {
                ways[((key >> 32) & 1) as usize] += 1;
            }
            for &s in &self.stars[lo.index()] {
                let v = self.triangles[s.index()].vertices;
                if let Some(i) = v.iter().position(|&w| w == hi)
                    && replaced.binary_search(&s).is_err()
                {
                    // Corner i is `hi`: the triangle runs hi -> lo when lo follows it.
                    ways[usize::from(v[(i + 1) % 3] == lo)] += 1;
                }
            }
            // Two ways: a third triangle on the edge repeats one of them.
            for (way, (a, b)) in [(0, (lo, hi)), (1, (hi, lo))] {
                if ways[way] > 1 {
                    let (t, k) = names[run[0] as u32 as usize];
                    return Err(Error::edit(
                        format!("triangle {t} child {k}"),
                        format!("edge ({a}, {b}) would be traversed twice in one direction"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The size of the rounding in a triangle's doubled area: its longest edge times that
/// edge plus its farthest corner's distance from the origin.
fn rounding_scale(c: &[nalgebra::Point3<f64>; 3]) -> f64 {
    let longest = [(c[1] - c[0]), (c[2] - c[1]), (c[0] - c[2])]
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max);
    let farthest = c.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
    longest * (longest + farthest)
}
