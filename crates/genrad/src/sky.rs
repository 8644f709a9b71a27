//! The sky descriptions themselves: ports of gensky's CIE skies and of
//! gendaylit's Perez all-weather sky, written from their published formulas,
//! and a numerical check of every sky against the irradiance it was asked for.
//!
//! The two generators are reproduced number for number, including their
//! quirks (gensky lowering the sun to 87 degrees, gendaylit's 145-point
//! normalisation and its single-precision coefficient table), so that
//! `genrad --emit` equals what `genrad | sh` would give. Two departures are
//! options of the caller: gendaylit's eccentricity comes from the true day
//! of the year (real gendaylit uses day 0 under `-ang`), and
//! [`PerezInput::exact_norm`] replaces the 145-point sum by an exact
//! normalisation of the function the `.cal` file actually evaluates.
//!
//! [`sky_value`] evaluates the emitted brightness functions exactly as our
//! `libraries/skybright.cal` and `libraries/perezlum.cal` do, and
//! [`horizontal_irradiance`] integrates them over the upper hemisphere.

use std::f64::consts::PI;

/// Luminous efficacy of equal-energy white, Radiance's `WHTEFFICACY` (lm/W).
pub const WHTEFFICACY: f64 = 179.0;
/// gensky's sky efficacy (`SKYEFFICACY`, D65), lm/W.
pub const SKYEFFICACY: f64 = 203.0;
/// gensky's solar efficacy (`SUNEFFICACY`), lm/W.
pub const SUNEFFICACY: f64 = 208.0;

/// The sun's direction in Radiance's frame (x east, y north, z up) from
/// altitude and azimuth (radians, azimuth west of south).
pub fn sun_direction(altitude: f64, azimuth: f64) -> [f64; 3] {
    [
        -azimuth.sin() * altitude.cos(),
        -azimuth.cos() * altitude.cos(),
        altitude.sin(),
    ]
}

/// gensky's sky types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CieSky {
    /// CIE clear sky.
    Clear = 1,
    /// CIE overcast sky.
    Overcast = 2,
    /// Uniform sky.
    Uniform = 3,
    /// CIE intermediate sky.
    Intermediate = 4,
}

/// What gensky is given under `-ang alt az -R dir -B dif`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CieInput {
    /// Solar altitude and azimuth in radians.
    pub altitude: f64,
    /// Solar azimuth in radians, west of south.
    pub azimuth: f64,
    /// The CIE sky type.
    pub sky: CieSky,
    /// gensky's `+s`/`+i` (true) or `-s`/`-i`.
    pub sun: bool,
    /// Direct horizontal irradiance, W/m² (`-R`).
    pub direct_horizontal: f64,
    /// Diffuse horizontal irradiance, W/m² (`-B`).
    pub diffuse_horizontal: f64,
    /// Ground reflectance (`-g`).
    pub ground_reflectance: f64,
    /// Normalise exactly instead of by gensky's polynomial fit (which is
    /// off by up to 1.4 % for a low clear sun and 5 % for an intermediate
    /// sky near the zenith).
    pub exact_norm: bool,
}

/// A sky description: the parts of a Radiance scene both generators write.
#[derive(Debug, Clone, PartialEq)]
pub struct Sky {
    /// Radiance of the solar disc (`light solar`), if a sun is written.
    pub solar_radiance: Option<f64>,
    /// Sun direction (after any lowering to 87 degrees).
    pub sun_dir: [f64; 3],
    /// Full angle of the solar disc in degrees (0.5 gensky, 0.533 gendaylit).
    pub sun_angle: f64,
    /// The brightness function and its real arguments.
    pub function: SkyFunction,
    /// gensky's `# Ground ambient level` (before the reflectance).
    pub ground_ambient: Option<f64>,
    /// Comments the generator writes (warnings, parameters).
    pub notes: Vec<String>,
    /// The horizontal diffuse value the sky should integrate to, in the
    /// sky's own units (W/m² for gensky and `-O 1`, visible W/m² for `-O 0`,
    /// lux for `-O 2`).
    pub target: f64,
}

/// A brightness function of our `.cal` files with its real arguments.
#[derive(Debug, Clone, PartialEq)]
pub enum SkyFunction {
    /// `skybr skybright.cal`: type, zenith, ground, then for clear and
    /// intermediate skies F2 and the sun direction.
    Cie {
        /// The CIE sky type.
        sky: CieSky,
        /// Zenith radiance, in the sky's units per sr.
        zenith: f64,
        /// Ground radiance, the same units.
        ground: f64,
        /// F2: the sky function's zenith value for this sun.
        f2: f64,
        /// Sun direction (unit vector, x east, y north, z up).
        sun: [f64; 3],
    },
    /// `skybright perezlum.cal`: normalisation, ground, the five Perez
    /// coefficients a..e, the sun direction.
    Perez {
        /// Normalisation: the radiance of relative luminance 1, in the sky's units per sr.
        norm: f64,
        /// Ground radiance, the same units.
        ground: f64,
        /// Perez's coefficients a to e.
        coeffs: [f64; 5],
        /// Sun direction (unit vector, x east, y north, z up).
        sun: [f64; 3],
    },
}

/// gensky's polynomial fit of the clear (or intermediate) sky's
/// normalisation E0·F2/L0 as a function of the solar altitude.
fn normsc(altitude: f64, intermediate: bool) -> f64 {
    const NFC: [[f64; 5]; 2] = [
        [2.766521, 0.547665, -0.369832, 0.009237, 0.059229],
        [3.5556, -2.7152, -1.3081, 1.0660, 0.60227],
    ];
    let nf = &NFC[usize::from(intermediate)];
    let x = (altitude - PI / 4.0) / (PI / 4.0);
    nf.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// F2 of the CIE clear sky: its value at the zenith relative to the
/// function's scale, for a sun at `altitude`.
fn f2_clear(altitude: f64, sz: f64) -> f64 {
    0.274 * (0.91 + 10.0 * (-3.0 * (PI / 2.0 - altitude)).exp() + 0.45 * sz * sz)
}

/// F2 of the CIE intermediate sky.
fn f2_intermediate(altitude: f64) -> f64 {
    (2.739 + 0.9891 * (0.3119 + 2.6 * altitude).sin())
        * (-(PI / 2.0 - altitude) * (0.4441 + 1.48 * altitude)).exp()
}

/// gensky (Ward 1994) under `-ang`, `-R` and `-B`: the CIE sky and sun.
pub fn cie_sky(input: &CieInput) -> Sky {
    let mut notes = Vec::new();
    let overcast = matches!(input.sky, CieSky::Overcast | CieSky::Uniform);
    let mut altitude = input.altitude;
    if !overcast && altitude > 87f64.to_radians() {
        notes
            .push("warning - sun too close to zenith, reducing altitude to 87 degrees".to_string());
        altitude = 87f64.to_radians();
    }
    let sun_dir = sun_direction(altitude, input.azimuth);
    let (normfactor, f2) = match input.sky {
        CieSky::Uniform => (1.0, 0.0),
        CieSky::Overcast => (0.777778, 0.0),
        CieSky::Clear => {
            let f2 = f2_clear(altitude, sun_dir[2]);
            (normsc(altitude, false) / f2 / PI, f2)
        }
        CieSky::Intermediate => {
            let f2 = f2_intermediate(altitude);
            (normsc(altitude, true) / f2 / PI, f2)
        }
    };
    let mut solar_radiance = None;
    let mut sun_ground = 0.0;
    // gensky writes a sun for a clear or intermediate sky with the sun up and
    // a positive direct value; its reflection lights the ground either way.
    if !overcast && sun_dir[2] > 0.0 && input.direct_horizontal > 0.0 {
        let solarbr = input.direct_horizontal / (5.98e-5 * sun_dir[2]);
        sun_ground = 6e-5 / PI * solarbr * sun_dir[2];
        if input.sun {
            solar_radiance = Some(solarbr);
        }
    }
    let zenith = if input.exact_norm {
        // Linear in the zenith value z, through the sky and through the
        // ground blended in at the horizon: E = z (I_sky + a I_ground) + b I_ground.
        let (a, b) = (
            normfactor * input.ground_reflectance,
            sun_ground * input.ground_reflectance,
        );
        let unit = |zenith: f64, ground: f64| SkyFunction::Cie {
            sky: input.sky,
            zenith,
            ground,
            f2,
            sun: sun_dir,
        };
        let i_sky = horizontal_irradiance(&unit(1.0, 0.0), FINE);
        let i_ground = horizontal_irradiance(&unit(0.0, 1.0), FINE);
        (input.diffuse_horizontal - b * i_ground) / (i_sky + a * i_ground)
    } else {
        input.diffuse_horizontal / (normfactor * PI)
    };
    // gensky reports the sky's share only, before the sun's reflection.
    let ground_ambient = Some(zenith * normfactor);
    let ground = (zenith * normfactor + sun_ground) * input.ground_reflectance;
    Sky {
        solar_radiance,
        sun_dir,
        sun_angle: 0.5,
        function: SkyFunction::Cie {
            sky: input.sky,
            zenith,
            ground,
            f2,
            sun: sun_dir,
        },
        ground_ambient,
        notes,
        target: input.diffuse_horizontal,
    }
}

/// gendaylit's output units (`-O`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PerezUnits {
    /// Visible radiation, W/m²/sr (`-O 0`).
    Visible = 0,
    /// Solar radiation, W/m²/sr (`-O 1`).
    Solar = 1,
    /// Luminance, cd/m² (`-O 2`).
    Luminance = 2,
}

/// What gendaylit is given under `-ang alt az -W dir dif`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerezInput {
    /// Solar altitude and azimuth in radians.
    pub altitude: f64,
    /// Solar azimuth in radians, west of south.
    pub azimuth: f64,
    /// Direct normal irradiance, W/m² (`-W`, first value).
    pub direct_normal: f64,
    /// Diffuse horizontal irradiance, W/m² (`-W`, second value).
    pub diffuse_horizontal: f64,
    /// The eccentricity correction (R0/R)² used for Perez's sky brightness:
    /// [`eccentricity`] of the day of the year (real gendaylit under `-ang`
    /// uses day 0).
    pub eccentricity: f64,
    /// The sky's output units (`-O`).
    pub units: PerezUnits,
    /// Write a sun (gendaylit's default; `-s` or `-c` turn it off).
    pub sun: bool,
    /// gendaylit's `-c`: no sun, and no lowering of the sun to 87 degrees.
    pub cloudy: bool,
    /// Ground reflectance (`-g`).
    pub ground_reflectance: f64,
    /// Normalise exactly instead of by gendaylit's 145-point sum.
    pub exact_norm: bool,
}

/// gendaylit's solar constant (W/m²) for the Perez indices.
const SOLAR_CONSTANT_E: f64 = 1367.0;
/// gendaylit's solar constant in lux, the ceiling on direct illuminance.
const SOLAR_CONSTANT_L: f64 = 127500.0;
const HALF_SUN_ANGLE: f64 = 0.2665;
const SKYCLEAR_INF: f64 = 1.0;
const SKYCLEAR_SUP: f64 = 12.01;
const SKYBRIG_INF: f64 = 0.01;
const SKYBRIG_SUP: f64 = 0.6;

/// Spencer's eccentricity correction (R0/R)² for a day of the year, as
/// gendaylit computes it.
pub fn eccentricity(day_of_year: f64) -> f64 {
    let a = 2.0 * PI * (day_of_year - 1.0) / 365.0;
    1.00011
        + 0.034221 * a.cos()
        + 0.00128 * a.sin()
        + 0.000719 * (2.0 * a).cos()
        + 0.000077 * (2.0 * a).sin()
}

/// Perez et al. (1993) luminance coefficients: 8 clearness bins × 5
/// parameters × 4 terms, in single precision as gendaylit stores them.
#[rustfmt::skip]
const COEFF_PEREZ: [f32; 160] = [
    1.3525,-0.2576,-0.2690,-1.4366,-0.7670,0.0007,1.2734,-0.1233,2.8000,0.6004,1.2375,1.000,1.8734,0.6297,
    0.9738,0.2809,0.0356,-0.1246,-0.5718,0.9938,-1.2219,-0.7730,1.4148,1.1016,-0.2054,0.0367,-3.9128,0.9156,
    6.9750,0.1774,6.4477,-0.1239,-1.5798,-0.5081,-1.7812,0.1080,0.2624,0.0672,-0.2190,-0.4285,-1.1000,-0.2515,
    0.8952,0.0156,0.2782,-0.1812,-4.5000,1.1766,24.7219,-13.0812,-37.7000,34.8438,-5.0000,1.5218,3.9229,
    -2.6204,-0.0156,0.1597,0.4199,-0.5562,-0.5484,-0.6654,-0.2672,0.7117,0.7234,-0.6219,-5.6812,2.6297,
    33.3389,-18.3000,-62.2500,52.0781,-3.5000,0.0016,1.1477,0.1062,0.4659,-0.3296,-0.0876,-0.0329,-0.6000,
    -0.3566,-2.5000,2.3250,0.2937,0.0496,-5.6812,1.8415,21.0000,-4.7656,-21.5906,7.2492,-3.5000,-0.1554,
    1.4062,0.3988,0.0032,0.0766,-0.0656,-0.1294,-1.0156,-0.3670,1.0078,1.4051,0.2875,-0.5328,-3.8500,3.3750,
    14.0000,-0.9999,-7.1406,7.5469,-3.4000,-0.1078,-1.0750,1.5702,-0.0672,0.4016,0.3017,-0.4844,-1.0000,
    0.0211,0.5025,-0.5119,-0.3000,0.1922,0.7023,-1.6317,19.0000,-5.0000,1.2438,-1.9094,-4.0000,0.0250,0.3844,
    0.2656,1.0468,-0.3788,-2.4517,1.4656,-1.0500,0.0289,0.4260,0.3590,-0.3250,0.1156,0.7781,0.0025,31.0625,
    -14.5000,-46.1148,55.3750,-7.2312,0.4050,13.3500,0.6234,1.5000,-0.6426,1.8564,0.5636,
];

/// Clearness bins of the Perez models (lower bounds of bins 1..8 and the top).
const CLEARNESS_BOUNDS: [f64; 9] = [1.0, 1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200, 12.01];

/// gendaylit's 145 sample directions: zenith angles and azimuths in degrees.
fn sample_directions() -> impl Iterator<Item = (f32, f32)> {
    // Rings of 30, 30, 24, 24, 18, 12, 6 and 1 points at 84..0 degrees.
    const RINGS: [(f32, u32); 8] = [
        (84.0, 30),
        (72.0, 30),
        (60.0, 24),
        (48.0, 24),
        (36.0, 18),
        (24.0, 12),
        (12.0, 6),
        (0.0, 1),
    ];
    RINGS.iter().flat_map(|&(theta, n)| {
        let step = 360 / n;
        (0..n).map(move |k| (theta, (k * step) as f32))
    })
}

fn clearness_bin(epsilon: f64) -> usize {
    CLEARNESS_BOUNDS[1..8]
        .iter()
        .take_while(|&&b| epsilon >= b)
        .count()
}

/// The five Perez coefficients for sun zenith `z` (radians), clearness
/// `epsilon` and brightness `delta`.
fn perez_coefficients(z: f64, epsilon: f64, delta: f64) -> [f64; 5] {
    // Perez's own correction for the intermediate bins (Solar Energy 1993).
    let delta = if epsilon > 1.065 && epsilon < 2.8 && delta < 0.2 {
        0.2
    } else {
        delta
    };
    let bin = clearness_bin(epsilon);
    let x = |i: usize, j: usize| f64::from(COEFF_PEREZ[20 * bin + 4 * i + j]);
    let lin = |i: usize| x(i, 0) + x(i, 1) * z + delta * (x(i, 2) + x(i, 3) * z);
    if bin > 0 {
        [lin(0), lin(1), lin(2), lin(3), lin(4)]
    } else {
        [
            lin(0),
            lin(1),
            (delta * (x(2, 0) + x(2, 1) * z)).powf(x(2, 2)).exp() - x(2, 3),
            -(delta * (x(3, 0) + x(3, 1) * z)).exp() + x(3, 2) + delta * x(3, 3),
            lin(4),
        ]
    }
}

/// Perez's relative luminance at zenith angle `zeta` and sun angle `gamma`.
fn perez_relative(c: &[f64; 5], zeta: f64, gamma: f64) -> f64 {
    (1.0 + c[0] * (c[1] / zeta.cos()).exp())
        * (1.0 + c[2] * (c[3] * gamma).exp() + c[4] * gamma.cos() * gamma.cos())
}

/// Perez's luminous efficacy models (Perez et al. 1990): coefficients
/// a, b, c, d per clearness bin.
struct Efficacy {
    a: [f64; 8],
    b: [f64; 8],
    c: [f64; 8],
    d: [f64; 8],
}

const DIFFUSE_EFFICACY: Efficacy = Efficacy {
    a: [
        97.24, 107.22, 104.97, 102.39, 100.71, 106.42, 141.88, 152.23,
    ],
    b: [-0.46, 1.15, 2.96, 5.59, 5.94, 3.83, 1.90, 0.35],
    c: [12.00, 0.59, -5.53, -13.95, -22.75, -36.15, -53.24, -45.27],
    d: [-8.91, -3.95, -8.77, -13.90, -23.74, -28.83, -14.03, -7.98],
};

const DIRECT_EFFICACY: Efficacy = Efficacy {
    a: [57.20, 98.99, 109.83, 110.34, 106.36, 107.19, 105.75, 101.18],
    b: [-4.55, -3.46, -4.90, -5.84, -3.97, -1.25, 0.77, 1.58],
    c: [-2.98, -1.21, -1.71, -1.99, -1.75, -1.51, -1.26, -1.10],
    d: [117.12, 12.38, -8.81, -4.56, -6.16, -26.73, -34.44, -8.29],
};

/// Atmospheric precipitable water (cm) gendaylit assumes: exp(0.07 Td - 0.075)
/// at its default dew point, i.e. 2 cm.
fn precipitable_water() -> f64 {
    (0.07 * 10.97353115f64 - 0.075).exp()
}

/// Diffuse luminous efficacy (lm/W) for clearness, brightness, sun zenith (degrees).
pub fn diffuse_efficacy(epsilon: f64, delta: f64, zenith_deg: f64) -> f64 {
    let k = clearness_bin(epsilon);
    let e = &DIFFUSE_EFFICACY;
    e.a[k]
        + e.b[k] * precipitable_water()
        + e.c[k] * zenith_deg.to_radians().cos()
        + e.d[k] * delta.ln()
}

/// Direct normal luminous efficacy (lm/W), never negative.
pub fn direct_efficacy(epsilon: f64, delta: f64, zenith_deg: f64) -> f64 {
    let k = clearness_bin(epsilon);
    let e = &DIRECT_EFFICACY;
    let v = e.a[k]
        + e.b[k] * precipitable_water()
        + e.c[k] * (5.73 * zenith_deg.to_radians() - 5.0).exp()
        + e.d[k] * delta;
    v.max(0.0)
}

/// gendaylit's air mass (Kasten and Young) for a sun zenith in degrees,
/// capped at the horizon.
fn gendaylit_air_mass(zenith_deg: f64) -> f64 {
    let z = zenith_deg.min(90.0);
    1.0 / (z.to_radians().cos() + 0.15 * ((93.885 - z).ln() * -1.253).exp())
}

/// Perez's sky clearness ε and brightness Δ for a sun zenith angle
/// (degrees), direct normal and diffuse horizontal irradiance (W/m², not
/// negative) and the eccentricity correction, within gendaylit's range
/// limits (Wienold 2009): ε in [1, 12.01), Δ in [0.01, 0.6].
pub fn perez_indices(zenith_deg: f64, direct: f64, diffuse: f64, eccentricity: f64) -> (f64, f64) {
    let m = gendaylit_air_mass(zenith_deg);
    let mut delta = diffuse * m / (SOLAR_CONSTANT_E * eccentricity);
    let z3 = 1.041 * zenith_deg.to_radians().powi(3);
    let mut epsilon = ((diffuse + direct) / diffuse + z3) / (1.0 + z3);
    if epsilon.is_nan() || epsilon < SKYCLEAR_INF {
        epsilon = SKYCLEAR_INF;
    }
    if epsilon > SKYCLEAR_SUP {
        epsilon = SKYCLEAR_SUP - 0.001;
    }
    delta = delta.clamp(SKYBRIG_INF, SKYBRIG_SUP);
    (epsilon, delta)
}

/// gendaylit (Delaunay 1994, Perez 1993) under `-ang alt az -W dir dif`.
///
/// Returns the sky, or a warning and the "error sky" (all zero) that real
/// gendaylit prints in the same situations.
pub fn perez_sky(input: &PerezInput) -> Sky {
    let mut notes = Vec::new();
    let mut altitude = input.altitude;
    if !input.cloudy && altitude > 87f64.to_radians() {
        notes
            .push("warning - sun too close to zenith, reducing altitude to 87 degrees".to_string());
        altitude = 87f64.to_radians();
    }
    let sun_dir = sun_direction(altitude, input.azimuth);
    let zenith_deg = 90.0 - altitude.to_degrees();
    let error_sky = |notes: Vec<String>, why: &str| {
        let mut notes = notes;
        notes.push(format!("warning - {why}, writing gendaylit's error sky"));
        Sky {
            solar_radiance: None,
            sun_dir: sun_direction(input.altitude, input.azimuth),
            sun_angle: 2.0 * HALF_SUN_ANGLE,
            function: SkyFunction::Perez {
                norm: 0.0,
                ground: 0.0,
                coeffs: [0.0; 5],
                sun: sun_direction(input.altitude, input.azimuth),
            },
            ground_ambient: None,
            notes,
            target: 0.0,
        }
    };
    let direct = input.direct_normal.max(0.0);
    let diffuse = input.diffuse_horizontal.max(0.0);
    if direct + diffuse == 0.0 && altitude > 0.0 {
        return error_sky(notes, "zero irradiance at sun altitude > 0");
    }
    if altitude <= 0.0 {
        return error_sky(notes, "sun at or below the horizon");
    }
    if direct > SOLAR_CONSTANT_E {
        return error_sky(notes, "direct irradiance exceeds solar constant");
    }
    let (epsilon, delta) = perez_indices(zenith_deg, direct, diffuse, input.eccentricity);
    notes.push(format!(
        "epsilon, delta, atmospheric precipitable water content : {epsilon:.4} {delta:.4} {:.4} (clearness, brightness, cm)",
        precipitable_water()
    ));
    let (diffuse_lum, direct_lum) = match input.units {
        PerezUnits::Solar => (0.0, 0.0),
        _ => (
            diffuse * diffuse_efficacy(epsilon, delta, zenith_deg),
            direct * direct_efficacy(epsilon, delta, zenith_deg),
        ),
    };
    if input.units != PerezUnits::Solar && direct_lum > SOLAR_CONSTANT_L {
        return error_sky(notes, "direct illuminance exceeds solar constant");
    }
    let z = zenith_deg.to_radians();
    let coeffs = perez_coefficients(z, epsilon, delta);
    if coeffs[1] > 0.0 {
        return error_sky(
            notes,
            &format!("positive Perez parameter B (= {})", coeffs[1]),
        );
    }
    let (target, direct_out) = match input.units {
        PerezUnits::Visible => (diffuse_lum / WHTEFFICACY, direct_lum / WHTEFFICACY),
        PerezUnits::Solar => (diffuse, direct),
        PerezUnits::Luminance => (diffuse_lum, direct_lum),
    };
    let solar_radiance = direct_out / (2.0 * PI * (1.0 - HALF_SUN_ANGLE.to_radians().cos()));
    let with_sun = input.sun && epsilon > 1.0;
    // The ground: gensky's normalisation of the matching CIE sky scaled
    // to Perez's zenith, plus the reflected sun.
    let zenith_rel = perez_relative(&coeffs, 0.0, z);
    let normfactor = if epsilon >= 6.0 {
        normsc(altitude, false) / f2_clear(altitude, sun_dir[2]) / PI
    } else if epsilon > 1.0 {
        normsc(altitude, true) / f2_intermediate(altitude) / PI
    } else {
        0.777778
    };
    let sun_ground = if with_sun {
        6.8e-5 / PI * solar_radiance * sun_dir[2]
    } else {
        0.0
    };
    let ground_of =
        |norm: f64| (zenith_rel * norm * normfactor + sun_ground) * input.ground_reflectance;
    let norm = if input.exact_norm {
        // The emitted function is linear in the normalisation n, through
        // the sky term and through the ground blended in near the horizon:
        // E(n) = n (I_sky + a I_ground) + b I_ground with ground = a n + b.
        let a = zenith_rel * normfactor * input.ground_reflectance;
        let b = sun_ground * input.ground_reflectance;
        let unit_sky = SkyFunction::Perez {
            norm: 1.0,
            ground: 0.0,
            coeffs,
            sun: sun_dir,
        };
        let unit_ground = SkyFunction::Perez {
            norm: 0.0,
            ground: 1.0,
            coeffs,
            sun: sun_dir,
        };
        let i_sky = horizontal_irradiance(&unit_sky, FINE);
        let i_ground = horizontal_irradiance(&unit_ground, FINE);
        (target - b * i_ground) / (i_sky + a * i_ground)
    } else {
        let mut sum = 0.0f64;
        for (theta, phi) in sample_directions() {
            let (t, p) = (f64::from(theta).to_radians(), f64::from(phi).to_radians());
            let c = (z.cos() * t.cos() + z.sin() * t.sin() * p.cos()).min(1.0);
            let lv = perez_relative(&coeffs, t, c.acos()) as f32;
            sum += f64::from(lv) * t.cos();
        }
        target / (sum * (2.0 * PI / 145.0))
    };
    Sky {
        solar_radiance: with_sun.then_some(solar_radiance),
        sun_dir,
        sun_angle: 2.0 * HALF_SUN_ANGLE,
        function: SkyFunction::Perez {
            norm,
            ground: ground_of(norm),
            coeffs,
            sun: sun_dir,
        },
        ground_ambient: None,
        notes,
        target,
    }
}

/// Radiance's `Acos`: the argument clamped to [-1, 1].
fn acos_c(x: f64) -> f64 {
    x.clamp(-1.0, 1.0).acos()
}

/// The brightness our `.cal` files give in direction `d` (unit vector),
/// including the blend into the ground brightness near the horizon.
pub fn sky_value(f: &SkyFunction, d: [f64; 3]) -> f64 {
    let wmean = |a: f64, x: f64, b: f64, y: f64| (a * x + b * y) / (a + b);
    let (wa, wb) = ((d[2] + 1.01).powi(10), (d[2] + 1.01).powi(-10));
    match *f {
        SkyFunction::Cie {
            sky,
            zenith,
            ground,
            f2,
            sun,
        } => {
            let cosg = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
            let gamma = acos_c(cosg);
            let value = match sky {
                CieSky::Clear => {
                    let horizon = if d[2] - 0.01 > 0.0 {
                        1.0 - (-0.32 / d[2]).exp()
                    } else {
                        1.0
                    };
                    zenith * (0.91 + 10.0 * (-3.0 * gamma).exp() + 0.45 * cosg * cosg) * horizon
                        / f2
                }
                CieSky::Overcast => zenith * (1.0 + 2.0 * d[2]) / 3.0,
                CieSky::Uniform => zenith,
                CieSky::Intermediate => {
                    let zt = acos_c(sun[2]);
                    let eta = acos_c(d[2]);
                    zenith
                        * ((1.35 * (5.631 - 3.59 * eta).sin() + 3.12) * (4.396 - 2.6 * zt).sin()
                            + 6.37
                            - eta)
                        / 2.326
                        * (gamma * -0.563 * ((2.629 - eta) * (1.562 - zt) + 0.812)).exp()
                        / f2
                }
            };
            wmean(wa, value, wb, ground)
        }
        SkyFunction::Perez {
            norm,
            ground,
            coeffs: c,
            sun,
        } => {
            let cosg = d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2];
            let gamma = acos_c(cosg);
            let dz = if d[2] - 0.01 > 0.0 { d[2] } else { 0.01 };
            let value = norm
                * (1.0 + c[0] * (c[1] / dz).exp())
                * (1.0 + c[2] * (c[3] * gamma).exp() + c[4] * cosg * cosg);
            wmean(wa, value, wb, ground)
        }
    }
}

/// Quadrature resolution: (zenith steps, azimuth steps) over the hemisphere.
pub type Resolution = (usize, usize);
/// The default: 0.75-degree cells. Against a 0.125-degree reference the
/// error is under 7e-5 of the total on the peakiest skies here (a clear CIE
/// sun at 85 degrees, a Perez clear sun at 5), so a 0.1 % closure is
/// resolved.
pub const FINE: Resolution = (120, 480);

/// Horizontal irradiance of a sky function: ∫ L(d) d_z dω over the upper
/// hemisphere, by the midpoint rule in zenith angle and azimuth.
///
/// The same sum as [`horizontal_irradiance_naive`] over [`sky_value`], but
/// with everything that depends only on the zenith angle (the horizon
/// blend, Perez's gradation term, the CIE horizon and intermediate terms)
/// computed once per ring: a few times faster, equal to rounding.
pub fn horizontal_irradiance(f: &SkyFunction, (nt, np): Resolution) -> f64 {
    let (dt, dp) = (PI / 2.0 / nt as f64, 2.0 * PI / np as f64);
    let sun = match *f {
        SkyFunction::Cie { sun, .. } | SkyFunction::Perez { sun, .. } => sun,
    };
    // Per azimuth: the horizontal part of d·sun divided by sin(theta).
    let q: Vec<f64> = (0..np)
        .map(|k| {
            let (sp, cp) = ((k as f64 + 0.5) * dp).sin_cos();
            cp * sun[0] + sp * sun[1]
        })
        .collect();
    let mut total = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) * dt;
        let (st, ct) = t.sin_cos();
        let (wa, wb) = ((ct + 1.01).powi(10), (ct + 1.01).powi(-10));
        let (sky_w, ground_w) = (wa / (wa + wb), wb / (wa + wb));
        let cosg = |qk: f64| st * qk + ct * sun[2];
        let (sky_sum, ground): (f64, f64) = match *f {
            SkyFunction::Cie {
                sky,
                zenith,
                ground,
                f2,
                ..
            } => match sky {
                CieSky::Clear => {
                    let horizon = if ct - 0.01 > 0.0 {
                        1.0 - (-0.32 / ct).exp()
                    } else {
                        1.0
                    };
                    let a = zenith * horizon / f2;
                    let s: f64 = q
                        .iter()
                        .map(|&qk| {
                            let c = cosg(qk);
                            a * (0.91 + 10.0 * (-3.0 * acos_c(c)).exp() + 0.45 * c * c)
                        })
                        .sum();
                    (s, ground)
                }
                CieSky::Overcast => (np as f64 * zenith * (1.0 + 2.0 * ct) / 3.0, ground),
                CieSky::Uniform => (np as f64 * zenith, ground),
                CieSky::Intermediate => {
                    let zt = acos_c(sun[2]);
                    let eta = acos_c(ct);
                    let a = zenith
                        * ((1.35 * (5.631 - 3.59 * eta).sin() + 3.12) * (4.396 - 2.6 * zt).sin()
                            + 6.37
                            - eta)
                        / 2.326
                        / f2;
                    let k = -0.563 * ((2.629 - eta) * (1.562 - zt) + 0.812);
                    (
                        q.iter().map(|&qk| a * (acos_c(cosg(qk)) * k).exp()).sum(),
                        ground,
                    )
                }
            },
            SkyFunction::Perez {
                norm,
                ground,
                coeffs: c,
                ..
            } => {
                let dz = if ct - 0.01 > 0.0 { ct } else { 0.01 };
                let a = norm * (1.0 + c[0] * (c[1] / dz).exp());
                let s: f64 = q
                    .iter()
                    .map(|&qk| {
                        let g = cosg(qk);
                        a * (1.0 + c[2] * (c[3] * acos_c(g)).exp() + c[4] * g * g)
                    })
                    .sum();
                (s, ground)
            }
        };
        total += (sky_w * sky_sum + ground_w * ground * np as f64) * st * ct;
    }
    total * dt * dp
}

/// [`horizontal_irradiance`] the plain way, every point through
/// [`sky_value`]: the reference the fast sum is tested against.
pub fn horizontal_irradiance_naive(f: &SkyFunction, (nt, np): Resolution) -> f64 {
    let (dt, dp) = (PI / 2.0 / nt as f64, 2.0 * PI / np as f64);
    let mut total = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) * dt;
        let (st, ct) = t.sin_cos();
        let mut ring = 0.0;
        for k in 0..np {
            let (sp, cp) = ((k as f64 + 0.5) * dp).sin_cos();
            ring += sky_value(f, [st * cp, st * sp, ct]);
        }
        total += ring * st * ct;
    }
    total * dt * dp
}

/// The hemisphere check written into every emitted sky: the integrated
/// horizontal diffuse value, the one asked for, and their ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closure {
    /// The sky's horizontal irradiance without its sun, integrated over the hemisphere, in the sky's units.
    pub integrated: f64,
    /// The horizontal diffuse value asked for, in the same units.
    pub target: f64,
}

impl Closure {
    /// Relative error of the sky's normalisation.
    pub fn error(&self) -> f64 {
        if self.target == 0.0 {
            if self.integrated == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            self.integrated / self.target - 1.0
        }
    }
}

/// Integrates a sky and compares it with its target.
pub fn check(sky: &Sky) -> Closure {
    Closure {
        integrated: horizontal_irradiance(&sky.function, FINE),
        target: sky.target,
    }
}

/// A number as Radiance reads it back exactly: the scene writer's own
/// notation (`radscene::num`: shortest round trip, exponent form when very
/// small or large, no `-0`).
pub fn num(x: f64) -> String {
    radscene::num::fmt_f64(x)
}

/// The sky as Radiance primitives, in the order `genrad` writes them: the
/// sun (`light solar` + `source sun`) when it shines, the `brightfunc
/// skyfunc` of the sky's distribution, and with `scene` the glow sources of
/// sky and ground so that it renders. This is the one place that knows the
/// layout: [`write_sky`] prints these, and a CAD exporter linking genrad
/// hands them to the renderer without text. Reals are as printed (no `-0`),
/// so memory and text give the same scene to the bit.
pub fn primitives(sky: &Sky, scene: bool) -> Vec<radscene::Primitive> {
    let prim = radscene::Primitive::generated;
    let mut v = Vec::new();
    if let Some(r) = sky.solar_radiance {
        let d = sky.sun_dir;
        v.push(prim("void", "light", "solar", &[], &[r, r, r]));
        v.push(prim(
            "solar",
            "source",
            "sun",
            &[],
            &[d[0], d[1], d[2], sky.sun_angle],
        ));
    }
    v.push(match &sky.function {
        SkyFunction::Cie {
            sky: t,
            zenith,
            ground,
            f2,
            sun,
        } => {
            let n = f64::from(*t as i32);
            let reals: Vec<f64> = if matches!(t, CieSky::Overcast | CieSky::Uniform) {
                vec![n, *zenith, *ground]
            } else {
                vec![n, *zenith, *ground, *f2, sun[0], sun[1], sun[2]]
            };
            prim(
                "void",
                "brightfunc",
                "skyfunc",
                &["skybr", "skybright.cal"],
                &reals,
            )
        }
        SkyFunction::Perez {
            norm,
            ground,
            coeffs: c,
            sun,
        } => prim(
            "void",
            "brightfunc",
            "skyfunc",
            &["skybright", "perezlum.cal"],
            &[
                *norm, *ground, c[0], c[1], c[2], c[3], c[4], sun[0], sun[1], sun[2],
            ],
        ),
    });
    if scene {
        for (glow, source, dz) in [("skyglow", "sky", 1.0), ("groundglow", "ground", -1.0)] {
            v.push(prim("skyfunc", "glow", glow, &[], &[1.0, 1.0, 1.0, 0.0]));
            v.push(prim(glow, "source", source, &[], &[0.0, 0.0, dz, 180.0]));
        }
    }
    v
}

/// Writes the sky as Radiance scene text (without the provenance line):
/// its notes as comments, then [`primitives`] with numbers that read back
/// exactly. `unit` names the units of the sky's numbers in the comments.
pub fn write_sky(sky: &Sky, closure: Option<&Closure>, scene: bool, out: &mut String, unit: &str) {
    use std::fmt::Write;
    for n in &sky.notes {
        let _ = writeln!(out, "# {n}");
    }
    if let Some(g) = sky.ground_ambient {
        let _ = writeln!(out, "# Ground ambient level: {} per sr in {unit}", num(g));
    }
    if let Some(c) = closure {
        let _ = writeln!(
            out,
            "# hemisphere check: horizontal diffuse {:.6} integrated, {:.6} asked for ({:+.3}%) in {unit}, the sky without its sun",
            c.integrated,
            c.target,
            100.0 * c.error()
        );
    }
    let list = |out: &mut String, n: usize, items: &mut dyn Iterator<Item = String>| {
        let _ = write!(out, "{n}");
        for x in items {
            let _ = write!(out, " {x}");
        }
        out.push('\n');
    };
    for p in primitives(sky, scene) {
        let _ = writeln!(out, "\n{} {} {}", p.modifier, p.ptype, p.ident);
        list(out, p.sargs.len(), &mut p.sargs.iter().cloned());
        out.push_str("0\n");
        list(out, p.rargs.len(), &mut p.rargs.iter().map(|&x| num(x)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_grid_is_gendaylits() {
        let v: Vec<_> = sample_directions().collect();
        assert_eq!(v.len(), 145);
        assert_eq!(v[0], (84.0, 0.0));
        assert_eq!(v[61], (60.0, 15.0));
        assert_eq!(v[144], (0.0, 0.0));
        assert_eq!(v[143], (12.0, 300.0));
    }

    #[test]
    fn quadrature_converges() {
        let f = SkyFunction::Cie {
            sky: CieSky::Overcast,
            zenith: 1.0,
            ground: 0.0,
            f2: 0.0,
            sun: [0.0, 0.0, 1.0],
        };
        // Without the horizon blend the CIE overcast sky gives 7π/9 exactly;
        // the blend toward a black ground takes a little off.
        let e = horizontal_irradiance(&f, FINE);
        let finer = horizontal_irradiance(&f, (480, 1920));
        assert!((e - finer).abs() / e < 1e-4, "{e} {finer}");
        assert!(e < 7.0 * PI / 9.0 && e > 0.99 * 7.0 * PI / 9.0, "{e}");
    }

    #[test]
    fn quadrature_is_exact_for_a_constant_sky() {
        // A uniform sky whose ground equals its zenith is one constant
        // radiance L everywhere above the horizon, horizon blend included:
        // its horizontal irradiance is exactly πL, which pins the
        // integrator's absolute scale (the grid FINE comes out 3e-5 high).
        let f = SkyFunction::Cie {
            sky: CieSky::Uniform,
            zenith: 2.5,
            ground: 2.5,
            f2: 0.0,
            sun: [0.0, 0.0, 1.0],
        };
        let e = horizontal_irradiance(&f, FINE);
        assert!(
            (e - 2.5 * PI).abs() <= 1e-4 * 2.5 * PI,
            "{e} vs {}",
            2.5 * PI
        );
    }

    #[test]
    fn fast_sum_equals_the_plain_one() {
        let sun = sun_direction(0.6, 0.3);
        let fs = [
            SkyFunction::Cie {
                sky: CieSky::Clear,
                zenith: 30.0,
                ground: 40.0,
                f2: 0.84,
                sun,
            },
            SkyFunction::Cie {
                sky: CieSky::Intermediate,
                zenith: 30.0,
                ground: 40.0,
                f2: 2.1,
                sun,
            },
            SkyFunction::Cie {
                sky: CieSky::Overcast,
                zenith: 30.0,
                ground: 10.0,
                f2: 0.0,
                sun,
            },
            SkyFunction::Cie {
                sky: CieSky::Uniform,
                zenith: 30.0,
                ground: 10.0,
                f2: 0.0,
                sun,
            },
            SkyFunction::Perez {
                norm: 35.6,
                ground: 35.1,
                coeffs: [-0.98, -0.19, 21.6, -5.8, 1.32],
                sun,
            },
        ];
        for f in &fs {
            let (a, b) = (
                horizontal_irradiance(f, (60, 240)),
                horizontal_irradiance_naive(f, (60, 240)),
            );
            assert!((a - b).abs() <= 1e-12 * b.abs(), "{f:?}: {a} vs {b}");
        }
    }

    #[test]
    fn numbers_read_back() {
        assert_eq!(num(1.5), "1.5");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(1.6646e7), "16646000");
        assert_eq!(num(2e-6), "2e-6");
        assert_eq!(num(3e16), "3e16");
    }
}

#[cfg(test)]
mod primitive_tests {
    use super::*;
    use crate::{evaluate, sky_for, Generator, Request, SkyType};

    /// The text genrad writes, read back by the scene parser, is the list in
    /// memory to the last bit, for every kind of sky (with and without sun).
    #[test]
    fn written_sky_reads_back_as_its_primitives() {
        let perez = Generator::Gendaylit(PerezUnits::Visible);
        for (sky, generator, hour) in [
            (SkyType::Sunny, Generator::Gensky, 11.0),
            (SkyType::Intermediate, Generator::Gensky, 15.5),
            (SkyType::Overcast, Generator::Gensky, 9.0),
            (SkyType::Uniform, Generator::Gensky, 9.0),
            (SkyType::Sunny, perez, 11.0),
            (SkyType::Sunny, Generator::Gensky, 23.0),
        ] {
            let mut req = Request::perth(6, 4, hour);
            req.sky = sky;
            req.generator = generator;
            let ev = evaluate(&req).unwrap();
            let s = sky_for(&req, &ev).unwrap();
            let mut text = String::new();
            write_sky(&s, None, true, &mut text, "W/m2");
            let back = radscene::parse_str(&text, "sky").unwrap();
            let mem = primitives(&s, true);
            assert_eq!(back.len(), mem.len(), "{sky:?} {hour}");
            assert_eq!(mem.len(), if s.solar_radiance.is_some() { 7 } else { 5 });
            for (a, b) in back.iter().zip(&mem) {
                assert_eq!(
                    (&a.modifier, &a.ptype, &a.ident, &a.sargs),
                    (&b.modifier, &b.ptype, &b.ident, &b.sargs)
                );
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&a.rargs), bits(&b.rargs), "{} of {sky:?}", a.ident);
            }
        }
    }
}
