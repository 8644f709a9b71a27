//! Isolux lines by marching squares over a sensor grid.
//!
//! Each grid cell's four corners are classed above or below the level; the
//! line crosses the cell's edges where the class changes, at the point
//! linear interpolation between the two corners puts the level. The two
//! saddle cases (diagonal corners alike) are decided by the cell's centre,
//! the mean of its corners: when the centre is above, the two high corners
//! are joined through it and the low ones cut off, and the other way round.
//! That choice is made once per cell, so neighbouring cells agree and lines
//! never cross.
//!
//! Segments meet on shared cell edges, which are named by their grid index,
//! not by their float position: joining them into polylines is exact, and
//! the output order (by level, then by the first cell of each line) does not
//! depend on hashing.

use std::collections::BTreeMap;

use crate::grid::Grid;

/// One polyline of an isolux contour, in plan coordinates (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// The vertices; a closed line repeats its first vertex at the end.
    pub points: Vec<(f64, f64)>,
    /// Whether the line closes on itself (else it ends at the grid's edge
    /// or at a missing sensor).
    pub closed: bool,
}

impl Line {
    /// Its length (m).
    pub fn length(&self) -> f64 {
        self.points
            .windows(2)
            .map(|w| ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt())
            .sum()
    }

    /// The point half way along, and the direction there (unit vector).
    pub fn midpoint(&self) -> ((f64, f64), (f64, f64)) {
        let half = self.length() / 2.0;
        let mut run = 0.0;
        for w in self.points.windows(2) {
            let (dx, dy) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            let l = (dx * dx + dy * dy).sqrt();
            if l > 0.0 && run + l >= half {
                let t = (half - run) / l;
                return ((w[0].0 + t * dx, w[0].1 + t * dy), (dx / l, dy / l));
            }
            run += l;
        }
        (self.points[0], (1.0, 0.0))
    }
}

/// All the lines of one level.
#[derive(Debug, Clone, PartialEq)]
pub struct Contour {
    /// The illuminance of the line (lux).
    pub level: f64,
    /// Its polylines.
    pub lines: Vec<Line>,
}

/// A cell edge: horizontal from grid point (i, j) to (i+1, j), or vertical
/// from (i, j) to (i, j+1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Edge {
    H(usize, usize),
    V(usize, usize),
}

/// Round levels between the grid's least and greatest value: multiples of
/// a 1, 2, 2.5 or 5 step chosen for about `target` lines.
pub fn round_levels(grid: &Grid, target: usize) -> Vec<f64> {
    let (lo, hi) = grid
        .present()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    // Also catches an empty grid (lo and hi infinite) and NaN.
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Vec::new();
    }
    // Of the round steps near (hi - lo) / target, the one whose count of
    // levels comes closest to the target (the smaller step on a tie).
    let target = target.max(1);
    let base = chart::ticks::nice_step(hi - lo, target);
    let inside = |step: f64| -> Vec<f64> {
        chart::ticks::ticks_with_step(lo, hi, step)
            .into_iter()
            .filter(|l| *l > lo && *l < hi)
            .collect()
    };
    let mut best = inside(base);
    for f in [0.5, 0.4, 0.25, 0.2] {
        let step = base * f;
        if chart::ticks::nice_step(step, 1) != step {
            continue;
        }
        let cand = inside(step);
        if cand.len().abs_diff(target) <= best.len().abs_diff(target) {
            best = cand;
        }
    }
    best
}

fn crossing(grid: &Grid, e: Edge, level: f64) -> (f64, f64) {
    let (p, q) = match e {
        Edge::H(i, j) => ((i, j), (i + 1, j)),
        Edge::V(i, j) => ((i, j), (i, j + 1)),
    };
    let vp = grid.at(p.0, p.1).unwrap_or(level);
    let vq = grid.at(q.0, q.1).unwrap_or(level);
    let t = if vq != vp {
        ((level - vp) / (vq - vp)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let (xp, yp) = (grid.xs[p.0], grid.ys[p.1]);
    let (xq, yq) = (grid.xs[q.0], grid.ys[q.1]);
    (xp + t * (xq - xp), yp + t * (yq - yp))
}

/// The segments of one level, each a pair of crossed edges.
fn segments(grid: &Grid, level: f64) -> Vec<(Edge, Edge)> {
    let mut out = Vec::new();
    let (nx, ny) = (grid.xs.len(), grid.ys.len());
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            let (Some(a), Some(b), Some(c), Some(d)) = (
                grid.at(i, j),
                grid.at(i + 1, j),
                grid.at(i + 1, j + 1),
                grid.at(i, j + 1),
            ) else {
                continue;
            };
            let above = |v: f64| v > level;
            let case = usize::from(above(a))
                | usize::from(above(b)) << 1
                | usize::from(above(c)) << 2
                | usize::from(above(d)) << 3;
            let (bottom, right, top, left) = (
                Edge::H(i, j),
                Edge::V(i + 1, j),
                Edge::H(i, j + 1),
                Edge::V(i, j),
            );
            let centre_above = above((a + b + c + d) / 4.0);
            match case {
                0 | 15 => {}
                1 | 14 => out.push((left, bottom)),
                2 | 13 => out.push((bottom, right)),
                3 | 12 => out.push((left, right)),
                4 | 11 => out.push((right, top)),
                6 | 9 => out.push((bottom, top)),
                7 | 8 => out.push((left, top)),
                // a and c above.
                5 => {
                    if centre_above {
                        out.push((bottom, right));
                        out.push((top, left));
                    } else {
                        out.push((left, bottom));
                        out.push((right, top));
                    }
                }
                // b and d above.
                10 => {
                    if centre_above {
                        out.push((left, bottom));
                        out.push((right, top));
                    } else {
                        out.push((bottom, right));
                        out.push((top, left));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Joins segments that share edges into polylines.
fn join(grid: &Grid, level: f64, segs: &[(Edge, Edge)]) -> Vec<Line> {
    let mut at: BTreeMap<Edge, Vec<usize>> = BTreeMap::new();
    for (k, (a, b)) in segs.iter().enumerate() {
        at.entry(*a).or_default().push(k);
        at.entry(*b).or_default().push(k);
    }
    let mut used = vec![false; segs.len()];
    let mut lines = Vec::new();
    // Open lines start at an edge only one segment touches; then loops.
    let ends: Vec<Edge> = at
        .iter()
        .filter(|(_, v)| v.len() == 1)
        .map(|(e, _)| *e)
        .collect();
    let starts = ends
        .into_iter()
        .map(|e| (e, true))
        .chain(segs.iter().map(|s| (s.0, false)));
    for (start, open) in starts {
        let Some(&first) = at[&start].iter().find(|k| !used[**k]) else {
            continue;
        };
        let mut edges = vec![start];
        let mut cur = first;
        let mut here = start;
        loop {
            used[cur] = true;
            let (a, b) = segs[cur];
            let next = if a == here { b } else { a };
            edges.push(next);
            here = next;
            match at[&here].iter().find(|k| !used[**k]) {
                Some(&k) => cur = k,
                None => break,
            }
        }
        let closed = !open && edges.first() == edges.last();
        lines.push(Line {
            points: edges.iter().map(|e| crossing(grid, *e, level)).collect(),
            closed,
        });
    }
    lines
}

/// The contours of `grid` at each level (levels outside the grid's range
/// give none and are left out).
pub fn contours(grid: &Grid, levels: &[f64]) -> Vec<Contour> {
    let mut out = Vec::new();
    for &level in levels {
        let segs = segments(grid, level);
        if segs.is_empty() {
            continue;
        }
        out.push(Contour {
            level,
            lines: join(grid, level, &segs),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, h: f64, f: impl Fn(f64, f64) -> f64) -> Grid {
        let xs: Vec<f64> = (0..n)
            .map(|k| (k as f64 - (n - 1) as f64 / 2.0) * h)
            .collect();
        let ys = xs.clone();
        let mut values = Vec::new();
        for y in &ys {
            for x in &xs {
                values.push(Some(f(*x, *y)));
            }
        }
        Grid {
            xs,
            ys,
            values,
            z_range: (0.0, 0.0),
        }
    }

    #[test]
    fn radial_field_gives_circles() {
        // E = 1000 / (1 + r²): the level L is the circle r = sqrt(1000/L - 1).
        // On a 0.1 m grid, linear interpolation along cell edges puts every
        // vertex within 0.5 % of the radius.
        let g = grid(61, 0.1, |x, y| 1000.0 / (1.0 + x * x + y * y));
        let levels = [100.0, 200.0, 300.0, 500.0, 800.0];
        let cs = contours(&g, &levels);
        assert_eq!(cs.len(), 5);
        for c in &cs {
            let r = (1000.0 / c.level - 1.0).sqrt();
            assert_eq!(c.lines.len(), 1, "one ring at {}", c.level);
            let l = &c.lines[0];
            assert!(l.closed);
            assert_eq!(l.points.first(), l.points.last());
            for (x, y) in &l.points {
                let d = (x * x + y * y).sqrt();
                assert!(
                    (d - r).abs() <= 0.005 * r,
                    "level {}: vertex at r {d}, circle r {r}",
                    c.level
                );
            }
            // Its length is the circumference to 0.5 %.
            let len = l.length();
            assert!((len / (2.0 * std::f64::consts::PI * r) - 1.0).abs() < 0.005);
        }
    }

    #[test]
    fn saddles_follow_the_centre() {
        // A checkerboard cell: corners 0 and 2 high (a, c), 1 and 3 low.
        let mk = |centre_high: bool| Grid {
            xs: vec![0.0, 1.0],
            ys: vec![0.0, 1.0],
            values: if centre_high {
                vec![Some(10.0), Some(4.0), Some(4.0), Some(10.0)]
            } else {
                vec![Some(6.0), Some(0.0), Some(0.0), Some(6.0)]
            },
            z_range: (0.0, 0.0),
        };
        // values are by rows: (0,0) (1,0) / (0,1) (1,1): a and c = 10 or 6.
        let level = 5.0;
        let hi = contours(&mk(true), &[level]);
        // Centre 7 > 5: the low corners b (1,0) and d (0,1) are cut off.
        assert_eq!(hi[0].lines.len(), 2);
        for l in &hi[0].lines {
            let (sx, sy) = l
                .points
                .iter()
                .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
            let (mx, my) = (sx / l.points.len() as f64, sy / l.points.len() as f64);
            assert!((mx > 0.5) != (my > 0.5), "line around a low corner: {l:?}");
        }
        let lo = contours(&mk(false), &[level]);
        // Centre 3 < 5: the high corners a (0,0) and c (1,1) are cut off.
        for l in &lo[0].lines {
            let (sx, sy) = l
                .points
                .iter()
                .fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
            let (mx, my) = (sx / l.points.len() as f64, sy / l.points.len() as f64);
            assert!((mx > 0.5) == (my > 0.5), "line around a high corner: {l:?}");
        }
    }

    #[test]
    fn lines_stop_at_missing_sensors_and_levels_are_round() {
        let mut g = grid(5, 1.0, |x, _| 100.0 * (x + 2.0));
        assert_eq!(round_levels(&g, 4), vec![100.0, 200.0, 300.0]);
        g.values[2 * 5 + 1] = None;
        let cs = contours(&g, &[150.0]);
        // x = -0.5 runs up the grid; the hole at column 1 row 2 cuts it.
        assert_eq!(cs[0].lines.len(), 2);
        assert!(cs[0].lines.iter().all(|l| !l.closed));
        for l in &cs[0].lines {
            assert!(l.points.iter().all(|p| (p.0 + 0.5).abs() < 1e-12));
        }
    }
}
