//! One frame, the same in the window and headless: the script's actions and the
//! inputs taken in, the simulation advanced, the frame drawn, the state and any
//! screenshot written.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::app::App;
use crate::input::Input;
use crate::raster::Frame;
use crate::script::{Action, Script};

/// A running testbed.
pub struct Runner {
    /// The testbed.
    pub app: App,
    /// What was drawn last.
    pub frame: Frame,
    script: Script,
    state: Option<PathBuf>,
    screenshot: PathBuf,
    last_start: Option<Instant>,
}

impl Runner {
    /// A runner of `app` playing `script`, writing the state to `state` (if given) and
    /// screenshots to `screenshot`.
    pub fn new(app: App, script: Script, state: Option<PathBuf>, screenshot: PathBuf) -> Runner {
        let frame = Frame::new(app.size[0], app.size[1]);
        Runner {
            app,
            frame,
            script,
            state,
            screenshot,
            last_start: None,
        }
    }

    /// Whether the script has run out (a headless run then stops).
    pub fn script_done(&self) -> bool {
        self.script.is_done()
    }

    /// Run one frame with the inputs the window saw; an error is a file that could not
    /// be written.
    pub fn frame(&mut self, inputs: &[Input]) -> Result<(), String> {
        let start = Instant::now();
        if let Some(last) = self.last_start.replace(start) {
            let ms = start.duration_since(last).as_secs_f64() * 1e3;
            self.app.stats.frame_ms.push(ms);
        }
        let mut shots: Vec<PathBuf> = Vec::new();
        for action in self.script.due(self.app.stats.frames) {
            match action {
                Action::Input(input) => self.app.handle(input),
                Action::Screenshot(path) => shots.push(path),
                Action::Quit => self.app.quit = true,
            }
        }
        for &input in inputs {
            self.app.handle(input);
        }
        if std::mem::take(&mut self.app.screenshot) {
            shots.push(self.screenshot.clone());
        }
        if [self.frame.width, self.frame.height] != self.app.size {
            self.frame = Frame::new(self.app.size[0], self.app.size[1]);
        }
        self.app.advance();
        let drawing = Instant::now();
        crate::render::draw(&self.app, &mut self.frame);
        let done = Instant::now();
        self.app
            .stats
            .draw_ms
            .push(done.duration_since(drawing).as_secs_f64() * 1e3);
        self.app
            .stats
            .work_ms
            .push(done.duration_since(start).as_secs_f64() * 1e3);
        for path in shots {
            save_png(&self.frame, &path).map_err(|e| format!("{}: {e}", path.display()))?;
            self.app.stats.message = format!("screenshot: {}", path.display());
        }
        if let Some(path) = &self.state {
            crate::state::write(&self.app, path).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        Ok(())
    }
}

/// The frame as an RGB PNG.
pub fn save_png(frame: &Frame, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut encoder = png::Encoder::new(file, frame.width as u32, frame.height as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    let bytes: Vec<u8> = frame
        .color
        .iter()
        .flat_map(|c| [(c >> 16) as u8, (c >> 8) as u8, *c as u8])
        .collect();
    writer.write_image_data(&bytes)?;
    Ok(())
}
