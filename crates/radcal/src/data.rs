//! Interpolated data: the N-dimensional `.dat` files that `brightdata`,
//! `colordata` and `texdata` read (Radiance's `data.c`; `ies2rad` writes
//! them), and pictures seen as 2-D arrays of colour.
//!
//! Interpolation is multilinear between grid points, extrapolates as far
//! as one division beyond the grid and then tapers off harmonically to zero,
//! exactly as Radiance's `data_interp`, so values outside the measured range
//! stay bounded and match `rtrace`.

use std::fmt;

/// A dimension of a grid: `ne` points from `org` to `org + siz`, evenly
/// spaced unless `points` lists them.
#[derive(Debug, Clone, PartialEq)]
pub struct Dim {
    pub org: f64,
    pub siz: f64,
    pub ne: usize,
    pub points: Option<Vec<f64>>,
}

/// An N-dimensional grid of values, `nchan` interleaved values per point
/// (1 for data files, 3 for pictures), later dimensions changing fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct DataArray {
    pub dims: Vec<Dim>,
    pub nchan: usize,
    pub values: Vec<f32>,
}

/// A data file that cannot be read; displays as `file:line:col: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    pub file: String,
    pub line: u32,
    pub col: u32,
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {}", self.file, self.message)
        } else {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file, self.line, self.col, self.message
            )
        }
    }
}

impl std::error::Error for DataError {}

/// Most dimensions Radiance allows in a data file.
pub const MAX_DIMS: usize = 6;

struct Words<'a> {
    text: &'a str,
    pos: usize,
    line: u32,
    col: u32,
    file: &'a str,
}

impl<'a> Words<'a> {
    fn err(&self, line: u32, col: u32, msg: String) -> DataError {
        DataError {
            file: self.file.to_string(),
            line,
            col,
            message: msg,
        }
    }

    /// The next white-space separated word, skipping `#` comments.
    fn next(&mut self) -> Option<(&'a str, u32, u32)> {
        let b = self.text.as_bytes();
        loop {
            while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
                self.bump(b[self.pos]);
            }
            if self.pos < b.len() && b[self.pos] == b'#' {
                while self.pos < b.len() && b[self.pos] != b'\n' {
                    self.bump(b[self.pos]);
                }
                continue;
            }
            break;
        }
        if self.pos >= b.len() {
            return None;
        }
        let (start, line, col) = (self.pos, self.line, self.col);
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() {
            self.bump(b[self.pos]);
        }
        Some((&self.text[start..self.pos], line, col))
    }

    fn bump(&mut self, c: u8) {
        self.pos += 1;
        if c == b'\n' {
            self.line += 1;
            self.col = 1;
        } else {
            self.col += 1;
        }
    }

    fn real(&mut self, what: &str) -> Result<f64, DataError> {
        match self.next() {
            None => Err(self.err(
                self.line,
                self.col,
                format!("unexpected end of file, expected {what}"),
            )),
            Some((w, l, c)) => match w.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self.err(l, c, format!("expected {what}, found '{w}'"))),
            },
        }
    }

    fn int(&mut self, what: &str) -> Result<(i64, u32, u32), DataError> {
        match self.next() {
            None => Err(self.err(
                self.line,
                self.col,
                format!("unexpected end of file, expected {what}"),
            )),
            Some((w, l, c)) => match w.parse::<i64>() {
                Ok(v) => Ok((v, l, c)),
                Err(_) => Err(self.err(l, c, format!("expected {what}, found '{w}'"))),
            },
        }
    }
}

impl DataArray {
    /// Read a `.dat` file's text:
    ///
    /// ```text
    /// N
    /// beg0 end0 n0        (or: 0 0 n0 p0 p1 ... for listed points)
    /// ...
    /// values, the last dimension changing fastest
    /// ```
    pub fn parse(text: &str, file: &str) -> Result<DataArray, DataError> {
        let mut w = Words {
            text,
            pos: 0,
            line: 1,
            col: 1,
            file,
        };
        let (nd, l, c) = w.int("the number of dimensions")?;
        if nd < 1 || nd > MAX_DIMS as i64 {
            return Err(w.err(
                l,
                c,
                format!("bad number of dimensions {nd}, expected 1 to {MAX_DIMS}"),
            ));
        }
        let mut dims = Vec::new();
        let mut size: usize = 1;
        for i in 0..nd as usize {
            let org = w.real(&format!("the start of dimension {}", i + 1))?;
            let end = w.real(&format!("the end of dimension {}", i + 1))?;
            let (ne, l, c) = w.int(&format!("the number of points in dimension {}", i + 1))?;
            if !(2..=100_000_000).contains(&ne) {
                return Err(w.err(
                    l,
                    c,
                    format!("dimension {} has {ne} points, expected at least 2", i + 1),
                ));
            }
            let ne = ne as usize;
            size = size
                .checked_mul(ne)
                .filter(|s| *s <= 500_000_000)
                .ok_or_else(|| w.err(l, c, "data array too large".into()))?;
            let siz = end - org;
            if siz == 0.0 {
                let mut pts = Vec::with_capacity(ne);
                for j in 0..ne {
                    pts.push(w.real(&format!("point {} of dimension {}", j + 1, i + 1))?);
                }
                for j in 1..ne.saturating_sub(1) {
                    if (pts[j - 1] < pts[j]) != (pts[j] < pts[j + 1]) {
                        return Err(w.err(
                            l,
                            c,
                            format!("the points of dimension {} are not monotonic", i + 1),
                        ));
                    }
                }
                let (first, last) = (pts[0], pts[ne - 1]);
                dims.push(Dim {
                    org: first,
                    siz: last - first,
                    ne,
                    points: Some(pts),
                });
            } else {
                dims.push(Dim {
                    org,
                    siz,
                    ne,
                    points: None,
                });
            }
        }
        let mut values = Vec::with_capacity(size);
        for k in 0..size {
            values.push(w.real(&format!("data value {} of {size}", k + 1))? as f32);
        }
        if let Some((extra, l, c)) = w.next() {
            return Err(w.err(
                l,
                c,
                format!("unexpected '{extra}' after the {size} data values"),
            ));
        }
        Ok(DataArray {
            dims,
            nchan: 1,
            values,
        })
    }

    /// Number of dimensions.
    pub fn nd(&self) -> usize {
        self.dims.len()
    }

    /// Interpolated value of channel `chan` at `pt` (one coordinate per
    /// dimension).
    pub fn value(&self, pt: &[f64], chan: usize) -> f64 {
        self.interp(0, 0, pt, 1.0, chan)
    }

    /// Radiance's `data_interp`, recursing over dimensions; `base` is the
    /// index of the first point of the sub-array for dimension `d`.
    fn interp(&self, d: usize, base: usize, pt: &[f64], coef: f64, chan: usize) -> f64 {
        if (-1e-7..=1e-7).contains(&coef) {
            return 0.0;
        }
        let dim = &self.dims[d];
        let stride: usize = self.dims[d + 1..].iter().map(|x| x.ne).product();
        let ne = dim.ne;
        let p = pt.get(d).copied().unwrap_or(0.0);
        let (i, x) = match &dim.points {
            None => {
                let x = (p - dim.org) / dim.siz * (ne - 1) as f64;
                let i = (x as i64).clamp(0, ne as i64 - 2) as usize;
                (i, x)
            }
            Some(pts) => {
                // Radiance's bisection, for ascending or descending points.
                let (mut lower, mut upper) = if dim.siz > 0.0 {
                    (0usize, ne)
                } else {
                    (ne, 0usize)
                };
                let mut i;
                loop {
                    i = (lower + upper) >> 1;
                    if p >= pts[i.min(ne - 1)] {
                        lower = i;
                    } else {
                        upper = i;
                    }
                    if i == (lower + upper) >> 1 {
                        break;
                    }
                }
                let i = i.min(ne - 2);
                (i, i as f64 + (p - pts[i]) / (pts[i + 1] - pts[i]))
            }
        };
        let fi = i as f64;
        let (c0, c1) = if x > fi + 2.0 {
            let c0 = 1.0 / (fi - 1.0 - x);
            (c0, -2.0 * c0)
        } else if x < fi - 1.0 {
            let c1 = 1.0 / (x - fi);
            (-2.0 * c1, c1)
        } else {
            (fi + 1.0 - x, x - fi)
        };
        let (c0, c1) = (c0 * coef, c1 * coef);
        if d + 1 < self.dims.len() {
            let b0 = base + i * stride;
            self.interp(d + 1, b0, pt, c0, chan) + self.interp(d + 1, b0 + stride, pt, c1, chan)
        } else {
            let y0 = f64::from(self.values[(base + i) * self.nchan + chan]);
            let y1 = f64::from(self.values[(base + i + 1) * self.nchan + chan]);
            c0 * y0 + c1 * y1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_dimension_interpolates_and_tapers() {
        let d = DataArray::parse("1\n0 10 3\n1 3 7\n", "t.dat").unwrap();
        assert_eq!(d.value(&[0.0], 0), 1.0);
        assert_eq!(d.value(&[2.5], 0), 2.0);
        assert_eq!(d.value(&[7.5], 0), 5.0);
        assert_eq!(d.value(&[10.0], 0), 7.0);
        // linear extrapolation for one division
        assert_eq!(d.value(&[15.0], 0), 11.0);
        // then the weights taper harmonically: at x = 20 divisions,
        // c0 = 1/(i-1-x) = -1/20 and c1 = -2 c0
        assert!((d.value(&[100.0], 0) - (-0.05 * 3.0 + 0.1 * 7.0)).abs() < 1e-12);
    }

    #[test]
    fn listed_points_and_two_dimensions() {
        let d = DataArray::parse("2\n0 0 3 0 1 4\n5 6 2\n1 2\n3 4\n5 6\n", "t.dat").unwrap();
        assert_eq!(d.value(&[0.0, 5.0], 0), 1.0);
        assert_eq!(d.value(&[0.5, 5.5], 0), 2.5);
        assert_eq!(d.value(&[2.5, 6.0], 0), 5.0);
        assert_eq!(d.value(&[4.0, 5.0], 0), 5.0);
    }

    #[test]
    fn bad_files_are_located() {
        let e = DataArray::parse("2\n0 1 3\n", "x.dat")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "x.dat:3:1: unexpected end of file, expected the start of dimension 2"
        );
        let e = DataArray::parse("1\n0 1 2\n1 zz\n", "x.dat")
            .unwrap_err()
            .to_string();
        assert_eq!(e, "x.dat:3:3: expected data value 2 of 2, found 'zz'");
        let e = DataArray::parse("1\n0 1 2\n1 2 3\n", "x.dat")
            .unwrap_err()
            .to_string();
        assert_eq!(e, "x.dat:3:5: unexpected '3' after the 2 data values");
        let e = DataArray::parse("9\n", "x.dat").unwrap_err().to_string();
        assert_eq!(e, "x.dat:1:1: bad number of dimensions 9, expected 1 to 6");
        let e = DataArray::parse("1 # comment\n0 1 1\n", "x.dat")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "x.dat:2:5: dimension 1 has 1 points, expected at least 2"
        );
    }
}
