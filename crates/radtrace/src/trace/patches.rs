//! Sunlit patches as secondary light sources.
//!
//! A sunlit room's indirect light comes mostly from the small, very
//! bright patch the sun throws through the window: hemisphere samples find
//! it only by chance. So each window's outline is cast along the sun onto
//! the surface it lands on, and every hemisphere samples that patch
//! explicitly (a few stratified points, the sun's light reflected there
//! towards the point), while its own rays skip the sun's direct light at
//! points inside the patch. The two parts split the same integral, so the
//! expected value is unchanged; the noise of the sun patch is gone.

use super::*;
use crate::geom::{Polygon, Shape};
use crate::scene::SunPatch;

/// Explicit samples per patch (a 2 x 2 stratification).
const PATCH_SAMPLES: usize = 2;
/// At most this many patches (the ones carrying the most sun) are kept:
/// a triangulated floor would otherwise give one per triangle the beam
/// touches, and every hemisphere samples every patch. Any subset is
/// still exact; the rest is found by the hemispheres as before.
const MAX_PATCHES: usize = 16;

impl Tracer<'_> {
    /// The patches: for each sampled distant source and each window, the
    /// window's corners cast along the light; kept when all land on one
    /// polygon of plastic, metal or trans and the patch's centre sees the
    /// source through the window.
    pub fn find_sun_patches(&self) -> Vec<SunPatch> {
        let mut out = Vec::new();
        for (i, d) in self.scene.distant.iter().enumerate() {
            if !d.sampled {
                continue;
            }
            for &w in &self.scene.portals {
                let Shape::Polygon(win) = &self.scene.surfaces[w as usize].shape else {
                    continue;
                };
                // The surfaces the light through this window lands on: cast
                // from a grid over the window.
                let mut hit: Vec<u32> = Vec::new();
                const G: usize = 6;
                let grid = (0..G * G).map(|k| {
                    let (a, b) = ((k / G) as f64, (k % G) as f64);
                    win.sample((a + 0.5) / G as f64, (b + 0.5) / G as f64)
                });
                // Corners too (pulled in a hair), where a beam's edge may
                // fall on a surface no grid point reaches.
                let c = win.verts.iter().sum::<DVec3>() / win.verts.len() as f64;
                let corners = win.verts.iter().map(|&v| v + (c - v) * 1e-6);
                for org in grid.chain(corners) {
                    let ray = Ray { org, dir: -d.dir };
                    if let Some(h) = self.closest(&ray, Some(w), f64::INFINITY) {
                        if !hit.contains(&h.surf) {
                            hit.push(h.surf);
                        }
                    }
                }
                hit.sort_unstable();
                for s in hit {
                    if let Some(poly) = self.cast(win, d.dir, s) {
                        out.push(SunPatch {
                            distant: i,
                            surf: s,
                            poly,
                        });
                    }
                }
            }
        }
        if out.len() > MAX_PATCHES {
            let flux = |p: &SunPatch| {
                p.poly.area * p.poly.normal.dot(self.scene.distant[p.distant].dir).abs()
            };
            // Stable: equal fluxes keep their (deterministic) order.
            out.sort_by(|a, b| flux(b).total_cmp(&flux(a)));
            out.truncate(MAX_PATCHES);
        }
        out
    }

    /// The window outline cast along `-sun` onto surface `s`'s plane and
    /// clipped to that (convex) polygon; None unless `s` is a diffusely
    /// reflecting polygon and something is left.
    fn cast(&self, win: &Polygon, sun: DVec3, s: u32) -> Option<Polygon> {
        let sf = &self.scene.surfaces[s as usize];
        let m = &self.scene.materials[sf.mat as usize];
        if !matches!(m.kind, MatKind::Normal { .. } | MatKind::Trans { .. }) {
            return None;
        }
        let Shape::Polygon(recv) = &sf.shape else {
            return None;
        };
        let n = recv.normal;
        let dn = -sun.dot(n);
        if dn.abs() < 1e-6 {
            return None;
        }
        let mut pts: Vec<DVec3> = win
            .verts
            .iter()
            .map(|&v| v - sun * ((recv.offset - n.dot(v)) / dn))
            .collect();
        // Sutherland-Hodgman against each edge of the receiver, which must
        // be convex (its turns all one way about its normal).
        let rv = &recv.verts;
        let k = rv.len();
        let convex = (0..k).all(|j| {
            let (a, b, c) = (rv[j], rv[(j + 1) % k], rv[(j + 2) % k]);
            (b - a).cross(c - b).dot(n) >= -1e-12
        });
        if !convex {
            return None;
        }
        for j in 0..k {
            let (a, b) = (rv[j], rv[(j + 1) % k]);
            let side = |p: DVec3| (b - a).cross(p - a).dot(n);
            let mut next = Vec::with_capacity(pts.len() + 1);
            for q in 0..pts.len() {
                let (p0, p1) = (pts[q], pts[(q + 1) % pts.len()]);
                let (s0, s1) = (side(p0), side(p1));
                if s0 >= 0.0 {
                    next.push(p0);
                }
                if (s0 >= 0.0) != (s1 >= 0.0) {
                    next.push(p0 + (p1 - p0) * (s0 / (s0 - s1)));
                }
            }
            pts = next;
            if pts.len() < 3 {
                return None;
            }
        }
        let poly = Polygon::new(pts).ok()?;
        (poly.area > 1e-9 * recv.area).then_some(poly)
    }

    /// Is `p` (on surface `surf`) inside a patch of distant source `i`?
    pub(super) fn in_patch(&self, i: usize, surf: Option<u32>, p: DVec3) -> bool {
        let Some(s) = surf else { return false };
        self.scene
            .patches
            .iter()
            .any(|q| q.distant == i && q.surf == s && q.poly.inside(p))
    }

    /// The patches' part of the cosine-weighted mean radiance at `p` about
    /// `n`: `(1/pi) sum over patches of the integral of L cos cos' / r^2`,
    /// `L` the sun's light reflected by the patch towards `p`.
    pub(super) fn patch_light(
        &self,
        n: DVec3,
        p: DVec3,
        from: Option<u32>,
        ctx: Ctx,
        rng: &mut Rng,
    ) -> DVec3 {
        let mut sum = DVec3::ZERO;
        for q in &self.scene.patches {
            if Some(q.surf) == from {
                continue;
            }
            let pn = q.poly.normal;
            let d = &self.scene.distant[q.distant];
            // The lit side of the patch must face the point, and some of
            // the patch be above the point's horizon.
            let side = pn.dot(d.dir).signum();
            if (p - q.poly.verts[0]).dot(pn) * side <= 0.0
                || !q.poly.verts.iter().any(|v| (*v - p).dot(n) > 0.0)
            {
                continue;
            }
            let k = PATCH_SAMPLES;
            let w = q.poly.area / (k * k) as f64;
            let mut c = ctx;
            c.sun_only = Some(q.distant);
            c.skip_patch = false;
            c.ambient = true;
            for a in 0..k {
                for b in 0..k {
                    let y = q.poly.sample(
                        (a as f64 + rng.next_f64()) / k as f64,
                        (b as f64 + rng.next_f64()) / k as f64,
                    );
                    let dv = y - p;
                    let r2 = dv.length_squared();
                    if !(r2 > 0.0) {
                        continue;
                    }
                    let r = r2.sqrt();
                    let dir = dv / r;
                    let cx = dir.dot(n);
                    if cx <= FTINY {
                        continue;
                    }
                    let cy = dir.dot(pn).abs();
                    let ray = Ray { org: p, dir };
                    let Some(h) = self.closest(&ray, from, r * (1.0 + 1e-7) + self.eps * 10.0)
                    else {
                        continue;
                    };
                    if h.surf != q.surf || (h.t - r).abs() > 1e-6 * r + self.eps * 10.0 {
                        continue; // something in between
                    }
                    let l = self.shade(&ray, &h, c, rng);
                    sum += l * (cx * cy / r2 * w);
                }
            }
        }
        sum / PI
    }
}
