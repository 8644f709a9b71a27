//! Pictures as `colorpict` sees them: Radiance HDR files (RGBE pixels, flat
//! or run-length encoded scanlines, any of the eight orientations) read
//! here, PNG and JPEG through the `image` crate.
//!
//! A picture becomes a 2-D [`DataArray`] of three channels, rows from the
//! bottom of the image up, scaled as Radiance's `getpict` does: the shorter
//! side spans 0 to 1 (times the pixel aspect ratio), so `(x, y)` picture
//! coordinates in a `.cal` file mean the same as in `rtrace`.

use std::path::Path;

use crate::data::{DataArray, DataError, Dim};

fn err(file: &str, msg: impl Into<String>) -> DataError {
    DataError {
        file: file.to_string(),
        line: 0,
        col: 0,
        message: msg.into(),
    }
}

/// Read a picture file: Radiance HDR by its header, PNG or JPEG by content.
pub fn read_picture(path: &Path) -> Result<DataArray, DataError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| err(&name, format!("cannot read picture: {e}")))?;
    if bytes.starts_with(b"#?") || looks_like_radiance(&bytes) {
        return parse_hdr(&bytes, &name);
    }
    read_8bit(&bytes, &name)
}

fn looks_like_radiance(b: &[u8]) -> bool {
    let head = &b[..b.len().min(4096)];
    head.windows(7).any(|w| w == b"FORMAT=")
}

/// A Radiance picture from its bytes.
pub fn parse_hdr(bytes: &[u8], name: &str) -> Result<DataArray, DataError> {
    let mut pos = 0;
    let mut aspect = 1.0f64;
    let mut line_no = 0;
    // Header: lines up to an empty one.
    loop {
        let Some(nl) = bytes[pos..].iter().position(|&c| c == b'\n') else {
            return Err(err(
                name,
                "bad picture: the header never ends (no empty line)",
            ));
        };
        let line = &bytes[pos..pos + nl];
        pos += nl + 1;
        line_no += 1;
        if line.is_empty() {
            break;
        }
        let text = String::from_utf8_lossy(line);
        if let Some(f) = text.strip_prefix("FORMAT=") {
            let f = f.trim();
            if f != "32-bit_rle_rgbe" {
                return Err(DataError {
                    file: name.to_string(),
                    line: line_no,
                    col: 8,
                    message: format!(
                        "picture format '{f}' is not supported, expected '32-bit_rle_rgbe'"
                    ),
                });
            }
        } else if let Some(a) = text.strip_prefix("PIXASPECT=") {
            match a.trim().parse::<f64>() {
                Ok(v) if v > 0.0 => aspect *= v,
                _ => {
                    return Err(DataError {
                        file: name.to_string(),
                        line: line_no,
                        col: 11,
                        message: format!("bad PIXASPECT '{}'", a.trim()),
                    });
                }
            }
        }
    }
    let Some(nl) = bytes[pos..].iter().position(|&c| c == b'\n') else {
        return Err(err(name, "bad picture: no resolution line"));
    };
    let res = String::from_utf8_lossy(&bytes[pos..pos + nl]).to_string();
    pos += nl + 1;
    let r = Resolution::parse(&res).ok_or_else(|| {
        err(
            name,
            format!("bad picture resolution line '{}'", res.trim()),
        )
    })?;
    let (sl, ns) = if r.ymajor { (r.xr, r.yr) } else { (r.yr, r.xr) };
    let total =
        r.xr.checked_mul(r.yr)
            .filter(|t| *t <= 100_000_000)
            .ok_or_else(|| err(name, "picture too large"))?;
    let mut values = vec![0f32; total * 3];
    let mut scan = vec![[0u8; 4]; sl];
    for y in 0..ns {
        pos = read_scanline(bytes, pos, &mut scan).ok_or_else(|| {
            err(
                name,
                format!(
                    "bad picture: scanline {} of {ns} is short or corrupt",
                    y + 1
                ),
            )
        })?;
        for (x, px) in scan.iter().enumerate() {
            let (col, row) = r.pixel_to_grid(x, y);
            let i = (row * r.xr + col) * 3;
            for c in 0..3 {
                values[i + c] = rgbe_value(px[c], px[3]);
            }
        }
    }
    Ok(DataArray {
        dims: picture_dims(r.xr, r.yr, aspect),
        nchan: 3,
        values,
    })
}

/// The value of one RGBE component: (m + 1/2) 2^(e - 136), 0 if e is 0.
fn rgbe_value(m: u8, e: u8) -> f32 {
    if e == 0 {
        0.0
    } else {
        ((f64::from(m) + 0.5) * 2f64.powi(i32::from(e) - 136)) as f32
    }
}

fn picture_dims(xr: usize, yr: usize, aspect: f64) -> Vec<Dim> {
    let (ysiz, xsiz) = if (xr as f64) <= yr as f64 * aspect {
        (aspect * yr as f64 / xr as f64, 1.0)
    } else {
        (1.0, xr as f64 / yr as f64 / aspect)
    };
    vec![
        Dim {
            org: 0.0,
            siz: ysiz,
            ne: yr,
            points: None,
        },
        Dim {
            org: 0.0,
            siz: xsiz,
            ne: xr,
            points: None,
        },
    ]
}

struct Resolution {
    xr: usize,
    yr: usize,
    ymajor: bool,
    xdecr: bool,
    ydecr: bool,
}

impl Resolution {
    /// `-Y 480 +X 640` and the other seven orientations.
    fn parse(s: &str) -> Option<Resolution> {
        let w: Vec<&str> = s.split_whitespace().collect();
        if w.len() != 4 {
            return None;
        }
        let axis = |t: &str| -> Option<(bool, char)> {
            let mut c = t.chars();
            let sign = c.next()?;
            let ax = c.next()?;
            if c.next().is_some() || !(sign == '-' || sign == '+') || !(ax == 'X' || ax == 'Y') {
                return None;
            }
            Some((sign == '-', ax))
        };
        let (d1, a1) = axis(w[0])?;
        let (d2, a2) = axis(w[2])?;
        let n1: usize = w[1].parse().ok().filter(|n| *n > 0)?;
        let n2: usize = w[3].parse().ok().filter(|n| *n > 0)?;
        match (a1, a2) {
            ('Y', 'X') => Some(Resolution {
                yr: n1,
                xr: n2,
                ymajor: true,
                ydecr: d1,
                xdecr: d2,
            }),
            ('X', 'Y') => Some(Resolution {
                xr: n1,
                yr: n2,
                ymajor: false,
                xdecr: d1,
                ydecr: d2,
            }),
            _ => None,
        }
    }

    /// Radiance's `pix2loc`: scanline position to (column, row from the
    /// bottom).
    fn pixel_to_grid(&self, px: usize, py: usize) -> (usize, usize) {
        let (mut x, mut y) = if self.ymajor { (px, py) } else { (py, px) };
        if self.xdecr {
            x = self.xr - 1 - x;
        }
        if self.ydecr {
            y = self.yr - 1 - y;
        }
        (x, y)
    }
}

/// One scanline, new-style run-length encoded or flat (with old-style
/// repeat runs); returns the position after it.
fn read_scanline(b: &[u8], mut pos: usize, scan: &mut [[u8; 4]]) -> Option<usize> {
    let len = scan.len();
    let get = |p: usize| b.get(p).copied();
    let first = [get(pos)?, get(pos + 1)?, get(pos + 2)?, get(pos + 3)?];
    if !(8..0x8000).contains(&len) || first[0] != 2 || first[1] != 2 || first[2] & 0x80 != 0 {
        return read_flat(b, pos, scan);
    }
    if ((usize::from(first[2]) << 8) | usize::from(first[3])) != len {
        return None;
    }
    pos += 4;
    for c in 0..4 {
        let mut j = 0;
        while j < len {
            let code = usize::from(get(pos)?);
            pos += 1;
            if code > 128 {
                let n = code & 127;
                let v = get(pos)?;
                pos += 1;
                if j + n > len {
                    return None;
                }
                for px in &mut scan[j..j + n] {
                    px[c] = v;
                }
                j += n;
            } else {
                if j + code > len {
                    return None;
                }
                for px in &mut scan[j..j + code] {
                    px[c] = get(pos)?;
                    pos += 1;
                }
                j += code;
            }
        }
    }
    Some(pos)
}

fn read_flat(b: &[u8], mut pos: usize, scan: &mut [[u8; 4]]) -> Option<usize> {
    let len = scan.len();
    let mut i = 0;
    let mut rshift = 0;
    while i < len {
        let px = [
            *b.get(pos)?,
            *b.get(pos + 1)?,
            *b.get(pos + 2)?,
            *b.get(pos + 3)?,
        ];
        pos += 4;
        if px[0] == 1 && px[1] == 1 && px[2] == 1 {
            if i == 0 {
                return None;
            }
            let n = usize::from(px[3]) << rshift;
            for _ in 0..n {
                if i >= len {
                    break;
                }
                scan[i] = scan[i - 1];
                i += 1;
            }
            rshift += 8;
            if rshift > 24 {
                return None;
            }
        } else {
            scan[i] = px;
            i += 1;
            rshift = 0;
        }
    }
    Some(pos)
}

/// PNG or JPEG: 8-bit sRGB decoded to linear values in [0, 1] (the sRGB
/// transfer function), alpha ignored, square pixels.
fn read_8bit(bytes: &[u8], name: &str) -> Result<DataArray, DataError> {
    let img = image::load_from_memory(bytes).map_err(|e| {
        err(
            name,
            format!("cannot decode picture (expected Radiance HDR, PNG or JPEG): {e}"),
        )
    })?;
    let rgb = img.to_rgb32f();
    let (xr, yr) = (rgb.width() as usize, rgb.height() as usize);
    if xr == 0 || yr == 0 {
        return Err(err(name, "picture has no pixels"));
    }
    let mut values = vec![0f32; xr * yr * 3];
    for (x, y, p) in rgb.enumerate_pixels() {
        let row = yr - 1 - y as usize;
        let i = (row * xr + x as usize) * 3;
        for c in 0..3 {
            values[i + c] = srgb_to_linear(p[c]);
        }
    }
    Ok(DataArray {
        dims: picture_dims(xr, yr, 1.0),
        nchan: 3,
        values,
    })
}

fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// Encode `values` (rows bottom-up, RGB) as a flat Radiance picture; used by
/// tests and tools that need a small picture.
pub fn write_hdr(xr: usize, yr: usize, rgb: &[[f32; 3]]) -> Vec<u8> {
    let mut out = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n".to_vec();
    out.extend_from_slice(format!("-Y {yr} +X {xr}\n").as_bytes());
    for y in (0..yr).rev() {
        for x in 0..xr {
            out.extend_from_slice(&to_rgbe(rgb[y * xr + x]));
        }
    }
    out
}

fn to_rgbe(c: [f32; 3]) -> [u8; 4] {
    let m = c[0].max(c[1]).max(c[2]) as f64;
    if m <= 1e-32 {
        return [0, 0, 0, 0];
    }
    // m = f * 2^e with f in [0.5, 1)
    let e = m.log2().floor() as i32 + 1;
    let scale = 256.0 / 2f64.powi(e);
    let q = |v: f32| ((f64::from(v) * scale) as i64).clamp(0, 255) as u8;
    [q(c[0]), q(c[1]), q(c[2]), (e + 128).clamp(0, 255) as u8]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_picture_round_trips_through_rgbe() {
        let px = [
            [1.0, 0.5, 0.25],
            [2.0, 2.0, 2.0],
            [0.0, 0.0, 0.0],
            [100.0, 1.0, 0.01],
            [0.75, 0.75, 0.75],
            [8.0, 4.0, 2.0],
        ];
        let bytes = write_hdr(3, 2, &px);
        let d = parse_hdr(&bytes, "t.hdr").unwrap();
        assert_eq!(d.dims[0].ne, 2);
        assert_eq!(d.dims[1].ne, 3);
        // y spans 1 (the shorter side), x spans 1.5
        assert_eq!((d.dims[0].siz, d.dims[1].siz), (1.0, 1.5));
        for (i, p) in px.iter().enumerate() {
            for c in 0..3 {
                let v = f64::from(d.values[i * 3 + c]);
                let want = f64::from(p[c]);
                // RGBE keeps 8 bits relative to the largest component
                let tol = f64::from(p[0].max(p[1]).max(p[2])) / 128.0;
                assert!(
                    (v - want).abs() <= tol,
                    "pixel {i} channel {c}: {v} vs {want}"
                );
            }
        }
    }

    #[test]
    fn run_length_scanline_decodes() {
        // 8 pixels: R run of 8 x 128, G literal 8 values, B run, E run.
        let mut b = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 8\n".to_vec();
        b.extend_from_slice(&[2, 2, 0, 8]);
        b.extend_from_slice(&[128 + 8, 128]);
        b.extend_from_slice(&[8, 0, 16, 32, 48, 64, 80, 96, 112]);
        b.extend_from_slice(&[128 + 8, 64]);
        b.extend_from_slice(&[128 + 8, 129]);
        let d = parse_hdr(&b, "rle.hdr").unwrap();
        // e = 129: value = (m + .5) * 2^-7
        assert_eq!(d.values[0], 128.5 / 128.0);
        assert_eq!(d.values[3 * 3 + 1], 48.5 / 128.0);
        assert_eq!(d.values[7 * 3 + 2], 64.5 / 128.0);
    }

    #[test]
    fn bad_pictures_are_errors() {
        let e = parse_hdr(
            b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\0\0\0\0",
            "x.hdr",
        )
        .unwrap_err();
        assert_eq!(e.to_string(), "x.hdr:2:8: picture format '32-bit_rle_xyze' is not supported, expected '32-bit_rle_rgbe'");
        let e = parse_hdr(b"#?RADIANCE\n\n-Y 2 +X 1\n\x80\x80\x80\x80", "x.hdr").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.hdr: bad picture: scanline 2 of 2 is short or corrupt"
        );
        let e = parse_hdr(b"#?RADIANCE\n\nnonsense\n", "x.hdr").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.hdr: bad picture resolution line 'nonsense'"
        );
    }

    #[test]
    fn orientation_puts_row_zero_at_the_bottom() {
        // +Y: scanlines from bottom to top.
        let mut b = b"#?RADIANCE\n\n+Y 2 +X 1\n".to_vec();
        b.extend_from_slice(&[128, 0, 0, 129]); // bottom
        b.extend_from_slice(&[0, 128, 0, 129]); // top
        let d = parse_hdr(&b, "o.hdr").unwrap();
        assert!(d.values[0] > 0.9 && d.values[4] > 0.9);
    }
}

#[cfg(test)]
mod png_tests {
    use super::*;

    #[test]
    fn png_pictures_are_linearised_bottom_row_first() {
        let dir = tempfile::tempdir().unwrap();
        // 2 x 2 PNG; top row white and sRGB 128 (linear 0.2158605), bottom black
        let mut img = image::RgbImage::new(2, 2);
        img.put_pixel(0, 0, image::Rgb([255, 255, 255]));
        img.put_pixel(1, 0, image::Rgb([128, 0, 64]));
        let path = dir.path().join("p.png");
        img.save(&path).unwrap();
        let d = read_picture(&path).unwrap();
        assert_eq!((d.dims[0].ne, d.dims[1].ne), (2, 2));
        // row 1 is the top of the image
        let top = |x: usize, c: usize| d.values[(2 + x) * 3 + c];
        assert_eq!(top(0, 0), 1.0);
        assert!((top(1, 0) - 0.215_860_5).abs() < 1e-6);
        assert_eq!(top(1, 1), 0.0);
        assert_eq!(d.values[0], 0.0);
        assert_eq!(d.value(&[1.0, 1.0], 0), f64::from(top(1, 0)));
    }

    #[test]
    fn garbage_is_not_a_picture() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.png");
        std::fs::write(&path, b"not an image").unwrap();
        let e = read_picture(&path).unwrap_err().to_string();
        assert!(
            e.starts_with(&format!(
                "{}: cannot decode picture (expected Radiance HDR, PNG or JPEG)",
                path.display()
            )),
            "{e}"
        );
    }
}
