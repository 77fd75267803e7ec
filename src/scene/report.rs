//! `report.json`: every number in it is measured in the run that writes it; what this
//! version does not compute yet is `null`, never a placeholder figure.

use serde::{Deserialize, Serialize};

use crate::mesh::Mesh;

/// Aspect ratio statistics of the final mesh.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AspectRatioReport {
    /// Mean.
    pub mean: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

/// Area ratio statistics of the final mesh.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AreaRatioReport {
    /// Mean.
    pub mean: f64,
    /// Minimum.
    pub min: f64,
}

/// Step timings, in milliseconds.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct StepTimes {
    /// Median over all steps.
    pub median: Option<f64>,
    /// Maximum over all steps.
    pub max: Option<f64>,
    /// Median of the steps before the first cut.
    pub median_before_first_cut: Option<f64>,
    /// Median of the steps after the last cut.
    pub median_after_last_cut: Option<f64>,
}

/// What the time steps did.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct StepsReport {
    /// Steps run.
    pub count: usize,
    /// Wall times.
    pub time_ms: StepTimes,
    /// Solver iterations (median, max).
    pub iterations: Option<IterationStats>,
    /// Relative error of the last solve against the direct solution.
    pub relative_error: Option<f64>,
}

/// Solver iteration counts.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct IterationStats {
    /// Median.
    pub median: usize,
    /// Maximum.
    pub max: usize,
}

/// Energies of the final state, J.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyReport {
    /// ½ Σ m |v|².
    pub kinetic: f64,
    /// Co-rotational elastic energy.
    pub elastic: f64,
    /// -Σ m g·x (an extension of the contract).
    pub gravitational: f64,
}

fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

impl StepsReport {
    /// The steps part of a report: `times[k]` and `iterations[k]` of step k; cuts
    /// happened after `first_cut` and `last_cut` steps.
    pub fn measured(
        times: &[f64],
        iterations: &[usize],
        first_cut: Option<usize>,
        last_cut: Option<usize>,
        relative_error: Option<f64>,
    ) -> StepsReport {
        let mut sorted_iterations = iterations.to_vec();
        sorted_iterations.sort_unstable();
        StepsReport {
            count: times.len(),
            time_ms: StepTimes {
                median: median(times),
                max: times.iter().copied().reduce(f64::max),
                median_before_first_cut: median(&times[..first_cut.unwrap_or(0).min(times.len())]),
                median_after_last_cut: median(
                    &times[last_cut.map_or(times.len(), |k| k.min(times.len()))..],
                ),
            },
            iterations: (!iterations.is_empty()).then(|| IterationStats {
                median: sorted_iterations[sorted_iterations.len() / 2],
                max: sorted_iterations[sorted_iterations.len() - 1],
            }),
            relative_error,
        }
    }
}

/// Condition numbers of the system matrix.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct ConditionReport {
    /// Before the first cut.
    pub before_first_cut: Option<f64>,
    /// At the end of the run.
    #[serde(rename = "final")]
    pub final_: Option<f64>,
}

/// Phase times of one cut, milliseconds; `null` for phases this version does not run.
#[derive(Copy, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CutTimes {
    /// Broad phase and crossings.
    pub locate: f64,
    /// Plan and conditional Delaunay, with the index replacement.
    pub triangulate: f64,
    /// Opening the crack.
    pub separate: f64,
    /// Bisection refinement (`null` when it is off).
    pub refine: Option<f64>,
    /// Incremental assembly of the matrices.
    pub assemble: Option<f64>,
    /// From path to a mesh ready to step.
    pub total: f64,
}

/// One cut of the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CutEntry {
    /// Applied after this many steps.
    pub at_step: usize,
    /// Triangles re-triangulated.
    pub crossed_triangles: usize,
    /// Net new triangles.
    pub new_triangles: usize,
    /// New vertices.
    pub new_vertices: usize,
    /// Pieces after the cut (an extension of the contract).
    pub pieces: usize,
    /// Largest distance from the path to the crack standing for it.
    pub max_deviation: f64,
    /// Phase times.
    pub time_ms: CutTimes,
    /// The step right after the cut (`null` when no step follows it; after a
    /// progressive cut's last extension).
    pub next_step_ms: Option<f64>,
    /// A progressive cut's extensions, in order (absent for a cut made at once).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extensions: Option<Vec<ExtensionEntry>>,
}

/// One extension of a progressive cut.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExtensionEntry {
    /// The extension's cut, ms (locate to assembly).
    pub time_ms: f64,
    /// The step right after it (`null` when no step follows it).
    pub next_step_ms: Option<f64>,
}

impl CutEntry {
    /// The entry of a progressive cut before its first extension.
    pub fn progressive(at_step: usize) -> CutEntry {
        CutEntry {
            at_step,
            crossed_triangles: 0,
            new_triangles: 0,
            new_vertices: 0,
            pieces: 0,
            max_deviation: 0.0,
            time_ms: CutTimes::default(),
            next_step_ms: None,
            extensions: Some(Vec::new()),
        }
    }

    /// Take in a progressive cut's next extension: counts summed, the pieces and the
    /// phase times of the latest, the total the sum of the extensions'.
    pub fn extend(&mut self, r: &crate::cut::CutReport) {
        let mut next = CutEntry::from_report(self.at_step, r);
        next.crossed_triangles += self.crossed_triangles;
        next.new_triangles += self.new_triangles;
        next.new_vertices += self.new_vertices;
        next.max_deviation = next.max_deviation.max(self.max_deviation);
        let mut extensions = self.extensions.take().unwrap_or_default();
        extensions.push(ExtensionEntry {
            time_ms: r.time_ms.total,
            next_step_ms: None,
        });
        next.time_ms.total = extensions.iter().map(|e| e.time_ms).sum();
        next.extensions = Some(extensions);
        *self = next;
    }
}

impl CutEntry {
    /// The entry of a cut report.
    pub fn from_report(at_step: usize, r: &crate::cut::CutReport) -> CutEntry {
        CutEntry {
            at_step,
            crossed_triangles: r.crossed_triangles,
            new_triangles: r.new_triangles,
            new_vertices: r.new_vertices,
            pieces: r.pieces,
            max_deviation: r.max_deviation,
            time_ms: CutTimes {
                locate: r.time_ms.locate,
                triangulate: r.time_ms.triangulate,
                separate: r.time_ms.separate,
                refine: r.refine.as_ref().map(|_| r.time_ms.refine),
                assemble: Some(r.time_ms.assemble),
                total: r.time_ms.total,
            },
            next_step_ms: None,
            extensions: None,
        }
    }
}

/// The run report (`report.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// Vertices of the final mesh.
    pub vertices: usize,
    /// Triangles of the final mesh.
    pub triangles: usize,
    /// Connected components (pieces).
    pub components: usize,
    /// Whether the final mesh passes the conformity check.
    pub conformal: bool,
    /// Total rest area, m².
    pub rest_area: f64,
    /// Aspect ratio statistics.
    pub aspect_ratio: AspectRatioReport,
    /// Area ratio statistics.
    pub area_ratio: AreaRatioReport,
    /// Smallest angle of any triangle, degrees.
    pub min_angle_deg: f64,
    /// Number of pinned vertices (an extension of the contract).
    pub pinned: usize,
    /// One entry per cut, in the order applied.
    pub cuts: Vec<CutEntry>,
    /// Time steps.
    pub steps: StepsReport,
    /// Condition numbers (`null` where not estimated: see docs/scene-format.md).
    pub condition_number: ConditionReport,
    /// Energies at the end of the run.
    pub energy: Option<EnergyReport>,
    /// What an OBJ mesh held as read, before any cut (absent for a generated mesh).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub input: Option<crate::mesh::ObjInput>,
    /// What happened during the run when the material tears (`material.strength`): each
    /// tear and each change of the piece count, with the step after which it happened.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub events: Option<Vec<EventEntry>>,
}

/// One event of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EventEntry {
    /// The step after which it happened (0-based).
    pub step: usize,
    /// `"tear"` (the sheet tore) or `"pieces"` (the piece count changed).
    pub kind: String,
}

impl Report {
    /// The mesh part of a report, measured on `mesh`.
    pub fn of_mesh(mesh: &Mesh, pinned: usize) -> Report {
        let q = mesh.quality();
        Report {
            vertices: mesh.vertex_count(),
            triangles: mesh.triangle_count(),
            components: mesh.components().count,
            conformal: mesh.is_conformal(),
            rest_area: mesh.rest_area(),
            aspect_ratio: AspectRatioReport {
                mean: q.aspect_ratio.mean,
                p95: q.aspect_ratio.p95,
                max: q.aspect_ratio.max,
            },
            area_ratio: AreaRatioReport {
                mean: q.area_ratio.mean,
                min: q.area_ratio.min,
            },
            min_angle_deg: q.min_angle_deg.min,
            pinned,
            cuts: Vec::new(),
            steps: StepsReport::default(),
            condition_number: ConditionReport::default(),
            energy: None,
            input: None,
            events: None,
        }
    }
}
