//! Tearing: where a step leaves the sheet stressed beyond its material's strength, the
//! sheet tears, by the same exact cut as a user's. After each step the most stressed
//! element is found (its largest principal stress and that stress's direction); above
//! the strength, a straight tear of a bounded length crosses it perpendicular to that
//! direction, as a crack opens under tension. From an element at a crack's end the tear
//! starts at that crack vertex, so a notch grows; elsewhere it is centred on the element.
//! One tear a step at most, so a tear grows at a bounded rate; pieces separate when a tear
//! reaches a border or another crack. Off (and free) unless the material has a strength.
//!
//! The tear is a material-space cut: it tears sheets and height fields (a surface no
//! material-space path can cut does not tear, and says so in no event).

use nalgebra::{Point2, Vector2};

use super::{SimEvent, Simulation};
use crate::curve::CutPath;
use crate::mesh::VertexId;

/// A tear's length per step, in the torn element's longest edges: long enough to leave
/// the element, short enough that a tear grows over several frames.
const TEAR_LENGTH_IN_EDGES: f64 = 3.0;

/// Two crack vertices this close, relative to `1 + |p|`, are copies of one point.
const SAME_PLACE: f64 = 1e-12;

impl Simulation {
    /// After a step: tear the most stressed element when it is above the material's
    /// strength (nothing to do without one).
    pub(super) fn tear_if_overstressed(&mut self) {
        self.tear_delta = None;
        let Some(strength) = self.assembly.material().strength else {
            return;
        };
        // A crack's end over the strength grows first; elsewhere a tear starts only where
        // no crack's end is over it.
        let ends = self.crack_ends();
        let at_tips = ends
            .iter()
            .flat_map(|&(v, _)| self.mesh.triangles_around(v).to_vec());
        let mut tip_best: Option<(crate::mesh::TriangleId, f64, nalgebra::Vector3<f64>)> = None;
        for t in at_tips {
            if let Some((stress, direction)) =
                self.assembly
                    .principal_stress(&self.mesh, t, &self.positions)
                && tip_best.is_none_or(|(_, s, _)| stress > s)
            {
                tip_best = Some((t, stress, direction));
            }
        }
        let chosen = match tip_best {
            Some(best) if best.1 > strength => Some(best),
            _ => self.assembly.most_stressed(&self.mesh, &self.positions),
        };
        let Some((t, stress, direction)) = chosen else {
            return;
        };
        if !(stress > strength) {
            return;
        }
        let Some(corners) = self.mesh.corners(t) else {
            return;
        };
        let Some(triangle) = self.mesh.triangle(t) else {
            return;
        };
        // The tear runs across the stress's direction, in material (x, y).
        let across = Vector2::new(-direction.y, direction.x);
        let Some(across) = across.try_normalize(1e-12) else {
            return;
        };
        let longest = [0, 1, 2]
            .map(|i| (corners[(i + 1) % 3] - corners[i]).norm())
            .into_iter()
            .fold(0.0, f64::max);
        let length = TEAR_LENGTH_IN_EDGES * longest;
        let centroid = Point2::from(
            (corners[0].coords.xy() + corners[1].coords.xy() + corners[2].coords.xy()) / 3.0,
        );
        // From a crack's end in this element, on away from the crack: the notch grows.
        let tip = triangle.vertices.into_iter().find_map(|v| {
            let (_, behind) = ends.iter().find(|(w, _)| *w == v)?;
            Some((self.mesh.position(v)?.xy(), *behind))
        });
        let (from, to) = match tip {
            Some((p, behind)) => {
                let onward = if (p - behind).dot(&across) >= 0.0 {
                    across
                } else {
                    -across
                };
                (p, p + onward * length)
            }
            None => (
                centroid - across * (0.5 * length),
                centroid + across * (0.5 * length),
            ),
        };
        let Ok(path) = CutPath::polyline(&[from, to]) else {
            return;
        };
        let pieces_before = self.piece_count();
        // A tear the cutter refuses (a surface no material-space path cuts, or a tear
        // too close to an earlier crack to triangulate) changes nothing.
        if let Ok(report) = self.cut(&path)
            && report.changed
        {
            self.tear_delta = Some(report.delta.clone());
            self.events.push(SimEvent::Tore {
                triangle: t,
                stress,
                pieces_before,
                pieces_after: report.pieces,
            });
        }
    }

    /// The vertices that end a crack, in id order, each with the place of the crack
    /// vertex behind it (where the crack comes from).
    fn crack_ends(&self) -> Vec<(VertexId, Point2<f64>)> {
        let mut vertices: Vec<VertexId> = self
            .mesh
            .edges()
            .iter()
            .filter(|e| e.is_crack())
            .flat_map(|e| e.vertices)
            .collect();
        vertices.sort_unstable();
        vertices.dedup();
        vertices
            .into_iter()
            .filter_map(|v| self.behind_crack_end(v).map(|p| (v, p)))
            .collect()
    }

    /// The change record of the tear the last step made, taken (`None` when it did not
    /// tear): whoever follows vertices by id (a grabbed handle, a moving pin group, a
    /// renderer's own tables) takes it in as it would a cut's `CutReport::delta`.
    pub fn take_tear_delta(&mut self) -> Option<crate::mesh::MeshDelta> {
        self.tear_delta.take()
    }

    /// When `v` ends a crack, the place behind it: its crack edges (a crack's two sides,
    /// each its own edge) all lead to one place, the previous crack vertex's copies. A
    /// vertex further along a crack has been split, and each copy's crack edges lead both
    /// ways.
    fn behind_crack_end(&self, v: VertexId) -> Option<Point2<f64>> {
        let mesh = &self.mesh;
        let mut others: Vec<Point2<f64>> = Vec::new();
        for &t in mesh.triangles_around(v) {
            let Some(triangle) = mesh.triangle(t) else {
                continue;
            };
            for &e in &triangle.edges {
                let Some(edge) = mesh.edge(e).filter(|edge| edge.is_crack()) else {
                    continue;
                };
                if let Some(&w) = edge.vertices.iter().find(|&&w| w != v)
                    && edge.vertices.contains(&v)
                    && let Some(p) = mesh.position(w)
                {
                    others.push(p.xy());
                }
            }
        }
        let first = others.first().copied()?;
        let scale = 1.0 + first.coords.norm();
        others
            .iter()
            .all(|p| (p - first).norm() <= SAME_PLACE * scale)
            .then_some(first)
    }
}
