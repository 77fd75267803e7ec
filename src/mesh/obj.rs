//! Wavefront OBJ import and export: positions, texture coordinates per corner, triangles.
//!
//! Export writes every number with Rust's shortest round-trip formatting and import parses
//! with correct rounding, so export followed by import is exact. Import takes `v`, `vt`
//! and `f` (polygons are fanned into triangles; negative indices count from the end) and
//! skips other statements (`vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, comments).

use std::fmt::Write;

use nalgebra::Point3;

use super::Mesh;
use crate::{Error, Result};

/// What an OBJ document held, as read, before any cut.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ObjInput {
    /// Vertices kept (those some face uses).
    pub vertices: usize,
    /// Triangles, after polygons were split into triangles.
    pub triangles: usize,
    /// Vertices no face uses, dropped.
    pub dropped_vertices: usize,
    /// Closed loops of boundary edges (the rims of holes and open borders).
    pub boundary_loops: usize,
    /// Edges whose two triangles give an end different texture coordinates.
    pub seam_edges: usize,
}

impl Mesh {
    /// Parse an OBJ document (see [`Mesh::read_obj_str`], which also says what was read).
    pub fn from_obj_str(text: &str) -> Result<Mesh> {
        Mesh::read_obj_str(text).map(|(mesh, _)| mesh)
    }

    /// Parse an OBJ document, with what it held. A malformed line is an [`Error::Obj`]
    /// with its line number.
    ///
    /// Any oriented triangle or polygon surface is taken: flat, curved, closed, with holes,
    /// with UV seams (texture coordinates are kept per triangle corner, so a vertex may
    /// have several). Polygons are split into triangles by ear clipping in their own plane
    /// (concave ones too; one that is not simple is fanned from its first corner);
    /// vertices no face uses are dropped and counted. Refused, naming the line, edge or
    /// vertex: an edge shared by more than two faces, two faces winding an edge the same
    /// way, a flat face, a vertex where two fans of faces meet at a point only (a bowtie),
    /// faces of which only some have texture coordinates, or a file with no face.
    pub fn read_obj_str(text: &str) -> Result<(Mesh, ObjInput)> {
        let mut positions: Vec<[f64; 3]> = Vec::new();
        let mut texcoords: Vec<[f64; 2]> = Vec::new();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        let mut corner_texcoords: Vec<[usize; 3]> = Vec::new();
        let mut face_lines: Vec<usize> = Vec::new();
        let mut any_uv = None::<bool>;
        for (k, raw) in text.lines().enumerate() {
            let line = k + 1;
            let err = |reason: String| Error::Obj { line, reason };
            let content = raw.split('#').next().unwrap_or("").trim();
            let mut words = content.split_whitespace();
            let Some(tag) = words.next() else { continue };
            match tag {
                "v" => {
                    let nums = parse_numbers(words, line)?;
                    if nums.len() < 3 {
                        return Err(err(format!(
                            "a vertex needs 3 coordinates, found {}",
                            nums.len()
                        )));
                    }
                    positions.push([nums[0], nums[1], nums[2]]);
                }
                "vt" => {
                    let nums = parse_numbers(words, line)?;
                    if nums.len() < 2 {
                        return Err(err(format!(
                            "a texture coordinate needs 2 numbers, found {}",
                            nums.len()
                        )));
                    }
                    texcoords.push([nums[0], nums[1]]);
                }
                "f" => {
                    let mut corners = Vec::new();
                    let mut corner_vt = Vec::new();
                    for word in words {
                        let mut parts = word.split('/');
                        let v =
                            resolve(parts.next().unwrap_or(""), positions.len(), "vertex", line)?;
                        let vt = match parts.next() {
                            Some(s) if !s.is_empty() => {
                                Some(resolve(s, texcoords.len(), "texture coordinate", line)?)
                            }
                            _ => None,
                        };
                        match any_uv {
                            None => any_uv = Some(vt.is_some()),
                            Some(has) if has != vt.is_some() => {
                                return Err(err(
                                    "some faces have texture coordinates and others not".into(),
                                ));
                            }
                            _ => {}
                        }
                        corners.push(v as u32);
                        corner_vt.push(vt.unwrap_or(0));
                    }
                    if corners.len() < 3 {
                        return Err(err(format!(
                            "a face needs at least 3 vertices, found {}",
                            corners.len()
                        )));
                    }
                    // A triangle as it is; a polygon clipped ear by ear in its own
                    // plane (a concave one too), or fanned if it is not simple.
                    let points: Vec<nalgebra::Point3<f64>> = corners
                        .iter()
                        .map(|&v| nalgebra::Point3::from(positions[v as usize]))
                        .collect();
                    let split = (corners.len() > 3)
                        .then(|| crate::geometry::ear_clip(&points))
                        .flatten()
                        .unwrap_or_else(|| (1..corners.len() - 1).map(|i| [0, i, i + 1]).collect());
                    for [a, b, c] in split {
                        triangles.push([corners[a], corners[b], corners[c]]);
                        corner_texcoords.push([corner_vt[a], corner_vt[b], corner_vt[c]]);
                        face_lines.push(line);
                    }
                }
                "vn" | "vp" | "o" | "g" | "s" | "usemtl" | "mtllib" | "l" | "p" => {}
                other => return Err(err(format!("unknown statement '{other}'"))),
            }
        }
        if triangles.is_empty() {
            return Err(Error::Obj {
                line: 0,
                reason: "the file has no face".into(),
            });
        }
        // Vertices no face uses are dropped; the others keep their order.
        let mut new_index = vec![u32::MAX; positions.len()];
        for t in &triangles {
            for &v in t {
                new_index[v as usize] = 0;
            }
        }
        let mut kept = Vec::with_capacity(positions.len());
        for (v, slot) in new_index.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = kept.len() as u32;
                kept.push(positions[v]);
            }
        }
        let dropped_vertices = positions.len() - kept.len();
        let triangles: Vec<[u32; 3]> = triangles
            .iter()
            .map(|t| t.map(|v| new_index[v as usize]))
            .collect();
        let name_line = |e: Error| match e {
            Error::VertexIndexOutOfRange { triangle, .. }
            | Error::RepeatedVertex { triangle, .. }
            | Error::ZeroAreaTriangle { triangle, .. } => Error::Obj {
                line: face_lines[triangle],
                reason: e.to_string(),
            },
            Error::NonManifoldEdge { triangles, .. } => Error::Obj {
                line: face_lines[triangles[2]],
                reason: e.to_string(),
            },
            Error::InconsistentOrientation { second, .. } => Error::Obj {
                line: face_lines[second],
                reason: e.to_string(),
            },
            other => other,
        };
        let mesh = if any_uv == Some(true) {
            let corners: Vec<[[f64; 2]; 3]> = corner_texcoords
                .iter()
                .map(|c| c.map(|i| texcoords[i]))
                .collect();
            Mesh::from_indexed_with_corner_uvs(&kept, &triangles, &corners).map_err(name_line)?
        } else {
            Mesh::from_indexed(&kept, &triangles).map_err(name_line)?
        };
        if let Some(v) = mesh.first_bowtie() {
            return Err(Error::Obj {
                line: 0,
                reason: format!(
                    "vertex {} (after dropping unused ones) joins two fans of faces at a point only (a bowtie)",
                    v.0 + 1
                ),
            });
        }
        let input = ObjInput {
            vertices: mesh.vertex_count(),
            triangles: mesh.triangle_count(),
            dropped_vertices,
            boundary_loops: mesh.boundary_loop_count(),
            seam_edges: mesh.seam_edge_count(),
        };
        Ok((mesh, input))
    }

    /// Read an OBJ file.
    pub fn from_obj_file(path: impl AsRef<std::path::Path>) -> Result<Mesh> {
        Mesh::read_obj_file(path).map(|(mesh, _)| mesh)
    }

    /// Read an OBJ file, with what it held (see [`Mesh::read_obj_str`]).
    pub fn read_obj_file(path: impl AsRef<std::path::Path>) -> Result<(Mesh, ObjInput)> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Mesh::read_obj_str(&text)
    }

    /// The mesh as OBJ text, in rest coordinates.
    pub fn to_obj(&self) -> String {
        self.write_obj(&self.positions)
    }

    /// The mesh as OBJ text with other vertex positions (the deformed sheet), one per
    /// vertex; texture coordinates and triangles are the mesh's.
    pub fn to_obj_with_positions(&self, positions: &[Point3<f64>]) -> Result<String> {
        if positions.len() != self.positions.len() {
            return Err(Error::field(
                "positions",
                format!(
                    "{} positions for {} vertices",
                    positions.len(),
                    self.positions.len()
                ),
            ));
        }
        Ok(self.write_obj(positions))
    }

    fn write_obj(&self, positions: &[Point3<f64>]) -> String {
        let mut out = String::with_capacity(64 * (positions.len() + self.triangles.len()));
        out.push_str("# written by incise\n");
        for p in positions {
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
        }
        // Texture coordinates per corner: each distinct one written once, in first use.
        let mut texcoord_of: rustc_hash::FxHashMap<[u64; 2], usize> = Default::default();
        let mut corner_texcoords: Vec<[usize; 3]> = Vec::new();
        if let Some(uvs) = &self.corner_uvs {
            for corners in uvs {
                corner_texcoords.push(corners.map(|uv| {
                    let next = texcoord_of.len() + 1;
                    *texcoord_of
                        .entry([uv.x.to_bits(), uv.y.to_bits()])
                        .or_insert_with(|| {
                            let _ = writeln!(out, "vt {} {}", uv.x, uv.y);
                            next
                        })
                }));
            }
        }
        for (t, tri) in self.triangles.iter().enumerate() {
            let [a, b, c] = tri.vertices.map(|v| v.0 + 1);
            match corner_texcoords.get(t) {
                Some([ta, tb, tc]) => {
                    let _ = writeln!(out, "f {a}/{ta} {b}/{tb} {c}/{tc}");
                }
                None => {
                    let _ = writeln!(out, "f {a} {b} {c}");
                }
            }
        }
        out
    }
}

fn parse_numbers<'a>(words: impl Iterator<Item = &'a str>, line: usize) -> Result<Vec<f64>> {
    words
        .map(|w| {
            let value: f64 = w.parse().map_err(|_| Error::Obj {
                line,
                reason: format!("'{w}' is not a number"),
            })?;
            if value.is_finite() {
                Ok(value)
            } else {
                Err(Error::Obj {
                    line,
                    reason: format!("'{w}' is not finite"),
                })
            }
        })
        .collect()
}

/// A 1-based (or negative, relative) OBJ index into a list of `count` items, as 0-based.
fn resolve(word: &str, count: usize, what: &str, line: usize) -> Result<usize> {
    let err = |reason: String| Error::Obj { line, reason };
    let index: i64 = word
        .parse()
        .map_err(|_| err(format!("'{word}' is not a {what} index")))?;
    let resolved = if index > 0 {
        index - 1
    } else if index < 0 {
        (count as i64).checked_add(index).unwrap_or(-1)
    } else {
        -1
    };
    if resolved < 0 || resolved as usize >= count {
        return Err(err(format!(
            "{what} index {index} is out of range ({count} defined so far)"
        )));
    }
    Ok(resolved as usize)
}
