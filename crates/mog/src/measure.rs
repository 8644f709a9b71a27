//! Exact extents and surface areas of MOG surfaces, in the stream's own
//! units (callers convert with [`Units::metres`]).
//!
//! Extents are those of the surface itself, not of its control points: a
//! disc of radius r with unit normal n reaches `r * sqrt(1 - n_i^2)` along
//! axis i (as Radiance's `circle2bbox` computes for cones and rings), a cone
//! frustum is the hull of its end circles, and a torus section is bounded by
//! maximising over the swept angle in closed form (see [`torus_extent`]).

use crate::record::*;
use crate::scene::Geometry;
use glam::DVec3;
use std::f64::consts::PI;

/// An axis-aligned box; empty until a point is added.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bbox {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

impl Default for Bbox {
    fn default() -> Self {
        Bbox::EMPTY
    }
}

impl Bbox {
    /// The box of nothing: adding any point makes it that point.
    pub const EMPTY: Bbox = Bbox {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// True when nothing was added.
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    /// Grows the box to hold a point.
    pub fn add_point(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// Grows the box to hold another.
    pub fn add_box(&mut self, b: &Bbox) {
        if !b.is_empty() {
            self.min = self.min.min(b.min);
            self.max = self.max.max(b.max);
        }
    }

    /// The box of `c ± h` per axis.
    pub fn around(c: DVec3, h: DVec3) -> Bbox {
        Bbox {
            min: c - h,
            max: c + h,
        }
    }
}

/// Half-extents along x, y, z of a circle of radius `r` facing `normal`
/// (any non-zero length).
pub fn circle_half_extent(normal: DVec3, r: f64) -> DVec3 {
    let n = normal.normalize();
    // sqrt(1 - n_i^2) written as the length of the other two components
    // keeps full precision when n is nearly along an axis.
    DVec3::new(n.y.hypot(n.z), n.x.hypot(n.z), n.x.hypot(n.y)) * r
}

/// The extent of a circle (a disc's rim).
pub fn circle_extent(centre: DVec3, normal: DVec3, r: f64) -> Bbox {
    Bbox::around(centre, circle_half_extent(normal, r))
}

/// The extent of a frustum (or cylinder) from `p0` radius `r0` to `p1`
/// radius `r1`: the hull of its end circles. A zero-length axis has no
/// orientation (Radiance drops it); its extent is the two centres.
pub fn frustum_extent(p0: DVec3, r0: f64, p1: DVec3, r1: f64) -> Bbox {
    let axis = p1 - p0;
    let mut b = Bbox::EMPTY;
    if axis == DVec3::ZERO {
        b.add_point(p0);
        return b;
    }
    b.add_box(&circle_extent(p0, axis, r0));
    b.add_box(&circle_extent(p1, axis, r1));
    b
}

/// The orthonormal frame of a torus section: unit axis `a`, unit start `s`
/// (the start direction's part across the axis) and `t = a × s`, so the
/// pipe's centre line is `c + R (cos θ s + sin θ t)`, θ in [0, sweep].
pub fn torus_frame(t: &Torus) -> (DVec3, DVec3, DVec3) {
    let a = t.axis.normalize();
    let s = (t.start - a * t.start.dot(a)).normalize();
    (a, s, a.cross(s))
}

/// The exact extent of a torus section (its tube; end caps lie inside it).
///
/// Along a unit direction e, a point of the tube at sweep angle θ and tube
/// angle φ has `e·p = e·c + (R + r cos φ) g(θ) + r sin φ k` with
/// `g = e·u(θ)`, `k = e·a`. Maximising over φ gives
/// `R g + r sqrt(g² + k²)`, a convex function of g, so over the sweep its
/// maximum is at the smallest or largest g; g(θ) = A cos θ + B sin θ takes
/// those at the sweep's ends or where θ = atan2(B, A) (+π) falls inside the
/// sweep. The minimum is the mirror case.
pub fn torus_extent(t: &Torus) -> Bbox {
    let (a, s, tt) = torus_frame(t);
    let sweep = t.sweep_deg.to_radians();
    let (big_r, r) = (t.bend_radius, t.pipe_radius);
    let mut lo = DVec3::ZERO;
    let mut hi = DVec3::ZERO;
    for i in 0..3 {
        let (ga, gb, k) = (s[i], tt[i], a[i]);
        let g = |th: f64| ga * th.cos() + gb * th.sin();
        let mut cand = vec![0.0, sweep];
        if ga != 0.0 || gb != 0.0 {
            let th0 = gb.atan2(ga).rem_euclid(2.0 * PI);
            for th in [th0, (th0 + PI).rem_euclid(2.0 * PI)] {
                if th <= sweep || t.sweep_deg >= 360.0 {
                    cand.push(th);
                }
            }
        }
        let (mut gmin, mut gmax) = (f64::INFINITY, f64::NEG_INFINITY);
        for &th in &cand {
            let v = g(th);
            gmin = gmin.min(v);
            gmax = gmax.max(v);
        }
        // At a full turn the extremes are exactly ±|(A, B)|.
        if t.sweep_deg >= 360.0 {
            let m = ga.hypot(gb);
            gmin = -m;
            gmax = m;
        }
        let up = |g: f64| big_r * g + r * g.hypot(k);
        let down = |g: f64| big_r * g - r * g.hypot(k);
        hi[i] = up(gmin).max(up(gmax));
        lo[i] = down(gmin).min(down(gmax));
    }
    Bbox {
        min: t.centre + lo,
        max: t.centre + hi,
    }
}

/// The extent of a surface.
pub fn extent(g: &Geometry) -> Bbox {
    let mut b = Bbox::EMPTY;
    match g {
        Geometry::Polygon(p) => {
            // Holes lie inside the outer loop; a stray one still counts, so
            // the box is never smaller than what a renderer is handed.
            for &v in p.outer.iter().chain(p.holes.iter().flatten()) {
                b.add_point(v);
            }
        }
        Geometry::Sphere(s) => b = Bbox::around(s.centre, DVec3::splat(s.radius)),
        Geometry::Cylinder(c) => b = frustum_extent(c.p0, c.radius, c.p1, c.radius),
        Geometry::Reducer(r) => b = frustum_extent(r.p0, r.r0, r.p1, r.r1),
        Geometry::Torus(t) => b = torus_extent(t),
        Geometry::Disc(d) => b = circle_extent(d.centre, d.normal, d.radius),
        Geometry::Face { vertices, face } => {
            for &i in &face.indices {
                if let Some(&v) = vertices.positions.get(i as usize) {
                    b.add_point(v);
                }
            }
        }
    }
    b
}

/// The area after triangulation: for a polygon or face, the sum of the 3D
/// areas of the triangles [`crate::geom::triangulate()`] makes of it (what a
/// renderer given triangles sees); every other surface as [`area`]. A
/// planar face's triangles cover its Newell area exactly, so only faces off
/// their plane are triangulated; a face that cannot be triangulated (zero
/// area, crossing loops) counts its Newell area.
pub fn triangulated_area(g: &Geometry) -> f64 {
    triangulated_area_given(g, area(g))
}

/// [`triangulated_area`] when the Newell area `newell` (= [`area`]) is known
/// already: the common cases (triangles, planar faces, curved surfaces)
/// cost a check, not a second measurement.
pub fn triangulated_area_given(g: &Geometry, newell: f64) -> f64 {
    let poly = match g {
        Geometry::Polygon(p) if p.outer.len() == 3 && p.holes.is_empty() => return newell,
        Geometry::Face { face, .. } if face.indices.len() == 3 => return newell,
        Geometry::Polygon(p) => std::borrow::Cow::Borrowed(p),
        Geometry::Face { vertices, face } => std::borrow::Cow::Owned(Polygon {
            outer: face
                .indices
                .iter()
                .filter_map(|&i| vertices.positions.get(i as usize).copied())
                .collect(),
            holes: Vec::new(),
        }),
        _ => return newell,
    };
    let all = || poly.outer.iter().chain(poly.holes.iter().flatten());
    // Most CAD faces lie in a coordinate plane: one exact comparison each.
    let Some(&p0) = poly.outer.first() else {
        return newell;
    };
    if (0..3).any(|k| all().all(|p| p[k] == p0[k])) {
        return newell;
    }
    let planar = match crate::geom::best_fit_plane(&poly.outer) {
        Some(pl) => {
            let size = all().fold(0.0f64, |m, p| m.max(p.abs().max_element()));
            all().all(|p| (pl.normal.dot(*p) - pl.offset).abs() <= 1e-12 * size)
        }
        None => true,
    };
    if planar {
        return newell;
    }
    match crate::geom::triangulate(&poly) {
        Ok(tris) => tris
            .iter()
            .map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length())
            .sum(),
        Err(_) => newell,
    }
}

/// The surface area: polygons less their holes, by their Newell normals
/// (a non-planar face counts the area of its projection on its best-fit
/// plane; see [`triangulated_area`] for the other reading); spheres 4πr²; pipes their
/// lateral area plus end discs when capped; torus sections by Pappus'
/// theorem, 2πr · Rθ, plus two end discs when capped and open; discs and
/// rings π(r² − r_inner²).
pub fn area(g: &Geometry) -> f64 {
    match g {
        Geometry::Polygon(p) => crate::geom::polygon_area(p),
        Geometry::Sphere(s) => 4.0 * PI * s.radius * s.radius,
        Geometry::Cylinder(c) => {
            let h = (c.p1 - c.p0).length();
            2.0 * PI * c.radius * h
                + if c.capped {
                    2.0 * PI * c.radius * c.radius
                } else {
                    0.0
                }
        }
        Geometry::Reducer(r) => {
            let h = (r.p1 - r.p0).length();
            let slant = (r.r0 - r.r1).hypot(h);
            PI * (r.r0 + r.r1) * slant
                + if r.capped {
                    PI * (r.r0 * r.r0 + r.r1 * r.r1)
                } else {
                    0.0
                }
        }
        Geometry::Torus(t) => {
            let lateral = 2.0 * PI * t.pipe_radius * t.bend_radius * t.sweep_deg.to_radians();
            let caps = if t.capped && t.sweep_deg < 360.0 {
                2.0 * PI * t.pipe_radius * t.pipe_radius
            } else {
                0.0
            };
            lateral + caps
        }
        Geometry::Disc(d) => PI * (d.radius * d.radius - d.inner_radius * d.inner_radius),
        Geometry::Face { vertices, face } => {
            let pts: Vec<DVec3> = face
                .indices
                .iter()
                .filter_map(|&i| vertices.positions.get(i as usize).copied())
                .collect();
            crate::geom::loop_area(&pts)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_non_planar_face_has_two_areas() {
        // A unit square with one corner lifted by 1: Newell projects it on
        // its best-fit plane, triangulation adds up two tilted triangles.
        let pts = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let g = Geometry::Polygon(Polygon {
            outer: pts,
            holes: vec![],
        });
        let newell = area(&g);
        let tri = triangulated_area(&g);
        // Newell normal (-1, -1, 2): area |N| / 2 = sqrt(6) / 2 = sqrt(1.5).
        assert!((newell - 1.5f64.sqrt()).abs() < 1e-15, "{newell}");
        // Either diagonal gives two triangles of areas sqrt(2)/2 and 1/2 or
        // sqrt(3)/2 twice; both exceed the projection.
        assert!(tri > newell + 0.05, "{tri} {newell}");
        let square = Geometry::Polygon(Polygon {
            outer: vec![
                DVec3::new(0.0, 0.0, 2.0),
                DVec3::new(3.0, 0.0, 2.0),
                DVec3::new(3.0, 2.0, 2.0),
                DVec3::new(0.0, 2.0, 2.0),
            ],
            holes: vec![],
        });
        assert_eq!(triangulated_area(&square), area(&square));
        assert_eq!(area(&square), 6.0);
    }

    fn torus(sweep: f64, big_r: f64, r: f64) -> Torus {
        Torus {
            centre: DVec3::new(1.0, 2.0, 3.0),
            axis: DVec3::Z,
            start: DVec3::X,
            bend_radius: big_r,
            pipe_radius: r,
            sweep_deg: sweep,
            capped: false,
        }
    }

    /// The extent by dense sampling of the tube, for comparison.
    fn sampled(t: &Torus) -> Bbox {
        let (a, s, tt) = torus_frame(t);
        let mut b = Bbox::EMPTY;
        let n = 720;
        for i in 0..=n {
            let th = t.sweep_deg.to_radians() * i as f64 / n as f64;
            let u = s * th.cos() + tt * th.sin();
            for j in 0..n {
                let ph = 2.0 * PI * j as f64 / n as f64;
                b.add_point(
                    t.centre
                        + u * (t.bend_radius + t.pipe_radius * ph.cos())
                        + a * (t.pipe_radius * ph.sin()),
                );
            }
        }
        b
    }

    #[test]
    fn quarter_torus_extent_is_exact() {
        // Centre line from +x (angle 0) to +y (90 degrees) about +z; the open
        // ends are discs in the x-z and y-z planes, so the tube stops at
        // x = 1 and y = 2 exactly, and bulges 0.5 beyond the bend radius.
        let b = torus_extent(&torus(90.0, 2.0, 0.5));
        assert!(
            (b.min - DVec3::new(1.0, 2.0, 2.5)).abs().max_element() < 1e-15,
            "{b:?}"
        );
        assert!(
            (b.max - DVec3::new(3.5, 4.5, 3.5)).abs().max_element() < 1e-15,
            "{b:?}"
        );
    }

    #[test]
    fn torus_extent_matches_sampling() {
        for (sweep, big_r, r, axis, start) in [
            (90.0, 2.0, 0.5, DVec3::Z, DVec3::X),
            (
                200.0,
                1.0,
                0.3,
                DVec3::new(1.0, 1.0, 0.3),
                DVec3::new(0.0, 1.0, -1.0),
            ),
            (
                360.0,
                1.5,
                0.2,
                DVec3::new(0.2, -1.0, 0.5),
                DVec3::new(1.0, 0.0, 0.0),
            ),
            (
                45.0,
                0.2,
                0.5,
                DVec3::new(0.0, 1.0, 1.0),
                DVec3::new(1.0, 0.0, 0.0),
            ),
        ] {
            let t = Torus {
                axis,
                start,
                ..torus(sweep, big_r, r)
            };
            let e = torus_extent(&t);
            let s = sampled(&t);
            // The exact box contains every sample and is within the sampling
            // error (chord sag of 0.5 degree steps) of them.
            let sag = (big_r + r) * (1.0 - (PI / 720.0).cos()) + 1e-12;
            assert!(
                (e.min - s.min).max_element() <= 1e-12 && (s.max - e.max).max_element() <= 1e-12
            );
            assert!(
                (s.min - e.min).max_element() <= sag * 4.0,
                "{sweep}: {:?} {:?}",
                e,
                s
            );
            assert!(
                (e.max - s.max).max_element() <= sag * 4.0,
                "{sweep}: {:?} {:?}",
                e,
                s
            );
        }
    }

    #[test]
    fn disc_and_pipe_extents_are_those_of_their_circles() {
        let d = Geometry::Disc(Disc {
            centre: DVec3::ZERO,
            normal: DVec3::new(0.0, 0.0, 2.0),
            radius: 3.0,
            inner_radius: 1.0,
        });
        assert_eq!(
            extent(&d),
            Bbox {
                min: DVec3::new(-3.0, -3.0, 0.0),
                max: DVec3::new(3.0, 3.0, 0.0)
            }
        );
        let c = Geometry::Cylinder(Cylinder {
            p0: DVec3::ZERO,
            p1: DVec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
            capped: false,
        });
        assert_eq!(
            extent(&c),
            Bbox {
                min: DVec3::new(-1.0, -1.0, 0.0),
                max: DVec3::new(1.0, 1.0, 5.0)
            }
        );
        // A cone to an apex: the base circle and the apex point.
        let k = Geometry::Reducer(Reducer {
            p0: DVec3::ZERO,
            r0: 2.0,
            p1: DVec3::new(4.0, 0.0, 0.0),
            r1: 0.0,
            capped: true,
        });
        assert_eq!(
            extent(&k),
            Bbox {
                min: DVec3::new(0.0, -2.0, -2.0),
                max: DVec3::new(4.0, 2.0, 2.0)
            }
        );
        // Tilted 45 degrees: the rim reaches r / sqrt(2) along x and z.
        let t = circle_extent(DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0), 2.0);
        assert!(
            (t.max - DVec3::new(2f64.sqrt(), 2.0, 2f64.sqrt()))
                .abs()
                .max_element()
                < 1e-15
        );
    }

    #[test]
    fn areas() {
        let c = Geometry::Cylinder(Cylinder {
            p0: DVec3::ZERO,
            p1: DVec3::new(0.0, 0.0, 2.0),
            radius: 1.0,
            capped: true,
        });
        assert!((area(&c) - 6.0 * PI).abs() < 1e-12);
        let cone = Geometry::Reducer(Reducer {
            p0: DVec3::ZERO,
            r0: 3.0,
            p1: DVec3::new(0.0, 0.0, 4.0),
            r1: 0.0,
            capped: false,
        });
        assert!((area(&cone) - 15.0 * PI).abs() < 1e-12);
        let ring = Geometry::Disc(Disc {
            centre: DVec3::ZERO,
            normal: DVec3::Z,
            radius: 2.0,
            inner_radius: 1.0,
        });
        assert!((area(&ring) - 3.0 * PI).abs() < 1e-12);
        let full = Geometry::Torus(torus(360.0, 2.0, 0.5));
        assert!((area(&full) - 4.0 * PI * PI * 2.0 * 0.5).abs() < 1e-12);
        let quarter = Geometry::Torus(Torus {
            capped: true,
            ..torus(90.0, 2.0, 0.5)
        });
        assert!((area(&quarter) - (PI * PI * 2.0 * 0.5 + 2.0 * PI * 0.25)).abs() < 1e-12);
    }
}
