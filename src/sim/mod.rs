//! The one type a game loop or a surgical simulator holds: [`Simulation`] owns the mesh,
//! the state (positions, velocities, pins, forces), the assembled membrane and the
//! solver, and keeps them consistent through steps and cuts.
//!
//! Builds on every other module; nothing else imports it.

mod buffers;
mod config;
mod drag_cut;
mod pick;
mod progressive;
mod screen_cut;
mod screen_projection;
mod settings;
mod snapshot;
mod state;
mod step;
mod tear_reach;
mod tearing;

pub use buffers::RenderBuffers;
pub use config::SimConfig;
pub use pick::RayHit;
pub use progressive::{CutHandle, CutSpace};
pub use screen_cut::ScreenLayers;
pub use snapshot::{CuttingRoom, SNAPSHOT_FORMAT, Snapshot};
pub use step::{Energy, StepReport};

use nalgebra::{Point3, Vector3};

use crate::cut::Cutter;
use crate::fem::{Assembly, Material, ReducedSystem};
use crate::mesh::{Mesh, VertexId};
use crate::solve::LinearSolver;
use crate::{Error, Result};

/// Something a game loop may want to react to, collected until
/// [`Simulation::poll_events`] takes them.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum SimEvent {
    /// A cut changed the mesh: index buffers and vertex counts changed.
    TopologyChanged {
        /// The new [`Simulation::topology_version`].
        version: u64,
    },
    /// A progressive cut's crack grew by a stretch (`Simulation::extend_cut`).
    CrackGrew {
        /// The progressive cut.
        handle: CutHandle,
    },
    /// The sheet tore where a step left it above its material's strength.
    Tore {
        /// The torn (most stressed) triangle, before the tear.
        triangle: crate::mesh::TriangleId,
        /// Its largest principal stress, Pa.
        stress: f64,
        /// Pieces before the tear.
        pieces_before: usize,
        /// Pieces after it.
        pieces_after: usize,
    },
    /// A cut changed the number of pieces (connected components, each its own body).
    PiecesChanged {
        /// Pieces before.
        before: usize,
        /// Pieces after.
        after: usize,
    },
}

/// A cuttable sheet simulated with the co-rotational membrane and implicit Euler.
#[derive(Debug)]
pub struct Simulation {
    mesh: Mesh,
    /// The cutter's broad phase and pieces, kept beside the mesh across cuts.
    cutter: Cutter,
    config: SimConfig,
    positions: Vec<Point3<f64>>,
    velocities: Vec<Vector3<f64>>,
    pinned: Vec<bool>,
    /// The pinned vertices in id order, listed on first use after the pins changed (so a
    /// cut does not look through every vertex for them); `None` until then.
    pinned_ids: Option<Vec<u32>>,
    pins_version: u64,
    external: Vec<Vector3<f64>>,
    assembly: Assembly,
    system: ReducedSystem,

    solver: Box<dyn LinearSolver>,
    warm_start: Vec<f64>,
    last_rhs: Vec<f64>,
    buffers: RenderBuffers,
    topology_version: u64,
    events: Vec<SimEvent>,
    /// Progressive cuts in progress (not carried by a snapshot), and the next handle.
    progressive: Vec<progressive::Progressive>,
    /// Cuts dragged on screen in progress (their progressive cuts, once begun, are in
    /// `progressive` under the same handle).
    drags: Vec<drag_cut::Drag>,
    next_cut_handle: u32,
    /// The last step's tear, until the scene runner takes it.
    tear_delta: Option<crate::mesh::MeshDelta>,
    /// The vertex and triangle counts [`Simulation::prepare_for_cutting`] reserved room
    /// up to (`None` until it is called), so a snapshot can say how much room was left.
    room_target: Option<(usize, usize)>,
    time: f64,
    steps: u64,
}

impl Simulation {
    /// A simulation of `mesh` at rest (current positions = rest positions, zero
    /// velocity, nothing pinned).
    pub fn new(mesh: Mesh, material: Material, config: SimConfig) -> Result<Simulation> {
        material.validate().map_err(|e| e.within("material"))?;
        config.validate().map_err(|e| e.within("config"))?;
        mesh.check_conformity()?;
        let positions = mesh.positions().to_vec();
        let assembly = Assembly::new(&mesh, &material, &positions)?;
        let n = mesh.vertex_count();
        let mut buffers = RenderBuffers::default();
        buffers.update(&mesh, &positions, true);
        Ok(Simulation {
            solver: config
                .solver
                .build()
                .map_err(|e| e.within("config.solver"))?,
            mesh,
            cutter: Cutter::new(),
            config,
            positions,
            velocities: vec![Vector3::zeros(); n],
            pinned: vec![false; n],
            pinned_ids: None,
            pins_version: 0,
            external: vec![Vector3::zeros(); n],
            assembly,
            system: ReducedSystem::default(),
            warm_start: Vec::new(),
            last_rhs: Vec::new(),
            buffers,
            topology_version: 0,
            events: Vec::new(),
            progressive: Vec::new(),
            drags: Vec::new(),
            next_cut_handle: 0,
            tear_delta: None,
            room_target: None,
            time: 0.0,
            steps: 0,
        })
    }

    /// The mesh (rest geometry and topology).
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The material.
    pub fn material(&self) -> &Material {
        self.assembly.material()
    }

    /// The settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Current positions, one per vertex.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    /// Current velocities, one per vertex.
    pub fn velocities(&self) -> &[Vector3<f64>] {
        &self.velocities
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.steps
    }

    /// The assembled membrane (mass, stiffness blocks, forces at the last step).
    pub fn assembly(&self) -> &Assembly {
        &self.assembly
    }

    /// Render buffers of the current state, updated by every step and cut.
    pub fn render_buffers(&self) -> &RenderBuffers {
        &self.buffers
    }

    /// Changes whenever a cut changes the topology (and so the index buffer).
    pub fn topology_version(&self) -> u64 {
        self.topology_version
    }

    /// Make the next cuts cost only what they change: build the cutter's broad phase and
    /// piece labels now ([`crate::Cutter::prepare`]) and reserve room for this many
    /// more vertices and triangles in the mesh, the matrices and the per-vertex state, so
    /// that no table is reallocated (and no block index rehashed) inside the frame of a
    /// cut. Without it the first cut pays for both. A snapshot records the room left, and
    /// [`Simulation::from_snapshot`] prepares the copy alike.
    ///
    /// An `Err` naming the count when the room cannot be had (too large to address, or
    /// out of memory); the simulation's state is unchanged either way.
    pub fn prepare_for_cutting(&mut self, vertices: usize, triangles: usize) -> Result<()> {
        self.cutter.prepare(&self.mesh);
        self.pinned_ids();
        self.mesh.reserve(vertices, triangles)?;
        self.cutter.reserve(&self.mesh, vertices, triangles)?;
        self.assembly.reserve(vertices, triangles)?;
        let refused = |_| Error::cannot_reserve("vertices", vertices);
        for v in [&mut self.external, &mut self.velocities] {
            v.try_reserve(vertices).map_err(refused)?;
        }
        self.positions.try_reserve(vertices).map_err(refused)?;
        self.pinned.try_reserve(vertices).map_err(refused)?;
        self.buffers.reserve(vertices, triangles)?;
        let target = (
            self.mesh.vertex_count().saturating_add(vertices),
            self.mesh.triangle_count().saturating_add(triangles),
        );
        self.room_target = Some(match self.room_target {
            Some((v, t)) => (v.max(target.0), t.max(target.1)),
            None => target,
        });
        Ok(())
    }

    /// Take the events collected since the last call.
    pub fn poll_events(&mut self) -> Vec<SimEvent> {
        std::mem::take(&mut self.events)
    }

    /// Connected components, each its own body.
    pub fn piece_count(&mut self) -> usize {
        self.cutter.piece_count(&self.mesh)
    }

    /// The pinned vertices in id order (listed now if the pins changed since).
    fn pinned_ids(&mut self) -> &[u32] {
        let pinned = &self.pinned;
        self.pinned_ids.get_or_insert_with(|| {
            (0..pinned.len() as u32)
                .filter(|&v| pinned[v as usize])
                .collect()
        })
    }

    fn check_vertex(&self, v: VertexId) -> Result<()> {
        if v.index() < self.positions.len() {
            Ok(())
        } else {
            Err(Error::NoSuchItem {
                kind: "vertex",
                id: v.0,
                count: self.positions.len(),
            })
        }
    }

    /// Pin vertex `v` where it is now (a Dirichlet condition: its DOFs leave the system).
    pub fn pin(&mut self, v: VertexId) -> Result<()> {
        self.set_pinned(&[v], true)
    }

    /// Release vertex `v`.
    pub fn unpin(&mut self, v: VertexId) -> Result<()> {
        self.set_pinned(&[v], false)
    }

    /// Pin or release all of `vertices`; nothing changes if one is out of range.
    pub fn set_pinned(&mut self, vertices: &[VertexId], pinned: bool) -> Result<()> {
        for (i, &v) in vertices.iter().enumerate() {
            self.check_vertex(v)
                .map_err(|e| Error::field(format!("vertices[{i}]"), e.to_string()))?;
        }
        for &v in vertices {
            self.pinned[v.index()] = pinned;
            if pinned {
                self.velocities[v.index()] = Vector3::zeros();
            }
        }
        self.pins_version += 1;
        self.pinned_ids = None;
        Ok(())
    }

    /// Whether `v` is pinned (false for ids out of range).
    pub fn is_pinned(&self, v: VertexId) -> bool {
        self.pinned.get(v.index()).copied().unwrap_or(false)
    }

    /// Move a pinned vertex (a grabbed handle) to `position`; the next step sees it there.
    pub fn move_pinned(&mut self, v: VertexId, position: Point3<f64>) -> Result<()> {
        self.check_vertex(v)?;
        if !self.pinned[v.index()] {
            return Err(Error::edit(format!("vertex {v}"), "is not pinned"));
        }
        if let Some(axis) = position.iter().position(|c| !c.is_finite()) {
            return Err(Error::NonFiniteCoordinate {
                vertex: v.index(),
                axis: ["x", "y", "z"][axis],
                value: position[axis],
            });
        }
        self.positions[v.index()] = position;
        Ok(())
    }

    /// Set the external force on vertex `v` (N), kept until changed.
    pub fn set_force(&mut self, v: VertexId, force: Vector3<f64>) -> Result<()> {
        self.check_vertex(v)?;
        if let Some(axis) = force.iter().position(|c| !c.is_finite()) {
            return Err(Error::field(
                format!("force[{v}].{}", ["x", "y", "z"][axis]),
                "must be finite",
            ));
        }
        self.external[v.index()] = force;
        Ok(())
    }

    /// Remove every external force.
    pub fn clear_forces(&mut self) {
        self.external.fill(Vector3::zeros());
    }
}
