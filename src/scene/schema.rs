//! The scene file's schema: serde types with the contract's defaults, every struct
//! refusing unknown fields, and validation that names the offending field.

use serde::{Deserialize, Serialize};

use crate::fem::Material;
use crate::solve::{NormalisationSettings, SolverKind, SolverSettings};
use crate::{Error, Result};

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The sheet to build (the only required field).
    pub mesh: MeshSpec,
    /// The material (defaults: [`Material::default`]).
    #[serde(default)]
    pub material: Material,
    /// Pinned vertices (default: none).
    #[serde(default)]
    pub pins: Vec<PinSpec>,
    /// Gravity, m/s² (default `[0, 0, -9.81]`).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Time step, s (default 1/60).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Number of steps to run (default 0).
    #[serde(default)]
    pub steps: usize,
    /// Linear solver settings.
    #[serde(default)]
    pub solver: SolverSpec,
    /// Bisection refinement after cuts.
    #[serde(default)]
    pub refine: RefineSpec,
    /// Node snapping (an extension of the contract).
    #[serde(default)]
    pub snap: SnapSpec,
    /// Cuts, applied at given steps.
    #[serde(default)]
    pub cuts: Vec<CutSpec>,
    /// Which matrices to write in Matrix Market format.
    #[serde(default)]
    pub dump: DumpSpec,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn default_dt() -> f64 {
    1.0 / 60.0
}

/// How the sheet is made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MeshSpec {
    /// `nx` x `ny` vertices over `width` x `height`.
    Grid {
        /// Vertices along x (≥ 2).
        nx: usize,
        /// Vertices along y (≥ 2).
        ny: usize,
        /// Extent along x, m.
        width: f64,
        /// Extent along y, m.
        height: f64,
    },
    /// An OBJ file, relative to the scene file.
    Obj(String),
    /// A disc (an extension of the contract): `radius`, `rings` concentric rings.
    Disc {
        /// Radius, m.
        radius: f64,
        /// Number of rings (≥ 1).
        rings: usize,
    },
}

/// Which side of the sheet an edge pin takes.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Largest y.
    Top,
    /// Smallest y.
    Bottom,
    /// Smallest x.
    Left,
    /// Largest x.
    Right,
}

/// A set of pinned vertices: one side of the sheet (`{"edge": "top"}`) or vertices by
/// id (`{"vertices": [ids]}`), optionally dragged at a velocity from step 0.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PinSpec {
    /// The vertices on one side of the sheet's bounding box.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge: Option<Side>,
    /// Vertices by id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<u64>>,
    /// The group's velocity, m/s, from step 0: each step moves its vertices by
    /// `velocity * dt` before the step (grabbing, pulling a sheet apart). Omitted: fixed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<[f64; 3]>,
}

/// The space a cut is drawn in.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Space {
    /// The sheet's own (x, y) rest coordinates.
    #[default]
    Material,
    /// Pixels through a camera.
    Screen,
    /// A plane, or a disc on it, in world (current) coordinates.
    Plane,
    /// Texture coordinates (the mesh must carry them).
    Uv,
}

/// One segment of a cut path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SegmentSpec {
    /// A cubic Bézier from four control points.
    Cubic([[f64; 2]; 4]),
    /// A rational Bézier of degree 2 or 3.
    Rational {
        /// Control points (3 or 4).
        points: Vec<[f64; 2]>,
        /// One positive weight per point.
        weights: Vec<f64>,
    },
    /// A full circle.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius (> 0).
        radius: f64,
    },
    /// A full ellipse.
    Ellipse {
        /// Centre.
        center: [f64; 2],
        /// Semi-axes (> 0).
        radii: [f64; 2],
        /// Rotation of the first axis from x, radians.
        #[serde(default)]
        angle: f64,
    },
    /// A polyline through the given points.
    Polyline(Vec<[f64; 2]>),
}

/// One cut of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutSpec {
    /// Applied after this many steps.
    #[serde(default)]
    pub at_step: usize,
    /// Material or screen space.
    #[serde(default)]
    pub space: Space,
    /// The path (material space).
    #[serde(default)]
    pub path: Vec<SegmentSpec>,
    /// World-to-clip matrix, column-major (screen space).
    #[serde(default)]
    pub view_projection: Option<[f64; 16]>,
    /// Viewport size in pixels (screen space).
    #[serde(default)]
    pub viewport: Option<[f64; 2]>,
    /// Four clicks in pixels, origin top-left, y down (screen space).
    #[serde(default)]
    pub clicks: Option<Vec<[f64; 2]>>,
    /// Which layers under the stroke are cut (screen space; default every layer).
    #[serde(default)]
    pub layers: Option<crate::sim::ScreenLayers>,
    /// A point of the plane (plane space), world coordinates.
    #[serde(default)]
    pub point: Option<[f64; 3]>,
    /// The plane's normal (plane space; any non-zero length).
    #[serde(default)]
    pub normal: Option<[f64; 3]>,
    /// The blade's radius around `point` (plane space; omitted: the whole plane).
    #[serde(default)]
    pub radius: Option<f64>,
    /// A progressive cut: the path applied in this many equal extensions (of its
    /// parameter), one after each of the next steps, the first at `at_step` (default 1:
    /// the whole path at once). Material and texture space.
    #[serde(default)]
    pub frames: Option<usize>,
}

impl CutSpec {
    /// The extensions the cut is applied in (1 unless it is progressive).
    pub fn frame_count(&self) -> usize {
        self.frames.unwrap_or(1)
    }
}

/// Linear solver settings.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// Which solver (default direct).
    pub kind: SolverKind,
    /// Relative residual tolerance of iterative solvers (default 1e-8).
    pub tolerance: f64,
    /// Iteration cap of iterative solvers (default 2000).
    pub max_iterations: usize,
    /// Optional matrix normalisation (docs/method.md §5; `covariance`, `preserve_solution` and
    /// `force` extend the contract).
    pub normalisation: NormalisationSettings,
}

impl SolverSpec {
    /// The simulation's solver settings.
    pub fn settings(&self) -> SolverSettings {
        SolverSettings {
            kind: self.kind,
            tolerance: self.tolerance,
            max_iterations: self.max_iterations,
            normalisation: self.normalisation,
            ..SolverSettings::default()
        }
    }
}

impl Default for SolverSpec {
    fn default() -> Self {
        SolverSpec {
            kind: SolverKind::Direct,
            tolerance: 1e-8,
            max_iterations: 2000,
            normalisation: NormalisationSettings::default(),
        }
    }
}

/// Bisection refinement settings.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefineSpec {
    /// Whether to refine after cuts (default true).
    pub enabled: bool,
    /// Aspect ratio above which a triangle is refined (default 3).
    pub max_aspect_ratio: f64,
    /// Area-ratio floor below which a triangle is left alone (default 0.03).
    pub min_area_ratio: f64,
    /// Sweeps of smoothing after the bisections (default 3; 0 turns it off; an
    /// extension of the contract).
    pub smoothing_sweeps: usize,
}

impl RefineSpec {
    /// The cutter's refinement options, `None` when disabled.
    pub fn options(&self) -> Option<crate::refine::RefineOptions> {
        self.enabled.then(|| crate::refine::RefineOptions {
            max_aspect_ratio: self.max_aspect_ratio,
            min_area_ratio: self.min_area_ratio,
            smoothing_sweeps: self.smoothing_sweeps,
            ..crate::refine::RefineOptions::default()
        })
    }
}

impl Default for RefineSpec {
    fn default() -> Self {
        RefineSpec {
            enabled: true,
            max_aspect_ratio: 3.0,
            min_area_ratio: 0.03,
            smoothing_sweeps: crate::refine::RefineOptions::default().smoothing_sweeps,
        }
    }
}

/// Node snapping: how near a vertex a crossing moves it onto the cut.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SnapSpec {
    /// A crossing this fraction of its edge from a vertex or nearer moves the vertex onto
    /// the cut (default 0.3; 0 turns snapping off; below 0.5).
    pub fraction: f64,
    /// Whether a blade, a stroke or a texture-space path may also move the vertices of
    /// curved stars (default false:
    /// [`crate::cut::CutOptions::snap_curved_stars`]).
    pub curved_stars: bool,
}

impl Default for SnapSpec {
    fn default() -> Self {
        let cut = crate::cut::CutOptions::default();
        SnapSpec {
            fraction: cut.snap_fraction,
            curved_stars: cut.snap_curved_stars,
        }
    }
}

/// Which matrices to dump.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct DumpSpec {
    /// `stiffness.mtx`.
    pub stiffness: bool,
    /// `mass.mtx`.
    pub mass: bool,
    /// `system.mtx`.
    pub system: bool,
}

impl Scene {
    /// Parse a scene from JSON. A malformed or mistyped field, or an unknown one, is an
    /// [`Error::InvalidField`] whose field is the path to it (`material.young`,
    /// `cuts[0].path[1]`; `scene` for the top level).
    pub fn from_json_str(text: &str) -> Result<Scene> {
        let mut de = serde_json::Deserializer::from_str(text);
        let scene: Scene = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let path = e.path().to_string();
            let field = if path == "." {
                "scene".to_string()
            } else {
                path
            };
            Error::field(field, e.inner().to_string())
        })?;
        de.end().map_err(|e| Error::field("scene", e.to_string()))?;
        Ok(scene)
    }

    /// Check every field that does not need the mesh; the error names the first bad one.
    /// Fields whose feature has not landed are [`Error::NotSupported`].
    pub fn validate(&self) -> Result<()> {
        self.material.validate().map_err(|e| e.within("material"))?;
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::field(
                "gravity",
                format!("must be finite, got {:?}", self.gravity),
            ));
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(Error::field(
                "dt",
                format!("must be positive and finite, got {}", self.dt),
            ));
        }
        for (i, pin) in self.pins.iter().enumerate() {
            if pin.edge.is_some() == pin.vertices.is_some() {
                return Err(Error::field(
                    format!("pins[{i}]"),
                    "needs exactly one of `edge` and `vertices`",
                ));
            }
            if let Some(k) = pin
                .velocity
                .and_then(|v| v.iter().position(|c| !c.is_finite()))
            {
                return Err(Error::field(
                    format!("pins[{i}].velocity[{k}]"),
                    "must be finite",
                ));
            }
        }
        self.validate_solver().map_err(|e| e.within("solver"))?;
        self.validate_refine().map_err(|e| e.within("refine"))?;
        self.cut_options().validate().map_err(|e| match e {
            // The cut's `snap_fraction` is the scene's `snap.fraction`.
            Error::InvalidField { field, reason } if field == "snap_fraction" => {
                Error::field("snap.fraction", reason)
            }
            other => other,
        })?;
        for (i, cut) in self.cuts.iter().enumerate() {
            cut.resolve().map_err(|e| e.within(&format!("cuts[{i}]")))?;
            if cut.at_step > self.steps {
                return Err(Error::field(
                    format!("cuts[{i}].at_step"),
                    format!(
                        "is {} but the scene runs only {} steps",
                        cut.at_step, self.steps
                    ),
                ));
            }
            let frames = cut.frame_count();
            if frames == 0 {
                return Err(Error::field(
                    format!("cuts[{i}].frames"),
                    "must be at least 1",
                ));
            }
            if frames > 1 && !matches!(cut.space, Space::Material | Space::Uv) {
                return Err(Error::NotSupported {
                    field: format!("cuts[{i}].frames"),
                    reason: "progressive cuts are drawn in material or texture space".into(),
                });
            }
            if cut.at_step + frames - 1 > self.steps {
                return Err(Error::field(
                    format!("cuts[{i}].frames"),
                    format!(
                        "{frames} extensions from step {} run past the scene's {} steps",
                        cut.at_step, self.steps
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The cutter's options the scene asks for.
    pub fn cut_options(&self) -> crate::cut::CutOptions {
        crate::cut::CutOptions {
            refine: self.refine.options(),
            snap_fraction: self.snap.fraction,
            snap_curved_stars: self.snap.curved_stars,
            ..crate::cut::CutOptions::default()
        }
    }

    fn validate_solver(&self) -> Result<()> {
        self.solver.settings().validate()
    }

    fn validate_refine(&self) -> Result<()> {
        let r = &self.refine;
        if !(r.max_aspect_ratio.is_finite() && r.max_aspect_ratio > 1.0) {
            return Err(Error::field(
                "max_aspect_ratio",
                format!("must be finite and above 1, got {}", r.max_aspect_ratio),
            ));
        }
        if !(r.min_area_ratio >= 0.0 && r.min_area_ratio < 1.0) {
            return Err(Error::field(
                "min_area_ratio",
                format!("must lie in [0, 1), got {}", r.min_area_ratio),
            ));
        }
        // The rest of the check is the cutter's own (its message names the field).
        r.options().map_or(Ok(()), |o| o.validate())
    }
}
