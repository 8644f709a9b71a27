//! Pictures of the toolchain: Radiance RGBE files (`.hdr`, `.pic`) read and
//! written flat or run-length encoded with the header Radiance's own tools
//! write, OpenEXR float RGB, and PNG tone-mapped for a display.
//!
//! A picture is an [`Image`]: linear RGB in Radiance's units (watts per
//! steradian per square metre, 179 lm/W), rows from the top, columns from
//! the left, which is the standard `-Y N +X M` order of a Radiance file. The
//! [`Header`] carries what Radiance keeps beside the pixels: the commands
//! that made the picture, its view, exposure, pixel aspect and primaries.
//!
//! ```
//! use radimage::{Header, Image};
//! let mut img = Image::new(2, 1);
//! img.set(0, 0, [1.0, 0.5, 0.25]);
//! let mut header = Header::default();
//! header.commands.push("radpict -vf room.vf room.rad".into());
//! let mut bytes = Vec::new();
//! radimage::hdr::write(&mut bytes, &img, &header, radimage::hdr::Encoding::Rle).unwrap();
//! let (back, h) = radimage::hdr::read(&bytes[..], "x.hdr").unwrap();
//! assert_eq!((back.width, back.height), (2, 1));
//! // RGBE keeps 8 bits of mantissa, decoded at the middle of each step
//! assert!((back.get(0, 0)[0] - 1.0).abs() <= 1.0 / 128.0);
//! assert_eq!(h.commands, header.commands);
//! ```
#![warn(missing_docs)]

pub mod hdr;
pub mod openexr;
pub mod tone;

use std::fmt;
use std::io;

/// Radiance's luminous efficacy of its uniform white, lm/W.
pub const WHITE_EFFICACY: f64 = 179.0;

/// Luminance in cd/m2 of a Radiance RGB radiance (or illuminance in lux of
/// an irradiance): 179 (0.265 r + 0.670 g + 0.065 b), Radiance's weights.
pub fn luminance(c: [f32; 3]) -> f64 {
    WHITE_EFFICACY * brightness(c)
}

/// Radiance's `bright()`: 0.265 r + 0.670 g + 0.065 b.
pub fn brightness(c: [f32; 3]) -> f64 {
    0.265 * c[0] as f64 + 0.670 * c[1] as f64 + 0.065 * c[2] as f64
}

/// A picture: linear RGB, `width * height` pixels, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// Row-major, row 0 at the top.
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    /// A black picture.
    pub fn new(width: usize, height: usize) -> Image {
        Image {
            width,
            height,
            pixels: vec![[0.0; 3]; width * height],
        }
    }

    /// The pixel at column `x`, row `y` (row 0 at the top).
    pub fn get(&self, x: usize, y: usize) -> [f32; 3] {
        self.pixels[y * self.width + x]
    }

    /// Sets the pixel at column `x`, row `y`.
    pub fn set(&mut self, x: usize, y: usize, c: [f32; 3]) {
        self.pixels[y * self.width + x] = c;
    }
}

/// Radiance's nominal CRT primaries and equal-energy white (CIE x y of red,
/// green, blue, white), the ones `rpict` writes.
pub const STD_PRIMARIES: [f64; 8] = [
    0.640,
    0.330,
    0.290,
    0.600,
    0.150,
    0.060,
    1.0 / 3.0,
    1.0 / 3.0,
];

/// What a Radiance picture's header says beside the pixels.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    /// Lines naming the commands that made the picture, oldest first (the
    /// scene's `oconv ...`, then `rpict ...`); also any other header line we
    /// do not interpret, kept in order.
    pub commands: Vec<String>,
    /// `SOFTWARE=` value.
    pub software: Option<String>,
    /// The view options of `VIEW=` (the last one when there are several).
    pub view: Option<String>,
    /// Product of every `EXPOSURE=`: file value = radiance x exposure.
    pub exposure: Option<f64>,
    /// `PIXASPECT=`: pixel height over width.
    pub pixel_aspect: Option<f64>,
    /// `PRIMARIES=`: CIE x y of red, green, blue and white.
    pub primaries: Option<[f64; 8]>,
}

/// What went wrong reading a picture. The location is data: a header line
/// and column, or the scanline of the pixel data.
#[derive(Debug)]
pub enum Error {
    /// Reading or writing failed.
    Io(io::Error),
    /// A header line is wrong.
    Header {
        /// File name as given.
        name: String,
        /// 1-based line of the header.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What is wrong.
        kind: HeaderError,
    },
    /// The pixel data is wrong.
    Data {
        /// File name as given.
        name: String,
        /// 0-based scanline, as stored in the file.
        scanline: usize,
        /// What is wrong.
        kind: DataError,
    },
    /// The picture cannot be encoded in the format asked for.
    Encode(EncodeError),
}

/// Header problems.
#[derive(Debug, Clone, PartialEq)]
pub enum HeaderError {
    /// The first line is not `#?RADIANCE` (or another `#?` magic).
    NotRadiance,
    /// `FORMAT=` names pixels we do not read (XYZE, spectral, ...).
    Format(String),
    /// A value after `EXPOSURE=`, `PIXASPECT=`, `PRIMARIES=` is not numbers.
    BadValue(String),
    /// The resolution line is missing or malformed.
    Resolution(String),
    /// The header ended before its blank line.
    Truncated,
}

/// Pixel data problems.
#[derive(Debug, Clone, PartialEq)]
pub enum DataError {
    /// The file ends before the last scanline.
    Truncated,
    /// A run-length encoded scanline has the wrong length or an overrun.
    BadRle,
}

/// Encoding problems.
#[derive(Debug)]
pub enum EncodeError {
    /// A picture with no pixels, or too large for the format.
    Size {
        /// Pixels across.
        width: usize,
        /// Pixels down.
        height: usize,
    },
    /// A pixel value that is negative, infinite or NaN.
    BadPixel {
        /// Column.
        x: usize,
        /// Row from the top.
        y: usize,
    },
    /// The OpenEXR encoder failed.
    Exr(String),
    /// The PNG encoder failed.
    Png(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io(e) => write!(f, "{e}"),
            Error::Header {
                name,
                line,
                col,
                kind,
            } => {
                write!(f, "{name}:{line}:{col}: ")?;
                match kind {
                    HeaderError::NotRadiance => {
                        f.write_str("not a Radiance picture (expected '#?RADIANCE' first)")
                    }
                    HeaderError::Format(s) => write!(
                        f,
                        "picture format '{s}' is not supported, expected '32-bit_rle_rgbe'"
                    ),
                    HeaderError::BadValue(s) => write!(f, "expected numbers, found '{s}'"),
                    HeaderError::Resolution(s) => write!(
                        f,
                        "expected a resolution line like '-Y 480 +X 640', found '{s}'"
                    ),
                    HeaderError::Truncated => f.write_str("the header ends before its blank line"),
                }
            }
            Error::Data {
                name,
                scanline,
                kind,
            } => {
                write!(f, "{name}: scanline {scanline}: ")?;
                match kind {
                    DataError::Truncated => f.write_str("the file ends before the last scanline"),
                    DataError::BadRle => f.write_str("run-length encoded scanline overruns"),
                }
            }
            Error::Encode(e) => match e {
                EncodeError::Size { width, height } => {
                    write!(f, "a {width}x{height} picture cannot be written")
                }
                EncodeError::BadPixel { x, y } => write!(
                    f,
                    "pixel ({x}, {y}) is negative or not finite, which a picture cannot hold"
                ),
                EncodeError::Exr(m) => write!(f, "OpenEXR: {m}"),
                EncodeError::Png(m) => write!(f, "PNG: {m}"),
            },
        }
    }
}

impl std::error::Error for Error {}

impl From<io::Error> for Error {
    fn from(e: io::Error) -> Self {
        Error::Io(e)
    }
}

/// Checks that a picture has pixels and that every value is finite and
/// non-negative.
pub(crate) fn check(img: &Image) -> Result<(), Error> {
    if img.width == 0 || img.height == 0 || img.pixels.len() != img.width * img.height {
        return Err(Error::Encode(EncodeError::Size {
            width: img.width,
            height: img.height,
        }));
    }
    for (i, p) in img.pixels.iter().enumerate() {
        if p.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(Error::Encode(EncodeError::BadPixel {
                x: i % img.width,
                y: i / img.width,
            }));
        }
    }
    Ok(())
}

/// The file formats, chosen by a file name's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Radiance RGBE, `.hdr` or `.pic`.
    Hdr,
    /// OpenEXR float RGB, `.exr`.
    Exr,
    /// Tone-mapped 8-bit sRGB-gamma PNG, `.png`.
    Png,
}

impl Format {
    /// The format an output file name asks for (case-insensitive
    /// extension); `None` for any other name.
    pub fn from_name(name: &str) -> Option<Format> {
        let ext = name.rsplit_once('.')?.1.to_ascii_lowercase();
        match ext.as_str() {
            "hdr" | "pic" | "rgbe" => Some(Format::Hdr),
            "exr" => Some(Format::Exr),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::from_name("a/b.HDR"), Some(Format::Hdr));
        assert_eq!(Format::from_name("x.pic"), Some(Format::Hdr));
        assert_eq!(Format::from_name("x.exr"), Some(Format::Exr));
        assert_eq!(Format::from_name("x.png"), Some(Format::Png));
        assert_eq!(Format::from_name("x.tif"), None);
        assert_eq!(Format::from_name("noext"), None);
    }

    #[test]
    fn luminance_uses_radiance_weights() {
        assert!((luminance([1.0, 1.0, 1.0]) - 179.0).abs() < 1e-9);
        assert!((luminance([0.0, 1.0, 0.0]) - 179.0 * 0.670).abs() < 1e-9);
    }

    #[test]
    fn bad_pixels_are_refused() {
        let mut img = Image::new(2, 2);
        img.set(1, 1, [f32::NAN, 0.0, 0.0]);
        match check(&img) {
            Err(Error::Encode(EncodeError::BadPixel { x: 1, y: 1 })) => {}
            other => panic!("{other:?}"),
        }
        assert!(check(&Image::new(0, 3)).is_err());
    }
}
