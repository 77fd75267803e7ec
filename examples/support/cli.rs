//! The examples' common command line: `--out DIR` (default `./incise-out`) and
//! `--steps N`.

use std::path::PathBuf;

/// The output folder and the step count (`default_steps` when not given).
pub fn out_and_steps(default_steps: usize) -> Result<(PathBuf, usize), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
    };
    let out = value("--out").map_or_else(|| PathBuf::from("incise-out"), PathBuf::from);
    let steps: usize = value("--steps").map_or(Ok(default_steps), |s| s.parse())?;
    Ok((out, steps))
}
