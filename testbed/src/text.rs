//! On-screen text in the 8 x 8 bitmap font of `font8x8`, on a darkened band so it reads
//! over any scene.

use font8x8::legacy::BASIC_LEGACY;

use crate::raster::{Frame, rgb};

/// Pixels per glyph cell (the font's 8, one pixel apart).
pub const GLYPH: usize = 8;
/// Pixels per text line.
pub const LINE_HEIGHT: usize = 11;

/// Write `lines` from pixel (`x`, `y`) down, white on a translucent dark box.
pub fn block(frame: &mut Frame, x: usize, y: usize, lines: &[String]) {
    let width = lines.iter().map(|l| l.chars().count()).max().unwrap_or(0) * GLYPH;
    frame.shade_rect(
        x.saturating_sub(4),
        y.saturating_sub(4),
        width + 8,
        lines.len() * LINE_HEIGHT + 6,
        rgb(20, 24, 32),
        0.7,
    );
    for (k, line) in lines.iter().enumerate() {
        write(frame, x, y + k * LINE_HEIGHT, line, rgb(240, 240, 240));
    }
}

/// Write one line of text (ASCII; anything else shows as `?`).
pub fn write(frame: &mut Frame, x: usize, y: usize, text: &str, color: u32) {
    for (i, c) in text.chars().enumerate() {
        let code = if c.is_ascii() {
            c as usize
        } else {
            '?' as usize
        };
        for (row, bits) in BASIC_LEGACY[code].iter().enumerate() {
            for col in 0..GLYPH {
                if bits & (1 << col) != 0 {
                    frame.put(x + i * GLYPH + col, y + row, color);
                }
            }
        }
    }
}
