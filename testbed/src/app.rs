//! The testbed's state and what each input does to it. The window and the headless
//! runner feed it the same [`Input`]s, so a script reproduces what a person did.

use std::path::PathBuf;

use incise::{Camera, CutOptions, RefineOptions, Simulation, SolverKind, SolverSettings};

use crate::camera::Orbit;
use crate::input::{Button, Input, Key};
use crate::scenes::{self, FRAME_DT, SceneKind};
use crate::stats::Stats;
use crate::tools::{DragCut, Grab};

/// The solvers the solver key steps through, the library's default first.
pub const SOLVERS: [SolverKind; 5] = [
    SolverKind::Default,
    SolverKind::Pcg,
    SolverKind::GaussSeidelPcg,
    SolverKind::Cg,
    SolverKind::GaussSeidel,
];

/// A press that moves farther than this, in pixels, is a drag, not a click.
const DRAG_PIXELS: f64 = 4.0;

/// Radians the camera turns per pixel of a middle-drag, and per arrow key.
const TURN_PER_PIXEL: f64 = 0.01;
const TURN_PER_KEY: f64 = 0.1;

/// Distance factor per wheel notch or zoom key.
const ZOOM_STEP: f64 = 0.9;

/// Frames between refreshes of the iterative solver's error to the direct solve.
const ERROR_EVERY: u64 = 30;

/// What the toggles say.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Toggles {
    /// Index into [`SOLVERS`].
    pub solver: usize,
    /// Bisection refinement after each cut.
    pub refine: bool,
    /// Steps stopped.
    pub paused: bool,
    /// Edges drawn.
    pub wireframe: bool,
    /// Triangles coloured by aspect ratio.
    pub quality: bool,
    /// The key list shown.
    pub help: bool,
}

/// A mouse button held down.
#[derive(Copy, Clone, Debug)]
struct Press {
    button: Button,
    at: [f64; 2],
    last: [f64; 2],
    dragging: bool,
}

/// The testbed.
pub struct App {
    /// The scene shown.
    pub kind: SceneKind,
    /// The model file scene 5 loads, if any.
    pub model: Option<PathBuf>,
    /// Its simulation.
    pub sim: Simulation,
    /// The camera.
    pub orbit: Orbit,
    /// The viewport, pixels.
    pub size: [usize; 2],
    /// The toggles.
    pub toggles: Toggles,
    /// Clicks toward a four-click cut, in pixels.
    pub clicks: Vec<[f64; 2]>,
    /// A cut being dragged.
    pub drag: Option<DragCut>,
    /// A vertex being pulled.
    pub grab: Option<Grab>,
    /// The mouse, pixels.
    pub mouse: [f64; 2],
    /// Figures.
    pub stats: Stats,
    /// Asked to close.
    pub quit: bool,
    /// Asked for a screenshot.
    pub screenshot: bool,
    press: Option<Press>,
    step_once: bool,
}

impl App {
    /// The testbed on `kind` in a viewport of `size` pixels.
    pub fn new(kind: SceneKind, model: Option<PathBuf>, size: [usize; 2]) -> incise::Result<App> {
        let toggles = Toggles {
            solver: 0,
            refine: true,
            paused: false,
            wireframe: false,
            quality: false,
            help: false,
        };
        let scene = scenes::build(&kind, solver_settings(toggles), cut_options(toggles))?;
        Ok(App {
            kind,
            model,
            sim: scene.sim,
            orbit: scene.orbit,
            size,
            toggles,
            clicks: Vec::new(),
            drag: None,
            grab: None,
            mouse: [0.0; 2],
            stats: Stats::default(),
            quit: false,
            screenshot: false,
            press: None,
            step_once: false,
        })
    }

    /// The camera the user looks through now.
    pub fn camera(&self) -> Camera {
        let size = [self.size[0].max(1), self.size[1].max(1)];
        Camera {
            view_projection: self.orbit.view_projection(size),
            viewport: [size[0] as f64, size[1] as f64],
        }
    }

    /// Take one input in.
    pub fn handle(&mut self, input: Input) {
        match input {
            Input::Press(button, at) => {
                self.mouse = at;
                self.press = Some(Press {
                    button,
                    at,
                    last: at,
                    dragging: false,
                });
                if button == Button::Right {
                    let camera = self.camera();
                    match Grab::begin(&mut self.sim, &camera, at) {
                        Ok(grab) => self.grab = grab,
                        Err(e) => self.stats.message = format!("grab: {e}"),
                    }
                }
            }
            Input::Move(to) => self.moved(to),
            Input::Release(button, at) => self.released(button, at),
            Input::Wheel(notches) => self.orbit.zoom(ZOOM_STEP.powf(notches)),
            Input::Key(key) => self.key(key),
        }
    }

    fn moved(&mut self, to: [f64; 2]) {
        self.mouse = to;
        let Some(mut press) = self.press else {
            return;
        };
        let camera = self.camera();
        let far = (to[0] - press.at[0]).hypot(to[1] - press.at[1]) > DRAG_PIXELS;
        match press.button {
            Button::Left if press.dragging => {
                if let Some(drag) = &mut self.drag {
                    let grown = drag.extend(&mut self.sim, &camera, to);
                    self.take_stretch(grown);
                }
            }
            Button::Left if far => {
                press.dragging = true;
                self.clicks.clear();
                match DragCut::begin(&mut self.sim, &camera, press.at) {
                    Ok(mut drag) => {
                        let grown = drag.extend(&mut self.sim, &camera, to);
                        self.drag = Some(drag);
                        self.take_stretch(grown);
                    }
                    Err(e) => {
                        self.stats.message = format!("drag cut refused: {e}");
                        self.press = None;
                        return;
                    }
                }
            }
            Button::Middle => self.orbit.turn(
                -(to[0] - press.last[0]) * TURN_PER_PIXEL,
                (to[1] - press.last[1]) * TURN_PER_PIXEL,
            ),
            Button::Right => {
                let eye = self.orbit.eye();
                if let Some(grab) = &mut self.grab {
                    grab.aim(&self.sim, &camera, eye, to);
                }
            }
            Button::Left => {}
        }
        press.last = to;
        // A refused drag let go of the press; otherwise it goes on.
        if self.press.is_some() {
            self.press = Some(press);
        }
    }

    fn released(&mut self, button: Button, at: [f64; 2]) {
        self.moved(at);
        let press = self.press.take();
        match button {
            Button::Left => {
                if let Some(drag) = self.drag.take() {
                    match drag.end(&mut self.sim) {
                        Ok(last) => {
                            if let Some(stretch) = last {
                                self.stats.stretch_made(stretch);
                            }
                            match self.stats.drag_ended() {
                                Some(total) => {
                                    self.stats.cuts += 1;
                                    self.stats.message = format!(
                                        "drag cut: {} triangles crossed, {} pieces, {:.2} ms in all",
                                        total.crossed_triangles, total.pieces, total.time_ms.total
                                    );
                                }
                                None => {
                                    self.stats.message = "the stroke cut nothing".into();
                                }
                            }
                        }
                        Err(e) => {
                            self.stats.drag_ended();
                            self.stats.message = format!("drag cut refused: {e}");
                        }
                    }
                } else if press.is_some_and(|p| p.button == Button::Left) {
                    self.click(at);
                }
            }
            Button::Right => {
                if let Some(grab) = self.grab.take()
                    && let Err(e) = grab.release(&mut self.sim)
                {
                    self.stats.message = format!("release: {e}");
                }
            }
            Button::Middle => {}
        }
    }

    /// A click: the fourth makes the Bézier cut through the camera.
    fn click(&mut self, at: [f64; 2]) {
        self.clicks.push(at);
        if self.clicks.len() < 4 {
            return;
        }
        let clicks = std::mem::take(&mut self.clicks);
        let camera = self.camera();
        match self
            .sim
            .cut_screen(&camera.view_projection, camera.viewport, &clicks)
        {
            Ok(report) => {
                self.stats.cuts += 1;
                self.stats.message = format!(
                    "cut: {} triangles crossed, {} pieces, {:.2} ms",
                    report.crossed_triangles, report.pieces, report.time_ms.total
                );
                self.stats.cut_made(report);
            }
            Err(e) => self.stats.message = format!("cut refused: {e}"),
        }
    }

    fn take_stretch(&mut self, grown: incise::Result<Option<incise::CutReport>>) {
        match grown {
            Ok(Some(report)) => self.stats.stretch_made(report),
            Ok(None) => {}
            Err(e) => {
                self.stats.drag_ended();
                self.stats.message = format!("drag cut refused: {e}");
                if let Some(drag) = self.drag.take() {
                    drag.abandon(&mut self.sim);
                }
                self.press = None;
            }
        }
    }

    fn key(&mut self, key: Key) {
        match key {
            Key::Scene(n) => match SceneKind::from_number(n, self.model.as_ref()) {
                Some(kind) => {
                    self.kind = kind;
                    self.reset();
                }
                None => self.stats.message = format!("no scene {n}"),
            },
            Key::Wireframe => self.toggles.wireframe ^= true,
            Key::Quality => self.toggles.quality ^= true,
            Key::Solver => {
                self.toggles.solver = (self.toggles.solver + 1) % SOLVERS.len();
                match self.sim.set_solver(solver_settings(self.toggles)) {
                    Ok(()) => {
                        self.stats.error_vs_direct = None;
                        self.stats.message = format!("solver: {:?}", self.solver());
                    }
                    Err(e) => self.stats.message = format!("solver: {e}"),
                }
            }
            Key::Refine => {
                self.toggles.refine ^= true;
                match self.sim.set_cut_options(cut_options(self.toggles)) {
                    Ok(()) => {
                        self.stats.message = format!(
                            "refinement {}",
                            if self.toggles.refine { "on" } else { "off" }
                        )
                    }
                    Err(e) => self.stats.message = format!("refinement: {e}"),
                }
            }
            Key::Pause => self.toggles.paused ^= true,
            Key::Step => self.step_once = true,
            Key::Reset => self.reset(),
            Key::Clear => self.clicks.clear(),
            Key::Help => self.toggles.help ^= true,
            Key::OrbitLeft => self.orbit.turn(-TURN_PER_KEY, 0.0),
            Key::OrbitRight => self.orbit.turn(TURN_PER_KEY, 0.0),
            Key::OrbitUp => self.orbit.turn(0.0, TURN_PER_KEY),
            Key::OrbitDown => self.orbit.turn(0.0, -TURN_PER_KEY),
            Key::ZoomIn => self.orbit.zoom(ZOOM_STEP),
            Key::ZoomOut => self.orbit.zoom(1.0 / ZOOM_STEP),
            Key::Screenshot => self.screenshot = true,
            Key::Quit => self.quit = true,
        }
    }

    /// The scene as it started, with the current toggles.
    pub fn reset(&mut self) {
        match scenes::build(
            &self.kind,
            solver_settings(self.toggles),
            cut_options(self.toggles),
        ) {
            Ok(scene) => {
                self.sim = scene.sim;
                self.orbit = scene.orbit;
                self.clicks.clear();
                self.drag = None;
                self.grab = None;
                self.press = None;
                self.stats = Stats {
                    frame_ms: std::mem::take(&mut self.stats.frame_ms),
                    work_ms: std::mem::take(&mut self.stats.work_ms),
                    draw_ms: std::mem::take(&mut self.stats.draw_ms),
                    step_ms: std::mem::take(&mut self.stats.step_ms),
                    frames: self.stats.frames,
                    message: format!("scene: {}", self.kind.name()),
                    ..Stats::default()
                };
            }
            Err(e) => self.stats.message = format!("scene {}: {e}", self.kind.name()),
        }
    }

    /// The solver in use.
    pub fn solver(&self) -> SolverKind {
        SOLVERS[self.toggles.solver]
    }

    /// One frame's simulation: the grabbed vertex pulled, one step unless paused.
    pub fn advance(&mut self) {
        self.stats.frames += 1;
        self.count_topology();
        if let Some(grab) = self.grab
            && let Err(e) = grab.pull(&mut self.sim, FRAME_DT)
        {
            self.stats.message = format!("grab: {e}");
            self.grab = None;
        }
        if self.toggles.paused && !self.step_once {
            self.stats.pieces = self.sim.piece_count();
            return;
        }
        self.step_once = false;
        match self.sim.step(FRAME_DT) {
            Ok(report) => {
                self.stats.step_ms.push(report.time_ms);
                self.stats.step = Some(report);
            }
            Err(e) => {
                self.stats.message = format!("step refused, paused: {e}");
                self.toggles.paused = true;
            }
        }
        if self.solver() != SolverKind::Default && self.stats.frames % ERROR_EVERY == 0 {
            self.stats.error_vs_direct = self.sim.last_solve_relative_error().ok().flatten();
        }
        self.stats.pieces = self.sim.piece_count();
        for event in self.sim.poll_events() {
            if let incise::SimEvent::PiecesChanged { before, after } = event {
                self.stats.message = format!("pieces: {before} -> {after}");
            }
        }
    }
}

impl App {
    /// The figures that change only with the topology, counted again when it changed.
    fn count_topology(&mut self) {
        let version = self.sim.topology_version();
        if self.stats.counted_version != Some(version) {
            let mesh = self.sim.mesh();
            self.stats.crack_edges = mesh.edges().iter().filter(|e| e.is_crack()).count();
            self.stats.conformal = mesh.is_conformal();
            self.stats.counted_version = Some(version);
        }
    }
}

fn solver_settings(toggles: Toggles) -> SolverSettings {
    SolverSettings {
        kind: SOLVERS[toggles.solver],
        ..SolverSettings::default()
    }
}

fn cut_options(toggles: Toggles) -> CutOptions {
    CutOptions {
        refine: toggles.refine.then(RefineOptions::default),
        ..CutOptions::default()
    }
}
