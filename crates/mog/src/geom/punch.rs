//! Checking and ordering the loops of a punched face.
//!
//! A MOG `polygon` record is one outer loop followed by the loops punched out
//! of it (the format puts each `hole` after the polygon it belongs to). What
//! CAD programs write is not always that tidy, so [`punch`] decides:
//!
//! * every loop has at least three distinct points, finite coordinates, and
//!   area; the outer loop fixes the face's plane and front (its winding);
//! * every hole lies in the outer loop's best-fit plane, within
//!   1e-5 x max(face diameter, 1) in the stream's units: Radiance's
//!   `VERTEPS`, taken relative to the face's size rather than to the plane's
//!   distance from the origin as Radiance does, so that a tilted hole is
//!   caught on a geo-referenced face 1e7 m away just as near the origin;
//! * no two edges cross or touch, except that loops may share a vertex and
//!   a loop may run along one of its own edges twice (so an already
//!   keyholed loop is valid input); two loops sharing an edge are an error,
//!   and so are contacts that close a ring (two loops touching at two
//!   points, or a chain of holes from the outer loop back to it), which cut
//!   the face into pieces; where loops share a point they must only touch
//!   there, not cross (checked by the angular order of their edges);
//! * every hole lies inside the outer loop: a hole outside it is an error,
//!   never silently dropped;
//! * nesting is by depth: a loop inside one hole (and no deeper) is an
//!   island, a face of its own; a loop inside an island is a hole of that
//!   island, and so on. Each hole belongs to the innermost loop around it.
//!
//! The result is one polygon per outer loop or island, outer loops wound
//! anticlockwise about the face normal and holes clockwise.
//!
//! All yes/no decisions use the exact predicates of [`super::predicates`] in
//! the face's 2D frame ([`super::Frame`]), so the same input always gives the
//! same answer and no two answers contradict each other.

use super::predicates::{orient2d, segment_contact, Contact, P2};
use super::{collinear_2d, newell_normal, point_in_loop_2d, signed_area2_2d, Containment, Frame};
use crate::record::Polygon;
use glam::DVec3;
use std::fmt;

/// Which loop of a face a message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LoopId {
    /// The outer loop.
    Outer,
    /// 0-based index into `Polygon::holes`; shown 1-based.
    Hole(usize),
}

impl fmt::Display for LoopId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoopId::Outer => f.write_str("the outer loop"),
            LoopId::Hole(i) => write!(f, "hole {}", i + 1),
        }
    }
}

/// What is wrong with a face. Display gives a lowercase message without a
/// location; callers prefix the record's `file:line:col` and object name.
/// The fields are what the message names: loops (`which`, `a`, `b`), a
/// 1-based `vertex`, the point `near` which it happens.
#[allow(missing_docs)]
#[derive(Debug, Clone, PartialEq)]
pub enum FaceError {
    /// A loop with fewer than three points.
    TooFewVertices { which: LoopId, count: usize },
    /// A NaN or infinite coordinate (vertex 1-based in the message).
    NotFinite { which: LoopId, vertex: usize },
    /// The outer loop has no area (all points on a line or one point).
    ZeroArea,
    /// A hole with no area.
    DegenerateHole { which: LoopId },
    /// A hole vertex off the outer loop's plane.
    NotCoplanar {
        which: LoopId,
        vertex: usize,
        distance: f64,
        tolerance: f64,
    },
    /// A hole with part of it outside the outer loop.
    HoleOutside { which: LoopId },
    /// Two edges cross (or an edge crosses another edge of its own loop).
    Crossing { a: LoopId, b: LoopId, near: DVec3 },
    /// A vertex on another edge, or edges overlapping along a line.
    Touching { a: LoopId, b: LoopId, near: DVec3 },
    /// Two loops with the same outline.
    Coincident { a: LoopId, b: LoopId },
    /// A loop inside a hole: fine for [`punch`], which makes it a face of its
    /// own, but not one simple polygon for [`super::keyhole()`].
    Island { hole: LoopId, island: LoopId },
    /// The triangulator found no ear in what it had checked to be a valid
    /// face: a bug, reported rather than emitting bad triangles.
    Stuck { detail: &'static str },
    /// Loops touching at points that close a ring of contacts (two points
    /// between the same two loops, say): the face falls apart into pieces.
    Pinched { a: LoopId, b: LoopId, near: DVec3 },
}

/// The error of [`punch`] (the same type serves keyhole and triangulate).
pub type PunchError = FaceError;

fn fmt_p(p: DVec3) -> String {
    format!("({} {} {})", p.x, p.y, p.z)
}

impl fmt::Display for FaceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use FaceError::*;
        match self {
            TooFewVertices { which, count } => {
                write!(f, "{which} has {count} distinct vertices, expected at least 3")
            }
            NotFinite { which, vertex } => {
                write!(f, "vertex {} of {which} is not a finite number", vertex + 1)
            }
            ZeroArea => f.write_str("the outer loop has zero area"),
            DegenerateHole { which } => write!(f, "{which} has zero area"),
            NotCoplanar { which, vertex, distance, tolerance } => write!(
                f,
                "{which} is not coplanar with its face: vertex {} is {distance} off the face's plane, expected at most {tolerance:.2e}",
                vertex + 1
            ),
            HoleOutside { which } => write!(f, "{which} lies outside its face"),
            Crossing { a, b, near } if a == b => write!(f, "{a} crosses itself near {}", fmt_p(*near)),
            Crossing { a, b, near } => write!(f, "{a} crosses {b} near {}", fmt_p(*near)),
            Touching { a, b, near } if a == b => {
                write!(f, "{a} touches itself along an edge near {}", fmt_p(*near))
            }
            Touching { a, b, near } => write!(f, "{a} touches {b} along an edge near {}", fmt_p(*near)),
            Coincident { a, b } => write!(f, "{a} and {b} coincide"),
            Island { hole, island } => write!(
                f,
                "{island} lies inside {hole}: an island is a face of its own (run mogpunch first)"
            ),
            Stuck { detail } => write!(f, "triangulation failed ({detail}); please report this face"),
            Pinched { a, b, near } => write!(
                f,
                "{a} and {b} touch at more than one point (again at {}), cutting the face apart; write each piece as a face of its own",
                fmt_p(*near)
            ),
        }
    }
}

impl std::error::Error for FaceError {}

/// One loop of a checked face: indices into [`Checked::verts`] with
/// consecutive repeats (in the 2D frame) left out.
#[derive(Debug, Clone)]
pub(crate) struct Loop {
    pub id: LoopId,
    pub idx: Vec<usize>,
}

/// One outer loop (or island) with its holes, all wound for the 2D frame:
/// outer anticlockwise, holes clockwise.
#[derive(Debug, Clone)]
pub(crate) struct Group {
    pub outer: Loop,
    pub holes: Vec<Loop>,
}

/// A face whose loops have passed every check.
#[derive(Debug, Clone)]
pub(crate) struct Checked {
    /// All input vertices, outer loop first, then each hole in order.
    pub verts: Vec<DVec3>,
    /// The same vertices in the face's 2D frame.
    pub pts: Vec<P2>,
    pub groups: Vec<Group>,
    /// Each group's outer loop id with the holes inside it: for messages.
    pub nesting: Vec<(LoopId, Option<LoopId>)>,
}

fn reverse_keep_first(v: &mut [usize]) {
    if v.len() > 1 {
        v[1..].reverse();
    }
}

/// Runs every check of the module docs and groups the loops.
pub(crate) fn check(poly: &Polygon) -> Result<Checked, FaceError> {
    let mut loops_in: Vec<(LoopId, &[DVec3])> = vec![(LoopId::Outer, &poly.outer[..])];
    loops_in.extend(
        poly.holes
            .iter()
            .enumerate()
            .map(|(i, h)| (LoopId::Hole(i), &h[..])),
    );
    for (id, l) in &loops_in {
        if let Some(k) = l.iter().position(|p| !p.is_finite()) {
            return Err(FaceError::NotFinite {
                which: *id,
                vertex: k,
            });
        }
        if l.len() < 3 {
            return Err(FaceError::TooFewVertices {
                which: *id,
                count: l.len(),
            });
        }
    }
    let n = newell_normal(&poly.outer);
    if n == DVec3::ZERO || !n.is_finite() {
        return Err(FaceError::ZeroArea);
    }
    let frame = Frame::new(n, poly.outer[0]);
    let mut verts = Vec::new();
    let mut loops = Vec::new();
    for (id, l) in &loops_in {
        let start = verts.len();
        verts.extend_from_slice(l);
        loops.push(Loop {
            id: *id,
            idx: (start..verts.len()).collect(),
        });
    }
    let pts: Vec<P2> = verts.iter().map(|&p| frame.project(p)).collect();
    for l in &mut loops {
        l.idx.dedup_by(|b, a| pts[*a] == pts[*b]);
        while l.idx.len() > 1 && pts[l.idx[0]] == pts[*l.idx.last().unwrap_or(&0)] {
            l.idx.pop();
        }
        let lp: Vec<P2> = l.idx.iter().map(|&i| pts[i]).collect();
        if lp.len() < 3 || collinear_2d(&lp) {
            return Err(match l.id {
                LoopId::Outer if lp.len() >= 3 => FaceError::ZeroArea,
                LoopId::Outer => FaceError::TooFewVertices {
                    which: l.id,
                    count: lp.len(),
                },
                id => FaceError::DegenerateHole { which: id },
            });
        }
    }
    // Coplanarity of holes with the outer loop's plane.
    let plane = super::best_fit_plane(&poly.outer).ok_or(FaceError::ZeroArea)?;
    let (lo, hi) = poly
        .outer
        .iter()
        .fold((poly.outer[0], poly.outer[0]), |(lo, hi), &p| {
            (lo.min(p), hi.max(p))
        });
    let diameter = (hi - lo).length();
    let tolerance = super::RADIANCE_VERTEPS * diameter.max(1.0);
    for (hi_, h) in poly.holes.iter().enumerate() {
        for (k, p) in h.iter().enumerate() {
            let d = plane.distance(*p).abs();
            if d > tolerance {
                return Err(FaceError::NotCoplanar {
                    which: LoopId::Hole(hi_),
                    vertex: k,
                    distance: d,
                    tolerance,
                });
            }
        }
    }
    check_edges(&loops, &pts, &verts)?;
    check_vertex_crossings(&loops, &pts, &verts)?;
    check_touches(&loops, &pts, &verts)?;
    let nesting = nest(&loops, &pts, &verts)?;
    // Build groups: depth 0 and even depths are outer loops, odd are holes.
    let mut groups = Vec::new();
    let mut nest_out = Vec::new();
    for (i, l) in loops.iter().enumerate() {
        if nesting[i].depth % 2 != 0 {
            continue;
        }
        let mut outer = l.clone();
        wind_2d(&mut outer.idx, &pts, true);
        let mut holes = Vec::new();
        for (j, h) in loops.iter().enumerate() {
            if nesting[j].parent == Some(i) {
                let mut h = h.clone();
                wind_2d(&mut h.idx, &pts, false);
                holes.push(h);
            }
        }
        nest_out.push((l.id, nesting[i].parent.map(|p| loops[p].id)));
        groups.push(Group { outer, holes });
    }
    Ok(Checked {
        verts,
        pts,
        groups,
        nesting: nest_out,
    })
}

fn wind_2d(idx: &mut [usize], pts: &[P2], anticlockwise: bool) {
    let lp: Vec<P2> = idx.iter().map(|&i| pts[i]).collect();
    if (signed_area2_2d(&lp) > 0.0) != anticlockwise {
        reverse_keep_first(idx);
    }
}

/// Every pair of edges, swept along x so that only edges whose x ranges
/// overlap are compared.
fn check_edges(loops: &[Loop], pts: &[P2], verts: &[DVec3]) -> Result<(), FaceError> {
    struct E {
        l: usize,
        k: usize,
        n: usize,
        a: usize,
        b: usize,
        xmin: f64,
        xmax: f64,
    }
    let mut edges = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        let n = l.idx.len();
        for k in 0..n {
            let a = l.idx[k];
            let b = l.idx[(k + 1) % n];
            let (xa, xb) = (pts[a][0], pts[b][0]);
            edges.push(E {
                l: li,
                k,
                n,
                a,
                b,
                xmin: xa.min(xb),
                xmax: xa.max(xb),
            });
        }
    }
    edges.sort_by(|p, q| p.xmin.total_cmp(&q.xmin));
    for i in 0..edges.len() {
        let e = &edges[i];
        for f in &edges[i + 1..] {
            if f.xmin > e.xmax {
                break;
            }
            if e.l == f.l && ((e.k + 1) % e.n == f.k || (f.k + 1) % f.n == e.k) {
                continue; // neighbours share a vertex by construction
            }
            let c = segment_contact(pts[e.a], pts[e.b], pts[f.a], pts[f.b]);
            let (a, b) = (loops[e.l].id, loops[f.l].id);
            let (a, b) = if a <= b { (a, b) } else { (b, a) };
            match c {
                Contact::Apart | Contact::SharedEnd => {}
                // A loop may run along one of its own edges twice (a keyhole
                // bridge); two loops sharing an edge are a modelling error.
                Contact::Same if e.l == f.l => {}
                Contact::Same => {
                    return Err(FaceError::Touching {
                        a,
                        b,
                        near: verts[e.a],
                    })
                }
                Contact::Cross => {
                    return Err(FaceError::Crossing {
                        a,
                        b,
                        near: verts[e.a],
                    })
                }
                Contact::Touch => {
                    return Err(FaceError::Touching {
                        a,
                        b,
                        near: verts[e.a],
                    })
                }
            }
        }
    }
    Ok(())
}

/// Where loops pass through the same point more than once, each passage's
/// two edges must be neighbours in the angular order around the point: if
/// another passage's edges interleave with them, the loops cross there
/// (segment tests see only shared end points). Exact: directions are
/// ordered by half-plane and orientation tests.
fn check_vertex_crossings(loops: &[Loop], pts: &[P2], verts: &[DVec3]) -> Result<(), FaceError> {
    use std::cmp::Ordering;
    // (point, loop, prev point, next point) for every passage.
    let mut at: Vec<(P2, usize, P2, P2)> = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        let n = l.idx.len();
        for k in 0..n {
            let x = pts[l.idx[k]];
            at.push((x, li, pts[l.idx[(k + n - 1) % n]], pts[l.idx[(k + 1) % n]]));
        }
    }
    let key = |p: &P2, q: &P2| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]));
    at.sort_by(|a, b| key(&a.0, &b.0));
    let mut start = 0;
    while start < at.len() {
        let mut end = start + 1;
        while end < at.len() && at[end].0 == at[start].0 {
            end += 1;
        }
        let group = &at[start..end];
        start = end;
        if group.len() < 2 {
            continue;
        }
        let x = group[0].0;
        // Angular order of directions about x, counter-clockwise from +x.
        let half = |p: P2| {
            if p[1] > x[1] || (p[1] == x[1] && p[0] > x[0]) {
                0
            } else {
                1
            }
        };
        let cmp = |p: P2, q: P2| -> Ordering {
            half(p).cmp(&half(q)).then_with(|| {
                0.0.partial_cmp(&orient2d(x, p, q))
                    .unwrap_or(Ordering::Equal)
            })
        };
        // Strictly inside the counter-clockwise sweep from a to b?
        let between = |a: P2, b: P2, t: P2| -> bool {
            let (ab, at_, tb) = (cmp(a, b), cmp(a, t), cmp(t, b));
            if at_ == Ordering::Equal || tb == Ordering::Equal {
                return false;
            }
            match ab {
                Ordering::Less => at_ == Ordering::Less && tb == Ordering::Less,
                _ => at_ == Ordering::Less || tb == Ordering::Less,
            }
        };
        for i in 0..group.len() {
            for j in i + 1..group.len() {
                let (_, la, a1, a2) = group[i];
                let (_, lb, b1, b2) = group[j];
                if between(a1, a2, b1) != between(a1, a2, b2)
                    && cmp(b1, a1) != Ordering::Equal
                    && cmp(b1, a2) != Ordering::Equal
                    && cmp(b2, a1) != Ordering::Equal
                    && cmp(b2, a2) != Ordering::Equal
                {
                    let near = pts
                        .iter()
                        .position(|&q| q == x)
                        .map(|k| verts[k])
                        .unwrap_or(verts[0]);
                    let (a, b) = (loops[la.min(lb)].id, loops[la.max(lb)].id);
                    return Err(FaceError::Crossing { a, b, near });
                }
            }
        }
    }
    Ok(())
}

/// Loops may touch at single points, but the contacts must form a tree
/// (no two loops touching twice, directly or through other loops): a ring
/// of contacts cuts the face into separate pieces, which one loop of
/// bridges cannot describe.
fn check_touches(loops: &[Loop], pts: &[P2], verts: &[DVec3]) -> Result<(), FaceError> {
    let mut at: Vec<(P2, usize, usize)> = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        at.extend(l.idx.iter().map(|&i| (pts[i], li, i)));
    }
    at.sort_by(|a, b| {
        a.0[0]
            .total_cmp(&b.0[0])
            .then(a.0[1].total_cmp(&b.0[1]))
            .then(a.1.cmp(&b.1))
    });
    at.dedup_by(|b, a| a.0 == b.0 && a.1 == b.1);
    let mut parent: Vec<usize> = (0..loops.len()).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for w in at.windows(2) {
        let ((pa, la, _), (pb, lb, ib)) = (w[0], w[1]);
        if pa != pb {
            continue;
        }
        let (ra, rb) = (root(&mut parent, la), root(&mut parent, lb));
        if ra == rb {
            return Err(FaceError::Pinched {
                a: loops[la].id,
                b: loops[lb].id,
                near: verts[ib],
            });
        }
        parent[ra] = rb;
    }
    Ok(())
}

struct Nest {
    depth: usize,
    parent: Option<usize>,
}

/// Is loop `inner` inside loop `outer`? They are known not to cross or
/// touch along edges, so each open edge of `inner` lies wholly inside,
/// outside or on `outer`: its midpoint decides, vertices help. `None` when
/// all of `inner` is on `outer`; `Err` with a shared vertex when `inner`
/// has parts on both sides (it crosses `outer` where they share a vertex).
fn inside(inner: &Loop, outer: &Loop, pts: &[P2]) -> Result<Option<bool>, P2> {
    let op: Vec<P2> = outer.idx.iter().map(|&i| pts[i]).collect();
    let n = inner.idx.len();
    let probes = inner.idx.iter().map(|&i| pts[i]).chain((0..n).map(|k| {
        let a = pts[inner.idx[k]];
        let b = pts[inner.idx[(k + 1) % n]];
        [a[0] + 0.5 * (b[0] - a[0]), a[1] + 0.5 * (b[1] - a[1])]
    }));
    let (mut ins, mut outs, mut on) = (false, false, None);
    for p in probes {
        match point_in_loop_2d(&op, p) {
            Containment::Inside => ins = true,
            Containment::Outside => outs = true,
            Containment::Boundary => on = on.or(Some(p)),
        }
    }
    match (ins, outs) {
        (true, true) => Err(on.unwrap_or(pts[inner.idx[0]])),
        (true, false) => Ok(Some(true)),
        (false, true) => Ok(Some(false)),
        (false, false) => Ok(None),
    }
}

fn bbox(l: &Loop, pts: &[P2]) -> [f64; 4] {
    l.idx.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, &i| {
            let p = pts[i];
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

fn nest(loops: &[Loop], pts: &[P2], verts: &[DVec3]) -> Result<Vec<Nest>, FaceError> {
    // Messages name a 3D input vertex at the 2D point found.
    let unproject = |p: P2| {
        pts.iter()
            .position(|&q| q == p)
            .map(|i| verts[i])
            .unwrap_or(verts[0])
    };
    let boxes: Vec<[f64; 4]> = loops.iter().map(|l| bbox(l, pts)).collect();
    let within =
        |a: &[f64; 4], b: &[f64; 4]| a[0] >= b[0] && a[1] >= b[1] && a[2] <= b[2] && a[3] <= b[3];
    // containers[j]: the loops j lies inside.
    let mut containers: Vec<Vec<usize>> = vec![Vec::new(); loops.len()];
    for j in 1..loops.len() {
        match inside(&loops[j], &loops[0], pts) {
            Ok(Some(true)) => containers[j].push(0),
            Ok(Some(false)) => return Err(FaceError::HoleOutside { which: loops[j].id }),
            Ok(None) => {
                return Err(FaceError::Coincident {
                    a: loops[0].id,
                    b: loops[j].id,
                })
            }
            Err(at) => {
                return Err(FaceError::Crossing {
                    a: loops[0].id,
                    b: loops[j].id,
                    near: unproject(at),
                })
            }
        }
        for i in 1..loops.len() {
            if i == j || !within(&boxes[j], &boxes[i]) {
                continue;
            }
            let (a, b) = (loops[i.min(j)].id, loops[i.max(j)].id);
            match inside(&loops[j], &loops[i], pts) {
                Ok(Some(true)) => containers[j].push(i),
                Ok(Some(false)) => {}
                Ok(None) => return Err(FaceError::Coincident { a, b }),
                Err(at) => {
                    return Err(FaceError::Crossing {
                        a,
                        b,
                        near: unproject(at),
                    })
                }
            }
        }
    }
    let depth: Vec<usize> = containers.iter().map(|c| c.len()).collect();
    Ok((0..loops.len())
        .map(|j| Nest {
            depth: depth[j],
            // The innermost container is the one nested deepest.
            parent: containers[j].iter().copied().max_by_key(|&i| depth[i]),
        })
        .collect())
}

/// Checks a face and returns it as one polygon per outer loop: the input
/// polygon itself (holes rewound if needed) in the common case, more than
/// one when a loop lies inside a hole (an island). See the module docs for
/// the rules. Vertices are the input's, in the input's order, except that a
/// loop may be reversed (keeping its first vertex first).
pub fn punch(poly: &Polygon) -> Result<Vec<Polygon>, PunchError> {
    let c = check(poly)?;
    let loop_of = |id: LoopId| -> &Vec<DVec3> {
        match id {
            LoopId::Outer => &poly.outer,
            LoopId::Hole(i) => &poly.holes[i],
        }
    };
    let frame_normal = newell_normal(&poly.outer);
    let mut out = Vec::with_capacity(c.groups.len());
    for g in &c.groups {
        let mut outer = loop_of(g.outer.id).clone();
        super::wind_loop(&mut outer, frame_normal, true);
        let holes = g
            .holes
            .iter()
            .map(|h| {
                let mut l = loop_of(h.id).clone();
                super::wind_loop(&mut l, frame_normal, false);
                l
            })
            .collect();
        out.push(Polygon { outer, holes });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(x: f64, y: f64, s: f64) -> Vec<DVec3> {
        vec![
            DVec3::new(x, y, 0.0),
            DVec3::new(x + s, y, 0.0),
            DVec3::new(x + s, y + s, 0.0),
            DVec3::new(x, y + s, 0.0),
        ]
    }

    #[test]
    fn holes_are_wound_clockwise_and_kept() {
        let p = Polygon {
            outer: sq(0.0, 0.0, 10.0),
            holes: vec![sq(1.0, 1.0, 2.0), sq(5.0, 5.0, 2.0)],
        };
        let out = punch(&p).unwrap();
        assert_eq!(out.len(), 1);
        assert_eq!(out[0].outer, p.outer);
        for (h, orig) in out[0].holes.iter().zip(&p.holes) {
            assert_eq!(h[0], orig[0]);
            assert!(newell_normal(h).z < 0.0);
        }
    }

    #[test]
    fn clockwise_outer_defines_the_back_and_keeps_it() {
        let mut outer = sq(0.0, 0.0, 10.0);
        outer[1..].reverse();
        let p = Polygon {
            outer: outer.clone(),
            holes: vec![sq(1.0, 1.0, 2.0)],
        };
        let out = punch(&p).unwrap();
        assert_eq!(out[0].outer, outer);
        assert!(newell_normal(&out[0].holes[0]).z > 0.0);
    }

    #[test]
    fn an_island_in_a_hole_becomes_a_face() {
        let p = Polygon {
            outer: sq(0.0, 0.0, 10.0),
            holes: vec![sq(1.0, 1.0, 8.0), sq(3.0, 3.0, 4.0), sq(4.0, 4.0, 1.0)],
        };
        let out = punch(&p).unwrap();
        assert_eq!(out.len(), 2);
        let h = sq(1.0, 1.0, 8.0);
        assert_eq!(out[0].holes, vec![vec![h[0], h[3], h[2], h[1]]]);
        assert_eq!(out[1].outer, sq(3.0, 3.0, 4.0));
        assert_eq!(out[1].holes.len(), 1);
        assert!(newell_normal(&out[1].holes[0]).z < 0.0);
    }

    #[test]
    fn errors_name_the_loop() {
        let e = |p: Polygon| punch(&p).unwrap_err().to_string();
        let outside = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![sq(1.0, 1.0, 1.0), sq(5.0, 5.0, 1.0)],
        };
        assert_eq!(e(outside), "hole 2 lies outside its face");
        let crossing = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![sq(3.0, 1.0, 2.0)],
        };
        assert!(e(crossing).starts_with("the outer loop crosses hole 1 near"));
        let touching = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![sq(2.0, 1.0, 2.0)],
        };
        assert!(e(touching).starts_with("the outer loop touches hole 1"));
        let mut tilted = sq(1.0, 1.0, 1.0);
        tilted[2].z = 0.5;
        let tilted = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![tilted],
        };
        assert!(e(tilted).starts_with("hole 1 is not coplanar with its face: vertex 3 is 0.5 off"));
        let empty = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![vec![]],
        };
        assert_eq!(
            e(empty),
            "hole 1 has 0 distinct vertices, expected at least 3"
        );
        let flat = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![vec![DVec3::ONE, DVec3::ONE * 2.0, DVec3::ONE]],
        };
        assert!(e(flat).contains("hole 1"));
        let line = Polygon {
            outer: vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0],
            holes: vec![],
        };
        assert_eq!(e(line), "the outer loop has zero area");
        let bow = Polygon {
            outer: vec![
                DVec3::ZERO,
                DVec3::new(3.0, 3.0, 0.0),
                DVec3::new(3.0, 0.0, 0.0),
                DVec3::new(0.0, 2.0, 0.0),
            ],
            holes: vec![],
        };
        assert!(e(bow).starts_with("the outer loop crosses itself"));
        let nan = Polygon {
            outer: vec![DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 1.0, 0.0)],
            holes: vec![],
        };
        assert_eq!(e(nan), "vertex 3 of the outer loop is not a finite number");
        let same = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![sq(0.0, 0.0, 4.0)],
        };
        assert_eq!(
            e(same),
            "the outer loop touches hole 1 along an edge near (0 0 0)"
        );
        // Two holes touching the outer loop and each other in a ring of
        // contacts cut the face apart.
        let tri = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
            vec![
                DVec3::new(a.0, a.1, 0.0),
                DVec3::new(b.0, b.1, 0.0),
                DVec3::new(c.0, c.1, 0.0),
            ]
        };
        let cut = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![
                tri((0.0, 0.0), (2.0, 1.0), (1.0, 2.0)),
                tri((2.0, 1.0), (4.0, 4.0), (3.0, 2.0)),
            ],
        };
        // A loop passing through one of its own vertices across itself.
        let eight = Polygon {
            outer: vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(2.0, 2.0, 0.0),
                DVec3::new(5.0, 5.0, 0.0),
                DVec3::new(5.0, 0.0, 0.0),
                DVec3::new(2.0, 2.0, 0.0),
                DVec3::new(0.0, 4.0, 0.0),
            ],
            holes: vec![],
        };
        assert_eq!(e(eight), "the outer loop crosses itself near (2 2 0)");
        let m = e(cut);
        assert!(m.contains("touch at more than one point"), "{m}");
    }

    #[test]
    fn a_hole_may_touch_the_outer_loop_at_a_vertex() {
        let hole = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
        ];
        let p = Polygon {
            outer: sq(0.0, 0.0, 4.0),
            holes: vec![hole],
        };
        assert_eq!(punch(&p).unwrap().len(), 1);
    }
}
