//! Geometry the MOG filters share: normals, planes, areas, planarity as
//! Radiance judges it, point-in-polygon, loop orientation, transforms, and
//! the three face operations [`punch()`], [`keyhole()`] and [`triangulate()`].
//!
//! Shape of the module:
//! * this file holds the small measurements every tool uses (Newell normals,
//!   best-fit planes, areas, Radiance's planarity test, containment);
//! * [`predicates`] holds the exact orientation tests every yes/no decision
//!   about a face is made with, so decisions never contradict each other;
//! * [`punch`](mod@punch) checks and orders the loops of a face,
//!   [`keyhole`](mod@keyhole) bridges holes into one loop, and
//!   [`triangulate`](mod@triangulate) clips ears off that loop;
//! * [`transform`](mod@transform) moves records by an affine matrix.
//!
//! Nothing here knows a file format or a stream: the streaming bodies of
//! `mogpunch` and `mogtri` are in [`crate::filter`], over
//! [`crate::stream`]'s sources and sinks.
//!
//! All faces are worked on in a 2D frame that drops the coordinate axis
//! closest to the face normal, as Radiance's own `inface` does: the 2D
//! coordinates are then the input coordinates themselves (less a local
//! origin), so nothing is rotated and rounded, and every output vertex is an
//! input vertex, bit for bit.
//!
//! ```
//! use glam::DVec3;
//! use mog::geom;
//! use mog::Polygon;
//! let square = |s: f64, z: f64| {
//!     vec![DVec3::new(0.0, 0.0, z), DVec3::new(s, 0.0, z), DVec3::new(s, s, z), DVec3::new(0.0, s, z)]
//! };
//! let mut hole = square(1.0, 0.0);
//! for p in &mut hole {
//!     *p += DVec3::new(1.0, 1.0, 0.0);
//! }
//! let face = Polygon { outer: square(4.0, 0.0), holes: vec![hole] };
//! assert_eq!(geom::polygon_area(&face), 15.0);
//! let tris = geom::triangulate(&face).unwrap();
//! assert_eq!(tris.len(), 8);
//! let ring = geom::keyhole(&face).unwrap();
//! assert_eq!(ring.len(), 4 + 4 + 2);
//! ```

pub mod keyhole;
pub mod predicates;
pub mod punch;
pub mod transform;
pub mod triangulate;

pub use keyhole::keyhole;
pub use punch::{punch, FaceError, LoopId, PunchError};
pub use transform::{transform_record, TransformError};
pub use triangulate::{triangulate, triangulate_indices};

use crate::record::Polygon;
use glam::DVec3;
use predicates::{orient2d, orient_sign, P2};

/// Radiance's allowed vertex error for planarity (`VERTEPS` in
/// `src/common/face.c`, double-precision build).
pub const RADIANCE_VERTEPS: f64 = 1e-5;
/// Radiance's `FTINY` (double-precision build), used to drop a closing
/// vertex that repeats the first.
pub const RADIANCE_FTINY: f64 = 1e-6;

/// The Newell normal of a loop: not normalised; its length is twice the
/// area of a planar loop and it points to the side from which the loop runs
/// anticlockwise. Computed about the first vertex, so coordinates near 1e7
/// lose no more digits than the loop's own extent needs. Zero for fewer than
/// three points.
pub fn newell_normal(points: &[DVec3]) -> DVec3 {
    let Some(&p0) = points.first() else {
        return DVec3::ZERO;
    };
    let mut n = DVec3::ZERO;
    for w in points.windows(2) {
        n += (w[0] - p0).cross(w[1] - p0);
    }
    n
}

/// The area of a loop, measured in its own best-fit plane (half the length
/// of its Newell normal). Always >= 0.
pub fn loop_area(points: &[DVec3]) -> f64 {
    newell_normal(points).length() * 0.5
}

/// The area of a face: its outer loop less its holes, each hole measured
/// in the outer loop's plane (so a hole's winding does not matter). Zero
/// when the outer loop has no area.
pub fn polygon_area(poly: &Polygon) -> f64 {
    let n = newell_normal(&poly.outer);
    let len = n.length();
    if len == 0.0 || !len.is_finite() {
        return 0.0;
    }
    let unit = n / len;
    let holes: f64 = poly
        .holes
        .iter()
        .map(|h| newell_normal(h).dot(unit).abs())
        .sum();
    (len - holes) * 0.5
}

/// A plane `normal . p == offset`, `normal` of unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: DVec3,
    /// Signed distance of the plane from the origin along the normal.
    pub offset: f64,
}

impl Plane {
    /// Signed distance of `p` from the plane (positive on the normal's side).
    pub fn distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// The best-fit plane of a loop: Newell's normal (the least-squares normal
/// for a polygon, robust to one bad vertex) through the mean of the
/// vertices. `None` when the loop has no area or is not finite.
pub fn best_fit_plane(points: &[DVec3]) -> Option<Plane> {
    let n = newell_normal(points);
    let len = n.length();
    if len == 0.0 || !len.is_finite() {
        return None;
    }
    let normal = n / len;
    let p0 = points[0];
    let mean = points.iter().fold(DVec3::ZERO, |s, &p| s + (p - p0)) / points.len() as f64;
    Some(Plane {
        normal,
        offset: normal.dot(p0) + normal.dot(mean),
    })
}

fn rad_dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Radiance's `normalize` from `src/common/fvect.c`, including its first-order
/// shortcut near unit length, so our numbers match its numbers.
fn rad_normalize(v: &mut [f64; 3]) -> f64 {
    let mut d = rad_dot(*v, *v);
    if d == 0.0 {
        return 0.0;
    }
    let len;
    if (1.0 - RADIANCE_FTINY..=1.0 + RADIANCE_FTINY).contains(&d) {
        len = 0.5 + 0.5 * d;
        d = 2.0 - len;
    } else {
        len = d.sqrt();
        d = 1.0 / len;
    }
    v[0] *= d;
    v[1] *= d;
    v[2] *= d;
    len
}

/// How far a polygon is from planar, measured exactly as Radiance's
/// `getface` (`src/common/face.c`) measures it; Radiance warns
/// "non-planar vertex" when this exceeds [`RADIANCE_VERTEPS`] (1e-5).
///
/// Radiance's test, reproduced operation for operation: drop a last vertex
/// within `FTINY` of the first (when there are more than three); take the
/// unit normal from the fan of cross products about vertex 0; then walk the
/// vertices keeping the running mean of `normal . v`. If the first vertex's
/// `|normal . v0| <= 1e-5` (a plane through the origin) each vertex is
/// tested absolutely, `|normal . v_i - mean|`; otherwise relatively,
/// `|1 - normal . v_i / mean|`. So the tolerance is relative to the plane's
/// distance from the coordinate origin, not to the face's size. Returns the
/// largest value tested; 0 for triangles and zero-area polygons, which
/// Radiance does not test.
pub fn nonplanarity(points: &[DVec3]) -> f64 {
    let v: Vec<[f64; 3]> = points.iter().map(|p| p.to_array()).collect();
    let mut nv = v.len();
    if nv < 3 {
        return 0.0;
    }
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    if nv > 3 {
        let d = sub(v[0], v[nv - 1]);
        if rad_dot(d, d) <= RADIANCE_FTINY * RADIANCE_FTINY {
            nv -= 1;
        }
    }
    let mut norm = [0.0f64; 3];
    let mut v1 = sub(v[1], v[0]);
    for p in &v[2..nv] {
        let v2 = sub(*p, v[0]);
        let v3 = [
            v1[1] * v2[2] - v1[2] * v2[1],
            v1[2] * v2[0] - v1[0] * v2[2],
            v1[0] * v2[1] - v1[1] * v2[0],
        ];
        norm[0] += v3[0];
        norm[1] += v3[1];
        norm[2] += v3[2];
        v1 = v2;
    }
    if rad_normalize(&mut norm) == 0.0 || nv <= 3 {
        return 0.0;
    }
    let mut offset = rad_dot(norm, v[0]);
    let smalloff = offset.abs() <= RADIANCE_VERTEPS;
    let mut worst = 0.0f64;
    for (i, p) in v.iter().enumerate().take(nv).skip(1) {
        let d1 = rad_dot(norm, *p);
        let fi = i as f64;
        let dev = if smalloff {
            (d1 - offset / fi).abs()
        } else {
            (1.0 - d1 * fi / offset).abs()
        };
        // NaN (a zero running offset) counts as bad, as Radiance's `>` would not.
        worst = if dev.is_nan() {
            f64::INFINITY
        } else {
            worst.max(dev)
        };
        offset += d1;
    }
    worst
}

/// True when Radiance would accept the polygon without a "non-planar
/// vertex" warning: [`nonplanarity`] within [`RADIANCE_VERTEPS`].
pub fn is_planar_for_radiance(points: &[DVec3]) -> bool {
    nonplanarity(points) <= RADIANCE_VERTEPS
}

/// True when the loop runs anticlockwise seen from the side `normal` points to.
pub fn is_anticlockwise(points: &[DVec3], normal: DVec3) -> bool {
    newell_normal(points).dot(normal) > 0.0
}

/// Reverses a loop in place keeping its first vertex first.
pub fn reverse_loop(points: &mut [DVec3]) {
    if points.len() > 1 {
        points[1..].reverse();
    }
}

/// Makes a loop run anticlockwise (`anticlockwise = true`) or clockwise
/// about `normal`; returns whether it was reversed.
pub fn wind_loop(points: &mut [DVec3], normal: DVec3, anticlockwise: bool) -> bool {
    if is_anticlockwise(points, normal) != anticlockwise {
        reverse_loop(points);
        true
    } else {
        false
    }
}

/// Where a point lies relative to a loop or face, decided exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Containment {
    /// Strictly inside.
    Inside,
    /// On an edge or a vertex.
    Boundary,
    /// Strictly outside.
    Outside,
}

/// The 2D working frame of a face: the two coordinate axes other than the
/// one closest to the normal, ordered so that a loop anticlockwise about the
/// normal is anticlockwise in 2D, measured from a local origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Index of the coordinate used as 2D x.
    pub xi: usize,
    /// Index of the coordinate used as 2D y.
    pub yi: usize,
    /// The local origin subtracted first.
    pub origin: DVec3,
}

impl Frame {
    /// The frame for a face with this (nonzero) normal, about `origin`.
    pub fn new(normal: DVec3, origin: DVec3) -> Frame {
        let a = normal.abs();
        let ax = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let (xi, yi) = ((ax + 1) % 3, (ax + 2) % 3);
        if normal[ax] < 0.0 {
            Frame {
                xi: yi,
                yi: xi,
                origin,
            }
        } else {
            Frame { xi, yi, origin }
        }
    }
    /// The 2D coordinates of a point. Subtracting the local origin is exact
    /// whenever the point is within a factor of two of it (Sterbenz), which
    /// covers millimetre features on coordinates near 1e7.
    pub fn project(&self, p: DVec3) -> P2 {
        [
            p[self.xi] - self.origin[self.xi],
            p[self.yi] - self.origin[self.yi],
        ]
    }
}

/// Where `p` lies relative to a 2D loop, by winding number with exact tests
/// (so weakly simple loops such as keyholes are handled too).
pub fn point_in_loop_2d(pts: &[P2], p: P2) -> Containment {
    let n = pts.len();
    let mut wn = 0i64;
    for i in 0..n {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        if predicates::on_segment(a, b, p) {
            return Containment::Boundary;
        }
        if a[1] <= p[1] {
            if b[1] > p[1] && orient2d(a, b, p) > 0.0 {
                wn += 1;
            }
        } else if b[1] <= p[1] && orient2d(a, b, p) < 0.0 {
            wn -= 1;
        }
    }
    if wn != 0 {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

/// Where `p` lies relative to a loop, in the loop's plane: `p` is projected
/// along the coordinate axis closest to `normal`, as Radiance's `inface` does.
pub fn point_in_loop(points: &[DVec3], normal: DVec3, p: DVec3) -> Containment {
    let Some(&o) = points.first() else {
        return Containment::Outside;
    };
    let f = Frame::new(normal, o);
    let pts: Vec<P2> = points.iter().map(|&q| f.project(q)).collect();
    point_in_loop_2d(&pts, f.project(p))
}

/// Where `p` lies relative to a face (inside the outer loop and not inside
/// any hole), in the face's plane. Holes may have either winding.
pub fn point_in_polygon(poly: &Polygon, p: DVec3) -> Containment {
    let n = newell_normal(&poly.outer);
    if n == DVec3::ZERO || !n.is_finite() {
        return Containment::Outside;
    }
    match point_in_loop(&poly.outer, n, p) {
        Containment::Inside => {}
        other => return other,
    }
    for h in &poly.holes {
        match point_in_loop(h, n, p) {
            Containment::Inside => return Containment::Outside,
            Containment::Boundary => return Containment::Boundary,
            Containment::Outside => {}
        }
    }
    Containment::Inside
}

/// Signed doubled area of a 2D loop (positive anticlockwise), exact in sign
/// for triangles, accurate to rounding otherwise.
pub(crate) fn signed_area2_2d(pts: &[P2]) -> f64 {
    let n = pts.len();
    if n < 3 {
        return 0.0;
    }
    if n == 3 {
        return orient2d(pts[0], pts[1], pts[2]);
    }
    let o = pts[0];
    let mut s = 0.0;
    for i in 1..n - 1 {
        let a = pts[i];
        let b = pts[i + 1];
        s += (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    }
    s
}

/// Exact: are all points of a 2D loop on one line?
pub(crate) fn collinear_2d(pts: &[P2]) -> bool {
    let Some(&a) = pts.first() else { return true };
    let Some(&b) = pts.iter().find(|&&p| p != a) else {
        return true;
    };
    pts.iter().all(|&p| orient_sign(a, b, p) == 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    fn square() -> Vec<DVec3> {
        vec![
            v(0.0, 0.0, 0.0),
            v(2.0, 0.0, 0.0),
            v(2.0, 2.0, 0.0),
            v(0.0, 2.0, 0.0),
        ]
    }

    #[test]
    fn newell_area_and_direction() {
        let s = square();
        assert_eq!(newell_normal(&s), v(0.0, 0.0, 8.0));
        assert_eq!(loop_area(&s), 4.0);
        let mut r = s.clone();
        reverse_loop(&mut r);
        assert_eq!(r[0], s[0]);
        assert_eq!(newell_normal(&r), v(0.0, 0.0, -8.0));
        assert!(is_anticlockwise(&s, DVec3::Z));
        assert!(wind_loop(&mut r, DVec3::Z, true));
        assert_eq!(r, s);
        assert_eq!(newell_normal(&s[..2]), DVec3::ZERO);
    }

    #[test]
    fn far_coordinates_keep_their_area() {
        // A 1 mm square at 1e7 m: the naive cross products of raw coordinates
        // would cancel catastrophically.
        let o = v(1e7, 1e7, 100.0);
        let s: Vec<DVec3> = [
            v(0.0, 0.0, 0.0),
            v(0.001, 0.0, 0.0),
            v(0.001, 0.001, 0.0),
            v(0.0, 0.001, 0.0),
        ]
        .iter()
        .map(|&p| p + o)
        .collect();
        // The true side lengths of the stored (rounded) coordinates.
        let dx = s[1].x - s[0].x;
        let dy = s[2].y - s[1].y;
        let a = loop_area(&s);
        assert!((a - dx * dy).abs() <= 1e-15 * a, "{a} vs {}", dx * dy);
    }

    #[test]
    fn polygon_area_subtracts_holes_of_either_winding() {
        let hole = vec![
            v(0.5, 0.5, 0.0),
            v(1.0, 0.5, 0.0),
            v(1.0, 1.0, 0.0),
            v(0.5, 1.0, 0.0),
        ];
        let mut p = Polygon {
            outer: square(),
            holes: vec![hole.clone()],
        };
        assert_eq!(polygon_area(&p), 3.75);
        reverse_loop(&mut p.holes[0]);
        assert_eq!(polygon_area(&p), 3.75);
        assert_eq!(polygon_area(&Polygon::default()), 0.0);
    }

    #[test]
    fn best_fit_plane_of_a_tilted_square() {
        let s: Vec<DVec3> = square().iter().map(|p| v(p.x, p.y, 3.0 + p.x)).collect();
        let pl = best_fit_plane(&s).unwrap();
        let k = 1.0 / 2f64.sqrt();
        assert!((pl.normal - v(-k, 0.0, k)).length() < 1e-15);
        for p in &s {
            assert!(pl.distance(*p).abs() < 1e-14);
        }
        assert!(best_fit_plane(&[v(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0), v(2.0, 2.0, 2.0)]).is_none());
    }

    #[test]
    fn radiance_planarity_is_relative_to_the_plane_offset() {
        // Plane z = 10: relative test, 1e-5 of 10 is 1e-4.
        let lift = |dz: f64| {
            let mut s: Vec<DVec3> = square().iter().map(|p| *p + v(0.0, 0.0, 10.0)).collect();
            s[2].z += dz;
            s
        };
        assert_eq!(nonplanarity(&lift(0.0)), 0.0);
        assert!(is_planar_for_radiance(&lift(5e-5)));
        assert!(!is_planar_for_radiance(&lift(5e-4)));
        // Plane through the origin: absolute test against 1e-5.
        let mut s = square();
        s[2].z = 5e-6;
        assert!(is_planar_for_radiance(&s));
        s[2].z = 5e-5;
        assert!(!is_planar_for_radiance(&s));
        // Triangles are never tested; nor is a closing duplicate vertex.
        assert_eq!(
            nonplanarity(&[v(0.0, 0.0, 0.0), v(1.0, 0.0, 5.0), v(0.0, 1.0, -3.0)]),
            0.0
        );
        let mut closed = square();
        closed.push(closed[0]);
        assert_eq!(nonplanarity(&closed), 0.0);
    }

    #[test]
    fn containment() {
        let hole = vec![
            v(0.5, 0.5, 0.0),
            v(1.0, 0.5, 0.0),
            v(1.0, 1.0, 0.0),
            v(0.5, 1.0, 0.0),
        ];
        let p = Polygon {
            outer: square(),
            holes: vec![hole],
        };
        assert_eq!(point_in_polygon(&p, v(1.5, 1.5, 0.0)), Containment::Inside);
        assert_eq!(
            point_in_polygon(&p, v(0.75, 0.75, 0.0)),
            Containment::Outside
        );
        assert_eq!(
            point_in_polygon(&p, v(1.0, 0.75, 0.0)),
            Containment::Boundary
        );
        assert_eq!(
            point_in_polygon(&p, v(2.0, 1.0, 0.0)),
            Containment::Boundary
        );
        assert_eq!(point_in_polygon(&p, v(3.0, 1.0, 0.0)), Containment::Outside);
        // A vertical face (normal -y) is projected onto x-z.
        let wall = vec![
            v(0.0, 0.0, 0.0),
            v(0.0, 0.0, 2.0),
            v(2.0, 0.0, 2.0),
            v(2.0, 0.0, 0.0),
        ];
        let n = newell_normal(&wall);
        assert!(n.y > 0.0);
        assert_eq!(
            point_in_loop(&wall, n, v(1.0, 5.0, 1.0)),
            Containment::Inside
        );
        assert_eq!(
            point_in_loop(&wall, n, v(3.0, 0.0, 1.0)),
            Containment::Outside
        );
    }

    #[test]
    fn frame_keeps_orientation() {
        for n in [
            DVec3::X,
            -DVec3::X,
            DVec3::Y,
            -DVec3::Y,
            DVec3::Z,
            -DVec3::Z,
        ] {
            // A loop anticlockwise about n, built from two perpendicular axes.
            let a = n.any_orthonormal_vector();
            let b = n.cross(a);
            let l = [DVec3::ZERO, a, a + b, b];
            let f = Frame::new(n, DVec3::ZERO);
            let pts: Vec<P2> = l.iter().map(|&p| f.project(p)).collect();
            assert!(signed_area2_2d(&pts) > 0.0, "normal {n}");
        }
    }
}
