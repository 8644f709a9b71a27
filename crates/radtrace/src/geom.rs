//! Radiance's surface primitives as shapes we can intersect, bound and sample.
//!
//! Each shape is built from its primitive's real arguments with the same
//! conventions as Radiance (`o_face.c`, `o_sphere.c`, `o_cone.c`): a polygon's
//! front is where its vertices run counter-clockwise; `bubble`, `tube` and
//! `cup` are the inside-facing twins of `sphere`, `cylinder` and `cone`; a
//! `ring`'s normal is the direction given. Normals returned are the outward
//! (front) geometric normals; materials decide what the back side means.

use glam::DVec3;

/// A ray: origin and unit direction.
#[derive(Debug, Clone, Copy)]
pub struct Ray {
    /// Origin.
    pub org: DVec3,
    /// Unit direction.
    pub dir: DVec3,
}

/// Axis-aligned box.
#[derive(Debug, Clone, Copy)]
pub struct Aabb {
    /// Lowest corner.
    pub lo: DVec3,
    /// Highest corner.
    pub hi: DVec3,
}

impl Aabb {
    /// The empty box (the identity of `union`).
    pub const EMPTY: Aabb = Aabb {
        lo: DVec3::splat(f64::INFINITY),
        hi: DVec3::splat(f64::NEG_INFINITY),
    };

    /// The smallest box holding both.
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb {
            lo: self.lo.min(o.lo),
            hi: self.hi.max(o.hi),
        }
    }

    /// The smallest box holding this one and `p`.
    pub fn with_point(self, p: DVec3) -> Aabb {
        Aabb {
            lo: self.lo.min(p),
            hi: self.hi.max(p),
        }
    }

    /// The centre point.
    pub fn centre(&self) -> DVec3 {
        (self.lo + self.hi) * 0.5
    }

    /// Surface area (the BVH's cost measure).
    pub fn area(&self) -> f64 {
        let d = (self.hi - self.lo).max(DVec3::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    /// Slab test against precomputed inverse direction; returns entry t.
    #[inline]
    pub fn hit(&self, org: DVec3, inv: DVec3, tmax: f64) -> Option<f64> {
        let t0 = (self.lo - org) * inv;
        let t1 = (self.hi - org) * inv;
        let tn = t0.min(t1).max_element().max(0.0);
        let tf = t0.max(t1).min_element().min(tmax);
        // NaN from 0*inf (ray in a slab face) compares false: counted as a hit
        // only when the other slabs allow it, which is the safe side.
        if tn <= tf {
            Some(tn)
        } else {
            None
        }
    }
}

/// A surface shape.
#[derive(Debug, Clone)]
pub enum Shape {
    /// polygon.
    Polygon(Polygon),
    /// `inward` for bubble.
    Sphere {
        /// Centre.
        centre: DVec3,
        /// Radius.
        radius: f64,
        /// Normals point inward (bubble).
        inward: bool,
    },
    /// Cylinder, tube, cone and cup; `r0`/`r1` are the end radii.
    Cone {
        /// Centre of the first end.
        p0: DVec3,
        /// Centre of the second end.
        p1: DVec3,
        /// Radius at `p0` (for a cone).
        r0: f64,
        /// Radius at `p1`.
        r1: f64,
        /// Normals point inward (tube, cup).
        inward: bool,
    },
    /// ring: a disc with a hole, or a disc (`r0` 0).
    Ring {
        /// Centre.
        centre: DVec3,
        /// Unit normal (front side).
        normal: DVec3,
        /// Inner radius.
        r0: f64,
        /// Outer radius.
        r1: f64,
    },
}

/// A planar polygon with its plane, a 2-D projection for the inside test and
/// an ear-clipped triangulation for area sampling.
#[derive(Debug, Clone)]
pub struct Polygon {
    /// The vertices, in order.
    pub verts: Vec<DVec3>,
    /// Unit normal (Newell's, right-handed with the vertex order).
    pub normal: DVec3,
    /// Plane offset: `normal . p == offset` on the plane.
    pub offset: f64,
    /// Area.
    pub area: f64,
    /// The two axes kept when projecting to 2-D (drop the normal's largest).
    axes: (usize, usize),
    /// Triangles (indices into `verts`) and their cumulative areas.
    tris: Vec<[usize; 3]>,
    cum_area: Vec<f64>,
}

/// What was wrong with a shape's arguments (the caller adds the location).
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeError {
    /// Wrong argument count or value.
    Args(String),
    /// A surface of no area (skipped with a warning).
    Degenerate(String),
}

/// A ray-surface hit before shading.
#[derive(Debug, Clone, Copy)]
pub struct GeomHit {
    /// Distance along the ray.
    pub t: f64,
    /// The hit point.
    pub point: DVec3,
    /// Outward (front) unit normal.
    pub normal: DVec3,
}

impl Polygon {
    /// The polygon through `verts` (at least three, not all on a line).
    pub fn new(verts: Vec<DVec3>) -> Result<Polygon, ShapeError> {
        // Newell's method: robust for any planar (even concave) outline.
        let n = verts.len();
        let mut nrm = DVec3::ZERO;
        for i in 0..n {
            let a = verts[i];
            let b = verts[(i + 1) % n];
            nrm += a.cross(b);
        }
        let len = nrm.length();
        let scale = verts
            .iter()
            .map(|v| v.length_squared())
            .fold(0.0, f64::max)
            .max(1e-300);
        if !(len > 1e-12 * scale) {
            return Err(ShapeError::Degenerate(
                "degenerate polygon (zero area)".into(),
            ));
        }
        let normal = nrm / len;
        let area = 0.5 * len;
        let centroid = verts.iter().copied().sum::<DVec3>() / n as f64;
        let offset = normal.dot(centroid);
        let a = normal.abs();
        let drop = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let axes = match drop {
            0 => (1, 2),
            1 => (2, 0),
            _ => (0, 1),
        };
        let mut p = Polygon {
            verts,
            normal,
            offset,
            area,
            axes,
            tris: Vec::new(),
            cum_area: Vec::new(),
        };
        p.triangulate();
        Ok(p)
    }

    fn p2(&self, v: DVec3) -> (f64, f64) {
        (v[self.axes.0], v[self.axes.1])
    }

    /// Even-odd crossing test in the projection plane.
    pub fn inside(&self, p: DVec3) -> bool {
        let (px, py) = self.p2(p);
        let n = self.verts.len();
        let mut c = false;
        let mut j = n - 1;
        for i in 0..n {
            let (xi, yi) = self.p2(self.verts[i]);
            let (xj, yj) = self.p2(self.verts[j]);
            if (yi > py) != (yj > py) && px < (xj - xi) * (py - yi) / (yj - yi) + xi {
                c = !c;
            }
            j = i;
        }
        c
    }

    fn triangulate(&mut self) {
        let n = self.verts.len();
        // Orientation sign of the projected outline, so ears are convex corners.
        let mut s2 = 0.0;
        for i in 0..n {
            let (x0, y0) = self.p2(self.verts[i]);
            let (x1, y1) = self.p2(self.verts[(i + 1) % n]);
            s2 += x0 * y1 - x1 * y0;
        }
        let sign = if s2 >= 0.0 { 1.0 } else { -1.0 };
        let mut idx: Vec<usize> = (0..n).collect();
        let mut tris = Vec::new();
        let mut guard = 0;
        while idx.len() > 3 && guard < 4 * n * n {
            guard += 1;
            let m = idx.len();
            let mut clipped = false;
            for k in 0..m {
                let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
                let (a, b, c) = (
                    self.p2(self.verts[ia]),
                    self.p2(self.verts[ib]),
                    self.p2(self.verts[ic]),
                );
                let cross = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
                if cross * sign <= 0.0 {
                    continue;
                }
                let inside_other = idx.iter().any(|&q| {
                    if q == ia || q == ib || q == ic {
                        return false;
                    }
                    let p = self.p2(self.verts[q]);
                    let d1 = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
                    let d2 = (c.0 - b.0) * (p.1 - b.1) - (c.1 - b.1) * (p.0 - b.0);
                    let d3 = (a.0 - c.0) * (p.1 - c.1) - (a.1 - c.1) * (p.0 - c.0);
                    d1 * sign >= 0.0 && d2 * sign >= 0.0 && d3 * sign >= 0.0
                });
                if inside_other {
                    continue;
                }
                tris.push([ia, ib, ic]);
                idx.remove(k);
                clipped = true;
                break;
            }
            if !clipped {
                break; // self-intersecting outline: fall back to a fan below
            }
        }
        if idx.len() >= 3 {
            for k in 1..idx.len() - 1 {
                tris.push([idx[0], idx[k], idx[k + 1]]);
            }
        }
        let mut acc = 0.0;
        let mut cum = Vec::with_capacity(tris.len());
        for t in &tris {
            let [a, b, c] = t.map(|i| self.verts[i]);
            acc += 0.5 * (b - a).cross(c - a).length();
            cum.push(acc);
        }
        self.tris = tris;
        self.cum_area = cum;
    }

    /// A point uniform over the area from two uniform numbers in [0,1).
    pub fn sample(&self, u: f64, v: f64) -> DVec3 {
        let total = *self.cum_area.last().unwrap_or(&0.0);
        let target = u * total;
        let k = self
            .cum_area
            .partition_point(|&c| c < target)
            .min(self.tris.len().saturating_sub(1));
        let lo = if k == 0 { 0.0 } else { self.cum_area[k - 1] };
        let span = self.cum_area[k] - lo;
        let u2 = if span > 0.0 {
            ((target - lo) / span).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let [a, b, c] = self.tris[k].map(|i| self.verts[i]);
        let su = u2.sqrt();
        a * (1.0 - su) + b * (su * (1.0 - v)) + c * (su * v)
    }
}

fn need(args: &[f64], n: usize, what: &str) -> Result<(), ShapeError> {
    if args.len() != n {
        return Err(ShapeError::Args(format!(
            "{what} needs {n} real arguments, found {}",
            args.len()
        )));
    }
    Ok(())
}

fn v3(a: &[f64]) -> DVec3 {
    DVec3::new(a[0], a[1], a[2])
}

impl Shape {
    /// Builds a shape from a surface primitive's type and real arguments.
    pub fn from_args(ptype: &str, r: &[f64]) -> Result<Shape, ShapeError> {
        match ptype {
            "polygon" => {
                if r.len() < 9 || !r.len().is_multiple_of(3) {
                    return Err(ShapeError::Args(format!(
                        "polygon needs 3 or more vertices (a multiple of 3 reals, at least 9), found {} reals",
                        r.len()
                    )));
                }
                Ok(Shape::Polygon(Polygon::new(r.chunks(3).map(v3).collect())?))
            }
            "sphere" | "bubble" => {
                need(r, 4, ptype)?;
                if !(r[3].abs() > 0.0) {
                    return Err(ShapeError::Degenerate(format!("{ptype} with zero radius")));
                }
                // A negative radius turns a sphere inside out in Radiance.
                Ok(Shape::Sphere {
                    centre: v3(r),
                    radius: r[3].abs(),
                    inward: (ptype == "bubble") != (r[3] < 0.0),
                })
            }
            "cylinder" | "tube" => {
                need(r, 7, ptype)?;
                cone_shape(ptype, v3(r), v3(&r[3..]), r[6], r[6], ptype == "tube")
            }
            "cone" | "cup" => {
                need(r, 8, ptype)?;
                cone_shape(ptype, v3(r), v3(&r[3..]), r[6], r[7], ptype == "cup")
            }
            "ring" => {
                need(r, 8, ptype)?;
                let n = v3(&r[3..]);
                let len = n.length();
                if !(len > 0.0) {
                    return Err(ShapeError::Degenerate("ring with zero normal".into()));
                }
                let (r0, r1) = (r[6].min(r[7]), r[6].max(r[7]));
                if r0 < 0.0 || !(r1 > r0) {
                    return Err(ShapeError::Degenerate(format!(
                        "ring with radii {} and {}",
                        r[6], r[7]
                    )));
                }
                Ok(Shape::Ring {
                    centre: v3(r),
                    normal: n / len,
                    r0,
                    r1,
                })
            }
            _ => Err(ShapeError::Args(format!(
                "'{ptype}' is not a surface we can render"
            ))),
        }
    }

    /// Is it planar (a ray leaving it cannot hit it again)?
    pub fn is_flat(&self) -> bool {
        matches!(self, Shape::Polygon(_) | Shape::Ring { .. })
    }

    /// Its bounding box.
    pub fn bounds(&self) -> Aabb {
        match self {
            Shape::Polygon(p) => p.verts.iter().fold(Aabb::EMPTY, |b, &v| b.with_point(v)),
            Shape::Sphere { centre, radius, .. } => Aabb {
                lo: *centre - *radius,
                hi: *centre + *radius,
            },
            Shape::Cone { p0, p1, r0, r1, .. } => {
                let r = r0.abs().max(r1.abs());
                Aabb {
                    lo: p0.min(*p1) - r,
                    hi: p0.max(*p1) + r,
                }
            }
            Shape::Ring { centre, r1, .. } => Aabb {
                lo: *centre - *r1,
                hi: *centre + *r1,
            },
        }
    }

    /// Nearest hit with `tmin < t < tmax`.
    pub fn intersect(&self, ray: &Ray, tmin: f64, tmax: f64) -> Option<f64> {
        match self {
            Shape::Polygon(p) => {
                let dn = p.normal.dot(ray.dir);
                if dn == 0.0 {
                    return None;
                }
                let t = (p.offset - p.normal.dot(ray.org)) / dn;
                if !(t > tmin && t < tmax) {
                    return None;
                }
                if p.inside(ray.org + ray.dir * t) {
                    Some(t)
                } else {
                    None
                }
            }
            Shape::Sphere { centre, radius, .. } => {
                let oc = ray.org - *centre;
                let b = oc.dot(ray.dir);
                let c = oc.length_squared() - radius * radius;
                let disc = b * b - c;
                if disc < 0.0 {
                    return None;
                }
                let s = disc.sqrt();
                // The subtraction form loses digits far away; use the stable pair.
                let q = if b > 0.0 { -b - s } else { -b + s };
                let (mut t0, mut t1) = (q, if q != 0.0 { c / q } else { q });
                if t0 > t1 {
                    std::mem::swap(&mut t0, &mut t1);
                }
                if t0 > tmin && t0 < tmax {
                    Some(t0)
                } else if t1 > tmin && t1 < tmax {
                    Some(t1)
                } else {
                    None
                }
            }
            Shape::Cone { p0, p1, r0, r1, .. } => {
                let axis = *p1 - *p0;
                let h = axis.length();
                let a = axis / h;
                let k = (r1 - r0) / h;
                let o = ray.org - *p0;
                let od = o.dot(a);
                let dd = ray.dir.dot(a);
                let op = o - a * od;
                let dp = ray.dir - a * dd;
                let rr = r0 + k * od;
                let qa = dp.length_squared() - k * k * dd * dd;
                let qb = 2.0 * (op.dot(dp) - k * rr * dd);
                let qc = op.length_squared() - rr * rr;
                let mut roots = [f64::NAN; 2];
                if qa.abs() < 1e-14 {
                    if qb != 0.0 {
                        roots[0] = -qc / qb;
                    }
                } else {
                    let disc = qb * qb - 4.0 * qa * qc;
                    if disc < 0.0 {
                        return None;
                    }
                    let s = disc.sqrt();
                    let q = -0.5 * (qb + qb.signum() * s);
                    roots = [q / qa, if q != 0.0 { qc / q } else { f64::NAN }];
                    if roots[0] > roots[1] {
                        roots.swap(0, 1);
                    }
                }
                for t in roots {
                    if t > tmin && t < tmax {
                        let s = od + t * dd;
                        if s >= 0.0 && s <= h && r0 + k * s >= 0.0 {
                            return Some(t);
                        }
                    }
                }
                None
            }
            Shape::Ring {
                centre,
                normal,
                r0,
                r1,
            } => {
                let dn = normal.dot(ray.dir);
                if dn == 0.0 {
                    return None;
                }
                let t = (normal.dot(*centre) - normal.dot(ray.org)) / dn;
                if !(t > tmin && t < tmax) {
                    return None;
                }
                let d2 = (ray.org + ray.dir * t - *centre).length_squared();
                if d2 >= r0 * r0 && d2 <= r1 * r1 {
                    Some(t)
                } else {
                    None
                }
            }
        }
    }

    /// The outward (front) unit normal at a point on the surface.
    pub fn normal_at(&self, p: DVec3) -> DVec3 {
        match self {
            Shape::Polygon(poly) => poly.normal,
            Shape::Sphere { centre, inward, .. } => {
                let n = (p - *centre).normalize_or_zero();
                if *inward {
                    -n
                } else {
                    n
                }
            }
            Shape::Cone {
                p0,
                p1,
                r0,
                r1,
                inward,
            } => {
                let axis = *p1 - *p0;
                let h = axis.length();
                let a = axis / h;
                let k = (r1 - r0) / h;
                let rel = p - *p0;
                let radial = (rel - a * rel.dot(a)).normalize_or_zero();
                let n = (radial - a * k).normalize_or_zero();
                if *inward {
                    -n
                } else {
                    n
                }
            }
            Shape::Ring { normal, .. } => *normal,
        }
    }

    /// Its area.
    pub fn area(&self) -> f64 {
        match self {
            Shape::Polygon(p) => p.area,
            Shape::Sphere { radius, .. } => 4.0 * std::f64::consts::PI * radius * radius,
            Shape::Cone { p0, p1, r0, r1, .. } => {
                let h = (*p1 - *p0).length();
                std::f64::consts::PI * (r0 + r1) * (h * h + (r1 - r0).powi(2)).sqrt()
            }
            Shape::Ring { r0, r1, .. } => std::f64::consts::PI * (r1 * r1 - r0 * r0),
        }
    }

    /// A point uniform over the surface's area (spheres are sampled by
    /// solid angle elsewhere) and the outward normal there.
    pub fn sample_area(&self, u: f64, v: f64) -> (DVec3, DVec3) {
        use std::f64::consts::TAU;
        match self {
            Shape::Polygon(p) => (p.sample(u, v), p.normal),
            Shape::Sphere {
                centre,
                radius,
                inward,
            } => {
                let z = 1.0 - 2.0 * u;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let phi = TAU * v;
                let n = DVec3::new(r * phi.cos(), r * phi.sin(), z);
                (*centre + n * *radius, if *inward { -n } else { n })
            }
            Shape::Cone { p0, p1, r0, r1, .. } => {
                // Area density grows linearly with the radius along the axis.
                let (a, b) = (r0.abs(), r1.abs());
                let f = if (b - a).abs() < 1e-12 * (a + b) {
                    u
                } else {
                    ((a * a + u * (b * b - a * a)).sqrt() - a) / (b - a)
                };
                let axis = *p1 - *p0;
                let ax = axis.normalize();
                let (e1, e2) = ax.any_orthonormal_pair();
                let phi = TAU * v;
                let r = r0 + (r1 - r0) * f;
                let p = *p0 + axis * f + (e1 * phi.cos() + e2 * phi.sin()) * r;
                (p, self.normal_at(p))
            }
            Shape::Ring {
                centre,
                normal,
                r0,
                r1,
            } => {
                let r = (r0 * r0 + u * (r1 * r1 - r0 * r0)).sqrt();
                let (e1, e2) = normal.any_orthonormal_pair();
                let phi = TAU * v;
                (*centre + (e1 * phi.cos() + e2 * phi.sin()) * r, *normal)
            }
        }
    }

    /// A rough size, for choosing how finely to sample a source.
    pub fn size(&self) -> f64 {
        match self {
            Shape::Sphere { radius, .. } => 2.0 * radius,
            _ => {
                let b = self.bounds();
                (b.hi - b.lo).max_element()
            }
        }
    }
}

fn cone_shape(
    ptype: &str,
    p0: DVec3,
    p1: DVec3,
    r0: f64,
    r1: f64,
    inward: bool,
) -> Result<Shape, ShapeError> {
    if !((p1 - p0).length() > 0.0) {
        return Err(ShapeError::Degenerate(format!(
            "{ptype} with coincident end points"
        )));
    }
    if r0 < 0.0 || r1 < 0.0 || !(r0 > 0.0 || r1 > 0.0) {
        return Err(ShapeError::Degenerate(format!(
            "{ptype} with radii {r0} and {r1}"
        )));
    }
    Ok(Shape::Cone {
        p0,
        p1,
        r0,
        r1,
        inward,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(o: [f64; 3], d: [f64; 3]) -> Ray {
        Ray {
            org: DVec3::from(o),
            dir: DVec3::from(d).normalize(),
        }
    }

    #[test]
    fn polygon_normal_follows_the_right_hand_rule() {
        let s =
            Shape::from_args("polygon", &[0., 0., 0., 1., 0., 0., 1., 1., 0., 0., 1., 0.]).unwrap();
        assert_eq!(s.normal_at(DVec3::ZERO), DVec3::Z);
        assert_eq!(s.area(), 1.0);
        let t = s
            .intersect(&ray([0.5, 0.5, 2.0], [0., 0., -1.]), 1e-9, f64::INFINITY)
            .unwrap();
        assert!((t - 2.0).abs() < 1e-12);
        assert!(s
            .intersect(&ray([1.5, 0.5, 2.0], [0., 0., -1.]), 1e-9, f64::INFINITY)
            .is_none());
    }

    #[test]
    fn concave_polygons_are_inside_tested_and_sampled_inside() {
        // An L shape: the notch (1.5, 1.5) is outside.
        let l = [
            0., 0., 0., 2., 0., 0., 2., 1., 0., 1., 1., 0., 1., 2., 0., 0., 2., 0.,
        ];
        let Shape::Polygon(p) = Shape::from_args("polygon", &l).unwrap() else {
            panic!()
        };
        assert!((p.area - 3.0).abs() < 1e-12);
        assert!(!p.inside(DVec3::new(1.5, 1.5, 0.0)));
        assert!(p.inside(DVec3::new(0.5, 1.5, 0.0)));
        for i in 0..100 {
            for j in 0..10 {
                let q = p.sample((i as f64 + 0.5) / 100.0, (j as f64 + 0.5) / 10.0);
                assert!(p.inside(q), "{q}");
            }
        }
    }

    #[test]
    fn degenerate_shapes_are_refused() {
        assert!(matches!(
            Shape::from_args("polygon", &[0., 0., 0., 1., 1., 1., 2., 2., 2.]),
            Err(ShapeError::Degenerate(_))
        ));
        assert!(matches!(
            Shape::from_args("sphere", &[0., 0., 0.]),
            Err(ShapeError::Args(_))
        ));
        assert!(matches!(
            Shape::from_args("cylinder", &[0., 0., 0., 0., 0., 0., 1.]),
            Err(ShapeError::Degenerate(_))
        ));
    }

    #[test]
    fn spheres_cones_and_rings_hit_where_expected() {
        let s = Shape::from_args("sphere", &[0., 0., 0., 1.]).unwrap();
        assert!(
            (s.intersect(&ray([0., 0., 5.], [0., 0., -1.]), 1e-9, 1e9)
                .unwrap()
                - 4.0)
                .abs()
                < 1e-12
        );
        assert!(
            (s.intersect(&ray([0., 0., 0.], [0., 0., -1.]), 1e-9, 1e9)
                .unwrap()
                - 1.0)
                .abs()
                < 1e-12
        );
        let b = Shape::from_args("bubble", &[0., 0., 0., 1.]).unwrap();
        assert_eq!(b.normal_at(DVec3::Z), -DVec3::Z);
        let c = Shape::from_args("cylinder", &[0., 0., 0., 0., 0., 2., 1.]).unwrap();
        assert!(
            (c.intersect(&ray([5., 0., 1.], [-1., 0., 0.]), 1e-9, 1e9)
                .unwrap()
                - 4.0)
                .abs()
                < 1e-12
        );
        assert!(c
            .intersect(&ray([5., 0., 3.], [-1., 0., 0.]), 1e-9, 1e9)
            .is_none());
        assert!((c.normal_at(DVec3::new(1., 0., 1.)) - DVec3::X).length() < 1e-12);
        // A cone of radius 1 at z=0 to 0 at z=1: at z=.5 radius .5.
        let k = Shape::from_args("cone", &[0., 0., 0., 0., 0., 1., 1., 0.]).unwrap();
        assert!(
            (k.intersect(&ray([5., 0., 0.5], [-1., 0., 0.]), 1e-9, 1e9)
                .unwrap()
                - 4.5)
                .abs()
                < 1e-12
        );
        let n = k.normal_at(DVec3::new(0.5, 0., 0.5));
        assert!((n - DVec3::new(1., 0., 1.).normalize()).length() < 1e-12);
        let r = Shape::from_args("ring", &[0., 0., 0., 0., 0., 1., 0.5, 1.]).unwrap();
        assert!(r
            .intersect(&ray([0., 0., 1.], [0., 0., -1.]), 1e-9, 1e9)
            .is_none());
        assert!(r
            .intersect(&ray([0.75, 0., 1.], [0., 0., -1.]), 1e-9, 1e9)
            .is_some());
        assert!((r.area() - std::f64::consts::PI * 0.75).abs() < 1e-12);
    }
}

#[cfg(test)]
mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // A ray aimed at any sampled point of a (possibly concave) star
        // polygon hits it there: sampling and intersection agree.
        #[test]
        fn rays_to_sampled_points_hit_them(
            radii in proptest::collection::vec(0.2f64..2.0, 3..9),
            u in 0.0f64..1.0, v in 0.0f64..1.0,
            ox in -3.0f64..3.0, oy in -3.0f64..3.0, oz in 0.5f64..5.0,
        ) {
            let n = radii.len();
            let mut args = Vec::new();
            for (i, r) in radii.iter().enumerate() {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                args.extend_from_slice(&[r * a.cos(), r * a.sin(), 1.0]);
            }
            let s = Shape::from_args("polygon", &args).unwrap();
            let (q, nq) = s.sample_area(u, v);
            prop_assert!((q.z - 1.0).abs() < 1e-12);
            prop_assert!((nq - DVec3::Z).length() < 1e-12);
            let org = DVec3::new(ox, oy, 1.0 + oz);
            let d = q - org;
            let t = s.intersect(&Ray { org, dir: d.normalize() }, 1e-9, f64::INFINITY);
            // Points on the outline itself may fall either side.
            if let Some(t) = t {
                prop_assert!((t - d.length()).abs() < 1e-9);
            } else {
                let Shape::Polygon(p) = &s else { unreachable!() };
                let near_edge = (0..n).any(|i| {
                    let (a, b) = (p.verts[i], p.verts[(i + 1) % n]);
                    let ab = b - a;
                    let w = ((q - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
                    (a + ab * w - q).length() < 1e-7
                });
                prop_assert!(near_edge, "missed an inside point {q}");
            }
        }

        // Triangulation keeps the area.
        #[test]
        fn triangulation_keeps_the_area(radii in proptest::collection::vec(0.2f64..2.0, 3..12)) {
            let n = radii.len();
            let mut args = Vec::new();
            for (i, r) in radii.iter().enumerate() {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                args.extend_from_slice(&[r * a.cos(), 0.0, r * a.sin()]);
            }
            let Shape::Polygon(p) = Shape::from_args("polygon", &args).unwrap() else { unreachable!() };
            let tri: f64 = p.cum_area.last().copied().unwrap_or(0.0);
            prop_assert!((tri - p.area).abs() < 1e-9 * p.area.max(1.0), "{} vs {}", tri, p.area);
        }
    }
}
