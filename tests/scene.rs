//! The scene runner's contract (docs/scene-format.md), through the library and through
//! the example binary itself.

use std::path::{Path, PathBuf};
use std::process::Command;

use incise::Error;
use incise::scene::Scene;

fn field_of(json: &str) -> String {
    match Scene::from_json_str(json).and_then(|s| s.run(Path::new("."))) {
        Err(Error::InvalidField { field, .. }) | Err(Error::NotSupported { field, .. }) => field,
        other => panic!("expected a field error, got {other:?}"),
    }
}

const GRID: &str = r#""mesh": {"grid": {"nx": 5, "ny": 5, "width": 1.0, "height": 1.0}}"#;

#[test]
fn the_thesis_sheet_runs_and_reports() {
    let scene = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 50, "ny": 50, "width": 1.0, "height": 1.0}}, "pins": [{"edge": "top"}, {"vertices": [0, 49]}]}"#,
    )
    .unwrap();
    let out = scene.run(Path::new(".")).unwrap();
    let r = &out.report;
    assert_eq!((r.vertices, r.triangles, r.components), (2500, 4802, 1));
    assert!(r.conformal);
    assert!((r.rest_area - 1.0).abs() < 1e-12);
    assert!((r.aspect_ratio.max - 2f64.sqrt()).abs() < 1e-12);
    assert!((r.min_angle_deg - 45.0).abs() < 1e-9);
    // The 50 top-row vertices, plus vertices 0 and 49 of the bottom row.
    assert_eq!(r.pinned, 52);
    let json: serde_json::Value = serde_json::from_str(&out.files[0].1).unwrap();
    for key in [
        "vertices",
        "triangles",
        "components",
        "conformal",
        "rest_area",
        "aspect_ratio",
        "area_ratio",
        "min_angle_deg",
    ] {
        assert!(json.get(key).is_some(), "report.json lacks {key}");
    }
}

#[test]
fn bad_fields_are_named() {
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "material": {{"poisson": 0.63}}}}"#)),
        "material.poisson"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "material": {{"young": -1}}}}"#)),
        "material.young"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "colour": "red"}}"#)),
        "colour"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "material": {{"yung": 1}}}}"#)),
        "material.yung"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "material": {{"young": "soft"}}}}"#)),
        "material.young"
    );
    assert_eq!(
        field_of(r#"{"mesh": {"grid": {"nx": 1, "ny": 5, "width": 1.0, "height": 1.0}}}"#),
        "mesh.grid.nx"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "pins": [{{"vertices": [3, 25]}}]}}"#)),
        "pins[0].vertices[1]"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "pins": [{{"edge": "middle"}}]}}"#)),
        "pins[0].edge"
    );
    assert_eq!(field_of(&format!(r#"{{{GRID}, "dt": 0}}"#)), "dt");
    assert_eq!(
        field_of(&format!(
            r#"{{{GRID}, "solver": {{"normalisation": {{"kind": "newton_schulz", "p": 0.3}}}}}}"#
        )),
        "solver.normalisation.p"
    );
    assert_eq!(
        field_of(&format!(
            r#"{{{GRID}, "steps": 1, "cuts": [{{"at_step": 2, "path": [{{"polyline": [[0, 0], [1, 1]]}}]}}]}}"#
        )),
        "cuts[0].at_step"
    );
    assert_eq!(
        field_of(&format!(
            r#"{{{GRID}, "cuts": [{{"space": "screen", "view_projection": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1], "viewport": [800, 600], "clicks": [[0,0],[1,1],[2,2]]}}]}}"#
        )),
        "cuts[0].clicks"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "solver": {{"tolerance": 0}}}}"#)),
        "solver.tolerance"
    );
    assert_eq!(
        field_of(&format!(
            r#"{{{GRID}, "refine": {{"min_area_ratio": 1.5}}}}"#
        )),
        "refine.min_area_ratio"
    );
    assert_eq!(
        field_of(&format!(
            r#"{{{GRID}, "refine": {{"smoothing_sweeps": 1000}}}}"#
        )),
        "refine.smoothing_sweeps"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "dump": {{"stiffnes": true}}}}"#)),
        "dump.stiffnes"
    );
    assert_eq!(field_of(r#"{"material": {}}"#), "scene");
    assert_eq!(
        field_of(r#"{"mesh": {"obj": "no-such-file.obj"}}"#),
        "mesh.obj"
    );
}

#[test]
fn every_contract_field_parses() {
    let json = r#"{
      "mesh": {"grid": {"nx": 50, "ny": 50, "width": 1.0, "height": 1.0}},
      "material": {"young": 1.0e5, "poisson": 0.3, "density": 200.0, "thickness": 0.001,
                   "bending": 0.0, "damping": {"mass": 0.0, "stiffness": 0.0}},
      "pins": [{"edge": "top"}, {"vertices": [0, 49]}],
      "gravity": [0.0, 0.0, -9.81],
      "dt": 0.016666,
      "steps": 60,
      "solver": {"kind": "direct", "tolerance": 1e-8, "max_iterations": 2000,
                 "normalisation": {"kind": "none", "p": 0.5, "epsilon": 1e-6, "iterations": 30}},
      "refine": {"enabled": true, "max_aspect_ratio": 3.0, "min_area_ratio": 0.03},
      "cuts": [
        {"at_step": 0, "space": "material",
         "path": [{"cubic": [[0.1, 0.5], [0.4, 0.8], [0.6, 0.2], [0.9, 0.5]]}]},
        {"at_step": 10, "space": "material",
         "path": [{"circle": {"center": [0.5, 0.5], "radius": 0.2}},
                  {"ellipse": {"center": [0.5, 0.5], "radii": [0.2, 0.1], "angle": 0.3}},
                  {"polyline": [[0.1, 0.1], [0.2, 0.3]]},
                  {"rational": {"points": [[0, 0], [1, 0], [1, 1]], "weights": [1, 0.7, 1]}}]},
        {"at_step": 20, "space": "screen", "view_projection": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
         "viewport": [800, 600], "clicks": [[100, 300], [300, 100], [500, 500], [700, 300]]}
      ],
      "dump": {"stiffness": true, "mass": true, "system": true}
    }"#;
    let scene = Scene::from_json_str(json).unwrap();
    assert_eq!(scene.cuts.len(), 3);
    assert_eq!(scene.steps, 60);
    // The library's default method, asked for by name.
    let by_name = json.replace(
        r#""kind": "direct", "tolerance""#,
        r#""kind": "default", "tolerance""#,
    );
    assert_ne!(by_name, json);
    let scene = Scene::from_json_str(&by_name).unwrap();
    assert_eq!(scene.solver.kind, incise::SolverKind::Default);
}

fn scene_binary() -> Command {
    let mut cmd = Command::new(env!("CARGO"));
    cmd.args(["run", "--quiet", "--release", "--example", "scene", "--"]);
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

fn fresh_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn the_runner_writes_a_conformal_thesis_sheet() {
    let out = fresh_dir("scene-sheet");
    let status = scene_binary()
        .args(["examples/scenes/sheet.json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["vertices"], 2500);
    assert_eq!(report["triangles"], 4802);
    assert_eq!(report["conformal"], true);
    let rest = incise::Mesh::from_obj_file(out.join("rest.obj")).unwrap();
    assert_eq!(rest.triangle_count(), 4802);
    assert!(rest.is_conformal());
    assert!(out.join("deformed.obj").exists());
}

#[test]
fn the_runner_refuses_wool_with_one_line_and_writes_nothing() {
    let out = fresh_dir("scene-wool");
    let result = scene_binary()
        .args(["examples/scenes/wool.json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!result.status.success());
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(stderr.contains("material.poisson"), "{stderr}");
    assert!(!out.exists(), "a failed run must not create its output");
}

#[test]
fn cut_paths_are_validated_by_field() {
    let cut = |c: &str| field_of(&format!(r#"{{{GRID}, "cuts": [{{"at_step": 0, {c}}}]}}"#));
    assert_eq!(
        cut(r#""path": [{"circle": {"center": [0.5, 0.5], "radius": -1}}]"#),
        "cuts[0].path[0].radius"
    );
    assert_eq!(
        cut(r#""path": [{"rational": {"points": [[0,0],[1,0],[1,1]], "weights": [1, 0, 1]}}]"#),
        "cuts[0].path[0].weights[1]"
    );
    assert_eq!(
        cut(r#""path": [{"polyline": [[0,0],[1,0]]}, {"polyline": [[2,0],[3,0]]}]"#),
        "cuts[0].path[1]"
    );
    assert_eq!(cut(r#""path": []"#), "cuts[0].path");
    assert_eq!(
        cut(r#""space": "screen", "viewport": [800, 600], "clicks": [[0,0],[1,1],[2,2],[3,0]]"#),
        "cuts[0].view_projection"
    );
    assert_eq!(
        cut(
            r#""space": "screen", "view_projection": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1], "viewport": [800, 0], "clicks": [[0,0],[1,1],[2,2],[3,0]]"#
        ),
        "cuts[0].viewport[1]"
    );
    assert_eq!(
        cut(
            r#""space": "screen", "view_projection": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1], "viewport": [800, 600], "clicks": [[0,0],[1,1]]"#
        ),
        "cuts[0].clicks"
    );
}

#[test]
fn a_plane_cut_in_a_scene_cuts_every_layer_it_crosses_and_a_blade_bounded_by_its_radius() {
    let scene = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 20, "ny": 20, "width": 1.0, "height": 1.0}}, "steps": 2,
            "cuts": [{"at_step": 1, "space": "plane", "point": [0.5, 0.0, 0.0], "normal": [1.0, 0.1, 0.0]},
                     {"at_step": 2, "space": "plane", "point": [0.25, 0.5, 0.0], "normal": [0.0, 1.0, 0.0], "radius": 0.1}]}"#,
    )
    .unwrap();
    let out = scene.run(Path::new(".")).unwrap();
    let r = &out.report;
    assert_eq!(r.cuts.len(), 2);
    assert_eq!(
        r.components, 2,
        "the plane halves the sheet; the blade only slits it"
    );
    assert!(r.conformal);
    assert!(r.cuts[1].crossed_triangles > 0);
    let missing = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 4, "ny": 4, "width": 1.0, "height": 1.0}},
            "cuts": [{"at_step": 0, "space": "plane", "point": [0.5, 0.0, 0.0], "normal": [0.0, 0.0, 0.0]}]}"#,
    )
    .unwrap()
    .run(Path::new("."))
    .unwrap_err()
    .to_string();
    assert!(
        missing.contains("cuts[0]") && missing.contains("normal"),
        "{missing}"
    );
}

#[test]
fn material_cuts_run_and_are_reported() {
    let scene = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 50, "ny": 50, "width": 1.0, "height": 1.0}},
            "cuts": [{"at_step": 0, "path": [{"cubic": [[-0.1, 0.45], [0.4, 0.8], [0.6, 0.2], [1.1, 0.55]]}]},
                     {"at_step": 0, "path": [{"circle": {"center": [0.5, 0.75], "radius": 0.1}}]}]}"#,
    )
    .unwrap();
    let out = scene.run(Path::new(".")).unwrap();
    let r = &out.report;
    assert_eq!(r.cuts.len(), 2);
    assert_eq!(r.components, 3, "two halves and a disc");
    assert!(r.conformal);
    assert!((r.rest_area - 1.0).abs() < 1e-12);
    assert!(r.cuts[0].crossed_triangles > 50);
    assert!(
        r.cuts
            .iter()
            .all(|c| c.time_ms.total > 0.0 && c.max_deviation >= 0.0)
    );
    let json: serde_json::Value = serde_json::from_str(&out.files[0].1).unwrap();
    assert!(json["cuts"][0]["time_ms"]["locate"].is_number());
}

#[test]
fn a_scene_with_steps_cuts_between_them_and_dumps_runs_and_reports() {
    let text = r#"{
      "mesh": {"grid": {"nx": 12, "ny": 12, "width": 1.0, "height": 1.0}},
      "pins": [{"edge": "top"}],
      "steps": 20,
      "cuts": [
        {"at_step": 5, "path": [{"cubic": [[-0.1, 0.4], [0.3, 0.6], [0.6, 0.3], [1.1, 0.45]]}]},
        {"at_step": 20, "path": [{"circle": {"center": [0.5, 0.75], "radius": 0.1}}]}
      ],
      "dump": {"stiffness": true, "mass": true, "system": true}
    }"#;
    let scene = Scene::from_json_str(text).unwrap();
    let out = scene.run(std::path::Path::new(".")).unwrap();
    let r = &out.report;
    assert_eq!(r.steps.count, 20);
    assert_eq!(r.cuts.len(), 2);
    assert!(
        r.cuts[0].next_step_ms.is_some(),
        "a step follows the first cut"
    );
    assert!(r.cuts[1].next_step_ms.is_none(), "none follows the last");
    assert!(r.cuts.iter().all(|c| c.time_ms.assemble.is_some()));
    assert!(r.steps.time_ms.median_before_first_cut.is_some());
    assert!(r.steps.time_ms.median_after_last_cut.is_none());
    assert_eq!(
        r.steps.relative_error, None,
        "the last cut came after the last step"
    );
    let energy = r.energy.unwrap();
    assert!(energy.kinetic > 0.0 && energy.gravitational < 0.0);
    assert_eq!(
        r.components, 3,
        "a piece fell off and a disc was punched out"
    );
    let names: Vec<&str> = out.files.iter().map(|(n, _)| n.as_str()).collect();
    for name in [
        "report.json",
        "rest.obj",
        "deformed.obj",
        "stiffness.mtx",
        "mass.mtx",
        "system.mtx",
    ] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }
    for (name, text) in &out.files {
        if name.ends_with(".mtx") {
            assert!(
                text.starts_with("%%MatrixMarket matrix coordinate real symmetric\n"),
                "{name}"
            );
            let header: Vec<usize> = text
                .lines()
                .nth(1)
                .unwrap()
                .split(' ')
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(header[2], text.lines().count() - 2, "{name}: entry count");
        }
    }
    let mass = &out.files.iter().find(|(n, _)| n == "mass.mtx").unwrap().1;
    let order: usize = mass
        .lines()
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(order, 3 * r.vertices, "vertex-major over every DOF");
}

#[test]
fn the_same_scene_gives_bit_identical_geometry_twice() {
    let text = r#"{
      "mesh": {"grid": {"nx": 10, "ny": 10, "width": 1.0, "height": 1.0}},
      "pins": [{"edge": "top"}],
      "steps": 30,
      "cuts": [{"at_step": 10, "path": [{"cubic": [[-0.1, 0.4], [0.3, 0.6], [0.6, 0.3], [1.1, 0.45]]}]}]
    }"#;
    let run = || {
        let out = Scene::from_json_str(text)
            .unwrap()
            .run(std::path::Path::new("."))
            .unwrap();
        out.files
            .into_iter()
            .filter(|(n, _)| n.ends_with(".obj"))
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

#[test]
fn a_screen_cut_in_a_scene_cuts_the_deformed_sheet() {
    // Orthographic top view of the unit square: world (x, y) -> NDC (2x - 1, 2y - 1).
    let text = r#"{
      "mesh": {"grid": {"nx": 12, "ny": 12, "width": 1.0, "height": 1.0}},
      "cuts": [{"at_step": 0, "space": "screen",
                "view_projection": [2,0,0,0, 0,2,0,0, 0,0,-1,0, -1,-1,0,1],
                "viewport": [800, 800],
                "clicks": [[-80, 400], [240, 360], [560, 440], [880, 400]]}]
    }"#;
    let out = Scene::from_json_str(text)
        .unwrap()
        .run(std::path::Path::new("."))
        .unwrap();
    assert_eq!(out.report.cuts.len(), 1);
    assert_eq!(
        out.report.components, 2,
        "the stroke across the middle splits the sheet"
    );
}

#[test]
fn an_obj_model_with_a_seam_is_read_reported_and_cut_in_texture_space_and_by_a_plane() {
    let dir = fresh_dir("scene-sleeve");
    std::fs::create_dir_all(&dir).unwrap();
    // A textured sleeve with one unused vertex appended.
    let mut text = incise::Mesh::tube(0.2, 1.0, 24, 9).unwrap().to_obj();
    text.push_str("v 9 9 9\n");
    std::fs::write(dir.join("sleeve.obj"), text).unwrap();
    let scene = Scene::from_json_str(
        r#"{"mesh": {"obj": "sleeve.obj"}, "gravity": [0, 0, 0], "steps": 1,
            "cuts": [{"at_step": 0, "space": "uv", "path": [{"polyline": [[0.2, 0.3], [0.6, 0.35]]}]},
                     {"at_step": 1, "space": "plane", "point": [0, 0, 0.7], "normal": [0, 0.2, 1]}]}"#,
    )
    .unwrap();
    let out = scene.run(&dir).unwrap();
    let r = &out.report;
    let input = r.input.expect("an OBJ mesh reports what it held");
    assert_eq!(input.vertices, 24 * 9);
    assert_eq!(input.dropped_vertices, 1);
    assert_eq!(input.boundary_loops, 2, "the sleeve's two rims");
    assert_eq!(input.seam_edges, 8);
    assert_eq!(r.cuts.len(), 2);
    assert!(r.cuts[0].crossed_triangles > 0, "the texture-space slit");
    assert_eq!(r.components, 2, "the plane cuts the sleeve in two");
    assert!(r.conformal);
    let json: serde_json::Value = serde_json::from_str(&out.files[0].1).unwrap();
    assert_eq!(json["input"]["seam_edges"], 8);
    // A material-space path on the sleeve is refused, naming the cut.
    let refused = Scene::from_json_str(
        r#"{"mesh": {"obj": "sleeve.obj"},
            "cuts": [{"at_step": 0, "path": [{"polyline": [[0.0, 0.0], [0.1, 0.1]]}]}]}"#,
    )
    .unwrap()
    .run(&dir)
    .unwrap_err()
    .to_string();
    assert!(
        refused.starts_with("cuts[0]") && refused.contains("one-to-one"),
        "{refused}"
    );
}

#[test]
fn a_progressive_cut_runs_over_its_frames_and_reports_each_extension() {
    let scene = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 20, "ny": 20, "width": 1.0, "height": 1.0}},
            "pins": [{"edge": "top"}], "steps": 12,
            "cuts": [{"at_step": 2, "frames": 6,
                      "path": [{"cubic": [[-0.1, 0.45], [0.4, 0.8], [0.6, 0.2], [1.1, 0.55]]}]}]}"#,
    )
    .unwrap();
    let out = scene.run(Path::new(".")).unwrap();
    let r = &out.report;
    assert_eq!(r.cuts.len(), 1);
    let cut = &r.cuts[0];
    let extensions = cut
        .extensions
        .as_ref()
        .expect("a progressive cut lists its extensions");
    assert_eq!(extensions.len(), 6);
    assert!(extensions.iter().all(|e| e.next_step_ms.is_some()));
    let sum: f64 = extensions.iter().map(|e| e.time_ms).sum();
    assert!((cut.time_ms.total - sum).abs() < 1e-9);
    assert_eq!(cut.pieces, 2);
    assert_eq!(r.components, 2);
    assert!(r.conformal);
    let json: serde_json::Value = serde_json::from_str(&out.files[0].1).unwrap();
    assert_eq!(
        json["cuts"][0]["extensions"].as_array().map(Vec::len),
        Some(6)
    );
    // Refused: no frames, frames past the scene's end, and a screen cut over frames.
    let refused = |cut: &str| {
        let json = format!(
            r#"{{"mesh": {{"grid": {{"nx": 8, "ny": 8, "width": 1.0, "height": 1.0}}}}, "steps": 4, "cuts": [{cut}]}}"#
        );
        Scene::from_json_str(&json)
            .and_then(|s| s.run(Path::new(".")))
            .unwrap_err()
            .to_string()
    };
    let line = r#""path": [{"polyline": [[-0.1, 0.5], [1.1, 0.5]]}]"#;
    assert!(refused(&format!(r#"{{"frames": 0, {line}}}"#)).contains("cuts[0].frames"));
    assert!(
        refused(&format!(r#"{{"at_step": 2, "frames": 4, {line}}}"#)).contains("cuts[0].frames")
    );
    let screen = r#"{"frames": 3, "space": "screen", "view_projection": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],
                    "viewport": [800, 600], "clicks": [[100, 300], [300, 100], [500, 500], [700, 300]]}"#;
    assert!(refused(screen).contains("cuts[0].frames"));
}

#[test]
fn a_material_strength_turns_the_events_list_on() {
    let run = |material: &str| {
        let scene = Scene::from_json_str(&format!(
            r#"{{"mesh": {{"grid": {{"nx": 8, "ny": 8, "width": 1.0, "height": 1.0}}}},
                "material": {{{material}}}, "pins": [{{"edge": "top"}}], "steps": 3}}"#
        ))
        .unwrap();
        let out = scene.run(Path::new(".")).unwrap();
        let json: serde_json::Value = serde_json::from_str(&out.files[0].1).unwrap();
        json["events"].clone()
    };
    // Hanging by its top edge, the sheet stays far below a megapascal.
    assert_eq!(run(r#""strength": 1.0e6"#), serde_json::json!([]));
    assert_eq!(run(r#""young": 1.0e5"#), serde_json::Value::Null);
    let bad = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 4, "ny": 4, "width": 1.0, "height": 1.0}},
            "material": {"strength": -5.0}}"#,
    )
    .and_then(|s| s.run(Path::new(".")))
    .unwrap_err()
    .to_string();
    assert!(bad.contains("material.strength"), "{bad}");
}

#[test]
fn moving_pin_groups_pull_a_notched_sheet_apart_until_it_tears() {
    let scene = Scene::from_json_str(
        r#"{"mesh": {"grid": {"nx": 21, "ny": 21, "width": 1.0, "height": 1.0}},
            "material": {"strength": 3.0e4, "damping": {"mass": 2.0, "stiffness": 0.0}},
            "gravity": [0.0, 0.0, 0.0], "steps": 50,
            "pins": [{"edge": "left", "velocity": [-0.1, 0.0, 0.0]},
                     {"edge": "right", "velocity": [0.1, 0.0, 0.0]}],
            "cuts": [{"at_step": 0, "path": [{"polyline": [[0.5, -0.05], [0.5, 0.3]]}]}]}"#,
    )
    .unwrap();
    let out = scene.run(Path::new(".")).unwrap();
    let r = &out.report;
    assert_eq!(r.components, 2, "torn in two");
    assert!(r.conformal);
    let events = r.events.as_ref().expect("tearing is on");
    assert!(events.iter().any(|e| e.kind == "tear"));
    assert!(events.iter().any(|e| e.kind == "pieces"));
    // A group names one of `edge` and `vertices`.
    for pins in [
        r#"[{"edge": "top", "vertices": [0]}]"#,
        r#"[{"velocity": [1, 0, 0]}]"#,
    ] {
        let e = Scene::from_json_str(&format!(
            r#"{{"mesh": {{"grid": {{"nx": 4, "ny": 4, "width": 1.0, "height": 1.0}}}}, "pins": {pins}}}"#
        ))
        .and_then(|s| s.run(Path::new(".")))
        .unwrap_err()
        .to_string();
        assert!(e.contains("pins[0]"), "{e}");
    }
}

#[test]
fn a_scene_snaps_curved_stars_onto_a_plane_when_asked_and_names_a_bad_fraction() {
    let dir = fresh_dir("scene-snap");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("sphere.obj"),
        incise::Mesh::icosphere(0.5, 3).unwrap().to_obj(),
    )
    .unwrap();
    let run = |snap: &str| {
        let scene = Scene::from_json_str(&format!(
            r#"{{"mesh": {{"obj": "sphere.obj"}}, "gravity": [0, 0, 0], "steps": 0, {snap}
                "cuts": [{{"at_step": 0, "space": "plane", "point": [0.01, -0.02, 0.07],
                          "normal": [0.1, 0.2, 1]}}]}}"#
        ))
        .unwrap();
        scene.run(&dir).unwrap().report
    };
    let (exact, snapped) = (run(""), run(r#""snap": {"curved_stars": true},"#));
    assert_eq!((exact.components, snapped.components), (2, 2));
    assert!(exact.conformal && snapped.conformal);
    // The sliver beside a vertex that stays is gone when curved stars move.
    assert!(
        snapped.aspect_ratio.max < exact.aspect_ratio.max,
        "{} against {}",
        snapped.aspect_ratio.max,
        exact.aspect_ratio.max
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "snap": {{"fraction": 0.6}}}}"#)),
        "snap.fraction"
    );
    assert_eq!(
        field_of(&format!(r#"{{{GRID}, "snap": {{"curved": true}}}}"#)),
        "snap.curved"
    );
}
