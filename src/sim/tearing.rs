//! Tearing: where a step leaves the sheet stressed beyond its material's strength, the
//! sheet tears, by the same exact cut as a user's. After each step the most stressed
//! element is found (its largest principal stress and that stress's direction); above
//! the strength, a straight tear of a bounded length crosses it perpendicular to that
//! direction, as a crack opens under tension. From an element at a crack's end the tear
//! starts at that crack vertex, so a notch grows; elsewhere it is centred on the element.
//! One tear a step at most, adding at most twice a tear's length of crack (a walk along
//! the surface that would go round the far side is refused), so a tear grows at a
//! bounded rate; pieces separate when a tear reaches a border or another crack, and on a
//! surface a tear from a crack's end goes to another crack's end ahead within its reach
//! (cracks coalesce). Off (and free) unless the material has a strength.
//!
//! On a sheet or height field the tear is a material-space cut; on any other surface
//! (a tube, a sphere, a garment) a cut along the surface in the torn element's rest
//! plane, from the crack's end or the surface point nearest the tear's start to the one
//! nearest its end.

use nalgebra::{Point3, Vector3};

use super::{SimEvent, Simulation, tear_reach};
use crate::curve::CutPath;
use crate::mesh::{SurfacePoint, VertexId};

/// A tear's length per step, in the torn element's longest edges: long enough to leave
/// the element, short enough that a tear grows over several frames.
const TEAR_LENGTH_IN_EDGES: f64 = 3.0;

/// Crack vertices a tear that meets a crack tries to end on: the copies of the nearest
/// point or two (a crack's point has one vertex per side, and only the one on the tear's
/// side is reached without crossing the crack).
const CRACK_END_CANDIDATES: usize = 4;

/// A tear's cut of a mesh by its cutter, never moving the vertices listed.
type TearCut<'a> = dyn FnMut(
        &mut crate::cut::Cutter,
        &mut crate::mesh::Mesh,
        &[VertexId],
    ) -> crate::Result<crate::cut::CutReport>
    + 'a;

/// A piece smaller than this many of the mesh's original elements (their mean area) is a
/// chip a tear may not part off: a square of a tear's own length, about what a tear that
/// closes on a crack within one step's reach can cut out (the notched tubes' flecks were
/// 2 to 5 elements; what a tear parts off by the load is a whole side).
const CHIP_ELEMENTS: f64 = TEAR_LENGTH_IN_EDGES * TEAR_LENGTH_IN_EDGES;

/// How many pieces of `mesh` are chips: their rest area under [`CHIP_ELEMENTS`] mean
/// original elements.
fn chips(mesh: &crate::mesh::Mesh) -> usize {
    let components = mesh.components();
    let mut areas = vec![0.0f64; components.count];
    for (t, &c) in components.of_triangle.iter().enumerate() {
        if let (Some(area), Some(a)) = (
            mesh.area(crate::mesh::TriangleId(t as u32)),
            areas.get_mut(c as usize),
        ) {
            *a += area;
        }
    }
    let Some(mean) = mesh.mean_origin_area() else {
        return 0;
    };
    areas.iter().filter(|&&a| a < CHIP_ELEMENTS * mean).count()
}

/// A tear adds at most this many times its length of crack. Its points are within its
/// length of each other, or of where it starts, and a walk along the surface between
/// such points is little longer than their distance (a quarter of a tube's circle is
/// 1.11 times its chord, half of it 1.57 times); a walk round the far side of a tube,
/// because a crack blocks the near way, is many times longer, and no tear of a bounded
/// length.
const TEAR_WALK_SLACK: f64 = 2.0;

/// A crack's end within a tear's reach and within this angle of its direction is where
/// the tear from another crack's end goes: two cracks' ends that near coalesce.
const COALESCING_CONE_DEGREES: f64 = 60.0;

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
        let Some(vertices) = self.mesh.triangle(t).map(|triangle| triangle.vertices) else {
            return;
        };
        let material = self.cuts_in_material_space();
        // The tear runs across the stress's direction: on a sheet or height field in
        // material (x, y), as a material-space cut; on any other surface in the torn
        // element's rest plane, as a cut along the surface.
        let normal = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
        let across = if material {
            Vector3::new(-direction.y, direction.x, 0.0)
        } else {
            normal.cross(&direction)
        };
        let Some(across) = across.try_normalize(1e-12) else {
            return;
        };
        let longest = [0, 1, 2]
            .map(|i| (corners[(i + 1) % 3] - corners[i]).norm())
            .into_iter()
            .fold(0.0, f64::max);
        let length = TEAR_LENGTH_IN_EDGES * longest;
        let centroid =
            Point3::from((corners[0].coords + corners[1].coords + corners[2].coords) / 3.0);
        // From a crack's end in this element, on away from the crack: the notch grows.
        let tip = vertices.into_iter().find_map(|v| {
            let (_, behind) = ends.iter().find(|(w, _)| *w == v)?;
            Some((v, self.mesh.position(v)?, *behind))
        });
        let (from, to) = match tip {
            Some((_, p, behind)) => {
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
        let pieces_before = self.piece_count();
        // A tear the cutter refuses (a tear too close to an earlier crack to
        // triangulate) changes nothing.
        let torn = if material {
            // Only as far as the sheet reaches: past its outline or a crack's side the
            // cut would cut the piece across the crack too (the sides share rest places).
            let (from, to) = match tip {
                Some((v, p, _)) => {
                    let onward = (to - p).xy() / length;
                    let ahead = tear_reach::triangle_ahead(&self.mesh, v, onward);
                    let Some(ahead) = ahead else {
                        return;
                    };
                    let s = tear_reach::reach_inside(&self.mesh, ahead, p.xy(), onward, length);
                    (p.xy(), p.xy() + onward * s)
                }
                None => {
                    let (c, half) = (centroid.xy(), 0.5 * length);
                    let dir = across.xy().normalize();
                    let back = tear_reach::reach_inside(&self.mesh, t, c, -dir, half);
                    let on = tear_reach::reach_inside(&self.mesh, t, c, dir, half);
                    (c - dir * back, c + dir * on)
                }
            };
            let Ok(path) = CutPath::polyline(&[from, to]) else {
                return;
            };
            let options = self.config.cut;
            self.tear_cut(length, &mut |cutter, mesh, fixed| {
                cutter.cut_all_keeping(mesh, std::slice::from_ref(&path), &options, fixed)
            })
        } else {
            let ends: Vec<VertexId> = ends.iter().map(|&(v, _)| v).collect();
            self.tear_along_surface(t, tip.map(|(v, p, _)| (v, p)), (&from, &to), length, &ends)
        };
        if let Ok(report) = torn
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

    /// A tear along the surface of element `t`: from the crack's end (`tip`, a vertex at
    /// its place) or the surface point nearest `from` through the element's centre, to
    /// the surface point nearest `to`. An end that lies across another crack (a tear
    /// around a tube meeting its notch, a ligament left between two cracks) ends on that
    /// crack instead, at its vertex toward the end nearest it, so the cracks join and the
    /// piece comes off. `ends`: the vertices that end a crack (the step's
    /// `crack_ends`).
    fn tear_along_surface(
        &mut self,
        t: crate::mesh::TriangleId,
        tip: Option<(VertexId, Point3<f64>)>,
        (from, to): (&Point3<f64>, &Point3<f64>),
        length: f64,
        ends: &[VertexId],
    ) -> crate::Result<crate::cut::CutReport> {
        let centre = SurfacePoint::Face {
            triangle: t,
            bary: [1.0 / 3.0; 3],
        };
        let (start, middle) = match tip {
            Some((v, _)) => (SurfacePoint::Vertex(v), None),
            None => (self.nearest_surface_point(from), Some(centre)),
        };
        let end = self.nearest_surface_point(to);
        let polyline = |a: SurfacePoint, b: SurfacePoint| -> Vec<SurfacePoint> {
            std::iter::once(a)
                .chain(middle)
                .chain(std::iter::once(b))
                .collect()
        };
        // A tear runs where the stress takes it, and moving vertices of the loaded
        // sheet onto its path would change the rest shape under load: no snapping.
        let unsnapped = crate::cut::CutOptions {
            snap_fraction: 0.0,
            ..self.config.cut
        };
        let along = |sim: &mut Simulation, polyline: Vec<SurfacePoint>| {
            sim.tear_cut(length, &mut |cutter, mesh, fixed| {
                // A crack relieves the stress beyond it: a tear's walk stops at one.
                let keeping = (fixed, crate::incision::Cracks::Blocking);
                cutter.cut_surface_keeping(
                    mesh,
                    std::slice::from_ref(&polyline),
                    &unsnapped,
                    keeping,
                )
            })
        };
        // Two cracks' ends meeting join (cracks coalesce): a crack's end ahead of the tip,
        // within the tear's reach and its cone, is where the tear ends first. Running on
        // beside it instead leaves a band between the two that a later tear parts off
        // (a notched tube's crack, come round above its notch, cut a band of a third of
        // the tube out between them).
        if let Some((v, p)) = tip
            && let Some(other) = self.crack_end_ahead(ends, v, &p, (to, length))
            && let Ok(report) = along(
                self,
                polyline(SurfacePoint::Vertex(v), SurfacePoint::Vertex(other)),
            )
        {
            return Ok(report);
        }
        let first = along(self, polyline(start, end));
        if first.is_ok() {
            return first;
        }
        // From where the tear starts (the tip, or the element's centre both ways). A
        // point of a crack has a vertex on each side: the one the tear reaches without
        // crossing the crack is the one whose cut succeeds.
        let origin = match tip {
            Some((_, p)) => p,
            None => self.rest_centroid(t),
        };
        let own = tip.map(|(v, _)| v);
        let ends = self.crack_vertices_toward(&origin, to, length, own);
        let starts = match tip {
            Some(_) => Vec::new(),
            None => self.crack_vertices_toward(&origin, from, length, None),
        };
        let ends: Vec<SurfacePoint> = ends
            .into_iter()
            .map(SurfacePoint::Vertex)
            .chain([end])
            .collect();
        let starts: Vec<SurfacePoint> = starts
            .into_iter()
            .map(SurfacePoint::Vertex)
            .chain([start])
            .collect();
        for &b in &ends {
            for &a in &starts {
                if (a, b) == (start, end) {
                    continue; // The first try.
                }
                if let Ok(report) = along(self, polyline(a, b)) {
                    return Ok(report);
                }
            }
        }
        first
    }

    /// A tear's cut, made by `cut` on copies of the mesh and the cutter and kept only if
    /// it parts off no chip: a new piece smaller than [`CHIP_ELEMENTS`] of the mesh's
    /// original elements (pieces that small cut before, a user's punch, stay allowed).
    /// Where a tear closes on a crack a hair from where it started (a crack's end beside
    /// the crack it has just joined, an element inside a crack's bend), the piece between
    /// is a fleck of the mesh's own size, not one the stress parts off: 15 pieces where a
    /// notched tube came apart in two. Refused, nothing changes; so is a cut that adds
    /// more crack than [`TEAR_WALK_SLACK`] times the tear's `length`.
    fn tear_cut(&mut self, length: f64, cut: &mut TearCut) -> crate::Result<crate::cut::CutReport> {
        let pieces_before = self.cutter.piece_count(&self.mesh);
        let fixed = self.fixed_in_rest_space();
        let (mut mesh, mut cutter) = (self.mesh.clone(), self.cutter.clone());
        let report = cut(&mut cutter, &mut mesh, &fixed)?;
        let grown = mesh.crack_length() - self.mesh.crack_length();
        let most = TEAR_WALK_SLACK * length;
        if !(grown <= most) {
            return Err(crate::Error::edit(
                "tear",
                format!(
                    "would add {grown} m of crack, more than {TEAR_WALK_SLACK} times its length"
                ),
            ));
        }
        if report.pieces > pieces_before && chips(&mesh) > chips(&self.mesh) {
            return Err(crate::Error::edit(
                "tear",
                format!(
                    "would part off a piece smaller than {CHIP_ELEMENTS} of the mesh's elements"
                ),
            ));
        }
        self.mesh = mesh;
        self.cutter = cutter;
        self.take_in_cut(report, pieces_before)
    }

    fn rest_centroid(&self, t: crate::mesh::TriangleId) -> Point3<f64> {
        let c = self.mesh.corners(t).unwrap_or([Point3::origin(); 3]);
        Point3::from((c[0].coords + c[1].coords + c[2].coords) / 3.0)
    }

    /// The crack vertices ahead of `p` (toward `to`) and within `reach` of it, other
    /// than the tip `own` and its neighbours: the [`CRACK_END_CANDIDATES`] nearest `to`,
    /// nearest first.
    fn crack_vertices_toward(
        &self,
        p: &Point3<f64>,
        to: &Point3<f64>,
        reach: f64,
        own: Option<VertexId>,
    ) -> Vec<VertexId> {
        let onward = to - p;
        let neighbours: Vec<VertexId> = own
            .into_iter()
            .flat_map(|v| self.mesh.triangles_around(v).to_vec())
            .filter_map(|t| self.mesh.triangle(t))
            .flat_map(|t| t.vertices)
            .collect();
        let mut found: Vec<(f64, VertexId)> = self
            .mesh
            .edges()
            .iter()
            .filter(|e| e.is_crack())
            .flat_map(|e| e.vertices)
            .filter(|w| Some(*w) != own && !neighbours.contains(w))
            .filter_map(|w| {
                let q = self.mesh.positions()[w.index()];
                ((q - p).dot(&onward) > 0.0 && (q - p).norm() <= reach)
                    .then(|| ((q - to).norm(), w))
            })
            .collect();
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        found.dedup_by_key(|f| f.1);
        found.truncate(CRACK_END_CANDIDATES);
        found.into_iter().map(|(_, w)| w).collect()
    }

    /// Of the crack ends `ends`, the one (not the tip `own`, nor a vertex of its star)
    /// nearest `p` within `reach` of it and within [`COALESCING_CONE_DEGREES`] of the direction from
    /// `p` to `to`.
    fn crack_end_ahead(
        &self,
        ends: &[VertexId],
        own: VertexId,
        p: &Point3<f64>,
        (to, reach): (&Point3<f64>, f64),
    ) -> Option<VertexId> {
        let onward = (to - p).try_normalize(0.0)?;
        let cone = COALESCING_CONE_DEGREES.to_radians().cos();
        let star: Vec<VertexId> = self
            .mesh
            .triangles_around(own)
            .iter()
            .filter_map(|&t| self.mesh.triangle(t))
            .flat_map(|t| t.vertices)
            .collect();
        ends.iter()
            .copied()
            .filter(|w| !star.contains(w))
            .filter_map(|w| {
                let d = self.mesh.position(w)? - p;
                let distance = d.norm();
                (distance <= reach && d.dot(&onward) >= cone * distance).then_some((distance, w))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, w)| w)
    }

    /// The rest surface's point nearest `q` (every triangle looked at: a tear is rare).
    fn nearest_surface_point(&self, q: &Point3<f64>) -> SurfacePoint {
        let mut best = (f64::INFINITY, 0, [1.0, 0.0, 0.0]);
        for (t, triangle) in self.mesh.triangles().iter().enumerate() {
            let c = triangle.vertices.map(|v| self.mesh.positions()[v.index()]);
            let b = crate::geometry::nearest_on_triangle(q, &c);
            let p = c[0].coords * b[0] + c[1].coords * b[1] + c[2].coords * b[2];
            let d = (p - q.coords).norm_squared();
            if d < best.0 {
                best = (d, t, b);
            }
        }
        SurfacePoint::Face {
            triangle: crate::mesh::TriangleId(best.1 as u32),
            bary: best.2,
        }
    }

    /// The vertices that end a crack, in id order, each with the place of the crack
    /// vertex behind it (where the crack comes from).
    fn crack_ends(&self) -> Vec<(VertexId, Point3<f64>)> {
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
    fn behind_crack_end(&self, v: VertexId) -> Option<Point3<f64>> {
        let mesh = &self.mesh;
        let mut others: Vec<Point3<f64>> = Vec::new();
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
                    others.push(p);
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
