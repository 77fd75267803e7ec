//! What a person does, as the window reports it or a script replays it.

/// A mouse button.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Button {
    /// Clicks and drags cut.
    Left,
    /// Drags grab and pull.
    Right,
    /// Drags orbit the camera.
    Middle,
}

/// A command key.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Key {
    /// Switch to scene n (1-based, as the keys 1 to 5 are).
    Scene(usize),
    /// Wireframe on or off.
    Wireframe,
    /// Colour triangles by their aspect ratio, or by texture.
    Quality,
    /// The next solver.
    Solver,
    /// The bisection refinement after a cut on or off.
    Refine,
    /// Pause or run.
    Pause,
    /// One step while paused.
    Step,
    /// The scene as it started.
    Reset,
    /// Forget the clicks made so far.
    Clear,
    /// The key list on or off.
    Help,
    /// Orbit left, right, up, down.
    OrbitLeft,
    /// See [`Key::OrbitLeft`].
    OrbitRight,
    /// See [`Key::OrbitLeft`].
    OrbitUp,
    /// See [`Key::OrbitLeft`].
    OrbitDown,
    /// Move the camera nearer.
    ZoomIn,
    /// Move the camera away.
    ZoomOut,
    /// Write a screenshot (to the path given by `--screenshot`).
    Screenshot,
    /// Close the testbed.
    Quit,
}

impl Key {
    /// The key a script names (the same letter the keyboard uses: `w`, `q`, `s`, `b`,
    /// `space`, `n`, `r`, `c`, `h`, `left`, `right`, `up`, `down`, `+`, `-`, `p`,
    /// `escape`, `1` to `5`).
    pub fn from_name(name: &str) -> Option<Key> {
        Some(match name {
            "w" => Key::Wireframe,
            "q" => Key::Quality,
            "s" => Key::Solver,
            "b" => Key::Refine,
            "space" => Key::Pause,
            "n" => Key::Step,
            "r" => Key::Reset,
            "c" => Key::Clear,
            "h" => Key::Help,
            "left" => Key::OrbitLeft,
            "right" => Key::OrbitRight,
            "up" => Key::OrbitUp,
            "down" => Key::OrbitDown,
            "+" | "=" => Key::ZoomIn,
            "-" => Key::ZoomOut,
            "p" => Key::Screenshot,
            "escape" => Key::Quit,
            digit => match digit.parse::<usize>() {
                Ok(n @ 1..=9) => Key::Scene(n),
                _ => return None,
            },
        })
    }
}

/// One thing done, in window pixels (origin top-left, y down).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Input {
    /// A button went down at a point.
    Press(Button, [f64; 2]),
    /// The mouse moved to a point.
    Move([f64; 2]),
    /// A button came up at a point.
    Release(Button, [f64; 2]),
    /// The wheel turned (positive away from the user: zoom in).
    Wheel(f64),
    /// A key was pressed.
    Key(Key),
}
