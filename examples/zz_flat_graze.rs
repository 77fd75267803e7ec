use incise::{CutOptions, CutPath, Material, Mesh, RefineOptions, SimConfig, Simulation};
use nalgebra::Point2;

fn main() -> Result<(), incise::Error> {
    for eps in [1e-5, 3.2e-5, 1e-4, 3e-4, 1e-3] {
        for floor in [0.03, 0.01, 0.0] {
            let config = SimConfig {
                cut: CutOptions {
                    refine: Some(RefineOptions {
                        min_area_ratio: floor,
                        ..RefineOptions::default()
                    }),
                    ..CutOptions::default()
                },
                ..SimConfig::default()
            };
            let mut worst_all: f64 = 0.0;
            let mut worst_angle: f64 = 180.0;
            let mut limits = Vec::new();
            // shift the centre a little so crossings fall at different places on the grid
            for s in 0..8 {
                let dx = 0.003 * s as f64;
                let mesh = Mesh::grid(41, 41, 1.0, 1.0)?;
                let mut sim = Simulation::new(mesh, Material::default(), config)?;
                let path = CutPath::circle(Point2::new(0.5 + dx, 0.5 + 0.7 * dx), 0.5 + eps)?;
                let report = sim.cut(&path)?;
                let r = report.refine.as_ref().unwrap();
                worst_all = worst_all.max(r.after.aspect_ratio.max);
                worst_angle = worst_angle.min(r.after.min_angle_deg.min);
                limits.push(r.limits.below_area_floor);
            }
            println!(
                "eps {eps:e} floor {floor}: worst AR {worst_all:.2} min angle {worst_angle:.2} below floor {limits:?}"
            );
        }
    }
    Ok(())
}
