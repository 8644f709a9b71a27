//! Tone mapping for a display, and PNG output.
//!
//! Two operators, both ending with Radiance's display encoding (each
//! channel clipped to 1 and raised to 1/2.2, as `ra_tiff`, `ra_ppm` and
//! `ximage` do by default):
//!
//! * [`Operator::Exposure`]: every channel times one factor, as `pfilt -1
//!   -e`; without a factor, `pfilt`'s own default: 0.5 over the mean
//!   `bright()` of the pixels below 100 (its `-h` hot level).
//! * [`Operator::Human`]: what a person standing there would see, after
//!   `pcond -h` (Ward Larson, Rushmeier and Piatko 1997): the histogram of log
//!   world luminance is flattened so the display's range goes where the
//!   picture has pixels, but never to more contrast than the eye's threshold
//!   (Ferwerda et al. 1996) allows; below 5.62 cd/m2 colour fades into
//!   scotopic grey (mesopic range down to 0.00562 cd/m2). A picture that
//!   fits the display's range is scaled linearly so that its log-mean
//!   luminance has the visibility it had in the world. Unlike pcond we
//!   build the histogram from every pixel (no 1-degree foveal averaging),
//!   and we add no veiling glare nor loss of acuity.

use crate::{check, luminance, EncodeError, Error, Image};

/// A tone-mapping operator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Operator {
    /// Multiply by this factor (`pfilt -1 -e`); `None`: pfilt's automatic
    /// exposure.
    Exposure(Option<f64>),
    /// `pcond -h` in spirit: human contrast sensitivity and colour loss.
    Human {
        /// Display maximum luminance, cd/m2 (pcond `-u`, default 100).
        ldmax: f64,
        /// Display dynamic range (pcond `-d`, default 100).
        lddyn: f64,
    },
}

impl Operator {
    /// The human operator with pcond's default display (100 cd/m2, 100:1).
    pub const HUMAN: Operator = Operator::Human {
        ldmax: 100.0,
        lddyn: 100.0,
    };
}

/// Parses an exposure as `pfilt -e` does: `+N` or `-N` are f-stops (times
/// 2^N), a plain number is a factor. `None` for anything else or a factor
/// outside pfilt's [1e-20, 1e20].
pub fn parse_exposure(s: &str) -> Option<f64> {
    let d = if s.starts_with('+') || s.starts_with('-') {
        2f64.powf(s.parse::<f64>().ok()?)
    } else {
        s.parse::<f64>().ok()?
    };
    (1e-20..=1e20).contains(&d).then_some(d)
}

/// pfilt's automatic exposure: 0.5 over the mean brightness of pixels
/// brighter than 0 and below 100.
pub fn auto_exposure(img: &Image) -> f64 {
    let (mut sum, mut n) = (0.0, 0u64);
    for p in &img.pixels {
        let b = crate::brightness(*p);
        if b > 0.0 && b < 100.0 {
            sum += b;
            n += 1;
        }
    }
    if n == 0 || sum <= 0.0 {
        1.0
    } else {
        0.5 / (sum / n as f64)
    }
}

/// Display values in [0, 1] (linear, before gamma) for every pixel. `inpexp`
/// is the exposure already in the file's values (1 for a fresh render).
pub fn map(img: &Image, inpexp: f64, op: Operator) -> Vec<[f32; 3]> {
    match op {
        Operator::Exposure(e) => {
            let m = e.unwrap_or_else(|| auto_exposure(img)) as f32;
            img.pixels
                .iter()
                .map(|p| [p[0] * m, p[1] * m, p[2] * m])
                .collect()
        }
        Operator::Human { ldmax, lddyn } => human(img, inpexp, ldmax, lddyn),
    }
}

const HISTRES: usize = 100;
const LMIN: f64 = 1e-7;
const LMAX: f64 = 1e7;
const CVRATIO: f64 = 0.025;
const FTINY: f64 = 1e-6;
const BOT_MESOPIC: f64 = 5.62e-3;
const TOP_MESOPIC: f64 = 5.62;

/// Human threshold contrast dL at adaptation luminance La (cd/m2),
/// Ferwerda et al. 1996 as pcond's `htcontrs`.
pub fn threshold_contrast(la: f64) -> f64 {
    if la < 1.148e-4 {
        return 1.38e-3;
    }
    let l = la.log10();
    let d = if l < -1.44 {
        (0.405 * l + 1.6).powf(2.18) - 2.86
    } else if l < -0.0184 {
        l - 0.395
    } else if l < 1.9 {
        (0.249 * l + 0.65).powf(2.7) - 0.72
    } else {
        l - 1.255
    };
    10f64.powf(d)
}

struct Hist {
    bwmin: f64,
    bwmax: f64,
    cumf: [f64; HISTRES + 1],
    bdmin: f64,
    bdmax: f64,
}

impl Hist {
    fn cf(&self, b: f64) -> f64 {
        let x = HISTRES as f64 * (b - self.bwmin) / (self.bwmax - self.bwmin);
        let i = (x as usize).min(HISTRES - 1);
        let f = x - i as f64;
        self.cumf[i] * (1.0 - f) + self.cumf[i + 1] * f
    }

    /// World luminance to display log luminance.
    fn blw(&self, lw: f64) -> f64 {
        if lw <= LMIN || lw.ln() <= self.bwmin + FTINY {
            return self.bdmin;
        }
        let b = lw.ln();
        if b >= self.bwmax - FTINY {
            return self.bdmax;
        }
        self.bdmin + self.cf(b) * (self.bdmax - self.bdmin)
    }

    fn clampf(&self, lw: f64) -> f64 {
        let blw = self.blw(lw);
        let ratio = threshold_contrast(blw.exp()) / threshold_contrast(lw);
        ratio / (blw.exp() * (self.bdmax - self.bdmin) / lw)
    }
}

fn human(img: &Image, inpexp: f64, ldmax: f64, lddyn: f64) -> Vec<[f32; 3]> {
    let inpexp = if inpexp > 0.0 { inpexp } else { 1.0 };
    // Mesopic colour loss first, as pcond's scotscan (file units).
    let px: Vec<[f32; 3]> = img
        .pixels
        .iter()
        .map(|p| {
            let lw = luminance(*p) / inpexp;
            let incolor = ((lw - BOT_MESOPIC) / (TOP_MESOPIC - BOT_MESOPIC)).clamp(0.0, 1.0);
            if incolor >= 1.0 - FTINY {
                return *p;
            }
            // scotopic luminance over the scotopic/photopic ratio of white (SWNORM)
            // comes back to these weights in photopic units
            let s =
                (1.0 - incolor) * (0.062 * p[0] as f64 + 0.608 * p[1] as f64 + 0.330 * p[2] as f64);
            let k = incolor as f32;
            let s = s as f32;
            [p[0] * k + s, p[1] * k + s, p[2] * k + s]
        })
        .collect();
    let lum: Vec<f64> = px.iter().map(|p| luminance(*p) / inpexp).collect();
    let (bdmin, bdmax) = ((ldmax / lddyn).ln(), ldmax.ln());
    let (mut lwmin, mut lwmax) = (f64::INFINITY, 0.0f64);
    for &l in &lum {
        lwmin = lwmin.min(l);
        lwmax = lwmax.max(l);
    }
    let black = || vec![[0.0f32; 3]; px.len()];
    if lwmax <= LMIN {
        return black();
    }
    lwmax = (lwmax * 1.01).min(LMAX);
    let bwmax = lwmax.ln();
    let bwmin = if lwmin < LMIN {
        lwmin = LMIN;
        LMIN.ln()
    } else {
        let b = bwmax - (bwmax - lwmin.ln()) * HISTRES as f64 / (HISTRES as f64 - 1.0);
        lwmin = b.exp();
        b
    };
    let mut hist = [0.0f64; HISTRES];
    let (mut bwavg, mut histot) = (0.0, 0.0);
    for &l in &lum {
        if l < lwmin + FTINY || l >= lwmax - FTINY {
            continue;
        }
        let b = l.ln();
        let i = ((HISTRES as f64 * (b - bwmin) / (bwmax - bwmin)) as usize).min(HISTRES - 1);
        hist[i] += 1.0;
        bwavg += b;
        histot += 1.0;
    }
    if histot > 0.0 {
        bwavg /= histot;
    } else {
        bwavg = 0.5 * (bwmin + bwmax);
    }
    if lwmin > LMIN + FTINY {
        hist[1] *= 0.5;
        hist[0] += hist[1];
    }
    let linear = |bwavg: f64| -> Vec<[f32; 3]> {
        let mid = (0.5 * (bdmax + bdmin)).exp();
        let scalef = threshold_contrast(mid) / threshold_contrast(bwavg.exp())
            * crate::WHITE_EFFICACY
            / (inpexp * ldmax);
        let s = scalef as f32;
        px.iter().map(|p| [p[0] * s, p[1] * s, p[2] * s]).collect()
    };
    if bwmax - bwmin <= bdmax - bdmin || histot <= 0.0 {
        return linear(bwavg);
    }
    // Histogram adjustment: clip bins to the contrast-threshold ceiling
    // until little is trimmed (pcond's mkbrmap).
    let mut h = Hist {
        bwmin,
        bwmax,
        cumf: [0.0; HISTRES + 1],
        bdmin,
        bdmax,
    };
    let mut modhist = hist;
    let s = (bwmax - bwmin) / HISTRES as f64;
    for _ in 0..1000 {
        let mhistot: f64 = modhist.iter().sum();
        let mut sum = 0.0;
        for (c, m) in h.cumf.iter_mut().zip(&modhist) {
            *c = sum / mhistot;
            sum += m;
        }
        h.cumf[HISTRES] = 1.0;
        if mhistot <= histot * CVRATIO {
            return linear(bwavg);
        }
        let tdb = mhistot * s;
        let mut trimmings = 0.0;
        for (i, m) in modhist.iter_mut().enumerate() {
            let b = bwmin + (i as f64 + 0.5) * s;
            let ceiling = tdb * h.clampf(b.exp());
            if *m > ceiling {
                trimmings += *m - ceiling;
                *m = ceiling;
            }
        }
        if trimmings <= mhistot * CVRATIO {
            break;
        }
    }
    let ldmin = ldmax / lddyn;
    px.iter()
        .zip(&lum)
        .map(|(p, &lw)| {
            if lw < LMIN {
                return [0.0; 3];
            }
            let ld = h.blw(lw).exp();
            let mult =
                ((ld - ldmin) / (ldmax - ldmin) / (lw * inpexp) * crate::WHITE_EFFICACY) as f32;
            [p[0] * mult, p[1] * mult, p[2] * mult]
        })
        .collect()
}

/// Radiance's display encoding of a linear value: clipped to [0, 1], gamma
/// 2.2, 8 bits.
pub fn display_byte(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0) as f64;
    (v.powf(1.0 / 2.2) * 255.0 + 0.5).floor().min(255.0) as u8
}

/// The picture tone-mapped and encoded as an 8-bit RGB PNG.
pub fn encode_png(img: &Image, inpexp: f64, op: Operator) -> Result<Vec<u8>, Error> {
    check(img)?;
    let mapped = map(img, inpexp, op);
    let mut raw = Vec::with_capacity(mapped.len() * 3);
    for p in &mapped {
        raw.extend(p.iter().map(|&v| display_byte(v)));
    }
    let (w, h) = (img.width as u32, img.height as u32);
    let buf = image::RgbImage::from_raw(w, h, raw).ok_or(Error::Encode(EncodeError::Size {
        width: img.width,
        height: img.height,
    }))?;
    let mut out = std::io::Cursor::new(Vec::new());
    buf.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| Error::Encode(EncodeError::Png(e.to_string())))?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposure_is_parsed_as_pfilt_does() {
        assert_eq!(parse_exposure("+2"), Some(4.0));
        assert_eq!(parse_exposure("-1"), Some(0.5));
        assert_eq!(parse_exposure("0.25"), Some(0.25));
        assert_eq!(parse_exposure("0"), None);
        assert_eq!(parse_exposure("x"), None);
    }

    #[test]
    fn auto_exposure_puts_the_mean_at_one_half() {
        let mut img = Image::new(2, 1);
        img.set(0, 0, [1.0; 3]);
        img.set(1, 0, [3.0; 3]);
        assert!((auto_exposure(&img) - 0.25).abs() < 1e-12);
        let m = map(&img, 1.0, Operator::Exposure(None));
        assert!((m[0][0] - 0.25).abs() < 1e-6 && (m[1][0] - 0.75).abs() < 1e-6);
    }

    #[test]
    fn threshold_contrast_follows_ferwerda() {
        // cone regime above 79 cd/m2: dL = La 10^-1.255 (Weber's law)
        assert!((threshold_contrast(1000.0) / 1000.0 - 10f64.powf(-1.255)).abs() < 1e-12);
        assert_eq!(threshold_contrast(1e-6), 1.38e-3);
    }

    #[test]
    fn human_operator_keeps_order_and_fills_the_display() {
        // Six decades (0.01 to 10^4 cd/m2) on a 100:1 display: the histogram
        // is adjusted, the brightest pixel reaches the display's top.
        let mut img = Image::new(1000, 1);
        for x in 0..1000 {
            let v = 0.01 * 10f32.powf(6.0 * x as f32 / 1000.0) / 179.0;
            img.set(x, 0, [v, v, v]);
        }
        let m = map(&img, 1.0, Operator::HUMAN);
        for x in 1..1000 {
            assert!(m[x][1] >= m[x - 1][1], "not monotonic at {x}");
        }
        assert!(m[999][1] > 0.95 && m[999][1] <= 1.0 + 1e-3, "{}", m[999][1]);
        assert!(m[0][1] < 0.01);
        // grey stays grey in the photopic range
        assert!((m[900][0] - m[900][2]).abs() < 1e-6);
    }

    #[test]
    fn dark_scenes_lose_colour() {
        let mut img = Image::new(2, 1);
        img.set(0, 0, [1e-5, 0.0, 0.0]); // red, far below the mesopic range
        img.set(1, 0, [1.0, 1.0, 1.0]);
        let m = map(&img, 1.0, Operator::HUMAN);
        assert!(m[0][1] > 0.0 && (m[0][0] - m[0][1]).abs() <= 1e-6 * m[0][0].max(1e-30));
    }

    #[test]
    fn png_reads_back_with_the_image_crate() {
        let mut img = Image::new(4, 3);
        img.set(1, 1, [0.5, 0.25, 1.0]);
        let bytes = encode_png(&img, 1.0, Operator::Exposure(Some(1.0))).unwrap();
        let back = image::load_from_memory(&bytes).unwrap().to_rgb8();
        assert_eq!(back.dimensions(), (4, 3));
        let p = back.get_pixel(1, 1);
        assert_eq!(p.0, [display_byte(0.5), display_byte(0.25), 255]);
        assert_eq!(back.get_pixel(0, 0).0, [0, 0, 0]);
    }
}
