//! Joining a face's holes to its outer loop by zero-width bridges.
//!
//! The result is one weakly simple loop: the outer loop, and for each hole a
//! bridge from an outer (or earlier-bridged) vertex to a hole vertex, once
//! around the hole, and back along the same bridge. A Radiance `polygon`
//! renders such a loop directly (its crossing-number `inface` counts a
//! bridge twice, so it cancels), and the triangulator clips ears off it.
//!
//! Holes are bridged in order of their rightmost vertex, rightmost first
//! (Eberly's order, "Triangulation by Ear Clipping", 2002): every hole's
//! rightmost vertex then sees a vertex of the loop built so far, because the
//! holes not yet bridged all lie to its left. Rather than Eberly's ray
//! casting (a division, so inexact), each hole's bridge goes to the *nearest*
//! loop vertex that is visible, tested with exact predicates: the bridge may
//! not cross, touch or run along any edge of the loop or of any hole not yet
//! bridged, and it must leave both ends into the face's material. Bridges
//! therefore never cross each other or any loop, and the area is kept
//! exactly: each bridge's two traversals cancel in the area sum. Among
//! visible vertices, one that no other vertex lies (nearly) on the way to is
//! preferred, so that no sliver triangle is forced later.
//!
//! A hole that touches the loop at a vertex is joined at that point without
//! a bridge: any bridge elsewhere would leave the loop's corner there
//! spanning the hole, and the loop would no longer be weakly simple.

use super::predicates::{orient2d, segment_contact, Contact, P2};
use super::punch::{check, FaceError, Group, Loop};
use crate::record::Polygon;
use glam::DVec3;

/// Is direction `x - v` strictly inside the material wedge at a vertex `v`
/// whose loop arrives from `p` and leaves to `n`? Loops are wound so that the
/// material is on the left of every edge.
pub(crate) fn in_wedge(p: P2, v: P2, n: P2, x: P2) -> bool {
    let left_in = orient2d(p, v, x) > 0.0;
    let left_out = orient2d(v, n, x) > 0.0;
    if orient2d(p, v, n) > 0.0 {
        left_in && left_out
    } else {
        left_in || left_out
    }
}

/// A loop in the bridging state: vertex ids in order, material on the left.
fn loop_pts(l: &[usize], pts: &[P2]) -> Vec<P2> {
    l.iter().map(|&i| pts[i]).collect()
}

/// Does segment `a b` cross, touch or overlap an edge of `l` other than at a
/// shared end point?
fn blocked_by(a: P2, b: P2, l: &[P2]) -> bool {
    let n = l.len();
    (0..n).any(|k| {
        !matches!(
            segment_contact(a, b, l[k], l[(k + 1) % n]),
            Contact::Apart | Contact::SharedEnd
        )
    })
}

/// Material at point `x` in direction `d` for every vertex of `l` at `x`
/// (for holes not yet bridged, which must all leave it free).
fn free_at_all(x: P2, d: P2, l: &[P2]) -> bool {
    let n = l.len();
    (0..n).all(|k| l[k] != x || in_wedge(l[(k + n - 1) % n], x, l[(k + 1) % n], d))
}

/// A hole vertex `s` at the same point as ring node `k`, with the hole's
/// corner inside the ring's corner there: the hole must be joined at that
/// point, since any other bridge would leave the ring's corner spanning
/// the hole.
fn find_touch(pts: &[P2], ring: &[usize], hole: &[usize]) -> Option<(usize, usize)> {
    let (hn, rn) = (hole.len(), ring.len());
    for s in 0..hn {
        let x = pts[hole[s]];
        let (hp, hq) = (pts[hole[(s + hn - 1) % hn]], pts[hole[(s + 1) % hn]]);
        for k in 0..rn {
            if pts[ring[k]] != x {
                continue;
            }
            let (rp, rq) = (pts[ring[(k + rn - 1) % rn]], pts[ring[(k + 1) % rn]]);
            if in_wedge(rp, x, rq, hp)
                && in_wedge(rp, x, rq, hq)
                && in_wedge(hp, x, hq, rp)
                && in_wedge(hp, x, hq, rq)
            {
                return Some((s, k));
            }
        }
    }
    None
}

/// The ring position nearest to hole vertex `mi` that a bridge can reach
/// (see the module docs for what "reach" means).
fn find_bridge(
    pts: &[P2],
    ring: &[usize],
    hole: &[usize],
    mi: usize,
    hi: usize,
    pending: &[Option<Vec<P2>>],
) -> Option<usize> {
    let hn = hole.len();
    let m = pts[hole[mi]];
    let (mp, mn) = (pts[hole[(mi + hn - 1) % hn]], pts[hole[(mi + 1) % hn]]);
    let rp = loop_pts(ring, pts);
    let rn = rp.len();
    let mut cand: Vec<usize> = (0..rn).filter(|&k| rp[k] != m).collect();
    let d2 = |p: P2| (p[0] - m[0]).powi(2) + (p[1] - m[1]).powi(2);
    cand.sort_by(|&a, &b| d2(rp[a]).total_cmp(&d2(rp[b])).then(a.cmp(&b)));
    let ring_at_m: Vec<usize> = (0..rn).filter(|&k| rp[k] == m).collect();
    let others: Vec<&Vec<P2>> = pending
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != hi)
        .filter_map(|(_, l)| l.as_ref())
        .collect();
    let own = pending[hi].as_ref()?;
    let visible = |k: usize| -> bool {
        let v = rp[k];
        let (vp, vn) = (rp[(k + rn - 1) % rn], rp[(k + 1) % rn]);
        in_wedge(vp, v, vn, m)
            && in_wedge(mp, m, mn, v)
            && (ring_at_m.is_empty()
                || ring_at_m
                    .iter()
                    .any(|&j| in_wedge(rp[(j + rn - 1) % rn], m, rp[(j + 1) % rn], v)))
            && others
                .iter()
                .all(|l| free_at_all(v, m, l) && free_at_all(m, v, l))
            && !blocked_by(m, v, &rp)
            && !blocked_by(m, v, own)
            && !others.iter().any(|l| blocked_by(m, v, l))
    };
    // First choice: a bridge that passes no other vertex closely (a bridge
    // grazing a vertex would force a sliver triangle there).
    let clear = |k: usize| -> bool {
        let v = rp[k];
        let len2 = d2(v);
        let near = |w: P2| {
            w != m
                && w != v
                && orient2d(m, v, w).abs() <= SLIVER * len2
                && (w[0] - m[0]) * (v[0] - m[0]) + (w[1] - m[1]) * (v[1] - m[1]) >= 0.0
                && (w[0] - v[0]) * (m[0] - v[0]) + (w[1] - v[1]) * (m[1] - v[1]) >= 0.0
        };
        !rp.iter()
            .chain(own.iter())
            .chain(others.iter().flat_map(|l| l.iter()))
            .any(|&w| near(w))
    };
    cand.iter()
        .copied()
        .find(|&k| visible(k) && clear(k))
        .or_else(|| cand.iter().copied().find(|&k| visible(k)))
}

/// The sliver ratio of the triangulator: a vertex this close to a bridge,
/// relative to the bridge's length, counts as on it when choosing.
const SLIVER: f64 = 1e-6;

/// The bridged loop of one group, as vertex ids.
pub(crate) fn bridge(pts: &[P2], g: &Group) -> Result<Vec<usize>, FaceError> {
    let mut ring: Vec<usize> = g.outer.idx.clone();
    let rightmost = |h: &Loop| -> usize {
        (0..h.idx.len())
            .max_by(|&a, &b| {
                let (p, q) = (pts[h.idx[a]], pts[h.idx[b]]);
                p[0].total_cmp(&q[0])
                    .then(p[1].total_cmp(&q[1]))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0)
    };
    let mut order: Vec<(usize, usize)> = g
        .holes
        .iter()
        .enumerate()
        .map(|(i, h)| (i, rightmost(h)))
        .collect();
    order.sort_by(|&(i, mi), &(j, mj)| {
        let (p, q) = (pts[g.holes[i].idx[mi]], pts[g.holes[j].idx[mj]]);
        q[0].total_cmp(&p[0])
            .then(q[1].total_cmp(&p[1]))
            .then(i.cmp(&j))
    });
    let mut pending: Vec<Option<Vec<P2>>> = g
        .holes
        .iter()
        .map(|h| Some(loop_pts(&h.idx, pts)))
        .collect();
    let mut left: Vec<(usize, usize)> = order;
    while !left.is_empty() {
        // Eberly's order almost always bridges the first hole from its
        // rightmost vertex. Holes that touch the outer loop or each other
        // along an edge can hide that vertex: then other vertices of the
        // hole, then later holes, are tried before giving up.
        let mut done = None;
        'holes: for (pos, &(hi, mi)) in left.iter().enumerate() {
            let hole = &g.holes[hi].idx;
            let mut starts: Vec<usize> = (0..hole.len()).filter(|&s| s != mi).collect();
            starts.sort_by(|&a, &b| {
                let (p, q) = (pts[hole[a]], pts[hole[b]]);
                q[0].total_cmp(&p[0])
                    .then(q[1].total_cmp(&p[1]))
                    .then(a.cmp(&b))
            });
            starts.insert(0, mi);
            if let Some((s, k)) = find_touch(pts, &ring, hole) {
                done = Some((pos, hi, s, k, true));
                break 'holes;
            }
            for s in starts {
                if let Some(k) = find_bridge(pts, &ring, hole, s, hi, &pending) {
                    done = Some((pos, hi, s, k, false));
                    break 'holes;
                }
            }
        }
        let (pos, hi, mi, k, touch) = done.ok_or(FaceError::Stuck {
            detail: "no visible vertex to bridge a hole to",
        })?;
        let hole = &g.holes[hi].idx;
        let hn = hole.len();
        let mut merged = Vec::with_capacity(ring.len() + hn + 2);
        merged.extend_from_slice(&ring[..=k]);
        if touch {
            // Joined where they touch: no bridge, the loop just passes
            // through the shared point twice.
            merged.extend((1..=hn).map(|s| hole[(mi + s) % hn]));
        } else {
            merged.extend((0..=hn).map(|s| hole[(mi + s) % hn]));
            merged.push(ring[k]);
        }
        merged.extend_from_slice(&ring[k + 1..]);
        ring = merged;
        pending[hi] = None;
        left.remove(pos);
    }
    Ok(ring)
}

/// The face as one simple polygon: the outer loop joined to each hole by a
/// zero-width bridge (see the module docs), anticlockwise about the face
/// normal (the outer loop's). With `n` outer vertices and holes of `m_i`
/// vertices the result has `n + sum(m_i + 2)` vertices, all of them input
/// vertices (bridge ends appear twice; a hole that touches the loop at a
/// vertex is joined there without a bridge and adds only its `m_i`);
/// consecutive repeats of the input are dropped. A face without holes
/// comes back as its outer loop.
///
/// Errors as [`super::punch()`], and [`FaceError::Island`] for a loop inside a
/// hole: punch the face first and keyhole each resulting polygon.
pub fn keyhole(poly: &Polygon) -> Result<Vec<DVec3>, FaceError> {
    let c = check(poly)?;
    if let Some((island, Some(hole))) = c.nesting.get(1) {
        return Err(FaceError::Island {
            hole: *hole,
            island: *island,
        });
    }
    let g = &c.groups[0];
    let ring = bridge(&c.pts, g)?;
    Ok(ring.into_iter().map(|i| c.verts[i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{newell_normal, polygon_area};

    fn sq(x: f64, y: f64, s: f64) -> Vec<DVec3> {
        vec![
            DVec3::new(x, y, 0.0),
            DVec3::new(x + s, y, 0.0),
            DVec3::new(x + s, y + s, 0.0),
            DVec3::new(x, y + s, 0.0),
        ]
    }

    #[test]
    fn one_hole_makes_a_keyhole() {
        let p = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![sq(2.5, 2.5, 1.0)],
        };
        let k = keyhole(&p).unwrap();
        assert_eq!(k.len(), 10);
        assert_eq!(newell_normal(&k).z * 0.5, polygon_area(&p));
        // The bridge joins the hole's rightmost-top vertex (3.5,3.5) to the
        // nearest outer corner (4,4), and the hole runs clockwise.
        let i = k
            .iter()
            .position(|&v| v == DVec3::new(4.0, 4.0, 0.0))
            .unwrap();
        assert_eq!(k[i + 1], DVec3::new(3.5, 3.5, 0.0));
        assert_eq!(k[i + 2], DVec3::new(3.5, 2.5, 0.0));
        assert_eq!(k[i + 5], DVec3::new(3.5, 3.5, 0.0));
        assert_eq!(k[i + 6], DVec3::new(4.0, 4.0, 0.0));
    }

    #[test]
    fn islands_need_punching_first() {
        let p = Polygon {
            outer: sq(0.0, 0.0, 10.0),
            holes: vec![sq(1.0, 1.0, 8.0), sq(3.0, 3.0, 2.0)],
        };
        assert_eq!(
            keyhole(&p).unwrap_err().to_string(),
            "hole 2 lies inside hole 1: an island is a face of its own (run mogpunch first)"
        );
    }

    #[test]
    fn a_keyhole_is_valid_input_again() {
        let p = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![sq(1.0, 1.0, 1.0), sq(2.5, 2.5, 1.0)],
        };
        let k = keyhole(&p).unwrap();
        let again = keyhole(&Polygon {
            outer: k.clone(),
            holes: vec![],
        })
        .unwrap();
        assert_eq!(again, k);
    }
}
