//! Wavefront OBJ import and export: positions, texture coordinates, triangles.
//!
//! Export writes every number with Rust's shortest round-trip formatting and import parses
//! with correct rounding, so export followed by import is exact. Import takes `v`, `vt`
//! and `f` (polygons are fanned into triangles; negative indices count from the end) and
//! skips other statements (`vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, comments).

use std::fmt::Write;

use nalgebra::Point3;

use super::Mesh;
use crate::{Error, Result};

impl Mesh {
    /// Parse an OBJ document. A malformed line is an [`Error::Obj`] with its line number.
    ///
    /// incise stores one texture coordinate per vertex: a vertex given two different
    /// texture coordinates by different faces (a UV seam) is refused, naming the line.
    /// If any face uses texture coordinates, every face must.
    pub fn from_obj_str(text: &str) -> Result<Mesh> {
        let mut positions: Vec<[f64; 3]> = Vec::new();
        let mut texcoords: Vec<[f64; 2]> = Vec::new();
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        let mut face_lines: Vec<usize> = Vec::new();
        let mut vertex_uv: Vec<Option<usize>> = Vec::new();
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
                    vertex_uv.push(None);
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
                        if let Some(vt) = vt {
                            match vertex_uv[v] {
                                None => vertex_uv[v] = Some(vt),
                                Some(prev) if texcoords[prev] != texcoords[vt] => {
                                    return Err(err(format!(
                                        "vertex {} has two texture coordinates (a UV seam), which incise does not store",
                                        v + 1
                                    )));
                                }
                                _ => {}
                            }
                        }
                        corners.push(v as u32);
                    }
                    if corners.len() < 3 {
                        return Err(err(format!(
                            "a face needs at least 3 vertices, found {}",
                            corners.len()
                        )));
                    }
                    for i in 1..corners.len() - 1 {
                        triangles.push([corners[0], corners[i], corners[i + 1]]);
                        face_lines.push(line);
                    }
                }
                "vn" | "vp" | "o" | "g" | "s" | "usemtl" | "mtllib" | "l" | "p" => {}
                other => return Err(err(format!("unknown statement '{other}'"))),
            }
        }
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
        if any_uv == Some(true) {
            let mut uvs = Vec::with_capacity(positions.len());
            for (v, uv) in vertex_uv.iter().enumerate() {
                match uv {
                    Some(i) => uvs.push(texcoords[*i]),
                    None => {
                        return Err(Error::Obj {
                            line: 0,
                            reason: format!(
                                "vertex {} is used by no face, so it has no texture coordinate",
                                v + 1
                            ),
                        });
                    }
                }
            }
            Mesh::from_indexed_with_uvs(&positions, &uvs, &triangles).map_err(name_line)
        } else {
            Mesh::from_indexed(&positions, &triangles).map_err(name_line)
        }
    }

    /// Read an OBJ file.
    pub fn from_obj_file(path: impl AsRef<std::path::Path>) -> Result<Mesh> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Mesh::from_obj_str(&text)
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
        if let Some(uvs) = &self.uvs {
            for uv in uvs {
                let _ = writeln!(out, "vt {} {}", uv.x, uv.y);
            }
        }
        for tri in &self.triangles {
            let [a, b, c] = tri.vertices.map(|v| v.0 + 1);
            if self.uvs.is_some() {
                let _ = writeln!(out, "f {a}/{a} {b}/{b} {c}/{c}");
            } else {
                let _ = writeln!(out, "f {a} {b} {c}");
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
