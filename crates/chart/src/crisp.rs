//! A backend wrapper that measures text with the embedded font, and for
//! bitmaps also draws it.
//!
//! plotters 0.3.7 draws ab_glyph text by whole pixels and drops each
//! glyph's left bearing, so letters wobble (`rad pict`). This wrapper hands
//! every shape to plotters' `BitMapBackend` and draws text itself: glyphs
//! placed at their fractional advance with kerning, coverage blended, the
//! em size the SVG backend writes (`size / 1.24`), so a PNG and an SVG of
//! one chart set the same text in the same place. Around the SVG backend it
//! only measures (text stays `<text>`), so legend and label boxes fit the
//! text a viewer sets in DejaVu Sans.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

pub(crate) struct Crisp<B> {
    inner: B,
    font: FontRef<'static>,
    /// Set text here (bitmaps) rather than hand it to the inner backend.
    set_text: bool,
}

impl<B: DrawingBackend> Crisp<B> {
    /// `set_text`: draw text here (for a bitmap backend).
    pub(crate) fn new(inner: B, bytes: &'static [u8], set_text: bool) -> Option<Crisp<B>> {
        Some(Crisp {
            inner,
            font: FontRef::try_from_slice(bytes).ok()?,
            set_text,
        })
    }

    fn scale(&self, size: f64) -> PxScale {
        let em = (size / 1.24) as f32;
        let upm = self.font.units_per_em().unwrap_or(2048.0);
        PxScale::from(em * self.font.height_unscaled() / upm)
    }

    /// Width, ascent and descent (below the baseline, positive) in pixels.
    fn measure(&self, text: &str, size: f64) -> (f32, f32, f32) {
        let f = self.font.as_scaled(self.scale(size));
        let mut w = 0.0;
        let mut prev = None;
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                w += f.kern(p, id);
            }
            w += f.h_advance(id);
            prev = Some(id);
        }
        (w, f.ascent(), -f.descent())
    }
}

impl<B: DrawingBackend> DrawingBackend for Crisp<B> {
    type ErrorType = B::ErrorType;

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
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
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

    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let (w, a, d) = self.measure(text, style.size());
        Ok((w.ceil() as u32, (a + d).ceil() as u32))
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.set_text {
            return self.inner.draw_text(text, style, pos);
        }
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let (w, ascent, descent) = self.measure(text, style.size());
        // The anchor in the unrotated text box, baseline at y = 0.
        let ax = match style.anchor().h_pos {
            HPos::Left => 0.0,
            HPos::Center => w / 2.0,
            HPos::Right => w,
        };
        let ay = match style.anchor().v_pos {
            VPos::Top => -ascent,
            VPos::Center => (descent - ascent) / 2.0,
            VPos::Bottom => descent,
        };
        let scale = self.scale(style.size());
        let f = self.font.as_scaled(scale);
        let trans = style.transform();
        let mut caret = 0.0f32;
        let mut prev = None;
        let mut pixels: Vec<(i32, i32, f32)> = Vec::new();
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                caret += f.kern(p, id);
            }
            prev = Some(id);
            let glyph = id.with_scale_and_position(scale, ab_glyph::point(caret - ax, -ay));
            caret += f.h_advance(id);
            let Some(o) = self.font.outline_glyph(glyph) else {
                continue;
            };
            let b = o.px_bounds();
            o.draw(|x, y, cov| {
                if cov > 0.0 {
                    pixels.push((b.min.x as i32 + x as i32, b.min.y as i32 + y as i32, cov));
                }
            });
        }
        // Pixels are relative to the anchor; rotation turns about it.
        for (x, y, cov) in pixels {
            let (x, y) = trans.transform(x, y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            self.inner.draw_pixel(
                (x, y),
                BackendColor {
                    alpha: colour.alpha * f64::from(cov.min(1.0)),
                    rgb: colour.rgb,
                },
            )?;
        }
        Ok(())
    }
}
