//! The calls of the `solvers` fuzz target, read from its bytes: the public linear algebra
//! (`incise::solve`) handed any matrix — including patterns and values that disagree
//! with each other (which the constructors must refuse), the same pattern in a new `Arc`
//! and values changed under a kept analysis — any vectors and any settings. Every call must return (`Ok` or a named `Err`), never panic or hang; shared
//! with tests/api_call_sequences.rs, which runs random inputs through it on every test.

use std::sync::Arc;

use incise::solve::{
    LinearSolver, NormalisationKind, NormalisationSettings, SolverKind, SolverSettings,
    SparsityPattern, SymmetricCsc, estimate_condition, normalise,
};

// It reads no points or vectors of the sheet (its vectors are the solvers').
#[allow(dead_code)]
#[path = "reader.rs"]
mod reader;
use reader::Reader;

/// Largest order the decoder builds (the dense routines are cubic).
const MAX_ORDER: usize = 24;

const KINDS: [SolverKind; 5] = [
    SolverKind::Cg,
    SolverKind::Pcg,
    SolverKind::GaussSeidel,
    SolverKind::GaussSeidelPcg,
    SolverKind::Direct,
];

const NORMALISATIONS: [NormalisationKind; 5] = [
    NormalisationKind::None,
    NormalisationKind::ExactPower,
    NormalisationKind::LdltDiagonal,
    NormalisationKind::NewtonSchulz,
    NormalisationKind::Log,
];

/// A vector of `len` numbers, or shorter when the input runs out.
fn vector(r: &mut Reader<'_>, len: usize) -> Vec<f64> {
    (0..len).map_while(|_| r.num()).collect()
}

/// A length: mostly the matrix's order, sometimes one off or empty.
fn length(r: &mut Reader<'_>, n: usize) -> Option<usize> {
    Some(match r.byte()? % 8 {
        0 => n + 1,
        1 => n.saturating_sub(1),
        2 => 0,
        _ => n,
    })
}

/// A symmetric matrix from triplets of a small order, diagonally dominant or not.
fn matrix(r: &mut Reader<'_>) -> Option<SymmetricCsc> {
    let n = r.byte()? as usize % (MAX_ORDER + 1);
    let entries = r.byte()? as usize % 64;
    let mut triplets = Vec::new();
    for _ in 0..entries {
        let (i, j) = (r.id(n)? as usize, r.id(n)? as usize);
        let v = r.num()?;
        triplets.push((i, j, v));
        if i != j {
            triplets.push((j, i, v));
        }
    }
    if r.byte()? % 2 == 0 {
        // Diagonally dominant: positive definite, which the solvers can finish.
        for i in 0..n {
            triplets.push((i, i, 4.0 * entries as f64 + 1.0));
        }
    }
    SymmetricCsc::from_triplets(n, &triplets).ok()
}

/// A matrix of full 3 x 3 vertex blocks (the shape of every step's system, which the
/// direct solver analyses on its vertex graph) over random couplings, every diagonal
/// block present; dominant or not, stored in full or as the upper triangle.
fn block_matrix(r: &mut Reader<'_>) -> Option<SymmetricCsc> {
    let vertices = r.byte()? as usize % (MAX_ORDER / 3 + 1);
    let couplings = r.byte()? as usize % 24;
    let mut triplets = Vec::new();
    // Block (p, q) and its transpose, all nine entries stored (zeros too).
    let couple = |p: usize, q: usize, v: f64, triplets: &mut Vec<(usize, usize, f64)>| {
        for i in 0..3 {
            for j in 0..3 {
                let x = v * (1 + i + 2 * j) as f64 / 8.0;
                triplets.push((3 * p + i, 3 * q + j, x));
                triplets.push((3 * q + j, 3 * p + i, x));
            }
        }
    };
    for _ in 0..couplings {
        let (p, q) = (r.id(vertices)? as usize, r.id(vertices)? as usize);
        let v = r.num()?;
        couple(p, q, v, &mut triplets);
    }
    let dominant = r.byte()? % 2 == 0;
    for v in 0..vertices {
        couple(v, v, if dominant { 0.0 } else { r.num()? }, &mut triplets);
        if dominant {
            for i in 0..3 {
                triplets.push((3 * v + i, 3 * v + i, 4.0 * couplings as f64 + 1.0));
            }
        }
    }
    if r.byte()? % 2 == 0 {
        triplets.retain(|&(i, j, _)| i <= j);
    }
    SymmetricCsc::from_triplets(3 * vertices, &triplets).ok()
}

/// Change the matrix the ways a caller can: its tables taken apart and put together
/// again broken (the constructors must refuse, and the matrix then stays as it was), the
/// same pattern in a new `Arc` (a kept analysis no longer applies), or a value changed
/// under a kept analysis.
fn tamper(a: &mut SymmetricCsc, r: &mut Reader<'_>) -> Option<()> {
    let (mut n, mut col_ptr, mut rows) = (a.n(), a.col_ptr().to_vec(), a.rows().to_vec());
    let mut values = a.values().to_vec();
    match r.byte()? % 8 {
        0 => n = r.byte()? as usize,
        1 => {
            col_ptr.pop();
        }
        2 => col_ptr.push(r.byte()? as usize),
        3 => {
            let k = r.byte()? as usize % rows.len().max(1);
            let row = r.byte()? as usize;
            if let Some(slot) = rows.get_mut(k) {
                *slot = row;
            }
        }
        4 => {
            rows.pop();
        }
        5 => {
            values.pop();
        }
        6 => {
            let k = r.byte()? as usize % a.values().len().max(1);
            let v = r.num()?;
            if let Some(x) = a.values_mut().get_mut(k) {
                *x = v;
            }
            return Some(());
        }
        _ => {}
    }
    if let Ok(pattern) = SparsityPattern::new(n, col_ptr, rows) {
        if let Ok(m) = SymmetricCsc::new(Arc::new(pattern), values) {
            *a = m;
        }
    }
    Some(())
}

fn settings(r: &mut Reader<'_>) -> Option<SolverSettings> {
    let normalisation = NormalisationSettings {
        kind: NORMALISATIONS[r.byte()? as usize % NORMALISATIONS.len()],
        p: if r.byte()? % 2 == 0 { 0.5 } else { r.num()? },
        epsilon: r.num()?,
        iterations: r.byte()? as usize % 40,
        covariance: r.byte()? % 2 == 0,
        preserve_solution: r.byte()? % 2 == 0,
        force: r.byte()? % 2 == 0,
    };
    Some(SolverSettings {
        kind: KINDS[r.byte()? as usize % KINDS.len()],
        tolerance: if r.byte()? % 2 == 0 { 1e-8 } else { r.num()? },
        max_iterations: r.byte()? as usize * 4,
        normalisation: if r.byte()? % 2 == 0 {
            NormalisationSettings::default()
        } else {
            normalisation
        },
        background_analysis: r.byte()? % 2 == 0,
    })
}

/// Run the calls `data` encodes.
pub fn run(data: &[u8]) {
    run_with(data, matrix)
}

/// [`run`] with every matrix made of full vertex blocks (until tampered with).
pub fn run_blocks(data: &[u8]) {
    run_with(data, block_matrix)
}

fn run_with(data: &[u8], matrix: fn(&mut Reader<'_>) -> Option<SymmetricCsc>) {
    let mut r = Reader::new(data);
    let Some(mut a) = matrix(&mut r) else {
        return;
    };
    // Solvers kept across calls, so cached analyses meet changed matrices.
    let mut solvers: Vec<Box<dyn LinearSolver>> = Vec::new();
    for _ in 0..24 {
        let Some(op) = r.byte() else { return };
        let ok = match op % 8 {
            0 => match matrix(&mut r) {
                Some(m) => {
                    a = m;
                    Some(())
                }
                None => None,
            },
            1 => tamper(&mut a, &mut r),
            2 => settings(&mut r).map(|s| {
                if let Ok(solver) = s.build() {
                    solvers.push(solver);
                }
            }),
            3 => (|| {
                let k = r.byte()? as usize;
                let (lb, lx) = (length(&mut r, a.n())?, length(&mut r, a.n())?);
                let b = vector(&mut r, lb);
                let mut x = vector(&mut r, lx);
                x.resize(lx, 0.0);
                let n = solvers.len();
                if let Some(solver) = solvers.get_mut(k % n.max(1)) {
                    // Sometimes prepared for the matrix's pattern first, as a step after
                    // a cut prepares the direct solver on a second thread.
                    if k % 3 == 0 {
                        let _ = (solver.needs_preparing(&a), solver.prepare(&a));
                    }
                    let _ = solver.solve(&a, &b, &mut x);
                }
                Some(())
            })(),
            4 => r.byte().map(|k| {
                let _ = estimate_condition(&a, k as usize);
            }),
            5 => settings(&mut r).map(|s| {
                let _ = normalise(&a, &s.normalisation);
            }),
            6 => r.byte().map(|k| {
                let _ = SymmetricCsc::from_dense(&a.to_dense());
                // The dense matrix functions with few or many iterations, on the matrix
                // and on its covariance form.
                for kind in [
                    NormalisationKind::LdltDiagonal,
                    NormalisationKind::NewtonSchulz,
                ] {
                    let s = NormalisationSettings {
                        kind,
                        iterations: 1 + k as usize % 40,
                        covariance: k % 2 == 0,
                        ..NormalisationSettings::default()
                    };
                    let _ = normalise(&a, &s);
                }
            }),
            _ => length(&mut r, a.n()).map(|len| {
                let x = vec![1.0; len];
                let mut y = vec![0.0; len];
                a.multiply(&x, &mut y);
                let _ = (a.diagonal(), a.to_dense(), a.to_matrix_market());
            }),
        };
        if ok.is_none() {
            return;
        }
    }
}
