//! The window (minifb: an X11 window with a plain pixel buffer, no GPU driver): the
//! mouse and keys become [`Input`]s each frame, the frame is drawn into the buffer.

use minifb::{KeyRepeat, MouseButton, MouseMode, Window, WindowOptions};

use crate::input::{Button, Input, Key};
use crate::runner::Runner;

/// Frames a second the window aims at.
const TARGET_FPS: usize = 60;

/// Why the window could not run.
#[derive(Debug)]
pub enum WindowError {
    /// No window could be opened (no display, most often).
    NoDisplay(String),
    /// A frame failed (a file that could not be written).
    Frame(String),
}

/// Run `runner` in a window until it is closed, asked to quit, or has drawn `limit`
/// frames.
pub fn run(runner: &mut Runner, limit: Option<u64>) -> Result<(), WindowError> {
    let [width, height] = runner.app.size;
    let mut window = Window::new(
        "incise testbed",
        width,
        height,
        WindowOptions {
            resize: true,
            ..WindowOptions::default()
        },
    )
    .map_err(|e| WindowError::NoDisplay(e.to_string()))?;
    window.set_target_fps(TARGET_FPS);
    let mut held = [false; 3];
    let mut mouse: Option<[f64; 2]> = None;
    let limit = limit.unwrap_or(u64::MAX);
    while window.is_open() && !runner.app.quit && runner.app.stats.frames < limit {
        let (w, h) = window.get_size();
        if w > 0 && h > 0 {
            runner.app.size = [w, h];
        }
        let inputs = inputs(&window, &mut held, &mut mouse);
        runner.frame(&inputs).map_err(WindowError::Frame)?;
        let frame = &runner.frame;
        window
            .update_with_buffer(&frame.color, frame.width, frame.height)
            .map_err(|e| WindowError::Frame(e.to_string()))?;
    }
    Ok(())
}

/// What changed since the last frame: the mouse's moves and buttons, the wheel, keys.
fn inputs(window: &Window, held: &mut [bool; 3], mouse: &mut Option<[f64; 2]>) -> Vec<Input> {
    let mut inputs = Vec::new();
    let at = window
        .get_mouse_pos(MouseMode::Pass)
        .map(|(x, y)| [x as f64, y as f64]);
    if let Some(p) = at
        && *mouse != Some(p)
    {
        inputs.push(Input::Move(p));
        *mouse = Some(p);
    }
    let here = mouse.unwrap_or([0.0; 2]);
    for (k, (minifb, button)) in [
        (MouseButton::Left, Button::Left),
        (MouseButton::Right, Button::Right),
        (MouseButton::Middle, Button::Middle),
    ]
    .into_iter()
    .enumerate()
    {
        let down = window.get_mouse_down(minifb);
        if down != held[k] {
            held[k] = down;
            inputs.push(if down {
                Input::Press(button, here)
            } else {
                Input::Release(button, here)
            });
        }
    }
    if let Some((_, dy)) = window.get_scroll_wheel()
        && dy != 0.0
    {
        inputs.push(Input::Wheel(dy.signum() as f64));
    }
    for key in window.get_keys_pressed(KeyRepeat::Yes) {
        if let Some(key) = key_of(key) {
            inputs.push(Input::Key(key));
        }
    }
    inputs
}

fn key_of(key: minifb::Key) -> Option<Key> {
    use minifb::Key as K;
    Some(match key {
        K::Key1 => Key::Scene(1),
        K::Key2 => Key::Scene(2),
        K::Key3 => Key::Scene(3),
        K::Key4 => Key::Scene(4),
        K::Key5 => Key::Scene(5),
        K::W => Key::Wireframe,
        K::Q => Key::Quality,
        K::S => Key::Solver,
        K::B => Key::Refine,
        K::Space => Key::Pause,
        K::N => Key::Step,
        K::R => Key::Reset,
        K::C => Key::Clear,
        K::H => Key::Help,
        K::Left => Key::OrbitLeft,
        K::Right => Key::OrbitRight,
        K::Up => Key::OrbitUp,
        K::Down => Key::OrbitDown,
        K::Equal | K::NumPadPlus => Key::ZoomIn,
        K::Minus | K::NumPadMinus => Key::ZoomOut,
        K::P => Key::Screenshot,
        K::Escape => Key::Quit,
        _ => return None,
    })
}
