//! A sensor grid with its illuminances: `x y z lux` per line, as
//! `radtrace --lux` output pasted beside its input points gives
//! (`examples/Makefile` writes `illuminance.txt` so). Format:
//! `docs/formats/sensor-grid.md`.
//!
//! The points must lie on a rectilinear plan grid (every x with every y;
//! spacing may vary, and cells may be missing where a plan has no
//! sensor), because contours and false-colour cells are drawn per cell.

use crate::Error;

/// Sensors on a rectilinear grid in plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Distinct x positions, increasing (m).
    pub xs: Vec<f64>,
    /// Distinct y positions, increasing (m).
    pub ys: Vec<f64>,
    /// Illuminance (lux) at `(xs[i], ys[j])` as `values[j * xs.len() + i]`;
    /// `None` where the grid has no sensor.
    pub values: Vec<Option<f64>>,
    /// The sensors' heights: lowest and highest z (m).
    pub z_range: (f64, f64),
}

impl Grid {
    /// The value at column `i`, row `j`.
    pub fn at(&self, i: usize, j: usize) -> Option<f64> {
        self.values[j * self.xs.len() + i]
    }

    /// Leaves out the sensors that see no light at all (0 lux): on a grid
    /// laid over a model's bounding box they stand inside furniture or
    /// walls (as `examples/Makefile` counts them), and a contour bent down
    /// to them would draw a gradient that is not there. Returns how many
    /// were left out.
    pub fn drop_dark(&mut self) -> usize {
        let mut n = 0;
        for v in &mut self.values {
            if *v == Some(0.0) {
                *v = None;
                n += 1;
            }
        }
        n
    }

    /// Every value present.
    pub fn present(&self) -> impl Iterator<Item = f64> + '_ {
        self.values.iter().flatten().copied()
    }

    /// The cell a sensor stands for: halfway to its neighbours, and as far
    /// again beyond the outermost ones.
    pub fn cell_bounds(&self, i: usize, j: usize) -> ((f64, f64), (f64, f64)) {
        fn span(v: &[f64], k: usize) -> (f64, f64) {
            let n = v.len();
            if n == 1 {
                return (v[0] - 0.5, v[0] + 0.5);
            }
            let lo = if k == 0 {
                v[0] - (v[1] - v[0]) / 2.0
            } else {
                (v[k - 1] + v[k]) / 2.0
            };
            let hi = if k == n - 1 {
                v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0
            } else {
                (v[k] + v[k + 1]) / 2.0
            };
            (lo, hi)
        }
        let (x0, x1) = span(&self.xs, i);
        let (y0, y1) = span(&self.ys, j);
        ((x0, y0), (x1, y1))
    }
}

/// Groups nearly equal coordinates: sensors written with 6 significant
/// digits are on one line even if their last digit differs.
fn distinct(mut v: Vec<f64>, tol: f64) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for x in v {
        match out.last() {
            Some(l) if (x - l).abs() <= tol => {}
            _ => out.push(x),
        }
    }
    out
}

fn index(v: &[f64], x: f64, tol: f64) -> Option<usize> {
    let k = v.partition_point(|a| *a < x - tol);
    (k < v.len() && (v[k] - x).abs() <= tol).then_some(k)
}

/// Reads a sensor grid. `name` is used in error locations.
pub fn parse(text: &str, name: &str) -> Result<Grid, Error> {
    let mut pts: Vec<([f64; 4], usize)> = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let ln = ln + 1;
        let body = line.split('#').next().unwrap_or("");
        if body.trim().is_empty() {
            continue;
        }
        let mut vals = [0.0; 4];
        let mut n = 0;
        let mut col = 1;
        let mut rest = body;
        loop {
            let skip = rest.len() - rest.trim_start().len();
            col += skip;
            rest = &rest[skip..];
            if rest.is_empty() {
                break;
            }
            let len = rest.find(char::is_whitespace).unwrap_or(rest.len());
            let tok = &rest[..len];
            if n == 4 {
                return Err(Error::Parse {
                    file: name.into(),
                    line: ln,
                    col,
                    message: format!("expected 4 numbers 'x y z lux', found more: '{tok}'"),
                });
            }
            let v: f64 = tok.parse().map_err(|_| Error::Parse {
                file: name.into(),
                line: ln,
                col,
                message: format!("expected a number, found '{tok}'"),
            })?;
            if !v.is_finite() || (n == 3 && v < 0.0) {
                return Err(Error::Parse {
                    file: name.into(),
                    line: ln,
                    col,
                    message: if n == 3 {
                        format!("illuminance '{tok}' lux is not a finite value >= 0")
                    } else {
                        format!("coordinate '{tok}' is not finite")
                    },
                });
            }
            vals[n] = v;
            n += 1;
            col += len;
            rest = &rest[len..];
        }
        if n != 4 {
            return Err(Error::Parse {
                file: name.into(),
                line: ln,
                col: 1,
                message: format!("expected 4 numbers 'x y z lux', found {n}"),
            });
        }
        pts.push((vals, ln));
    }
    if pts.is_empty() {
        return Err(Error::Parse {
            file: name.into(),
            line: 1,
            col: 1,
            message: "no sensors: expected lines of 'x y z lux'".into(),
        });
    }
    let extent = pts
        .iter()
        .map(|(p, _)| p[0].abs().max(p[1].abs()))
        .fold(1.0, f64::max);
    let tol = 1e-6 * extent;
    let xs = distinct(pts.iter().map(|(p, _)| p[0]).collect(), tol);
    let ys = distinct(pts.iter().map(|(p, _)| p[1]).collect(), tol);
    if xs.len() < 2 || ys.len() < 2 {
        return Err(Error::Parse {
            file: name.into(),
            line: pts[0].1,
            col: 1,
            message: format!(
                "the sensors span {} x {} positions: a plan grid needs at least 2 x 2",
                xs.len(),
                ys.len()
            ),
        });
    }
    if xs.len() * ys.len() > 4 * pts.len() + 16 {
        return Err(Error::Parse {
            file: name.into(),
            line: pts[0].1,
            col: 1,
            message: format!(
                "{} sensors on {} x {} distinct positions: not a rectilinear plan grid",
                pts.len(),
                xs.len(),
                ys.len()
            ),
        });
    }
    let mut values = vec![None; xs.len() * ys.len()];
    let (mut zlo, mut zhi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (p, ln) in &pts {
        let (Some(i), Some(j)) = (index(&xs, p[0], tol), index(&ys, p[1], tol)) else {
            unreachable_point(name, *ln)?;
            continue;
        };
        let k = j * xs.len() + i;
        if values[k].is_some() {
            return Err(Error::Parse {
                file: name.into(),
                line: *ln,
                col: 1,
                message: format!("a second sensor at x {} y {}", p[0], p[1]),
            });
        }
        values[k] = Some(p[3]);
        zlo = zlo.min(p[2]);
        zhi = zhi.max(p[2]);
    }
    Ok(Grid {
        xs,
        ys,
        values,
        z_range: (zlo, zhi),
    })
}

fn unreachable_point(name: &str, ln: usize) -> Result<(), Error> {
    // Every point's coordinates went into xs and ys, so this cannot
    // happen; an error rather than a panic all the same.
    Err(Error::Parse {
        file: name.into(),
        line: ln,
        col: 1,
        message: "sensor not on the grid".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_grid_with_a_hole() {
        let g = parse(
            "# x y z lux\n0 0 0.85 100\n1 0 0.85 200\n0 1 0.85 300\n1 1.0000001 0.85 400\n2 0 0.85 50\n",
            "g.txt",
        )
        .unwrap();
        assert_eq!(g.xs, vec![0.0, 1.0, 2.0]);
        assert_eq!(g.ys.len(), 2);
        assert_eq!(g.at(1, 1), Some(400.0));
        assert_eq!(g.at(2, 1), None);
        assert_eq!(g.cell_bounds(0, 0), ((-0.5, -0.5), (0.5, 0.5)));
        assert_eq!(g.cell_bounds(2, 1).1, (2.5, 1.5));
        let mut d = parse("0 0 0 0\n1 0 0 5\n0 1 0 0\n1 1 0 7\n", "d.txt").unwrap();
        assert_eq!(d.drop_dark(), 2);
        assert_eq!(d.present().collect::<Vec<_>>(), vec![5.0, 7.0]);
    }

    #[test]
    fn errors_say_where() {
        let e = parse("0 0 0 1\n0 1 x 2\n", "g.txt").unwrap_err();
        assert_eq!(e.to_string(), "g.txt:2:5: expected a number, found 'x'");
        let e = parse("0 0 0 -3\n", "g.txt").unwrap_err();
        assert_eq!(
            e.to_string(),
            "g.txt:1:7: illuminance '-3' lux is not a finite value >= 0"
        );
        let e = parse("0 0 0 1 5\n", "g.txt").unwrap_err();
        assert!(e.to_string().starts_with("g.txt:1:9: expected 4 numbers"));
        let e = parse("0 0 0\n", "g.txt").unwrap_err();
        assert!(e.to_string().contains("found 3"));
        let e = parse("0 0 0 1\n0 0 0 2\n1 1 0 3\n", "g.txt").unwrap_err();
        assert!(e.to_string().starts_with("g.txt:2:1: a second sensor"));
        assert!(parse("", "g.txt").is_err());
        assert!(parse("0 0 0 1\n0 1 0 1\n", "g.txt").is_err(), "one column");
    }
}
