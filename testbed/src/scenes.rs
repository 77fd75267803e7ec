//! The scenes the number keys switch between: the thesis's hanging sheet, the kirigami
//! sheet, a sphere, a textured sleeve, and a model from an OBJ file.

use std::path::PathBuf;

use incise::{CutOptions, Material, Mesh, SimConfig, Simulation, SolverSettings, VertexId};
use nalgebra::Point3;

use crate::camera::Orbit;

// The kirigami's slits, as the library's examples cut them.
#[allow(dead_code)]
#[path = "../../examples/support/sheets.rs"]
mod sheets;

/// One step of simulated time per drawn frame, s.
pub const FRAME_DT: f64 = 1.0 / 60.0;

/// Steps a sheet falls before it is shown, so it opens hanging.
const SETTLE_STEPS: usize = 90;

/// Room reserved for the vertices cuts add (and twice as many triangles), so no cut
/// reallocates a table inside its frame.
const CUT_ROOM: usize = 4000;

/// Which scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SceneKind {
    /// The thesis's 50 x 50 sheet hanging by its top edge.
    Sheet,
    /// The same sheet with twenty staggered slits (the kirigami pattern).
    Kirigami,
    /// A sphere hanging by its top cap.
    Sphere,
    /// An open tube with a texture seam, hanging by its top ring.
    Sleeve,
    /// A model read from an OBJ file, hanging by its highest vertices.
    Model(PathBuf),
}

impl SceneKind {
    /// The scene a number key picks (`model` is scene 5 when one was given).
    pub fn from_number(n: usize, model: Option<&PathBuf>) -> Option<SceneKind> {
        Some(match n {
            1 => SceneKind::Sheet,
            2 => SceneKind::Kirigami,
            3 => SceneKind::Sphere,
            4 => SceneKind::Sleeve,
            5 => SceneKind::Model(model?.clone()),
            _ => return None,
        })
    }

    /// The scene a command line names.
    pub fn from_name(name: &str) -> Option<SceneKind> {
        Some(match name {
            "sheet" => SceneKind::Sheet,
            "kirigami" => SceneKind::Kirigami,
            "sphere" => SceneKind::Sphere,
            "sleeve" => SceneKind::Sleeve,
            _ => return None,
        })
    }

    /// A short name for the screen and the state file.
    pub fn name(&self) -> String {
        match self {
            SceneKind::Sheet => "sheet".into(),
            SceneKind::Kirigami => "kirigami".into(),
            SceneKind::Sphere => "sphere".into(),
            SceneKind::Sleeve => "sleeve".into(),
            SceneKind::Model(path) => path.display().to_string(),
        }
    }
}

/// A scene: its simulation and the camera it opens with.
pub struct Scene {
    /// The simulation.
    pub sim: Simulation,
    /// The opening camera.
    pub orbit: Orbit,
}

/// Build `kind` with the given solver and cut options.
pub fn build(kind: &SceneKind, solver: SolverSettings, cut: CutOptions) -> incise::Result<Scene> {
    let config = SimConfig {
        solver,
        cut,
        ..SimConfig::default()
    };
    let front = |target: Point3<f64>, distance: f64| Orbit {
        target,
        yaw: -std::f64::consts::FRAC_PI_2,
        pitch: 0.15,
        distance,
    };
    let (mesh, orbit, settle) = match kind {
        SceneKind::Sheet | SceneKind::Kirigami => (
            Mesh::grid(50, 50, 1.0, 1.0)?,
            front(Point3::new(0.5, 1.0, -0.5), 2.0),
            SETTLE_STEPS,
        ),
        SceneKind::Sphere => (
            Mesh::icosphere(0.5, 4)?,
            front(Point3::new(0.0, 0.0, -0.1), 2.4),
            0,
        ),
        SceneKind::Sleeve => (
            Mesh::tube(0.25, 1.0, 48, 33)?,
            front(Point3::new(0.0, 0.0, 0.45), 2.2),
            0,
        ),
        SceneKind::Model(path) => {
            let mesh = Mesh::from_obj_file(path)?;
            let (lo, hi) = bounds(mesh.positions());
            let size = (hi - lo).norm().max(1e-9);
            (mesh, front(nalgebra::center(&lo, &hi), 1.6 * size), 0)
        }
    };
    let mut sim = Simulation::new(mesh, Material::default(), config)?;
    let pins = hanging_points(&sim, kind);
    sim.set_pinned(&pins, true)?;
    if *kind == SceneKind::Kirigami {
        sim.cut_all(&sheets::kirigami_slits()?)?;
    }
    sim.prepare_for_cutting(CUT_ROOM, 2 * CUT_ROOM)?;
    for _ in 0..settle {
        sim.step(FRAME_DT)?;
    }
    sim.poll_events();
    Ok(Scene { sim, orbit })
}

/// The vertices a scene hangs from: a sheet's top edge, the top of anything else.
fn hanging_points(sim: &Simulation, kind: &SceneKind) -> Vec<VertexId> {
    let rest = sim.mesh().positions();
    let (lo, hi) = bounds(rest);
    let keep = |p: &Point3<f64>| match kind {
        SceneKind::Sheet | SceneKind::Kirigami => p.y > hi.y - 1e-9,
        // The top cap or ring: within 3% of the height from the top.
        _ => p.z > hi.z - 0.03 * (hi.z - lo.z),
    };
    (0..rest.len())
        .filter(|&v| keep(&rest[v]))
        .map(|v| VertexId(v as u32))
        .collect()
}

fn bounds(points: &[Point3<f64>]) -> (Point3<f64>, Point3<f64>) {
    points.iter().fold(
        (Point3::from([f64::MAX; 3]), Point3::from([f64::MIN; 3])),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}
