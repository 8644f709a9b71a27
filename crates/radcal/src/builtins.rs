//! Library functions: those of Radiance's `calfunc.c` and the ones `rtrace`
//! adds (`func.c`: `arg`, `erf`, `erfc`, `source_corr`, `source_theta`,
//! `source_phi`; `noise3.c`: the noise functions).

/// A library function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Lib {
    Acos,
    Arg,
    Asin,
    Atan,
    Atan2,
    Ceil,
    Cos,
    Erf,
    Erfc,
    Exp,
    Floor,
    Fnoise3,
    If,
    Log,
    Log10,
    Max,
    Min,
    Noise3,
    Noise3x,
    Noise3y,
    Noise3z,
    Rand,
    Select,
    Sin,
    SourceCorr,
    SourcePhi,
    SourceTheta,
    Sqrt,
    Tan,
}

const TABLE: &[(&str, Lib)] = &[
    ("acos", Lib::Acos),
    ("arg", Lib::Arg),
    ("asin", Lib::Asin),
    ("atan", Lib::Atan),
    ("atan2", Lib::Atan2),
    ("ceil", Lib::Ceil),
    ("cos", Lib::Cos),
    ("erf", Lib::Erf),
    ("erfc", Lib::Erfc),
    ("exp", Lib::Exp),
    ("floor", Lib::Floor),
    ("fnoise3", Lib::Fnoise3),
    ("if", Lib::If),
    ("log", Lib::Log),
    ("log10", Lib::Log10),
    ("max", Lib::Max),
    ("min", Lib::Min),
    ("noise3", Lib::Noise3),
    ("noise3x", Lib::Noise3x),
    ("noise3y", Lib::Noise3y),
    ("noise3z", Lib::Noise3z),
    ("rand", Lib::Rand),
    ("select", Lib::Select),
    ("sin", Lib::Sin),
    ("source_corr", Lib::SourceCorr),
    ("source_phi", Lib::SourcePhi),
    ("source_theta", Lib::SourceTheta),
    ("sqrt", Lib::Sqrt),
    ("tan", Lib::Tan),
];

impl Lib {
    pub fn lookup(name: &str) -> Option<Lib> {
        TABLE
            .binary_search_by(|(n, _)| (*n).cmp(name))
            .ok()
            .map(|i| TABLE[i].1)
    }

    pub fn name(self) -> &'static str {
        TABLE
            .iter()
            .find(|(_, l)| *l == self)
            .map_or("?", |(n, _)| n)
    }

    /// Arguments the function needs (variadic ones need at least this many).
    pub fn min_args(self) -> usize {
        match self {
            Lib::If => 3,
            Lib::Atan2 | Lib::SourceCorr => 2,
            Lib::Fnoise3 | Lib::Noise3 | Lib::Noise3x | Lib::Noise3y | Lib::Noise3z => 3,
            _ => 1,
        }
    }

    /// Most arguments it uses; `None` if variadic.
    pub fn max_args(self) -> Option<usize> {
        match self {
            Lib::Select | Lib::Min | Lib::Max => None,
            l => Some(l.min_args()),
        }
    }

    /// True if the value depends only on the arguments (Radiance's `':'`
    /// library functions), so calls with constant arguments fold.
    pub fn is_constant(self) -> bool {
        !matches!(
            self,
            Lib::Arg | Lib::SourceCorr | Lib::SourcePhi | Lib::SourceTheta
        )
    }
}

/// Radiance's `rand(x)`: a deterministic hash of `x` into [0, 1). The
/// constants are Radiance's truncated e and pi/4, kept so values agree.
#[allow(clippy::approx_constant)]
pub(crate) fn rand(x: f64) -> f64 {
    let mut x = x;
    x *= 1.0 / (1.0 + x * x) + 2.71828182845904;
    x += 0.785398163397447 - x.floor();
    x = 1e5 / x;
    x - x.floor()
}

/// The error function, to near double precision: the Maclaurin series
/// where it converges quickly, the continued fraction for `erfc` beyond.
pub(crate) fn erf(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x.abs() < 2.5 {
        erf_series(x)
    } else {
        let c = erfc_cf(x.abs());
        if x > 0.0 {
            1.0 - c
        } else {
            c - 1.0
        }
    }
}

pub(crate) fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x < 0.5 {
        1.0 - erf(x)
    } else if x < 2.5 {
        // 1 - series loses digits near 2.5; the continued fraction is still
        // slow there, so use the series for erf and accept ~1e-14 absolute.
        1.0 - erf_series(x)
    } else {
        erfc_cf(x)
    }
}

fn erf_series(x: f64) -> f64 {
    // erf x = 2/sqrt(pi) * sum_n (-1)^n x^(2n+1) / (n! (2n+1))
    let x2 = x * x;
    let mut term = x;
    let mut sum = x;
    let mut n = 0.0;
    loop {
        n += 1.0;
        term *= -x2 / n;
        let add = term / (2.0 * n + 1.0);
        sum += add;
        if add.abs() < 1e-17 * sum.abs() || n > 200.0 {
            break;
        }
    }
    sum * std::f64::consts::FRAC_2_SQRT_PI
}

/// erfc for x >= 2.5 by Lentz's method on the continued fraction
/// erfc x = exp(-x^2)/sqrt(pi) * 1/(x + 1/2/(x + 1/(x + 3/2/(x + ...)))).
fn erfc_cf(x: f64) -> f64 {
    let tiny = 1e-300;
    let mut f = x;
    let mut c = x;
    let mut d = 0.0;
    for k in 1..300 {
        let a = k as f64 * 0.5;
        d = x + a * d;
        if d == 0.0 {
            d = tiny;
        }
        c = x + a / c;
        if c == 0.0 {
            c = tiny;
        }
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (-x * x).exp() / (f * std::f64::consts::PI.sqrt())
}

const NOISE_EPS: f64 = 0.0005;

// Ken Perlin's reference permutation for his improved noise (2002), which
// Radiance's noise3.c uses.
const PERM: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

fn p(i: i32) -> i32 {
    i32::from(PERM[(i & 0xff) as usize])
}

fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

fn grad(hash: i32, x: f64, y: f64, z: f64) -> f64 {
    let h = hash & 15;
    let u = if h < 8 { x } else { y };
    let v = if h < 4 {
        y
    } else if h == 12 || h == 14 {
        x
    } else {
        z
    };
    (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
}

fn perlin(x: f64, y: f64, z: f64) -> f64 {
    // The cell index as C's `(int)x - (x<0)`, saturating rather than
    // overflowing for huge coordinates.
    let cell = |v: f64| (v as i32).wrapping_sub(i32::from(v < 0.0));
    let (xi, yi, zi) = (cell(x), cell(y), cell(z));
    let (x, y, z) = (x - f64::from(xi), y - f64::from(yi), z - f64::from(zi));
    let (xi, yi, zi) = (xi & 0xff, yi & 0xff, zi & 0xff);
    let (u, v, w) = (fade(x), fade(y), fade(z));
    let a = p(xi) + yi;
    let aa = p(a) + zi;
    let ab = p(a + 1) + zi;
    let b = p(xi + 1) + yi;
    let ba = p(b) + zi;
    let bb = p(b + 1) + zi;
    lerp(
        w,
        lerp(
            v,
            lerp(u, grad(p(aa), x, y, z), grad(p(ba), x - 1.0, y, z)),
            lerp(
                u,
                grad(p(ab), x, y - 1.0, z),
                grad(p(bb), x - 1.0, y - 1.0, z),
            ),
        ),
        lerp(
            v,
            lerp(
                u,
                grad(p(aa + 1), x, y, z - 1.0),
                grad(p(ba + 1), x - 1.0, y, z - 1.0),
            ),
            lerp(
                u,
                grad(p(ab + 1), x, y - 1.0, z - 1.0),
                grad(p(bb + 1), x - 1.0, y - 1.0, z - 1.0),
            ),
        ),
    )
}

/// `noise3` (axis 3) and its partial derivatives `noise3x/y/z` (0..2), by
/// the one-sided difference Radiance uses.
pub(crate) fn noise3(x: [f64; 3], axis: usize) -> f64 {
    let f = perlin(x[0], x[1], x[2]);
    if axis == 3 {
        return f;
    }
    let mut y = x;
    y[axis] -= NOISE_EPS;
    (f - perlin(y[0], y[1], y[2])) / NOISE_EPS
}

fn frand(s: i64) -> f64 {
    // C `long` arithmetic, wrapping as the 64-bit original does in practice.
    let s = (s << 13) ^ s;
    let v = s
        .wrapping_mul(s.wrapping_mul(s).wrapping_mul(15731).wrapping_add(789221))
        .wrapping_add(1376312589)
        & 0x7fff_ffff;
    1.0 - v as f64 / 1073741824.0
}

fn frand3(x: i64, y: i64, z: i64) -> f64 {
    frand(
        17i64
            .wrapping_mul(x)
            .wrapping_add(23i64.wrapping_mul(y))
            .wrapping_add(29i64.wrapping_mul(z)),
    )
}

/// Radiance's fractal noise `fnoise3`: midpoint subdivision of the unit
/// cube holding the point down to a resolution of 1/2000.
pub(crate) fn fnoise3(x: [f64; 3]) -> f64 {
    let mut s: i64 = (1.0 / NOISE_EPS) as i64;
    let mut t = [0i64; 3];
    let mut beg = [0i64; 3];
    let mut v = [0i64; 3];
    for i in 0..3 {
        t[i] = (s as f64 * x[i]) as i64;
        beg[i] = (s as f64 * x[i].floor()) as i64;
    }
    let mut fval = [0.0f64; 8];
    for (j, fv) in fval.iter_mut().enumerate() {
        for i in 0..3 {
            v[i] = beg[i];
            if j & (1 << i) != 0 {
                v[i] = v[i].wrapping_add(s);
            }
        }
        *fv = frand3(v[0], v[1], v[2]);
    }
    loop {
        let mut fc: f64 = fval.iter().sum::<f64>() * 0.125;
        s >>= 1;
        if s == 0 {
            return fc;
        }
        let sf = s as f64 * NOISE_EPS;
        let mut branch = 0usize;
        for i in 0..3 {
            v[i] = beg[i].wrapping_add(s);
            if t[i] > v[i] {
                branch |= 1 << i;
            }
        }
        fc += sf * frand3(v[0], v[1], v[2]);
        fval[!branch & 7] = fc;
        for i in 0..3 {
            if branch & (1 << i) != 0 {
                v[i] = v[i].wrapping_add(s);
            } else {
                v[i] = v[i].wrapping_sub(s);
            }
            let mut f = 0.0;
            for (j, fv) in fval.iter().enumerate() {
                if !(j ^ branch) & (1 << i) != 0 {
                    f += fv;
                }
            }
            let f = 0.25 * f + sf * frand3(v[0], v[1], v[2]);
            fval[!(branch ^ (1 << i)) & 7] = f;
            v[i] = beg[i].wrapping_add(s);
        }
        for i in 0..3 {
            let mut j = (i + 1) % 3;
            if branch & (1 << j) != 0 {
                v[j] = v[j].wrapping_add(s);
            } else {
                v[j] = v[j].wrapping_sub(s);
            }
            j = (j + 1) % 3;
            if branch & (1 << j) != 0 {
                v[j] = v[j].wrapping_add(s);
            } else {
                v[j] = v[j].wrapping_sub(s);
            }
            let f = fval[branch & !(1 << i)] + fval[branch | (1 << i)];
            let f = 0.5 * f + sf * frand3(v[0], v[1], v[2]);
            fval[branch ^ (1 << i)] = f;
            let j = (i + 1) % 3;
            v[j] = beg[j].wrapping_add(s);
            let j = (j + 1) % 3;
            v[j] = beg[j].wrapping_add(s);
        }
        for (i, b) in beg.iter_mut().enumerate() {
            if branch & (1 << i) != 0 {
                *b = b.wrapping_add(s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_sorted_for_binary_search() {
        assert!(TABLE.windows(2).all(|w| w[0].0 < w[1].0));
        for (n, l) in TABLE {
            assert_eq!(Lib::lookup(n), Some(*l));
            assert_eq!(l.name(), *n);
        }
        assert_eq!(Lib::lookup("abs"), None);
    }

    #[test]
    fn erf_known_values() {
        // Abramowitz & Stegun table 7.1 and high-precision references.
        let cases = [
            (0.0, 0.0),
            (0.5, 0.520_499_877_813_046_5),
            (1.0, 0.842_700_792_949_714_9),
            (2.0, 0.995_322_265_018_952_7),
            (3.0, 0.999_977_909_503_001_4),
            (-1.0, -0.842_700_792_949_714_9),
        ];
        for (x, e) in cases {
            assert!((erf(x) - e).abs() < 1e-15, "erf({x}) = {} not {e}", erf(x));
        }
        // erfc(3) = 2.209049699858544e-5; erfc(5) = 1.537459794428035e-12
        assert!((erfc(3.0) / 2.209_049_699_858_544e-5 - 1.0).abs() < 1e-13);
        assert!((erfc(5.0) / 1.537_459_794_428_035e-12 - 1.0).abs() < 1e-13);
        assert!((erfc(-1.0) - 1.842_700_792_949_715).abs() < 1e-15);
    }

    #[test]
    fn noise_survives_huge_and_odd_coordinates() {
        for x in [1e300, -1e300, f64::NAN, f64::INFINITY, 9.3e18] {
            let _ = fnoise3([x, 1.0, -x]);
            let _ = noise3([x, 0.5, 2.0], 0);
        }
    }

    #[test]
    fn perlin_is_zero_on_lattice_and_bounded() {
        assert_eq!(noise3([1.0, 2.0, 3.0], 3), 0.0);
        for i in 0..200 {
            let x = [
                i as f64 * 0.173,
                i as f64 * 0.311 - 7.0,
                i as f64 * 0.057 + 3.3,
            ];
            let n = noise3(x, 3);
            assert!(n.abs() <= 1.0, "{n}");
            let f = fnoise3(x);
            assert!(f.is_finite() && f.abs() < 2.0, "{f}");
        }
    }
}
