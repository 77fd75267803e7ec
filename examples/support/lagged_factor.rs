//! The frame-budget issue's suggested method, measured: CG preconditioned by the
//! Cholesky factor of an earlier step's matrix, plain and warped by per-vertex rotations
//! since then (`z = Q A_old⁻¹ Qᵀ r`, `Q` the polar rotation of the area-weighted sum of
//! the star's element rotation changes), warm-started from the previous step's velocity
//! change. The study records consecutive steps of a running simulation (its matrix, the
//! direct solution and the element rotations) and solves each with the factor of the one
//! `lag` steps before. It stops on the true error to the direct solution (an oracle no
//! solver has), so its iteration counts are the fewest any stopping rule could give.

use std::time::Instant;

use incise::solve::{DirectCholesky, SymmetricCsc};
use incise::{Simulation, TriangleId, VertexId};
use nalgebra::{Matrix3, Vector3};

/// One recorded step.
struct Recorded {
    matrix: SymmetricCsc,
    rhs: Vec<f64>,
    exact: Vec<f64>,
    /// Element rotations (the in-plane frame and its normal), by triangle slot.
    rotations: Vec<Matrix3<f64>>,
}

/// What one lag measured: medians over the recorded steps.
pub struct LagRow {
    pub lag: usize,
    /// Iterations to the target error with the factor as it is (`None`: not within the cap).
    pub plain: Option<usize>,
    /// The same, warped.
    pub warped: Option<usize>,
    /// Time of the warped solve to the target, ms.
    pub warped_ms: f64,
}

/// The study's figures.
pub struct LagStudy {
    pub rows: Vec<LagRow>,
    /// A numeric factorisation, ms (median).
    pub factorise_ms: f64,
    /// One solve with a kept factor (both triangular solves), ms (median).
    pub triangular_ms: f64,
    /// One product with the matrix, ms (median).
    pub multiply_ms: f64,
    /// The element pass and fill of a step, ms (median).
    pub element_pass_ms: f64,
    /// A whole step with the direct solver, ms (median).
    pub direct_step_ms: f64,
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn median_count(values: &mut [Option<usize>]) -> Option<usize> {
    // `None` (over the cap) sorts last.
    values.sort_by_key(|v| v.unwrap_or(usize::MAX));
    values[values.len() / 2]
}

fn rotations(sim: &Simulation) -> Vec<Matrix3<f64>> {
    sim.assembly()
        .rotations()
        .map(|q| {
            let (a, b) = (q.column(0).into_owned(), q.column(1).into_owned());
            Matrix3::from_columns(&[a, b, a.cross(&b)])
        })
        .collect()
}

/// Per free vertex, the rotation that carries the old element frames of its star closest
/// to the new ones.
fn vertex_warps(
    sim: &Simulation,
    old: &[Matrix3<f64>],
    new: &[Matrix3<f64>],
    free: &[usize],
) -> Vec<Matrix3<f64>> {
    let mut sums = vec![Matrix3::zeros(); sim.positions().len()];
    for t in 0..sim.mesh().triangle_count() {
        let id = TriangleId(t as u32);
        let (Some(triangle), Some(area)) = (sim.mesh().triangle(id), sim.mesh().area(id)) else {
            continue;
        };
        let change = new[t] * old[t].transpose() * area;
        for v in triangle.vertices {
            sums[v.index()] += change;
        }
    }
    free.iter()
        .map(|&v| {
            let svd = sums[v].svd(true, true);
            match (svd.u, svd.v_t) {
                (Some(u), Some(v_t)) => u * v_t,
                _ => Matrix3::identity(),
            }
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Preconditioned CG from `x` until the error to `exact` is at most `target` (relative),
/// or `cap` iterations; the iterations taken, `None` past the cap.
fn solve_to(
    step: &Recorded,
    factor: &mut DirectCholesky,
    warps: Option<&[Matrix3<f64>]>,
    x: &mut [f64],
    target: f64,
    cap: usize,
) -> incise::Result<Option<usize>> {
    let (a, b, exact) = (&step.matrix, &step.rhs, &step.exact);
    let n = a.n();
    let (mut turned, mut solved) = (vec![0.0; n], vec![0.0; n]);
    let mut precondition = |r: &[f64], z: &mut [f64]| -> incise::Result<()> {
        let Some(q) = warps else {
            return factor.solve_factored(r, z);
        };
        for (k, q) in q.iter().enumerate() {
            let v = q.transpose() * Vector3::new(r[3 * k], r[3 * k + 1], r[3 * k + 2]);
            turned[3 * k..3 * k + 3].copy_from_slice(v.as_slice());
        }
        factor.solve_factored(&turned, &mut solved)?;
        for (k, q) in q.iter().enumerate() {
            let v = q * Vector3::new(solved[3 * k], solved[3 * k + 1], solved[3 * k + 2]);
            z[3 * k..3 * k + 3].copy_from_slice(v.as_slice());
        }
        Ok(())
    };
    let exact_norm = dot(exact, exact).sqrt();
    let error = |x: &[f64]| {
        x.iter()
            .zip(exact)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
            / exact_norm
    };
    let mut ap = vec![0.0; n];
    a.multiply(x, &mut ap);
    let mut r: Vec<f64> = b.iter().zip(&ap).map(|(b, ax)| b - ax).collect();
    let mut z = vec![0.0; n];
    precondition(&r, &mut z)?;
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for iteration in 0..=cap {
        if error(x) <= target {
            return Ok(Some(iteration));
        }
        a.multiply(&p, &mut ap);
        let alpha = rz / dot(&p, &ap);
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        precondition(&r, &mut z)?;
        let next = dot(&r, &z);
        let beta = next / rz;
        rz = next;
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    Ok(None)
}

/// Record `steps` steps of `sim` (stepping it with its own, direct, solver) and solve
/// each with the factor of the step `lag` before, for each lag in `lags`.
pub fn study(
    sim: &mut Simulation,
    steps: usize,
    lags: &[usize],
    target: f64,
    cap: usize,
) -> Result<LagStudy, Box<dyn std::error::Error>> {
    let dt = 1.0 / 60.0;
    let free: Vec<usize> = (0..sim.positions().len())
        .filter(|&v| !sim.is_pinned(VertexId(v as u32)))
        .collect();
    let (mut recorded, mut element_pass, mut direct_step) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..steps {
        let matrix = sim.linear_system(dt)?.clone();
        let before = sim.velocities().to_vec();
        let report = sim.step(dt)?;
        element_pass.push(report.assemble_ms);
        direct_step.push(report.time_ms);
        let mut exact = vec![0.0; matrix.n()];
        for (k, &v) in free.iter().enumerate() {
            let change = sim.velocities()[v] - before[v];
            exact[3 * k..3 * k + 3].copy_from_slice(change.as_slice());
        }
        let mut rhs = vec![0.0; matrix.n()];
        matrix.multiply(&exact, &mut rhs);
        recorded.push(Recorded {
            matrix,
            rhs,
            exact,
            rotations: rotations(sim),
        });
    }
    let (mut factorise, mut triangular, mut multiply) = (Vec::new(), Vec::new(), Vec::new());
    let mut factor = DirectCholesky::default();
    for step in &recorded {
        let start = Instant::now();
        factor.factorise(&step.matrix)?;
        factorise.push(start.elapsed().as_secs_f64() * 1e3);
        let mut x = vec![0.0; step.matrix.n()];
        let start = Instant::now();
        factor.solve_factored(&step.rhs, &mut x)?;
        triangular.push(start.elapsed().as_secs_f64() * 1e3);
        let start = Instant::now();
        step.matrix.multiply(&step.rhs, &mut x);
        multiply.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let mut rows = Vec::new();
    for &lag in lags.iter().filter(|&&lag| lag < steps) {
        let (mut plain, mut warped, mut warped_ms) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..steps - lag {
            factor.factorise(&recorded[i].matrix)?;
            let now = &recorded[i + lag];
            let start_from = &recorded[i + lag - 1].exact;
            let mut x = start_from.clone();
            plain.push(solve_to(now, &mut factor, None, &mut x, target, cap)?);
            let start = Instant::now();
            let warps = vertex_warps(sim, &recorded[i].rotations, &now.rotations, &free);
            let mut x = start_from.clone();
            warped.push(solve_to(
                now,
                &mut factor,
                Some(&warps),
                &mut x,
                target,
                cap,
            )?);
            warped_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
        rows.push(LagRow {
            lag,
            plain: median_count(&mut plain),
            warped: median_count(&mut warped),
            warped_ms: median(&mut warped_ms),
        });
    }
    Ok(LagStudy {
        rows,
        factorise_ms: median(&mut factorise),
        triangular_ms: median(&mut triangular),
        multiply_ms: median(&mut multiply),
        element_pass_ms: median(&mut element_pass),
        direct_step_ms: median(&mut direct_step),
    })
}
