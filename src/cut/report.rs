//! What a cut did: the incision's counts, pieces and crack deviation, the refinement's
//! report, every phase's time, and the [`MeshDelta`] that tells FEM what changed.

use serde::{Deserialize, Serialize};

use crate::incision::Incised;
use crate::mesh::{Mesh, MeshDelta, NewVertex, TriangleId, VertexSource};
use crate::refine::RefineReport;

/// Wall time of each phase, milliseconds.
#[derive(Copy, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CutPhaseTimes {
    /// Broad phase and exact crossings.
    pub locate: f64,
    /// Plan, conditional Delaunay (with the flips that restore it after snapping) and
    /// index replacement.
    pub triangulate: f64,
    /// Opening the crack.
    pub separate: f64,
    /// The bisection optimisation (0 when it is off).
    pub refine: f64,
    /// Updating the simulation's matrices ([`crate::sim::Simulation::cut`]; 0 for a cut
    /// of a bare mesh).
    pub assemble: f64,
    /// The whole cut.
    pub total: f64,
}

/// The outcome of a cut.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CutReport {
    /// Whether the mesh changed at all (false for a path that misses the sheet).
    pub changed: bool,
    /// Triangles re-triangulated.
    pub crossed_triangles: usize,
    /// Net new triangles.
    pub new_triangles: usize,
    /// New vertices (crossings, interior points and crack copies).
    pub new_vertices: usize,
    /// Connected components after the cut.
    pub pieces: usize,
    /// Largest distance in material space from the path to the crack edge that stands
    /// for it: over each chord's stretch of path (found to a thousandth of it), and over
    /// the stretches the crack does not follow within the chordal tolerance (a tip stub
    /// dropped beside its last crossing, a spike collapsed to where the path crosses
    /// itself).
    pub max_deviation: f64,
    /// Edges on the new incision.
    pub crack_edges: usize,
    /// Vertices moved onto the path by node snapping.
    pub snapped_vertices: usize,
    /// Phase times.
    pub time_ms: CutPhaseTimes,
    /// What the bisection optimisation did (`None` when it is off or the cut changed
    /// nothing). Its quality figures cover the triangles the cut made, before and after.
    pub refine: Option<RefineReport>,
    /// What changed, for FEM (the cut and its refinement together).
    pub delta: MeshDelta,
}

impl CutReport {
    /// The report of the incision stage, before any refinement.
    pub(super) fn from_incision(incised: Incised) -> CutReport {
        CutReport {
            changed: incised.changed,
            crossed_triangles: incised.crossed_triangles,
            new_triangles: incised.new_triangles,
            new_vertices: incised.new_vertices,
            pieces: incised.pieces,
            max_deviation: incised.max_deviation,
            crack_edges: incised.crack_edges,
            snapped_vertices: incised.snapped_vertices,
            time_ms: CutPhaseTimes {
                locate: incised.time_ms[0],
                triangulate: incised.time_ms[1],
                separate: incised.time_ms[2],
                refine: 0.0,
                assemble: 0.0,
                total: incised.time_ms.iter().sum(),
            },
            refine: None,
            delta: incised.delta,
        }
    }

    /// Fold refinement's changes into the counts and the delta.
    pub(super) fn absorb_refinement(&mut self, mesh: &Mesh, refined: RefineReport) {
        let delta = &mut self.delta;
        delta.changed_triangles.extend(&refined.changed_triangles);
        delta
            .changed_triangles
            .extend((delta.triangles_before..mesh.triangle_count()).map(TriangleId::from_index));
        delta.changed_triangles.sort_unstable();
        delta.changed_triangles.dedup();
        delta
            .new_vertices
            .extend(refined.new_vertices.iter().map(|v| NewVertex {
                id: v.id,
                // Each copy across a split crack edge by its own side (an open crack's
                // sides have moved apart: a copy of the first would sit on the other).
                source: match v.on_path_at {
                    Some((corners, bary)) => VertexSource::Inside { corners, bary },
                    None => VertexSource::OnEdge {
                        a: v.ends[0],
                        b: v.ends[1],
                        s: 0.5,
                    },
                },
            }));
        delta.new_vertices.sort_by_key(|n| n.id);
        delta.smoothed_vertices = refined.moved_vertices.clone();
        self.new_triangles = mesh.triangle_count() - delta.triangles_before;
        self.new_vertices = mesh.vertex_count() - delta.vertices_before;
        self.time_ms.refine = refined.time_ms;
        self.refine = Some(refined);
    }
}
