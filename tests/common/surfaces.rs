//! Generated curved, closed and folded surfaces, and the checks a cut of one must pass.

use incise::{Blade, Mesh, TriangleId, VertexId};
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;

/// A sphere with a random radial bump: a closed surface that is no sphere.
pub fn blob(subdivisions: usize, bumps: [f64; 3]) -> Mesh {
    let sphere = Mesh::icosphere(1.0, subdivisions).unwrap();
    let positions: Vec<[f64; 3]> = sphere
        .positions()
        .iter()
        .map(|p| {
            let r = 1.0
                + 0.25 * (bumps[0] * p.x * 3.0).sin() * (bumps[1] * p.y * 2.0).cos()
                + 0.1 * bumps[2] * p.z;
            [p.x * r, p.y * r, p.z * r]
        })
        .collect();
    let triangles = triangle_indices(&sphere);
    Mesh::from_indexed(&positions, &triangles).unwrap()
}

/// A sheet rolled around the y axis through more than a turn: rest layers overlap.
pub fn rolled(n: usize, turn: f64) -> Mesh {
    let grid = Mesh::grid(n, 5, 1.0, 0.4).unwrap();
    let positions: Vec<[f64; 3]> = grid
        .positions()
        .iter()
        .map(|p| {
            let a = turn * std::f64::consts::TAU * p.x;
            let r = 0.2 + 0.05 * p.x;
            [r * a.sin(), p.y, r * (1.0 - a.cos())]
        })
        .collect();
    let triangles = triangle_indices(&grid);
    Mesh::from_indexed(&positions, &triangles).unwrap()
}

pub fn surface() -> impl Strategy<Value = Mesh> {
    prop_oneof![
        (0.3f64..3.0, 1usize..=3).prop_map(|(r, k)| Mesh::icosphere(r, k).unwrap()),
        (0.15f64..0.6, 8usize..28, 5usize..14)
            .prop_map(|(minor, a, b)| Mesh::torus(1.0, minor, a, b).unwrap()),
        (0.2f64..1.0, 0.5f64..3.0, 6usize..24, 2usize..10)
            .prop_map(|(r, l, a, k)| Mesh::tube(r, l, a, k).unwrap()),
        (1usize..=2, prop::array::uniform3(-2.0f64..2.0)).prop_map(|(k, b)| blob(k, b)),
        (12usize..30, 1.05f64..1.6).prop_map(|(n, t)| rolled(n, t)),
        (4usize..16, prop::array::uniform3(-1.0f64..1.0)).prop_map(|(n, axis)| tilted(n, axis)),
    ]
}

/// A flat sheet turned about a random axis: flat stars in no plane z = const, where a
/// blade's crossing near a vertex slides the vertex onto the blade.
pub fn tilted(n: usize, axis: [f64; 3]) -> Mesh {
    let grid = Mesh::grid(n, n, 1.0, 1.0).unwrap();
    let turn = nalgebra::Rotation3::new(Vector3::from(axis));
    let positions: Vec<[f64; 3]> = grid
        .positions()
        .iter()
        .map(|p| (turn * p).coords.into())
        .collect();
    let triangles = triangle_indices(&grid);
    Mesh::from_indexed(&positions, &triangles).unwrap()
}

/// Bounding box centre and diagonal of the rest shape.
pub fn extent(mesh: &Mesh) -> (Point3<f64>, f64) {
    let p = mesh.positions();
    let lo = p.iter().fold(p[0], |a, b| a.inf(b));
    let hi = p.iter().fold(p[0], |a, b| a.sup(b));
    (nalgebra::center(&lo, &hi), (hi - lo).norm())
}

/// Pieces of the surface after a plane cut, counted on the uncut mesh: the triangles
/// reaching each side of the plane, flooded across the edges that reach that side.
pub fn pieces_by_flood(mesh: &Mesh, blade: &Blade) -> usize {
    let side: Vec<f64> = mesh
        .positions()
        .iter()
        .map(|p| blade.signed_distance(p))
        .collect();
    let mut count = 0;
    for sign in [1.0, -1.0] {
        let reaches = |v: VertexId| side[v.index()] * sign > 0.0;
        let mut seen = vec![false; mesh.triangle_count()];
        for start in 0..mesh.triangle_count() {
            let t0 = TriangleId(start as u32);
            if seen[start]
                || !mesh
                    .triangle(t0)
                    .unwrap()
                    .vertices
                    .iter()
                    .any(|&v| reaches(v))
            {
                continue;
            }
            count += 1;
            seen[start] = true;
            let mut stack = vec![t0];
            while let Some(t) = stack.pop() {
                let tri = *mesh.triangle(t).unwrap();
                for k in 0..3 {
                    let e = mesh.edge(tri.edges[k]).unwrap();
                    if !e.vertices.iter().any(|&v| reaches(v)) {
                        continue;
                    }
                    if let Some(n) = e.other_triangle(t)
                        && !seen[n.index()]
                    {
                        seen[n.index()] = true;
                        stack.push(n);
                    }
                }
            }
        }
    }
    count
}

/// Conformal, every directed edge used once (an oriented 2-manifold), no flat triangle.
pub fn assert_oriented_manifold(mesh: &Mesh) {
    mesh.check_conformity().unwrap();
    let mut directed = std::collections::HashSet::new();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        for k in 0..3 {
            let d = (tri.vertices[k], tri.vertices[(k + 1) % 3]);
            assert!(
                directed.insert(d),
                "edge {d:?} runs one way twice (triangle {t})"
            );
        }
        let area = mesh.area(TriangleId(t as u32)).unwrap();
        assert!(area > 0.0, "triangle {t} is flat");
    }
}

/// The rest positions of the vertices on cracks.
pub fn crack_points(mesh: &Mesh) -> Vec<Point3<f64>> {
    mesh.edges()
        .iter()
        .filter(|e| e.is_crack())
        .flat_map(|e| e.vertices.map(|v| mesh.positions()[v.index()]))
        .collect()
}

pub fn random_blade(centre: Point3<f64>, size: f64, offset: [f64; 3], normal: [f64; 3]) -> Blade {
    let point = centre + Vector3::from(offset) * size * 0.3;
    Blade::plane(point, Vector3::from(normal)).unwrap()
}

/// Distance in pixels from `q` to the cubic through `clicks` (dense samples).
pub fn pixels_from_stroke(clicks: &[[f64; 2]; 4], q: [f64; 2]) -> f64 {
    let p = |t: f64| {
        let u = 1.0 - t;
        let w = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
        [0, 1].map(|k| (0..4).map(|i| w[i] * clicks[i][k]).sum::<f64>())
    };
    (0..=4000)
        .map(|i| {
            let a = p(i as f64 / 4000.0);
            ((a[0] - q[0]).powi(2) + (a[1] - q[1]).powi(2)).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The longest edge of `mesh`'s rest shape.
pub fn longest_edge(mesh: &Mesh) -> f64 {
    let p = mesh.positions();
    mesh.edges()
        .iter()
        .map(|e| (p[e.vertices[1].index()] - p[e.vertices[0].index()]).norm())
        .fold(0.0, f64::max)
}

/// `mesh`'s triangles as index triples.
pub fn triangle_indices(mesh: &Mesh) -> Vec<[u32; 3]> {
    mesh.triangles()
        .iter()
        .map(|t| t.vertices.map(|v| v.0))
        .collect()
}
