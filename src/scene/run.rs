//! Running a scene: build, run, and collect every output file in memory.

use std::path::Path;

use super::paths::ResolvedCut;
use nalgebra::Vector3;

use super::report::{ConditionReport, CutEntry, EnergyReport, EventEntry, Report, StepsReport};
use super::schema::{CutSpec, MeshSpec, Scene, Side};
use crate::mesh::{Mesh, ObjInput, VertexId};
use crate::sim::{SimConfig, Simulation};
use crate::solve::{CONDITION_ESTIMATE_LIMIT, estimate_condition};
use crate::{Error, Result};

/// How far from a side's line, relative to the sheet's extent, a vertex still lies on
/// that side (a pinned edge): the rounding of a generated or loaded grid's coordinates,
/// far below any element's size.
const PIN_SIDE_TOLERANCE: f64 = 1e-9;

/// Everything a run produces, held in memory until [`RunOutput::write_to`].
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// The report.
    pub report: Report,
    /// The final mesh.
    pub mesh: Mesh,
    /// Pinned vertices, sorted.
    pub pinned: Vec<VertexId>,
    /// Output files: name and contents.
    pub files: Vec<(String, String)>,
}

impl Scene {
    /// Parse, validate and run a scene file; relative paths in it resolve against the
    /// file's folder.
    pub fn run_file(path: impl AsRef<Path>) -> Result<RunOutput> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let scene = Scene::from_json_str(&text)?;
        scene.run(path.parent().unwrap_or(Path::new(".")))
    }

    /// The extension of progressive cut `spec` due at step `k` (its first begins it, its
    /// last ends it): the path up to the fraction of its parameter the step has reached.
    fn extend_progressive(
        &self,
        sim: &mut Simulation,
        spec: &CutSpec,
        resolved: ResolvedCut,
        handle: &mut Option<crate::sim::CutHandle>,
        k: usize,
    ) -> Result<crate::cut::CutReport> {
        let (space, path) = match resolved {
            ResolvedCut::Material(path) => (crate::sim::CutSpace::Material, path),
            ResolvedCut::Uv(path) => (crate::sim::CutSpace::Uv, path),
            _ => {
                return Err(Error::NotSupported {
                    field: "frames".into(),
                    reason: "progressive cuts are drawn in material or texture space".into(),
                });
            }
        };
        let frames = spec.frame_count();
        let done = k + 1 - spec.at_step;
        let h = match *handle {
            Some(h) => h,
            None => {
                let h = sim.begin_cut(space, path.clone())?;
                *handle = Some(h);
                h
            }
        };
        if done >= frames {
            return sim.end_cut(h);
        }
        let n = path.segments().len();
        let g = n as f64 * done as f64 / frames as f64;
        let segment = (g as usize).min(n - 1);
        let to = crate::curve::PathParam {
            segment,
            t: (g - segment as f64).clamp(0.0, 1.0),
        };
        sim.extend_cut(h, to)
    }

    /// Validate and run the scene; `base` is the folder relative mesh paths start from.
    pub fn run(&self, base: &Path) -> Result<RunOutput> {
        self.validate()?;
        let (mesh, input) = self.build_mesh(base)?;
        let pinned = self.pinned_vertices(&mesh)?;
        let mut moving: Vec<MovingGroup> = self
            .pin_groups(&mesh)?
            .into_iter()
            .zip(&self.pins)
            .enumerate()
            .filter_map(|(pin, (vertices, spec))| {
                spec.velocity.map(|v| MovingGroup {
                    pin,
                    vertices,
                    velocity: Vector3::from(v),
                })
            })
            .collect();
        let config = SimConfig {
            gravity: Vector3::from(self.gravity),
            solver: self.solver.settings(),
            cut: self.cut_options(),
            ground: None,
            ..SimConfig::default()
        };
        let mut sim = Simulation::new(mesh, self.material, config)?;
        sim.set_pinned(&pinned, true)
            .map_err(|e| Error::field("pins", e.to_string()))?;
        let mut cut_entries: Vec<CutEntry> = Vec::with_capacity(self.cuts.len());
        let mut step_times = Vec::with_capacity(self.steps);
        let mut iterations = Vec::with_capacity(self.steps);
        // Events are reported when the material tears (the cuts' own are in their entries).
        let mut events: Option<Vec<EventEntry>> = self.material.strength.map(|_| Vec::new());
        let mut first_cut_step = None;
        let mut last_cut_step = None;
        let mut condition_before = None;
        // The entry and the progressive cut of each scene cut, once begun.
        let mut entry_of: Vec<Option<usize>> = vec![None; self.cuts.len()];
        let mut handles: Vec<Option<crate::sim::CutHandle>> = vec![None; self.cuts.len()];
        for k in 0..=self.steps {
            let mut cut_now = Vec::new();
            let active = |c: &CutSpec| c.at_step <= k && k < c.at_step + c.frame_count();
            for (i, spec) in self.cuts.iter().enumerate().filter(|(_, c)| active(c)) {
                let field = format!("cuts[{i}]");
                let resolved = spec.resolve().map_err(|e| e.within(&field))?;
                if first_cut_step.is_none() {
                    condition_before = self.condition_number(&mut sim)?;
                    first_cut_step = Some(k);
                }
                last_cut_step = Some(k);
                if spec.frame_count() > 1 {
                    let r = self
                        .extend_progressive(&mut sim, spec, resolved, &mut handles[i], k)
                        .map_err(|e| Error::field(&field, e.to_string()))?;
                    let at = *entry_of[i].get_or_insert_with(|| {
                        cut_entries.push(CutEntry::progressive(spec.at_step));
                        cut_entries.len() - 1
                    });
                    cut_entries[at].extend(&r);
                    for group in &mut moving {
                        group.follow(&r.delta);
                    }
                    cut_now.push(at);
                    continue;
                }
                let r = match resolved {
                    ResolvedCut::Material(path) => sim.cut(&path),
                    ResolvedCut::Screen(camera, _, layers) => sim.cut_screen_layers(
                        &camera.view_projection,
                        camera.viewport,
                        spec.clicks.as_deref().unwrap_or(&[]),
                        layers,
                    ),
                    ResolvedCut::Blade(blade) => sim.cut_blade(&blade),
                    ResolvedCut::Uv(path) => sim.cut_uv(std::slice::from_ref(&path)),
                }
                .map_err(|e| Error::field(&field, e.to_string()))?;
                for group in &mut moving {
                    group.follow(&r.delta);
                }
                cut_now.push(cut_entries.len());
                cut_entries.push(CutEntry::from_report(spec.at_step, &r));
            }
            if k == self.steps {
                break;
            }
            for group in &moving {
                group.drag(&mut sim, self.dt).map_err(|e| {
                    Error::field(format!("pins[{}].velocity", group.pin), e.to_string())
                })?;
            }
            let r = sim
                .step(self.dt)
                .map_err(|e| Error::field(format!("steps[{k}]"), e.to_string()))?;
            // A step that tore the sheet made vertices too.
            if let Some(delta) = sim.take_tear_delta() {
                for group in &mut moving {
                    group.follow(&delta);
                }
            }
            if let Some(events) = events.as_mut() {
                for event in sim.poll_events() {
                    let kind = match event {
                        crate::sim::SimEvent::Tore { .. } => "tear",
                        crate::sim::SimEvent::PiecesChanged { .. } => "pieces",
                        crate::sim::SimEvent::TopologyChanged { .. }
                        | crate::sim::SimEvent::CrackGrew { .. } => continue,
                    };
                    events.push(EventEntry {
                        step: k,
                        kind: kind.to_string(),
                    });
                }
            }
            step_times.push(r.time_ms);
            iterations.push(r.solve.iterations);
            for i in cut_now {
                // A progressive cut's entry ends with the step after its last extension.
                let entry = &mut cut_entries[i];
                entry.next_step_ms = Some(r.time_ms);
                if let Some(extension) = entry.extensions.as_mut().and_then(|e| e.last_mut()) {
                    extension.next_step_ms = Some(r.time_ms);
                }
            }
        }
        // The last solve's error first: the condition estimate rebuilds the system.
        let relative_error = sim.last_solve_relative_error()?;
        let condition_final = self.condition_number(&mut sim)?;
        let energy = sim.energy();
        let mut report = Report::of_mesh(sim.mesh(), pinned.len());
        report.input = input;
        report.cuts = cut_entries;
        report.events = events;
        report.steps = StepsReport::measured(
            &step_times,
            &iterations,
            first_cut_step,
            last_cut_step,
            relative_error,
        );
        report.condition_number = ConditionReport {
            before_first_cut: condition_before.or(if first_cut_step.is_none() {
                condition_final
            } else {
                None
            }),
            final_: condition_final,
        };
        report.energy = Some(EnergyReport {
            kinetic: energy.kinetic,
            elastic: energy.elastic,
            gravitational: energy.gravitational,
        });
        let mut files = vec![
            (
                "report.json".to_string(),
                serde_json::to_string_pretty(&report)
                    .map_err(|e| Error::field("report", e.to_string()))?
                    + "\n",
            ),
            ("rest.obj".into(), sim.mesh().to_obj()),
            (
                "deformed.obj".into(),
                sim.mesh().to_obj_with_positions(sim.positions())?,
            ),
        ];
        if self.dump.stiffness {
            files.push((
                "stiffness.mtx".into(),
                sim.assembly().stiffness_matrix().to_matrix_market(),
            ));
        }
        if self.dump.mass {
            files.push((
                "mass.mtx".into(),
                sim.assembly().mass_matrix().to_matrix_market(),
            ));
        }
        if self.dump.system {
            // The last step's matrix; with no steps, the one the first step would solve.
            let system = if self.steps == 0 {
                sim.linear_system(self.dt)?.to_matrix_market()
            } else {
                sim.system_matrix().to_matrix_market()
            };
            files.push(("system.mtx".into(), system));
        }
        Ok(RunOutput {
            report,
            mesh: sim.mesh().clone(),
            pinned,
            files,
        })
    }

    /// The condition number of the system a step would solve now, estimated by Lanczos
    /// (300 steps at most); `None` above the estimator's size limit or for an empty
    /// system (every vertex pinned).
    fn condition_number(&self, sim: &mut Simulation) -> Result<Option<f64>> {
        let a = sim.linear_system(self.dt)?;
        if a.n() == 0 || a.n() > CONDITION_ESTIMATE_LIMIT {
            return Ok(None);
        }
        Ok(Some(
            estimate_condition(a, 300)
                .map_err(|e| e.within("condition_number"))?
                .condition_number,
        ))
    }

    fn build_mesh(&self, base: &Path) -> Result<(Mesh, Option<ObjInput>)> {
        match &self.mesh {
            MeshSpec::Grid {
                nx,
                ny,
                width,
                height,
            } => Mesh::grid(*nx, *ny, *width, *height)
                .map(|m| (m, None))
                .map_err(|e| e.within("mesh")),
            MeshSpec::Disc { radius, rings } => Mesh::disc(*radius, *rings)
                .map(|m| (m, None))
                .map_err(|e| e.within("mesh")),
            MeshSpec::Obj(file) => Mesh::read_obj_file(base.join(file))
                .map(|(m, input)| (m, Some(input)))
                .map_err(|e| match e {
                    Error::Obj { line, reason } => {
                        Error::field("mesh.obj", format!("{file} line {line}: {reason}"))
                    }
                    Error::Io { message, .. } => {
                        Error::field("mesh.obj", format!("{file}: {message}"))
                    }
                    other => Error::field("mesh.obj", format!("{file}: {other}")),
                }),
        }
    }

    /// The vertices a scene's pins name: a side of the sheet is the vertices within
    /// [`PIN_SIDE_TOLERANCE`] of the sheet's extent of that side's line.
    fn pinned_vertices(&self, mesh: &Mesh) -> Result<Vec<VertexId>> {
        let mut out: Vec<VertexId> = self.pin_groups(mesh)?.into_iter().flatten().collect();
        out.sort_unstable();
        out.dedup();
        Ok(out)
    }

    /// Each pin group's vertices, in the order of `pins`.
    fn pin_groups(&self, mesh: &Mesh) -> Result<Vec<Vec<VertexId>>> {
        let p = mesh.positions();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for q in p {
            for k in 0..2 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let tol = PIN_SIDE_TOLERANCE * extent;
        let mut groups = Vec::new();
        for (i, pin) in self.pins.iter().enumerate() {
            let mut out = Vec::new();
            if let Some(side) = pin.edge {
                let (axis, target) = match side {
                    Side::Top => (1, hi[1]),
                    Side::Bottom => (1, lo[1]),
                    Side::Left => (0, lo[0]),
                    Side::Right => (0, hi[0]),
                };
                out.extend(
                    (0..p.len())
                        .filter(|&v| (p[v][axis] - target).abs() <= tol)
                        .map(VertexId::from_index),
                );
            }
            for (k, &id) in pin.vertices.iter().flatten().enumerate() {
                if id >= mesh.vertex_count() as u64 {
                    return Err(Error::field(
                        format!("pins[{i}].vertices[{k}]"),
                        format!(
                            "vertex {id} does not exist (the mesh has {})",
                            mesh.vertex_count()
                        ),
                    ));
                }
                out.push(VertexId(id as u32));
            }
            out.sort_unstable();
            out.dedup();
            groups.push(out);
        }
        Ok(groups)
    }
}

/// A pin group dragged at a velocity, with the vertices that belong to it now (a cut
/// that splits one of them, or makes a vertex between two of them, adds the new one).
struct MovingGroup {
    /// Its index in `pins`.
    pin: usize,
    vertices: Vec<VertexId>,
    velocity: Vector3<f64>,
}

impl MovingGroup {
    /// Take in the vertices `delta` made from the group's own: copies split from one, and
    /// crossings between two (which the simulation pins too).
    fn follow(&mut self, delta: &crate::mesh::MeshDelta) {
        use crate::mesh::VertexSource;
        for nv in &delta.new_vertices {
            let inside = |v: &VertexId| self.vertices.binary_search(v).is_ok();
            let joins = match nv.source {
                VertexSource::SplitFrom { from } => inside(&from),
                VertexSource::OnEdge { a, b, .. } => inside(&a) && inside(&b),
                VertexSource::Inside { .. } => false,
            };
            if joins {
                let at = self.vertices.binary_search(&nv.id).unwrap_or_else(|e| e);
                self.vertices.insert(at, nv.id);
            }
        }
    }

    /// Move the group by its velocity over `dt`.
    fn drag(&self, sim: &mut Simulation, dt: f64) -> Result<()> {
        for &v in &self.vertices {
            let x = sim.positions()[v.index()];
            sim.move_pinned(v, x + self.velocity * dt)?;
        }
        Ok(())
    }
}

impl RunOutput {
    /// Write every output file into `dir` (created if missing). Each file is written to a
    /// temporary name first and renamed into place only when all were written, so an
    /// interrupted write leaves no half-written output.
    pub fn write_to(&self, dir: &Path) -> Result<()> {
        let io = |path: &Path, e: std::io::Error| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let mut staged = Vec::new();
        for (name, contents) in &self.files {
            let tmp = dir.join(format!(".{name}.partial"));
            if let Err(e) = std::fs::write(&tmp, contents) {
                for (t, _) in &staged {
                    let _ = std::fs::remove_file(t);
                }
                let _ = std::fs::remove_file(&tmp);
                return Err(io(&tmp, e));
            }
            staged.push((tmp, dir.join(name)));
        }
        for (tmp, target) in &staged {
            std::fs::rename(tmp, target).map_err(|e| io(target, e))?;
        }
        Ok(())
    }
}
