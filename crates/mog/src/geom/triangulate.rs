//! Triangulating faces: concave, with holes, slightly non-planar.
//!
//! A face is checked and split into outer loops with their holes by
//! [`super::punch()`], each hole is bridged into its outer loop
//! ([`super::keyhole()`]), and ears are clipped off the resulting weakly
//! simple loop. Every decision is an exact orientation test in the face's 2D
//! frame (the coordinate plane closest to the best-fit plane), so slivers,
//! collinear and near-collinear runs never make the clipper contradict
//! itself, and coordinates near 1e7 m with millimetre features triangulate
//! like any others. The output triangles are made of the input's 3D
//! vertices, never moved.
//!
//! Invariants (tested by property tests in `tests/geom_props.rs`):
//! * no triangle has zero area in the 2D frame (a corner is clipped only
//!   when it turns strictly left; straight and spike vertices are dropped
//!   without a triangle, which changes no area);
//! * the triangles' vector areas sum to the face's (for a planar face, the
//!   total area is kept to rounding);
//! * each triangle runs anticlockwise about the face normal, as the face's
//!   outer loop does;
//! * each triangle lies inside the face: an ear is clipped only when no
//!   other vertex lies in or on it and no edge leaves a coincident vertex
//!   (a bridge end) into it.

use super::keyhole::bridge;
use super::predicates::{orient2d, P2};
use super::punch::{check, FaceError, Group, Loop, LoopId};
use super::signed_area2_2d;
use crate::record::Polygon;
use glam::DVec3;
use std::collections::BTreeMap;

/// Clips ears off a weakly simple loop of vertex ids wound anticlockwise;
/// pushes triangles as id triples. A loop that pinches into two along a
/// doubled edge is split there and each part clipped on its own.
pub(crate) fn ear_clip(
    ring: &[usize],
    pts: &[P2],
    out: &mut Vec<[usize; 3]>,
) -> Result<(), FaceError> {
    let mut stack = vec![ring.to_vec()];
    while let Some(r) = stack.pop() {
        clip_one(&r, pts, out, &mut stack)?;
    }
    Ok(())
}

/// The clipping state of one loop: a doubly linked list over positions,
/// with a uniform grid of the nodes (so an ear test looks only at nodes
/// near the ear) and the nodes of each point (bridge ends repeat points).
struct Ring<'a> {
    ids: &'a [usize],
    pts: &'a [P2],
    prev: Vec<usize>,
    next: Vec<usize>,
    alive: Vec<bool>,
    count: usize,
    grid: Grid,
    at_point: BTreeMap<(u64, u64), Vec<usize>>,
}

/// Nodes bucketed by position, about one per cell. Removed nodes stay in
/// their cells and are skipped by their `alive` flag.
struct Grid {
    lo: P2,
    scale: P2,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<usize>>,
}

impl Grid {
    fn new(points: &[P2]) -> Grid {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in points {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let side = ((points.len() as f64).sqrt().ceil() as usize).clamp(1, 1024);
        let scale = [0, 1].map(|d| {
            if hi[d] > lo[d] {
                side as f64 / (hi[d] - lo[d])
            } else {
                0.0
            }
        });
        let mut g = Grid {
            lo,
            scale,
            nx: side,
            ny: side,
            cells: vec![Vec::new(); side * side],
        };
        for (k, p) in points.iter().enumerate() {
            let (cx, cy) = g.cell(*p);
            g.cells[cy * g.nx + cx].push(k);
        }
        g
    }
    fn cell(&self, p: P2) -> (usize, usize) {
        let c = |d: usize, n: usize| {
            (((p[d] - self.lo[d]) * self.scale[d]).max(0.0) as usize).min(n - 1)
        };
        (c(0, self.nx), c(1, self.ny))
    }
    /// The nodes in cells that meet the box `lo..hi`.
    fn near(&self, lo: P2, hi: P2) -> impl Iterator<Item = usize> + '_ {
        let (x0, y0) = self.cell(lo);
        let (x1, y1) = self.cell(hi);
        (y0..=y1).flat_map(move |y| {
            (x0..=x1).flat_map(move |x| self.cells[y * self.nx + x].iter().copied())
        })
    }
}

fn point_key(p: P2) -> (u64, u64) {
    // Adding 0.0 turns -0.0 into 0.0, which compare equal as points do.
    ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits())
}

impl Ring<'_> {
    fn at(&self, k: usize) -> P2 {
        self.pts[self.ids[k]]
    }
    fn unlink(&mut self, k: usize) {
        let (p, q) = (self.prev[k], self.next[k]);
        self.next[p] = q;
        self.prev[q] = p;
        self.alive[k] = false;
        self.count -= 1;
    }
    /// Drops spikes and repeated points reachable from `work`: a zero-width
    /// spike left in the loop gives its base vertex a misleading angle, and
    /// an ear clipped there could cover a hole. Removing one changes no area.
    fn drop_spikes(&mut self, work: &mut Vec<usize>) {
        while let Some(k) = work.pop() {
            if self.count <= 3 || !self.alive[k] {
                continue;
            }
            let (p, q) = (self.prev[k], self.next[k]);
            if is_spike(self.at(p), self.at(k), self.at(q)) {
                self.unlink(k);
                work.push(p);
                work.push(q);
            }
        }
    }
    /// The live nodes at the same point as `k`, `k` included.
    fn same_point(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        self.at_point
            .get(&point_key(self.at(k)))
            .into_iter()
            .flatten()
            .copied()
            .filter(|&j| self.alive[j])
    }
    /// Another live node at the same point as `k`?
    fn shared(&self, k: usize) -> bool {
        self.same_point(k).any(|j| j != k)
    }
    /// The live node `u` whose edge `u -> next[u]` runs from `q`'s point
    /// to `p`'s point: the new diagonal `p -> q` would double it.
    fn reverse_edge(&self, p: usize, q: usize) -> Option<usize> {
        let a = self.at(p);
        self.same_point(q).find(|&u| self.at(self.next[u]) == a)
    }
    /// The live nodes from `from` to `to` inclusive, as vertex ids.
    fn path(&self, from: usize, to: usize) -> Vec<usize> {
        let mut v = vec![self.ids[from]];
        let mut k = from;
        while k != to {
            k = self.next[k];
            v.push(self.ids[k]);
        }
        v
    }
}

fn clip_one(
    ids: &[usize],
    pts: &[P2],
    out: &mut Vec<[usize; 3]>,
    stack: &mut Vec<Vec<usize>>,
) -> Result<(), FaceError> {
    let n = ids.len();
    if n < 3 {
        return Ok(());
    }
    let points: Vec<P2> = ids.iter().map(|&v| pts[v]).collect();
    let mut at_point: BTreeMap<(u64, u64), Vec<usize>> = BTreeMap::new();
    for (k, p) in points.iter().enumerate() {
        at_point.entry(point_key(*p)).or_default().push(k);
    }
    let mut r = Ring {
        ids,
        pts,
        prev: (0..n).map(|k| (k + n - 1) % n).collect(),
        next: (0..n).map(|k| (k + 1) % n).collect(),
        alive: vec![true; n],
        count: n,
        grid: Grid::new(&points),
        at_point,
    };
    let mut work: Vec<usize> = (0..n).collect();
    r.drop_spikes(&mut work);
    let mut i = (0..n).find(|&k| r.alive[k]).unwrap_or(0);
    let mut misses = 0;
    // First laps only take ears that are not slivers; when a whole lap finds
    // none, any ear will do.
    let mut picky = true;
    while r.count > 3 {
        if misses > r.count && picky {
            picky = false;
            misses = 0;
            continue;
        }
        if misses > r.count {
            // A whole lap without any ear: only straight vertices can be in
            // the way. Drop one that no other part of the loop touches (an
            // edge through a shared point would break the loop); no area
            // changes.
            let mut k = i;
            let mut found = None;
            for _ in 0..r.count {
                if orient2d(r.at(r.prev[k]), r.at(k), r.at(r.next[k])) == 0.0 && !r.shared(k) {
                    found = Some(k);
                    break;
                }
                k = r.next[k];
            }
            let k = found.ok_or(FaceError::Stuck {
                detail: "no ear in a valid loop",
            })?;
            i = r.next[k];
            r.unlink(k);
            misses = 0;
            continue;
        }
        let (p, q) = (r.prev[i], r.next[i]);
        let good = !picky
            || (!is_sliver(r.at(p), r.at(i), r.at(q))
                // The last triangle is never chosen: do not leave a sliver.
                && (r.count > 4 || !is_sliver(r.at(p), r.at(q), r.at(r.next[q]))));
        if good && is_ear(&r, i, picky) {
            out.push([ids[p], ids[i], ids[q]]);
            r.unlink(i);
            picky = true;
            misses = 0;
            if let Some(u) = r.reverse_edge(p, q) {
                // The loop now runs p -> q and, elsewhere, q' -> p' along the
                // same segment with nothing on either side: two loops that
                // touch. Split them there. Either part may be a hole of the
                // other (the doubled edge was then the only link between
                // them): then it is bridged again.
                let v = r.next[u];
                let (a, b) = (dedup_ring(r.path(q, u), pts), dedup_ring(r.path(v, p), pts));
                let area =
                    |l: &[usize]| signed_area2_2d(&l.iter().map(|&k| pts[k]).collect::<Vec<_>>());
                let (sa, sb) = (area(&a), area(&b));
                if sa >= 0.0 && sb >= 0.0 {
                    stack.push(a);
                    stack.push(b);
                } else if sa > 0.0 || sb > 0.0 {
                    let (o, h) = if sa > 0.0 { (a, b) } else { (b, a) };
                    let g = Group {
                        outer: Loop {
                            id: LoopId::Outer,
                            idx: o,
                        },
                        holes: vec![Loop {
                            id: LoopId::Hole(0),
                            idx: h,
                        }],
                    };
                    stack.push(bridge(pts, &g)?);
                } else {
                    return Err(FaceError::Stuck {
                        detail: "a loop split into two holes",
                    });
                }
                return Ok(());
            }
            // Step back so the neighbour, whose angle changed, is tried next.
            i = p;
            work.push(p);
            work.push(q);
            r.drop_spikes(&mut work);
            if !r.alive[i] {
                i = (0..n).find(|&k| r.alive[k]).unwrap_or(0);
            }
        } else {
            i = r.next[i];
            misses += 1;
        }
    }
    let (p, q) = (r.prev[i], r.next[i]);
    if orient2d(r.at(p), r.at(i), r.at(q)) > 0.0 {
        out.push([ids[p], ids[i], ids[q]]);
    }
    Ok(())
}

/// A loop without consecutive repeats of a point (the split ends repeat).
fn dedup_ring(mut l: Vec<usize>, pts: &[P2]) -> Vec<usize> {
    l.dedup_by(|b, a| pts[*a] == pts[*b]);
    while l.len() > 1 && pts[l[0]] == pts[l[l.len() - 1]] {
        l.pop();
    }
    l
}

/// Below this ratio of doubled area to squared longest edge, a triangle's
/// 3D normal could be swamped by the rounding of a far-away face or by its
/// slight non-planarity, so such ears are clipped only when nothing better
/// is left.
const SLIVER: f64 = 1e-6;

fn is_sliver(a: P2, b: P2, c: P2) -> bool {
    let d2 = |p: P2, q: P2| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
    let lmax = d2(a, b).max(d2(b, c)).max(d2(c, a));
    orient2d(a, b, c) <= SLIVER * lmax
}

/// A corner that turns back on itself (or repeats a point): collinear with
/// both neighbours on the same side of it.
fn is_spike(p: P2, v: P2, n: P2) -> bool {
    if p == v || v == n || p == n {
        return true;
    }
    if orient2d(p, v, n) != 0.0 {
        return false;
    }
    // Collinear: compare along the axis where they differ (exact).
    let ax = if p[0] != v[0] || n[0] != v[0] { 0 } else { 1 };
    (p[ax] > v[ax]) == (n[ax] > v[ax])
}

/// Is corner `i` an ear? With `picky`, a vertex just outside the new
/// diagonal (within the sliver ratio) also blocks it, so that the diagonal
/// does not leave a sliver behind for later.
fn is_ear(ring: &Ring, i: usize, picky: bool) -> bool {
    let (prev, next) = (&ring.prev, &ring.next);
    let at = |k: usize| ring.at(k);
    let (p, q) = (prev[i], next[i]);
    let (a, b, c) = (at(p), at(i), at(q));
    if orient2d(a, b, c) <= 0.0 {
        return false;
    }
    let diag2 = (a[0] - c[0]).powi(2) + (a[1] - c[1]).powi(2);
    let (slack, margin) = if picky {
        (SLIVER * diag2, SLIVER * diag2.sqrt())
    } else {
        (0.0, 0.0)
    };
    let (xmin, xmax) = (
        a[0].min(b[0]).min(c[0]) - margin,
        a[0].max(b[0]).max(c[0]) + margin,
    );
    let (ymin, ymax) = (
        a[1].min(b[1]).min(c[1]) - margin,
        a[1].max(b[1]).max(c[1]) + margin,
    );
    // Strictly inside the triangle's angle at one corner.
    let in_corner = |corner: usize, r: P2| -> bool {
        match corner {
            0 => orient2d(c, a, r) > 0.0 && orient2d(a, b, r) > 0.0,
            1 => orient2d(a, b, r) > 0.0 && orient2d(b, c, r) > 0.0,
            _ => orient2d(b, c, r) > 0.0 && orient2d(c, a, r) > 0.0,
        }
    };
    for k in ring.grid.near([xmin, ymin], [xmax, ymax]) {
        if !ring.alive[k] || k == p || k == i || k == q {
            continue;
        }
        let r = at(k);
        if r[0] >= xmin && r[0] <= xmax && r[1] >= ymin && r[1] <= ymax {
            let corner = [a, b, c].iter().position(|&x| x == r);
            match corner {
                Some(ci) => {
                    // A vertex repeated at a corner (a bridge end): its edges
                    // must not run into the ear.
                    if in_corner(ci, at(prev[k])) || in_corner(ci, at(next[k])) {
                        return false;
                    }
                }
                None => {
                    if orient2d(a, b, r) >= 0.0
                        && orient2d(b, c, r) >= 0.0
                        && orient2d(c, a, r) >= -slack
                    {
                        return false;
                    }
                }
            }
        }
    }
    true
}

/// Triangulates a face (see the module docs). Triangles are input vertices
/// and run anticlockwise about the face normal; a face with `n` outer
/// vertices and `h` holes of `m_i` vertices gives at most
/// `n + sum(m_i) + 2h - 2` of them (fewer when straight or repeated
/// vertices are dropped). Islands inside holes are triangulated as faces of
/// their own. Errors as [`super::punch()`].
pub fn triangulate(poly: &Polygon) -> Result<Vec<[DVec3; 3]>, FaceError> {
    let all: Vec<DVec3> = poly
        .outer
        .iter()
        .chain(poly.holes.iter().flatten())
        .copied()
        .collect();
    Ok(triangulate_indices(poly)?
        .into_iter()
        .map(|[a, b, d]| [all[a], all[b], all[d]])
        .collect())
}

/// [`triangulate`] as indices into the face's vertices listed outer loop
/// first, then each hole in order: what a mesh face or a shared-vertex
/// writer needs to keep its vertex attributes.
pub fn triangulate_indices(poly: &Polygon) -> Result<Vec<[usize; 3]>, FaceError> {
    let c = check(poly)?;
    let mut ids = Vec::new();
    for g in &c.groups {
        let ring = bridge(&c.pts, g)?;
        ear_clip(&ring, &c.pts, &mut ids)?;
    }
    Ok(ids)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{newell_normal, polygon_area};

    fn v(x: f64, y: f64) -> DVec3 {
        DVec3::new(x, y, 0.0)
    }

    fn total(tris: &[[DVec3; 3]], unit: DVec3) -> f64 {
        tris.iter()
            .map(|t| (t[1] - t[0]).cross(t[2] - t[0]).dot(unit) * 0.5)
            .sum()
    }

    fn assert_good(p: &Polygon, tris: &[[DVec3; 3]]) {
        let unit = newell_normal(&p.outer).normalize();
        let a = polygon_area(p);
        assert!(
            (total(tris, unit) - a).abs() <= 1e-12 * a,
            "{} vs {a}",
            total(tris, unit)
        );
        for t in tris {
            assert!((t[1] - t[0]).cross(t[2] - t[0]).dot(unit) > 0.0, "{t:?}");
        }
    }

    #[test]
    fn concave_l_shape() {
        let p = Polygon {
            outer: vec![
                v(0.0, 0.0),
                v(2.0, 0.0),
                v(2.0, 1.0),
                v(1.0, 1.0),
                v(1.0, 2.0),
                v(0.0, 2.0),
            ],
            holes: vec![],
        };
        let t = triangulate(&p).unwrap();
        assert_eq!(t.len(), 4);
        assert_good(&p, &t);
    }

    #[test]
    fn collinear_and_repeated_vertices_give_no_flat_triangles() {
        let p = Polygon {
            outer: vec![
                v(0.0, 0.0),
                v(1.0, 0.0),
                v(1.0, 0.0),
                v(2.0, 0.0),
                v(3.0, 0.0),
                v(3.0, 1.0),
                v(0.0, 1.0),
            ],
            holes: vec![],
        };
        let t = triangulate(&p).unwrap();
        assert_good(&p, &t);
        assert_eq!(t.len(), 4);
    }

    #[test]
    fn two_holes_and_a_clockwise_face() {
        let mut outer = vec![v(0.0, 0.0), v(6.0, 0.0), v(6.0, 3.0), v(0.0, 3.0)];
        outer[1..].reverse();
        let h = |x: f64| vec![v(x, 1.0), v(x + 1.0, 1.0), v(x + 1.0, 2.0), v(x, 2.0)];
        let p = Polygon {
            outer,
            holes: vec![h(1.0), h(4.0)],
        };
        let t = triangulate(&p).unwrap();
        assert_eq!(t.len(), 4 + 8 + 4 - 2);
        assert_good(&p, &t);
    }

    #[test]
    fn far_away_millimetre_sliver() {
        let o = DVec3::new(1e7, -1e7, 250.0);
        let p = Polygon {
            outer: vec![
                o,
                o + DVec3::new(1.0, 0.0, 0.0),
                o + DVec3::new(2.0, 0.001, 0.0),
                o + DVec3::new(0.5, 0.001, 0.0),
            ],
            holes: vec![],
        };
        let t = triangulate(&p).unwrap();
        assert_eq!(t.len(), 2);
        for tri in &t {
            for q in tri {
                assert!(p.outer.contains(q), "vertex moved: {q}");
            }
        }
        let unit = newell_normal(&p.outer).normalize();
        let a = polygon_area(&p);
        assert!((total(&t, unit) - a).abs() <= 1e-9 * a);
    }

    #[test]
    fn slightly_non_planar_face_keeps_vertices() {
        let p = Polygon {
            outer: vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(4.0, 0.0, 1e-7),
                DVec3::new(4.0, 4.0, 0.0),
                DVec3::new(2.0, 1.0, -1e-7),
                DVec3::new(0.0, 4.0, 0.0),
            ],
            holes: vec![],
        };
        let t = triangulate(&p).unwrap();
        assert_eq!(t.len(), 3);
        assert_good(&p, &t);
    }

    #[test]
    fn keyholed_input_triangulates_like_the_face() {
        let sq = |x: f64, s: f64| vec![v(x, x), v(x + s, x), v(x + s, x + s), v(x, x + s)];
        let p = Polygon {
            outer: sq(0.0, 4.0),
            holes: vec![sq(1.0, 1.0)],
        };
        let k = crate::geom::keyhole(&p).unwrap();
        let t = triangulate(&Polygon {
            outer: k,
            holes: vec![],
        })
        .unwrap();
        assert_eq!(t.len(), 8);
        assert_good(&p, &t);
    }

    fn grid(pts: &[(f64, f64)]) -> Vec<DVec3> {
        pts.iter().map(|&(x, y)| v(x, y)).collect()
    }

    // The cases below are ones the property tests once found.

    #[test]
    fn hole_touching_a_reflex_corner() {
        let p = Polygon {
            outer: grid(&[(1.0, 1.0), (0.0, 0.0), (5.0, 0.0), (0.0, 6.0)]),
            holes: vec![grid(&[(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)])],
        };
        let t = triangulate(&p).unwrap();
        assert_eq!(total(&t, DVec3::Z), 11.0);
        assert_good(&p, &t);
    }

    #[test]
    fn holes_touching_each_other_and_the_outer_loop() {
        let p = Polygon {
            outer: grid(&[
                (0.0, 0.0),
                (5.0, 0.0),
                (7.0, 4.0),
                (4.0, 7.0),
                (4.0, 6.0),
                (0.0, 7.0),
            ]),
            holes: vec![
                grid(&[(4.0, 3.0), (5.0, 3.0), (5.0, 5.0), (4.0, 5.0)]),
                grid(&[(2.0, 5.0), (4.0, 5.0), (4.0, 6.0), (2.0, 6.0)]),
            ],
        };
        let t = triangulate(&p).unwrap();
        assert_eq!(total(&t, DVec3::Z), polygon_area(&p));
        assert_good(&p, &t);
    }

    #[test]
    fn rotated_touching_hole_is_joined_where_it_touches() {
        let m = glam::DMat4::from_cols(
            glam::DVec4::new(
                0.48918047454511415,
                0.8329380210298349,
                0.2586826558676072,
                0.0,
            ),
            glam::DVec4::new(
                0.6179802215521473,
                -0.12171519623322302,
                -0.7767147847030251,
                0.0,
            ),
            glam::DVec4::new(
                -0.6154696654540951,
                0.5398144719519937,
                -0.5742799202279443,
                0.0,
            ),
            glam::DVec4::new(0.0, 0.0, 0.0, 1.0),
        );
        let place = |l: Vec<DVec3>| {
            l.into_iter()
                .map(|q| m.transform_point3(q))
                .collect::<Vec<_>>()
        };
        let p = Polygon {
            outer: place(grid(&[
                (0.0, 0.0),
                (7.0, 0.0),
                (7.0, 4.0),
                (6.0, 8.0),
                (0.0, 7.0),
            ])),
            holes: vec![
                place(grid(&[(2.0, 3.0), (4.0, 3.0), (4.0, 4.0), (2.0, 4.0)])),
                place(grid(&[(6.0, 4.0), (7.0, 4.0), (6.0, 5.0)])),
            ],
        };
        let t = triangulate(&p).unwrap();
        // A bridged hole adds its vertices and two bridge ends, a touching
        // one just its vertices: a ring of 5 + 4 + 2 + 3 nodes.
        assert_eq!(t.len(), 5 + 4 + 2 + 3 - 2);
        assert_good(&p, &t);
    }

    #[test]
    fn a_triangle_keeps_its_vertex_order() {
        let p = Polygon {
            outer: grid(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]),
            holes: vec![],
        };
        assert_eq!(triangulate_indices(&p).unwrap().len(), 1);
    }
}
