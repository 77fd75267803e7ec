//! Drawing a frame: the deformed surface from the library's render buffers (f32, as a
//! game engine takes them), shaded, with a texture checkerboard or quality colours,
//! crack edges highlighted, the wireframe on request, the stroke and clicks being
//! made, and the figures.

use incise::TriangleId;
use nalgebra::{Matrix4, Point3, Vector3, Vector4};

use crate::app::App;
use crate::raster::{Frame, ScreenVertex, rgb, scaled};
use crate::text;

const BACKGROUND: u32 = rgb(232, 236, 242);
const FRONT: u32 = rgb(236, 180, 120);
const CHECK_LIGHT: u32 = rgb(250, 232, 205);
const CHECK_DARK: u32 = rgb(220, 110, 60);
/// The inside of a closed surface or the back of a sheet: a cooler colour, so a cut
/// that opens a sphere shows its inside.
const BACK_TINT: u32 = rgb(120, 150, 200);
const CRACK: u32 = rgb(215, 25, 35);
const WIRE: u32 = rgb(70, 80, 95);
const STROKE: u32 = rgb(20, 110, 220);
const GRABBED: u32 = rgb(250, 210, 30);

/// Checkerboard squares per unit of texture coordinate.
const CHECKS: f32 = 8.0;
/// An even number of squares added before truncating, so coordinates down to -128
/// squares still round down.
const CHECK_OFFSET: f32 = 1024.0;

/// Aspect ratios coloured from green (the grid's own, √2) to red (this and worse).
const WORST_SHOWN_ASPECT: f64 = 5.0;

/// Draw `app` into `frame` (its size is the app's viewport).
pub fn draw(app: &App, frame: &mut Frame) {
    frame.clear(BACKGROUND);
    let size = [frame.width.max(1), frame.height.max(1)];
    let vp = app.orbit.view_projection(size);
    let eye = app.orbit.eye();
    let project = |p: [f64; 3]| project(&vp, size, p);
    let buffers = app.sim.render_buffers();
    let screen: Vec<Option<ScreenVertex>> = buffers
        .positions
        .iter()
        .map(|p| project([p[0] as f64, p[1] as f64, p[2] as f64]))
        .collect();
    let mesh = app.sim.mesh();
    let light = Vector3::new(0.3, -0.6, 0.75).normalize();
    for (t, corners) in buffers.indices.chunks_exact(3).enumerate() {
        let k = [
            corners[0] as usize,
            corners[1] as usize,
            corners[2] as usize,
        ];
        let (Some(a), Some(b), Some(c)) = (screen[k[0]], screen[k[1]], screen[k[2]]) else {
            continue;
        };
        let x = k.map(|i| {
            let p = buffers.positions[i];
            Point3::new(p[0] as f64, p[1] as f64, p[2] as f64)
        });
        let normal = (x[1] - x[0]).cross(&(x[2] - x[0]));
        let Some(normal) = normal.try_normalize(1e-300) else {
            continue;
        };
        let facing = normal.dot(&(eye - x[0])) >= 0.0;
        let shade = (0.35 + 0.65 * normal.dot(&light).abs()) as f32;
        let quality = app.toggles.quality.then(|| {
            let ratio = mesh.aspect_ratio(TriangleId(t as u32)).unwrap_or(1.0);
            quality_color(ratio)
        });
        let tint = |color: u32| {
            let c = if facing {
                color
            } else {
                mix(color, BACK_TINT, 0.6)
            };
            scaled(c, shade)
        };
        match (quality, buffers.uvs.is_empty()) {
            (Some(color), _) => {
                let color = tint(color);
                frame.triangle([a, b, c], |_| color);
            }
            (None, true) => {
                let color = tint(FRONT);
                frame.triangle([a, b, c], |_| color);
            }
            (None, false) => {
                let uv = k.map(|i| buffers.uvs[i]);
                let (light_check, dark_check) = (tint(CHECK_LIGHT), tint(CHECK_DARK));
                frame.triangle([a, b, c], |w| {
                    let u = w[0] * uv[0][0] + w[1] * uv[1][0] + w[2] * uv[2][0];
                    let v = w[0] * uv[0][1] + w[1] * uv[1][1] + w[2] * uv[2][1];
                    // Truncation is the floor for the positive values the offset makes
                    // (and far cheaper than `floor` in this loop).
                    let square = |x: f32| (x * CHECKS + CHECK_OFFSET) as i64;
                    let odd = (square(u) + square(v)) & 1;
                    if odd == 0 { dark_check } else { light_check }
                });
            }
        }
    }
    let positions = app.sim.positions();
    for edge in mesh.edges() {
        let crack = edge.is_crack();
        if !(crack || app.toggles.wireframe) {
            continue;
        }
        let [p, q] = edge.vertices.map(|v| positions[v.index()]);
        if let (Some(a), Some(b)) = (project(p.into()), project(q.into())) {
            if crack {
                frame.line(a, b, CRACK, 2.5);
            } else {
                frame.line(a, b, WIRE, 1.0);
            }
        }
    }
    if let Some(grab) = &app.grab
        && let Some(s) = project(positions[grab.vertex.index()].into())
    {
        frame.disc([s.x, s.y], 5.0, GRABBED);
    }
    overlay(app, frame);
}

/// The clicks and stroke being made, and the figures.
fn overlay(app: &App, frame: &mut Frame) {
    let px = |p: [f64; 2]| [p[0] as f32, p[1] as f32];
    for pair in app.clicks.windows(2) {
        frame.overlay_line(px(pair[0]), px(pair[1]), STROKE, 1.0);
    }
    for &c in &app.clicks {
        frame.disc(px(c), 4.0, STROKE);
    }
    if let Some(drag) = &app.drag {
        for pair in drag.pixels().windows(2) {
            frame.overlay_line(px(pair[0]), px(pair[1]), STROKE, 2.0);
        }
    }
    text::block(frame, 10, 10, &crate::figures::lines(app));
    if app.toggles.help {
        let help = crate::figures::help();
        let y = frame
            .height
            .saturating_sub(help.len() * text::LINE_HEIGHT + 10);
        text::block(frame, 10, y, &help);
    }
}

/// A world point on screen, `None` behind the camera.
fn project(vp: &Matrix4<f64>, size: [usize; 2], p: [f64; 3]) -> Option<ScreenVertex> {
    let clip = vp * Vector4::new(p[0], p[1], p[2], 1.0);
    if !(clip.w > 1e-9) {
        return None;
    }
    let inv_w = 1.0 / clip.w;
    Some(ScreenVertex {
        x: ((clip.x * inv_w + 1.0) * 0.5 * size[0] as f64) as f32,
        y: ((1.0 - clip.y * inv_w) * 0.5 * size[1] as f64) as f32,
        z: (clip.z * inv_w) as f32,
        inv_w: inv_w as f32,
    })
}

/// Green at the grid's own aspect ratio (√2), through yellow, to red at
/// [`WORST_SHOWN_ASPECT`].
fn quality_color(ratio: f64) -> u32 {
    let k = ((ratio - std::f64::consts::SQRT_2) / (WORST_SHOWN_ASPECT - std::f64::consts::SQRT_2))
        .clamp(0.0, 1.0) as f32;
    if k < 0.5 {
        mix(rgb(60, 180, 90), rgb(240, 210, 60), 2.0 * k)
    } else {
        mix(rgb(240, 210, 60), rgb(220, 50, 40), 2.0 * k - 1.0)
    }
}

fn mix(a: u32, b: u32, k: f32) -> u32 {
    scaled(a, 1.0 - k).wrapping_add(scaled(b, k))
}
