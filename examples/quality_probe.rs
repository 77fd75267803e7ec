//! Quality and phase times after the bench's cut (a development probe).
use incise::Mesh;
use incise::curve::CutPath;
use incise::cut::CutOptions;
use nalgebra::Point2;
fn main() {
    let p = |x: f64, y: f64| Point2::new(x, y);
    for snap in [0.0, 0.05, 0.1, 0.2, 0.3] {
        println!("snap {snap}");
        for (n, span) in [(50usize, 1.02), (300, 1.02 / 6.0)] {
            let s = |x: f64, y: f64| p(0.5 + (x - 0.5) * span, 0.5 + (y - 0.5) * span);
            let mut base = Mesh::grid(n, n, 1.0, 1.0).unwrap();
            base.prepare_for_cutting();
            let path =
                CutPath::cubic(s(0.0, 0.47), s(0.35, 0.62), s(0.65, 0.36), s(1.0, 0.53)).unwrap();
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..30 {
                let mut mesh = base.clone();
                mesh.reserve(10_000, 20_000);
                let r = mesh
                    .cut(
                        &path,
                        &CutOptions {
                            snap_fraction: snap,
                            ..CutOptions::default()
                        },
                    )
                    .unwrap();
                times.push(r.time_ms);
                last = Some((r, mesh));
            }
            let med = |f: &dyn Fn(&incise::cut::CutPhaseTimes) -> f64| {
                let mut v: Vec<f64> = times.iter().map(f).collect();
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let (r, mesh) = last.unwrap();
            let q = mesh.quality();
            println!(
                "{n}: crossed {} new tris {} verts {}; median ms locate {:.3} tri {:.3} sep {:.3} total {:.3}",
                r.crossed_triangles,
                r.new_triangles,
                r.new_vertices,
                med(&|t| t.locate),
                med(&|t| t.triangulate),
                med(&|t| t.separate),
                med(&|t| t.total)
            );
            println!(
                "  AR mean {:.3} p95 {:.3} max {:.3}; min angle {:.2}",
                q.aspect_ratio.mean, q.aspect_ratio.p95, q.aspect_ratio.max, q.min_angle_deg.min
            );
        }
    }
}
