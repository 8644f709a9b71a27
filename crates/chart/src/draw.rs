//! The figure drawn on a plotters backend. Everything but the mesh is drawn
//! in pixels: data points are mapped through the panel's coordinates once
//! and clipped here, so lines beyond a fixed range never spill over the
//! axes, and markers keep their size whatever the data's units.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::element::BitMapElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use crate::ticks::{self, format_number};
use crate::{Axis, Chart, Colour, ColourBar, Error, Figure, LegendEntry, LegendPlace, Marker};
use crate::{Series, Stroke};

static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
// In SVG the same name asks viewers for DejaVu Sans first, whose metrics the
// layout was measured with, and any sans-serif after it.
const FAMILY: &str = "DejaVu Sans, sans-serif";

const TITLE_PX: u32 = 22;
const SUBTITLE_PX: u32 = 15;
const CAPTION_PX: u32 = 16;
const TICK_PX: u32 = 13;
const DESC_PX: u32 = 14;
const NOTE_PX: u32 = 12;
const LEGEND_PX: u32 = 14;

const X_LABEL_AREA: u32 = 44;
const Y_LABEL_AREA: u32 = 64;
const MARGIN_TOP: u32 = 8;
const MARGIN_BOTTOM: u32 = 4;
const MARGIN_LEFT: u32 = 6;
const MARGIN_RIGHT: u32 = 16;
const CAPTION_H: u32 = 32;
const BAR_W: u32 = 150;

/// Registers the embedded font with plotters once. The bitmap backend
/// draws with it; both backends measure text with it.
fn ensure_font() -> Result<(), Error> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(Error::Draw("the embedded font does not load".into()))
    }
}

fn rgb(c: Colour) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn font(px: u32) -> TextStyle<'static> {
    TextStyle::from((FAMILY, px as f64).into_font()).color(&BLACK)
}

fn de<E: std::fmt::Display>(e: E) -> Error {
    Error::Draw(e.to_string())
}

pub(crate) fn svg(fig: &Figure, size: (u32, u32)) -> Result<String, Error> {
    ensure_font()?;
    check_size(fig, size)?;
    let mut s = String::new();
    {
        let svg = SVGBackend::with_string(&mut s, size);
        let root = crate::crisp::Crisp::new(svg, FONT, false)
            .ok_or_else(|| Error::Draw("the embedded font does not load".into()))?
            .into_drawing_area();
        figure(&root, fig, false)?;
        root.present().map_err(de)?;
    }
    Ok(s)
}

pub(crate) fn png(fig: &Figure, size: (u32, u32)) -> Result<Vec<u8>, Error> {
    ensure_font()?;
    check_size(fig, size)?;
    let mut buf = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let bmp = BitMapBackend::with_buffer(&mut buf, size);
        let crisp = crate::crisp::Crisp::new(bmp, FONT, true)
            .ok_or_else(|| Error::Draw("the embedded font does not load".into()))?;
        let root = crisp.into_drawing_area();
        figure(&root, fig, true)?;
        root.present().map_err(de)?;
    }
    let img = image::RgbImage::from_raw(size.0, size.1, buf)
        .ok_or_else(|| Error::Encode("buffer size".into()))?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| Error::Encode(e.to_string()))?;
    Ok(out.into_inner())
}

fn check_size(fig: &Figure, (w, h): (u32, u32)) -> Result<(), Error> {
    let cols = fig.columns.max(1) as u32;
    let rows = (fig.panels.len() as u32).div_ceil(cols).max(1);
    let bar = if fig.colour_bar.is_some() { BAR_W } else { 0 };
    let min_w = cols * (Y_LABEL_AREA + MARGIN_LEFT + MARGIN_RIGHT + 40) + bar;
    let min_h = rows * (X_LABEL_AREA + MARGIN_TOP + MARGIN_BOTTOM + CAPTION_H + 40) + 60;
    if w < min_w || h < min_h || w > 20_000 || h > 20_000 {
        return Err(Error::TooSmall {
            width: w,
            height: h,
        });
    }
    Ok(())
}

fn text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    px: u32,
    at: (i32, i32),
    pos: Pos,
    colour: Colour,
) -> Result<(), Error> {
    let c = rgb(colour);
    let style = font(px).color(&c).pos(pos);
    area.draw_text(s, &style, at).map_err(de)
}

fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    px: u32,
) -> Result<(u32, u32), Error> {
    area.estimate_text_size(s, &font(px)).map_err(de)
}

fn figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    bitmap: bool,
) -> Result<(), Error> {
    root.fill(&WHITE).map_err(de)?;
    let (w, _) = root.dim_in_pixel();
    let mut rest = root.clone();
    if !fig.title.is_empty() {
        let h = 14 + TITLE_PX + 6 + (SUBTITLE_PX + 6) * fig.subtitle.len() as u32;
        let (t, r) = rest.split_vertically(h);
        text(
            &t,
            &fig.title,
            TITLE_PX,
            (w as i32 / 2, 10),
            Pos::new(HPos::Center, VPos::Top),
            Colour::BLACK,
        )?;
        for (k, line) in fig.subtitle.iter().enumerate() {
            let y = 10 + TITLE_PX as i32 + 8 + k as i32 * (SUBTITLE_PX as i32 + 6);
            text(
                &t,
                line,
                SUBTITLE_PX,
                (w as i32 / 2, y),
                Pos::new(HPos::Center, VPos::Top),
                Colour(40, 40, 40),
            )?;
        }
        rest = r;
    }
    if !fig.legend.is_empty() {
        let (l, r) = rest.split_vertically(34);
        legend_row(&l, &fig.legend)?;
        rest = r;
    }
    let main = if let Some(bar) = &fig.colour_bar {
        let (rw, _) = rest.dim_in_pixel();
        let (m, b) = rest.split_horizontally(rw.saturating_sub(BAR_W));
        colour_bar(&b, bar)?;
        m
    } else {
        rest
    };
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = main.split_evenly((rows, cols));
    for (c, a) in fig.panels.iter().zip(areas.iter()) {
        panel(a, c, bitmap)?;
    }
    Ok(())
}

/// A legend sample: a short line and/or a marker centred at `(x, y)`.
fn sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    e: &LegendEntry,
) -> Result<(), Error> {
    let c = rgb(e.colour);
    match e.stroke {
        Stroke::None => {}
        Stroke::Solid => area
            .draw(&PathElement::new(
                vec![(x - 14, y), (x + 14, y)],
                c.stroke_width(2),
            ))
            .map_err(de)?,
        Stroke::Dashed => {
            for (a, b) in [(x - 14, x - 6), (x - 3, x + 4), (x + 7, x + 14)] {
                area.draw(&PathElement::new(vec![(a, y), (b, y)], c.stroke_width(2)))
                    .map_err(de)?;
            }
        }
    }
    marker(area, (x, y), e.marker, e.colour)
}

fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    m: Marker,
    colour: Colour,
) -> Result<(), Error> {
    let c = rgb(colour);
    match m {
        Marker::None => Ok(()),
        Marker::Square => area
            .draw(&Rectangle::new(
                [(x - 3, y - 3), (x + 3, y + 3)],
                c.filled(),
            ))
            .map_err(de),
        Marker::Circle => area.draw(&Circle::new((x, y), 3, c.filled())).map_err(de),
        Marker::Ring => area
            .draw(&Circle::new((x, y), 4, c.stroke_width(2)))
            .map_err(de),
        Marker::Triangle => area
            .draw(&Polygon::new(
                vec![(x, y - 5), (x + 4, y + 3), (x - 4, y + 3)],
                c.filled(),
            ))
            .map_err(de),
        Marker::Cross => {
            area.draw(&PathElement::new(
                vec![(x - 4, y - 4), (x + 4, y + 4)],
                c.stroke_width(2),
            ))
            .map_err(de)?;
            area.draw(&PathElement::new(
                vec![(x - 4, y + 4), (x + 4, y - 4)],
                c.stroke_width(2),
            ))
            .map_err(de)
        }
    }
}

fn legend_row<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
) -> Result<(), Error> {
    let (w, h) = area.dim_in_pixel();
    let mut widths = Vec::new();
    for e in entries {
        widths.push(text_size(area, &e.name, LEGEND_PX)?.0 as i32 + 40 + 28);
    }
    let total: i32 = widths.iter().sum();
    let mut x = (w as i32 - total).max(0) / 2;
    let y = h as i32 / 2;
    for (e, wd) in entries.iter().zip(widths) {
        sample(area, (x + 16, y), e)?;
        text(
            area,
            &e.name,
            LEGEND_PX,
            (x + 36, y),
            Pos::new(HPos::Left, VPos::Center),
            Colour::BLACK,
        )?;
        x += wd;
    }
    Ok(())
}

fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    bar: &ColourBar,
) -> Result<(), Error> {
    let (_, h) = area.dim_in_pixel();
    let (x0, x1) = (16i32, 44i32);
    let (top, bottom) = (56i32, h as i32 - 40);
    if bottom - top < 40 || bar.colours.is_empty() {
        return Ok(());
    }
    // The title may be two words too wide for the strip: break at spaces.
    let mut lines: Vec<String> = Vec::new();
    for word in bar.title.split(' ') {
        match lines.last_mut() {
            Some(l) if text_size(area, &format!("{l} {word}"), DESC_PX)?.0 < BAR_W - 12 => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    for (k, l) in lines.iter().enumerate().take(2) {
        text(
            area,
            l,
            DESC_PX,
            (6, 12 + k as i32 * (DESC_PX as i32 + 4)),
            Pos::new(HPos::Left, VPos::Top),
            Colour::BLACK,
        )?;
    }
    let n = bar.colours.len() as i32;
    let span = bottom - top;
    for (k, c) in bar.colours.iter().enumerate() {
        let k = k as i32;
        let ya = bottom - span * k / n;
        let yb = bottom - span * (k + 1) / n;
        area.draw(&Rectangle::new([(x0, yb), (x1, ya)], rgb(*c).filled()))
            .map_err(de)?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(de)?;
    for (f, label) in &bar.ticks {
        if !(0.0..=1.0).contains(f) {
            continue;
        }
        let y = bottom - (f * span as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + 6, y)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)?;
        text(
            area,
            label,
            TICK_PX,
            (x1 + 9, y),
            Pos::new(HPos::Left, VPos::Center),
            Colour::BLACK,
        )?;
    }
    Ok(())
}

/// A linear coordinate whose ticks are exactly the ones given (plotters'
/// own numeric ranges choose their ticks and print them with `Debug`).
struct Coord {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Coord {
    fn of(r: &Resolved) -> Coord {
        Coord {
            lo: r.lo,
            hi: r.hi,
            ticks: r.ticks.clone(),
        }
    }
}

impl Ranged for Coord {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.lo) / (self.hi - self.lo);
        limit.0 + (f64::from(limit.1 - limit.0) * f).round() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// An axis in drawing space (log10 of the values on a log axis).
struct Resolved {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    log: bool,
}

impl Resolved {
    fn map(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    fn label(&self, t: f64) -> String {
        if self.log {
            format_number(10f64.powf(t))
        } else {
            format_number(t)
        }
    }
}

fn resolve(
    axis: &Axis,
    values: &[f64],
    panel: &str,
    name: &'static str,
) -> Result<Resolved, Error> {
    let bad = |lo, hi| Error::BadRange {
        panel: panel.to_string(),
        axis: name,
        lo,
        hi,
    };
    let map = |v: f64| if axis.log { v.log10() } else { v };
    let (lo, hi, auto_ticks) = match axis.range {
        Some((lo, hi)) => {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) || (axis.log && lo <= 0.0) {
                return Err(bad(lo, hi));
            }
            let (a, b) = (map(lo), map(hi));
            let t = if axis.log {
                ticks::log_ticks(a, b)
            } else {
                ticks::nice_ticks(a, b, axis.tick_count)
            };
            (a, b, t)
        }
        None => {
            let mapped: Vec<f64> = values.iter().map(|v| map(*v)).collect();
            let (mn, mx) = mapped
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            if !mn.is_finite() {
                (0.0, 1.0, ticks::nice_ticks(0.0, 1.0, axis.tick_count))
            } else if axis.log {
                let (a, b) = (mn.floor(), mx.ceil().max(mn.floor() + 1.0));
                (a, b, ticks::log_ticks(a, b))
            } else {
                let ((a, b), t) = ticks::nice_range(mn, mx, axis.tick_count);
                (a, b, t)
            }
        }
    };
    let ticks = match &axis.ticks {
        Some(t) => t
            .iter()
            .filter(|v| v.is_finite() && (!axis.log || **v > 0.0))
            .map(|v| map(*v))
            .filter(|v| *v >= lo - 1e-9 * (hi - lo) && *v <= hi + 1e-9 * (hi - lo))
            .collect(),
        None => auto_ticks,
    };
    Ok(Resolved {
        lo,
        hi,
        ticks,
        log: axis.log,
    })
}

/// Widens the range that has fewer units per pixel so both have the same,
/// about the range's centre, with fresh ticks if they were automatic.
fn equalise(r: &mut Resolved, axis: &Axis, units_per_px: f64, px: f64) {
    let want = units_per_px * px;
    let c = 0.5 * (r.lo + r.hi);
    r.lo = c - want / 2.0;
    r.hi = c + want / 2.0;
    if axis.ticks.is_none() {
        let step = ticks::nice_step(r.hi - r.lo, axis.tick_count);
        r.ticks = ticks::ticks_with_step(r.lo, r.hi, step);
    }
}

fn check_points(c: &Chart) -> Result<(), Error> {
    for s in &c.series {
        for (i, (x, y)) in s.points.iter().enumerate() {
            let reason = if !x.is_finite() || !y.is_finite() {
                Some("not a finite number")
            } else if (c.x.log && *x <= 0.0) || (c.y.log && *y <= 0.0) {
                Some("not above 0 on a log axis")
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(Error::BadPoint {
                    panel: c.title.clone(),
                    series: s.name.clone(),
                    index: i,
                    reason,
                });
            }
        }
    }
    if let Some(r) = &c.raster {
        if r.pixels.len() != r.width * r.height || r.width == 0 || r.height == 0 {
            return Err(Error::BadRaster {
                expected: r.width * r.height,
                found: r.pixels.len(),
            });
        }
    }
    Ok(())
}

/// Liang-Barsky: the part of segment a-b inside the box, if any.
fn clip(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some({
        (
            (a.0 + t0 * dx, a.1 + t0 * dy),
            (a.0 + t1 * dx, a.1 + t1 * dy),
        )
    })
}

/// Pixel runs of a polyline that lie inside the plot, split where it leaves.
fn visible_runs(pts: &[(f64, f64)], bx: (f64, f64, f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        match clip(w[0], w[1], bx) {
            Some((p, q)) => {
                if cur.last() != Some(&p) {
                    if cur.len() > 1 {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(p);
                }
                cur.push(q);
            }
            None => {
                if cur.len() > 1 {
                    runs.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        runs.push(cur);
    }
    runs
}

fn dashed(px: &[(i32, i32)]) -> Vec<Vec<(i32, i32)>> {
    const ON: f64 = 8.0;
    const OFF: f64 = 5.0;
    let mut out = Vec::new();
    let mut cur: Vec<(i32, i32)> = Vec::new();
    let (mut on, mut left) = (true, ON);
    for w in px.windows(2) {
        let (a, b) = (
            (f64::from(w[0].0), f64::from(w[0].1)),
            (f64::from(w[1].0), f64::from(w[1].1)),
        );
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let mut t = 0.0;
        while t < len {
            let step = left.min(len - t);
            let p = |s: f64| {
                let f = if len > 0.0 { s / len } else { 0.0 };
                (
                    (a.0 + f * (b.0 - a.0)).round() as i32,
                    (a.1 + f * (b.1 - a.1)).round() as i32,
                )
            };
            if on {
                if cur.is_empty() {
                    cur.push(p(t));
                }
                cur.push(p(t + step));
            }
            t += step;
            left -= step;
            if left <= 1e-9 {
                if on && cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
                on = !on;
                left = if on { ON } else { OFF };
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &Chart,
    bitmap: bool,
) -> Result<(), Error> {
    check_points(c)?;
    let body = if c.title.is_empty() {
        area.clone()
    } else {
        let (cap, body) = area.split_vertically(CAPTION_H);
        let (w, _) = cap.dim_in_pixel();
        text(
            &cap,
            &c.title,
            CAPTION_PX,
            ((w as i32 + Y_LABEL_AREA as i32) / 2, 11),
            Pos::new(HPos::Center, VPos::Top),
            Colour::BLACK,
        )?;
        body
    };
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for s in &c.series {
        for (x, y) in &s.points {
            xs.push(*x);
            ys.push(*y);
        }
    }
    for cell in &c.cells {
        xs.extend([cell.min.0, cell.max.0]);
        ys.extend([cell.min.1, cell.max.1]);
    }
    let mut rx = resolve(&c.x, &xs, &c.title, "x")?;
    let mut ry = resolve(&c.y, &ys, &c.title, "y")?;
    let (bw, bh) = body.dim_in_pixel();
    let pw = f64::from(
        bw.saturating_sub(Y_LABEL_AREA + MARGIN_LEFT + MARGIN_RIGHT)
            .max(1),
    );
    let ph = f64::from(
        bh.saturating_sub(X_LABEL_AREA + MARGIN_TOP + MARGIN_BOTTOM)
            .max(1),
    );
    if c.equal_aspect {
        let (ux, uy) = ((rx.hi - rx.lo) / pw, (ry.hi - ry.lo) / ph);
        if ux > uy {
            equalise(&mut ry, &c.y, ux, ph);
        } else {
            equalise(&mut rx, &c.x, uy, pw);
        }
    }
    let mut ch = ChartBuilder::on(&body)
        .margin_top(MARGIN_TOP)
        .margin_bottom(MARGIN_BOTTOM)
        .margin_left(MARGIN_LEFT)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(Coord::of(&rx), Coord::of(&ry))
        .map_err(de)?;
    let xfmt = |v: &f64| rx.label(*v);
    let yfmt = |v: &f64| ry.label(*v);
    ch.configure_mesh()
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(1))
        .label_style(font(TICK_PX))
        .axis_desc_style(font(DESC_PX))
        .x_desc(c.x.label())
        .y_desc(c.y.label())
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .draw()
        .map_err(de)?;
    let bx = (rx.lo, rx.hi, ry.lo, ry.hi);
    let to_px = |p: (f64, f64)| ch.backend_coord(&p);
    let root = area; // pixel drawing happens in `area`'s coordinates
    let (ox, oy) = {
        let (xr, yr) = area.get_pixel_range();
        (xr.start, yr.start)
    };
    let rel = |p: (i32, i32)| (p.0 - ox, p.1 - oy);

    if let Some(r) = &c.raster {
        let a = rel(to_px((rx.lo, ry.hi)));
        let b = rel(to_px((rx.hi, ry.lo)));
        let (w, h) = ((b.0 - a.0).max(1) as u32, (b.1 - a.1).max(1) as u32);
        if bitmap {
            let mut buf = Vec::with_capacity(w as usize * h as usize * 3);
            for j in 0..h as usize {
                let sy = (j * r.height / h as usize).min(r.height - 1);
                for i in 0..w as usize {
                    let sx = (i * r.width / w as usize).min(r.width - 1);
                    let p = r.pixels[sy * r.width + sx];
                    buf.extend([p.0, p.1, p.2]);
                }
            }
            let el =
                BitMapElement::<_, plotters::backend::RGBPixel>::with_owned_buffer(a, (w, h), buf)
                    .ok_or_else(|| Error::Draw("raster buffer".into()))?;
            root.draw(&el).map_err(de)?;
        } else {
            // Vectors have no pixels: runs of equal colour on a coarse grid.
            let cols = r.width.min(160);
            let rows = (r.height * cols / r.width).max(1);
            for j in 0..rows {
                let sy = j * r.height / rows;
                let y0 = a.1 + (j as i32 * h as i32) / rows as i32;
                let y1 = a.1 + ((j as i32 + 1) * h as i32) / rows as i32;
                let mut i = 0;
                while i < cols {
                    let p = r.pixels[sy * r.width + i * r.width / cols];
                    let mut k = i + 1;
                    while k < cols && r.pixels[sy * r.width + k * r.width / cols] == p {
                        k += 1;
                    }
                    let x0 = a.0 + (i as i32 * w as i32) / cols as i32;
                    let x1 = a.0 + (k as i32 * w as i32) / cols as i32;
                    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], rgb(p).filled()))
                        .map_err(de)?;
                    i = k;
                }
            }
        }
    }
    for cell in &c.cells {
        let (ax, bx_) = (rx.map(cell.min.0), rx.map(cell.max.0));
        let (ay, by) = (ry.map(cell.min.1), ry.map(cell.max.1));
        let (x0, x1) = (ax.min(bx_).max(rx.lo), ax.max(bx_).min(rx.hi));
        let (y0, y1) = (ay.min(by).max(ry.lo), ay.max(by).min(ry.hi));
        if x0 >= x1 || y0 >= y1 {
            continue;
        }
        let p = rel(to_px((x0, y1)));
        let q = rel(to_px((x1, y0)));
        root.draw(&Rectangle::new([p, q], rgb(cell.colour).filled()))
            .map_err(de)?;
    }
    if c.raster.is_some() || !c.cells.is_empty() {
        let p = rel(to_px((rx.lo, ry.hi)));
        let q = rel(to_px((rx.hi, ry.lo)));
        root.draw(&Rectangle::new([p, q], BLACK.stroke_width(1)))
            .map_err(de)?;
    }
    for s in &c.series {
        series(root, s, &rx, &ry, bx, &to_px, &rel)?;
    }
    for l in &c.labels {
        let p = (rx.map(l.at.0), ry.map(l.at.1));
        if !(p.0 >= rx.lo && p.0 <= rx.hi && p.1 >= ry.lo && p.1 <= ry.hi) {
            continue;
        }
        let at = rel(to_px(p));
        let (tw, th) = text_size(root, &l.text, NOTE_PX)?;
        let (hw, hh) = (tw as i32 / 2 + 3, th as i32 / 2 + 2);
        root.draw(&Rectangle::new(
            [(at.0 - hw, at.1 - hh), (at.0 + hw, at.1 + hh)],
            WHITE.mix(0.9).filled(),
        ))
        .map_err(de)?;
        text(
            root,
            &l.text,
            NOTE_PX,
            at,
            Pos::new(HPos::Center, VPos::Center),
            l.colour,
        )?;
    }
    if !c.notes.is_empty() {
        let at = rel(to_px((rx.lo, ry.hi)));
        let mut wmax = 0;
        for n in &c.notes {
            wmax = wmax.max(text_size(root, n, NOTE_PX)?.0 as i32);
        }
        let lh = NOTE_PX as i32 + 4;
        root.draw(&Rectangle::new(
            [
                (at.0 + 3, at.1 + 3),
                (at.0 + wmax + 11, at.1 + 7 + lh * c.notes.len() as i32),
            ],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(de)?;
        for (k, n) in c.notes.iter().enumerate() {
            text(
                root,
                n,
                NOTE_PX,
                (at.0 + 7, at.1 + 6 + lh * k as i32),
                Pos::new(HPos::Left, VPos::Top),
                Colour(30, 30, 30),
            )?;
        }
    }
    if let Some(place) = c.legend {
        let entries: Vec<LegendEntry> = c
            .series
            .iter()
            .filter(|s| !s.name.is_empty())
            .map(LegendEntry::from)
            .collect();
        if !entries.is_empty() {
            let mut wmax = 0;
            for e in &entries {
                wmax = wmax.max(text_size(root, &e.name, LEGEND_PX)?.0 as i32);
            }
            let lh = LEGEND_PX as i32 + 8;
            let bw = wmax + 52;
            let bh = lh * entries.len() as i32 + 8;
            let tl = rel(to_px((rx.lo, ry.hi)));
            let br = rel(to_px((rx.hi, ry.lo)));
            let (x, y) = match place {
                LegendPlace::UpperRight => (br.0 - bw - 8, tl.1 + 8),
                LegendPlace::UpperLeft => (tl.0 + 8, tl.1 + 8),
                LegendPlace::LowerRight => (br.0 - bw - 8, br.1 - bh - 8),
            };
            root.draw(&Rectangle::new(
                [(x, y), (x + bw, y + bh)],
                WHITE.mix(0.9).filled(),
            ))
            .map_err(de)?;
            root.draw(&Rectangle::new(
                [(x, y), (x + bw, y + bh)],
                RGBColor(160, 160, 160).stroke_width(1),
            ))
            .map_err(de)?;
            for (k, e) in entries.iter().enumerate() {
                let yy = y + 4 + lh * k as i32 + lh / 2;
                sample(root, (x + 20, yy), e)?;
                text(
                    root,
                    &e.name,
                    LEGEND_PX,
                    (x + 40, yy),
                    Pos::new(HPos::Left, VPos::Center),
                    Colour::BLACK,
                )?;
            }
        }
    }
    Ok(())
}

fn series<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Series,
    rx: &Resolved,
    ry: &Resolved,
    bx: (f64, f64, f64, f64),
    to_px: &dyn Fn((f64, f64)) -> (i32, i32),
    rel: &dyn Fn((i32, i32)) -> (i32, i32),
) -> Result<(), Error> {
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .map(|(x, y)| (rx.map(*x), ry.map(*y)))
        .collect();
    let style = rgb(s.colour).stroke_width(s.width);
    if s.stroke != Stroke::None {
        for run in visible_runs(&pts, bx) {
            let px: Vec<(i32, i32)> = run.iter().map(|p| rel(to_px(*p))).collect();
            if s.stroke == Stroke::Dashed {
                for d in dashed(&px) {
                    area.draw(&PathElement::new(d, style)).map_err(de)?;
                }
            } else {
                area.draw(&PathElement::new(px, style)).map_err(de)?;
            }
        }
    }
    if s.marker != Marker::None {
        for p in &pts {
            if p.0 >= bx.0 && p.0 <= bx.1 && p.1 >= bx.2 && p.1 <= bx.3 {
                marker(area, rel(to_px(*p)), s.marker, s.colour)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_the_inside() {
        let b = (0.0, 10.0, 0.0, 10.0);
        assert_eq!(
            clip((-5.0, 5.0), (5.0, 5.0), b),
            Some(((0.0, 5.0), (5.0, 5.0)))
        );
        assert_eq!(clip((-5.0, -5.0), (-1.0, 20.0), b), None);
        let runs = visible_runs(&[(1.0, 1.0), (5.0, 20.0), (9.0, 1.0)], b);
        assert_eq!(runs.len(), 2);
    }

    #[test]
    fn dashes_alternate() {
        let d = dashed(&[(0, 0), (100, 0)]);
        assert!(d.len() >= 7 && d.len() <= 8, "{}", d.len());
        assert_eq!(d[0][0], (0, 0));
        assert_eq!(d[1][0], (13, 0));
    }
}
