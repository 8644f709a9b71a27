//! Exact 2D orientation predicates.
//!
//! Triangulation and hole bridging make hundreds of yes/no decisions per face
//! (is this corner convex, is that vertex inside this ear, do these segments
//! cross). With plain floating point, two decisions about the same points can
//! contradict each other on slivers and near-collinear input, and ear clipping
//! then emits overlapping or inside-out triangles. `orient2d` here returns the
//! sign of the determinant *exactly* for any finite f64 input (barring
//! overflow beyond 1e150): a fast floating-point filter with Shewchuk's error
//! bound answers almost every call, and an exact expansion sum of the six
//! products decides the rest. It is our own small implementation of
//! Shewchuk's "Adaptive Precision Floating-Point Arithmetic" (1997) stages A
//! and exact; we do not need the intermediate stages B and C for speed.

/// A point in a face's 2D working plane.
pub type P2 = [f64; 2];

/// Half an ulp of 1.0: Shewchuk's `epsilon`.
const EPS: f64 = f64::EPSILON * 0.5;
/// Error bound of the plain floating-point determinant (Shewchuk's `ccwerrboundA`).
const CCW_ERRBOUND_A: f64 = (3.0 + 16.0 * EPS) * EPS;
/// 2^27 + 1, Dekker's splitter for 53-bit mantissas.
const SPLITTER: f64 = 134_217_729.0;

/// Twice the signed area of triangle `a b c`: positive when `a b c` runs
/// anticlockwise, negative clockwise, zero exactly when the points are
/// collinear. The magnitude is approximate; the sign is exact.
pub fn orient2d(a: P2, b: P2, c: P2) -> f64 {
    let detleft = (a[0] - c[0]) * (b[1] - c[1]);
    let detright = (a[1] - c[1]) * (b[0] - c[0]);
    let det = detleft - detright;
    let detsum = if detleft > 0.0 {
        if detright <= 0.0 {
            return det;
        }
        detleft + detright
    } else if detleft < 0.0 {
        if detright >= 0.0 {
            return det;
        }
        -detleft - detright
    } else {
        return det;
    };
    let bound = CCW_ERRBOUND_A * detsum;
    if det >= bound || -det >= bound {
        return det;
    }
    orient2d_exact(a, b, c)
}

/// The sign of [`orient2d`]: 1, 0 or -1.
pub fn orient_sign(a: P2, b: P2, c: P2) -> i8 {
    let d = orient2d(a, b, c);
    if d > 0.0 {
        1
    } else if d < 0.0 {
        -1
    } else {
        0
    }
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let x = a + b;
    let bv = x - a;
    let av = x - bv;
    (x, (a - av) + (b - bv))
}

fn split(a: f64) -> (f64, f64) {
    let c = SPLITTER * a;
    let big = c - a;
    let hi = c - big;
    (hi, a - hi)
}

fn two_product(a: f64, b: f64) -> (f64, f64) {
    let x = a * b;
    let (ahi, alo) = split(a);
    let (bhi, blo) = split(b);
    let err1 = x - ahi * bhi;
    let err2 = err1 - alo * bhi;
    let err3 = err2 - ahi * blo;
    (x, alo * blo - err3)
}

/// Adds `b` to a nonoverlapping expansion (Shewchuk's Grow-Expansion).
fn grow(e: &mut Vec<f64>, b: f64) {
    let mut q = b;
    for h in e.iter_mut() {
        let (s, err) = two_sum(q, *h);
        *h = err;
        q = s;
    }
    e.push(q);
}

/// The determinant expanded so the differences need no rounding:
/// ax*by - ax*cy - cx*by - ay*bx + ay*cx + cy*bx (the cx*cy terms cancel).
fn orient2d_exact(a: P2, b: P2, c: P2) -> f64 {
    let terms = [
        (a[0], b[1]),
        (-a[0], c[1]),
        (-c[0], b[1]),
        (-a[1], b[0]),
        (a[1], c[0]),
        (c[1], b[0]),
    ];
    let mut e: Vec<f64> = Vec::with_capacity(12);
    for (x, y) in terms {
        let (p, err) = two_product(x, y);
        grow(&mut e, err);
        grow(&mut e, p);
    }
    // Components are nonoverlapping and grow in magnitude: the last nonzero
    // one carries the sign of the exact sum.
    e.iter().rev().copied().find(|&x| x != 0.0).unwrap_or(0.0)
}

/// True when `p` lies on the closed segment `a b`.
pub fn on_segment(a: P2, b: P2, p: P2) -> bool {
    orient_sign(a, b, p) == 0 && within(a, b, p)
}

/// With `p` collinear with `a b`: is it inside their bounding box?
fn within(a: P2, b: P2, p: P2) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// How two closed segments meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// No common point.
    Apart,
    /// They cross at one point interior to both.
    Cross,
    /// They share exactly one endpoint and nothing else.
    SharedEnd,
    /// Identical segments (same two end points, either direction).
    Same,
    /// Any other contact: an endpoint on the other's interior, or a
    /// collinear overlap longer than a point.
    Touch,
}

/// Classifies the contact of segments `p1 p2` and `q1 q2` exactly.
pub fn segment_contact(p1: P2, p2: P2, q1: P2, q2: P2) -> Contact {
    if p1[0].max(p2[0]) < q1[0].min(q2[0])
        || q1[0].max(q2[0]) < p1[0].min(p2[0])
        || p1[1].max(p2[1]) < q1[1].min(q2[1])
        || q1[1].max(q2[1]) < p1[1].min(p2[1])
    {
        return Contact::Apart;
    }
    if (p1 == q1 && p2 == q2) || (p1 == q2 && p2 == q1) {
        return Contact::Same;
    }
    let d1 = orient_sign(q1, q2, p1);
    let d2 = orient_sign(q1, q2, p2);
    let d3 = orient_sign(p1, p2, q1);
    let d4 = orient_sign(p1, p2, q2);
    if d1 * d2 < 0 && d3 * d4 < 0 {
        return Contact::Cross;
    }
    // Which endpoints lie on the other segment?
    let p1_on = d1 == 0 && within(q1, q2, p1);
    let p2_on = d2 == 0 && within(q1, q2, p2);
    let q1_on = d3 == 0 && within(p1, p2, q1);
    let q2_on = d4 == 0 && within(p1, p2, q2);
    if !(p1_on || p2_on || q1_on || q2_on) {
        return Contact::Apart;
    }
    let shared = [p1, p2].iter().filter(|p| **p == q1 || **p == q2).count();
    // Endpoints on the other segment that are not a shared end point.
    let loose = [(p1_on, p1), (p2_on, p2)]
        .iter()
        .filter(|(on, p)| *on && *p != q1 && *p != q2)
        .count()
        + [(q1_on, q1), (q2_on, q2)]
            .iter()
            .filter(|(on, q)| *on && *q != p1 && *q != p2)
            .count();
    if shared == 1 && loose == 0 {
        Contact::SharedEnd
    } else {
        Contact::Touch
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_signs() {
        assert!(orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]) > 0.0);
        assert!(orient2d([0.0, 0.0], [0.0, 1.0], [1.0, 0.0]) < 0.0);
        assert_eq!(orient2d([0.0, 0.0], [1.0, 1.0], [2.0, 2.0]), 0.0);
    }

    #[test]
    fn exact_where_floating_point_guesses() {
        // Points on the line y = x near 0.5, perturbed by one ulp: the naive
        // determinant's sign is noise here, the exact one is not.
        let a = [0.5, 0.5];
        let b = [12.0, 12.0];
        let c = [24.0, 24.0];
        assert_eq!(orient_sign(a, b, c), 0);
        let up = [0.5, f64::from_bits(0.5f64.to_bits() + 1)];
        // `up` is just above the line y = x, so left of b -> c.
        assert_eq!(orient_sign(up, b, c), 1);
        assert_eq!(orient_sign(b, up, c), -1);
        // Far from the origin, collinear points with millimetre steps.
        let a = [1e7, 1e7];
        let step = 1.0 / 1024.0; // exactly representable at 1e7
        let b = [1e7 + step, 1e7 + step];
        let c = [1e7 + 3.0 * step, 1e7 + 3.0 * step];
        assert_eq!(orient_sign(a, b, c), 0);
    }

    #[test]
    fn exact_agrees_with_integers() {
        // Integer coordinates small enough that i128 arithmetic is exact.
        let pts = [
            [3.0, 7.0],
            [1e8 + 1.0, 1e8 + 3.0],
            [2e8 + 2.0, 2e8 + 6.0],
            [5.0, -2.0],
        ];
        for a in pts {
            for b in pts {
                for c in pts {
                    let i = |x: f64| x as i128;
                    let d = (i(a[0]) - i(c[0])) * (i(b[1]) - i(c[1]))
                        - (i(a[1]) - i(c[1])) * (i(b[0]) - i(c[0]));
                    assert_eq!(orient_sign(a, b, c) as i128, d.signum());
                }
            }
        }
    }

    #[test]
    fn contacts() {
        let o = [0.0, 0.0];
        assert_eq!(
            segment_contact(o, [2.0, 2.0], [0.0, 2.0], [2.0, 0.0]),
            Contact::Cross
        );
        assert_eq!(
            segment_contact(o, [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]),
            Contact::Apart
        );
        assert_eq!(
            segment_contact(o, [1.0, 0.0], [1.0, 0.0], [1.0, 1.0]),
            Contact::SharedEnd
        );
        assert_eq!(segment_contact(o, [1.0, 0.0], [1.0, 0.0], o), Contact::Same);
        assert_eq!(
            segment_contact(o, [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]),
            Contact::Touch
        );
        assert_eq!(
            segment_contact(o, [2.0, 0.0], [1.0, 0.0], [3.0, 0.0]),
            Contact::Touch
        );
        assert_eq!(
            segment_contact(o, [1.0, 0.0], [1.0, 0.0], [2.0, 0.0]),
            Contact::SharedEnd
        );
        assert!(on_segment(o, [2.0, 2.0], [1.0, 1.0]));
        assert!(!on_segment(o, [2.0, 2.0], [3.0, 3.0]));
    }
}
