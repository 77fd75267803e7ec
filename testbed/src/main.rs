//! The incise testbed: a window to try cutting with the mouse (four clicks make a
//! Bézier cut through the camera, a drag cuts as it goes, a right-drag pulls), on the
//! thesis's sheet, the kirigami sheet, a sphere, a textured sleeve or an OBJ model, with
//! the frame, step and cut times on screen. `--headless` runs the same scenes without a
//! window, from a script.
//!
//! ```text
//! cargo run --release -p incise-testbed -- [--scene sheet|kirigami|sphere|sleeve]
//!     [--model FILE.obj] [--size WxH] [--script FILE] [--headless] [--frames N]
//!     [--state FILE.json] [--screenshot FILE.png]
//! ```
//!
//! `--frames N` stops after N frames, in the window too (a timing run), and the
//! summary printed at the end gives the last second's median frame, step and draw times.
//!
//! Exit status: 0 when it ran, 1 when a scene, a model or a file failed (the message
//! says which and why), 2 for a bad command line or no display to open a window on.

// `!(x > 0.0)` is deliberate, as in the library: it refuses NaN with the out-of-range
// values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod app;
mod camera;
mod figures;
mod input;
mod raster;
mod render;
mod runner;
mod scenes;
mod script;
mod state;
mod stats;
mod text;
mod tools;
mod window;

use std::path::PathBuf;
use std::process::ExitCode;

use app::App;
use runner::Runner;
use scenes::SceneKind;
use script::Script;

/// Frames a headless run with neither a script nor a count runs.
const DEFAULT_HEADLESS_FRAMES: u64 = 120;

/// The command line.
struct Options {
    scene: SceneKind,
    model: Option<PathBuf>,
    size: [usize; 2],
    script: Option<PathBuf>,
    headless: bool,
    frames: Option<u64>,
    state: Option<PathBuf>,
    screenshot: PathBuf,
}

const USAGE: &str = "usage: incise-testbed [--scene sheet|kirigami|sphere|sleeve] \
[--model FILE.obj] [--size WxH] [--script FILE] [--headless] [--frames N] \
[--state FILE.json] [--screenshot FILE.png]";

fn options() -> Result<Options, String> {
    let mut o = Options {
        scene: SceneKind::Sheet,
        model: None,
        size: [800, 600],
        script: None,
        headless: false,
        frames: None,
        state: None,
        screenshot: PathBuf::from("incise-testbed.png"),
    };
    let mut args = std::env::args().skip(1);
    let mut scene_named = false;
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--scene" => {
                let name = value()?;
                o.scene = SceneKind::from_name(&name).ok_or(format!("no scene '{name}'"))?;
                scene_named = true;
            }
            "--model" => o.model = Some(PathBuf::from(value()?)),
            "--size" => {
                let v = value()?;
                let parsed = v
                    .split_once('x')
                    .and_then(|(w, h)| Some([w.parse().ok()?, h.parse().ok()?]))
                    .filter(|[w, h]: &[usize; 2]| {
                        (64..=8192).contains(w) && (64..=8192).contains(h)
                    });
                o.size = parsed.ok_or(format!("--size '{v}': expected WxH, 64 to 8192 each"))?;
            }
            "--script" => o.script = Some(PathBuf::from(value()?)),
            "--headless" => o.headless = true,
            "--frames" => {
                let v = value()?;
                o.frames = Some(
                    v.parse()
                        .map_err(|_| format!("--frames '{v}': not a count"))?,
                );
            }
            "--state" => o.state = Some(PathBuf::from(value()?)),
            "--screenshot" => o.screenshot = PathBuf::from(value()?),
            "--help" | "-h" => return Err(String::new()),
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    if let Some(model) = &o.model
        && !scene_named
    {
        o.scene = SceneKind::Model(model.clone());
    }
    Ok(o)
}

fn main() -> ExitCode {
    let o = match options() {
        Ok(o) => o,
        Err(e) => {
            if !e.is_empty() {
                eprintln!("incise-testbed: {e}");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let script = match &o.script {
        None => Script::default(),
        Some(path) => match std::fs::read_to_string(path)
            .map_err(|e| e.to_string())
            .and_then(|text| Script::parse(&text))
        {
            Ok(script) => script,
            Err(e) => {
                eprintln!("incise-testbed: {}: {e}", path.display());
                return ExitCode::from(1);
            }
        },
    };
    let app = match App::new(o.scene.clone(), o.model.clone(), o.size) {
        Ok(app) => app,
        Err(e) => {
            eprintln!("incise-testbed: scene {}: {e}", o.scene.name());
            return ExitCode::from(1);
        }
    };
    let mut runner = Runner::new(app, script, o.state.clone(), o.screenshot.clone());
    if o.headless {
        // A count of frames when given; else to the script's end; else a default count.
        let limit = match (o.frames, &o.script) {
            (Some(n), _) => n,
            (None, Some(_)) => u64::MAX,
            (None, None) => DEFAULT_HEADLESS_FRAMES,
        };
        while !runner.app.quit && runner.app.stats.frames < limit {
            if let Err(e) = runner.frame(&[]) {
                eprintln!("incise-testbed: {e}");
                return ExitCode::from(1);
            }
            if o.frames.is_none() && o.script.is_some() && runner.script_done() {
                break;
            }
        }
        println!("{}", summary(&runner.app));
        return ExitCode::SUCCESS;
    }
    match window::run(&mut runner, o.frames) {
        Ok(()) => {
            println!("{}", summary(&runner.app));
            ExitCode::SUCCESS
        }
        Err(window::WindowError::NoDisplay(e)) => {
            eprintln!(
                "incise-testbed: cannot open a window ({e}); is DISPLAY set to a running X \
                 server? Without one, run with --headless --script FILE."
            );
            ExitCode::from(2)
        }
        Err(window::WindowError::Frame(e)) => {
            eprintln!("incise-testbed: {e}");
            ExitCode::from(1)
        }
    }
}

/// What the run did and the last second's median times, for the terminal.
fn summary(app: &App) -> String {
    let s = &app.stats;
    format!(
        "{} frames, {} cuts, {} pieces, {} vertices, {} triangles\n\
         last {} frames' medians: frame {:.1} ms, work {:.1} ms (step {:.1} ms, draw {:.1} ms); \
         worst frame {:.1} ms",
        s.frames,
        s.cuts,
        s.pieces,
        app.sim.mesh().vertex_count(),
        app.sim.mesh().triangle_count(),
        s.frame_ms.len(),
        s.frame_ms.median(),
        s.work_ms.median(),
        s.step_ms.median(),
        s.draw_ms.median(),
        s.frame_ms.max()
    )
}
