//! An RGB picture in memory, with text in the font shipped with skylum, and PNG output.

use plotters::style::FontStyle;
use std::path::Path;
use std::sync::Once;

/// The family name under which skylum's font is registered with plotters.
pub const FONT: &str = "sans-serif";

static FONT_INIT: Once = Once::new();

/// Registers the bundled font (Noto Sans Regular, SIL Open Font License 1.1, shipped by the
/// `ttf-noto-sans` crate) with plotters, once. Nothing is read from the system.
pub fn ensure_font() {
    FONT_INIT.call_once(|| {
        // The bytes are a valid TrueType font shipped with the crate; registration cannot fail
        // for them, and if it did, text would be missing rather than the program failing.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, ttf_noto_sans::REGULAR);
    });
}

pub use crate::error::RenderError;

/// An 8-bit RGB picture, rows from the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `width x height x 3` bytes.
    pub rgb: Vec<u8>,
}

/// Horizontal anchoring of text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// `x` is the left edge.
    Left,
    /// `x` is the centre.
    Centre,
    /// `x` is the right edge.
    Right,
}

impl Canvas {
    /// A canvas filled with `background`.
    pub fn new(width: usize, height: usize, background: [u8; 3]) -> Self {
        let mut rgb = Vec::with_capacity(width * height * 3);
        for _ in 0..width * height {
            rgb.extend_from_slice(&background);
        }
        Self { width, height, rgb }
    }

    /// Sets one pixel (ignored outside the canvas).
    #[inline]
    pub fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let o = (y as usize * self.width + x as usize) * 3;
            self.rgb[o..o + 3].copy_from_slice(&c);
        }
    }

    /// The colour of one pixel.
    pub fn get(&self, x: usize, y: usize) -> [u8; 3] {
        let o = (y * self.width + x) * 3;
        [self.rgb[o], self.rgb[o + 1], self.rgb[o + 2]]
    }

    /// Fills a rectangle.
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: [u8; 3]) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.set(xx, yy, c);
            }
        }
    }

    /// Draws a rectangle's outline.
    pub fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: [u8; 3]) {
        for xx in x..x + w {
            self.set(xx, y, c);
            self.set(xx, y + h - 1, c);
        }
        for yy in y..y + h {
            self.set(x, yy, c);
            self.set(x + w - 1, yy, c);
        }
    }

    /// Draws a circle's outline of radius `r` around `(cx, cy)`.
    pub fn stroke_circle(&mut self, cx: f64, cy: f64, r: f64, c: [u8; 3]) {
        let n = (r * 8.0).max(16.0) as usize;
        for k in 0..n {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            self.set(
                (cx + r * t.cos()).floor() as i64,
                (cy + r * t.sin()).floor() as i64,
                c,
            );
        }
    }

    /// Blends `c` into one pixel with opacity `alpha` (0..=1).
    #[inline]
    pub fn blend(&mut self, x: i64, y: i64, c: [u8; 3], alpha: f32) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let a = alpha.clamp(0.0, 1.0);
            let o = (y as usize * self.width + x as usize) * 3;
            for (dst, src) in self.rgb[o..o + 3].iter_mut().zip(c) {
                let old = *dst as f32;
                *dst = (old + (src as f32 - old) * a).round() as u8;
            }
        }
    }

    /// Draws text of pixel height `size` with the top of its line at `y`, anchored at `x`.
    pub fn text(&mut self, s: &str, x: i64, y: i64, size: f64, align: Align, c: [u8; 3]) {
        let (tw, _) = crate::text::measure(s, size);
        let x0 = match align {
            Align::Left => x,
            Align::Centre => x - (tw / 2.0).round() as i64,
            Align::Right => x - tw.round() as i64,
        };
        crate::text::draw(s, size, |px, py, cov| {
            self.blend(x0 + px as i64, y + py as i64, c, cov)
        });
    }

    /// Draws text rotated by 90 degrees (reading upwards), centred on `(x, y)`.
    pub fn text_vertical(&mut self, s: &str, x: i64, y: i64, size: f64, c: [u8; 3]) {
        let (tw, _) = crate::text::measure(s, size);
        let y0 = y + (tw / 2.0).round() as i64;
        crate::text::draw(s, size, |px, py, cov| {
            self.blend(x + py as i64, y0 - px as i64, c, cov)
        });
    }

    /// Copies another canvas with its top left corner at `(x, y)`.
    pub fn blit(&mut self, other: &Canvas, x: i64, y: i64) {
        for yy in 0..other.height {
            for xx in 0..other.width {
                self.set(x + xx as i64, y + yy as i64, other.get(xx, yy));
            }
        }
    }

    /// The canvas as PNG bytes, in memory (`fast`: quicker, larger compression, for a picture
    /// that is shown at once rather than kept).
    pub fn png_bytes(&self, fast: bool) -> Result<Vec<u8>, String> {
        encode_png(self.width, self.height, &self.rgb, false, fast)
    }

    /// Writes the canvas as PNG. The file is written to a temporary name beside it and renamed,
    /// so an existing file is never left half-written.
    pub fn save_png(&self, path: &Path) -> Result<(), RenderError> {
        let img =
            image::RgbImage::from_raw(self.width as u32, self.height as u32, self.rgb.clone())
                .ok_or_else(|| RenderError::at(path, "picture buffer has the wrong size"))?;
        write_atomically(path, |tmp| {
            img.save_with_format(tmp, image::ImageFormat::Png)
                .map_err(|e| e.to_string())
        })
    }
}

/// Encodes `pixels` (`width x height`, row-major, RGBA8 when `alpha`, else RGB8) as PNG bytes
/// in memory (`fast`: quicker compression, a larger file).
pub fn encode_png(
    width: usize,
    height: usize,
    pixels: &[u8],
    alpha: bool,
    fast: bool,
) -> Result<Vec<u8>, String> {
    let colour = if alpha {
        image::ExtendedColorType::Rgba8
    } else {
        image::ExtendedColorType::Rgb8
    };
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let mut out = Vec::new();
    let (c, f) = if fast {
        (CompressionType::Fast, FilterType::Sub)
    } else {
        (CompressionType::Default, FilterType::Adaptive)
    };
    PngEncoder::new_with_quality(&mut out, c, f)
        .write_image(pixels, width as u32, height as u32, colour)
        .map_err(|e| e.to_string())?;
    Ok(out)
}

// The one home of atomic writes is `crate::output`; these names stay for the callers here.
pub use crate::output::{save_text, write_atomically};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_draws_pixels_with_the_bundled_font() {
        let mut c = Canvas::new(120, 40, [255, 255, 255]);
        c.text("skylum 10%", 5, 5, 20.0, Align::Left, [0, 0, 0]);
        let dark = c.rgb.chunks(3).filter(|p| p[0] < 128).count();
        assert!(dark > 30, "text left {dark} dark pixels");
    }

    #[test]
    fn png_round_trip() {
        let dir = std::env::temp_dir().join(format!("skylum-canvas-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("c.png");
        let mut c = Canvas::new(7, 5, [1, 2, 3]);
        c.set(3, 2, [200, 100, 50]);
        c.save_png(&p).unwrap();
        let back = image::open(&p).unwrap().to_rgb8();
        assert_eq!(back.dimensions(), (7, 5));
        assert_eq!(back.get_pixel(3, 2).0, [200, 100, 50]);
        assert!(Canvas::new(2, 2, [0; 3])
            .save_png(&dir.join("no/such/dir/x.png"))
            .is_err());
    }
}
