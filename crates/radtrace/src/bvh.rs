//! A bounding volume hierarchy over the scene's surfaces, with the two
//! queries a ray tracer needs: the closest hit (shading) and any hit that a
//! filter accepts (shadow rays stop at the first opaque occluder, whatever
//! its distance).
//!
//! It is built once with a binned surface-area heuristic and stored flat
//! (depth-first, right child index in the node), so traversal is a small
//! stack loop. The tree knows nothing of shapes: the caller passes the
//! primitive test, which keeps the brute-force comparison in the tests honest.

use crate::geom::{Aabb, Ray};
use glam::DVec3;

#[derive(Debug, Clone)]
struct Node {
    bounds: Aabb,
    /// Leaf: first index into `order`; inner: index of the right child.
    start_or_right: u32,
    /// Leaf: number of primitives; inner: 0.
    count: u32,
}

/// The hierarchy: node array plus primitive order.
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

const LEAF_MAX: usize = 4;
const BINS: usize = 12;

impl Bvh {
    /// Builds over primitives with the given bounds.
    pub fn build(bounds: &[Aabb]) -> Bvh {
        let mut b = Bvh {
            nodes: Vec::with_capacity(2 * bounds.len()),
            order: (0..bounds.len() as u32).collect(),
        };
        if !bounds.is_empty() {
            let cents: Vec<DVec3> = bounds.iter().map(Aabb::centre).collect();
            b.split(bounds, &cents, 0, bounds.len());
        }
        b
    }

    /// Has it no surfaces?
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn split(&mut self, bounds: &[Aabb], cents: &[DVec3], start: usize, end: usize) -> usize {
        let me = self.nodes.len();
        let bb = self.order[start..end]
            .iter()
            .fold(Aabb::EMPTY, |a, &i| a.union(bounds[i as usize]));
        self.nodes.push(Node {
            bounds: bb,
            start_or_right: start as u32,
            count: (end - start) as u32,
        });
        let n = end - start;
        if n <= LEAF_MAX {
            return me;
        }
        let cb = self.order[start..end]
            .iter()
            .fold(Aabb::EMPTY, |a, &i| a.with_point(cents[i as usize]));
        let ext = cb.hi - cb.lo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        if !(ext[axis] > 0.0) {
            return me; // all centres coincide: nothing to split
        }
        // Binned SAH along the longest centroid axis.
        let mut bin_b = [Aabb::EMPTY; BINS];
        let mut bin_n = [0usize; BINS];
        let bin_of =
            |c: DVec3| (((c[axis] - cb.lo[axis]) / ext[axis] * BINS as f64) as usize).min(BINS - 1);
        for &i in &self.order[start..end] {
            let k = bin_of(cents[i as usize]);
            bin_b[k] = bin_b[k].union(bounds[i as usize]);
            bin_n[k] += 1;
        }
        let mut best = (f64::INFINITY, 0);
        for s in 1..BINS {
            let (mut lb, mut ln, mut rb, mut rn) = (Aabb::EMPTY, 0, Aabb::EMPTY, 0);
            for k in 0..s {
                lb = lb.union(bin_b[k]);
                ln += bin_n[k];
            }
            for k in s..BINS {
                rb = rb.union(bin_b[k]);
                rn += bin_n[k];
            }
            if ln == 0 || rn == 0 {
                continue;
            }
            let cost = lb.area() * ln as f64 + rb.area() * rn as f64;
            if cost < best.0 {
                best = (cost, s);
            }
        }
        let mid = if best.0.is_finite() {
            let s = best.1;
            let slice = &mut self.order[start..end];
            let mut i = 0;
            for j in 0..slice.len() {
                if bin_of(cents[slice[j] as usize]) < s {
                    slice.swap(i, j);
                    i += 1;
                }
            }
            start + i
        } else {
            let slice = &mut self.order[start..end];
            slice.sort_by(|&a, &b| cents[a as usize][axis].total_cmp(&cents[b as usize][axis]));
            start + n / 2
        };
        self.nodes[me].count = 0;
        self.split(bounds, cents, start, mid);
        let right = self.split(bounds, cents, mid, end);
        self.nodes[me].start_or_right = right as u32;
        me
    }

    /// The closest primitive hit in `(tmin, tmax)`: `test(prim, ray, tmin,
    /// tmax)` gives a primitive's nearest hit distance.
    pub fn closest<F>(&self, ray: &Ray, tmin: f64, tmax: f64, mut test: F) -> Option<(u32, f64)>
    where
        F: FnMut(u32, &Ray, f64, f64) -> Option<f64>,
    {
        if self.nodes.is_empty() {
            return None;
        }
        let inv = ray.dir.recip();
        let mut best: Option<(u32, f64)> = None;
        let mut tmax = tmax;
        let mut stack = [0u32; 64];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let ni = stack[sp] as usize;
            let node = &self.nodes[ni];
            if node.bounds.hit(ray.org, inv, tmax).is_none() {
                continue;
            }
            if node.count > 0 {
                let s = node.start_or_right as usize;
                for &p in &self.order[s..s + node.count as usize] {
                    if let Some(t) = test(p, ray, tmin, tmax) {
                        tmax = t;
                        best = Some((p, t));
                    }
                }
            } else {
                let (l, r) = (ni + 1, node.start_or_right as usize);
                // Visit the nearer child first so tmax shrinks sooner.
                let tl = self.nodes[l].bounds.hit(ray.org, inv, tmax);
                let tr = self.nodes[r].bounds.hit(ray.org, inv, tmax);
                match (tl, tr) {
                    (Some(a), Some(b)) => {
                        let (near, far) = if a <= b { (l, r) } else { (r, l) };
                        if sp + 2 > stack.len() {
                            return self.closest_slow(ray, tmin, tmax, best, test);
                        }
                        stack[sp] = far as u32;
                        stack[sp + 1] = near as u32;
                        sp += 2;
                    }
                    (Some(_), None) => {
                        stack[sp] = l as u32;
                        sp += 1;
                    }
                    (None, Some(_)) => {
                        stack[sp] = r as u32;
                        sp += 1;
                    }
                    (None, None) => {}
                }
            }
        }
        best
    }

    // A degenerate tree deeper than the fixed stack: finish by brute force.
    fn closest_slow<F>(
        &self,
        ray: &Ray,
        tmin: f64,
        mut tmax: f64,
        mut best: Option<(u32, f64)>,
        mut test: F,
    ) -> Option<(u32, f64)>
    where
        F: FnMut(u32, &Ray, f64, f64) -> Option<f64>,
    {
        for &p in &self.order {
            if let Some(t) = test(p, ray, tmin, tmax) {
                tmax = t;
                best = Some((p, t));
            }
        }
        best
    }

    /// Whether any primitive hit in `(tmin, tmax)` satisfies `test`
    /// (which does the intersection and the filtering); stops at the first.
    pub fn any<F>(&self, ray: &Ray, tmin: f64, tmax: f64, mut test: F) -> bool
    where
        F: FnMut(u32, &Ray, f64, f64) -> bool,
    {
        if self.nodes.is_empty() {
            return false;
        }
        let inv = ray.dir.recip();
        let mut stack = [0u32; 64];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let ni = stack[sp] as usize;
            let node = &self.nodes[ni];
            if node.bounds.hit(ray.org, inv, tmax).is_none() {
                continue;
            }
            if node.count > 0 {
                let s = node.start_or_right as usize;
                for &p in &self.order[s..s + node.count as usize] {
                    if test(p, ray, tmin, tmax) {
                        return true;
                    }
                }
            } else if sp + 2 > stack.len() {
                // A degenerate tree deeper than the stack: finish by brute force.
                return self.order.iter().any(|&p| test(p, ray, tmin, tmax));
            } else {
                stack[sp] = node.start_or_right;
                stack[sp + 1] = (ni + 1) as u32;
                sp += 2;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Shape;

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        fn v(&mut self, s: f64) -> DVec3 {
            DVec3::new(self.next() - 0.5, self.next() - 0.5, self.next() - 0.5) * s
        }
    }

    fn random_scene(rng: &mut Lcg, n: usize) -> Vec<Shape> {
        (0..n)
            .map(|i| {
                let c = rng.v(20.0);
                match i % 4 {
                    0 => Shape::from_args("sphere", &[c.x, c.y, c.z, 0.1 + rng.next()]).unwrap(),
                    1 => {
                        let (a, b) = (c + rng.v(2.0), c + rng.v(2.0));
                        Shape::from_args("polygon", &[c.x, c.y, c.z, a.x, a.y, a.z, b.x, b.y, b.z])
                            .unwrap()
                    }
                    2 => {
                        let e = c + rng.v(3.0);
                        Shape::from_args(
                            "cylinder",
                            &[c.x, c.y, c.z, e.x, e.y, e.z, 0.05 + rng.next() * 0.5],
                        )
                        .unwrap()
                    }
                    _ => {
                        let d = rng.v(1.0);
                        Shape::from_args(
                            "ring",
                            &[c.x, c.y, c.z, d.x, d.y, d.z, 0.0, 0.2 + rng.next()],
                        )
                        .unwrap()
                    }
                }
            })
            .collect()
    }

    #[test]
    fn closest_and_any_agree_with_brute_force_on_random_rays() {
        let mut rng = Lcg(7);
        let shapes = random_scene(&mut rng, 400);
        let bvh = Bvh::build(&shapes.iter().map(Shape::bounds).collect::<Vec<_>>());
        let test = |p: u32, r: &Ray, lo: f64, hi: f64| shapes[p as usize].intersect(r, lo, hi);
        let mut hits = 0;
        for _ in 0..3000 {
            let org = rng.v(30.0);
            let dir = rng.v(1.0).normalize();
            let ray = Ray { org, dir };
            let tmax = if rng.next() < 0.3 {
                rng.next() * 20.0
            } else {
                f64::INFINITY
            };
            let mut brute: Option<(u32, f64)> = None;
            for (i, s) in shapes.iter().enumerate() {
                if let Some(t) = s.intersect(&ray, 1e-9, tmax) {
                    if brute.is_none_or(|b| t < b.1) {
                        brute = Some((i as u32, t));
                    }
                }
            }
            let fast = bvh.closest(&ray, 1e-9, tmax, test);
            match (brute, fast) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    hits += 1;
                    assert!((a.1 - b.1).abs() <= 1e-12 * a.1.max(1.0), "{a:?} vs {b:?}");
                }
                other => panic!("brute force and BVH disagree: {other:?}"),
            }
            let any = bvh.any(&ray, 1e-9, tmax, |p, r, lo, hi| {
                shapes[p as usize].intersect(r, lo, hi).is_some()
            });
            assert_eq!(any, brute.is_some());
        }
        assert!(hits > 300, "too few hits ({hits}) to mean anything");
    }

    #[test]
    fn empty_and_single_trees() {
        let empty = Bvh::build(&[]);
        let ray = Ray {
            org: DVec3::ZERO,
            dir: DVec3::X,
        };
        assert!(empty
            .closest(&ray, 0.0, 1e9, |_, _, _, _| Some(1.0))
            .is_none());
        let s = [Shape::from_args("sphere", &[5., 0., 0., 1.]).unwrap()];
        let one = Bvh::build(&[s[0].bounds()]);
        let hit = one
            .closest(&ray, 1e-9, 1e9, |p, r, a, b| {
                s[p as usize].intersect(r, a, b)
            })
            .unwrap();
        assert_eq!(hit.0, 0);
        assert!((hit.1 - 4.0).abs() < 1e-12);
    }
}
