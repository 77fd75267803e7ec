//! Mesh generators: the thesis's rectangular sheet and a disc.

use std::f64::consts::TAU;

use super::Mesh;
use crate::{Error, Result};

/// Largest vertex count a generator builds (ids stay well inside `u32`).
const MAX_GENERATED_VERTICES: usize = 50_000_000;

pub(super) fn check_size(field: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::field(
            field,
            format!("must be positive and finite, got {value}"),
        ))
    }
}

impl Mesh {
    /// A rectangular sheet of `nx` x `ny` vertices over `width` x `height` in the z = 0
    /// plane, each cell split along its rising diagonal into two right triangles
    /// (isosceles when the cells are square). Texture coordinates run from (0, 0) to
    /// (1, 1). Vertex `(i, j)` has id `j * nx + i`; at 50 x 50 this is the thesis's sheet:
    /// 2,500 vertices, 4,802 triangles.
    pub fn grid(nx: usize, ny: usize, width: f64, height: f64) -> Result<Mesh> {
        if nx < 2 {
            return Err(Error::field(
                "grid.nx",
                format!("must be at least 2, got {nx}"),
            ));
        }
        if ny < 2 {
            return Err(Error::field(
                "grid.ny",
                format!("must be at least 2, got {ny}"),
            ));
        }
        check_size("grid.width", width)?;
        check_size("grid.height", height)?;
        if nx
            .checked_mul(ny)
            .is_none_or(|n| n > MAX_GENERATED_VERTICES)
        {
            return Err(Error::field(
                "grid",
                format!("{nx} x {ny} exceeds {MAX_GENERATED_VERTICES} vertices"),
            ));
        }
        let (dx, dy) = (width / (nx - 1) as f64, height / (ny - 1) as f64);
        let mut positions = Vec::with_capacity(nx * ny);
        let mut uvs = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                positions.push([i as f64 * dx, j as f64 * dy, 0.0]);
                uvs.push([i as f64 / (nx - 1) as f64, j as f64 / (ny - 1) as f64]);
            }
        }
        let mut triangles = Vec::with_capacity(2 * (nx - 1) * (ny - 1));
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let v00 = (j * nx + i) as u32;
                let (v10, v01, v11) = (v00 + 1, v00 + nx as u32, v00 + nx as u32 + 1);
                triangles.push([v00, v10, v11]);
                triangles.push([v00, v11, v01]);
            }
        }
        Mesh::from_indexed_with_uvs(&positions, &uvs, &triangles)
    }

    /// A disc of the given radius in the z = 0 plane, centred on the origin: a centre
    /// vertex and `rings` concentric rings, ring k holding 6k vertices, so it has
    /// 1 + 3 rings (rings + 1) vertices and 6 rings² triangles. Texture coordinates map
    /// the disc's bounding square to (0, 0)-(1, 1).
    pub fn disc(radius: f64, rings: usize) -> Result<Mesh> {
        check_size("disc.radius", radius)?;
        if rings == 0 {
            return Err(Error::field("disc.rings", "must be at least 1, got 0"));
        }
        if rings > 2_000 {
            return Err(Error::field(
                "disc.rings",
                format!("must be at most 2000, got {rings}"),
            ));
        }
        let mut positions = vec![[0.0, 0.0, 0.0]];
        let mut ring_start = vec![0usize];
        for k in 1..=rings {
            ring_start.push(positions.len());
            let r = radius * k as f64 / rings as f64;
            for m in 0..6 * k {
                let a = TAU * m as f64 / (6 * k) as f64;
                positions.push([r * a.cos(), r * a.sin(), 0.0]);
            }
        }
        let uvs: Vec<[f64; 2]> = positions
            .iter()
            .map(|p| [p[0] / (2.0 * radius) + 0.5, p[1] / (2.0 * radius) + 0.5])
            .collect();
        let mut triangles = Vec::with_capacity(6 * rings * rings);
        for k in 1..=rings {
            let (inner_n, outer_n) = (if k == 1 { 1 } else { 6 * (k - 1) }, 6 * k);
            let (inner0, outer0) = (ring_start[k - 1], ring_start[k]);
            let inner = |i: usize| (inner0 + i % inner_n) as u32;
            let outer = |j: usize| (outer0 + j % outer_n) as u32;
            if k == 1 {
                for j in 0..outer_n {
                    triangles.push([inner(0), outer(j), outer(j + 1)]);
                }
                continue;
            }
            // Merge the two rings by angle: both start at angle 0.
            let (mut i, mut j) = (0, 0);
            while i < inner_n || j < outer_n {
                let next_inner = (i + 1) as f64 / inner_n as f64;
                let next_outer = (j + 1) as f64 / outer_n as f64;
                if j < outer_n && (i == inner_n || next_outer <= next_inner) {
                    triangles.push([inner(i), outer(j), outer(j + 1)]);
                    j += 1;
                } else {
                    triangles.push([inner(i), outer(j), inner(i + 1)]);
                    i += 1;
                }
            }
        }
        Mesh::from_indexed_with_uvs(&positions, &uvs, &triangles)
    }
}
