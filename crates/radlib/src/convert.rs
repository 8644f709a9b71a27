//! Data-sheet quantities to Radiance parameters: the standard formulas of
//! Radiance's reference manual (glass transmissivity, `trans` parameters,
//! plastic colour from diffuse reflectance) and colours by name.
//!
//! Each function takes what a designer reads off a data sheet (a
//! reflectance or transmittance measured at normal incidence) and returns
//! what Radiance's material takes; the checker renders the result and reads
//! the measured quantity back, so every formula here is tested end to end.

/// Radiance's `grey()` weights (rayinit.cal): the luminance of a Radiance
/// RGB colour in its standard primaries.
pub const GREY: [f64; 3] = [0.265074126, 0.670114631, 0.064811243];

/// Luminous efficacy Radiance assumes for its white light, lm/W.
pub const EFFICACY: f64 = 179.0;

/// The luminance-weighted grey of an RGB triple.
pub fn grey(c: [f64; 3]) -> f64 {
    GREY[0] * c[0] + GREY[1] * c[1] + GREY[2] * c[2]
}

/// Transmissivity `tn` (Radiance `glass`) of a pane whose normal
/// transmittance (a data sheet's "visible light transmittance") is `tn_cap`:
///
/// ```text
/// tn = (sqrt(.8402528435 + .0072522239 Tn^2) - .9166530661) / .0036261119 / Tn
/// ```
///
/// (Radiance reference manual, `glass`: "standard 88% transmittance glass
/// has a transmissivity of 0.96"). The formula inverts Radiance's own
/// two-surface model for refractive index 1.52. `Tn` must be in (0, 1);
/// 0 is returned for 0 (opaque).
pub fn glass_transmissivity(tn_cap: f64) -> f64 {
    if tn_cap <= 0.0 {
        return 0.0;
    }
    ((0.8402528435 + 0.0072522239 * tn_cap * tn_cap).sqrt() - 0.9166530661) / 0.0036261119 / tn_cap
}

/// The normal transmittance Radiance's `glass` gives for transmissivity
/// `tn` at refractive index 1.52: the two-surface sum
/// `T = tn (1-R)^2 / (1 - R^2 tn^2)` with `R = ((n-1)/(n+1))^2`, which
/// [`glass_transmissivity`] inverts.
pub fn glass_transmittance(tn: f64) -> f64 {
    let r = ((1.52f64 - 1.0) / (1.52 + 1.0)).powi(2);
    tn * (1.0 - r) * (1.0 - r) / (1.0 - r * r * tn * tn)
}

/// The normal reflectance of a Radiance `glass` pane of transmissivity
/// `tn` (index 1.52): `R + R (1-R)^2 tn^2 / (1 - R^2 tn^2)`.
pub fn glass_reflectance(tn: f64) -> f64 {
    let r = ((1.52f64 - 1.0) / (1.52 + 1.0)).powi(2);
    r + r * (1.0 - r) * (1.0 - r) * tn * tn / (1.0 - r * r * tn * tn)
}

/// Radiance `trans` parameters from measured fractions at normal
/// incidence: diffuse reflectance `rd`, specular reflectance `rs`, diffuse
/// transmittance `td` and specular transmittance `ts` (Radiance reference
/// manual and "Rendering with Radiance", the translucent material):
///
/// ```text
/// colour = (Rd + Td + Ts) / (1 - Rs)
/// spec   = Rs
/// trans  = (Td + Ts) / (Rd + Td + Ts)
/// tspec  = Ts / (Td + Ts)
/// ```
///
/// Radiance then reflects `colour (1 - trans)(1 - spec)` diffusely and
/// transmits `colour trans (1 - spec)`, `tspec` of it specularly, which is
/// `Rd`, `Td + Ts` and `Ts` again. Returns `(colour, spec, trans, tspec)`,
/// or `None` when the fractions are not physical (negative, or summing
/// above 1, or nothing reflected or transmitted diffusely or not).
pub fn trans_params(rd: f64, rs: f64, td: f64, ts: f64) -> Option<(f64, f64, f64, f64)> {
    if [rd, rs, td, ts].iter().any(|v| !v.is_finite() || *v < 0.0) {
        return None;
    }
    let total = rd + td + ts;
    if total + rs > 1.0 + 1e-12 || total <= 0.0 || rs >= 1.0 {
        return None;
    }
    let colour = total / (1.0 - rs);
    let trans = (td + ts) / total;
    let tspec = if td + ts > 0.0 { ts / (td + ts) } else { 0.0 };
    Some((colour, rs, trans, tspec))
}

/// Radiance's standard RGB primaries and white (color.h: CIE_x_r ... ,
/// equal-energy white), used to turn published CIE xyY colours into the
/// RGB a Radiance material takes.
const PRIMARIES: [[f64; 2]; 4] = [
    [0.640, 0.330],
    [0.290, 0.600],
    [0.150, 0.060],
    [1.0 / 3.0, 1.0 / 3.0],
];

/// CIE XYZ to Radiance RGB, built from `PRIMARIES` as Radiance's
/// `compxyz2rgbmat` builds it.
pub fn xyz_to_rgb(xyz: [f64; 3]) -> [f64; 3] {
    let m = rgb_to_xyz_matrix();
    let inv = invert3(m);
    mul3(inv, xyz)
}

fn rgb_to_xyz_matrix() -> [[f64; 3]; 3] {
    // Columns are the primaries' XYZ, scaled so that RGB 1 1 1 is the white.
    let col = |p: [f64; 2]| [p[0] / p[1], 1.0, (1.0 - p[0] - p[1]) / p[1]];
    let (r, g, b, w) = (
        col(PRIMARIES[0]),
        col(PRIMARIES[1]),
        col(PRIMARIES[2]),
        col(PRIMARIES[3]),
    );
    let m = [[r[0], g[0], b[0]], [r[1], g[1], b[1]], [r[2], g[2], b[2]]];
    let s = mul3(invert3(m), w);
    let mut out = m;
    for row in out.iter_mut() {
        for (j, v) in row.iter_mut().enumerate() {
            *v *= s[j];
        }
    }
    out
}

fn mul3(m: [[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

fn invert3(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |r: usize, cc: usize| {
        let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
        let (c1, c2) = ((cc + 1) % 3, (cc + 2) % 3);
        m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = c(j, i) / det;
        }
    }
    out
}

/// CIE xyY to Radiance RGB.
pub fn xyy_to_rgb(x: f64, y: f64, big_y: f64) -> [f64; 3] {
    xyz_to_rgb([x / y * big_y, big_y, (1.0 - x - y) / y * big_y])
}

/// The named colours: the 24 patches of the ColorChecker chart as CIE xyY
/// under illuminant C (McCamy, Marcus and Davidson 1976, "A color-rendition
/// chart", J. Applied Photographic Engineering 2(3); the table Radiance's
/// `macbethcal` carries). A name is the patch's, lower case, words joined
/// by `-`. Y is the patch's reflectance.
pub const NAMED_COLOURS: &[(&str, [f64; 3])] = &[
    ("dark-skin", [0.421236, 0.361196, 0.103392]),
    ("light-skin", [0.40868, 0.358157, 0.352867]),
    ("blue-sky", [0.265063, 0.271424, 0.185124]),
    ("foliage", [0.362851, 0.43055, 0.132625]),
    ("blue-flower", [0.28888, 0.260851, 0.233138]),
    ("bluish-green", [0.277642, 0.365326, 0.416443]),
    ("orange", [0.524965, 0.40068, 0.312039]),
    ("purplish-blue", [0.225018, 0.190392, 0.114999]),
    ("moderate-red", [0.487199, 0.315372, 0.198616]),
    ("purple", [0.314245, 0.227231, 0.0646047]),
    ("yellow-green", [0.396202, 0.489732, 0.440724]),
    ("orange-yellow", [0.493297, 0.435299, 0.43444]),
    ("blue", [0.198191, 0.149265, 0.0588122]),
    ("green", [0.322838, 0.487601, 0.229258]),
    ("red", [0.561833, 0.321165, 0.126978]),
    ("yellow", [0.468113, 0.467021, 0.605289]),
    ("magenta", [0.397128, 0.248535, 0.201761]),
    ("cyan", [0.209552, 0.276256, 0.190917]),
    ("white", [0.337219, 0.339042, 0.912482]),
    ("neutral-8", [0.333283, 0.335077, 0.588297]),
    ("neutral-6.5", [0.332747, 0.334371, 0.3594]),
    ("neutral-5", [0.331925, 0.334202, 0.19114]),
    ("neutral-3.5", [0.330408, 0.332615, 0.0892964]),
    ("black", [0.331841, 0.331405, 0.0319541]),
];

/// The Radiance RGB reflectance of a named colour, if the name is known.
pub fn named_colour(name: &str) -> Option<[f64; 3]> {
    NAMED_COLOURS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, c)| xyy_to_rgb(c[0], c[1], c[2]))
}

/// Levenshtein distance, for "did you mean" suggestions.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radiance_notes_clear_glass_figure() {
        // Radiance reference manual: "Standard 88% transmittance glass has
        // a transmissivity of 0.96" (two figures given there).
        let tn = glass_transmissivity(0.88);
        assert!((tn - 0.96).abs() < 0.005, "{tn}");
        // The formula is the inverse of Radiance's two-surface model.
        for t in [0.05, 0.3, 0.5, 0.75, 0.8, 0.88, 0.9] {
            let back = glass_transmittance(glass_transmissivity(t));
            assert!((back - t).abs() < 1e-6, "{t} -> {back}");
        }
        // examples/materials.rad's figures
        assert!((glass_transmissivity(0.88) - 0.9584).abs() < 5e-5);
        assert!((glass_transmissivity(0.80) - 0.8715).abs() < 5e-5);
    }

    #[test]
    fn trans_params_give_the_fractions_back() {
        let (c, s, t, ts) = trans_params(0.3, 0.04, 0.4, 0.1).unwrap();
        assert!((c * (1.0 - t) * (1.0 - s) - 0.3).abs() < 1e-12);
        assert!((c * t * (1.0 - s) - 0.5).abs() < 1e-12);
        assert!((c * t * (1.0 - s) * ts - 0.1).abs() < 1e-12);
        assert!(trans_params(0.5, 0.1, 0.5, 0.0).is_none());
        assert!(trans_params(-0.1, 0.0, 0.5, 0.0).is_none());
    }

    #[test]
    fn named_colours_keep_their_reflectance() {
        for (name, xyy) in NAMED_COLOURS {
            let rgb = named_colour(name).unwrap();
            assert!((grey(rgb) - xyy[2]).abs() < 2e-3, "{name}: {rgb:?}");
        }
        let w = named_colour("neutral-5").unwrap();
        assert!((w[0] - w[2]).abs() < 0.02, "{w:?}");
        let red = named_colour("red").unwrap();
        assert!(red[0] > 2.0 * red[1]);
    }

    #[test]
    fn edit_distance_counts_edits() {
        assert_eq!(edit_distance("00012", "00021"), 2);
        assert_eq!(edit_distance("00012", "00013"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any physical set of fractions comes back out of Radiance's trans
        /// model exactly.
        #[test]
        fn trans_round_trips(rd in 0.0..1.0f64, rs in 0.0..0.2f64, td in 0.0..1.0f64, ts in 0.0..1.0f64) {
            let scale = (rd + rs + td + ts).max(1.0);
            let (rd, rs, td, ts) = (rd / scale, rs / scale, td / scale, ts / scale);
            prop_assume!(rd + td + ts > 1e-6);
            let (c, s, t, tsp) = trans_params(rd, rs, td, ts).unwrap();
            prop_assert!((c * (1.0 - t) * (1.0 - s) - rd).abs() < 1e-12);
            prop_assert!((c * t * (1.0 - s) - (td + ts)).abs() < 1e-12);
            prop_assert!((c * t * (1.0 - s) * tsp - ts).abs() < 1e-12);
        }

        /// The glass formula inverts Radiance's two-surface transmittance
        /// for every transmittance a clear pane can reach, to 1e-5 relative
        /// from Tn 0.05 up (its ten-digit constants cancel below: 1e-4 at
        /// Tn 0.01, 1 % at 0.001).
        #[test]
        fn glass_round_trips(t in 0.05..0.918f64) {
            let tn = glass_transmissivity(t);
            prop_assert!(tn > 0.0 && tn <= 1.0);
            prop_assert!((glass_transmittance(tn) - t).abs() < 1e-5 * t);
        }
    }
}
