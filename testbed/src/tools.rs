//! What the mouse does to the sheet: a drag cuts, the crack following the blade frame by
//! frame across the moving surface, and a right-drag grabs a vertex and pulls it.

use incise::{Camera, CutHandle, CutReport, Simulation, VertexId};
use nalgebra::Point3;

/// Fastest a grabbed vertex follows the mouse, m/s: a jerk of the mouse must not fling
/// the sheet through itself in one step.
const MAX_GRAB_SPEED: f64 = 3.0;

/// A cut being dragged: the library's cut dragged on screen
/// ([`Simulation::begin_drag_cut`]), the crack following each move of the mouse (in
/// material space on a sheet, along the surface on any other model).
#[derive(Clone, Debug)]
pub struct DragCut {
    /// The cut.
    handle: CutHandle,
    /// The stroke on screen, for drawing it.
    pixels: Vec<[f64; 2]>,
}

impl DragCut {
    /// Start a drag at `pixel`.
    pub fn begin(
        sim: &mut Simulation,
        camera: &Camera,
        pixel: [f64; 2],
    ) -> incise::Result<DragCut> {
        let handle = sim.begin_drag_cut(&camera.view_projection, camera.viewport, pixel)?;
        Ok(DragCut {
            handle,
            pixels: vec![pixel],
        })
    }

    /// The stroke on screen so far.
    pub fn pixels(&self) -> &[[f64; 2]] {
        &self.pixels
    }

    /// The stroke reached `pixel`: the crack grows toward it.
    pub fn extend(
        &mut self,
        sim: &mut Simulation,
        camera: &Camera,
        pixel: [f64; 2],
    ) -> incise::Result<Option<CutReport>> {
        self.pixels.push(pixel);
        sim.drag_cut_to(self.handle, &camera.view_projection, camera.viewport, pixel)
            .map(Some)
    }

    /// The stroke ended (its last move already taken in by [`DragCut::extend`]): finish
    /// the cut. The report is the end's own stretch (none left when the blade stopped at
    /// its last move).
    pub fn end(self, sim: &mut Simulation) -> incise::Result<Option<CutReport>> {
        sim.end_cut(self.handle).map(Some)
    }

    /// Give up the drag (after a refused move): the crack made so far stays.
    pub fn abandon(self, sim: &mut Simulation) {
        let _ = sim.end_cut(self.handle);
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
