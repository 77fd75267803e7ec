//! Solvers, the condition estimate and matrix normalisation.

mod common;

use std::sync::Arc;

use incise::solve::{
    CholeskySymbolic, ConjugateGradient, DirectCholesky, LinearSolver, NormalisationKind,
    NormalisationSettings, Preconditioner, SparsityPattern, SymmetricCsc, SymmetricGaussSeidel,
    estimate_condition, normalise,
};
use incise::{
    CutPath, Material, Mesh, SimConfig, Simulation, SolverKind, SolverSettings, VertexId,
};
use nalgebra::{DMatrix, Point2, SymmetricEigen};

/// The system a step solves, taken from a sheet that has been cut.
fn cut_sheet_system(n: usize) -> SymmetricCsc {
    let mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
    let top: Vec<VertexId> = (0..n).map(|i| VertexId((n * (n - 1) + i) as u32)).collect();
    sim.set_pinned(&top, true).unwrap();
    for _ in 0..5 {
        sim.step(1.0 / 60.0).unwrap();
    }
    let path = CutPath::cubic(
        Point2::new(-0.1, 0.4),
        Point2::new(0.3, 0.7),
        Point2::new(0.6, 0.3),
        Point2::new(0.8, 0.5),
    )
    .unwrap();
    sim.cut(&path).unwrap();
    sim.step(1.0 / 60.0).unwrap();
    sim.linear_system(1.0 / 60.0).unwrap().clone()
}

fn rhs(n: usize) -> Vec<f64> {
    (0..n).map(|i| ((i * 7919) % 13) as f64 - 6.0).collect()
}

fn solvers(tolerance: f64) -> Vec<Box<dyn LinearSolver>> {
    [
        SolverKind::Cg,
        SolverKind::Pcg,
        SolverKind::GaussSeidel,
        SolverKind::GaussSeidelPcg,
        SolverKind::Direct,
    ]
    .into_iter()
    .map(|kind| {
        SolverSettings {
            kind,
            tolerance,
            max_iterations: 20_000,
            ..SolverSettings::default()
        }
        .build()
        .unwrap()
    })
    .collect()
}

#[test]
fn every_solver_reaches_its_tolerance_on_a_cut_sheet_s_system() {
    let a = cut_sheet_system(12);
    let b = rhs(a.n());
    let mut exact = vec![0.0; a.n()];
    DirectCholesky::default().solve(&a, &b, &mut exact).unwrap();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    for mut solver in solvers(1e-10) {
        let mut x = vec![0.0; a.n()];
        let stats = solver.solve(&a, &b, &mut x).unwrap();
        assert!(stats.converged, "{}: {stats:?}", solver.name());
        assert!(stats.residual <= 1e-10, "{}: {stats:?}", solver.name());
        let error: Vec<f64> = x.iter().zip(&exact).map(|(x, y)| x - y).collect();
        assert!(norm(&error) <= 1e-6 * norm(&exact), "{}", solver.name());
    }
}

#[test]
fn non_convergence_is_reported_on_indefinite_and_singular_systems() {
    // Singular, b outside the range: no solver can reach the tolerance, so each must say
    // it did not (or refuse the matrix).
    let singular =
        SymmetricCsc::from_triplets(2, &[(0, 0, 1.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, 1.0)])
            .unwrap();
    // Indefinite (eigenvalues 3 and -1): a solver may fail or, if it claims convergence,
    // its answer must truly have the residual it claims.
    let indefinite =
        SymmetricCsc::from_triplets(2, &[(0, 0, 1.0), (0, 1, 2.0), (1, 0, 2.0), (1, 1, 1.0)])
            .unwrap();
    for mut solver in solvers(1e-10) {
        let mut x = vec![0.0; 2];
        match solver.solve(&singular, &[1.0, -1.0], &mut x) {
            Ok(stats) => assert!(
                !stats.converged,
                "{}: {stats:?} claims convergence",
                solver.name()
            ),
            // A numerical failure, by kind, not a bad field.
            Err(e) => assert!(
                matches!(e, incise::Error::Numerical { .. })
                    && e.to_string().contains("positive definite"),
                "{}: {e}",
                solver.name()
            ),
        }
        let mut x = vec![0.0; 2];
        let b = [1.0, 0.0];
        match solver.solve(&indefinite, &b, &mut x) {
            Ok(stats) if stats.converged => {
                let r = incise::solve::relative_residual(&indefinite, &b, &x);
                assert!(
                    r <= 1e-10,
                    "{}: claims convergence at residual {r}",
                    solver.name()
                );
            }
            Ok(_) => {}
            Err(e) => assert!(
                e.to_string().contains("positive definite"),
                "{}: {e}",
                solver.name()
            ),
        }
    }
    // CG meets the negative curvature of this indefinite system and stops, unconverged.
    let mut x = vec![0.0; 2];
    let stats = ConjugateGradient::new(1e-10, 100, Preconditioner::Identity)
        .solve(&indefinite, &[1.0, 0.0], &mut x)
        .unwrap();
    assert!(!stats.converged);
    // Gauss–Seidel diverges on it (spectral radius 4) and says so.
    let mut x = vec![0.0; 2];
    let stats = SymmetricGaussSeidel::new(1e-10, 100)
        .solve(&indefinite, &[1.0, 0.0], &mut x)
        .unwrap();
    assert!(!stats.converged);
}

#[test]
fn the_condition_estimate_matches_a_dense_eigensolve() {
    let a = cut_sheet_system(6);
    let eigen = SymmetricEigen::new(a.to_dense());
    let (lo, hi) = eigen
        .eigenvalues
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    let estimate = estimate_condition(&a, 500).unwrap();
    let exact = hi / lo;
    assert!(
        (estimate.condition_number - exact).abs() <= 1e-3 * exact,
        "{} vs {exact}",
        estimate.condition_number
    );
}

fn spd(n: usize) -> DMatrix<f64> {
    let m = DMatrix::from_fn(n, n, |i, j| ((i * 31 + j * 17) % 11) as f64 / 11.0 - 0.5);
    &m * m.transpose() + DMatrix::identity(n, n) * 0.5
}

#[test]
fn newton_schulz_agrees_with_the_eigendecomposition_square_root() {
    let a = spd(40);
    let sqrt = |kind| {
        let settings = NormalisationSettings {
            kind,
            epsilon: 0.0,
            iterations: 50,
            ..NormalisationSettings::default()
        };
        normalise(&SymmetricCsc::from_dense(&a), &settings).unwrap()
    };
    let (ns, exact) = (
        sqrt(NormalisationKind::NewtonSchulz),
        sqrt(NormalisationKind::ExactPower),
    );
    let diff = (&ns - &exact).amax() / exact.amax();
    assert!(diff <= 1e-8, "{diff:e}");
    assert!((&exact * &exact - &a).amax() <= 1e-10 * a.amax());
}

#[test]
fn the_ldlt_rebuild_is_not_the_matrix_power_and_the_log_never_crashes() {
    let a = SymmetricCsc::from_dense(&spd(20));
    let settings = |kind| NormalisationSettings {
        kind,
        epsilon: 0.0,
        ..NormalisationSettings::default()
    };
    let exact = normalise(&a, &settings(NormalisationKind::ExactPower)).unwrap();
    let literal = normalise(&a, &settings(NormalisationKind::LdltDiagonal)).unwrap();
    // The pivots of LDLᵀ are not eigenvalues: the rebuild differs from the power.
    assert!((&exact - &literal).amax() > 1e-3 * exact.amax());
    // On a diagonal matrix they agree.
    let d = SymmetricCsc::from_dense(&DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        4.0, 9.0, 16.0,
    ])));
    let (e, l) = (
        normalise(&d, &settings(NormalisationKind::ExactPower)).unwrap(),
        normalise(&d, &settings(NormalisationKind::LdltDiagonal)).unwrap(),
    );
    assert!((&e - &l).amax() < 1e-12);
    // The log: a finite matrix or a clear error, never a crash; solving with it likewise.
    let system = cut_sheet_system(5);
    match normalise(&system, &settings(NormalisationKind::Log)) {
        Ok(m) => {
            assert!(m.iter().all(|v| v.is_finite()));
            let mut x = vec![0.0; system.n()];
            let b = rhs(system.n());
            let r = DirectCholesky::default().solve(&SymmetricCsc::from_dense(&m), &b, &mut x);
            assert!(r.is_err() || x.iter().all(|v| v.is_finite()));
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

#[test]
fn the_solution_preserving_square_root_solve_recovers_the_physical_solution() {
    let a = cut_sheet_system(5);
    let b = rhs(a.n());
    let mut exact = vec![0.0; a.n()];
    DirectCholesky::default().solve(&a, &b, &mut exact).unwrap();
    let relative_error = |preserve: bool| {
        let mut solver = SolverSettings {
            kind: SolverKind::Direct,
            normalisation: NormalisationSettings {
                kind: NormalisationKind::ExactPower,
                epsilon: 0.0,
                preserve_solution: preserve,
                ..NormalisationSettings::default()
            },
            ..SolverSettings::default()
        }
        .build()
        .unwrap();
        let mut x = vec![0.0; a.n()];
        solver.solve(&a, &b, &mut x).unwrap();
        let num: f64 = x
            .iter()
            .zip(&exact)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        num / exact.iter().map(|y| y * y).sum::<f64>().sqrt()
    };
    assert!(relative_error(true) < 1e-8, "{}", relative_error(true));
    assert!(
        relative_error(false) > 1e-2,
        "the normalised system has another solution"
    );
}

#[test]
fn dense_normalisation_refuses_large_systems_unless_forced() {
    let big =
        SymmetricCsc::from_triplets(3001, &(0..3001).map(|i| (i, i, 1.0)).collect::<Vec<_>>())
            .unwrap();
    let err = normalise(
        &big,
        &NormalisationSettings {
            kind: NormalisationKind::ExactPower,
            ..NormalisationSettings::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("force"), "{err}");
}

#[test]
fn the_gauss_seidel_preconditioner_beats_jacobi_on_a_laplacian() {
    let n = 400;
    let mut t = Vec::new();
    for i in 0..n {
        t.push((i, i, 2.001));
        if i + 1 < n {
            t.push((i, i + 1, -1.0));
            t.push((i + 1, i, -1.0));
        }
    }
    let a = SymmetricCsc::from_triplets(n, &t).unwrap();
    let b: Vec<f64> = (0..n).map(|i| (i % 7) as f64).collect();
    let iterations = |p| {
        let mut x = vec![0.0; n];
        let s = ConjugateGradient::new(1e-10, 10_000, p)
            .solve(&a, &b, &mut x)
            .unwrap();
        assert!(s.converged);
        s.iterations
    };
    let (jacobi, sgs) = (
        iterations(Preconditioner::Jacobi),
        iterations(Preconditioner::SymmetricGaussSeidel),
    );
    assert!(sgs * 2 < jacobi, "SGS-PCG {sgs} vs Jacobi {jacobi}");
}

#[test]
fn the_direct_solver_keeps_its_symbolic_analysis_until_the_pattern_changes() {
    let mut a = cut_sheet_system(6);
    let b = rhs(a.n());
    let mut solver = DirectCholesky::default();
    assert_eq!(solver.factor_entries(), None);
    let mut x = vec![0.0; a.n()];
    for k in 0..3 {
        // New values in the same pattern: a numeric factorisation only.
        for v in a.values_mut() {
            *v *= 1.0 + 0.01 * k as f64;
        }
        solver.solve(&a, &b, &mut x).unwrap();
    }
    assert_eq!(solver.analyses(), 1);
    // The factor holds at least the lower triangle (diagonal included).
    let lower = a.rows().iter().enumerate().filter(|&(k, &r)| {
        let c = a.col_ptr().partition_point(|&p| p <= k) - 1;
        r >= c
    });
    assert!(solver.factor_entries().unwrap() >= lower.count());
    // A clone shares the pattern: still one analysis.
    solver.solve(&a.clone(), &b, &mut x).unwrap();
    assert_eq!(solver.analyses(), 1);
    // A new pattern (here equal tables in a new `Arc`, as a rebuilt system's after a cut):
    // analysed again.
    let rebuilt = SparsityPattern::new(a.n(), a.col_ptr().to_vec(), a.rows().to_vec()).unwrap();
    let a = SymmetricCsc::new(Arc::new(rebuilt), a.values().to_vec()).unwrap();
    solver.solve(&a, &b, &mut x).unwrap();
    assert_eq!(solver.analyses(), 2);
}

#[test]
fn a_symbolic_analysis_made_on_another_thread_solves_as_the_solver_s_own_bit_for_bit() {
    let a = cut_sheet_system(6);
    let b = rhs(a.n());
    let pattern = Arc::clone(a.pattern());
    let symbolic = std::thread::spawn(move || CholeskySymbolic::analyse(&pattern))
        .join()
        .unwrap()
        .unwrap();
    assert!(symbolic.is_of(&a));
    let mut given = DirectCholesky::with_symbolic(symbolic).unwrap();
    let mut own = DirectCholesky::default();
    let (mut x, mut y) = (vec![0.0; a.n()], vec![0.0; a.n()]);
    given.solve(&a, &b, &mut x).unwrap();
    own.solve(&a, &b, &mut y).unwrap();
    // The given analysis was used: no second one.
    assert_eq!(given.analyses(), 1);
    assert!(!given.needs_preparing(&a));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x), bits(&y));
}

#[test]
fn broken_tables_are_refused_when_the_matrix_is_made() {
    // Column starts that do not rise, a row out of range, rows out of order, a value
    // count that disagrees: each refused with what is wrong.
    assert!(SparsityPattern::new(2, vec![0, 2, 1], vec![0, 1]).is_err());
    assert!(SparsityPattern::new(2, vec![0, 1, 2], vec![0, 2]).is_err());
    assert!(SparsityPattern::new(2, vec![0, 2, 2], vec![1, 0]).is_err());
    let pattern = Arc::new(SparsityPattern::new(2, vec![0, 1, 2], vec![0, 1]).unwrap());
    let refused = SymmetricCsc::new(pattern, vec![1.0]).unwrap_err();
    assert!(refused.to_string().contains("values"), "{refused}");
}

/// A symmetric positive definite matrix of full 3 x 3 blocks over a random vertex graph
/// (the shape of every step's system, which the direct solver analyses on its vertex
/// graph), stored in full or as its upper triangle only, with its dense copy.
fn block_matrix(
    vertices: usize,
    couplings: &[(usize, usize, [f64; 9])],
    upper_only: bool,
) -> (SymmetricCsc, DMatrix<f64>) {
    let n = 3 * vertices;
    let mut dense = DMatrix::<f64>::zeros(n, n);
    for &(p, q, block) in couplings {
        let (p, q) = (p % vertices, q % vertices);
        if p == q {
            continue;
        }
        for r in 0..3 {
            for c in 0..3 {
                dense[(3 * p + r, 3 * q + c)] += block[3 * r + c];
                dense[(3 * q + c, 3 * p + r)] += block[3 * r + c];
            }
        }
    }
    // Diagonal blocks full and dominant: positive definite.
    for v in 0..vertices {
        for r in 0..3 {
            for c in 0..3 {
                let i = 3 * v + r;
                let row_sum: f64 = (0..n).map(|j| dense[(i, j)].abs()).sum();
                dense[(i, 3 * v + c)] += if r == c { row_sum + 10.0 } else { 0.5 };
            }
        }
    }
    // Every entry of a coupled block stored, zeros too: full blocks.
    let mut triplets = Vec::new();
    for c in 0..n {
        for r in 0..n {
            let coupled = dense[(r, c)] != 0.0 || (r / 3 == c / 3);
            let blocks_coupled =
                (0..3).any(|i| (0..3).any(|j| dense[(3 * (r / 3) + i, 3 * (c / 3) + j)] != 0.0));
            if (coupled || blocks_coupled) && (!upper_only || r <= c) {
                triplets.push((r, c, dense[(r, c)]));
            }
        }
    }
    (SymmetricCsc::from_triplets(n, &triplets).unwrap(), dense)
}

proptest::proptest! {
    #![proptest_config(common::config(64))]

    /// The vertex-graph analysis solves any matrix of full vertex blocks, stored in full
    /// or as the upper triangle, as a dense solve does; kept and refactorised with new
    /// values, it still does.
    #[test]
    fn the_direct_solver_solves_block_matrices_as_a_dense_solve_does(
        vertices in 1usize..24,
        couplings in proptest::collection::vec(
            (0usize..24, 0usize..24, proptest::array::uniform9(-1.0f64..1.0)),
            0..60,
        ),
        upper_only in proptest::bool::ANY,
    ) {
        let (mut a, dense) = block_matrix(vertices, &couplings, upper_only);
        let b = rhs(a.n());
        let mut solver = DirectCholesky::default();
        for round in 0..2 {
            let scale = 1.0 + round as f64;
            let mut x = vec![0.0; a.n()];
            solver.solve(&a, &b, &mut x).unwrap();
            let expected = (&dense * scale)
                .lu()
                .solve(&nalgebra::DVector::from_column_slice(&b))
                .unwrap();
            for (i, xi) in x.iter().enumerate() {
                proptest::prop_assert!(
                    (xi - expected[i]).abs() <= 1e-9 * (1.0 + expected[i].abs()),
                    "unknown {}: {} against {}", i, xi, expected[i]
                );
            }
            for v in a.values_mut() {
                *v *= 2.0;
            }
        }
        proptest::prop_assert_eq!(solver.analyses(), 1);
        // Analysed on the vertex graph (the analysis's debug form says which path).
        let described = format!("{:?}", solver);
        proptest::prop_assert!(described.contains("vertex_blocks: true"));
    }

    /// A solver that has analysed other patterns (a larger one, then a smaller one) reuses
    /// their memory for the next analysis: its solutions are bit for bit those of a fresh
    /// solver, whichever path (vertex blocks or unknowns) analysed before.
    #[test]
    fn a_reanalysed_direct_solver_solves_as_a_fresh_one_bit_for_bit(
        sizes in proptest::collection::vec(1usize..24, 2..5),
        couplings in proptest::collection::vec(
            (0usize..24, 0usize..24, proptest::array::uniform9(-1.0f64..1.0)),
            0..60,
        ),
        upper_only in proptest::bool::ANY,
        not_blocks in proptest::bool::ANY,
    ) {
        let mut reused = DirectCholesky::default();
        for (k, &vertices) in sizes.iter().enumerate() {
            let (mut a, _) = block_matrix(vertices, &couplings, upper_only);
            let blocks = !(not_blocks && k % 2 == 0) || {
                // Drop one stored off-diagonal entry pair: no longer full vertex blocks,
                // so faer analyses it on the unknowns.
                let stored = a.rows().len();
                a = without_first_off_diagonal(&a);
                a.rows().len() == stored
            };
            let b = rhs(a.n());
            let (mut x, mut fresh_x) = (vec![0.0; a.n()], vec![0.0; a.n()]);
            reused.solve(&a, &b, &mut x).unwrap();
            let described = format!("{:?}", reused);
            let path = format!("vertex_blocks: {}", blocks);
            proptest::prop_assert!(described.contains(&path), "{}", described);
            DirectCholesky::default().solve(&a, &b, &mut fresh_x).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            proptest::prop_assert_eq!(bits(&x), bits(&fresh_x));
        }
        proptest::prop_assert_eq!(reused.analyses(), sizes.len());
    }
}

/// `a` without the first stored entry off the diagonal blocks (and its mirror, if stored).
fn without_first_off_diagonal(a: &SymmetricCsc) -> SymmetricCsc {
    let mut triplets = Vec::new();
    let mut dropped = None;
    for c in 0..a.n() {
        for k in a.col_ptr()[c]..a.col_ptr()[c + 1] {
            let r = a.rows()[k];
            if dropped.is_none() && r / 3 != c / 3 {
                dropped = Some((r.min(c), r.max(c)));
            }
            if dropped == Some((r.min(c), r.max(c))) {
                continue;
            }
            triplets.push((r, c, a.values()[k]));
        }
    }
    SymmetricCsc::from_triplets(a.n(), &triplets).unwrap()
}
