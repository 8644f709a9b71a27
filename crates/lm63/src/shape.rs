//! The luminous opening. LM-63 gives it as width, length and height; a
//! negative value means "round" in that direction, and which sign patterns
//! mean what changed between editions. 2002 and 2019 share one table (the
//! standard's); 1995 and 1986/1991 use the older patterns as Radiance's
//! `ies2rad` reads them (keyed on the signs of length, width, height).

use crate::error::{Error, ErrorKind};
use crate::{Photometry, Version};

/// A luminous opening, dimensions in metres (always positive). Width runs
/// along the 90-270 degree direction of type C photometry, length along
/// the 0-180 degree direction ("photometric horizontal"), height up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// All three dimensions zero.
    Point,
    /// A flat rectangle facing down (and up).
    Rectangle {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
    },
    /// A rectangle with luminous sides; one of width or length may be 0
    /// (a vertical rectangle, which `ies2rad` also accepts).
    Box {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
        /// Height, m.
        height: f64,
    },
    /// A flat disc.
    Circle {
        /// Diameter, m.
        diameter: f64,
    },
    /// A flat ellipse.
    Ellipse {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
    },
    /// A vertical cylinder with luminous sides (and ends).
    VerticalCylinder {
        /// Diameter, m.
        diameter: f64,
        /// Height, m.
        height: f64,
    },
    /// A vertical cylinder of elliptical section.
    VerticalEllipticalCylinder {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
        /// Height, m.
        height: f64,
    },
    /// A sphere.
    Sphere {
        /// Diameter, m.
        diameter: f64,
    },
    /// An ellipsoid.
    Ellipsoid {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
        /// Height, m.
        height: f64,
    },
    /// A horizontal cylinder along the photometric horizontal (0-180).
    HorizontalCylinderAlong {
        /// Diameter (width and height), m.
        diameter: f64,
        /// Length, m.
        length: f64,
    },
    /// A horizontal elliptical cylinder along the photometric horizontal.
    HorizontalEllipticalCylinderAlong {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
        /// Height, m.
        height: f64,
    },
    /// A horizontal cylinder perpendicular to the photometric horizontal.
    HorizontalCylinderAcross {
        /// Diameter (length and height), m.
        diameter: f64,
        /// Width, m.
        width: f64,
    },
    /// A horizontal elliptical cylinder perpendicular to it.
    HorizontalEllipticalCylinderAcross {
        /// Width, m.
        width: f64,
        /// Length, m.
        length: f64,
        /// Height, m.
        height: f64,
    },
    /// A vertical disc facing the photometric horizontal.
    VerticalCircle {
        /// Diameter, m.
        diameter: f64,
    },
    /// A vertical ellipse facing the photometric horizontal.
    VerticalEllipse {
        /// Width, m.
        width: f64,
        /// Height, m.
        height: f64,
    },
}

impl Shape {
    /// The standard's name of the shape.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Point => "point",
            Shape::Rectangle { .. } => "rectangular",
            Shape::Box { .. } => "rectangular with luminous sides",
            Shape::Circle { .. } => "circular",
            Shape::Ellipse { .. } => "ellipse",
            Shape::VerticalCylinder { .. } => "vertical cylinder",
            Shape::VerticalEllipticalCylinder { .. } => "vertical ellipsoidal cylinder",
            Shape::Sphere { .. } => "sphere",
            Shape::Ellipsoid { .. } => "ellipsoidal spheroid",
            Shape::HorizontalCylinderAlong { .. } => {
                "horizontal cylinder along photometric horizontal"
            }
            Shape::HorizontalEllipticalCylinderAlong { .. } => {
                "horizontal ellipsoidal cylinder along photometric horizontal"
            }
            Shape::HorizontalCylinderAcross { .. } => {
                "horizontal cylinder perpendicular to photometric horizontal"
            }
            Shape::HorizontalEllipticalCylinderAcross { .. } => {
                "horizontal ellipsoidal cylinder perpendicular to photometric horizontal"
            }
            Shape::VerticalCircle { .. } => "vertical circle facing photometric horizontal",
            Shape::VerticalEllipse { .. } => "vertical ellipse facing photometric horizontal",
        }
    }
}

/// Sign of a dimension: -1, 0 or 1.
fn sgn(x: f64) -> i8 {
    if x < 0.0 {
        -1
    } else if x == 0.0 {
        0
    } else {
        1
    }
}

/// Equal within Radiance's FTINY (1e-6), as ies2rad compares.
fn feq(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6
}

pub(crate) fn classify(p: &Photometry) -> Result<Shape, Error> {
    let m = p.units.value.metres();
    let (w, l, h) = (p.width.value, p.length.value, p.height.value);
    let (aw, al, ah) = (w.abs() * m, l.abs() * m, h.abs() * m);
    let signs = (sgn(w), sgn(l), sgn(h));
    let bad = || {
        Error {
        loc: p.width.loc.clone(),
        kind: ErrorKind::OutOfRange {
            what: "luminous opening (width, length, height)",
            found: format!("{w} {l} {h}"),
            allowed: match p.version {
                Version::Lm63_2002 | Version::Lm63_2019 => {
                    "a sign pattern of LM-63-2002 table 1 (point, rectangle, box, circle, ellipse, cylinder, sphere, ...)"
                }
                Version::Lm63_1995 => "a sign pattern LM-63-1995 defines",
                _ => "a sign pattern LM-63-1986/1991 defines",
            },
        },
    }
    };
    let boxed = |width, length, height| Shape::Box {
        width,
        length,
        height,
    };
    let s = match (p.version, signs) {
        (_, (0, 0, 0)) => Shape::Point,
        (_, (1, 1, 0)) => Shape::Rectangle {
            width: aw,
            length: al,
        },
        (_, (1, 1, 1)) | (_, (0, 1, 1)) | (_, (1, 0, 1)) => boxed(aw, al, ah),
        (Version::Lm63_2002 | Version::Lm63_2019, s) => match s {
            (-1, -1, 0) if feq(aw, al) => Shape::Circle { diameter: aw },
            (-1, -1, 0) => Shape::Ellipse {
                width: aw,
                length: al,
            },
            (-1, -1, 1) if feq(aw, al) => Shape::VerticalCylinder {
                diameter: aw,
                height: ah,
            },
            (-1, -1, 1) => Shape::VerticalEllipticalCylinder {
                width: aw,
                length: al,
                height: ah,
            },
            (-1, -1, -1) if feq(aw, al) && feq(aw, ah) => Shape::Sphere { diameter: aw },
            (-1, -1, -1) => Shape::Ellipsoid {
                width: aw,
                length: al,
                height: ah,
            },
            (-1, 1, -1) if feq(aw, ah) => Shape::HorizontalCylinderAlong {
                diameter: aw,
                length: al,
            },
            (-1, 1, -1) => Shape::HorizontalEllipticalCylinderAlong {
                width: aw,
                length: al,
                height: ah,
            },
            (1, -1, -1) if feq(al, ah) => Shape::HorizontalCylinderAcross {
                diameter: al,
                width: aw,
            },
            (1, -1, -1) => Shape::HorizontalEllipticalCylinderAcross {
                width: aw,
                length: al,
                height: ah,
            },
            (-1, 0, -1) if feq(aw, ah) => Shape::VerticalCircle { diameter: aw },
            (-1, 0, -1) => Shape::VerticalEllipse {
                width: aw,
                height: ah,
            },
            _ => return Err(bad()),
        },
        (Version::Lm63_1995, s) => match s {
            (-1, 0, 0) => Shape::Circle { diameter: aw },
            (-1, 0, -1) if feq(aw, ah) => Shape::Sphere { diameter: aw },
            (-1, 0, 1) => Shape::VerticalCylinder {
                diameter: aw,
                height: ah,
            },
            (0, 1, -1) => Shape::HorizontalCylinderAlong {
                diameter: ah,
                length: al,
            },
            (1, 0, -1) => Shape::HorizontalCylinderAcross {
                diameter: ah,
                width: aw,
            },
            (1, -1, 1) | (-1, 1, 1) => Shape::VerticalEllipticalCylinder {
                width: aw,
                length: al,
                height: ah,
            },
            (1, -1, -1) | (-1, 1, -1) => Shape::Ellipsoid {
                width: aw,
                length: al,
                height: ah,
            },
            _ => return Err(bad()),
        },
        (_, s) => match s {
            (-1, 0, 0) => Shape::Circle { diameter: aw },
            (-1, 0, 1) => Shape::VerticalCylinder {
                diameter: aw,
                height: ah,
            },
            (-1, 1, 0) => Shape::Ellipse {
                width: aw,
                length: al,
            },
            (-1, 1, 1) => Shape::Ellipsoid {
                width: aw,
                length: al,
                height: ah,
            },
            _ => return Err(bad()),
        },
    };
    Ok(s)
}
