//! falsecolor: illuminance read off as colour and as isolux lines.
//!
//! Two inputs: an irradiance picture (Radiance HDR made with `-i`), or a
//! sensor grid (`x y z lux` per line, radtrace's `--lux` output beside its
//! points). Three outputs, all through the `chart` crate so that every
//! picture has a legend with lux values and a unit:
//!
//! * [`picture_figure`]: the picture in false colour with a colour bar, as
//!   Radiance's `falsecolor` makes it (`-s` scale maximum, `-n` divisions,
//!   `-l` label, `-log` decades, `-pal` palette, `-cp` bands: [`Scale`]);
//! * [`plan_figure`]: a sensor grid as a plan of false-colour cells in
//!   metres, each cell printed with its value when there is room;
//! * [`isolux_figure`] and [`geojson`]: isolux lines ([`contour`], marching
//!   squares with the saddle cases decided by the cell centre) as vectors,
//!   labelled in lux, over the plan of the sensors; SVG to print at any
//!   scale, GeoJSON for GIS tools.
//!
//! ```
//! use falsecolor::{contour, grid, isolux_figure, geojson, Scale};
//!
//! // A 5 x 5 grid, brighter towards +x.
//! let mut text = String::new();
//! for j in 0..5 {
//!     for i in 0..5 {
//!         text.push_str(&format!("{i} {j} 0.85 {}\n", 100 * (i + 1) + 10 * j));
//!     }
//! }
//! let g = grid::parse(&text, "grid.txt")?;
//! let levels = contour::round_levels(&g, 4);
//! assert_eq!(levels, vec![200.0, 300.0, 400.0, 500.0]);
//! let lines = contour::contours(&g, &levels);
//! let json = geojson(&lines);
//! assert!(json.contains("\"lux\":300"));
//! let fig = isolux_figure(&g, &lines, &Scale::new(600.0), "Office", "lux");
//! let svg = fig.svg((800, 700))?;
//! assert!(svg.contains("300 lx"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod contour;
pub mod grid;
pub mod picture;
pub mod scale;

use std::fmt;

use chart::{Axis, Cell, Chart, Colour, ColourBar, Figure, Label, Marker, Raster, Series};

pub use contour::Contour;
pub use grid::Grid;
pub use picture::LuxPicture;
pub use scale::{Palette, Scale};

/// Why an input cannot be read or drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// Bad input at `file:line:col` (line 0: the file as a whole).
    Parse {
        /// The input's name.
        file: String,
        /// 1-based line, or 0.
        line: usize,
        /// 1-based column, or 0.
        col: usize,
        /// What was expected and found.
        message: String,
    },
    /// The chart could not be drawn.
    Chart(chart::Error),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Parse {
                file,
                line: 0,
                message,
                ..
            } => write!(f, "{file}: {message}"),
            Error::Parse {
                file,
                line,
                col,
                message,
            } => write!(f, "{file}:{line}:{col}: {message}"),
            Error::Chart(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<chart::Error> for Error {
    fn from(e: chart::Error) -> Self {
        Error::Chart(e)
    }
}

fn bar(scale: &Scale, label: &str) -> ColourBar {
    ColourBar {
        title: if scale.decades > 0.0 {
            format!("{label}, log scale")
        } else {
            label.to_string()
        },
        colours: scale.bar_colours(),
        ticks: scale.legend_ticks(),
    }
}

/// `illuminance (lux)` for the label `lux`, the label itself otherwise
/// (falsecolor's `-l` names the unit).
pub fn quantity(label: &str) -> String {
    match label.to_ascii_lowercase().as_str() {
        "lux" | "lx" => format!("illuminance ({label})"),
        "cd/m2" | "cd/m²" => format!("luminance ({label})"),
        _ => label.to_string(),
    }
}

/// A sensor grid as a false-colour plan: one cell per sensor, a colour bar
/// in `label` units; each cell's value printed in it when cells are large
/// enough to hold the text (up to 400 sensors).
pub fn plan_figure(grid: &Grid, scale: &Scale, title: &str, label: &str) -> Figure {
    plan_figure_noting(grid, scale, title, label, 0)
}

/// [`plan_figure`], saying in the subtitle that `dark` sensors that saw
/// no light were left out (see [`Grid::drop_dark`]).
pub fn plan_figure_noting(
    grid: &Grid,
    scale: &Scale,
    title: &str,
    label: &str,
    dark: usize,
) -> Figure {
    let mut c = Chart::new("").x(Axis::new("x", "m")).y(Axis::new("y", "m"));
    c.equal_aspect = true;
    let print = grid.values.iter().flatten().count() <= 400;
    for j in 0..grid.ys.len() {
        for i in 0..grid.xs.len() {
            let Some(v) = grid.at(i, j) else { continue };
            let (min, max) = grid.cell_bounds(i, j);
            let colour = scale.colour(v);
            c.cells.push(Cell { min, max, colour });
            if print {
                c.labels.push(Label {
                    at: (grid.xs[i], grid.ys[j]),
                    text: chart::ticks::format_number(v.round()),
                    colour: Colour::BLACK,
                });
            }
        }
    }
    let (lo, mean, hi) = stats(grid);
    let mut f = Figure::new(title);
    f.subtitle.push(format!(
        "{} sensors at z {} m: min {} / mean {} / max {} {label}, uniformity min/mean {:.2}",
        grid.values.iter().flatten().count(),
        z_text(grid),
        chart::ticks::format_number(lo.round()),
        chart::ticks::format_number(mean.round()),
        chart::ticks::format_number(hi.round()),
        if mean > 0.0 { lo / mean } else { 0.0 },
    ));
    if dark > 0 {
        f.subtitle[0].push_str(&dark_note(dark));
    }
    f.panels.push(c);
    f.colour_bar = Some(bar(scale, &quantity(label)));
    f
}

fn dark_note(dark: usize) -> String {
    format!("; {dark} dark sensors (0 lux, inside geometry) left out")
}

fn z_text(g: &Grid) -> String {
    let (a, b) = g.z_range;
    if (b - a).abs() < 1e-9 {
        chart::ticks::format_number(a)
    } else {
        format!(
            "{} to {}",
            chart::ticks::format_number(a),
            chart::ticks::format_number(b)
        )
    }
}

fn stats(g: &Grid) -> (f64, f64, f64) {
    let (mut lo, mut hi, mut s, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize);
    for v in g.present() {
        lo = lo.min(v);
        hi = hi.max(v);
        s += v;
        n += 1;
    }
    if n == 0 {
        (0.0, 0.0, 0.0)
    } else {
        (lo, s / n as f64, hi)
    }
}

/// A picture in false colour with its colour bar. Axes count pixels (a
/// picture has no plan coordinates).
pub fn picture_figure(p: &LuxPicture, scale: &Scale, title: &str, label: &str) -> Figure {
    let mut c = Chart::new("")
        .x(Axis::new("image x", "pixel").range(0.0, p.width as f64))
        .y(Axis::new("image y", "pixel").range(0.0, p.height as f64));
    c.equal_aspect = true;
    c.raster = Some(Raster {
        width: p.width,
        height: p.height,
        pixels: p.values.iter().map(|v| scale.colour(*v)).collect(),
    });
    let (lo, hi) = p
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let mut f = Figure::new(title);
    f.subtitle.push(format!(
        "{} x {} pixels: min {} / max {} {label}",
        p.width,
        p.height,
        chart::ticks::format_number(lo),
        chart::ticks::format_number(hi)
    ));
    f.panels.push(c);
    f.colour_bar = Some(bar(scale, &quantity(label)));
    f
}

/// Isolux lines over the plan of a sensor grid: sensors as grey dots, each
/// line in its level's colour on `scale` and labelled `N lx` half way
/// along, a colour bar with the levels drawn.
pub fn isolux_figure(
    grid: &Grid,
    contours: &[Contour],
    scale: &Scale,
    title: &str,
    label: &str,
) -> Figure {
    isolux_figure_noting(grid, contours, scale, title, label, 0)
}

/// [`isolux_figure`], saying that `dark` sensors were left out.
pub fn isolux_figure_noting(
    grid: &Grid,
    contours: &[Contour],
    scale: &Scale,
    title: &str,
    label: &str,
    dark: usize,
) -> Figure {
    let mut c = Chart::new("").x(Axis::new("x", "m")).y(Axis::new("y", "m"));
    c.equal_aspect = true;
    let mut sensors = Vec::new();
    for j in 0..grid.ys.len() {
        for i in 0..grid.xs.len() {
            if grid.at(i, j).is_some() {
                sensors.push((grid.xs[i], grid.ys[j]));
            }
        }
    }
    // The plan's outline: the sensors' cells.
    let (x0, y0) = grid.cell_bounds(0, 0).0;
    let (x1, y1) = grid.cell_bounds(grid.xs.len() - 1, grid.ys.len() - 1).1;
    c.series.push(
        Series::line("", vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)])
            .colour(Colour::BLACK)
            .width(1),
    );
    c.series.push(
        Series::points("", sensors)
            .colour(Colour(170, 170, 170))
            .marker(Marker::Circle),
    );
    let unit = if label.eq_ignore_ascii_case("lux") {
        "lx"
    } else {
        label
    };
    let min_len = 0.05 * ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    for ct in contours {
        // Dark enough to read on white: the palette colour, darkened.
        let Colour(r, g, b) = scale.colour(ct.level);
        let colour = Colour(
            (f64::from(r) * 0.8) as u8,
            (f64::from(g) * 0.8) as u8,
            (f64::from(b) * 0.8) as u8,
        );
        for line in &ct.lines {
            c.series.push(
                Series::line("", line.points.clone())
                    .colour(colour)
                    .width(2),
            );
            if line.length() >= min_len || line.closed {
                let (at, _) = line.midpoint();
                c.labels.push(Label {
                    at,
                    text: format!("{} {unit}", chart::ticks::format_number(ct.level)),
                    colour: Colour::BLACK,
                });
            }
        }
    }
    let (lo, mean, hi) = stats(grid);
    let mut f = Figure::new(title);
    f.subtitle.push(format!(
        "isolux lines of {} sensors at z {} m: min {} / mean {} / max {} {label}",
        sensors_count(grid),
        z_text(grid),
        chart::ticks::format_number(lo.round()),
        chart::ticks::format_number(mean.round()),
        chart::ticks::format_number(hi.round()),
    ));
    if dark > 0 {
        f.subtitle[0].push_str(&dark_note(dark));
    }
    f.legend = vec![
        chart::LegendEntry {
            name: format!("isolux line, labelled in {unit}"),
            colour: Colour(60, 60, 60),
            stroke: chart::Stroke::Solid,
            marker: Marker::None,
        },
        chart::LegendEntry {
            name: "sensor".into(),
            colour: Colour(170, 170, 170),
            stroke: chart::Stroke::None,
            marker: Marker::Circle,
        },
    ];
    f.panels.push(c);
    let mut b = bar(scale, &quantity(label));
    b.ticks = contours
        .iter()
        .map(|c| {
            (
                scale.fraction(c.level),
                chart::ticks::format_number(c.level),
            )
        })
        .collect();
    f.colour_bar = Some(b);
    f
}

fn sensors_count(g: &Grid) -> usize {
    g.values.iter().flatten().count()
}

fn num(v: f64) -> String {
    // Rust prints the shortest text that reads back to the same f64.
    let s = format!("{v}");
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// The contours as a GeoJSON FeatureCollection (RFC 7946): one LineString
/// Feature per polyline with properties `lux` (its level) and `closed`.
/// Coordinates are the model's plan metres, not longitude and latitude: a
/// GIS user places them with the building's own reference. Format:
/// `docs/formats/isolux-geojson.md`.
pub fn geojson(contours: &[Contour]) -> String {
    let mut s = String::from(
        "{\"type\":\"FeatureCollection\",\"units\":\"m\",\"quantity\":\"illuminance (lux)\",\"features\":[",
    );
    let mut first = true;
    for c in contours {
        for l in &c.lines {
            if !first {
                s.push(',');
            }
            first = false;
            s.push_str(&format!(
                "\n{{\"type\":\"Feature\",\"properties\":{{\"lux\":{},\"closed\":{}}},\"geometry\":{{\"type\":\"LineString\",\"coordinates\":[",
                num(c.level),
                l.closed
            ));
            for (k, (x, y)) in l.points.iter().enumerate() {
                if k > 0 {
                    s.push(',');
                }
                s.push_str(&format!("[{},{}]", num(*x), num(*y)));
            }
            s.push_str("]}}");
        }
    }
    s.push_str("\n]}\n");
    s
}

/// A figure size whose plot area has the plan's proportions: `width`
/// pixels across (colour bar included), the height to match, within
/// reason for very long or tall plans.
pub fn plan_size(grid: &Grid, width: u32) -> (u32, u32) {
    let (a, _) = grid.cell_bounds(0, 0);
    let (_, b) = grid.cell_bounds(grid.xs.len() - 1, grid.ys.len() - 1);
    size_for((b.0 - a.0).abs(), (b.1 - a.1).abs(), width)
}

/// [`plan_size`] with room for the isolux figure's legend row.
pub fn isolux_size(grid: &Grid, width: u32) -> (u32, u32) {
    let (w, h) = plan_size(grid, width);
    (w, h + 34)
}

/// A figure size for a picture, `width` pixels across.
pub fn picture_size(p: &LuxPicture, width: u32) -> (u32, u32) {
    size_for(p.width as f64, p.height as f64, width)
}

fn size_for(dx: f64, dy: f64, width: u32) -> (u32, u32) {
    let width = width.clamp(500, 8000);
    // chart's layout: 150 px colour bar, 64 + 22 px of axis and margins
    // across; title, subtitle, axis labels and margins down.
    let pw = f64::from(width - 150 - 86);
    let ph = if dx > 0.0 { pw * dy / dx } else { pw };
    let ph = ph.clamp(pw * 0.25, pw * 2.0);
    (width, (ph + 56.0 + 64.0).round() as u32)
}

/// An SVG with `<desc>` naming the command that made it, right after the
/// root element opens (an SVG's answer to the `# command` first line).
pub fn with_provenance(svg: &str, command: &str) -> String {
    let esc = command
        .replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;");
    match svg
        .find("<svg")
        .and_then(|i| svg[i..].find('>').map(|k| i + k + 1))
    {
        Some(end) => format!("{}\n<desc>{esc}</desc>{}", &svg[..end], &svg[end..]),
        None => svg.to_string(),
    }
}
