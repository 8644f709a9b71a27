//! Tori (EAGLE's curved pipes) for a renderer that has no torus.
//!
//! Two forms, chosen by the material:
//!
//! * the **worm** (thesis §5.4.1, for opaque materials): the pipe's centre
//!   line is cut into `n` equal arcs; each chord becomes a `cylinder` of the
//!   pipe radius and a `sphere` of the same radius sits on every joint, as
//!   Radiance's `genworm` makes them (same primitives in the same order, with
//!   the chord ends exactly on the bend circle). The pieces overlap, which
//!   is only right for opaque surfaces.
//! * the **faceted** form (for light sources, glass, translucent and other
//!   non-opaque materials, where overlaps would count twice): a closed band
//!   of planar quadrilaterals with every vertex on the true torus, no
//!   overlaps.
//!
//! Deviation is the largest distance between the true torus surface (the
//! swept part, between its end planes) and ours, both ways. For the worm it
//! is the chord sag `R (1 - cos(phi/2))`, phi the arc of one segment: the
//! outside of the bend sinks in by it at mid-chord and the inside pokes out by
//! it. For the facets it is bounded by the sag along the bend at the outer
//! equator plus the sag around the pipe, `(R + r)(1 - cos(phi/2)) +
//! r (1 - cos(pi/m))`; each is kept within half the target.

use glam::DVec3;
use mog::Torus;
use std::f64::consts::PI;

/// How finely to cut tori.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segmentation {
    /// One segment per this many degrees of sweep (the thesis: 10).
    Step(f64),
    /// As many segments as keep the deviation within this length (output units).
    Tolerance(f64),
}

impl Default for Segmentation {
    fn default() -> Self {
        Segmentation::Step(10.0)
    }
}

/// The torus's own frame: centre, unit start direction `u`, `v = w x u`, unit axis `w`.
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    /// Centre of the bend.
    pub centre: DVec3,
    /// Unit direction from the centre to the start of the centre line.
    pub u: DVec3,
    /// `w x u`.
    pub v: DVec3,
    /// Unit axis of the bend.
    pub w: DVec3,
    /// Bend radius.
    pub bend: f64,
    /// Pipe radius.
    pub pipe: f64,
    /// Sweep in radians.
    pub sweep: f64,
}

impl Frame {
    /// The frame of a torus record. The start direction need not be at right
    /// angles to the axis: its part across the axis is used.
    pub fn new(t: &Torus) -> Result<Frame, String> {
        if t.pipe_radius > t.bend_radius {
            return Err(format!(
                "pipe radius '{}' larger than bend radius '{}' in 'torus'; expected a pipe that fits its bend",
                t.pipe_radius, t.bend_radius
            ));
        }
        if !(t.sweep_deg > 0.0 && t.sweep_deg <= 360.0) {
            return Err(format!(
                "sweep '{}' in 'torus'; expected degrees in (0, 360]",
                t.sweep_deg
            ));
        }
        let w = t.axis.normalize_or_zero();
        let across = t.start - w * t.start.dot(w);
        let u = across.normalize_or_zero();
        if w == DVec3::ZERO || u == DVec3::ZERO || !u.is_finite() || !w.is_finite() {
            return Err("torus axis and start direction do not span a plane; expected a start across the axis".into());
        }
        let v = w.cross(u);
        Ok(Frame {
            centre: t.centre,
            u,
            v,
            w,
            bend: t.bend_radius,
            pipe: t.pipe_radius,
            sweep: t.sweep_deg.to_radians(),
        })
    }

    /// The point of the centre line at angle `theta` from the start.
    pub fn centre_line(&self, theta: f64) -> DVec3 {
        let (s, c) = theta.sin_cos();
        self.centre + self.bend * (c * self.u + s * self.v)
    }

    /// Unit tangent of the centre line (direction of increasing angle).
    pub fn tangent(&self, theta: f64) -> DVec3 {
        let (s, c) = theta.sin_cos();
        -s * self.u + c * self.v
    }

    /// A point of the torus surface: angle `theta` along the bend, `psi` around the pipe
    /// (0 = outside of the bend, pi/2 = towards +axis).
    pub fn surface(&self, theta: f64, psi: f64) -> DVec3 {
        let (s, c) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let e = c * self.u + s * self.v;
        self.centre + (self.bend + self.pipe * cp) * e + self.pipe * sp * self.w
    }

    /// The angle of segment joint `i` of `n` (exact at the ends).
    pub fn joint_angle(&self, i: usize, n: usize) -> f64 {
        if i == n {
            self.sweep
        } else {
            self.sweep * i as f64 / n as f64
        }
    }
}

/// Sag of a chord spanning `angle` radians of a circle of radius `radius`.
pub fn sag(radius: f64, angle: f64) -> f64 {
    // 2 r sin^2(a/4) is 1 - cos(a/2) without its cancellation for small a.
    let s = (angle / 4.0).sin();
    2.0 * radius * s * s
}

/// The largest arc angle whose chord sag on `radius` stays within `tol`.
fn arc_for_sag(radius: f64, tol: f64) -> f64 {
    if radius <= 0.0 || tol >= 2.0 * radius {
        return PI;
    }
    4.0 * (tol / (2.0 * radius)).sqrt().asin()
}

/// Number of worm segments for a sweep (radians) and bend radius.
pub fn worm_segments(seg: Segmentation, bend: f64, sweep: f64) -> usize {
    let n = match seg {
        Segmentation::Step(deg) => (sweep.to_degrees() / deg - 1e-9).ceil(),
        Segmentation::Tolerance(tol) => (sweep / arc_for_sag(bend, tol) - 1e-9).ceil(),
    };
    // A chord may not span more than a half circle (a full turn in one
    // segment would be a zero-length cylinder).
    let min = (sweep / (PI * 0.999)).ceil();
    n.max(min).max(1.0) as usize
}

/// The worm's deviation from the true torus.
pub fn worm_deviation(f: &Frame, n: usize) -> f64 {
    sag(f.bend, f.sweep / n as f64)
}

/// Facet counts (along the bend, around the pipe) keeping the deviation within `tol`.
pub fn facet_counts(f: &Frame, tol: f64) -> (usize, usize) {
    let half = tol / 2.0;
    let along = ((f.sweep / arc_for_sag(f.bend + f.pipe, half)) - 1e-9)
        .ceil()
        .max((f.sweep / (PI * 0.5)).ceil())
        .max(1.0);
    // Around the pipe a quad spans 2 pi / m; its sag is r (1 - cos(pi/m)).
    let around = ((2.0 * PI / arc_for_sag(f.pipe, half)) - 1e-9)
        .ceil()
        .max(3.0);
    (along as usize, around as usize)
}

/// The faceted form's deviation bound for `n` x `m` quads.
pub fn facet_deviation(f: &Frame, n: usize, m: usize) -> f64 {
    sag(f.bend + f.pipe, f.sweep / n as f64) + sag(f.pipe, 2.0 * PI / m as f64)
}

/// One primitive of a worm, in genworm's order (the fields are its
/// number, centres and normal).
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WormPart {
    /// `sphere` number `i` on joint `i`.
    Sphere { i: usize, centre: DVec3 },
    /// `cylinder` number `i` from joint `i-1` to joint `i`.
    Cylinder { i: usize, p0: DVec3, p1: DVec3 },
    /// End `ring` (capped tori): 0 at the start, 1 at the end; normal points out of the pipe.
    Cap {
        end: usize,
        centre: DVec3,
        normal: DVec3,
    },
}

/// The worm's primitives: genworm's `s0 c1 s1 c2 ... cN sN` when open; a
/// capped torus has flat `ring` ends instead of the two end spheres (which
/// would bulge past them).
pub fn worm(f: &Frame, n: usize, capped: bool) -> Vec<WormPart> {
    let mut parts = Vec::with_capacity(2 * n + 2);
    let joint = |i: usize| f.centre_line(f.joint_angle(i, n));
    if capped {
        parts.push(WormPart::Cap {
            end: 0,
            centre: joint(0),
            normal: -f.tangent(0.0),
        });
    } else {
        parts.push(WormPart::Sphere {
            i: 0,
            centre: joint(0),
        });
    }
    let mut last = joint(0);
    for i in 1..=n {
        let p = joint(i);
        parts.push(WormPart::Cylinder { i, p0: last, p1: p });
        if i < n || !capped {
            parts.push(WormPart::Sphere { i, centre: p });
        }
        last = p;
    }
    if capped {
        parts.push(WormPart::Cap {
            end: 1,
            centre: last,
            normal: f.tangent(f.sweep),
        });
    }
    parts
}

/// The faceted surface: `n` x `m` outward-facing planar quadrilaterals (an
/// isosceles trapezoid each: its corners are mirror images across the plane
/// half-way along the segment), plus `m`-gon end caps when capped. Quads
/// that collapse (a horn torus's axis) lose their repeated corner.
pub fn facets(f: &Frame, n: usize, m: usize, capped: bool) -> Vec<Vec<DVec3>> {
    let theta = |i: usize| f.joint_angle(i, n);
    let psi = |j: usize| 2.0 * PI * (j % m) as f64 / m as f64;
    let mut out = Vec::with_capacity(n * m + 2);
    for i in 0..n {
        for j in 0..m {
            let mut q = vec![
                f.surface(theta(i), psi(j)),
                f.surface(theta(i + 1), psi(j)),
                f.surface(theta(i + 1), psi(j + 1)),
                f.surface(theta(i), psi(j + 1)),
            ];
            q.dedup_by(|a, b| (*a - *b).length() <= 1e-12 * f.bend.max(1.0));
            if q.len() >= 3 {
                out.push(q);
            }
        }
    }
    if capped {
        let start: Vec<DVec3> = (0..m).map(|j| f.surface(0.0, psi(j))).collect();
        let end: Vec<DVec3> = (0..m).rev().map(|j| f.surface(f.sweep, psi(j))).collect();
        out.push(start);
        out.push(end);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis() -> Torus {
        Torus {
            centre: DVec3::ZERO,
            axis: DVec3::Z,
            start: DVec3::X,
            bend_radius: 5.0,
            pipe_radius: 0.1,
            sweep_deg: 90.0,
            capped: false,
        }
    }

    #[test]
    fn thesis_step_gives_nine_segments() {
        let f = Frame::new(&thesis()).unwrap();
        assert_eq!(worm_segments(Segmentation::Step(10.0), f.bend, f.sweep), 9);
        assert_eq!(
            worm_segments(Segmentation::Step(10.0), f.bend, 95f64.to_radians()),
            10
        );
        let d = worm_deviation(&f, 9);
        assert!((d - 5.0 * (1.0 - (5f64.to_radians()).cos())).abs() < 1e-15);
    }

    #[test]
    fn tolerance_picks_fewest_segments_within_it() {
        let f = Frame::new(&thesis()).unwrap();
        for tol in [0.1, 0.01, 0.001, 1e-5] {
            let n = worm_segments(Segmentation::Tolerance(tol), f.bend, f.sweep);
            assert!(worm_deviation(&f, n) <= tol, "tol {tol}: n {n}");
            assert!(
                n == 1 || worm_deviation(&f, n - 1) > tol,
                "tol {tol}: n {n} not the fewest"
            );
        }
    }

    #[test]
    fn full_turn_never_makes_a_zero_length_chord() {
        let mut t = thesis();
        t.sweep_deg = 360.0;
        let f = Frame::new(&t).unwrap();
        let n = worm_segments(Segmentation::Tolerance(100.0), f.bend, f.sweep);
        assert!(n >= 3);
    }

    #[test]
    fn bad_tori_are_refused() {
        let mut t = thesis();
        t.pipe_radius = 6.0;
        assert!(Frame::new(&t)
            .unwrap_err()
            .contains("larger than bend radius"));
        let mut t = thesis();
        t.sweep_deg = 0.0;
        assert!(Frame::new(&t).is_err());
        let mut t = thesis();
        t.start = DVec3::Z;
        assert!(Frame::new(&t).is_err());
    }

    #[test]
    fn facets_are_planar_and_face_outwards() {
        let f = Frame::new(&thesis()).unwrap();
        let (n, m) = facet_counts(&f, 0.01);
        assert!(facet_deviation(&f, n, m) <= 0.01);
        for q in facets(&f, n, m, true) {
            assert!(mog::geom::is_planar_for_radiance(&q), "{q:?}");
        }
        for q in facets(&f, n, m, false) {
            let normal = mog::geom::newell_normal(&q);
            let mid = q.iter().copied().sum::<DVec3>() / q.len() as f64;
            // Outward: away from the pipe's centre line.
            let radial = DVec3::new(mid.x, mid.y, 0.0).normalize() * f.bend;
            assert!(normal.dot(mid - radial) > 0.0);
        }
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;

    fn unit(v: (f64, f64, f64)) -> DVec3 {
        DVec3::new(v.0, v.1, v.2)
    }

    proptest! {
        /// Whatever the placement, the worm's joints sit on the bend circle,
        /// its chords join up end to end, and the end joint is the sweep's end.
        #[test]
        fn worm_joints_lie_on_the_bend(
            c in (-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3),
            a in (-1f64..1.0, -1f64..1.0, -1f64..1.0),
            s in (-1f64..1.0, -1f64..1.0, -1f64..1.0),
            bend in 0.01f64..100.0,
            ratio in 0.0f64..1.0,
            sweep in 0.5f64..360.0,
            capped in any::<bool>(),
        ) {
            let t = Torus { centre: unit(c), axis: unit(a), start: unit(s), bend_radius: bend, pipe_radius: bend * ratio, sweep_deg: sweep, capped };
            let Ok(f) = Frame::new(&t) else { return Ok(()) };
            let n = worm_segments(Segmentation::default(), f.bend, f.sweep);
            let parts = worm(&f, n, capped);
            let mut last = None;
            let tol = 1e-9 * (bend + unit(c).length());
            for p in &parts {
                if let WormPart::Cylinder { p0, p1, .. } = p {
                    for q in [p0, p1] {
                        let d = *q - f.centre;
                        prop_assert!((d.length() - bend).abs() <= tol && d.dot(f.w).abs() <= tol);
                    }
                    if let Some(l) = last {
                        prop_assert!(l == *p0);
                    }
                    last = Some(*p1);
                }
            }
            prop_assert!((last.unwrap() - f.centre_line(f.sweep)).length() <= tol);
            prop_assert!(worm_deviation(&f, n) <= sag(bend, 10f64.to_radians()) * (1.0 + 1e-12));
        }

        /// Every facet of any torus is planar as Radiance judges it.
        #[test]
        fn facets_are_planar(bend in 0.05f64..50.0, ratio in 0.01f64..0.99, sweep in 1.0f64..360.0, tol in 0.001f64..0.5) {
            let t = Torus { centre: DVec3::new(3.0, -2.0, 1.0), axis: DVec3::new(0.2, 0.3, 1.0), start: DVec3::X, bend_radius: bend, pipe_radius: bend * ratio, sweep_deg: sweep, capped: true };
            let f = Frame::new(&t).unwrap();
            let (n, m) = facet_counts(&f, tol * bend);
            prop_assert!(facet_deviation(&f, n, m) <= tol * bend * (1.0 + 1e-12));
            for q in facets(&f, n.min(40), m.min(40), true) {
                prop_assert!(mog::geom::is_planar_for_radiance(&q));
            }
        }
    }
}
