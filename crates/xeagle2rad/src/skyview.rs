//! The sky preview: an angular fisheye of the sky's luminance for the
//! daylight panel's date, time and site, rendered by the bundled renderer
//! from genrad's own sky description.

use crate::options::Options;
use crate::stages::{self, StageError};

fn err(m: impl std::fmt::Display) -> StageError {
    StageError {
        stage: "sky",
        message: m.to_string(),
    }
}

/// Colour ramp from dark blue through green to yellow (readable in grey
/// too: luminance rises monotonically).
fn ramp(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.05, 0.03, 0.25],
        [0.15, 0.30, 0.60],
        [0.15, 0.60, 0.55],
        [0.55, 0.80, 0.25],
        [0.99, 0.92, 0.15],
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mut out = [0u8; 3];
    for (k, o) in out.iter_mut().enumerate() {
        *o = (255.0 * (STOPS[i][k] * (1.0 - f) + STOPS[i + 1][k] * f)).round() as u8;
    }
    out
}

/// A `size` x `size` PNG of the sky seen from below, zenith at the centre,
/// north up and east left (as a photograph of the sky), luminance on a log
/// ramp; with the lowest and highest sky luminance (cd/m2) it spans.
pub fn fisheye_png(o: &Options, size: u32) -> Result<(Vec<u8>, f64, f64), StageError> {
    let when = if o.use_today {
        crate::run::site_now(o.meridian)
    } else {
        (o.month, o.day, o.hour, o.minute)
    };
    let req = stages::genrad_request(
        o,
        when.0,
        when.1,
        f64::from(when.2) + f64::from(when.3) / 60.0,
    );
    let (text, _) = stages::sky(&req)?;
    let prims = radscene::parse_str(&text, "sky").map_err(err)?;
    let opts = radtrace::trace::Options {
        dv: true,
        ..radtrace::trace::Options::default()
    };
    let renderer = radtrace::Renderer::new(&prims, opts).map_err(err)?;
    let n = size as usize;
    let mut lum = vec![f64::NAN; n * n];
    for j in 0..n {
        for i in 0..n {
            let x = 2.0 * (i as f64 + 0.5) / n as f64 - 1.0;
            let y = 1.0 - 2.0 * (j as f64 + 0.5) / n as f64;
            let r = (x * x + y * y).sqrt();
            if r > 1.0 {
                continue;
            }
            let theta = r * std::f64::consts::FRAC_PI_2;
            // Seen from below: east (+x of the model) is on the left.
            let az = (-x).atan2(y);
            let d = glam::DVec3::new(
                theta.sin() * az.sin(),
                theta.sin() * az.cos(),
                theta.cos().max(1e-6),
            );
            let v = renderer
                .radiance(glam::DVec3::ZERO, d.normalize(), (j * n + i) as u64, 0)
                .map_err(err)?;
            lum[j * n + i] = 179.0 * (0.265 * v.x + 0.670 * v.y + 0.065 * v.z);
        }
    }
    let lit: Vec<f64> = lum
        .iter()
        .copied()
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    let lo = lit.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = lit.iter().copied().fold(0.0, f64::max);
    let mut img = image::RgbaImage::new(size, size);
    for (k, px) in img.pixels_mut().enumerate() {
        let v = lum[k];
        *px = if v.is_nan() {
            image::Rgba([0, 0, 0, 0])
        } else if v <= 0.0 || hi <= lo {
            // A black sky (sun down) or one luminance everywhere.
            let c = ramp(if v > 0.0 { 1.0 } else { 0.0 });
            image::Rgba([c[0], c[1], c[2], 255])
        } else {
            let c = ramp((v.ln() - lo.ln()) / (hi.ln() - lo.ln()));
            image::Rgba([c[0], c[1], c[2], 255])
        };
    }
    let mut png = Vec::new();
    image::DynamicImage::ImageRgba8(img)
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(err)?;
    Ok((png, if lit.is_empty() { 0.0 } else { lo }, hi))
}
