//! Scripts: timed clicks, drags and keys, one per line, replayed frame by frame (a
//! user's report reproduced, or a test's moves).
//!
//! ```text
//! # frame  action
//! 10 click 200 300                  # left press and release at pixel (200, 300)
//! 20 drag 100 100 500 400 30        # left drag from (100, 100) to (500, 400) over 30 frames
//! 20 grab 300 300 300 450 20        # right drag: grab, pull over 20 frames, let go
//! 25 press left 10 10
//! 26 move 20 20
//! 27 release left 20 20
//! 30 key w                          # a key by the name Key::from_name knows
//! 35 wheel 1
//! 40 screenshot shot.png
//! 60 quit
//! ```

use std::path::PathBuf;

use crate::input::{Button, Input, Key};

/// One thing a script does at a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// Feed an input.
    Input(Input),
    /// Write a screenshot.
    Screenshot(PathBuf),
    /// Stop.
    Quit,
}

/// A parsed script: actions in frame order.
#[derive(Clone, Debug, Default)]
pub struct Script {
    actions: Vec<(u64, Action)>,
    next: usize,
}

impl Script {
    /// Parse a script; an error names the line and what is wrong with it.
    pub fn parse(text: &str) -> Result<Script, String> {
        let mut actions = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            parse_line(line, &mut actions).map_err(|e| format!("line {}: {e}: {line}", n + 1))?;
        }
        // Stable: actions of one frame keep their order in the file.
        actions.sort_by_key(|(frame, _)| *frame);
        Ok(Script { actions, next: 0 })
    }

    /// The actions due at `frame`.
    pub fn due(&mut self, frame: u64) -> Vec<Action> {
        let mut due = Vec::new();
        while let Some((at, action)) = self.actions.get(self.next) {
            if *at > frame {
                break;
            }
            due.push(action.clone());
            self.next += 1;
        }
        due
    }

    /// Whether every action has been taken.
    pub fn is_done(&self) -> bool {
        self.next >= self.actions.len()
    }
}

fn parse_line(line: &str, actions: &mut Vec<(u64, Action)>) -> Result<(), String> {
    let words: Vec<&str> = line.split_whitespace().collect();
    let frame: u64 = words[0]
        .parse()
        .map_err(|_| "the first word must be a frame number".to_string())?;
    let numbers = |from: usize, count: usize| -> Result<Vec<f64>, String> {
        let got: Vec<f64> = words[from..]
            .iter()
            .map(|w| {
                w.parse::<f64>()
                    .map_err(|_| format!("'{w}' is not a number"))
            })
            .collect::<Result<_, _>>()?;
        if got.len() != count || got.iter().any(|x| !x.is_finite()) {
            return Err(format!("expects {count} finite numbers"));
        }
        Ok(got)
    };
    let action = *words.get(1).ok_or("no action")?;
    let mut at = |f: u64, a: Action| actions.push((frame + f, a));
    match action {
        "click" => {
            let p = numbers(2, 2)?;
            at(0, Action::Input(Input::Press(Button::Left, [p[0], p[1]])));
            at(0, Action::Input(Input::Release(Button::Left, [p[0], p[1]])));
        }
        "drag" | "grab" | "orbit" => {
            let p = numbers(2, 5)?;
            let button = match action {
                "drag" => Button::Left,
                "grab" => Button::Right,
                _ => Button::Middle,
            };
            let frames = p[4].max(1.0) as u64;
            at(0, Action::Input(Input::Press(button, [p[0], p[1]])));
            for k in 1..=frames {
                let s = k as f64 / frames as f64;
                let to = [p[0] + (p[2] - p[0]) * s, p[1] + (p[3] - p[1]) * s];
                at(k, Action::Input(Input::Move(to)));
            }
            at(frames, Action::Input(Input::Release(button, [p[2], p[3]])));
        }
        "press" | "release" => {
            let button = match words.get(2).copied() {
                Some("left") => Button::Left,
                Some("right") => Button::Right,
                Some("middle") => Button::Middle,
                _ => return Err("names a button: left, right or middle".into()),
            };
            let p = numbers(3, 2)?;
            let input = if action == "press" {
                Input::Press(button, [p[0], p[1]])
            } else {
                Input::Release(button, [p[0], p[1]])
            };
            at(0, Action::Input(input));
        }
        "move" => {
            let p = numbers(2, 2)?;
            at(0, Action::Input(Input::Move([p[0], p[1]])));
        }
        "wheel" => {
            let p = numbers(2, 1)?;
            at(0, Action::Input(Input::Wheel(p[0])));
        }
        "key" => {
            let name = words.get(2).ok_or("names a key")?;
            let key = Key::from_name(name).ok_or_else(|| format!("no key '{name}'"))?;
            at(0, Action::Input(Input::Key(key)));
        }
        "screenshot" => {
            let path = words.get(2).ok_or("names a file")?;
            at(0, Action::Screenshot(PathBuf::from(path)));
        }
        "quit" => at(0, Action::Quit),
        other => return Err(format!("no action '{other}'")),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drag_becomes_a_press_moves_and_a_release() {
        let mut script = Script::parse("5 drag 0 0 10 20 2\n# note\n9 quit").unwrap();
        assert!(script.due(4).is_empty());
        assert_eq!(
            script.due(5),
            vec![Action::Input(Input::Press(Button::Left, [0.0, 0.0]))]
        );
        assert_eq!(script.due(6), vec![Action::Input(Input::Move([5.0, 10.0]))]);
        assert_eq!(
            script.due(7),
            vec![
                Action::Input(Input::Move([10.0, 20.0])),
                Action::Input(Input::Release(Button::Left, [10.0, 20.0]))
            ]
        );
        assert_eq!(script.due(100), vec![Action::Quit]);
        assert!(script.is_done());
    }

    #[test]
    fn a_bad_line_is_named() {
        let err = Script::parse("1 click 3\n").unwrap_err();
        assert!(err.starts_with("line 1"), "{err}");
        let err = Script::parse("1 key z\n").unwrap_err();
        assert!(err.contains("no key 'z'"), "{err}");
    }
}
