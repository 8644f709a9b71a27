//! The value-to-colour mapping of Radiance's `falsecolor`: a scale maximum
//! (`-s`), linear or logarithmic over a number of decades (`-log`), `-n`
//! legend divisions, and its palettes (`-pal def|spec|hot|eco|pm3d`), so a
//! picture made here reads like one made there.
//!
//! falsecolor writes a Radiance picture that is then displayed with gamma
//! 2.2; we write sRGB-ish 8-bit PNG directly, so each palette value `v` in
//! 0..1 is stored as `255 v^(1/2.2)`, which shows the same colour.

use chart::Colour;

/// A colour palette of falsecolor's `-pal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Palette {
    /// falsecolor's default: purple, blue, green, red, yellow.
    Def,
    /// The old spectral mapping.
    Spec,
    /// A thermal scale.
    Hot,
    /// Blue, red, yellow.
    Eco,
    /// A variation of the default (gnuplot's pm3d).
    Pm3d,
}

impl Palette {
    /// By falsecolor's name.
    pub fn from_name(s: &str) -> Option<Palette> {
        Some(match s {
            "def" => Palette::Def,
            "spec" => Palette::Spec,
            "hot" => Palette::Hot,
            "eco" => Palette::Eco,
            "pm3d" => Palette::Pm3d,
            _ => return None,
        })
    }
}

// falsecolor.pl's def_redp, def_grnp, def_blup: 23 points over 0..1.
const DEF_R: [f64; 23] = [
    0.18848,
    0.05468174,
    0.00103547,
    8.311144e-08,
    7.449763e-06,
    0.0004390987,
    0.001367254,
    0.003076,
    0.01376382,
    0.06170773,
    0.1739422,
    0.2881156,
    0.3299725,
    0.3552663,
    0.372552,
    0.3921184,
    0.4363976,
    0.6102754,
    0.7757267,
    0.9087369,
    1.0,
    1.0,
    0.9863,
];
const DEF_G: [f64; 23] = [
    0.0009766,
    2.35501e-05,
    0.0008966244,
    0.0264977,
    0.1256843,
    0.2865799,
    0.4247083,
    0.4739468,
    0.4402732,
    0.3671876,
    0.2629843,
    0.1725325,
    0.1206819,
    0.07316644,
    0.03761026,
    0.01612362,
    0.004773749,
    6.830967e-06,
    0.00803605,
    0.1008085,
    0.3106831,
    0.6447838,
    0.9707,
];
const DEF_B: [f64; 23] = [
    0.2666,
    0.3638662,
    0.4770437,
    0.5131397,
    0.5363797,
    0.5193677,
    0.4085123,
    0.1702815,
    0.05314236,
    0.05194055,
    0.08564082,
    0.09881395,
    0.08324373,
    0.06072902,
    0.0391076,
    0.02315354,
    0.01284458,
    0.005184709,
    0.001691774,
    2.432735e-05,
    1.212949e-05,
    0.006659406,
    0.02539,
];

fn interp(table: &[f64; 23], x: f64) -> f64 {
    // falsecolor's interp_arr(x/0.0454545+1, ...): 22 equal steps.
    let t = (x.clamp(0.0, 1.0) / 0.0454545).min(22.0);
    let i = (t.floor() as usize).min(21);
    let f = t - i as f64;
    table[i] * (1.0 - f) + table[i + 1] * f
}

fn clip(x: f64) -> f64 {
    x.clamp(0.0, 1.0)
}

const GAMMA: f64 = 2.2;

impl Palette {
    /// The linear (display-gamma 2.2) RGB of falsecolor at `x` in 0..1.
    pub fn linear(self, x: f64) -> [f64; 3] {
        let x = clip(x);
        match self {
            Palette::Def => [interp(&DEF_R, x), interp(&DEF_G, x), interp(&DEF_B, x)],
            Palette::Spec => [
                1.6 * x - 0.6,
                if x > 0.375 {
                    1.6 - 1.6 * x
                } else {
                    8.0 / 3.0 * x
                },
                1.0 - 8.0 / 3.0 * x,
            ],
            Palette::Hot => [
                clip(3.0 * x).powf(GAMMA),
                clip(3.0 * x - 1.0).powf(GAMMA),
                clip(3.0 * x - 2.0).powf(GAMMA),
            ],
            Palette::Eco => [
                clip(2.0 * x).powf(GAMMA),
                clip(2.0 * (x - 0.5)).powf(GAMMA),
                clip(2.0 * (0.5 - x)).powf(GAMMA),
            ],
            Palette::Pm3d => [
                x.sqrt().powf(GAMMA),
                (x * x * x).powf(GAMMA),
                clip((2.0 * std::f64::consts::PI * x).sin()).powf(GAMMA),
            ],
        }
    }

    /// The 8-bit colour at `x` in 0..1, gamma-encoded for a PNG.
    pub fn colour(self, x: f64) -> Colour {
        let [r, g, b] = self.linear(x);
        let enc = |v: f64| (255.0 * clip(v).powf(1.0 / GAMMA)).round() as u8;
        Colour(enc(r), enc(g), enc(b))
    }
}

/// How values map to colours, with falsecolor's option meanings.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// The value at the top of the scale (`-s`), in the legend's unit.
    pub max: f64,
    /// Legend divisions (`-n`, default 8).
    pub ndivs: usize,
    /// Decades below `max` on a log scale (`-log`); 0 is linear from 0.
    pub decades: f64,
    /// The colours.
    pub palette: Palette,
    /// Most decimals printed in the legend (`-d`, default 3).
    pub digits: usize,
    /// Posterize: one flat colour per division (`-cp`).
    pub bands: bool,
}

impl Scale {
    /// falsecolor's defaults with the given maximum.
    pub fn new(max: f64) -> Scale {
        Scale {
            max,
            ndivs: 8,
            decades: 0.0,
            palette: Palette::Def,
            digits: 3,
            bands: false,
        }
    }

    /// Where `v` falls on the scale, 0 (bottom) to 1 (top), clipped. On a
    /// log scale anything at or below `max / 10^decades` is 0, as
    /// falsecolor's `map(x)=if(x-10^-d, log10(x)/d+1, 0)`.
    pub fn fraction(&self, v: f64) -> f64 {
        if !(v.is_finite() && self.max > 0.0) {
            return 0.0;
        }
        let x = v / self.max;
        let f = if self.decades > 0.0 {
            if x > 10f64.powf(-self.decades) {
                x.log10() / self.decades + 1.0
            } else {
                0.0
            }
        } else {
            x
        };
        let f = clip(f);
        if self.bands {
            // falsecolor's seg(): the middle of the division.
            let n = self.ndivs.max(1) as f64;
            ((f * n).floor().min(n - 1.0) + 0.5) / n
        } else {
            f
        }
    }

    /// The colour of `v`.
    pub fn colour(&self, v: f64) -> Colour {
        self.palette.colour(self.fraction(v))
    }

    /// The value at fraction `f` of the scale (inverse of [`Scale::fraction`]).
    pub fn value_at(&self, f: f64) -> f64 {
        if self.decades > 0.0 {
            self.max * 10f64.powf((f - 1.0) * self.decades)
        } else {
            self.max * f
        }
    }

    /// The legend's labels: `ndivs + 1` values from the bottom (0 on a
    /// linear scale, `max / 10^decades` on a log one) to `max`, at their
    /// fractions, printed with at most `digits` decimals.
    ///
    /// On a log scale the labels are round instead (the decades, and 2 and
    /// 5 between them over fewer than three decades), at their own
    /// fractions, with both ends: falsecolor's `max 10^(-k d / n)` values
    /// (632.456 ...) cannot be read off.
    pub fn legend_ticks(&self) -> Vec<(f64, String)> {
        if self.decades > 0.0 && self.max > 0.0 {
            let hi = self.max.log10();
            let lo = hi - self.decades;
            let mut t: Vec<(f64, String)> = vec![(0.0, self.label(self.value_at(0.0)))];
            for l in chart::ticks::log_ticks(lo, hi) {
                let f = (l - lo) / self.decades;
                if f > 0.04 && f < 0.96 {
                    t.push((f, self.label(10f64.powf(l))));
                }
            }
            t.push((1.0, self.label(self.max)));
            return t;
        }
        let n = self.ndivs.max(1);
        (0..=n)
            .map(|i| {
                let f = i as f64 / n as f64;
                (f, self.label(self.value_at(f)))
            })
            .collect()
    }

    fn label(&self, v: f64) -> String {
        let p = 10f64.powi(self.digits.min(9) as i32);
        chart::ticks::format_number((v * p).round() / p)
    }

    /// The bar's colours, bottom to top.
    pub fn bar_colours(&self) -> Vec<Colour> {
        let n = if self.bands { self.ndivs.max(1) } else { 128 };
        (0..n)
            .map(|k| {
                let f = (k as f64 + 0.5) / n as f64;
                let mut s = self.clone();
                s.bands = false;
                s.palette.colour(s.fraction(s.value_at(f)))
            })
            .collect()
    }
}

/// falsecolor's `-s a`, made to read in round steps: the largest value
/// rounded up to a multiple of a round step (1, 2, 2.5 or 5 times a power
/// of ten) near max / `ndivs`, and the number of divisions that gives.
/// Returns (maximum, divisions).
pub fn auto_scale(values: impl IntoIterator<Item = f64>, ndivs: usize) -> (f64, usize) {
    let m = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let ndivs = ndivs.max(1);
    if m <= 0.0 {
        return (1.0, ndivs);
    }
    let step = chart::ticks::nice_step(m, ndivs);
    // Prefer the smaller round step when it keeps the divisions near -n.
    let mut best = (step, (m / step - 1e-9).ceil() as usize);
    for f in [0.5, 0.4] {
        let s = step * f;
        if chart::ticks::nice_step(s, 1) != s {
            continue;
        }
        let n = (m / s - 1e-9).ceil() as usize;
        if n.abs_diff(ndivs) < best.1.abs_diff(ndivs) {
            best = (s, n);
        }
    }
    let n = best.1.max(1);
    (n as f64 * best.0, n)
}

/// The maximum of [`auto_scale`].
pub fn auto_max(values: impl IntoIterator<Item = f64>, ndivs: usize) -> f64 {
    auto_scale(values, ndivs).0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_and_log_fractions() {
        let s = Scale::new(1000.0);
        assert_eq!(s.fraction(500.0), 0.5);
        assert_eq!(s.fraction(2000.0), 1.0);
        assert_eq!(s.fraction(-1.0), 0.0);
        let mut l = Scale::new(1000.0);
        l.decades = 2.0;
        assert!((l.fraction(100.0) - 0.5).abs() < 1e-12);
        assert_eq!(l.fraction(10.0), 0.0);
        assert!((l.value_at(0.5) - 100.0).abs() < 1e-9);
        let t = l.legend_ticks();
        let labels: Vec<&str> = t.iter().map(|x| x.1.as_str()).collect();
        assert_eq!(labels, ["10", "20", "50", "100", "200", "500", "1000"]);
        assert!((t[3].0 - 0.5).abs() < 1e-12);
        assert_eq!(s.legend_ticks()[1].1, "125");
    }

    #[test]
    fn bands_take_the_middle_of_their_division() {
        let mut s = Scale::new(800.0);
        s.bands = true;
        assert_eq!(s.fraction(10.0), 0.0625);
        assert_eq!(s.fraction(799.0), 0.9375);
        assert_eq!(s.fraction(800.0), 0.9375);
    }

    #[test]
    fn default_palette_ends() {
        // Bottom: dark purple; top: pale yellow (falsecolor's def).
        let lo = Palette::Def.colour(0.0);
        let hi = Palette::Def.colour(1.0);
        assert!(lo.2 > lo.0 && lo.2 > lo.1, "{lo:?}");
        assert!(hi.0 > 240 && hi.1 > 240 && hi.2 < 100, "{hi:?}");
        assert_eq!(Palette::from_name("hot"), Some(Palette::Hot));
        assert_eq!(Palette::from_name("x"), None);
    }

    #[test]
    fn auto_scale_is_round() {
        assert_eq!(auto_max([12.0, 947.0, 3.0], 8), 1000.0);
        assert_eq!(auto_max([0.0], 8), 1.0);
        assert_eq!(auto_scale([1730.0], 8), (1750.0, 7));
        assert_eq!(auto_scale([2255.0], 8), (2500.0, 10));
        assert_eq!(auto_scale([947.0], 8), (1000.0, 10));
    }
}
