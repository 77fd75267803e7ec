//! Any bytes as a scene file: parse, validate and run (steps capped so a run stays short);
//! an error is fine, a panic is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut scene) = incise::scene::Scene::from_json_str(text) else {
        return;
    };
    scene.steps = scene.steps.min(3);
    scene.cuts.retain(|c| c.at_step <= scene.steps);
    if let incise::scene::MeshSpec::Grid { nx, ny, .. } = &mut scene.mesh {
        *nx = (*nx).min(30);
        *ny = (*ny).min(30);
    }
    let _ = scene.run(std::path::Path::new("."));
});
