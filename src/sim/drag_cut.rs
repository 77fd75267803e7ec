//! A cut dragged on screen, or by a blade moving in world space: the blade goes down at
//! a pixel (or a ray) and moves frame by frame, each new pixel carried onto the sheet as
//! it is *now* (deformed, moving, seen through the camera of that frame), and the crack
//! follows it. On a flat sheet or a height field the crack is a progressive cut in
//! material space, and a stroke that starts or ends beside the sheet cuts in from, or out
//! through, its border: a ray that misses is carried by the plane of the last triangle
//! hit (that triangle's affine map extrapolated), as the blade's path continues past the
//! edge. On any other surface each move is cut along the surface from the crack's tip, a
//! vertex, to the point under the blade, which becomes the tip.

use nalgebra::{Matrix4, Point2, Point3, Vector3};

use super::{CutHandle, CutSpace, Simulation};
use crate::curve::{Camera, CutPath, PathParam};
use crate::cut::CutReport;
use crate::mesh::SurfacePoint;
use crate::{Error, Result};

/// A blade's move shorter than this, relative to the sheet's size, is no move: the path
/// would get a segment of no length.
const STILL_BLADE: f64 = 1e-9;

/// A triangle's plane, deformed and at rest, captured where the blade last hit.
#[derive(Copy, Clone, Debug)]
struct Plane {
    deformed: [Point3<f64>; 3],
    rest: [Point3<f64>; 3],
}

impl Plane {
    /// Where the ray meets the plane, carried to material space by the same barycentric
    /// coordinates.
    fn material(&self, origin: &Point3<f64>, direction: &Vector3<f64>) -> Option<Point2<f64>> {
        let (_, b) = crate::geometry::ray_plane_barycentric(origin, direction, &self.deformed)?;
        let p =
            self.rest[0].coords * b[0] + self.rest[1].coords * b[1] + self.rest[2].coords * b[2];
        (p.x.is_finite() && p.y.is_finite()).then(|| Point2::new(p.x, p.y))
    }
}

/// One dragged cut's state.
#[derive(Clone, Debug)]
pub(super) struct Drag {
    handle: CutHandle,
    mode: DragMode,
    /// The vertex nearest where the blade last met the surface: the next move looks
    /// around it first ([`Simulation::raycast_near`]).
    near: Option<crate::mesh::VertexId>,
}

/// How a dragged cut grows.
// A simulation holds a drag or two at a time: the variants' sizes do not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum DragMode {
    /// On a flat sheet or height field: a progressive cut in material space, begun once
    /// the blade has moved on the sheet.
    Material {
        /// The ray the blade went down on, until a hit gives it a plane.
        first_ray: (Point3<f64>, Vector3<f64>),
        /// The stroke's start in material space, once known.
        start: Option<Point2<f64>>,
        /// The material path's end so far.
        last: Option<Point2<f64>>,
        /// The plane of the last triangle the blade hit.
        plane: Option<Plane>,
        /// Whether its progressive cut has begun.
        begun: bool,
        /// The rest shape's extent when the drag began, for [`STILL_BLADE`].
        size: f64,
    },
    /// On any other surface: each move cut along the surface from the crack's tip (a
    /// vertex) to the point hit, which becomes the tip.
    Surface {
        /// Where the crack is: a vertex once it has begun, the first point hit before.
        tip: Option<SurfacePoint>,
        /// The topology a `tip` inside a triangle refers to.
        version: u64,
    },
}

/// A move along a surface shorter than this fraction of the hit triangle's shortest rest
/// edge waits for the next: a stretch that short would leave a sliver at the tip.
const SHORTEST_SURFACE_STRETCH: f64 = 0.25;

impl Simulation {
    /// Start a cut dragged on screen: the blade goes down at `pixel` (origin top-left, y
    /// down) through the camera `view_projection` (world to clip, column-major like
    /// OpenGL) with `viewport` pixels. Nothing is cut yet; each
    /// [`Simulation::drag_cut_to`] moves the blade and the crack follows it, and
    /// [`Simulation::end_cut`] finishes it. On a flat sheet or height field the crack is a
    /// progressive cut in material space (and a stroke begun beside the sheet cuts in
    /// from its border); on any other surface each move is cut along the surface from the
    /// crack's tip to the point under the blade (the nearest layer). Refused, naming it,
    /// for a bad camera or pixel.
    pub fn begin_drag_cut(
        &mut self,
        view_projection: &Matrix4<f64>,
        viewport: [f64; 2],
        pixel: [f64; 2],
    ) -> Result<CutHandle> {
        let (origin, direction) = Camera::new(*view_projection, viewport)?.ray(pixel)?;
        self.begin_ray_cut(&origin, &direction)
    }

    /// The blade of drag cut `handle` moved to `pixel`, seen through this frame's camera:
    /// the pixel is carried onto the surface as it is now and the crack grows toward it
    /// (on a sheet a stretch of [`Simulation::extend_cut_along`], trailing the blade to
    /// the last edge it crossed; on any other surface a cut along it from the crack's
    /// tip to the point under the blade). Nothing is cut while the stroke has not
    /// reached the surface. Refused,
    /// naming `handle`, `pixel` or the camera, with the simulation and the cut as they
    /// were. The point under the blade is looked for first around the last one (the
    /// blade keeps to the layer it cuts; a move costs the patch there), and over the
    /// whole surface when the blade has left it ([`Simulation::raycast`]).
    pub fn drag_cut_to(
        &mut self,
        handle: CutHandle,
        view_projection: &Matrix4<f64>,
        viewport: [f64; 2],
        pixel: [f64; 2],
    ) -> Result<CutReport> {
        self.drag_index(handle)?;
        let (origin, direction) = Camera::new(*view_projection, viewport)?.ray(pixel)?;
        self.ray_cut_to(handle, &origin, &direction)
    }

    /// Start a cut by a blade moving in world space, given as a ray: a scalpel's edge
    /// pointing into the sheet, a controller's pointer. Where the ray first meets the
    /// current surface is where the blade is; [`Simulation::ray_cut_to`] moves it and
    /// [`Simulation::end_cut`] finishes it, as for [`Simulation::begin_drag_cut`] (which
    /// is this with a pixel's ray). Refused, naming `origin` or `direction`, for a
    /// non-finite origin or a zero direction.
    pub fn begin_ray_cut(
        &mut self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
    ) -> Result<CutHandle> {
        let (origin, direction) = (*origin, *direction);
        let hit = self.raycast(&origin, &direction)?;
        let mode = if self.cuts_in_material_space() {
            DragMode::Material {
                first_ray: (origin, direction),
                start: hit.map(|h| Point2::new(h.rest.x, h.rest.y)),
                last: None,
                plane: hit.map(|h| self.plane_of(h.triangle)),
                begun: false,
                size: self.sheet_size(),
            }
        } else {
            DragMode::Surface {
                tip: hit.map(|h| SurfacePoint::Face {
                    triangle: h.triangle,
                    bary: clamped(h.barycentric),
                }),
                version: self.topology_version,
            }
        };
        let handle = self.allocate_cut_handle();
        self.drags.push(Drag {
            handle,
            mode,
            near: hit.map(|h| h.nearest_vertex),
        });
        Ok(handle)
    }

    /// The blade of cut `handle` (begun by [`Simulation::begin_ray_cut`] or
    /// [`Simulation::begin_drag_cut`]) moved to the ray from `origin` along `direction`:
    /// where it meets the sheet now (or, off the sheet, the plane of the last triangle
    /// it met) the crack grows toward. Refused, naming `handle`, `origin` or
    /// `direction`, with the simulation and the cut as they were.
    pub fn ray_cut_to(
        &mut self,
        handle: CutHandle,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
    ) -> Result<CutReport> {
        let k = self.drag_index(handle)?;
        let hit = self.raycast_near(origin, direction, self.drags[k].near)?;
        let moved = self.move_blade(k, hit, origin, direction);
        // Only a move that was taken moves the search's centre: a refused one leaves the
        // drag as it was.
        if moved.is_ok()
            && let Some(hit) = hit
        {
            self.drags[k].near = Some(hit.nearest_vertex);
        }
        moved
    }

    /// Drag `k`'s blade moved to `hit` (the ray from `origin` along `direction`).
    fn move_blade(
        &mut self,
        k: usize,
        hit: Option<super::RayHit>,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
    ) -> Result<CutReport> {
        let handle = self.drags[k].handle;
        let unchanged = |sim: &mut Simulation| CutReport {
            pieces: sim.piece_count(),
            ..CutReport::default()
        };
        let (first_ray, start, last, plane, begun, size) = match self.drags[k].mode.clone() {
            DragMode::Surface { tip, version } => {
                return self.surface_drag_to(k, hit, tip, version);
            }
            DragMode::Material {
                first_ray,
                start,
                last,
                plane,
                begun,
                size,
            } => (first_ray, start, last, plane, begun, size),
        };
        let plane = match hit {
            Some(hit) => self.plane_of(hit.triangle),
            None => match plane {
                Some(plane) => plane,
                None => return Ok(unchanged(self)), // Not on the sheet yet.
            },
        };
        let here = match hit {
            Some(hit) => Point2::new(hit.rest.x, hit.rest.y),
            None => match plane.material(origin, direction) {
                Some(p) => p,
                None => return Ok(unchanged(self)), // Along the plane: no point.
            },
        };
        let start = start
            .or_else(|| plane.material(&first_ray.0, &first_ray.1))
            .unwrap_or(here);
        let tail = last.unwrap_or(start);
        let moved = (here - tail).norm() > STILL_BLADE * size;
        let report = if !moved {
            unchanged(self)
        } else {
            let piece = CutPath::polyline(&[tail, here]).map_err(|e| e.within("direction"))?;
            if begun {
                self.extend_cut_along(handle, &piece)?
            } else {
                self.begin_cut_as(handle, CutSpace::Material, piece);
                match self.extend_cut(handle, PathParam { segment: 0, t: 1.0 }) {
                    Ok(report) => report,
                    Err(e) => {
                        self.forget_progressive(handle);
                        return Err(e);
                    }
                }
            }
        };
        if let DragMode::Material {
            plane: p,
            start: s,
            last: l,
            begun: b,
            ..
        } = &mut self.drags[k].mode
        {
            *p = Some(plane);
            *s = Some(start);
            if moved {
                *l = Some(here);
                *b = true;
            }
        }
        Ok(report)
    }

    /// A surface drag's move to `hit`: cut along the surface from the `tip` (in the
    /// topology `version` when inside a triangle) to it, and the crack vertex made there
    /// is the new tip. A move off the surface, or too short to
    /// cut without a sliver, waits.
    fn surface_drag_to(
        &mut self,
        k: usize,
        hit: Option<super::RayHit>,
        tip: Option<SurfacePoint>,
        version: u64,
    ) -> Result<CutReport> {
        let unchanged = |sim: &mut Simulation| CutReport {
            pieces: sim.piece_count(),
            ..CutReport::default()
        };
        let Some(hit) = hit else {
            return Ok(unchanged(self));
        };
        let here = SurfacePoint::Face {
            triangle: hit.triangle,
            bary: clamped(hit.barycentric),
        };
        // A vertex keeps its id through cuts; a point in a triangle only while the
        // topology stays.
        let still_valid = |p: &SurfacePoint| {
            matches!(p, SurfacePoint::Vertex(_)) || version == self.topology_version
        };
        let Some(from) = tip.filter(still_valid) else {
            // The first point on the surface (or the first since the mesh changed
            // under a point not yet cut from).
            self.drags[k].mode = DragMode::Surface {
                tip: Some(here),
                version: self.topology_version,
            };
            return Ok(unchanged(self));
        };
        let from_place = self.rest_place(&from);
        let shortest = self
            .mesh
            .edge_lengths(hit.triangle)
            .map_or(0.0, |l| l[0].min(l[1]).min(l[2]));
        if from_place.is_none_or(|p| (p - hit.rest).norm() < SHORTEST_SURFACE_STRETCH * shortest) {
            return Ok(unchanged(self));
        }
        let report = self.cut_surface(&[vec![from, here]])?;
        if !report.changed {
            return Ok(report);
        }
        self.events.push(super::SimEvent::CrackGrew {
            handle: self.drags[k].handle,
        });
        // The crack vertex the stretch made nearest the point hit is the tip.
        let mesh = &self.mesh;
        let tip = report
            .delta
            .changed_triangles
            .iter()
            .filter_map(|&t| mesh.triangle(t))
            .flat_map(|t| t.edges)
            .filter_map(|e| mesh.edge(e).filter(|e| e.is_crack()))
            .flat_map(|e| e.vertices)
            .min_by(|a, b| {
                let d = |v: &crate::mesh::VertexId| (mesh.positions()[v.index()] - hit.rest).norm();
                d(a).total_cmp(&d(b))
            });
        self.drags[k].mode = DragMode::Surface {
            tip: tip.map(SurfacePoint::Vertex),
            version: self.topology_version,
        };
        Ok(report)
    }

    /// The rest position of a surface point.
    fn rest_place(&self, p: &SurfacePoint) -> Option<Point3<f64>> {
        match *p {
            SurfacePoint::Vertex(v) => self.mesh.position(v),
            SurfacePoint::Edge { from, to, t } => Some(
                self.mesh.position(from)?
                    + (self.mesh.position(to)? - self.mesh.position(from)?) * t,
            ),
            SurfacePoint::Face { triangle, bary } => {
                let c = self.mesh.corners(triangle)?;
                Some(Point3::from(
                    c[0].coords * bary[0] + c[1].coords * bary[1] + c[2].coords * bary[2],
                ))
            }
        }
    }

    /// The drag's index, or an error naming `handle`.
    fn drag_index(&self, handle: CutHandle) -> Result<usize> {
        self.drags
            .iter()
            .position(|d| d.handle == handle)
            .ok_or_else(|| {
                Error::field(
                    "handle",
                    format!("no cut dragged on screen {} is in progress", handle.0),
                )
            })
    }

    /// Forget drag `handle` (nothing when it is not one).
    pub(super) fn forget_drag(&mut self, handle: CutHandle) {
        self.drags.retain(|d| d.handle != handle);
    }

    /// The drags with no progressive cut of their own (on a surface, or not yet on the
    /// sheet), for the list of cuts in progress and for ending them.
    pub(super) fn drags_outside_progressive(&self) -> impl Iterator<Item = CutHandle> + '_ {
        self.drags
            .iter()
            .filter(|d| !matches!(d.mode, DragMode::Material { begun: true, .. }))
            .map(|d| d.handle)
    }

    fn plane_of(&self, t: crate::mesh::TriangleId) -> Plane {
        let v = self.mesh.triangles()[t.index()].vertices;
        Plane {
            deformed: v.map(|v| self.positions[v.index()]),
            rest: v.map(|v| self.mesh.positions()[v.index()]),
        }
    }

    /// The rest shape's extent (its bounding box's diagonal).
    fn sheet_size(&self) -> f64 {
        let (lo, hi) = self.mesh.positions().iter().fold(
            (Point3::from([f64::MAX; 3]), Point3::from([f64::MIN; 3])),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        );
        (hi - lo).norm().max(f64::MIN_POSITIVE)
    }
}

/// Barycentric coordinates of a hit, clamped into the triangle (a hit on an edge may be
/// a rounding outside it) and summing to one.
fn clamped(b: [f64; 3]) -> [f64; 3] {
    let b = b.map(|c| c.max(0.0));
    let sum = b[0] + b[1] + b[2];
    if sum > 0.0 {
        b.map(|c| c / sum)
    } else {
        [1.0 / 3.0; 3]
    }
}
