//! The state file: what the testbed shows, as JSON, rewritten every frame, so a test
//! (or a person filing a report) can read what happened without looking at pixels.

use std::path::Path;

use serde_json::json;

use crate::app::App;

/// Write the state to `path` (through a temporary file and a rename, so a reader never
/// sees half of it).
pub fn write(app: &App, path: &Path) -> std::io::Result<()> {
    let mesh = app.sim.mesh();
    let s = &app.stats;
    let state = json!({
        "frame": s.frames,
        "scene": app.kind.name(),
        "vertices": mesh.vertex_count(),
        "triangles": mesh.triangle_count(),
        "pieces": s.pieces,
        "crack_edges": s.crack_edges,
        "cuts": s.cuts,
        "cuts_in_progress": app.sim.cuts_in_progress().len(),
        "clicks": app.clicks.len(),
        "grabbing": app.grab.is_some(),
        "paused": app.toggles.paused,
        "solver": format!("{:?}", app.solver()),
        "refine": app.toggles.refine,
        "wireframe": app.toggles.wireframe,
        "conformal": s.conformal,
        "frame_ms": s.frame_ms.median(),
        "work_ms": s.work_ms.median(),
        "draw_ms": s.draw_ms.median(),
        "step_ms": s.step_ms.median(),
        "last_cut": s.cut.as_ref().map(|c| json!({
            "crossed_triangles": c.crossed_triangles,
            "pieces": c.pieces,
            "time_ms": c.time_ms.total,
        })),
        "message": s.message,
        "size": app.size,
        "screen_box": screen_box(app),
    });
    let temporary = path.with_extension("tmp");
    std::fs::write(&temporary, serde_json::to_vec_pretty(&state)?)?;
    std::fs::rename(&temporary, path)
}

/// The pixels the deformed mesh covers, `[x0, y0, x1, y1]`, so a test can aim at it
/// (`None` when none of it is in front of the camera).
fn screen_box(app: &App) -> Option<[f64; 4]> {
    let camera = app.camera();
    let ndc = camera.project_all(app.sim.positions());
    let pixels = ndc.iter().flatten().map(|q| {
        [
            (q.x + 1.0) * 0.5 * camera.viewport[0],
            (1.0 - q.y) * 0.5 * camera.viewport[1],
        ]
    });
    pixels.fold(None, |b: Option<[f64; 4]>, p| {
        Some(match b {
            None => [p[0], p[1], p[0], p[1]],
            Some(b) => [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ],
        })
    })
}
