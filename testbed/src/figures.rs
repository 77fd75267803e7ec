//! The text on screen: the figures (frame, step and cut times with their phases, the
//! solver's iterations and error, counts) and the key list.

use crate::app::App;

/// The figures, one line each.
pub fn lines(app: &App) -> Vec<String> {
    let s = &app.stats;
    let mesh = app.sim.mesh();
    let mut lines = vec![
        format!(
            "scene {}   {} vertices  {} triangles  {} pieces",
            app.kind.name(),
            mesh.vertex_count(),
            mesh.triangle_count(),
            s.pieces,
        ),
        format!(
            "frame {:5.1} ms (worst {:5.1})   work {:5.1} ms   draw {:4.1} ms",
            s.frame_ms.median(),
            s.frame_ms.max(),
            s.work_ms.median(),
            s.draw_ms.median()
        ),
    ];
    match &s.step {
        Some(step) => lines.push(format!(
            "step {:5.2} ms (median {:5.2}): elements {:4.2} + solve {:4.2}   {:?}: {} iterations, residual {:.1e}{}",
            step.time_ms,
            s.step_ms.median(),
            step.assemble_ms,
            step.solve_ms,
            app.solver(),
            step.solve.iterations,
            step.solve.residual,
            s.error_vs_direct
                .map_or(String::new(), |e| format!(", error to direct {e:.1e}"))
        )),
        None => lines.push("step -".into()),
    }
    match &s.cut {
        Some(cut) => {
            let t = &cut.time_ms;
            lines.push(format!(
                "cut {:5.2} ms: locate {:.2} triangulate {:.2} separate {:.2} refine {:.2} assemble {:.2}",
                t.total, t.locate, t.triangulate, t.separate, t.refine, t.assemble
            ));
            lines.push(format!(
                "    {} crossed, {} new triangles, deviation {:.1e}   cuts made {}",
                cut.crossed_triangles, cut.new_triangles, cut.max_deviation, s.cuts
            ));
        }
        None => lines.push("cut -   (4 clicks: Bezier cut; drag: cut as you go; h: keys)".into()),
    }
    lines.push(format!(
        "{}{}{}   {}",
        if app.toggles.paused { "paused  " } else { "" },
        if app.toggles.refine {
            "refinement on"
        } else {
            "refinement off"
        },
        if app.clicks.is_empty() {
            String::new()
        } else {
            format!("   clicks {}/4", app.clicks.len())
        },
        s.message
    ));
    lines
}

/// The key list.
pub fn help() -> Vec<String> {
    [
        "left: 4 clicks cut a Bezier through the camera; drag cuts as you go",
        "right-drag: grab and pull the nearest vertex    middle-drag, arrows: orbit",
        "wheel, + -: zoom    1-5: sheet, kirigami, sphere, sleeve, model (--model)",
        "s: solver   b: refinement   w: wireframe   q: quality colours",
        "space: pause   n: one step   r: reset   c: clear clicks   p: screenshot",
        "h: this list   escape: quit",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}
