//! chart: one plotting path for every chart the toolchain draws.
//!
//! genrad's monthly validation panels, the false-colour plans and isolux
//! maps of `radfalse` and `isolux`, and the error-against-time curves of the
//! benchmarks all go through this crate, so they share one look and one
//! rule: **a reader can take a number off any picture**. Every axis has a
//! title with its unit and round tick values, every series is named in a
//! legend, every colour scale has a bar with values and a unit.
//!
//! The drawing is `plotters`: its SVG backend for vectors (text stays text,
//! lines stay lines, so a chart prints cleanly at any scale), its bitmap
//! backend for PNG with DejaVu Sans compiled into the crate (no system font
//! or fontconfig is needed, and a PNG looks the same on every machine).
//!
//! The API is data, not drawing calls: a [`Chart`] is one panel (axes,
//! [`Series`], notes, text labels, filled cells, an optional raster); a
//! [`Figure`] lays panels out on a grid under a title, with an optional
//! shared legend and a [`ColourBar`]. Either renders to SVG text or PNG
//! bytes; [`Format::from_path`] picks by the file name (`.svg`, else PNG).
//!
//! ```
//! use chart::{Axis, Chart, Colour, Format, Marker, Series};
//!
//! let radpict = vec![(2.0, 9.0), (8.0, 4.1), (30.0, 1.9), (120.0, 0.8)];
//! let rpict = vec![(3.0, 12.0), (15.0, 5.0), (60.0, 2.6), (240.0, 1.1)];
//! let c = Chart::new("Block RMS error against CPU time")
//!     .x(Axis::new("CPU time", "s").log())
//!     .y(Axis::new("block RMS error", "%").log())
//!     .series(Series::line("radpict", radpict).colour(Colour::BLUE).marker(Marker::Circle))
//!     .series(Series::line("rpict", rpict).colour(Colour::ORANGE).marker(Marker::Square))
//!     .legend(true);
//! let svg = c.svg((800, 500))?;
//! assert!(svg.contains("CPU time (s)") && svg.contains("rpict"));
//! let png = c.render(Format::from_path("speed.png".as_ref()), (800, 500))?;
//! assert!(png.starts_with(b"\x89PNG"));
//! # Ok::<(), chart::Error>(())
//! ```

#![warn(missing_docs)]

mod crisp;
mod draw;
pub mod ticks;

use std::fmt;
use std::path::Path;

/// An sRGB colour, 8 bits a channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Colour {
    /// Black.
    pub const BLACK: Colour = Colour(0, 0, 0);
    /// Mid grey, for reference lines and sensor dots.
    pub const GREY: Colour = Colour(120, 120, 120);
    /// White.
    pub const WHITE: Colour = Colour(255, 255, 255);
    // Okabe and Ito's colour-blind-safe set: series stay apart for every reader.
    /// Orange (Okabe-Ito).
    pub const ORANGE: Colour = Colour(230, 159, 0);
    /// Sky blue (Okabe-Ito).
    pub const SKY: Colour = Colour(86, 180, 233);
    /// Bluish green (Okabe-Ito).
    pub const GREEN: Colour = Colour(0, 158, 115);
    /// Blue (Okabe-Ito).
    pub const BLUE: Colour = Colour(0, 114, 178);
    /// Vermillion (Okabe-Ito).
    pub const VERMILLION: Colour = Colour(213, 94, 0);
    /// Reddish purple (Okabe-Ito).
    pub const PURPLE: Colour = Colour(204, 121, 167);
    /// Yellow (Okabe-Ito).
    pub const YELLOW: Colour = Colour(240, 228, 66);
}

/// The mark drawn at each point of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// No mark.
    None,
    /// A filled square.
    Square,
    /// A filled circle.
    Circle,
    /// A hollow circle.
    Ring,
    /// A filled upward triangle.
    Triangle,
    /// A diagonal cross.
    Cross,
}

/// How the points of a series are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// Not joined: markers only.
    None,
    /// A solid line.
    Solid,
    /// A dashed line.
    Dashed,
}

/// A named sequence of points (in the axes' units) drawn one way.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The name shown in the legend; empty keeps the series out of it.
    pub name: String,
    /// The points, in order.
    pub points: Vec<(f64, f64)>,
    /// Line and marker colour.
    pub colour: Colour,
    /// How points are joined.
    pub stroke: Stroke,
    /// The mark at each point.
    pub marker: Marker,
    /// Line width in pixels (SVG user units).
    pub width: u32,
}

impl Series {
    /// A solid line without markers.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            colour: Colour::BLUE,
            stroke: Stroke::Solid,
            marker: Marker::None,
            width: 2,
        }
    }

    /// Markers only (measured data).
    pub fn points(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            stroke: Stroke::None,
            marker: Marker::Square,
            ..Series::line(name, points)
        }
    }

    /// Sets the colour.
    pub fn colour(mut self, c: Colour) -> Series {
        self.colour = c;
        self
    }

    /// Sets the marker.
    pub fn marker(mut self, m: Marker) -> Series {
        self.marker = m;
        self
    }

    /// Sets the stroke.
    pub fn stroke(mut self, s: Stroke) -> Series {
        self.stroke = s;
        self
    }

    /// Sets the line width in pixels.
    pub fn width(mut self, w: u32) -> Series {
        self.width = w.max(1);
        self
    }
}

/// One axis: its title and unit (printed as `title (unit)`), its range,
/// linear or log10, and its ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What is measured, e.g. `irradiance`.
    pub title: String,
    /// Its unit, e.g. `W/m²`; empty for a pure number.
    pub unit: String,
    /// The range shown; `None` fits the data and ends on round ticks.
    pub range: Option<(f64, f64)>,
    /// A log10 scale (values must be > 0).
    pub log: bool,
    /// Tick values; `None` chooses round ones.
    pub ticks: Option<Vec<f64>>,
    /// About how many ticks to choose when `ticks` is `None`.
    pub tick_count: usize,
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn new(title: impl Into<String>, unit: impl Into<String>) -> Axis {
        Axis {
            title: title.into(),
            unit: unit.into(),
            range: None,
            log: false,
            ticks: None,
            tick_count: 6,
        }
    }

    /// Fixes the range.
    pub fn range(mut self, lo: f64, hi: f64) -> Axis {
        self.range = Some((lo, hi));
        self
    }

    /// A log10 scale.
    pub fn log(mut self) -> Axis {
        self.log = true;
        self
    }

    /// Fixes the tick values.
    pub fn ticks(mut self, t: Vec<f64>) -> Axis {
        self.ticks = Some(t);
        self
    }

    /// About how many ticks to choose.
    pub fn tick_count(mut self, n: usize) -> Axis {
        self.tick_count = n.max(2);
        self
    }

    /// The axis title as printed: `title (unit)`.
    pub fn label(&self) -> String {
        if self.unit.is_empty() {
            self.title.clone()
        } else {
            format!("{} ({})", self.title, self.unit)
        }
    }
}

/// Where a panel's own legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPlace {
    /// Inside the plot, top right.
    UpperRight,
    /// Inside the plot, top left.
    UpperLeft,
    /// Inside the plot, bottom right.
    LowerRight,
}

/// Text placed at a point in data coordinates, centred on it over a white
/// box so that it reads over lines (isolux labels).
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// Where, in the axes' units.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Its colour.
    pub colour: Colour,
}

/// A filled rectangle in data coordinates (a false-colour cell).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// One corner.
    pub min: (f64, f64),
    /// The opposite corner.
    pub max: (f64, f64),
    /// Its fill.
    pub colour: Colour,
}

/// An image stretched over the plot area (PNG output only): `width` x
/// `height` pixels, rows from the top, covering the axes' full ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// `width * height` colours, row by row from the top.
    pub pixels: Vec<Colour>,
}

/// One panel: axes, series, and what else is drawn in its plot area.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// The panel's caption (a month name, a room).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Lines and points, drawn in order.
    pub series: Vec<Series>,
    /// Lines of text in the plot's top-left corner (statistics).
    pub notes: Vec<String>,
    /// Text at data points.
    pub labels: Vec<Label>,
    /// Filled rectangles, drawn under the series.
    pub cells: Vec<Cell>,
    /// An image under everything else (PNG only).
    pub raster: Option<Raster>,
    /// The panel's own legend, if any.
    pub legend: Option<LegendPlace>,
    /// One unit is as long across as up (plans in metres).
    pub equal_aspect: bool,
}

impl Chart {
    /// An empty panel with linear axes named `x` and `y`.
    pub fn new(title: impl Into<String>) -> Chart {
        Chart {
            title: title.into(),
            x: Axis::new("x", ""),
            y: Axis::new("y", ""),
            series: Vec::new(),
            notes: Vec::new(),
            labels: Vec::new(),
            cells: Vec::new(),
            raster: None,
            legend: None,
            equal_aspect: false,
        }
    }

    /// Sets the horizontal axis.
    pub fn x(mut self, a: Axis) -> Chart {
        self.x = a;
        self
    }

    /// Sets the vertical axis.
    pub fn y(mut self, a: Axis) -> Chart {
        self.y = a;
        self
    }

    /// Adds a series.
    pub fn series(mut self, s: Series) -> Chart {
        self.series.push(s);
        self
    }

    /// Adds a line of text in the top-left corner.
    pub fn note(mut self, s: impl Into<String>) -> Chart {
        self.notes.push(s.into());
        self
    }

    /// Shows the panel's legend (top right) or not.
    pub fn legend(mut self, on: bool) -> Chart {
        self.legend = on.then_some(LegendPlace::UpperRight);
        self
    }

    /// This panel alone as a figure (its title becomes the figure's).
    pub fn into_figure(self) -> Figure {
        Figure {
            title: String::new(),
            subtitle: Vec::new(),
            panels: vec![self],
            columns: 1,
            legend: Vec::new(),
            colour_bar: None,
        }
    }

    /// SVG text of this panel alone, `size` pixels (SVG user units).
    pub fn svg(&self, size: (u32, u32)) -> Result<String, Error> {
        self.clone().into_figure().svg(size)
    }

    /// PNG bytes of this panel alone.
    pub fn png(&self, size: (u32, u32)) -> Result<Vec<u8>, Error> {
        self.clone().into_figure().png(size)
    }

    /// SVG or PNG bytes.
    pub fn render(&self, format: Format, size: (u32, u32)) -> Result<Vec<u8>, Error> {
        self.clone().into_figure().render(format, size)
    }
}

/// A legend entry drawn in a figure's shared legend.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// The text.
    pub name: String,
    /// Sample colour.
    pub colour: Colour,
    /// Sample stroke.
    pub stroke: Stroke,
    /// Sample marker.
    pub marker: Marker,
}

impl From<&Series> for LegendEntry {
    fn from(s: &Series) -> LegendEntry {
        LegendEntry {
            name: s.name.clone(),
            colour: s.colour,
            stroke: s.stroke,
            marker: s.marker,
        }
    }
}

/// A colour scale beside a figure: a bar from `colours[0]` (bottom) to the
/// last colour (top), ticks at fractions of its height, and a title with
/// the unit (`illuminance (lux)`).
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar {
    /// The title above the bar, with its unit.
    pub title: String,
    /// Colours from bottom to top, evenly spaced.
    pub colours: Vec<Colour>,
    /// (fraction of the bar from the bottom, 0 to 1; label).
    pub ticks: Vec<(f64, String)>,
}

/// Panels on a grid under a title, with a shared legend and colour bar.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The figure's title (empty: the single panel's caption serves).
    pub title: String,
    /// Lines under the title (site, settings).
    pub subtitle: Vec<String>,
    /// The panels, by rows.
    pub panels: Vec<Chart>,
    /// Panels per row.
    pub columns: usize,
    /// A legend for the whole figure, in a row under the title.
    pub legend: Vec<LegendEntry>,
    /// A colour scale on the right.
    pub colour_bar: Option<ColourBar>,
}

impl Figure {
    /// An empty figure.
    pub fn new(title: impl Into<String>) -> Figure {
        Figure {
            title: title.into(),
            subtitle: Vec::new(),
            panels: Vec::new(),
            columns: 1,
            legend: Vec::new(),
            colour_bar: None,
        }
    }

    /// SVG text, `size` pixels (SVG user units; the viewBox scales it).
    pub fn svg(&self, size: (u32, u32)) -> Result<String, Error> {
        draw::svg(self, size)
    }

    /// PNG bytes, `size` pixels.
    pub fn png(&self, size: (u32, u32)) -> Result<Vec<u8>, Error> {
        draw::png(self, size)
    }

    /// SVG or PNG bytes.
    pub fn render(&self, format: Format, size: (u32, u32)) -> Result<Vec<u8>, Error> {
        match format {
            Format::Svg => self.svg(size).map(String::into_bytes),
            Format::Png => self.png(size),
        }
    }
}

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// A PNG bitmap.
    Png,
}

impl Format {
    /// SVG when the name ends in `.svg` (any case), PNG otherwise.
    pub fn from_path(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("svg") => Format::Svg,
            _ => Format::Png,
        }
    }
}

/// Why a chart cannot be drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A point that cannot be placed: not finite, or not above 0 on a log
    /// axis. `panel` and `index` locate it.
    BadPoint {
        /// The panel's caption.
        panel: String,
        /// The series' name.
        series: String,
        /// The point's index in the series.
        index: usize,
        /// Why.
        reason: &'static str,
    },
    /// An axis range that is empty, reversed, not finite, or not above 0 on
    /// a log axis.
    BadRange {
        /// The panel's caption.
        panel: String,
        /// `x` or `y`.
        axis: &'static str,
        /// Low end.
        lo: f64,
        /// High end.
        hi: f64,
    },
    /// A raster whose pixel count is not `width * height`.
    BadRaster {
        /// `width * height`.
        expected: usize,
        /// Pixels given.
        found: usize,
    },
    /// A figure too small to hold its panels and text.
    TooSmall {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// The drawing library failed (its message).
    Draw(String),
    /// The PNG encoder failed (its message).
    Encode(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::BadPoint {
                panel,
                series,
                index,
                reason,
            } => write!(
                f,
                "chart '{panel}', series '{series}', point {index}: {reason}"
            ),
            Error::BadRange {
                panel,
                axis,
                lo,
                hi,
            } => {
                write!(f, "chart '{panel}': bad {axis} range {lo} to {hi}")
            }
            Error::BadRaster { expected, found } => {
                write!(f, "raster has {found} pixels, expected {expected}")
            }
            Error::TooSmall { width, height } => {
                write!(f, "a figure of {width}x{height} pixels is too small")
            }
            Error::Draw(m) => write!(f, "cannot draw: {m}"),
            Error::Encode(m) => write!(f, "cannot encode png: {m}"),
        }
    }
}

impl std::error::Error for Error {}
