//! What the mouse does to the sheet: a drag cuts (progressively on a flat sheet or a
//! height field, the crack following the blade frame by frame; along the surface under
//! the stroke, at release, on any other surface), and a right-drag grabs a vertex and
//! pulls it.

use incise::curve::PathParam;
use incise::{Camera, CutHandle, CutPath, CutReport, CutSpace, Simulation, SurfacePoint, VertexId};
use nalgebra::{Point2, Point3, Vector3};

/// A drag sample nearer the last one than this, in material units, adds nothing: the
/// crack grows by stretches of at least a fifth of the thesis's sheet's edge.
const MIN_STRETCH: f64 = 0.004;

/// Fastest a grabbed vertex follows the mouse, m/s: a jerk of the mouse must not fling
/// the sheet through itself in one step.
const MAX_GRAB_SPEED: f64 = 3.0;

/// A triangle's plane, deformed and at rest, that carries a ray off the sheet to a
/// material point (extrapolating the triangle's affine map), so a stroke that starts or
/// ends beside the sheet cuts in from or out through its border.
#[derive(Copy, Clone, Debug)]
pub struct Plane {
    deformed: [Point3<f64>; 3],
    rest: [Point3<f64>; 3],
}

impl Plane {
    fn material(&self, origin: &Point3<f64>, direction: &Vector3<f64>) -> Option<Point2<f64>> {
        let (_, b) = incise::geometry::ray_plane_barycentric(origin, direction, &self.deformed)?;
        let p =
            self.rest[0].coords * b[0] + self.rest[1].coords * b[1] + self.rest[2].coords * b[2];
        Some(Point2::new(p.x, p.y))
    }
}

/// A cut being dragged.
#[derive(Clone, Debug)]
pub enum DragCut {
    /// On a sheet material-space paths cut: a progressive cut, one stretch per sample.
    Progressive {
        /// The cut, once the stroke has reached the sheet and moved.
        handle: Option<CutHandle>,
        /// The stroke's first pixel, until it is carried onto the sheet.
        first_pixel: [f64; 2],
        /// The stroke's start in material space, once known.
        start: Option<Point2<f64>>,
        /// The path's end so far.
        last: Option<Point2<f64>>,
        /// The plane of the last triangle hit.
        plane: Option<Plane>,
        /// The stroke on screen, for drawing it.
        pixels: Vec<[f64; 2]>,
    },
    /// On any other surface: the points hit, cut along the surface at release.
    AlongSurface {
        /// Surface points under the stroke.
        points: Vec<SurfacePoint>,
        /// The topology they refer to.
        version: u64,
        /// The stroke on screen.
        pixels: Vec<[f64; 2]>,
    },
}

impl DragCut {
    /// Start a drag at `pixel`.
    pub fn begin(sim: &mut Simulation, camera: &Camera, pixel: [f64; 2]) -> DragCut {
        let mut drag = if sim.cuts_in_material_space() {
            DragCut::Progressive {
                handle: None,
                first_pixel: pixel,
                start: None,
                last: None,
                plane: None,
                pixels: Vec::new(),
            }
        } else {
            DragCut::AlongSurface {
                points: Vec::new(),
                version: sim.topology_version(),
                pixels: Vec::new(),
            }
        };
        // The first sample cuts nothing (a stretch needs two points); any error shows
        // with the next.
        let _ = drag.extend(sim, camera, pixel);
        drag
    }

    /// The stroke on screen so far.
    pub fn pixels(&self) -> &[[f64; 2]] {
        match self {
            DragCut::Progressive { pixels, .. } | DragCut::AlongSurface { pixels, .. } => pixels,
        }
    }

    /// The stroke reached `pixel`: grow the crack (progressive) or note the point.
    pub fn extend(
        &mut self,
        sim: &mut Simulation,
        camera: &Camera,
        pixel: [f64; 2],
    ) -> incise::Result<Option<CutReport>> {
        let (origin, direction) = camera.ray(pixel)?;
        let hit = sim.raycast(&origin, &direction)?;
        match self {
            DragCut::AlongSurface {
                points,
                version,
                pixels,
            } => {
                pixels.push(pixel);
                if let Some(hit) = hit
                    && *version == sim.topology_version()
                {
                    points.push(SurfacePoint::Face {
                        triangle: hit.triangle,
                        bary: hit.barycentric.map(|b| b.max(0.0)),
                    });
                }
                Ok(None)
            }
            DragCut::Progressive {
                handle,
                first_pixel,
                start,
                last,
                plane,
                pixels,
            } => {
                pixels.push(pixel);
                if let Some(hit) = hit {
                    let t = sim.mesh().triangles()[hit.triangle.index()].vertices;
                    *plane = Some(Plane {
                        deformed: t.map(|v| sim.positions()[v.index()]),
                        rest: t.map(|v| sim.mesh().positions()[v.index()]),
                    });
                }
                let Some(on_plane) = *plane else {
                    return Ok(None); // Not on the sheet yet.
                };
                let Some(here) = hit
                    .map(|h| Point2::new(h.rest.x, h.rest.y))
                    .or_else(|| on_plane.material(&origin, &direction))
                else {
                    return Ok(None);
                };
                let from = match *start {
                    Some(s) => s,
                    None => {
                        let (o, d) = camera.ray(*first_pixel)?;
                        let s = on_plane.material(&o, &d).unwrap_or(here);
                        *start = Some(s);
                        s
                    }
                };
                let tail = last.unwrap_or(from);
                if (here - tail).norm() < MIN_STRETCH {
                    return Ok(None);
                }
                let piece = CutPath::polyline(&[tail, here])?;
                let report = match *handle {
                    None => {
                        let h = sim.begin_cut(CutSpace::Material, piece)?;
                        *handle = Some(h);
                        sim.extend_cut(h, PathParam { segment: 0, t: 1.0 })
                    }
                    Some(h) => sim.extend_cut_along(h, &piece),
                };
                // The path grew even where the stretch waits for the next edge.
                *last = Some(here);
                report.map(Some)
            }
        }
    }

    /// The stroke ended at `pixel`: finish the cut.
    pub fn end(
        mut self,
        sim: &mut Simulation,
        camera: &Camera,
        pixel: [f64; 2],
    ) -> incise::Result<Option<CutReport>> {
        let grown = self.extend(sim, camera, pixel);
        match self {
            DragCut::Progressive { handle, .. } => {
                let Some(h) = handle else {
                    grown?;
                    return Ok(None);
                };
                let ended = sim.end_cut(h);
                grown?;
                ended.map(Some)
            }
            DragCut::AlongSurface {
                points, version, ..
            } => {
                grown?;
                if points.len() < 2 || version != sim.topology_version() {
                    return Ok(None);
                }
                sim.cut_surface(&[points]).map(Some)
            }
        }
    }
}

/// A vertex held by the mouse.
#[derive(Copy, Clone, Debug)]
pub struct Grab {
    /// The vertex.
    pub vertex: VertexId,
    /// Whether it was pinned before the grab (then it stays pinned after).
    was_pinned: bool,
    /// Where the mouse wants it.
    target: Point3<f64>,
}

impl Grab {
    /// Grab the vertex nearest where the ray under `pixel` meets the sheet.
    pub fn begin(
        sim: &mut Simulation,
        camera: &Camera,
        pixel: [f64; 2],
    ) -> incise::Result<Option<Grab>> {
        let (origin, direction) = camera.ray(pixel)?;
        let Some(hit) = sim.raycast(&origin, &direction)? else {
            return Ok(None);
        };
        let vertex = hit.nearest_vertex;
        let was_pinned = sim.is_pinned(vertex);
        sim.pin(vertex)?;
        Ok(Some(Grab {
            vertex,
            was_pinned,
            target: sim.positions()[vertex.index()],
        }))
    }

    /// The mouse moved to `pixel`: the target is where its ray meets the plane through
    /// the vertex facing the camera.
    pub fn aim(&mut self, sim: &Simulation, camera: &Camera, eye: Point3<f64>, pixel: [f64; 2]) {
        let Ok((origin, direction)) = camera.ray(pixel) else {
            return;
        };
        let held = sim.positions()[self.vertex.index()];
        let Some(normal) = (held - eye).try_normalize(0.0) else {
            return;
        };
        let facing = direction.dot(&normal);
        if facing.abs() > 1e-9 {
            let s = (held - origin).dot(&normal) / facing;
            if s > 0.0 {
                self.target = origin + direction * s;
            }
        }
    }

    /// Move the vertex toward the target by at most [`MAX_GRAB_SPEED`] for a step of
    /// `dt`.
    pub fn pull(&self, sim: &mut Simulation, dt: f64) -> incise::Result<()> {
        let held = sim.positions()[self.vertex.index()];
        let way = self.target - held;
        let reach = MAX_GRAB_SPEED * dt;
        let to = if way.norm() > reach {
            held + way.normalize() * reach
        } else {
            self.target
        };
        sim.move_pinned(self.vertex, to)
    }

    /// Let go.
    pub fn release(self, sim: &mut Simulation) -> incise::Result<()> {
        if self.was_pinned {
            Ok(())
        } else {
            sim.unpin(self.vertex)
        }
    }
}
