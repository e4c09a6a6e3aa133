//! The PNG drawing backend: plotters' bitmap backend with better text and thick lines.

use std::collections::HashMap;

use ab_glyph::{Font, PxScale, ScaleFont, point};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

use super::font::font_ref;

/// Pixel coverage of a polyline stroked with half-width `half` (round joins and caps): each
/// pixel once, with coverage 1 inside and a one-pixel anti-aliased edge, sorted by position.
pub(crate) fn stroke_coverage(points: &[BackendCoord], half: f64) -> Vec<(BackendCoord, f64)> {
    /// Segments are split into pieces at most this long, so bounding boxes stay small.
    const PIECE: f64 = 16.0;
    let mut cov: HashMap<BackendCoord, f64> = HashMap::new();
    let reach = half + 0.5;
    for w in points.windows(2) {
        let (a, b) = (
            (w[0].0 as f64, w[0].1 as f64),
            (w[1].0 as f64, w[1].1 as f64),
        );
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let pieces = (len / PIECE).ceil().max(1.0) as usize;
        for k in 0..pieces {
            let t0 = k as f64 / pieces as f64;
            let t1 = (k + 1) as f64 / pieces as f64;
            let p = (a.0 + t0 * (b.0 - a.0), a.1 + t0 * (b.1 - a.1));
            let q = (a.0 + t1 * (b.0 - a.0), a.1 + t1 * (b.1 - a.1));
            let (dx, dy) = (q.0 - p.0, q.1 - p.1);
            let l2 = dx * dx + dy * dy;
            let x_lo = (p.0.min(q.0) - reach).floor() as i32;
            let x_hi = (p.0.max(q.0) + reach).ceil() as i32;
            let y_lo = (p.1.min(q.1) - reach).floor() as i32;
            let y_hi = (p.1.max(q.1) + reach).ceil() as i32;
            for y in y_lo..=y_hi {
                for x in x_lo..=x_hi {
                    let (fx, fy) = (x as f64, y as f64);
                    let t = if l2 > 0.0 {
                        (((fx - p.0) * dx + (fy - p.1) * dy) / l2).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    let d = (fx - p.0 - t * dx).hypot(fy - p.1 - t * dy);
                    let c = (reach - d).min(1.0);
                    if c > 0.0 {
                        let e = cov.entry((x, y)).or_insert(0.0);
                        *e = e.max(c);
                    }
                }
            }
        }
    }
    let mut out: Vec<(BackendCoord, f64)> = cov.into_iter().collect();
    out.sort_by_key(|(p, _)| (p.1, p.0));
    out
}

/// A bitmap backend wrapper that fixes two weaknesses of plotters 0.3.7's rasteriser and
/// delegates everything else to `inner`:
/// - text: plotters' `ab_glyph` rasteriser drops each glyph's side bearing, so letters are
///   misplaced ("th e"); this draws glyphs with the bundled font, anti-aliased and kerned, with
///   plotters' anchors and 90° rotations. Text measurement stays plotters' (same advances and
///   kerning), so layouts are identical to the SVG output;
/// - thick lines: plotters' polygonised polylines zigzag where many short segments meet and
///   vary in width with direction; this draws them anti-aliased with uniform width and round
///   joins ([`stroke_coverage`]), and circles anti-aliased too.
pub(crate) struct RasterBackend<DB> {
    /// The backend that receives every pixel.
    pub(crate) inner: DB,
}

impl<DB: DrawingBackend> DrawingBackend for RasterBackend<DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let width = style.stroke_width();
        if width <= 1 || style.color().alpha == 0.0 {
            return self.inner.draw_path(path, style);
        }
        let color = style.color();
        let points: Vec<BackendCoord> = path.into_iter().collect();
        for (p, coverage) in stroke_coverage(&points, width as f64 / 2.0) {
            self.inner.draw_pixel(
                p,
                BackendColor {
                    alpha: color.alpha * coverage,
                    rgb: color.rgb,
                },
            )?;
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        // Anti-aliased disc, or ring of the stroke width centred on the radius.
        let r = radius as f64;
        let half = style.stroke_width().max(1) as f64 / 2.0;
        let reach = (r + half + 1.0).ceil() as i32;
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let d = (dx as f64).hypot(dy as f64);
                let c = if fill {
                    r + 0.5 - d
                } else {
                    half + 0.5 - (d - r).abs()
                }
                .min(1.0);
                if c > 0.0 {
                    self.inner.draw_pixel(
                        (center.0 + dx, center.1 + dy),
                        BackendColor {
                            alpha: color.alpha * c,
                            rgb: color.rgb,
                        },
                    )?;
                }
            }
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 || text.is_empty() {
            return Ok(());
        }
        let Some(font) = font_ref() else {
            return self.inner.draw_text(text, style, pos);
        };
        let scaled = font.as_scaled(PxScale::from(style.size() as f32));
        // Lay out on a baseline at y = 0.
        let mut glyphs = Vec::with_capacity(text.len());
        let mut caret = 0.0f32;
        let mut prev = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = prev {
                caret += scaled.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(scaled.scale(), point(caret, 0.0)));
            caret += scaled.h_advance(id);
            prev = Some(id);
        }
        let (ascent, descent) = (scaled.ascent(), scaled.descent());
        let dx = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => -caret / 2.0,
            HPos::Right => -caret,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => ascent,
            VPos::Center => (ascent + descent) / 2.0,
            VPos::Bottom => descent,
        };
        let trans = style.transform();
        let (w, h) = self.inner.get_size();
        let mut pixels = Vec::new();
        for g in glyphs {
            if let Some(outline) = scaled.outline_glyph(g) {
                let b = outline.px_bounds();
                outline.draw(|x, y, coverage| {
                    if coverage > 0.0 {
                        let lx = (b.min.x + x as f32 + dx).round() as i32;
                        let ly = (b.min.y + y as f32 + dy).round() as i32;
                        pixels.push((lx, ly, coverage.min(1.0)));
                    }
                });
            }
        }
        for (lx, ly, coverage) in pixels {
            let (tx, ty) = trans.transform(lx, ly);
            let (x, y) = (pos.0 + tx, pos.1 + ty);
            if x >= 0 && y >= 0 && (x as u32) < w && (y as u32) < h {
                self.inner.draw_pixel(
                    (x, y),
                    BackendColor {
                        alpha: color.alpha * coverage as f64,
                        rgb: color.rgb,
                    },
                )?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stroke_width_is_uniform_in_every_direction() {
        for end in [(40, 0), (0, 40), (28, 28), (10, 37)] {
            let cov = stroke_coverage(&[(0, 0), end], 1.5);
            let area: f64 = cov.iter().map(|(_, c)| c).sum();
            let len = (end.0 as f64).hypot(end.1 as f64);
            // Area ≈ width × length + the round caps' area (π r²).
            let expected = 3.0 * len + std::f64::consts::PI * 1.5 * 1.5;
            assert!(
                (area - expected).abs() < 0.12 * expected,
                "{end:?}: {area} vs {expected}"
            );
        }
        let cov = stroke_coverage(&[(0, 0), (10, 0), (10, 10)], 1.0);
        let mut seen: Vec<_> = cov.iter().map(|(p, _)| *p).collect();
        seen.dedup();
        assert_eq!(seen.len(), cov.len(), "each pixel once");
        assert!(stroke_coverage(&[(3, 3)], 2.0).is_empty());
    }
}
