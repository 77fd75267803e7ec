use incise::{CutOptions, Material, Mesh, RefineOptions, SimConfig, Simulation};
use nalgebra::Vector3;

fn main() -> Result<(), incise::Error> {
    let surfaces = [
        ("torus", Mesh::torus(0.4, 0.15, 60, 24)?),
        ("tube", Mesh::tube(0.2, 1.0, 40, 40)?),
    ];
    let viewport = [800.0, 800.0];
    let strokes = 16;
    for (name, mesh) in &surfaces {
        let p = mesh.positions();
        let lo = p.iter().fold(p[0], |a, b| a.inf(b));
        let hi = p.iter().fold(p[0], |a, b| a.sup(b));
        let (centre, size) = (nalgebra::center(&lo, &hi), (hi - lo).norm());
        let eye = centre + Vector3::new(2.5, 0.3, 0.4) * (size / 1.8);
        let view_projection = nalgebra::Perspective3::new(1.0, 0.9, 0.01, 20.0).to_homogeneous()
            * nalgebra::Isometry3::look_at_rh(&eye, &centre, &Vector3::z()).to_homogeneous();
        let camera = incise::Camera::new(view_projection, viewport)?;
        let (mut top, mut bottom, mut left, mut right) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for q in camera.project_all(p).into_iter().flatten() {
            let (x, y) = (
                (q.x + 1.0) * 0.5 * viewport[0],
                (1.0 - q.y) * 0.5 * viewport[1],
            );
            (top, bottom) = (top.min(y), bottom.max(y));
            (left, right) = (left.min(x), right.max(x));
        }
        for floor in [0.03, 0.01, 0.0] {
            let config = SimConfig {
                cut: CutOptions {
                    snap_curved_stars: true,
                    refine: Some(RefineOptions {
                        min_area_ratio: floor,
                        ..RefineOptions::default()
                    }),
                    ..CutOptions::default()
                },
                ..SimConfig::default()
            };
            for k in 0..strokes {
                let y = top + (bottom - top) * (k as f64 + 0.5) / strokes as f64;
                let (x0, x1) = (left - 40.0, right + 40.0);
                let w = x1 - x0;
                let clicks = [
                    [x0, y],
                    [x0 + 0.4 * w, y + 0.06 * w],
                    [x0 + 0.6 * w, y - 0.05 * w],
                    [x1, y + 0.02 * w],
                ];
                let mut sim = Simulation::new(mesh.clone(), Material::default(), config)?;
                let report = sim.cut_screen(&view_projection, viewport, &clicks)?;
                let r = report.refine.as_ref().unwrap();
                if r.after.aspect_ratio.max > 3.0 {
                    // worst triangle's area ratio
                    let m = sim.mesh();
                    let mut worst = (0.0, 0.0, 0.0);
                    for t in 0..m.triangles().len() {
                        let id = incise::TriangleId(t as u32);
                        let ar = m.aspect_ratio(id).unwrap();
                        if ar > worst.0 {
                            worst = (ar, m.area_ratio(id).unwrap(), m.min_angle_deg(id).unwrap());
                        }
                    }
                    println!(
                        "{name} floor {floor} k {k}: max {:.2} limits {:?}; worst tri AR {:.2} area ratio {:.4} min angle {:.2}",
                        r.after.aspect_ratio.max, r.limits, worst.0, worst.1, worst.2
                    );
                }
            }
        }
    }
    Ok(())
}
