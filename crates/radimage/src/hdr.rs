//! Radiance RGBE pictures (`docs/formats/radiance-hdr.md`): a text header
//! ended by a blank line, a resolution line, then 4 bytes per pixel (a
//! shared exponent and three 8-bit mantissas), each scanline either flat or
//! run-length encoded per component as Radiance's `fwritecolrs` does.
//!
//! Encoding follows Radiance's `setcolr` exactly (mantissas truncated, not
//! rounded) and decoding its `colr_color` (`(m + 1/2) 2^(e - 136)`), so a
//! value written and read back by either program is the same.

use crate::{check, DataError, Error, Header, HeaderError, Image};
use std::io::{BufRead, Write};

/// How scanlines are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// 4 bytes per pixel as they are.
    Flat,
    /// Radiance's run-length encoding (for scanlines of 8 to 32767 pixels;
    /// others are written flat, as Radiance does).
    Rle,
}

/// Radiance's `setcolr`: the RGBE bytes of a colour.
pub fn to_rgbe(c: [f32; 3]) -> [u8; 4] {
    let (r, g, b) = (c[0] as f64, c[1] as f64, c[2] as f64);
    let d = r.max(g).max(b);
    if d <= 1e-32 || !d.is_finite() {
        return [0, 0, 0, 0];
    }
    let (m, e) = frexp(d);
    if e > 127 {
        return [255, 255, 255, 255];
    }
    if e < -128 {
        return [0, 0, 0, 0];
    }
    let s = m * 256.0 / d;
    let q = |v: f64| {
        if v > 0.0 {
            ((v * s) as i64).clamp(0, 255) as u8
        } else {
            0
        }
    };
    [q(r), q(g), q(b), (e + 128) as u8]
}

/// Radiance's `colr_color`: the colour of RGBE bytes.
pub fn from_rgbe(p: [u8; 4]) -> [f32; 3] {
    if p[3] == 0 {
        return [0.0; 3];
    }
    let f = 2f64.powi(p[3] as i32 - (128 + 8));
    [
        ((p[0] as f64 + 0.5) * f) as f32,
        ((p[1] as f64 + 0.5) * f) as f32,
        ((p[2] as f64 + 0.5) * f) as f32,
    ]
}

/// d = m 2^e with m in [0.5, 1), for d > 0 finite.
fn frexp(d: f64) -> (f64, i32) {
    let mut e = d.log2().floor() as i32 + 1;
    let mut m = d / 2f64.powi(e);
    // log2 may be off by one at exact powers of two.
    if m >= 1.0 {
        m /= 2.0;
        e += 1;
    } else if m < 0.5 {
        m *= 2.0;
        e -= 1;
    }
    (m, e)
}

/// Writes the header (as `rpict` does: commands, `SOFTWARE=`, `VIEW=`,
/// `PIXASPECT=`, `EXPOSURE=`, `PRIMARIES=`, `FORMAT=`), the standard
/// resolution line `-Y height +X width`, and the pixels.
pub fn write(w: &mut dyn Write, img: &Image, h: &Header, enc: Encoding) -> Result<(), Error> {
    check(img)?;
    let mut head = String::from("#?RADIANCE\n");
    for c in &h.commands {
        // A header line cannot hold a newline: each becomes its own line.
        for l in c.lines() {
            head.push_str(l);
            head.push('\n');
        }
    }
    if let Some(s) = &h.software {
        head.push_str(&format!("SOFTWARE= {s}\n"));
    }
    if let Some(v) = &h.view {
        head.push_str(&format!("VIEW= {}\n", v.trim()));
    }
    if let Some(a) = h.pixel_aspect {
        head.push_str(&format!("PIXASPECT= {a}\n"));
    }
    if let Some(e) = h.exposure {
        head.push_str(&format!("EXPOSURE= {e}\n"));
    }
    if let Some(p) = h.primaries {
        head.push_str("PRIMARIES=");
        for v in p {
            head.push_str(&format!(" {v:.4}"));
        }
        head.push('\n');
    }
    head.push_str("FORMAT=32-bit_rle_rgbe\n\n");
    head.push_str(&format!("-Y {} +X {}\n", img.height, img.width));
    w.write_all(head.as_bytes())?;
    let mut scan: Vec<[u8; 4]> = Vec::with_capacity(img.width);
    let mut buf: Vec<u8> = Vec::with_capacity(img.width * 4 + 8);
    for row in img.pixels.chunks_exact(img.width) {
        scan.clear();
        scan.extend(row.iter().map(|&c| to_rgbe(c)));
        buf.clear();
        if enc == Encoding::Rle && (8..0x8000).contains(&img.width) {
            rle_scanline(&scan, &mut buf);
        } else {
            for p in &scan {
                buf.extend_from_slice(p);
            }
        }
        w.write_all(&buf)?;
    }
    w.flush()?;
    Ok(())
}

/// Radiance's new-style run-length scanline: `2 2 hi lo`, then each of the
/// four components as runs (`128 + n`, value) of at least 4 equal bytes and
/// literal stretches (`n`, n values) of at most 128.
#[allow(clippy::needless_range_loop)] // one component of every pixel at a time
fn rle_scanline(scan: &[[u8; 4]], out: &mut Vec<u8>) {
    const MINRUN: usize = 4;
    let len = scan.len();
    out.extend_from_slice(&[2, 2, (len >> 8) as u8, (len & 255) as u8]);
    for c in 0..4 {
        let v = |i: usize| scan[i][c];
        let mut j = 0;
        while j < len {
            // find the next run of MINRUN or more
            let mut beg = j;
            let mut cnt = 0;
            while beg < len {
                cnt = 1;
                while cnt < 127 && beg + cnt < len && v(beg + cnt) == v(beg) {
                    cnt += 1;
                }
                if cnt >= MINRUN {
                    break;
                }
                beg += cnt;
            }
            let beg = beg.min(len);
            while j < beg {
                let n = (beg - j).min(128);
                out.push(n as u8);
                for k in 0..n {
                    out.push(v(j + k));
                }
                j += n;
            }
            if beg < len && cnt >= MINRUN {
                out.push((128 + cnt) as u8);
                out.push(v(beg));
                j = beg + cnt;
            }
        }
    }
}

/// Reads a Radiance picture: header, resolution (any of the eight
/// orientations, turned into the standard top-down, left-right order), and
/// pixels flat, new-style or old-style run-length encoded. Pixel values are
/// those stored: divide by [`Header::exposure`] for radiance.
pub fn read(mut r: impl BufRead, name: &str) -> Result<(Image, Header), Error> {
    let herr = |line: usize, col: usize, kind: HeaderError| Error::Header {
        name: name.to_string(),
        line,
        col,
        kind,
    };
    let mut h = Header::default();
    let mut line = Vec::new();
    let mut lineno = 0;
    loop {
        line.clear();
        let n = r.read_until(b'\n', &mut line)?;
        lineno += 1;
        if n == 0 {
            return Err(herr(
                lineno,
                1,
                if lineno == 1 {
                    HeaderError::NotRadiance
                } else {
                    HeaderError::Truncated
                },
            ));
        }
        let text = String::from_utf8_lossy(&line);
        let t = text.trim_end_matches(['\n', '\r']);
        if lineno == 1 {
            if !t.starts_with("#?") {
                return Err(herr(1, 1, HeaderError::NotRadiance));
            }
            continue;
        }
        if t.is_empty() {
            break;
        }
        if let Some(v) = t.strip_prefix("FORMAT=") {
            let v = v.trim();
            if v != "32-bit_rle_rgbe" {
                return Err(herr(lineno, 8, HeaderError::Format(v.to_string())));
            }
        } else if let Some(v) = t.strip_prefix("EXPOSURE=") {
            let e: f64 = v
                .trim()
                .parse()
                .map_err(|_| herr(lineno, 10, HeaderError::BadValue(v.trim().to_string())))?;
            h.exposure = Some(h.exposure.unwrap_or(1.0) * e);
        } else if let Some(v) = t.strip_prefix("PIXASPECT=") {
            let a: f64 = v
                .trim()
                .parse()
                .map_err(|_| herr(lineno, 11, HeaderError::BadValue(v.trim().to_string())))?;
            h.pixel_aspect = Some(h.pixel_aspect.unwrap_or(1.0) * a);
        } else if let Some(v) = t.strip_prefix("PRIMARIES=") {
            let nums: Vec<f64> = v
                .split_whitespace()
                .filter_map(|s| s.parse().ok())
                .collect();
            let p: [f64; 8] = nums
                .try_into()
                .map_err(|_| herr(lineno, 11, HeaderError::BadValue(v.trim().to_string())))?;
            h.primaries = Some(p);
        } else if let Some(v) = t.strip_prefix("VIEW=") {
            h.view = Some(v.trim().to_string());
        } else if let Some(v) = t.strip_prefix("SOFTWARE=") {
            h.software = Some(v.trim().to_string());
        } else {
            h.commands.push(t.to_string());
        }
    }
    line.clear();
    r.read_until(b'\n', &mut line)?;
    lineno += 1;
    let res = String::from_utf8_lossy(&line).trim().to_string();
    let orient = parse_resolution(&res)
        .ok_or_else(|| herr(lineno, 1, HeaderError::Resolution(res.clone())))?;
    let (width, height) = orient.size();
    let mut img = Image::new(width, height);
    let mut scan = vec![[0u8; 4]; orient.scanlen];
    let derr = |scanline: usize, kind: DataError| Error::Data {
        name: name.to_string(),
        scanline,
        kind,
    };
    for s in 0..orient.nscans {
        read_scanline(&mut r, &mut scan).map_err(|k| match k {
            Some(k) => derr(s, k),
            None => derr(s, DataError::Truncated),
        })?;
        for (j, p) in scan.iter().enumerate() {
            let (x, y) = orient.place(s, j);
            img.set(x, y, from_rgbe(*p));
        }
    }
    Ok((img, h))
}

/// One of the eight orientations of a resolution line.
#[derive(Debug, Clone, Copy)]
struct Orient {
    /// Scanlines run along X (`-Y N +X M`: scanlines are rows).
    rows: bool,
    /// The first scanline is the top row (rows) or leftmost column.
    major_decr: bool,
    minor_decr: bool,
    nscans: usize,
    scanlen: usize,
}

impl Orient {
    fn size(&self) -> (usize, usize) {
        if self.rows {
            (self.scanlen, self.nscans)
        } else {
            (self.nscans, self.scanlen)
        }
    }

    /// Image (column, row from top) of pixel `j` of scanline `s`.
    fn place(&self, s: usize, j: usize) -> (usize, usize) {
        if self.rows {
            // major axis Y: -Y means the first scanline is the top row.
            let yb = if self.major_decr {
                self.nscans - 1 - s
            } else {
                s
            };
            let x = if self.minor_decr {
                self.scanlen - 1 - j
            } else {
                j
            };
            (x, self.nscans - 1 - yb)
        } else {
            let x = if self.major_decr {
                self.nscans - 1 - s
            } else {
                s
            };
            let yb = if self.minor_decr {
                self.scanlen - 1 - j
            } else {
                j
            };
            (x, self.scanlen - 1 - yb)
        }
    }
}

fn parse_resolution(s: &str) -> Option<Orient> {
    let t: Vec<&str> = s.split_whitespace().collect();
    if t.len() != 4 {
        return None;
    }
    let axis = |a: &str| -> Option<(bool, char)> {
        let mut c = a.chars();
        let sign = c.next()?;
        let ax = c.next()?;
        if c.next().is_some() || !matches!(sign, '+' | '-') || !matches!(ax, 'X' | 'Y') {
            return None;
        }
        Some((sign == '-', ax))
    };
    let (d1, a1) = axis(t[0])?;
    let (d2, a2) = axis(t[2])?;
    if a1 == a2 {
        return None;
    }
    let n1: usize = t[1].parse().ok()?;
    let n2: usize = t[3].parse().ok()?;
    if n1 == 0 || n2 == 0 || n1.checked_mul(n2)? > 1 << 31 {
        return None;
    }
    Some(Orient {
        rows: a1 == 'Y',
        major_decr: d1,
        minor_decr: d2,
        nscans: n1,
        scanlen: n2,
    })
}

fn read_byte(r: &mut impl BufRead) -> Option<u8> {
    let mut b = [0u8; 1];
    r.read_exact(&mut b).ok()?;
    Some(b[0])
}

/// Reads one scanline as Radiance's `freadcolrs`; `Err(None)` is a file
/// that ended early.
#[allow(clippy::needless_range_loop)] // one component of every pixel at a time
fn read_scanline(r: &mut impl BufRead, scan: &mut [[u8; 4]]) -> Result<(), Option<DataError>> {
    let len = scan.len();
    if !(8..0x8000).contains(&len) {
        return read_old(r, scan, 0);
    }
    let mut first = [0u8; 4];
    r.read_exact(&mut first).map_err(|_| None)?;
    if first[0] != 2 || first[1] != 2 || first[2] & 0x80 != 0 {
        scan[0] = first;
        return read_old(r, scan, 1);
    }
    if ((first[2] as usize) << 8 | first[3] as usize) != len {
        return Err(Some(DataError::BadRle));
    }
    for c in 0..4 {
        let mut j = 0;
        while j < len {
            let code = read_byte(r).ok_or(None)? as usize;
            if code > 128 {
                let n = code & 127;
                let v = read_byte(r).ok_or(None)?;
                if j + n > len {
                    return Err(Some(DataError::BadRle));
                }
                for p in &mut scan[j..j + n] {
                    p[c] = v;
                }
                j += n;
            } else {
                if code == 0 || j + code > len {
                    return Err(Some(DataError::BadRle));
                }
                for p in &mut scan[j..j + code] {
                    p[c] = read_byte(r).ok_or(None)?;
                }
                j += code;
            }
        }
    }
    Ok(())
}

/// Flat pixels, with the old run-length code (`1 1 1 n`: repeat the last
/// pixel n times, counts of consecutive codes shifted by 8 bits each).
fn read_old(
    r: &mut impl BufRead,
    scan: &mut [[u8; 4]],
    start: usize,
) -> Result<(), Option<DataError>> {
    let len = scan.len();
    let mut i = start;
    let mut rshift = 0;
    if start == 1 && scan[0][..3] == [1, 1, 1] {
        return Err(Some(DataError::BadRle)); // a repeat with nothing before it
    }
    while i < len {
        let mut p = [0u8; 4];
        r.read_exact(&mut p).map_err(|_| None)?;
        if p[0] == 1 && p[1] == 1 && p[2] == 1 {
            if i == 0 {
                return Err(Some(DataError::BadRle));
            }
            let n = (p[3] as usize) << rshift;
            if i + n > len {
                return Err(Some(DataError::BadRle));
            }
            let last = scan[i - 1];
            for q in &mut scan[i..i + n] {
                *q = last;
            }
            i += n;
            rshift += 8;
        } else {
            scan[i] = p;
            i += 1;
            rshift = 0;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn rgbe_matches_radiance_setcolr() {
        // 1.0 = 0.5 * 2^1: mantissa 128, exponent 129
        assert_eq!(to_rgbe([1.0, 0.5, 0.25]), [128, 64, 32, 129]);
        assert_eq!(to_rgbe([0.0, 0.0, 0.0]), [0, 0, 0, 0]);
        assert_eq!(
            from_rgbe([128, 64, 32, 129]),
            [1.003_906_2, 0.503_906_25, 0.253_906_25]
        );
        assert_eq!(from_rgbe([0, 0, 0, 0]), [0.0; 3]);
    }

    fn sample(w: usize, h: usize) -> Image {
        let mut img = Image::new(w, h);
        for y in 0..h {
            for x in 0..w {
                // runs and non-runs both: constant stretches and ramps
                let v = if x % 13 < 6 {
                    0.5
                } else {
                    0.01 * (x * y + 1) as f32
                };
                img.set(x, y, [v, v * 0.5, (y as f32) * 3.0]);
            }
        }
        img
    }

    #[test]
    fn flat_and_rle_read_back_the_same() {
        let img = sample(300, 7);
        let mut flat = Vec::new();
        let mut rle = Vec::new();
        write(&mut flat, &img, &Header::default(), Encoding::Flat).unwrap();
        write(&mut rle, &img, &Header::default(), Encoding::Rle).unwrap();
        assert!(rle.len() < flat.len());
        let (a, _) = read(&flat[..], "f").unwrap();
        let (b, _) = read(&rle[..], "r").unwrap();
        assert_eq!(a, b);
        for (p, q) in img.pixels.iter().zip(&a.pixels) {
            let m = p.iter().cloned().fold(0.0f32, f32::max);
            for c in 0..3 {
                assert!((p[c] - q[c]).abs() <= m / 128.0 + 1e-30, "{p:?} {q:?}");
            }
        }
    }

    #[test]
    fn header_fields_round_trip() {
        let h = Header {
            commands: vec!["oconv a.rad".into(), "radpict -x 4 a.rad".into()],
            software: Some("radpict 0.1.0".into()),
            view: Some("-vtv -vp 0 0 0 -vd 0 1 0".into()),
            exposure: Some(2.5),
            pixel_aspect: None,
            primaries: Some(crate::STD_PRIMARIES),
        };
        let mut b = Vec::new();
        write(&mut b, &Image::new(3, 2), &h, Encoding::Rle).unwrap();
        let text = String::from_utf8_lossy(&b);
        assert!(text
            .starts_with("#?RADIANCE\noconv a.rad\nradpict -x 4 a.rad\nSOFTWARE= radpict 0.1.0\n"));
        assert!(
            text.contains("\nPRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 0.3333 0.3333\n")
        );
        assert!(text.contains("\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n"));
        let (_, back) = read(&b[..], "h").unwrap();
        assert_eq!(back.commands, h.commands);
        assert_eq!(back.view, h.view);
        assert_eq!(back.exposure, Some(2.5));
        let p = back.primaries.unwrap();
        assert!((p[6] - 1.0 / 3.0).abs() < 1e-4);
    }

    #[test]
    fn orientations_are_turned_upright() {
        // +Y: first scanline is the bottom row; -X: right to left.
        let mut b = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+Y 2 -X 2\n".to_vec();
        for v in [1u8, 2, 3, 4] {
            b.extend_from_slice(&[v * 16, 0, 0, 129]);
        }
        let (img, _) = read(&b[..], "o").unwrap();
        let r = |x, y| (img.get(x, y)[0] * 256.0 / 2.0) as u8;
        // bottom row (y=1) came first, right to left
        assert_eq!([r(1, 1), r(0, 1), r(1, 0), r(0, 0)], [16, 32, 48, 64]);
    }

    #[test]
    fn errors_carry_their_place() {
        let e = read(&b"P6\n"[..], "x.hdr").unwrap_err();
        assert_eq!(
            e.to_string(),
            "x.hdr:1:1: not a Radiance picture (expected '#?RADIANCE' first)"
        );
        let e = read(&b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n"[..], "x.hdr").unwrap_err();
        assert!(
            matches!(
                e,
                Error::Header {
                    line: 2,
                    kind: HeaderError::Format(_),
                    ..
                }
            ),
            "{e}"
        );
        let e = read(&b"#?RADIANCE\n\n-Y 2 X 3\n"[..], "x.hdr").unwrap_err();
        assert!(
            matches!(
                e,
                Error::Header {
                    line: 3,
                    kind: HeaderError::Resolution(_),
                    ..
                }
            ),
            "{e}"
        );
        let e = read(&b"#?RADIANCE\n\n-Y 2 +X 3\n\x01\x02\x03\x04"[..], "x.hdr").unwrap_err();
        assert!(
            matches!(
                e,
                Error::Data {
                    scanline: 0,
                    kind: DataError::Truncated,
                    ..
                }
            ),
            "{e}"
        );
        // an RLE run longer than the scanline
        let mut b = b"#?RADIANCE\n\n-Y 1 +X 8\n".to_vec();
        b.extend_from_slice(&[2, 2, 0, 8, 128 + 9, 7]);
        let e = read(&b[..], "x.hdr").unwrap_err();
        assert!(
            matches!(
                e,
                Error::Data {
                    kind: DataError::BadRle,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn old_style_runs_are_read() {
        let mut b = b"#?RADIANCE\n\n-Y 1 +X 4\n".to_vec();
        b.extend_from_slice(&[128, 0, 0, 129, 1, 1, 1, 3]);
        let (img, _) = read(&b[..], "o").unwrap();
        assert!(img.pixels.iter().all(|p| (p[0] - 1.0039062).abs() < 1e-6));
    }

    proptest! {
        #[test]
        fn rle_is_lossless_on_rgbe(bytes in proptest::collection::vec(0u8..4, 8..400)) {
            // few distinct values: many runs of every length
            let w = bytes.len();
            let scan: Vec<[u8; 4]> = bytes.iter().map(|&b| [b * 60, b, 255 - b, 120 + b]).collect();
            let mut out = Vec::new();
            rle_scanline(&scan, &mut out);
            let mut back = vec![[0u8; 4]; w];
            read_scanline(&mut &out[..], &mut back).unwrap();
            prop_assert_eq!(back, scan);
        }

        #[test]
        fn rgbe_error_is_below_one_part_in_128(r in 0.0f32..1e6, g in 0.0f32..1e6, b in 0.0f32..1e6) {
            let c = [r, g, b];
            let m = r.max(g).max(b);
            let back = from_rgbe(to_rgbe(c));
            for i in 0..3 {
                prop_assert!((back[i] - c[i]).abs() <= m / 128.0 + 1e-30);
            }
        }
    }
}
