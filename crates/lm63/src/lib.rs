//! A reader of IES LM-63 photometric data files, the text format in which
//! luminaire makers publish how much light goes where: LM-63-1986, -1991,
//! -1995, -2002 and -2019, `TILT=NONE`, `INCLUDE` or a tilt file,
//! photometric types A, B and C, absolute photometry (lumens `-1`), feet or
//! metres, every luminous-opening shape the standard names, `[MORE]` and
//! vendor (`[_...]`) keywords, values wrapped across lines and separated by
//! blanks or commas, Latin-1 or UTF-8 text.
//!
//! The reader is strict about numbers and permissive about layout, so that a
//! file a maker's software wrote is read, and a damaged one is refused with
//! the place of the damage: every [`Error`] carries `file:line:col` as data.
//! It never prints, exits or panics on input. [`totals`] integrates the
//! candela table (lumens, peak, beam and field angles). The format as read
//! is described in `docs/formats/lm63.md`.
//!
//! ```
//! let text = b"IESNA:LM-63-2002
//! [TEST] 1234
//! [MANUFAC] example
//! TILT=NONE
//! 1 -1 1 3 1 1 2 -0.2 -0.2 0
//! 1 1 60
//! 0 45 90
//! 0
//! 1000 700 0
//! ";
//! let p = lm63::Photometry::parse(text, "spot.ies").unwrap();
//! assert_eq!(p.version, lm63::Version::Lm63_2002);
//! assert_eq!(p.shape().unwrap(), lm63::Shape::Circle { diameter: 0.2 });
//! let t = lm63::totals(&p);
//! assert_eq!(t.peak_candela, 1000.0);
//! assert!(t.lumens > 0.0);
//! ```
#![warn(missing_docs)]

mod error;
mod parse;
mod shape;
mod totals;

pub use error::{Error, ErrorKind, Loc, Warning, WarningKind};
pub use shape::Shape;
pub use totals::{totals, Axis, Spread, Totals};

/// The edition of LM-63 a file follows, from its first line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Version {
    /// LM-63-1986: no version line; the label is free text.
    Lm63_1986,
    /// LM-63-1991: first line `IESNA91`.
    Lm63_1991,
    /// LM-63-1995: first line `IESNA:LM-63-1995`.
    Lm63_1995,
    /// LM-63-2002: first line `IESNA:LM-63-2002`.
    Lm63_2002,
    /// LM-63-2019: first line `IES:LM-63-2019`.
    Lm63_2019,
}

impl Version {
    /// The year of the edition.
    pub fn year(self) -> u32 {
        match self {
            Version::Lm63_1986 => 1986,
            Version::Lm63_1991 => 1991,
            Version::Lm63_1995 => 1995,
            Version::Lm63_2002 => 2002,
            Version::Lm63_2019 => 2019,
        }
    }
    /// The version line as the standard spells it (`None` for 1986).
    pub fn tag(self) -> Option<&'static str> {
        match self {
            Version::Lm63_1986 => None,
            Version::Lm63_1991 => Some("IESNA91"),
            Version::Lm63_1995 => Some("IESNA:LM-63-1995"),
            Version::Lm63_2002 => Some("IESNA:LM-63-2002"),
            Version::Lm63_2019 => Some("IES:LM-63-2019"),
        }
    }
}

/// One label line: a keyword and its value (with `[MORE]` lines joined by
/// `\n`), or, in 1986 files, free text.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// The keyword without brackets (`TEST`, `_VENDOR`); empty for free text.
    pub keyword: String,
    /// The value, trimmed; `[MORE]` continuations appended after a `\n`.
    pub value: String,
    /// Where the keyword (or text) starts.
    pub loc: Loc,
}

impl Label {
    /// A vendor keyword: LM-63 reserves names starting with `_` for makers.
    pub fn is_vendor(&self) -> bool {
        self.keyword.starts_with('_')
    }
}

/// How the lamp sits in the luminaire (tilt data, first value).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LampGeometry {
    /// 1: lamp vertical, base up or down.
    Vertical,
    /// 2: lamp horizontal, stays horizontal when the luminaire tilts.
    HorizontalStays,
    /// 3: lamp horizontal, tilts with the luminaire.
    HorizontalTilts,
}

/// Tilt data: output multipliers of the lamp against the luminaire's tilt.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltData {
    /// The lamp-to-luminaire geometry.
    pub geometry: LampGeometry,
    /// Tilt angles, degrees, increasing.
    pub angles: Vec<f64>,
    /// One multiplying factor per angle.
    pub factors: Vec<f64>,
    /// Where the tilt data starts.
    pub loc: Loc,
}

/// The tilt section.
#[derive(Debug, Clone, PartialEq)]
pub enum Tilt {
    /// `TILT=NONE`: output does not depend on tilt.
    None,
    /// `TILT=INCLUDE`: the data follows in the file.
    Include(TiltData),
    /// `TILT=<file>`: the data is in another file; `data` is `None` until
    /// [`Photometry::resolve_tilt`] reads it.
    File {
        /// The file name as written.
        name: String,
        /// The data, once resolved.
        data: Option<TiltData>,
    },
}

/// The goniophotometer's coordinate system (LM-75).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhotometricType {
    /// Type C (code 1): polar axis vertical; the usual one for interior
    /// and road luminaires. Vertical angles from nadir, horizontal angles
    /// the C-planes.
    C,
    /// Type B (code 2): polar axis horizontal; floodlights.
    B,
    /// Type A (code 3): automotive lamps.
    A,
}

/// The unit of the luminous-opening dimensions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// Code 1.
    Feet,
    /// Code 2.
    Metres,
}

impl Units {
    /// Metres per unit (exact: 0.3048 for feet).
    pub fn metres(self) -> f64 {
        match self {
            Units::Feet => 0.3048,
            Units::Metres => 1.0,
        }
    }
}

/// The symmetry of a candela table, from its horizontal angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Symmetry {
    /// Type C, one horizontal angle: the same in every C-plane.
    Axial,
    /// Type C, 0 to 90: symmetric in each quadrant.
    Quadrant,
    /// Type C, 0 to 180: symmetric about the 0-180 plane.
    Bilateral0To180,
    /// Type C, 90 to 270: symmetric about the 90-270 plane.
    Bilateral90To270,
    /// Type A or B, horizontal angles 0 to 90: laterally symmetric.
    Lateral,
    /// Every plane measured.
    None,
}

impl Symmetry {
    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Symmetry::Axial => "axial",
            Symmetry::Quadrant => "quadrant",
            Symmetry::Bilateral0To180 => "bilateral 0-180",
            Symmetry::Bilateral90To270 => "bilateral 90-270",
            Symmetry::Lateral => "lateral",
            Symmetry::None => "none",
        }
    }
}

/// A value of the photometric header with the place it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Field<T> {
    /// The value.
    pub value: T,
    /// Where it was written.
    pub loc: Loc,
}

/// One luminaire's photometry, as the file gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Photometry {
    /// The edition, from the first line.
    pub version: Version,
    /// Label lines in file order.
    pub labels: Vec<Label>,
    /// Where the `TILT=` line is.
    pub tilt_loc: Loc,
    /// The tilt section.
    pub tilt: Tilt,
    /// Number of lamps.
    pub lamps: Field<u32>,
    /// Rated lumens per lamp; `-1` means absolute photometry (the candela
    /// values are the luminaire's own, not scaled to a lamp rating).
    pub lumens_per_lamp: Field<f64>,
    /// Candela multiplier.
    pub multiplier: Field<f64>,
    /// Photometric type.
    pub photometric_type: Field<PhotometricType>,
    /// Units of the opening dimensions.
    pub units: Field<Units>,
    /// Luminous opening width (along the 90-270 direction in type C), as
    /// written, sign included.
    pub width: Field<f64>,
    /// Luminous opening length (along the 0-180 direction), as written.
    pub length: Field<f64>,
    /// Luminous opening height, as written.
    pub height: Field<f64>,
    /// Ballast factor.
    pub ballast_factor: Field<f64>,
    /// The twelfth value: the ballast-lamp photometric factor in 1986 and
    /// 1991, unused (1) in 1995 and 2002, the file-generation type in 2019.
    pub field12: Field<f64>,
    /// Input watts.
    pub input_watts: Field<f64>,
    /// Vertical angles, degrees, increasing.
    pub vertical: Vec<f64>,
    /// Horizontal angles, degrees, increasing.
    pub horizontal: Vec<f64>,
    /// Candela values: `candela[h][v]` for horizontal angle `h` and
    /// vertical angle `v`, as written (before any multiplier).
    pub candela: Vec<Vec<f64>>,
    /// Where the candela values start.
    pub candela_loc: Loc,
    /// Legal but notable things found while reading.
    pub warnings: Vec<Warning>,
}

impl Photometry {
    /// Reads one luminaire from the bytes of an LM-63 file. `file` names it
    /// in locations. Text is UTF-8 when it is valid UTF-8, else Latin-1
    /// (the older files' usual code page), so every byte sequence decodes.
    pub fn parse(bytes: &[u8], file: &str) -> Result<Photometry, Error> {
        parse::parse(bytes, file)
    }

    /// Reads the data of a `TILT=<file>` section from that file's bytes.
    /// Does nothing for `NONE` or `INCLUDE`.
    pub fn resolve_tilt(&mut self, bytes: &[u8], file: &str) -> Result<(), Error> {
        if let Tilt::File { data, .. } = &mut self.tilt {
            *data = Some(parse::parse_tilt_file(bytes, file)?);
        }
        Ok(())
    }

    /// The tilt data in force, if any (`Err` for an unresolved tilt file).
    pub fn tilt_data(&self) -> Result<Option<&TiltData>, Error> {
        match &self.tilt {
            Tilt::None => Ok(None),
            Tilt::Include(d) => Ok(Some(d)),
            Tilt::File { data: Some(d), .. } => Ok(Some(d)),
            Tilt::File { name, data: None } => Err(Error {
                loc: self.tilt_loc.clone(),
                kind: ErrorKind::TiltFile(name.clone()),
            }),
        }
    }

    /// The value of the first label with this keyword.
    pub fn keyword(&self, keyword: &str) -> Option<&str> {
        self.labels
            .iter()
            .find(|l| l.keyword == keyword)
            .map(|l| l.value.as_str())
    }

    /// Absolute photometry: lumens per lamp given as `-1`.
    pub fn is_absolute(&self) -> bool {
        self.lumens_per_lamp.value < 0.0
    }

    /// The factor the candela values are multiplied by to give the
    /// luminaire's intensity, as Radiance's `ies2rad` applies it: candela
    /// multiplier x ballast factor x (in 1986 and 1991 files only) the
    /// ballast-lamp photometric factor.
    pub fn candela_factor(&self) -> f64 {
        let pf = if self.version <= Version::Lm63_1991 {
            self.field12.value
        } else {
            1.0
        };
        self.multiplier.value * self.ballast_factor.value * pf
    }

    /// The symmetry the horizontal angles imply.
    pub fn symmetry(&self) -> Symmetry {
        let h = &self.horizontal;
        let (first, last) = (h[0], h[h.len() - 1]);
        match self.photometric_type.value {
            PhotometricType::C => {
                if h.len() == 1 {
                    Symmetry::Axial
                } else if last - first <= 90.0 + 1e-6 {
                    Symmetry::Quadrant
                } else if last - first <= 180.0 + 1e-6 {
                    if (first - 90.0).abs() < 1e-6 {
                        Symmetry::Bilateral90To270
                    } else {
                        Symmetry::Bilateral0To180
                    }
                } else {
                    Symmetry::None
                }
            }
            PhotometricType::A | PhotometricType::B => {
                if first.abs() < 1e-6 {
                    Symmetry::Lateral
                } else {
                    Symmetry::None
                }
            }
        }
    }

    /// The luminous opening, interpreted by the rules of the file's edition.
    pub fn shape(&self) -> Result<Shape, Error> {
        shape::classify(self)
    }
}
