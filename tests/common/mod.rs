//! Shared test support: the proptest configuration and strategies every invariant test
//! reuses, and the checks every cut must pass.
#![allow(dead_code)]

pub mod invariants;
pub mod strategies;
pub mod surfaces;

use incise::cut::CutOptions;
use nalgebra::Matrix4;
use proptest::test_runner::{Config, RngSeed};

/// The property tests' configuration: at least `cases` cases, and a fixed seed unless
/// PROPTEST_RNG_SEED is set, so CI does not pass or fail by the luck of the draw. Longer
/// random hunts (PROPTEST_CASES=2000 with a random seed) find the cases the
/// `*.proptest-regressions` files replay on every run.
pub fn config(cases: u32) -> Config {
    seeded(cases, 2026)
}

/// [`config`] with its own fixed seed (a file whose cases were drawn with it keeps them).
pub fn seeded(cases: u32, seed: u64) -> Config {
    Config {
        cases: Config::default().cases.max(cases),
        rng_seed: if std::env::var("PROPTEST_RNG_SEED").is_ok() {
            Config::default().rng_seed
        } else {
            RngSeed::Fixed(seed)
        },
        ..Config::default()
    }
}

/// [`seeded`] without a regressions file: for inputs (raw call bytes) whose failures are
/// kept as named tests instead.
pub fn unpersisted(cases: u32, seed: u64) -> Config {
    Config {
        failure_persistence: None,
        ..seeded(cases, seed)
    }
}

/// Whether the simulation's render buffers, kept up to date cut by cut, equal buffers
/// built afresh from its mesh and positions.
pub fn render_buffers_are_fresh(sim: &incise::Simulation) -> bool {
    let mut fresh = incise::RenderBuffers::default();
    fresh.update(sim.mesh(), sim.positions(), true);
    *sim.render_buffers() == fresh
}

/// An orthographic camera looking down -z at the square [0, 1]² of the world (the rest
/// sheet), for an 800 x 800 viewport: x in [0, 1] to [-1, 1], y likewise, z in [-1, 1]
/// to [1, -1].
pub fn top_camera() -> (Matrix4<f64>, [f64; 2]) {
    #[rustfmt::skip]
    let m = Matrix4::new(
        2.0, 0.0, 0.0, -1.0,
        0.0, 2.0, 0.0, -1.0,
        0.0, 0.0, -1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    (m, [800.0, 800.0])
}

/// The chordal tolerance the random cut sequences cut a `w` x `h` sheet with, a hundredth
/// of its smaller side, and the options that set it.
pub fn sheet_tolerance(w: f64, h: f64) -> (f64, CutOptions) {
    let tol = 0.01 * w.min(h);
    let options = CutOptions {
        chordal_tolerance: Some(tol),
        ..CutOptions::default()
    };
    (tol, options)
}

/// The fastest vertex of `sim` after `steps` steps of `dt`: a body at rest (or turned
/// rigidly) feels no force and stays still.
pub fn fastest_after_steps(sim: &mut incise::Simulation, steps: usize, dt: f64) -> f64 {
    for _ in 0..steps {
        sim.step(dt).unwrap();
    }
    sim.velocities()
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max)
}
