//! 1,000 random cut sequences through a running simulation: no panic, no
//! broken invariant, no NaN; a refused cut leaves the simulation as it was.

mod common;

use common::strategies::sheet_and_cuts;
use incise::{Material, SimConfig, Simulation, VertexId};
use proptest::prelude::*;

proptest! {
    #![proptest_config(common::unpersisted(1000, 9))]

    #[test]
    fn random_cut_sequences_through_a_simulation((mesh, paths) in sheet_and_cuts(3)) {
        let top = mesh.positions().iter().map(|p| p.y).fold(f64::MIN, f64::max);
        let pins: Vec<VertexId> = (0..mesh.vertex_count())
            .filter(|&v| mesh.positions()[v].y > top - 1e-9)
            .map(|v| VertexId(v as u32))
            .collect();
        let mut sim = Simulation::new(mesh, Material::default(), SimConfig::default()).unwrap();
        sim.set_pinned(&pins, true).unwrap();
        sim.step(1.0 / 60.0).unwrap();
        for path in &paths {
            let before = sim.snapshot();
            let area = sim.mesh().rest_area();
            match sim.cut(path) {
                Ok(report) => {
                    prop_assert!(sim.mesh().is_conformal());
                    prop_assert!((sim.mesh().rest_area() - area).abs() <= 1e-12 * area);
                    prop_assert_eq!(report.pieces, sim.mesh().components().count);
                    prop_assert_eq!(sim.positions().len(), sim.mesh().vertex_count());
                    prop_assert!(common::render_buffers_are_fresh(&sim), "render buffers after the cut");
                }
                Err(_) => prop_assert!(sim.snapshot() == before, "a refused cut changed the state"),
            }
            sim.step(1.0 / 60.0).unwrap();
            prop_assert!(sim.positions().iter().all(|p| p.iter().all(|c| c.is_finite())));
        }
    }
}
