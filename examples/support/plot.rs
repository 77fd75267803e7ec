//! A log-log scatter plot rendered without a GPU or fonts (tiny-skia): axes with a tick
//! per decade, one colour per series. The caption in the Markdown names the series and
//! the axis ranges, since the picture carries no text.

use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// One series: a colour and its points (x, y), both positive.
pub struct Series {
    pub rgb: [u8; 3],
    pub points: Vec<(f64, f64)>,
}

/// The decades spanned: floor(log10 min) .. ceil(log10 max).
pub fn decades(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let (a, b) = (lo.log10().floor(), hi.log10().ceil());
    (a, if b > a { b } else { a + 1.0 })
}

/// The decades an axis spans, as exponents of ten.
pub type Decades = (f64, f64);

/// Render the series to a PNG at `path`; returns the decade ranges used, for the caption.
pub fn scatter(path: &std::path::Path, series: &[Series]) -> Result<(Decades, Decades), String> {
    let (w, h) = (800u32, 560u32);
    let margin = 60.0f32;
    let mut pixmap = Pixmap::new(w, h).ok_or("pixmap")?;
    pixmap.fill(Color::WHITE);
    let xs = decades(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = decades(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let to_px = |x: f64, y: f64| {
        let fx = ((x.log10() - xs.0) / (xs.1 - xs.0)) as f32;
        let fy = ((y.log10() - ys.0) / (ys.1 - ys.0)) as f32;
        (
            margin + fx * (w as f32 - 2.0 * margin),
            h as f32 - margin - fy * (h as f32 - 2.0 * margin),
        )
    };
    let mut black = Paint::default();
    black.set_color_rgba8(0, 0, 0, 255);
    let mut grey = Paint::default();
    grey.set_color_rgba8(200, 200, 200, 255);
    let thin = Stroke {
        width: 1.0,
        ..Stroke::default()
    };
    // Grid lines and ticks at each decade.
    for d in (xs.0 as i32)..=(xs.1 as i32) {
        let (px, _) = to_px(10f64.powi(d), 10f64.powf(ys.0));
        let mut pb = PathBuilder::new();
        pb.move_to(px, margin);
        pb.line_to(px, h as f32 - margin + 6.0);
        if let Some(p) = pb.finish() {
            pixmap.stroke_path(&p, &grey, &thin, Transform::identity(), None);
        }
    }
    for d in (ys.0 as i32)..=(ys.1 as i32) {
        let (_, py) = to_px(10f64.powf(xs.0), 10f64.powi(d));
        let mut pb = PathBuilder::new();
        pb.move_to(margin - 6.0, py);
        pb.line_to(w as f32 - margin, py);
        if let Some(p) = pb.finish() {
            pixmap.stroke_path(&p, &grey, &thin, Transform::identity(), None);
        }
    }
    draw_axes(&mut pixmap, margin);
    for s in series {
        let mut paint = Paint::default();
        paint.set_color_rgba8(s.rgb[0], s.rgb[1], s.rgb[2], 230);
        paint.anti_alias = true;
        for &(x, y) in &s.points {
            if !(x > 0.0 && y > 0.0) {
                continue;
            }
            let (px, py) = to_px(x, y);
            draw_marker(&mut pixmap, (px, py), 6.0, &paint);
        }
    }
    pixmap.save_png(path).map_err(|e| e.to_string())?;
    Ok((xs, ys))
}

/// The range an axis spans on a linear plot: 0 to the largest value rounded up to 1, 2 or
/// 5 times a power of ten.
pub fn linear_range(values: impl Iterator<Item = f64>) -> f64 {
    let top = values.filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    if top.is_nan() || top <= 0.0 {
        return 1.0;
    }
    let decade = 10f64.powf(top.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|&r| r >= top)
        .unwrap_or(10.0 * decade)
}

/// Render the series as lines with points on linear axes from 0 (ten grid lines each
/// way) to a PNG at `path`; returns the axes' tops (x, y), for the caption.
pub fn lines(path: &std::path::Path, series: &[Series]) -> Result<(f64, f64), String> {
    let (w, h) = (800u32, 560u32);
    let margin = 60.0f32;
    let mut pixmap = Pixmap::new(w, h).ok_or("pixmap")?;
    pixmap.fill(Color::WHITE);
    let x_top = linear_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let y_top = linear_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let to_px = |x: f64, y: f64| {
        (
            margin + (x / x_top) as f32 * (w as f32 - 2.0 * margin),
            h as f32 - margin - (y / y_top) as f32 * (h as f32 - 2.0 * margin),
        )
    };
    let mut black = Paint::default();
    black.set_color_rgba8(0, 0, 0, 255);
    let mut grey = Paint::default();
    grey.set_color_rgba8(200, 200, 200, 255);
    let thin = Stroke {
        width: 1.0,
        ..Stroke::default()
    };
    for k in 0..=10 {
        let f = k as f64 / 10.0;
        let mut pb = PathBuilder::new();
        let (px, _) = to_px(f * x_top, 0.0);
        pb.move_to(px, margin);
        pb.line_to(px, h as f32 - margin + 6.0);
        let (_, py) = to_px(0.0, f * y_top);
        pb.move_to(margin - 6.0, py);
        pb.line_to(w as f32 - margin, py);
        if let Some(p) = pb.finish() {
            pixmap.stroke_path(&p, &grey, &thin, Transform::identity(), None);
        }
    }
    draw_axes(&mut pixmap, margin);
    for s in series {
        let mut paint = Paint::default();
        paint.set_color_rgba8(s.rgb[0], s.rgb[1], s.rgb[2], 230);
        paint.anti_alias = true;
        let mut line = PathBuilder::new();
        for (k, &(x, y)) in s.points.iter().enumerate() {
            let (px, py) = to_px(x, y);
            if k == 0 {
                line.move_to(px, py);
            } else {
                line.line_to(px, py);
            }
        }
        if let Some(p) = line.finish() {
            let stroke = Stroke {
                width: 2.5,
                ..Stroke::default()
            };
            pixmap.stroke_path(&p, &paint, &stroke, Transform::identity(), None);
        }
        for &(x, y) in &s.points {
            let (px, py) = to_px(x, y);
            draw_marker(&mut pixmap, (px, py), 5.0, &paint);
        }
    }
    pixmap.save_png(path).map_err(|e| e.to_string())?;
    Ok((x_top, y_top))
}

/// The two axes, bold black lines along the left and bottom margins.
fn draw_axes(pixmap: &mut Pixmap, margin: f32) {
    let (w, h) = (pixmap.width() as f32, pixmap.height() as f32);
    let mut black = Paint::default();
    black.set_color_rgba8(0, 0, 0, 255);
    let mut axes = PathBuilder::new();
    axes.move_to(margin, margin);
    axes.line_to(margin, h - margin);
    axes.line_to(w - margin, h - margin);
    if let Some(p) = axes.finish() {
        let bold = Stroke {
            width: 2.0,
            ..Stroke::default()
        };
        pixmap.stroke_path(&p, &black, &bold, Transform::identity(), None);
    }
}

/// A point: a disc of `paint` with a thin black rim.
fn draw_marker(pixmap: &mut Pixmap, (x, y): (f32, f32), radius: f32, paint: &Paint) {
    let mut black = Paint::default();
    black.set_color_rgba8(0, 0, 0, 255);
    let thin = Stroke {
        width: 1.0,
        ..Stroke::default()
    };
    if let Some(c) = PathBuilder::from_circle(x, y, radius) {
        pixmap.fill_path(&c, paint, FillRule::Winding, Transform::identity(), None);
        pixmap.stroke_path(&c, &black, &thin, Transform::identity(), None);
    }
}
