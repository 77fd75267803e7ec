//! A small software rasteriser: depth-tested triangles with perspective-correct
//! barycentric coordinates (for the texture checkerboard), depth-tested lines (crack
//! edges, wireframe), and flat 2D overlays. tiny-skia, which the library's examples draw
//! with, has no depth buffer, and painter's order fails where a folded or closed surface
//! passes through itself; a z-buffer draws those right at a frame's cost.

/// A vertex on screen: pixel position, depth in normalised device coordinates (-1 near,
/// 1 far) and 1/w for perspective-correct interpolation.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ScreenVertex {
    /// Pixels from the left.
    pub x: f32,
    /// Pixels from the top.
    pub y: f32,
    /// Depth, -1 (near) to 1 (far).
    pub z: f32,
    /// One over the clip w.
    pub inv_w: f32,
}

/// How much nearer a line may be than the surface under it and still show: a crack edge
/// or a wireframe edge lies on the surface, and rounding must not hide half of it.
const LINE_DEPTH_BIAS: f32 = 2e-4;

/// A colour buffer (0RGB, as the window takes it) with a depth buffer.
pub struct Frame {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Colours, row by row from the top.
    pub color: Vec<u32>,
    depth: Vec<f32>,
}

/// A colour from its red, green and blue parts.
pub const fn rgb(r: u8, g: u8, b: u8) -> u32 {
    ((r as u32) << 16) | ((g as u32) << 8) | b as u32
}

/// A colour's parts scaled by `k` (0 to 1).
pub fn scaled(color: u32, k: f32) -> u32 {
    let part = |shift: u32| ((((color >> shift) & 0xff) as f32 * k).clamp(0.0, 255.0)) as u32;
    (part(16) << 16) | (part(8) << 8) | part(0)
}

impl Frame {
    /// A frame of `width` x `height` pixels.
    pub fn new(width: usize, height: usize) -> Frame {
        Frame {
            width,
            height,
            color: vec![0; width * height],
            depth: vec![f32::INFINITY; width * height],
        }
    }

    /// Every pixel `background`, every depth infinitely far.
    pub fn clear(&mut self, background: u32) {
        self.color.fill(background);
        self.depth.fill(f32::INFINITY);
    }

    /// Fill a triangle, depth-tested, colouring each covered pixel by `paint` of its
    /// perspective-correct barycentric coordinates. Either winding is drawn. Each row's
    /// span is found from the three edges at once, so no pixel outside is visited.
    pub fn triangle(&mut self, v: [ScreenVertex; 3], mut paint: impl FnMut([f32; 3]) -> u32) {
        let area = edge(&v[0], &v[1], v[2].x, v[2].y);
        if !(area.abs() > 1e-12) {
            return;
        }
        // Barycentric coordinate i is a_i x + b_i y + c_i (edge function over the area).
        let coefficients = |p: &ScreenVertex, q: &ScreenVertex| {
            let a = -(q.y - p.y) / area;
            let b = (q.x - p.x) / area;
            [a, b, -(a * p.x + b * p.y)]
        };
        let k = [
            coefficients(&v[1], &v[2]),
            coefficients(&v[2], &v[0]),
            coefficients(&v[0], &v[1]),
        ];
        let min_y = v.iter().map(|p| p.y).fold(f32::MAX, f32::min);
        let max_y = v.iter().map(|p| p.y).fold(f32::MIN, f32::max);
        let min_x = v.iter().map(|p| p.x).fold(f32::MAX, f32::min);
        let max_x = v.iter().map(|p| p.x).fold(f32::MIN, f32::max);
        if max_x < 0.0 || max_y < 0.0 || min_x >= self.width as f32 || min_y >= self.height as f32 {
            return;
        }
        let rows = (min_y - 0.5).ceil().max(0.0) as usize
            ..=((max_y - 0.5).floor().min(self.height as f32 - 1.0)) as usize;
        for py in rows {
            let y = py as f32 + 0.5;
            // Where on this row every coordinate is non-negative.
            let (mut lo, mut hi) = (min_x.max(0.0), max_x.min(self.width as f32));
            for [a, b, c] in k {
                let at_zero = b * y + c;
                if a > 0.0 {
                    lo = lo.max(-at_zero / a);
                } else if a < 0.0 {
                    hi = hi.min(-at_zero / a);
                } else if at_zero < 0.0 {
                    hi = lo - 1.0;
                }
            }
            if !(hi >= lo) {
                continue;
            }
            let first = (lo - 0.5).ceil().max(0.0) as usize;
            let last = ((hi - 0.5).floor() as usize).min(self.width - 1);
            let row = py * self.width;
            for px in first..=last {
                let x = px as f32 + 0.5;
                let b = k.map(|[a, b, c]| (a * x + b * y + c).max(0.0));
                let z = b[0] * v[0].z + b[1] * v[1].z + b[2] * v[2].z;
                let i = row + px;
                if !(z < self.depth[i]) {
                    continue;
                }
                let w = [b[0] * v[0].inv_w, b[1] * v[1].inv_w, b[2] * v[2].inv_w];
                let sum = w[0] + w[1] + w[2];
                let correct = if sum > 0.0 {
                    let inv = 1.0 / sum;
                    [w[0] * inv, w[1] * inv, w[2] * inv]
                } else {
                    b
                };
                self.depth[i] = z;
                self.color[i] = paint(correct);
            }
        }
    }

    /// A line `width` pixels wide between two screen vertices, depth-tested against
    /// what is drawn (with [`LINE_DEPTH_BIAS`]).
    pub fn line(&mut self, a: ScreenVertex, b: ScreenVertex, color: u32, width: f32) {
        self.line_with(a, b, color, width, true);
    }

    /// A line drawn over everything (an overlay).
    pub fn overlay_line(&mut self, a: [f32; 2], b: [f32; 2], color: u32, width: f32) {
        let at = |p: [f32; 2]| ScreenVertex {
            x: p[0],
            y: p[1],
            z: -1.0,
            inv_w: 1.0,
        };
        self.line_with(at(a), at(b), color, width, false);
    }

    fn line_with(&mut self, a: ScreenVertex, b: ScreenVertex, color: u32, width: f32, test: bool) {
        let length = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
        if !length.is_finite() || length > 1e5 {
            return;
        }
        let steps = length.ceil().max(1.0) as usize;
        let half = (width * 0.5).max(0.5);
        let reach = half.ceil() as i64;
        for k in 0..=steps {
            let t = k as f32 / steps as f32;
            let (x, y, z) = (
                a.x + (b.x - a.x) * t,
                a.y + (b.y - a.y) * t,
                a.z + (b.z - a.z) * t,
            );
            for dy in -reach..=reach {
                for dx in -reach..=reach {
                    let (px, py) = ((x + dx as f32).floor(), (y + dy as f32).floor());
                    let (cx, cy) = (px + 0.5 - x, py + 0.5 - y);
                    if cx * cx + cy * cy > half * half
                        || px < 0.0
                        || py < 0.0
                        || px as usize >= self.width
                        || py as usize >= self.height
                    {
                        continue;
                    }
                    let i = py as usize * self.width + px as usize;
                    if test && z > self.depth[i] + LINE_DEPTH_BIAS {
                        continue;
                    }
                    self.color[i] = color;
                }
            }
        }
    }

    /// A filled disc (a click's marker), over everything.
    pub fn disc(&mut self, centre: [f32; 2], radius: f32, color: u32) {
        self.overlay_line(centre, centre, color, 2.0 * radius);
    }

    /// A filled rectangle, over everything, blended with what is under it by `alpha`.
    pub fn shade_rect(&mut self, x: usize, y: usize, w: usize, h: usize, color: u32, alpha: f32) {
        for py in y..(y + h).min(self.height) {
            for px in x..(x + w).min(self.width) {
                let i = py * self.width + px;
                self.color[i] = blend(self.color[i], color, alpha);
            }
        }
    }

    /// Set one pixel, over everything.
    pub fn put(&mut self, x: usize, y: usize, color: u32) {
        if x < self.width && y < self.height {
            self.color[y * self.width + x] = color;
        }
    }
}

/// Twice the signed area of (a, b, p).
fn edge(a: &ScreenVertex, b: &ScreenVertex, x: f32, y: f32) -> f32 {
    (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)
}

fn blend(under: u32, over: u32, alpha: f32) -> u32 {
    let part = |c: u32, shift: u32| ((c >> shift) & 0xff) as f32;
    let mix = |shift: u32| {
        (part(under, shift) * (1.0 - alpha) + part(over, shift) * alpha).clamp(0.0, 255.0) as u32
    };
    (mix(16) << 16) | (mix(8) << 8) | mix(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f32, y: f32, z: f32) -> ScreenVertex {
        ScreenVertex {
            x,
            y,
            z,
            inv_w: 1.0,
        }
    }

    #[test]
    fn the_nearer_triangle_wins_whatever_the_order() {
        let mut frame = Frame::new(20, 20);
        frame.clear(0);
        let near = [at(0.0, 0.0, 0.1), at(20.0, 0.0, 0.1), at(0.0, 20.0, 0.1)];
        let far = [at(0.0, 0.0, 0.5), at(20.0, 0.0, 0.5), at(0.0, 20.0, 0.5)];
        frame.triangle(near, |_| 1);
        frame.triangle(far, |_| 2);
        assert_eq!(frame.color[2 * 20 + 2], 1);
        // Outside the triangle nothing was drawn.
        assert_eq!(frame.color[19 * 20 + 19], 0);
    }

    #[test]
    fn barycentric_coordinates_reach_the_paint() {
        let mut frame = Frame::new(10, 10);
        frame.clear(0);
        let tri = [at(0.0, 0.0, 0.0), at(10.0, 0.0, 0.0), at(0.0, 10.0, 0.0)];
        let mut seen = Vec::new();
        frame.triangle(tri, |b| {
            seen.push(b);
            0
        });
        assert!(!seen.is_empty());
        for b in seen {
            assert!((b.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        }
    }
}
