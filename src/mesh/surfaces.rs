//! Curved surface generators: a closed icosphere, a closed torus and an open tube, each
//! oriented outwards (counter-clockwise seen from outside), for cutting tests and
//! examples on surfaces that are not flat sheets.

use std::f64::consts::TAU;

use rustc_hash::FxHashMap;

use super::Mesh;
use super::generate::check_size as positive;
use crate::{Error, Result};

/// Most subdivisions of an icosphere: 20·4^8 = 1,310,720 triangles.
const MAX_ICOSPHERE_SUBDIVISIONS: usize = 8;

/// Most vertices around or along a torus or tube.
const MAX_RING_COUNT: usize = 4_096;

fn ring_count(field: &str, value: usize, least: usize) -> Result<()> {
    if (least..=MAX_RING_COUNT).contains(&value) {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("must lie in [{least}, {MAX_RING_COUNT}], got {value}"),
        ))
    }
}

impl Mesh {
    /// A closed sphere of the given radius centred on the origin: the icosahedron with
    /// each triangle split into four `subdivisions` times, the new vertices pushed onto
    /// the sphere. It has 10·4^k + 2 vertices and 20·4^k triangles, nearly equilateral.
    pub fn icosphere(radius: f64, subdivisions: usize) -> Result<Mesh> {
        positive("icosphere.radius", radius)?;
        if subdivisions > MAX_ICOSPHERE_SUBDIVISIONS {
            return Err(Error::field(
                "icosphere.subdivisions",
                format!("must be at most {MAX_ICOSPHERE_SUBDIVISIONS}, got {subdivisions}"),
            ));
        }
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        let mut points: Vec<[f64; 3]> = [
            [-1.0, phi, 0.0],
            [1.0, phi, 0.0],
            [-1.0, -phi, 0.0],
            [1.0, -phi, 0.0],
            [0.0, -1.0, phi],
            [0.0, 1.0, phi],
            [0.0, -1.0, -phi],
            [0.0, 1.0, -phi],
            [phi, 0.0, -1.0],
            [phi, 0.0, 1.0],
            [-phi, 0.0, -1.0],
            [-phi, 0.0, 1.0],
        ]
        .to_vec();
        let mut faces: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        let onto_sphere = |p: [f64; 3]| {
            let n = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            p.map(|x| x / n)
        };
        for p in &mut points {
            *p = onto_sphere(*p);
        }
        for _ in 0..subdivisions {
            let mut midpoint: FxHashMap<(u32, u32), u32> = FxHashMap::default();
            let mut split = |a: u32, b: u32, points: &mut Vec<[f64; 3]>| {
                *midpoint.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    let (p, q) = (points[a as usize], points[b as usize]);
                    points.push(onto_sphere([0, 1, 2].map(|k| 0.5 * (p[k] + q[k]))));
                    (points.len() - 1) as u32
                })
            };
            let mut finer = Vec::with_capacity(4 * faces.len());
            for &[a, b, c] in &faces {
                let (ab, bc, ca) = (
                    split(a, b, &mut points),
                    split(b, c, &mut points),
                    split(c, a, &mut points),
                );
                finer.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            faces = finer;
        }
        let positions: Vec<[f64; 3]> = points.iter().map(|p| p.map(|x| x * radius)).collect();
        Mesh::from_indexed(&positions, &faces)
    }

    /// A closed torus around the z axis: the tube's centre circle of radius `major`, the
    /// tube of radius `minor` (less than `major`), `around` vertices along the centre
    /// circle and `across` around the tube.
    pub fn torus(major: f64, minor: f64, around: usize, across: usize) -> Result<Mesh> {
        positive("torus.major", major)?;
        positive("torus.minor", minor)?;
        if minor >= major {
            return Err(Error::field(
                "torus.minor",
                format!("must be less than the major radius {major}, got {minor}"),
            ));
        }
        ring_count("torus.around", around, 3)?;
        ring_count("torus.across", across, 3)?;
        let mut positions = Vec::with_capacity(around * across);
        for i in 0..around {
            let u = TAU * i as f64 / around as f64;
            for j in 0..across {
                let v = TAU * j as f64 / across as f64;
                let r = major + minor * v.cos();
                positions.push([r * u.cos(), r * u.sin(), minor * v.sin()]);
            }
        }
        let id = |i: usize, j: usize| ((i % around) * across + j % across) as u32;
        let mut triangles = Vec::with_capacity(2 * around * across);
        for i in 0..around {
            for j in 0..across {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
        Mesh::from_indexed(&positions, &triangles)
    }

    /// An open tube (a sleeve) of the given radius around the z axis from z = 0 to
    /// `length`: `around` vertices on each ring, `rings` rings (at least 2), outward
    /// normals. Texture coordinates per corner: u the angle over a turn, v the height over
    /// the length, with a UV seam along angle 0 (u is 0 on one side of it and 1 on the
    /// other), as a game asset's sleeve has.
    pub fn tube(radius: f64, length: f64, around: usize, rings: usize) -> Result<Mesh> {
        positive("tube.radius", radius)?;
        positive("tube.length", length)?;
        ring_count("tube.around", around, 3)?;
        ring_count("tube.rings", rings, 2)?;
        let mut positions = Vec::with_capacity(around * rings);
        for j in 0..rings {
            let z = length * j as f64 / (rings - 1) as f64;
            for i in 0..around {
                let u = TAU * i as f64 / around as f64;
                positions.push([radius * u.cos(), radius * u.sin(), z]);
            }
        }
        let id = |i: usize, j: usize| (j * around + i % around) as u32;
        // Column i + 1 of the last column is u = 1, not the first column's 0.
        let uv = |i: usize, j: usize| [i as f64 / around as f64, j as f64 / (rings - 1) as f64];
        let mut triangles = Vec::with_capacity(2 * around * (rings - 1));
        let mut corner_uvs = Vec::with_capacity(2 * around * (rings - 1));
        for j in 0..rings - 1 {
            for i in 0..around {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                triangles.push([a, b, c]);
                corner_uvs.push([uv(i, j), uv(i + 1, j), uv(i + 1, j + 1)]);
                triangles.push([a, c, d]);
                corner_uvs.push([uv(i, j), uv(i + 1, j + 1), uv(i, j + 1)]);
            }
        }
        Mesh::from_indexed_with_corner_uvs(&positions, &triangles, &corner_uvs)
    }
}

#[cfg(test)]
mod tests {
    use super::Mesh;

    /// The signed volume each closed surface encloses is positive: its triangles turn
    /// counter-clockwise seen from outside.
    fn enclosed_volume(mesh: &Mesh) -> f64 {
        mesh.triangles()
            .iter()
            .map(|t| {
                let p = t.vertices.map(|v| mesh.pos(v).coords);
                p[0].dot(&p[1].cross(&p[2])) / 6.0
            })
            .sum()
    }

    #[test]
    fn closed_surfaces_enclose_their_volume_facing_out() {
        let sphere = Mesh::icosphere(1.0, 3).unwrap();
        assert_eq!(sphere.vertex_count(), 642);
        assert_eq!(sphere.triangle_count(), 1280);
        let v = enclosed_volume(&sphere);
        assert!(
            v > 0.0 && (v - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.05,
            "{v}"
        );
        let torus = Mesh::torus(1.0, 0.3, 24, 12).unwrap();
        assert!(enclosed_volume(&torus) > 0.0);
        assert_eq!(sphere.piece_count(), 1);
        assert!(sphere.edges().iter().all(|e| e.triangles().1.is_some()));
    }

    #[test]
    fn a_tube_is_open_at_both_ends() {
        let tube = Mesh::tube(0.5, 2.0, 16, 5).unwrap();
        let boundary = tube
            .edges()
            .iter()
            .filter(|e| e.triangles().1.is_none())
            .count();
        assert_eq!(boundary, 32);
        assert_eq!(
            tube.seam_edge_count(),
            4,
            "one seam edge between each pair of rings"
        );
        // Outward: the first triangle's normal points away from the axis.
        let p = tube.triangles()[0].vertices.map(|v| tube.pos(v));
        let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
        let centre = (p[0].coords + p[1].coords + p[2].coords) / 3.0;
        assert!(n.x * centre.x + n.y * centre.y > 0.0);
    }

    #[test]
    fn bad_sizes_are_refused_naming_the_field() {
        let e = Mesh::torus(1.0, 1.5, 8, 8).unwrap_err().to_string();
        assert!(e.contains("torus.minor"), "{e}");
        let e = Mesh::icosphere(1.0, 9).unwrap_err().to_string();
        assert!(e.contains("icosphere.subdivisions"), "{e}");
        let e = Mesh::tube(0.0, 1.0, 8, 2).unwrap_err().to_string();
        assert!(e.contains("tube.radius"), "{e}");
    }
}
