//! The conditional Delaunay property of a cut (METHOD.md §2, thesis 3.6): inside every
//! original element, every edge that is not part of the crack is locally Delaunay, in
//! the cut as returned (after node snapping moved vertices onto the path).

mod common;
#[path = "../examples/support/cut_scenarios.rs"]
mod cut_scenarios;

use common::invariants::conditional_delaunay_violations;
use common::strategies::path_over;
use incise::Mesh;
use incise::cut::CutOptions;
use proptest::prelude::*;

fn unrefined(snap_fraction: f64) -> CutOptions {
    CutOptions {
        snap_fraction,
        refine: None,
        ..CutOptions::default()
    }
}

proptest! {
    #![proptest_config(common::config(256))]

    /// One random cut of a random grid, with and without snapping, refinement off: no
    /// edge inside an original element fails the empty-circumcircle test.
    #[test]
    fn every_edge_inside_an_original_element_is_locally_delaunay(
        n in 4usize..30,
        path in path_over((1.0, 1.0)),
        snap in prop_oneof![Just(0.0), Just(0.3)],
    ) {
        let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
        mesh.cut(&path, &unrefined(snap)).expect("a valid cut");
        let bad = conditional_delaunay_violations(&mesh);
        prop_assert!(bad.is_empty(), "{} edges not locally Delaunay, worst {:?}", bad.len(),
            bad.iter().map(|b| b.1).fold(0.0, f64::max));
    }
}

/// The examples' interior slit and flower polyline (examples/support/cut_scenarios.rs),
/// on their 20 x 20 sheet and on the thesis's 50 x 50 one, snapping on.
#[test]
fn the_slit_and_the_flower_are_conditionally_delaunay() {
    for name in ["slit", "flower polyline"] {
        let (_, _, cuts) = cut_scenarios::all()
            .unwrap()
            .into_iter()
            .find(|(s, _, _)| *s == name)
            .unwrap();
        let path = &cuts[0][0];
        for n in [20, 50] {
            let mut mesh = Mesh::grid(n, n, 1.0, 1.0).unwrap();
            let report = mesh.cut(path, &unrefined(0.3)).unwrap();
            assert!(report.snapped_vertices > 0);
            let bad = conditional_delaunay_violations(&mesh);
            assert!(
                bad.is_empty(),
                "{name}, {n} x {n}: {} edges not locally Delaunay: {bad:?}",
                bad.len()
            );
        }
    }
}

proptest! {
    #![proptest_config(common::config(256))]

    /// A sequence of random cuts, refinement off: the property holds after each, the
    /// edges between an earlier cut's triangles and a later cut's inside one original
    /// element included.
    #[test]
    fn after_every_cut_of_a_sequence_every_edge_inside_an_original_element_is_locally_delaunay(
        (mut mesh, paths) in common::strategies::sheet_and_cuts(3),
        snap in prop_oneof![Just(0.0), Just(0.3)],
    ) {
        for path in &paths {
            mesh.cut(path, &unrefined(snap)).expect("a valid cut");
            let bad = conditional_delaunay_violations(&mesh);
            prop_assert!(bad.is_empty(), "{} edges not locally Delaunay, worst {:?}", bad.len(),
                bad.iter().map(|b| b.1).fold(0.0, f64::max));
        }
    }
}
