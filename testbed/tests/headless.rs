//! The testbed without a window: a script of clicks, drags and keys replayed frame by
//! frame, its effect read from the state file and the summary; and the messages a
//! person gets for a missing display or a model the loader refuses.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn testbed() -> Command {
    Command::new(env!("CARGO_BIN_EXE_incise-testbed"))
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_script(name: &str, script: &str, extra: &[&str]) -> (Value, String) {
    let d = dir(name);
    let script_path = d.join("script.txt");
    std::fs::write(&script_path, script).unwrap();
    let state = d.join("state.json");
    let out = testbed()
        .args(["--headless", "--size", "800x600", "--script"])
        .arg(&script_path)
        .arg("--state")
        .arg(&state)
        .args(extra)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let state: Value = serde_json::from_str(&std::fs::read_to_string(&state).unwrap()).unwrap();
    (state, String::from_utf8_lossy(&out.stdout).into_owned())
}

#[test]
fn four_scripted_clicks_cut_the_hanging_sheet_in_two() {
    // The sheet hangs in view between about x 180..620 and y 118..504 at 800 x 600.
    let (state, summary) = run_script(
        "clicks",
        "5 click 120 380\n7 click 300 330\n9 click 500 430\n11 click 680 380\n30 quit\n",
        &[],
    );
    assert_eq!(state["cuts"], 1, "{state}");
    assert_eq!(state["pieces"], 2, "{state}");
    assert_eq!(state["conformal"], true);
    assert!(state["crack_edges"].as_u64().unwrap() > 20);
    assert!(summary.contains("1 cuts, 2 pieces"), "{summary}");
}

#[test]
fn a_scripted_drag_cuts_progressively_and_the_keys_toggle() {
    let (state, _) = run_script(
        "drag",
        "3 key space\n4 key w\n5 drag 120 250 400 260 20\n30 key b\n31 key s\n40 quit\n",
        &[],
    );
    assert_eq!(state["cuts"], 1, "{state}");
    assert_eq!(state["pieces"], 1, "a partial cut: {state}");
    assert_eq!(state["cuts_in_progress"], 0);
    assert!(state["crack_edges"].as_u64().unwrap() > 10, "{state}");
    assert_eq!(state["paused"], true);
    assert_eq!(state["wireframe"], true);
    assert_eq!(state["refine"], false);
    assert_eq!(state["solver"], "Pcg");
}

#[test]
fn a_drag_on_the_sphere_cuts_along_its_surface() {
    let (state, _) = run_script(
        "sphere",
        "2 key space\n5 drag 250 330 550 330 20\n30 quit\n",
        &["--scene", "sphere"],
    );
    assert_eq!(state["scene"], "sphere");
    assert_eq!(state["cuts"], 1, "{state}");
    assert!(state["crack_edges"].as_u64().unwrap() > 10, "{state}");
    assert_eq!(state["conformal"], true);
}

#[test]
fn a_scripted_screenshot_is_written() {
    let d = dir("screenshot");
    let shot = d.join("shot.png");
    let script = format!("2 screenshot {}\n3 quit\n", shot.display());
    run_script("screenshot", &script, &["--scene", "sleeve"]);
    let bytes = std::fs::read(&shot).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn no_display_gives_a_message_and_status_2() {
    let out = testbed()
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("cannot open a window"), "{err}");
    assert!(err.contains("--headless"), "{err}");
}

#[test]
fn an_unreadable_model_gives_the_loaders_error() {
    let out = testbed()
        .args(["--headless", "--model", "/nonexistent/model.obj"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/model.obj"), "{err}");
    let d = dir("bad-model");
    let bad = d.join("bowtie.obj");
    // Two triangles sharing only a vertex: the loader refuses the bowtie by name.
    std::fs::write(
        &bad,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n",
    )
    .unwrap();
    let out = testbed()
        .args(["--headless", "--model"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("vertex"), "names the vertex: {err}");
}

#[test]
fn a_bad_command_line_or_script_is_named() {
    let out = testbed().args(["--size", "10x10"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--size"));
    let d = dir("bad-script");
    let script = d.join("script.txt");
    std::fs::write(&script, "1 click 10\n").unwrap();
    let out = testbed()
        .args(["--headless", "--script"])
        .arg(&script)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 1"));
}

#[test]
fn a_model_from_a_file_loads_as_scene_five() {
    let d = dir("model");
    let path = d.join("tube.obj");
    let tube = incise::Mesh::tube(0.3, 1.0, 16, 6).unwrap();
    std::fs::write(&path, tube.to_obj()).unwrap();
    let (state, _) = run_script(
        "model",
        "2 key 1\n3 key 5\n6 quit\n",
        &["--model", path.to_str().unwrap()],
    );
    assert_eq!(state["scene"], path.display().to_string());
    assert_eq!(state["vertices"], 96);
}
