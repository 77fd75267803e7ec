//! The conformity check: what every edit must preserve, verified from scratch.
//!
//! It rebuilds edges and stars from the triangle table alone and compares them with the
//! stored tables, then looks for geometric defects: degenerate and duplicate triangles and
//! hanging nodes (a vertex lying inside an edge it does not end). Both sides of a crack
//! carry their own copies of the crack's vertices, at the ends of the crack's edges, so a
//! correctly opened crack passes.

use std::collections::{HashMap, HashSet};

use nalgebra::Point3;

use super::{Mesh, NO_TRIANGLE, TriangleId, VertexId};
use crate::error::Defect;
use crate::geometry::{opposite_signs, orient2d};
use crate::{Error, Result};

/// A vertex within this fraction of an edge's length from the edge's interior is a
/// hanging node on it.
const HANGING_TOLERANCE: f64 = 1e-9;

impl Mesh {
    /// Check that the mesh is conformal and its tables consistent; the error names the
    /// first element that fails.
    pub fn check_conformity(&self) -> Result<()> {
        self.find_defect()
            .map_or(Ok(()), |d| Err(Error::NotConformal(d)))
    }

    /// Whether [`Mesh::check_conformity`] passes.
    pub fn is_conformal(&self) -> bool {
        self.find_defect().is_none()
    }

    fn find_defect(&self) -> Option<Defect> {
        self.triangle_defect()
            .or_else(|| self.edge_defect())
            .or_else(|| self.star_defect())
            .or_else(|| self.hanging_node())
    }

    fn triangle_defect(&self) -> Option<Defect> {
        let n = self.positions.len();
        let mut seen: HashMap<[u32; 3], u32> = HashMap::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            let v = tri.vertices.map(|v| v.0);
            let degenerate = v.iter().any(|&x| x as usize >= n)
                || v[0] == v[1]
                || v[1] == v[2]
                || v[0] == v[2]
                || !(self.area_of(TriangleId::from_index(t)) > 0.0);
            if degenerate {
                return Some(Defect::DegenerateTriangle { triangle: t as u32 });
            }
            if self.is_flat_corners(self.corners_of(TriangleId::from_index(t))) {
                return Some(Defect::FlatTriangle { triangle: t as u32 });
            }
            let mut key = v;
            key.sort_unstable();
            if let Some(&first) = seen.get(&key) {
                return Some(Defect::DuplicateTriangle {
                    first,
                    second: t as u32,
                });
            }
            seen.insert(key, t as u32);
        }
        None
    }

    fn edge_defect(&self) -> Option<Defect> {
        let table = |reason: String| Some(Defect::EdgeTable { reason });
        // Undirected edge -> (triangle, traversed from smaller to larger id).
        let mut uses: HashMap<(u32, u32), Vec<(u32, bool)>> = HashMap::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (tri.vertices[i].0, tri.vertices[(i + 1) % 3].0);
                let list = uses.entry((a.min(b), a.max(b))).or_default();
                list.push((t as u32, a < b));
                if list.len() > 2 {
                    return Some(Defect::NonManifoldEdge {
                        a: a.min(b),
                        b: a.max(b),
                    });
                }
                if list.len() == 2 && list[0].1 == list[1].1 {
                    return Some(Defect::OrientationMismatch {
                        a: a.min(b),
                        b: a.max(b),
                        first: list[0].0,
                        second: list[1].0,
                    });
                }
            }
        }
        if uses.len() != self.edges.len() {
            return table(format!(
                "{} edges stored, the triangles have {}",
                self.edges.len(),
                uses.len()
            ));
        }
        let mut stored = HashSet::new();
        for (e, edge) in self.edges.iter().enumerate() {
            let [a, b] = edge.vertices.map(|v| v.0);
            if a >= b || !stored.insert((a, b)) {
                return table(format!("edge {e} ({a}, {b}) is unordered or stored twice"));
            }
            let Some(list) = uses.get(&(a, b)) else {
                return table(format!("edge {e} ({a}, {b}) belongs to no triangle"));
            };
            let mut expected: Vec<u32> = list.iter().map(|u| u.0).collect();
            let mut actual: Vec<u32> = edge
                .triangles
                .iter()
                .copied()
                .filter(|&s| s != NO_TRIANGLE)
                .collect();
            expected.sort_unstable();
            actual.sort_unstable();
            if expected != actual || edge.triangles[0] == NO_TRIANGLE {
                return table(format!(
                    "edge {e} ({a}, {b}) lists triangles {actual:?}, not {expected:?}"
                ));
            }
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            for i in 0..3 {
                let Some(edge) = self.edges.get(tri.edges[i].index()) else {
                    return table(format!("triangle {t} names missing edge {}", tri.edges[i]));
                };
                let (a, b) = (tri.vertices[i], tri.vertices[(i + 1) % 3]);
                if edge.vertices != [a.min(b), a.max(b)] {
                    return table(format!(
                        "triangle {t} edge slot {i} names edge {} of other vertices",
                        tri.edges[i]
                    ));
                }
            }
        }
        None
    }

    fn star_defect(&self) -> Option<Defect> {
        let mut expected: Vec<Vec<u32>> = vec![Vec::new(); self.positions.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            for v in tri.vertices {
                expected[v.index()].push(t as u32);
            }
        }
        if self.stars.len() != self.positions.len() {
            return Some(Defect::Star {
                vertex: self.stars.len().min(self.positions.len()) as u32,
            });
        }
        for (v, want) in expected.iter().enumerate() {
            if want.is_empty() {
                return Some(Defect::IsolatedVertex { vertex: v as u32 });
            }
            let mut have: Vec<u32> = self.stars[v].iter().map(|t| t.0).collect();
            have.sort_unstable();
            if &have != want {
                return Some(Defect::Star { vertex: v as u32 });
            }
        }
        None
    }

    /// Vertices inside edges, found through a uniform grid of cells about one mean edge
    /// long, so the cost is near-linear in the mesh size.
    fn hanging_node(&self) -> Option<Defect> {
        if self.edges.is_empty() {
            return None;
        }
        let mean = self
            .edges
            .iter()
            .map(|e| {
                (self.positions[e.vertices[1].index()] - self.positions[e.vertices[0].index()])
                    .norm()
            })
            .sum::<f64>()
            / self.edges.len() as f64;
        let cell = if mean.is_finite() && mean > 0.0 {
            mean
        } else {
            1.0
        };
        let key = |p: &Point3<f64>| p.coords.map(|c| (c / cell).floor() as i64);
        let mut buckets: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for (v, p) in self.positions.iter().enumerate() {
            let k = key(p);
            buckets.entry([k.x, k.y, k.z]).or_default().push(v as u32);
        }
        for edge in &self.edges {
            // A T-junction leaves the edge with one triangle: only outline edges can hold a
            // hanging node. A vertex near an edge with triangles on both sides is no
            // T-junction (an edge from the same end a hair of an angle away puts every
            // vertex near that end within the tolerance: fuzz finding). A crack edge has
            // one side, and a vertex lying on it belongs to the crack's other side, not
            // joined to this one (a cut along an earlier crack may split one side and not
            // the other: fuzz finding). Conformity holds within each side.
            if edge.crack || edge.triangles().1.is_some() {
                continue;
            }
            let [a, b] = edge.vertices;
            let (pa, pb) = (self.positions[a.index()], self.positions[b.index()]);
            let (lo, hi) = (key(&pa.inf(&pb)), key(&pb.sup(&pa)));
            let cells = (0..3)
                .map(|i| hi[i].saturating_sub(lo[i]).saturating_add(1).max(1) as u128)
                .fold(1u128, u128::saturating_mul);
            // The apex of a triangle on this edge, or a crack copy of it, may lie within
            // the tolerance of the edge without hanging: that triangle is a thin sliver
            // (its positive area is checked exactly elsewhere), the mesh conformal.
            let (first, second) = edge.triangles();
            let apexes: Vec<Point3<f64>> = std::iter::once(first)
                .chain(second)
                .filter_map(|t| self.triangles.get(t.index()))
                .flat_map(|t| t.vertices)
                .filter(|&w| w != a && w != b)
                .filter_map(|w| self.positions.get(w.index()).copied())
                .collect();
            // A hanging node is joined to the edge's ends: the triangles that use it on
            // the edge's far side hold the halves (a, v) and (v, b), or, when several
            // vertices hang on one edge, the outer ones hold one of them. A vertex merely
            // near the edge but joined to neither end lies across a crack from it (a
            // sliver piece cut off along the sheet's edge: fuzz finding).
            let joined = |v: u32| {
                self.edge_between(VertexId(v), a).is_some()
                    || self.edge_between(VertexId(v), b).is_some()
            };
            // A vertex put on the edge by interpolation lies on it, inside the closed
            // triangle the edge has. One strictly outside that triangle, across one of
            // its other two edges (exact orientation, flat sheets), stands beside a
            // sliver on the edge, not on the edge (fuzz findings: 6e-11 above a sliver
            // whose apex was 1.5e-12 high; 3e-15 above an edge, past the sliver's top).
            let beside_sliver = |p: &Point3<f64>| {
                let Some(&c) = apexes.first() else {
                    return false;
                };
                if !(pa.z == pb.z && pa.z == p.z && pa.z == c.z) {
                    return false;
                }
                let (a2, b2, c2, p2) = (pa.xy(), pb.xy(), c.xy(), p.xy());
                let turn = orient2d(&a2, &b2, &c2);
                opposite_signs(turn, orient2d(&b2, &c2, &p2))
                    || opposite_signs(turn, orient2d(&c2, &a2, &p2))
            };
            let test = |v: u32| {
                let p = &self.positions[v as usize];
                v != a.0
                    && v != b.0
                    && lies_inside(p, &pa, &pb)
                    && !apexes.contains(p)
                    && joined(v)
                    && !beside_sliver(p)
            };
            let hit = if cells <= 64 {
                let mut found = None;
                'cells: for x in lo.x..=hi.x {
                    for y in lo.y..=hi.y {
                        for z in lo.z..=hi.z {
                            if let Some(list) = buckets.get(&[x, y, z])
                                && let Some(&v) = list.iter().find(|&&v| test(v))
                            {
                                found = Some(v);
                                break 'cells;
                            }
                        }
                    }
                }
                found
            } else {
                (0..self.positions.len() as u32).find(|&v| test(v))
            };
            if let Some(vertex) = hit {
                return Some(Defect::HangingNode {
                    vertex,
                    a: a.0,
                    b: b.0,
                });
            }
        }
        None
    }
}

/// Whether `p` lies inside the open segment `a`–`b` (not at or near either end) to
/// [`HANGING_TOLERANCE`] of its length.
fn lies_inside(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> bool {
    let d = b - a;
    let len2 = d.norm_squared();
    let r = p - a;
    let t = r.dot(&d) / len2;
    let tol = HANGING_TOLERANCE;
    if !(t > tol && t < 1.0 - tol) {
        return false;
    }
    (r - d * t).norm_squared() <= tol * tol * len2
}
