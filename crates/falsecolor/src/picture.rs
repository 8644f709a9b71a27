//! An irradiance picture (`rpict -i`, `radpict -i`) as illuminance per
//! pixel. Pixels are read by radcal's Radiance HDR reader; the header's
//! `EXPOSURE=` lines (pfilt's) are undone, as `pvalue -o` does, and each
//! pixel becomes `mult (0.265 R + 0.670 G + 0.065 B)` (mult 179 lm/W turns
//! Radiance's visible watts into lux).

use crate::Error;

/// Illuminance per pixel, rows from the top.
#[derive(Debug, Clone, PartialEq)]
pub struct LuxPicture {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    /// `width * height` values (lux, or whatever `mult` makes them).
    pub values: Vec<f64>,
}

/// The product of the header's `EXPOSURE=` values (1 without any).
fn exposure(bytes: &[u8]) -> f64 {
    let mut e = 1.0;
    for line in bytes.split(|c| *c == b'\n') {
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix(b"EXPOSURE=") {
            if let Some(x) = std::str::from_utf8(v)
                .ok()
                .and_then(|s| s.trim().parse::<f64>().ok())
                .filter(|x| x.is_finite() && *x > 0.0)
            {
                e *= x;
            }
        }
    }
    e
}

/// Whether the bytes look like a Radiance picture.
pub fn is_picture(bytes: &[u8]) -> bool {
    bytes.starts_with(b"#?")
}

/// Reads a picture; `mult` scales the luminous combination of R, G, B.
pub fn read(bytes: &[u8], name: &str, mult: f64) -> Result<LuxPicture, Error> {
    let data = radcal::picture::parse_hdr(bytes, name).map_err(|e| Error::Parse {
        file: e.file,
        line: e.line as usize,
        col: e.col as usize,
        message: e.message,
    })?;
    let (height, width) = match data.dims.as_slice() {
        [y, x] => (y.ne, x.ne),
        _ => {
            return Err(Error::Parse {
                file: name.into(),
                line: 0,
                col: 0,
                message: "not a two-dimensional picture".into(),
            })
        }
    };
    let k = mult / exposure(bytes);
    let mut values = vec![0.0; width * height];
    // radcal keeps rows from the bottom up, as Radiance's picture
    // coordinates run; the output is drawn from the top.
    for row in 0..height {
        for col in 0..width {
            let i = (row * width + col) * 3;
            let v = &data.values[i..i + 3];
            let lum = 0.265 * f64::from(v[0]) + 0.670 * f64::from(v[1]) + 0.065 * f64::from(v[2]);
            values[(height - 1 - row) * width + col] = k * lum;
        }
    }
    Ok(LuxPicture {
        width,
        height,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_lux_with_exposure_undone() {
        // 2 x 1 picture: left pixel (1, 1, 1), right (0, 0, 0), exposure 2.
        let mut b = b"#?RADIANCE\nEXPOSURE=2\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n".to_vec();
        // RGBE of 1.0: mantissa 128, exponent 129.
        b.extend([128, 128, 128, 129, 0, 0, 0, 0]);
        let p = read(&b, "p.hdr", 179.0).unwrap();
        assert_eq!((p.width, p.height), (2, 1));
        // (128 + 0.5) / 256 * 2 = 1.00390625 per channel, over exposure 2.
        let want = 179.0 * 1.00390625 / 2.0;
        assert!((p.values[0] - want).abs() < 1e-9, "{}", p.values[0]);
        assert_eq!(p.values[1], 0.0);
        assert!(read(b"#?RADIANCE\n", "x.hdr", 179.0).is_err());
    }
}
