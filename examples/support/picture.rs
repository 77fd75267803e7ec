//! Pictures without a GPU (tiny-skia): the rest mesh with its crack edges highlighted, and
//! the deformed sheet through a camera, flat-shaded, with a texture-coordinate
//! checkerboard that shows the UVs surviving the cuts.

use incise::{EdgeKind, Mesh, TriangleId};
use nalgebra::{Matrix4, Point3, Vector3, Vector4};
use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// The rest mesh in material (x, y), edges grey, crack edges red, `size` pixels wide.
pub fn rest_mesh(mesh: &Mesh, path: &std::path::Path, size: u32) -> Result<(), String> {
    rest_mesh_in(mesh, path, size, None, &|_| [235, 240, 250])
}

/// The rest mesh as [`rest_mesh`] draws it, but only the part inside `window`
/// (`[x0, y0, x1, y1]` in material space; the whole mesh for `None`), each triangle
/// filled with the colour `fill` gives it.
pub fn rest_mesh_in(
    mesh: &Mesh,
    path: &std::path::Path,
    size: u32,
    window: Option<[f64; 4]>,
    fill: &dyn Fn(TriangleId) -> [u8; 3],
) -> Result<(), String> {
    let (lo, hi) = match window {
        Some([x0, y0, x1, y1]) => ([x0, y0], [x1, y1]),
        None => mesh
            .positions()
            .iter()
            .fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), p| {
                (
                    [lo[0].min(p.x), lo[1].min(p.y)],
                    [hi[0].max(p.x), hi[1].max(p.y)],
                )
            }),
    };
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-12);
    let margin = 20.0;
    let scale = (size as f64 - 2.0 * margin) / extent;
    let height = ((hi[1] - lo[1]) * scale + 2.0 * margin) as u32;
    let mut pixmap = Pixmap::new(size, height.max(1)).ok_or("pixmap")?;
    pixmap.fill(Color::WHITE);
    let at = |p: &Point3<f64>| {
        (
            (margin + (p.x - lo[0]) * scale) as f32,
            (height as f64 - margin - (p.y - lo[1]) * scale) as f32,
        )
    };
    // Only what overlaps the window (with a margin's worth of slack) is drawn; the
    // margin is then cleared, so the picture ends cleanly at the window's edge.
    let slack = margin / scale;
    let inside = |p: &Point3<f64>| {
        p.x >= lo[0] - slack && p.x <= hi[0] + slack && p.y >= lo[1] - slack && p.y <= hi[1] + slack
    };
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let corners = tri.vertices.map(|v| mesh.positions()[v.index()]);
        if !corners.iter().any(inside) {
            continue;
        }
        let mut pb = PathBuilder::new();
        let c = corners.map(|p| at(&p));
        pb.move_to(c[0].0, c[0].1);
        pb.line_to(c[1].0, c[1].1);
        pb.line_to(c[2].0, c[2].1);
        pb.close();
        if let Some(p) = pb.finish() {
            let [r, g, b] = fill(TriangleId(t as u32));
            let mut paint = Paint::default();
            paint.set_color_rgba8(r, g, b, 255);
            pixmap.fill_path(&p, &paint, FillRule::Winding, Transform::identity(), None);
        }
    }
    let mut grey = Paint::default();
    grey.set_color_rgba8(150, 160, 175, 255);
    grey.anti_alias = true;
    let mut red = Paint::default();
    red.set_color_rgba8(220, 30, 30, 255);
    red.anti_alias = true;
    for pass in [false, true] {
        let mut pb = PathBuilder::new();
        for e in mesh
            .edges()
            .iter()
            .filter(|e| (e.kind() == EdgeKind::Crack) == pass)
        {
            let (pa, pb_) = (
                mesh.positions()[e.vertices[0].index()],
                mesh.positions()[e.vertices[1].index()],
            );
            if !(inside(&pa) || inside(&pb_)) {
                continue;
            }
            let (a, b) = (at(&pa), at(&pb_));
            pb.move_to(a.0, a.1);
            pb.line_to(b.0, b.1);
        }
        if let Some(p) = pb.finish() {
            let (paint, width) = if pass { (&red, 2.5) } else { (&grey, 0.6) };
            pixmap.stroke_path(
                &p,
                paint,
                &Stroke {
                    width,
                    ..Stroke::default()
                },
                Transform::identity(),
                None,
            );
        }
    }
    if window.is_some() {
        let mut white = Paint::default();
        white.set_color_rgba8(255, 255, 255, 255);
        let (w, h, m) = (size as f32, height as f32, margin as f32);
        for r in [
            tiny_skia::Rect::from_xywh(0.0, 0.0, w, m),
            tiny_skia::Rect::from_xywh(0.0, h - m, w, m),
            tiny_skia::Rect::from_xywh(0.0, 0.0, m, h),
            tiny_skia::Rect::from_xywh(w - m, 0.0, m, h),
        ]
        .into_iter()
        .flatten()
        {
            pixmap.fill_rect(r, &white, Transform::identity(), None);
        }
    }
    pixmap.save_png(path).map_err(|e| e.to_string())
}

/// The deformed sheet through `view_projection` (world to clip), painter's order,
/// Lambert-shaded, with an 8 x 8 checkerboard in texture space.
pub fn deformed(
    mesh: &Mesh,
    positions: &[Point3<f64>],
    view_projection: &Matrix4<f64>,
    path: &std::path::Path,
    size: [u32; 2],
) -> Result<(), String> {
    deformed_with_stroke(mesh, positions, view_projection, path, size, &[])
}

/// [`deformed`], with a stroke drawn over it (pixels, origin top-left): the blade's way
/// across the screen.
pub fn deformed_with_stroke(
    mesh: &Mesh,
    positions: &[Point3<f64>],
    view_projection: &Matrix4<f64>,
    path: &std::path::Path,
    size: [u32; 2],
    stroke: &[[f64; 2]],
) -> Result<(), String> {
    let mut pixmap = Pixmap::new(size[0], size[1]).ok_or("pixmap")?;
    pixmap.fill(Color::from_rgba8(245, 245, 245, 255));
    let project = |p: &Point3<f64>| {
        let c = view_projection * Vector4::new(p.x, p.y, p.z, 1.0);
        (c.w > 0.0).then(|| {
            (
                ((c.x / c.w + 1.0) * 0.5 * size[0] as f64) as f32,
                ((1.0 - c.y / c.w) * 0.5 * size[1] as f64) as f32,
                c.z / c.w,
            )
        })
    };
    let light = Vector3::new(0.3, 0.4, 1.0).normalize();
    let uvs = mesh.corner_uvs();
    let mut order: Vec<(f64, usize)> = Vec::new();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let depth: Option<f64> = tri
            .vertices
            .iter()
            .map(|v| project(&positions[v.index()]).map(|q| q.2))
            .sum();
        if let Some(d) = depth {
            order.push((d, t));
        }
    }
    // Far to near.
    order.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, t) in order {
        let tri = &mesh.triangles()[t];
        let x = tri.vertices.map(|v| positions[v.index()]);
        let n = (x[1] - x[0]).cross(&(x[2] - x[0]));
        let shade = n
            .try_normalize(1e-300)
            .map_or(0.5, |n| 0.35 + 0.65 * n.dot(&light).abs());
        let checker = uvs.is_none_or(|uv| {
            let c = uv[t]
                .iter()
                .fold(nalgebra::Vector2::<f64>::zeros(), |s, p| s + p.coords)
                / 3.0;
            ((c.x * 8.0).floor() as i64 + (c.y * 8.0).floor() as i64) % 2 == 0
        });
        let base = if checker {
            [230.0, 120.0, 60.0]
        } else {
            [250.0, 230.0, 200.0]
        };
        let mut paint = Paint::default();
        paint.set_color_rgba8(
            (base[0] * shade) as u8,
            (base[1] * shade) as u8,
            (base[2] * shade) as u8,
            255,
        );
        paint.anti_alias = false;
        let q: Option<Vec<(f32, f32, f64)>> = tri
            .vertices
            .iter()
            .map(|v| project(&positions[v.index()]))
            .collect();
        let Some(q) = q else { continue };
        let mut pb = PathBuilder::new();
        pb.move_to(q[0].0, q[0].1);
        pb.line_to(q[1].0, q[1].1);
        pb.line_to(q[2].0, q[2].1);
        pb.close();
        if let Some(p) = pb.finish() {
            pixmap.fill_path(&p, &paint, FillRule::Winding, Transform::identity(), None);
            // A hairline of the same colour closes the seams between triangles.
            pixmap.stroke_path(
                &p,
                &paint,
                &Stroke {
                    width: 0.7,
                    ..Stroke::default()
                },
                Transform::identity(),
                None,
            );
        }
    }
    let mut pb = PathBuilder::new();
    for (k, p) in stroke.iter().enumerate() {
        if k == 0 {
            pb.move_to(p[0] as f32, p[1] as f32);
        } else {
            pb.line_to(p[0] as f32, p[1] as f32);
        }
    }
    if let Some(p) = pb.finish() {
        let mut blue = Paint::default();
        blue.set_color_rgba8(20, 110, 220, 255);
        blue.anti_alias = true;
        let line = Stroke {
            width: 2.5,
            ..Stroke::default()
        };
        pixmap.stroke_path(&p, &blue, &line, Transform::identity(), None);
    }
    pixmap.save_png(path).map_err(|e| e.to_string())
}

/// A perspective view-projection matrix (OpenGL conventions) looking from `eye` at
/// `target`, y up... z up for a hanging sheet.
pub fn look_at(
    eye: Point3<f64>,
    target: Point3<f64>,
    up: Vector3<f64>,
    fov_y: f64,
    aspect: f64,
) -> Matrix4<f64> {
    let view = Matrix4::look_at_rh(&eye, &target, &up);
    let projection = Matrix4::new_perspective(aspect, fov_y, 0.05, 50.0);
    projection * view
}
