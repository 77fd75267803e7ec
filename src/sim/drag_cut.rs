//! A cut dragged on screen, or by a blade moving in world space: the blade goes down at
//! a pixel (or a ray) and moves frame by frame, each new pixel carried onto the sheet as
//! it is *now* (deformed, moving, seen through the camera of that frame), and the crack
//! follows it as a progressive cut in material space. A stroke that starts or ends beside the sheet cuts in from, or out through, its
//! border: a ray that misses is carried by the plane of the last triangle hit (that
//! triangle's affine map extrapolated), as the blade's path continues past the edge.

use nalgebra::{Matrix4, Point2, Point3, Vector3};

use super::{CutHandle, CutSpace, Simulation};
use crate::curve::{Camera, CutPath, PathParam};
use crate::cut::CutReport;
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

/// One dragged cut's state; its progressive cut starts once the blade has moved on the
/// sheet.
#[derive(Clone, Debug)]
pub(super) struct Drag {
    handle: CutHandle,
    /// The ray of the pixel the blade went down at, until a hit gives it a plane.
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
}

impl Simulation {
    /// Start a cut dragged on screen: the blade goes down at `pixel` (origin top-left, y
    /// down) through the camera `view_projection` (world to clip, column-major like
    /// OpenGL) with `viewport` pixels. Nothing is cut yet; each
    /// [`Simulation::drag_cut_to`] moves the blade and the crack follows it, and
    /// [`Simulation::end_cut`] finishes it. A flat sheet or height field: refused, naming
    /// `pixel`, on a mesh material-space paths do not cut (cut along the surface with
    /// [`Simulation::cut_surface`] there), and for a bad camera or pixel.
    pub fn begin_drag_cut(
        &mut self,
        view_projection: &Matrix4<f64>,
        viewport: [f64; 2],
        pixel: [f64; 2],
    ) -> Result<CutHandle> {
        let (origin, direction) = Camera::new(*view_projection, viewport)?.ray(pixel)?;
        self.begin_ray_cut_named(origin, direction, "pixel")
    }

    /// The blade of drag cut `handle` moved to `pixel`, seen through this frame's camera:
    /// the pixel is carried onto the sheet as it is now and the crack grows toward it (a
    /// stretch of [`Simulation::extend_cut_along`], trailing the blade to the last edge
    /// it crossed). Nothing is cut while the stroke has not reached the sheet. Refused,
    /// naming `handle`, `pixel` or the camera, with the simulation and the cut as they
    /// were.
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
    /// non-finite origin or a zero direction, and on a mesh material-space paths do not
    /// cut.
    pub fn begin_ray_cut(
        &mut self,
        origin: &Point3<f64>,
        direction: &Vector3<f64>,
    ) -> Result<CutHandle> {
        self.begin_ray_cut_named(*origin, *direction, "origin")
    }

    fn begin_ray_cut_named(
        &mut self,
        origin: Point3<f64>,
        direction: Vector3<f64>,
        field: &str,
    ) -> Result<CutHandle> {
        let hit = self.raycast(&origin, &direction)?;
        if !self.cuts_in_material_space() {
            return Err(Error::NotSupported {
                field: field.into(),
                reason: "a dragged cut runs on a flat sheet or a height field".into(),
            });
        }
        let handle = self.allocate_cut_handle();
        let mut drag = Drag {
            handle,
            first_ray: (origin, direction),
            start: None,
            last: None,
            plane: None,
            begun: false,
            size: self.sheet_size(),
        };
        if let Some(hit) = hit {
            drag.start = Some(Point2::new(hit.rest.x, hit.rest.y));
            drag.plane = Some(self.plane_of(hit.triangle));
        }
        self.drags.push(drag);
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
        let hit = self.raycast(origin, direction)?;
        let unchanged = |sim: &mut Simulation| CutReport {
            pieces: sim.piece_count(),
            ..CutReport::default()
        };
        let plane = match hit {
            Some(hit) => self.plane_of(hit.triangle),
            None => match self.drags[k].plane {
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
        let drag = &self.drags[k];
        let start = drag.start.or_else(|| {
            let (o, d) = drag.first_ray;
            plane.material(&o, &d)
        });
        let start = start.unwrap_or(here);
        let tail = drag.last.unwrap_or(start);
        let moved = (here - tail).norm() > STILL_BLADE * drag.size;
        let report = if !moved {
            unchanged(self)
        } else {
            let piece = CutPath::polyline(&[tail, here]).map_err(|e| e.within("direction"))?;
            if drag.begun {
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
        let drag = &mut self.drags[k];
        drag.plane = Some(plane);
        drag.start = Some(start);
        if moved {
            drag.last = Some(here);
            drag.begun = true;
        }
        Ok(report)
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

    /// Forget drag `handle`, telling whether its progressive cut had begun (`None` when
    /// it is not a drag).
    pub(super) fn forget_drag(&mut self, handle: CutHandle) -> Option<bool> {
        let k = self.drags.iter().position(|d| d.handle == handle)?;
        Some(self.drags.remove(k).begun)
    }

    /// The drags whose progressive cut has not begun, for the list of cuts in progress.
    pub(super) fn unbegun_drags(&self) -> impl Iterator<Item = CutHandle> + '_ {
        self.drags.iter().filter(|d| !d.begun).map(|d| d.handle)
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
