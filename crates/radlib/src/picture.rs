//! The library's pictures, made by our own code from documented recipes
//! (no scanned or third-party images): colour pictures, bump pictures and
//! 360-degree skies, written as Radiance HDR; and the texdata files a bump
//! picture becomes for real Radiance, which has no `texpict`.
//!
//! Every recipe is deterministic (a hashed lattice noise, no random
//! state), so `radlib generate` rewrites the committed files byte for
//! byte; a test holds it to that. Recipes, in units of one picture tile:
//!
//! * `brick`: running bond, 3 bricks across and 9 courses up (a 675 mm
//!   square tile of 215 x 65 mm bricks with 10 mm joints), each brick's
//!   shade varied by +-12 % and speckled, mortar 2.2 times as light as
//!   brick. Each channel is scaled to mean 1.
//! * `timber`: 4 boards across, growth rings as a sine of the distance
//!   to an off-picture pith, warped by fractal noise; mean 1 per channel.
//! * `marble`: veins `|sin(8 pi x + 6 turbulence)|^0.2` on white; mean 1.
//! * `carpet`: fine fractal noise of 12 % contrast; mean 1.
//! * `brick-bump`: the brick pattern as a height field (mortar 3 mm
//!   below the faces, edges rounded over 2 mm), turned into slopes.
//! * `water-bump`: the sum of six periodic waves of different directions
//!   and lengths, turned into slopes.
//! * `crinkle-bump`: fractal noise (the thesis's crinkly frosted glass).
//! * `sky-midday`, `sky-overcast`, `sky-sunset`, `sky-night`: 2:1
//!   equirectangular skies (as `skymap.cal` reads them): a zenith-to-
//!   horizon gradient, a sun halo, fractal clouds, a ground below.
//!
//! A bump picture holds slopes, not heights: red is `0.5 - k dh/dx` and
//! green `0.5 - k dh/dy` (the normal tilts away from rising ground),
//! clamped to 0..1, with `k` chosen so the steepest slope just fits.

use crate::error::{Error, Loc};
use std::f64::consts::PI;

/// A picture in memory: `w` x `h` linear RGB, rows from the bottom up.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub w: usize,
    /// Height in pixels.
    pub h: usize,
    /// Pixels, row `y` (0 at the bottom) at `y * w`.
    pub px: Vec<[f32; 3]>,
}

impl Image {
    fn from_fn(w: usize, h: usize, mut f: impl FnMut(f64, f64) -> [f64; 3]) -> Image {
        let mut px = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                let c = f((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64);
                px.push(c.map(|v| v as f32));
            }
        }
        Image { w, h, px }
    }

    /// Scales each channel to mean 1 (a colour picture then keeps the
    /// material's data-sheet reflectance on average).
    fn normalise(mut self) -> Image {
        for c in 0..3 {
            let mean: f64 =
                self.px.iter().map(|p| f64::from(p[c])).sum::<f64>() / self.px.len() as f64;
            if mean > 0.0 {
                for p in &mut self.px {
                    p[c] = (f64::from(p[c]) / mean) as f32;
                }
            }
        }
        self
    }

    /// The picture as Radiance HDR bytes (run-length encoded RGBE, standard
    /// orientation, via the `image` crate's encoder).
    pub fn to_hdr(&self) -> Result<Vec<u8>, Error> {
        let mut rows = Vec::with_capacity(self.px.len());
        for y in (0..self.h).rev() {
            for x in 0..self.w {
                rows.push(image::Rgb(self.px[y * self.w + x]));
            }
        }
        let mut out = Vec::new();
        image::codecs::hdr::HdrEncoder::new(&mut out)
            .encode(&rows, self.w, self.h)
            .map_err(|e| Error::File {
                loc: Loc::file("<picture>"),
                message: format!("cannot encode picture: {e}"),
            })?;
        Ok(out)
    }
}

/// The recipes `radlib generate` knows.
pub const RECIPES: &[&str] = &[
    "brick",
    "timber",
    "marble",
    "carpet",
    "brick-bump",
    "water-bump",
    "crinkle-bump",
    "sky-midday",
    "sky-overcast",
    "sky-sunset",
    "sky-night",
];

/// Makes the picture of a recipe, or `None` for an unknown recipe.
pub fn generate(recipe: &str) -> Option<Image> {
    Some(match recipe {
        "brick" => brick(),
        "timber" => timber(),
        "marble" => marble(),
        "carpet" => carpet(),
        "brick-bump" => slopes(&heights(128, 128, brick_height)),
        "water-bump" => slopes(&heights(128, 128, water_height)),
        "crinkle-bump" => slopes(&heights(128, 128, |x, y| fbm(x, y, 8, 5, 2))),
        "sky-midday" => sky(Sky::Midday),
        "sky-overcast" => sky(Sky::Overcast),
        "sky-sunset" => sky(Sky::Sunset),
        "sky-night" => sky(Sky::Night),
        _ => return None,
    })
}

/// A 32-bit hash of lattice point (i, j) and a seed: the noise's only
/// source of randomness.
fn hash(i: i64, j: i64, seed: u32) -> f64 {
    let mut h = (i as u32).wrapping_mul(0x8da6_b343)
        ^ (j as u32).wrapping_mul(0xd816_3841)
        ^ seed.wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    f64::from(h) / f64::from(u32::MAX)
}

/// Value noise in 0..1, periodic with `period` cells over the unit tile.
fn noise(x: f64, y: f64, period: i64, seed: u32) -> f64 {
    let (fx, fy) = (x * period as f64, y * period as f64);
    let (i, j) = (fx.floor() as i64, fy.floor() as i64);
    let (tx, ty) = (fx - i as f64, fy - j as f64);
    let s = |t: f64| t * t * (3.0 - 2.0 * t);
    let at = |a: i64, b: i64| hash(a.rem_euclid(period), b.rem_euclid(period), seed);
    let (sx, sy) = (s(tx), s(ty));
    let top = at(i, j) * (1.0 - sx) + at(i + 1, j) * sx;
    let bot = at(i, j + 1) * (1.0 - sx) + at(i + 1, j + 1) * sx;
    top * (1.0 - sy) + bot * sy
}

/// Fractal noise, -0.5..0.5 roughly, periodic over the tile.
fn fbm(x: f64, y: f64, period: i64, octaves: u32, seed: u32) -> f64 {
    let mut v = 0.0;
    let mut amp = 0.5;
    let mut p = period;
    for o in 0..octaves {
        v += amp * (noise(x, y, p, seed + o) - 0.5);
        amp *= 0.5;
        p *= 2;
    }
    v
}

/// Brick geometry of the tile: (brick index or None in mortar, distance
/// to the nearest joint in metres).
fn brick_at(x: f64, y: f64) -> (Option<(i64, i64)>, f64) {
    let (len, course, joint) = (0.225, 0.075, 0.010);
    let (mx, my) = (x * 0.675, y * 0.675);
    let row = (my / course).floor();
    let shift = if row as i64 % 2 == 1 { len / 2.0 } else { 0.0 };
    let bx = ((mx + shift) / len).floor();
    let ux = (mx + shift) - bx * len;
    let uy = my - row * course;
    let d = (ux - joint / 2.0)
        .min(len - joint / 2.0 - ux)
        .min(uy - joint / 2.0)
        .min(course - joint / 2.0 - uy);
    if d < 0.0 {
        (None, d)
    } else {
        (Some(((bx as i64).rem_euclid(3), row as i64)), d)
    }
}

fn brick() -> Image {
    Image::from_fn(256, 256, |x, y| match brick_at(x, y) {
        (None, _) => {
            let n = 1.0 + 0.3 * fbm(x, y, 64, 3, 7);
            [0.55 * n, 0.52 * n, 0.47 * n]
        }
        (Some((i, j)), _) => {
            let shade = 1.0 + 0.24 * (hash(i, j, 11) - 0.5);
            let speck = 1.0 + 0.35 * fbm(x, y, 32, 4, 3);
            let s = 0.25 * shade * speck;
            [s * 1.0, s * 0.45, s * 0.3]
        }
    })
    .normalise()
}

fn timber() -> Image {
    Image::from_fn(256, 256, |x, y| {
        let board = (x * 4.0).floor();
        let bx = x * 4.0 - board;
        let warp = 0.6 * fbm(x, y, 4, 4, 21 + board as u32);
        let r = ((bx + 2.0 + hash(board as i64, 0, 5)) * 3.0 + warp).abs();
        let ring = 0.5 + 0.5 * (2.0 * PI * 1.5 * r).sin();
        let grain = 1.0 + 0.15 * fbm(x * 0.25, y, 64, 3, 9);
        let joint = if !(0.01..=0.99).contains(&bx) {
            0.5
        } else {
            1.0
        };
        let s =
            (0.75 + 0.25 * ring.powf(3.0)) * grain * joint * (0.9 + 0.2 * hash(board as i64, 1, 6));
        [s, s * 0.7, s * 0.45]
    })
    .normalise()
}

fn marble() -> Image {
    Image::from_fn(256, 256, |x, y| {
        let t = fbm(x, y, 4, 6, 31);
        let v = (2.0 * PI * (x + y) * 2.0 + 12.0 * t).sin().abs().powf(0.2);
        let s = 0.55 + 0.45 * v;
        [s, s * 0.98, s * 0.95]
    })
    .normalise()
}

fn carpet() -> Image {
    Image::from_fn(256, 256, |x, y| {
        let s = 1.0 + 0.24 * fbm(x, y, 64, 3, 41);
        [s, s, s]
    })
    .normalise()
}

fn brick_height(x: f64, y: f64) -> f64 {
    match brick_at(x, y) {
        (None, _) => -0.003,
        (Some((i, j)), d) => {
            // faces rounded over 2 mm at the arrises, faces a little uneven
            let round = (d / 0.002).min(1.0);
            -0.003 * (1.0 - round * (2.0 - round))
                + 0.0004 * hash(i, j, 13)
                + 0.0005 * fbm(x, y, 32, 3, 17)
        }
    }
}

fn water_height(x: f64, y: f64) -> f64 {
    // (kx, ky) whole numbers so the waves tile; amplitude falls with frequency
    const WAVES: [(f64, f64, f64); 6] = [
        (1.0, 2.0, 0.0),
        (3.0, -1.0, 1.3),
        (-2.0, 3.0, 2.1),
        (5.0, 2.0, 0.7),
        (-4.0, -5.0, 4.0),
        (7.0, -3.0, 5.5),
    ];
    WAVES
        .iter()
        .map(|(kx, ky, ph)| (2.0 * PI * (kx * x + ky * y) + ph).sin() / (kx * kx + ky * ky).sqrt())
        .sum()
}

fn heights(w: usize, h: usize, f: impl Fn(f64, f64) -> f64) -> (usize, usize, Vec<f64>) {
    let mut v = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            v.push(f((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64));
        }
    }
    (w, h, v)
}

/// Heights to a bump picture of slopes (periodic central differences).
fn slopes((w, h, v): &(usize, usize, Vec<f64>)) -> Image {
    let (w, h) = (*w, *h);
    let at = |x: usize, y: usize| v[(y % h) * w + (x % w)];
    let mut s = Vec::with_capacity(w * h);
    let mut max: f64 = 0.0;
    for y in 0..h {
        for x in 0..w {
            let dx = (at(x + 1, y) - at(x + w - 1, y)) / 2.0;
            let dy = (at(x, y + 1) - at(x, y + h - 1)) / 2.0;
            max = max.max(dx.abs()).max(dy.abs());
            s.push((dx, dy));
        }
    }
    let k = if max > 0.0 { 0.5 / max } else { 0.0 };
    Image {
        w,
        h,
        px: s
            .iter()
            .map(|(dx, dy)| {
                [
                    (0.5 - k * dx).clamp(0.0, 1.0) as f32,
                    (0.5 - k * dy).clamp(0.0, 1.0) as f32,
                    0.5,
                ]
            })
            .collect(),
    }
}

#[derive(Clone, Copy)]
enum Sky {
    Midday,
    Overcast,
    Sunset,
    Night,
}

fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    let t = t.clamp(0.0, 1.0);
    [
        a[0] + (b[0] - a[0]) * t,
        a[1] + (b[1] - a[1]) * t,
        a[2] + (b[2] - a[2]) * t,
    ]
}

fn sky(kind: Sky) -> Image {
    // (zenith, horizon, ground, sun altitude and azimuth in degrees,
    // halo colour, cloud cover)
    let (zen, hor, ground, sun, halo, cover) = match kind {
        Sky::Midday => (
            [0.18, 0.35, 0.85],
            [0.7, 0.8, 0.95],
            [0.25, 0.23, 0.16],
            (60.0, 90.0),
            [1.0, 0.97, 0.9],
            0.35,
        ),
        Sky::Overcast => (
            [0.75, 0.77, 0.8],
            [0.6, 0.62, 0.65],
            [0.2, 0.21, 0.18],
            (40.0, 90.0),
            [0.0; 3],
            0.95,
        ),
        Sky::Sunset => (
            [0.12, 0.12, 0.35],
            [1.0, 0.5, 0.2],
            [0.08, 0.06, 0.05],
            (2.0, 180.0),
            [1.0, 0.75, 0.4],
            0.25,
        ),
        Sky::Night => (
            [0.004, 0.006, 0.02],
            [0.012, 0.015, 0.03],
            [0.002, 0.002, 0.002],
            (-30.0, 0.0),
            [0.0; 3],
            0.1,
        ),
    };
    let (sa, sz) = (sun.0 * PI / 180.0, sun.1 * PI / 180.0);
    let sd = [sa.cos() * sz.cos(), sa.cos() * sz.sin(), sa.sin()];
    Image::from_fn(512, 256, |u, v| {
        let az = -PI + u * 2.0 * PI;
        let alt = -PI / 2.0 + v * PI;
        let d = [alt.cos() * az.cos(), alt.cos() * az.sin(), alt.sin()];
        if alt < 0.0 {
            let n = 1.0 + 0.3 * fbm(u, v, 64, 3, 51);
            return ground.map(|g| g * n);
        }
        let mut c = mix(hor, zen, (alt / (PI / 2.0)).powf(0.5));
        let cosg = (d[0] * sd[0] + d[1] * sd[1] + d[2] * sd[2]).clamp(-1.0, 1.0);
        let g = cosg.acos();
        let glow = 2.0 * (-g * 4.0).exp() + if g < 0.0093 { 50.0 } else { 0.0 };
        c = [
            c[0] + halo[0] * glow,
            c[1] + halo[1] * glow,
            c[2] + halo[2] * glow,
        ];
        // clouds: fractal noise stretched towards the horizon
        let cl = fbm(u, (v - 0.5).sqrt() * 0.5, 8, 6, 61) + 0.5;
        let t = ((cl - (1.0 - cover)) / 0.15).clamp(0.0, 1.0);
        let cloud = match kind {
            Sky::Sunset => [0.9, 0.45, 0.35],
            Sky::Night => [0.01, 0.01, 0.015],
            Sky::Overcast => [0.8 + 0.2 * cl, 0.8 + 0.2 * cl, 0.82 + 0.2 * cl],
            Sky::Midday => [0.95, 0.95, 0.95],
        };
        c = mix(c, cloud, t);
        if let Sky::Night = kind {
            let (i, j) = ((u * 512.0) as i64, (v * 256.0) as i64);
            if hash(i, j, 71) > 0.996 && t < 0.5 {
                let b = 0.2 + hash(i, j, 72) * 0.8;
                c = [c[0] + b, c[1] + b, c[2] + b * 1.1];
            }
        }
        c
    })
}

/// The two texdata files of a bump picture (red, then green), as Radiance
/// data text: each channel at the pixel centres, the first column and row
/// repeated after the last, so interpolation tiles without a seam.
/// `pict` is the decoded picture (rows bottom-up, as
/// [`radcal::data::DataArray`] holds a picture).
pub fn texdata_files(pict: &radcal::data::DataArray) -> Result<[String; 2], Error> {
    let bad = |m: &str| Error::File {
        loc: Loc::file("<bump picture>"),
        message: m.to_string(),
    };
    if pict.dims.len() != 2 || pict.nchan != 3 {
        return Err(bad("a bump picture must be a 2-D colour picture"));
    }
    let (ny, nx) = (pict.dims[0].ne, pict.dims[1].ne);
    if nx == 0 || ny == 0 || pict.values.len() != nx * ny * 3 {
        return Err(bad("a bump picture's pixels do not fill its resolution"));
    }
    let (ys, xs) = (pict.dims[0].siz, pict.dims[1].siz);
    let mut out = [String::new(), String::new()];
    for (chan, text) in out.iter_mut().enumerate() {
        use std::fmt::Write as _;
        let _ = writeln!(text, "2");
        let _ = writeln!(
            text,
            "{} {} {}",
            0.5 * ys / ny as f64,
            (ny as f64 + 0.5) * ys / ny as f64,
            ny + 1
        );
        let _ = writeln!(
            text,
            "{} {} {}",
            0.5 * xs / nx as f64,
            (nx as f64 + 0.5) * xs / nx as f64,
            nx + 1
        );
        for j in 0..=ny {
            let mut line = String::new();
            for i in 0..=nx {
                let v = pict.values[((j % ny) * nx + (i % nx)) * 3 + chan];
                if i > 0 {
                    line.push(' ');
                }
                let _ = write!(line, "{:.4}", v);
            }
            let _ = writeln!(text, "{line}");
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_pictures_average_one() {
        for r in ["brick", "timber", "marble", "carpet"] {
            let im = generate(r).unwrap();
            for c in 0..3 {
                let m: f64 =
                    im.px.iter().map(|p| f64::from(p[c])).sum::<f64>() / im.px.len() as f64;
                assert!((m - 1.0).abs() < 1e-4, "{r} channel {c}: mean {m}");
            }
        }
    }

    #[test]
    fn noise_tiles() {
        for (x, y) in [(0.1, 0.2), (0.77, 0.05)] {
            assert!((fbm(x, y, 4, 5, 1) - fbm(x + 1.0, y - 1.0, 4, 5, 1)).abs() < 1e-12);
        }
    }

    #[test]
    fn bump_pictures_centre_on_half() {
        for r in ["brick-bump", "water-bump", "crinkle-bump"] {
            let im = generate(r).unwrap();
            let m: f64 = im.px.iter().map(|p| f64::from(p[0])).sum::<f64>() / im.px.len() as f64;
            // slopes of a periodic height field average to zero
            assert!((m - 0.5).abs() < 0.01, "{r}: mean red {m}");
            assert!(im
                .px
                .iter()
                .all(|p| p.iter().all(|v| (0.0..=1.0).contains(v))));
        }
    }

    #[test]
    fn texdata_repeats_the_first_column_and_row() {
        let im = generate("water-bump").unwrap();
        let bytes = im.to_hdr().unwrap();
        let pict = radcal::picture::parse_hdr(&bytes, "w.hdr").unwrap();
        let [u, _v] = texdata_files(&pict).unwrap();
        let lines: Vec<&str> = u.lines().collect();
        assert_eq!(lines[0], "2");
        assert_eq!(lines[1], "0.00390625 1.00390625 129");
        let first: Vec<&str> = lines[3].split(' ').collect();
        assert_eq!(first.len(), 129);
        assert_eq!(first[0], first[128]);
        assert_eq!(lines[3], lines[3 + 128]);
        // the value is the picture's red at pixel (0, 0), bottom left
        let red00 = f64::from(im.px[0][0]);
        let got: f64 = first[0].parse().unwrap();
        assert!((got - red00).abs() < 0.004, "{got} vs {red00}");
    }
}
