//! The numbers a designer checks on a photometric report: total lumens,
//! peak intensity, beam and field angles.
//!
//! Lumens are the exact integral of the candela table as Radiance
//! interpolates it (linear in each angle), so a table sampled from a
//! distribution gives that distribution's lumens to the sampling error, and
//! the figure agrees with what a render of the luminaire emits. Type C:
//! `Φ = ∫∫ I(φ,θ) sin θ dθ dφ`, θ from nadir. Types A and B: `Φ = ∫∫ I(H,V)
//! cos H dH dV`, V the angle of the plane about the horizontal polar axis,
//! H the lateral angle within it. Each vertical-angle segment is integrated
//! in closed form with the sine (or cosine) weight; between horizontal
//! angles the zonal totals are linear, so the trapezoid rule is exact.

use crate::{PhotometricType, Photometry, Symmetry};

/// Which way the beam points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Type C, more flux below the horizontal: angles from nadir.
    Down,
    /// Type C, more flux above: angles from zenith.
    Up,
    /// Types A and B: from the photometric axis (H = 0, V = 0).
    Forward,
}

impl Axis {
    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Axis::Down => "down",
            Axis::Up => "up",
            Axis::Forward => "forward",
        }
    }
}

/// Beam and field angles in one plane through the beam axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Spread {
    /// The plane: `C0-C180`, `C90-C270` (type C), `horizontal`,
    /// `vertical` (types A, B).
    pub plane: &'static str,
    /// Full angle, degrees, between the outermost directions on either
    /// side of the axis where the intensity is 50 % of the peak; `None`
    /// when a side never reaches it.
    pub beam: Option<f64>,
    /// The same at 10 % of the peak.
    pub field: Option<f64>,
}

/// Totals of one luminaire; intensities include the candela factor
/// ([`Photometry::candela_factor`]), as a Radiance model of it emits.
#[derive(Debug, Clone, PartialEq)]
pub struct Totals {
    /// Luminous flux integrated from the candela table, lm.
    pub lumens: f64,
    /// Flux below the horizontal (type C), lm.
    pub lumens_down: f64,
    /// Flux above the horizontal (type C), lm.
    pub lumens_up: f64,
    /// Lamps x rated lumens per lamp; `None` for absolute photometry.
    pub rated_lumens: Option<f64>,
    /// `lumens / rated_lumens` (luminaire efficiency), if rated.
    pub efficiency: Option<f64>,
    /// Largest intensity, cd.
    pub peak_candela: f64,
    /// Horizontal and vertical angle of the peak, degrees.
    pub peak_at: (f64, f64),
    /// The beam axis.
    pub axis: Axis,
    /// Beam and field angles in the principal planes.
    pub spreads: Vec<Spread>,
}

/// `∫_a^b (ia + (ib-ia)(x-a)/(b-a)) sin x dx`, angles in radians.
fn seg_sin(a: f64, b: f64, ia: f64, ib: f64) -> f64 {
    let d = b - a;
    ia * (a.cos() - b.cos()) + (ib - ia) / d * (b.sin() - a.sin() - d * b.cos())
}

/// `∫_a^b (ia + (ib-ia)(x-a)/(b-a)) cos x dx`.
fn seg_cos(a: f64, b: f64, ia: f64, ib: f64) -> f64 {
    let d = b - a;
    ia * (b.sin() - a.sin()) + (ib - ia) / d * (d * b.sin() + b.cos() - a.cos())
}

fn rad(d: f64) -> f64 {
    d.to_radians()
}

/// Piecewise-linear interpolation on increasing knots; `outside` beyond.
fn interp(xs: &[f64], ys: &[f64], x: f64, outside: Option<f64>) -> f64 {
    let n = xs.len();
    if n == 1 {
        return ys[0];
    }
    if x <= xs[0] {
        return if x < xs[0] {
            outside.unwrap_or(ys[0])
        } else {
            ys[0]
        };
    }
    if x >= xs[n - 1] {
        return if x > xs[n - 1] {
            outside.unwrap_or(ys[n - 1])
        } else {
            ys[n - 1]
        };
    }
    let k = xs.partition_point(|&v| v <= x) - 1;
    let t = (x - xs[k]) / (xs[k + 1] - xs[k]);
    ys[k] + t * (ys[k + 1] - ys[k])
}

/// The candela table with the symmetry unfolded, as functions of angle.
struct Dist<'a> {
    p: &'a Photometry,
    f: f64,
    sym: Symmetry,
}

impl Dist<'_> {
    /// The row (over vertical angles) at horizontal angle `h`, interpolated.
    fn row(&self, h: f64) -> Vec<f64> {
        let p = self.p;
        let hs = &p.horizontal;
        let h = match self.sym {
            Symmetry::Axial => hs[0],
            Symmetry::Quadrant => {
                let h = h.rem_euclid(360.0);
                let h = if h > 180.0 { 360.0 - h } else { h };
                if h > 90.0 {
                    180.0 - h
                } else {
                    h
                }
            }
            Symmetry::Bilateral0To180 => {
                let h = h.rem_euclid(360.0);
                if h > 180.0 {
                    360.0 - h
                } else {
                    h
                }
            }
            Symmetry::Bilateral90To270 => {
                let h = h.rem_euclid(360.0);
                if h < 90.0 {
                    180.0 - h
                } else if h > 270.0 {
                    540.0 - h
                } else {
                    h
                }
            }
            Symmetry::Lateral => h.abs(),
            Symmetry::None => {
                if p.photometric_type.value == PhotometricType::C {
                    h.rem_euclid(360.0)
                } else {
                    h
                }
            }
        };
        (0..p.vertical.len())
            .map(|v| {
                let col: Vec<f64> = p.candela.iter().map(|r| r[v]).collect();
                self.f * interp(hs, &col, h, None)
            })
            .collect()
    }

    /// Edge of the beam on one side: walk the knots outward from the axis
    /// and find the outermost fall through `t`.
    fn edge(angles: &[f64], values: &[f64], t: f64) -> Option<f64> {
        let mut edge = None;
        for k in 0..angles.len() {
            if values[k] >= t {
                edge = Some(match values.get(k + 1) {
                    Some(&next) if next < t => {
                        angles[k]
                            + (values[k] - t) / (values[k] - next) * (angles[k + 1] - angles[k])
                    }
                    _ => angles[k],
                });
            }
        }
        edge
    }
}

/// Integrates and measures a luminaire's candela table.
pub fn totals(p: &Photometry) -> Totals {
    let f = p.candela_factor();
    let sym = p.symmetry();
    let d = Dist { p, f, sym };
    let (vs, hs) = (&p.vertical, &p.horizontal);
    let mut peak = (f64::MIN, (0.0, 0.0));
    for (j, row) in p.candela.iter().enumerate() {
        for (k, &c) in row.iter().enumerate() {
            if c * f > peak.0 {
                peak = (c * f, (hs[j], vs[k]));
            }
        }
    }
    let (mut down, mut up) = (0.0, 0.0);
    let lumens;
    let axis;
    let mut spreads = Vec::new();
    match p.photometric_type.value {
        PhotometricType::C => {
            // zonal integrals per row, split at the horizontal (90 degrees)
            let zonal = |row: &[f64]| -> (f64, f64) {
                let (mut lo, mut hi) = (0.0, 0.0);
                for k in 0..vs.len().saturating_sub(1) {
                    let (a, b) = (vs[k], vs[k + 1]);
                    let (ia, ib) = (row[k] * f, row[k + 1] * f);
                    if b <= 90.0 {
                        lo += seg_sin(rad(a), rad(b), ia, ib);
                    } else if a >= 90.0 {
                        hi += seg_sin(rad(a), rad(b), ia, ib);
                    } else {
                        let im = ia + (ib - ia) * (90.0 - a) / (b - a);
                        lo += seg_sin(rad(a), rad(90.0), ia, im);
                        hi += seg_sin(rad(90.0), rad(b), im, ib);
                    }
                }
                (lo, hi)
            };
            let z: Vec<(f64, f64)> = p.candela.iter().map(|r| zonal(r)).collect();
            if hs.len() == 1 {
                down = 2.0 * std::f64::consts::PI * z[0].0;
                up = 2.0 * std::f64::consts::PI * z[0].1;
            } else {
                for j in 0..hs.len() - 1 {
                    let w = rad(hs[j + 1] - hs[j]) / 2.0;
                    down += w * (z[j].0 + z[j + 1].0);
                    up += w * (z[j].1 + z[j + 1].1);
                }
                let range = hs[hs.len() - 1] - hs[0];
                let scale = 360.0 / range;
                down *= scale;
                up *= scale;
            }
            lumens = down + up;
            axis = if up > down { Axis::Up } else { Axis::Down };
            // angles from the axis, increasing
            let from_axis: Vec<f64> = match axis {
                Axis::Up => vs.iter().rev().map(|v| 180.0 - v).collect(),
                _ => vs.clone(),
            };
            let side = |h: f64| -> Vec<f64> {
                let r = d.row(h);
                match axis {
                    Axis::Up => r.into_iter().rev().collect(),
                    _ => r,
                }
            };
            for (plane, h0, h1) in [("C0-C180", 0.0, 180.0), ("C90-C270", 90.0, 270.0)] {
                let (a, b) = (side(h0), side(h1));
                let spread = |frac: f64| {
                    let t = frac * peak.0;
                    Some(Dist::edge(&from_axis, &a, t)? + Dist::edge(&from_axis, &b, t)?)
                };
                spreads.push(Spread {
                    plane,
                    beam: spread(0.5),
                    field: spread(0.1),
                });
            }
        }
        PhotometricType::A | PhotometricType::B => {
            // per row (lateral angle H): ∫ I dV; then ∫ Z(H) cos H dH
            let z: Vec<f64> = p
                .candela
                .iter()
                .map(|row| {
                    (0..vs.len().saturating_sub(1))
                        .map(|k| rad(vs[k + 1] - vs[k]) * (row[k] + row[k + 1]) * f / 2.0)
                        .sum()
                })
                .collect();
            let mut total = 0.0;
            if hs.len() == 1 {
                total = 2.0 * z[0];
            } else {
                for j in 0..hs.len() - 1 {
                    total += seg_cos(rad(hs[j]), rad(hs[j + 1]), z[j], z[j + 1]);
                }
                if sym == Symmetry::Lateral {
                    total *= 2.0;
                }
            }
            lumens = total;
            axis = Axis::Forward;
            // horizontal plane: V = 0 across the rows; vertical: H = 0
            let at_v0: Vec<f64> = p
                .candela
                .iter()
                .map(|r| f * interp(vs, r, 0.0, Some(0.0)))
                .collect();
            let row0 = d.row(0.0);
            let halves = |angles: &[f64], vals: &[f64], mirrored: bool| {
                let pos: Vec<(f64, f64)> = angles
                    .iter()
                    .zip(vals)
                    .filter(|(a, _)| **a >= 0.0)
                    .map(|(a, v)| (*a, *v))
                    .collect();
                let neg: Vec<(f64, f64)> = if mirrored {
                    pos.clone()
                } else {
                    angles
                        .iter()
                        .zip(vals)
                        .rev()
                        .filter(|(a, _)| **a <= 0.0)
                        .map(|(a, v)| (-*a, *v))
                        .collect()
                };
                (pos, neg)
            };
            for (plane, angles, vals, mirrored) in [
                (
                    "horizontal",
                    hs.as_slice(),
                    at_v0.as_slice(),
                    sym == Symmetry::Lateral,
                ),
                ("vertical", vs.as_slice(), row0.as_slice(), false),
            ] {
                let (pos, neg) = halves(angles, vals, mirrored);
                let spread = |frac: f64| {
                    let t = frac * peak.0;
                    let e = |s: &[(f64, f64)]| {
                        let (a, v): (Vec<f64>, Vec<f64>) = s.iter().copied().unzip();
                        Dist::edge(&a, &v, t)
                    };
                    Some(e(&pos)? + e(&neg)?)
                };
                spreads.push(Spread {
                    plane,
                    beam: spread(0.5),
                    field: spread(0.1),
                });
            }
        }
    }
    let rated = (!p.is_absolute()).then_some(p.lamps.value as f64 * p.lumens_per_lamp.value);
    Totals {
        lumens,
        lumens_down: down,
        lumens_up: up,
        rated_lumens: rated,
        efficiency: rated.map(|r| lumens / r),
        peak_candela: peak.0.max(0.0),
        peak_at: peak.1,
        axis,
        spreads,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_integrals_match_quadrature() {
        let (a, b, ia, ib) = (0.3, 1.1, 2.0, 5.0);
        let n = 100_000;
        let (mut s, mut c) = (0.0, 0.0);
        for i in 0..n {
            let x = a + (b - a) * (i as f64 + 0.5) / n as f64;
            let v = ia + (ib - ia) * (x - a) / (b - a);
            s += v * x.sin() * (b - a) / n as f64;
            c += v * x.cos() * (b - a) / n as f64;
        }
        assert!((seg_sin(a, b, ia, ib) - s).abs() < 1e-9);
        assert!((seg_cos(a, b, ia, ib) - c).abs() < 1e-9);
    }

    #[test]
    fn edge_interpolates_the_outermost_crossing() {
        let a = [0.0, 10.0, 20.0, 30.0];
        // dips below 50 at 10, back up at 20, falls at 30: outermost wins
        assert_eq!(
            Dist::edge(&a, &[100.0, 40.0, 80.0, 0.0], 50.0),
            Some(20.0 + 3.75)
        );
        assert_eq!(Dist::edge(&a, &[10.0, 10.0, 10.0, 10.0], 50.0), None);
        assert_eq!(
            Dist::edge(&a, &[100.0, 100.0, 100.0, 100.0], 50.0),
            Some(30.0)
        );
    }
}
