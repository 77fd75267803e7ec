//! The scene runner: `cargo run --release --example scene -- SCENE.json --out DIR`.
//!
//! Reads a scene file (docs/scene-format.md), runs it, and writes `report.json`,
//! `rest.obj` and `deformed.obj` into DIR. On bad input it prints one line naming the
//! offending field to stderr, exits with status 1 and writes nothing.

use std::path::PathBuf;
use std::process::ExitCode;

use incise::scene::Scene;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (scene, out) = match parse_args(&args) {
        Ok(parsed) => parsed,
        Err(usage) => {
            eprintln!("{usage}");
            return ExitCode::from(2);
        }
    };
    let result = Scene::run_file(&scene).and_then(|output| {
        output.write_to(&out)?;
        Ok(output)
    });
    match result {
        Ok(output) => {
            let r = &output.report;
            println!(
                "{}: {} vertices, {} triangles, {} piece(s), conformal {}, max aspect ratio {:.3}, {} steps (median {} ms) -> {}",
                scene.display(),
                r.vertices,
                r.triangles,
                r.components,
                r.conformal,
                r.aspect_ratio.max,
                r.steps.count,
                r.steps
                    .time_ms
                    .median
                    .map_or("-".to_string(), |m| format!("{m:.2}")),
                out.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn parse_args(args: &[String]) -> Result<(PathBuf, PathBuf), String> {
    const USAGE: &str = "usage: scene SCENE.json --out DIR";
    let mut scene = None;
    let mut out = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = Some(PathBuf::from(it.next().ok_or(USAGE)?)),
            s if s.starts_with("--") => return Err(format!("unknown option {s}; {USAGE}")),
            s if scene.is_none() => scene = Some(PathBuf::from(s)),
            _ => return Err(USAGE.into()),
        }
    }
    Ok((scene.ok_or(USAGE)?, out.ok_or(USAGE)?))
}
