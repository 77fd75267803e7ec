//! Serde snapshots of a whole simulation. Saving, loading and stepping reproduces the
//! same steps bit for bit: everything a step reads is either stored (state, masses,
//! rotations, warm start) or recomputed by a deterministic function of what is stored
//! (element rest data, stiffness values, the system's pattern in sorted order, the
//! direct solver's ordering). Loading validates every field.

use nalgebra::{Matrix3x2, Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::{RenderBuffers, SimConfig, Simulation};
use crate::fem::{Assembly, Material, ReducedSystem};
use crate::mesh::Mesh;
use crate::{Error, Result};

/// The format version this crate writes.
pub const SNAPSHOT_FORMAT: u32 = 2;

/// Everything a [`Simulation`] is, in serialisable form.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Snapshot {
    /// [`SNAPSHOT_FORMAT`] at the time of writing.
    pub format: u32,
    /// The mesh, tables exactly.
    pub mesh: Mesh,
    /// The material.
    pub material: Material,
    /// The settings.
    pub config: SimConfig,
    /// Current positions.
    pub positions: Vec<[f64; 3]>,
    /// Current velocities.
    pub velocities: Vec<[f64; 3]>,
    /// Pin flags.
    pub pinned: Vec<bool>,
    /// External forces.
    pub forces: Vec<[f64; 3]>,
    /// Lumped masses.
    pub mass: Vec<f64>,
    /// Element rotations, column-major 3 x 2.
    pub rotations: Vec<[f64; 6]>,
    /// The last solve's solution (the next solve's warm start).
    pub warm_start: Vec<f64>,
    /// The last solve's right-hand side.
    pub last_rhs: Vec<f64>,
    /// Simulated time.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Topology version.
    pub topology_version: u64,
    /// The room for cuts left when saved, if the simulation had been prepared for
    /// cutting ([`Simulation::prepare_for_cutting`]); loading prepares the copy with
    /// it. Absent (`None`) for a simulation never prepared, and in snapshots written
    /// before the field was.
    #[serde(default)]
    pub cutting_room: Option<CuttingRoom>,
}

/// How many more vertices and triangles cuts could add to a prepared simulation without
/// growing a table (what [`Simulation::prepare_for_cutting`] reserved, less what cuts
/// have used since).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CuttingRoom {
    /// Vertices.
    pub vertices: usize,
    /// Triangles.
    pub triangles: usize,
}

fn points(v: &[[f64; 3]], field: &str, n: usize) -> Result<Vec<[f64; 3]>> {
    if v.len() != n {
        return Err(Error::field(
            field,
            format!("{} given for {n} vertices", v.len()),
        ));
    }
    if let Some(i) = v.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(Error::field(format!("{field}[{i}]"), "must be finite"));
    }
    Ok(v.to_vec())
}

impl Simulation {
    /// The whole state, for saving.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            format: SNAPSHOT_FORMAT,
            mesh: self.mesh.clone(),
            material: *self.assembly.material(),
            config: self.config,
            positions: self.positions.iter().map(|p| [p.x, p.y, p.z]).collect(),
            velocities: self.velocities.iter().map(|v| [v.x, v.y, v.z]).collect(),
            pinned: self.pinned.clone(),
            forces: self.external.iter().map(|f| [f.x, f.y, f.z]).collect(),
            mass: self.assembly.mass().to_vec(),
            rotations: self
                .assembly
                .rotations()
                .map(|r| {
                    let mut a = [0.0; 6];
                    a.copy_from_slice(r.as_slice());
                    a
                })
                .collect(),
            warm_start: self.warm_start.clone(),
            last_rhs: self.last_rhs.clone(),
            time: self.time,
            steps: self.steps,
            topology_version: self.topology_version,
            cutting_room: self.room_target.map(|(vertices, triangles)| CuttingRoom {
                vertices: vertices.saturating_sub(self.mesh.vertex_count()),
                triangles: triangles.saturating_sub(self.mesh.triangle_count()),
            }),
        }
    }

    /// A simulation from a snapshot, validated field by field. A snapshot of a
    /// simulation prepared for cutting loads prepared, with the room it had left
    /// ([`Snapshot::cutting_room`]), so its next cut costs what it would have in the
    /// original.
    pub fn from_snapshot(s: Snapshot) -> Result<Simulation> {
        if s.format != SNAPSHOT_FORMAT {
            return Err(Error::field(
                "format",
                format!("is {}, this version reads {SNAPSHOT_FORMAT}", s.format),
            ));
        }
        s.material.validate().map_err(|e| e.within("material"))?;
        s.config.validate().map_err(|e| e.within("config"))?;
        let n = s.mesh.vertex_count();
        let positions: Vec<Point3<f64>> = points(&s.positions, "positions", n)?
            .into_iter()
            .map(Point3::from)
            .collect();
        let velocities: Vec<Vector3<f64>> = points(&s.velocities, "velocities", n)?
            .into_iter()
            .map(Vector3::from)
            .collect();
        let external: Vec<Vector3<f64>> = points(&s.forces, "forces", n)?
            .into_iter()
            .map(Vector3::from)
            .collect();
        if s.pinned.len() != n {
            return Err(Error::field("pinned", "needs one flag per vertex"));
        }
        if !(s.time.is_finite()) {
            return Err(Error::field("time", "must be finite"));
        }
        if s.warm_start
            .iter()
            .chain(&s.last_rhs)
            .any(|x| !x.is_finite())
        {
            return Err(Error::field("warm_start", "must be finite"));
        }
        let mut assembly = Assembly::new(&s.mesh, &s.material, &positions)?;
        assembly.restore(
            s.mass,
            s.rotations
                .iter()
                .map(|r| Matrix3x2::from_column_slice(r))
                .collect(),
        )?;
        let mut buffers = RenderBuffers::default();
        buffers.update(&s.mesh, &positions, true);
        let room = s.cutting_room;
        let mut sim = Simulation {
            solver: s
                .config
                .solver
                .build()
                .map_err(|e| e.within("config.solver"))?,
            mesh: s.mesh,
            cutter: crate::cut::Cutter::new(),
            config: s.config,
            positions,
            velocities,
            pinned: s.pinned,
            pinned_ids: None,
            pins_version: 0,
            external,
            assembly,
            system: ReducedSystem::default(),
            warm_start: s.warm_start,
            last_rhs: s.last_rhs,
            buffers,
            topology_version: s.topology_version,
            events: Vec::new(),
            progressive: Vec::new(),
            drags: Vec::new(),
            next_cut_handle: 0,
            tear_delta: None,
            room_target: None,
            time: s.time,
            steps: s.steps,
        };
        if let Some(room) = room {
            sim.prepare_for_cutting(room.vertices, room.triangles)
                .map_err(|e| e.within("cutting_room"))?;
        }
        Ok(sim)
    }
}
