//! Ambient (indirect) light: the hemisphere of diffuse interreflection,
//! with windows importance-sampled.

use super::*;

impl Tracer<'_> {
    /// Diffuse interreflection: `coef` times the cosine-weighted mean of the
    /// radiance over the hemisphere about `n`.
    pub(super) fn ambient(
        &self,
        coef: DVec3,
        n: DVec3,
        p: DVec3,
        from: Option<u32>,
        ctx: Ctx,
        rng: &mut Rng,
    ) -> DVec3 {
        if intens(coef) <= FTINY {
            return DVec3::ZERO;
        }
        if let Some(view) = self.cache {
            if self.opt.ad == 0 || ctx.amb_depth >= self.opt.ab {
                return self.ambient_value(coef, view);
            }
            return self.ambient_cached(view, coef, n, p, from, ctx, rng);
        }
        if self.opt.ad == 0 || ctx.amb_depth >= self.opt.ab {
            return coef * self.opt.av;
        }
        let wt = ctx.rweight;
        let ns = ((self.opt.ad as f64 * wt).sqrt() + 0.5).floor().max(1.0) as usize;
        let count = ns * ns;
        let w = intens(coef).min(1.0);
        let mut child = ctx;
        child.ambient = true;
        child.amb_depth += 1;
        child.level += 1;
        child.rweight = ctx.rweight * w / count as f64;
        child.tw = ctx.tw * w;
        child.glow_w = 1.0;
        let limit = self.opt.lr.unsigned_abs();
        if limit > 0 && child.level > limit {
            return DVec3::ZERO;
        }
        let mut scale = 1.0;
        if child.tw < self.opt.lw {
            if rng.next_f64() * self.opt.lw > child.tw {
                return DVec3::ZERO;
            }
            scale = self.opt.lw / child.tw;
            child.tw = self.opt.lw;
        }
        let hemi = self.hemisphere(n, p, from, child, ns, rng);
        let sum: DVec3 = hemi.samples.iter().map(|s| s.v).sum();
        coef * sum * (scale / count as f64)
    }

    /// `ns` x `ns` stratified cosine-weighted samples of the radiance
    /// arriving at `p` about `n`, one per division, each with where its ray
    /// ended (for the cache's Hessian and gradients). Where windows with a
    /// sky behind them are in view, each division also gets one sample
    /// aimed at the windows, and the sky part of both is weighted by the
    /// balance heuristic (see the module's doc); a division's value is then
    /// the sum of its two weighted samples. The mean of the values is the
    /// estimate of the cosine-weighted mean radiance.
    pub(super) fn hemisphere(
        &self,
        n: DVec3,
        p: DVec3,
        from: Option<u32>,
        child: Ctx,
        ns: usize,
        rng: &mut Rng,
    ) -> Hemi {
        let (ux, uy) = n.any_orthonormal_pair();
        let mut hemi = Hemi {
            ns,
            ux,
            uy,
            samples: Vec::with_capacity(ns * ns),
            portals: [0; MAX_PORTALS],
            np: 0,
        };
        // Windows (portals) in front of this point, for sampling the sky
        // through them as well as the cosine hemisphere.
        if self.opt.portals {
            for &k in &self.scene.portals {
                if let crate::geom::Shape::Polygon(poly) = &self.scene.surfaces[k as usize].shape {
                    if Some(k) != from
                        && poly.verts.iter().any(|v| (*v - p).dot(n) > FTINY)
                        && hemi.np < MAX_PORTALS
                    {
                        hemi.portals[hemi.np] = k;
                        hemi.np += 1;
                    }
                }
            }
        }
        for i in 0..ns {
            for j in 0..ns {
                let s = self.division(&hemi, n, p, from, child, i, j, rng);
                hemi.samples.push(s);
            }
        }
        hemi
    }

    /// One sample of division (`i`, `j`) of a hemisphere.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn division(
        &self,
        hemi: &Hemi,
        n: DVec3,
        p: DVec3,
        from: Option<u32>,
        child: Ctx,
        i: usize,
        j: usize,
        rng: &mut Rng,
    ) -> AmbSample {
        let ns = hemi.ns as f64;
        let (u1, u2) = (
            (j as f64 + rng.next_f64()) / ns,
            (i as f64 + rng.next_f64()) / ns,
        );
        let (x, y) = square_to_disk(u1, u2);
        let z = (1.0 - x * x - y * y).max(0.0).sqrt();
        let dir = (hemi.ux * x + hemi.uy * y + n * z).normalize();
        let portals = &hemi.portals[..hemi.np];
        let np = hemi.np;
        let mut c = child;
        // Windows in view. The sky seen straight through them is estimated
        // twice, by the cosine samples and by samples aimed at the window
        // areas (like shadow rays, not continued), each weighted by Veach's
        // balance heuristic; everything else comes from the cosine samples
        // alone. Same expected value as plain cosine sampling, far less
        // noise when a small window lets the sky in.
        let portal_pdf = |dir: DVec3| -> f64 {
            let ray = Ray { org: p, dir };
            let mut p2 = 0.0;
            for &k in portals {
                let s = &self.scene.surfaces[k as usize].shape;
                if let (crate::geom::Shape::Polygon(poly), Some(t)) =
                    (s, s.intersect(&ray, 0.0, f64::INFINITY))
                {
                    let cp = dir.dot(poly.normal).abs().max(1e-9);
                    p2 += t * t / (poly.area * cp);
                }
            }
            p2 / np as f64
        };
        if np > 0 {
            let p1 = dir.dot(n).max(0.0) / PI;
            c.glow_w = p1 / (p1 + portal_pdf(dir));
        }
        let (mut v, t) = self.trace_t(Ray { org: p, dir }, from, c, rng);
        let t = t.min(FHUGE);
        let sample = |v| AmbSample {
            v,
            d: 1.0 / t.max(FTINY),
            p: p + dir * t.min(10.0 * self.scene.size + 1000.0),
        };
        if np == 0 {
            return sample(v);
        }
        // The window sample for this stratum.
        let (u1, u2) = (
            (j as f64 + rng.next_f64()) / ns,
            (i as f64 + rng.next_f64()) / ns,
        );
        let x = u1 * np as f64;
        let k = (x as usize).min(np - 1);
        let crate::geom::Shape::Polygon(poly) = &self.scene.surfaces[portals[k] as usize].shape
        else {
            return sample(v);
        };
        let Some(wdir) = (poly.sample((x - k as f64).clamp(0.0, 1.0), u2) - p).try_normalize()
        else {
            return sample(v);
        };
        let cosn = wdir.dot(n);
        if cosn <= FTINY {
            return sample(v);
        }
        let p1 = cosn / PI;
        let p2 = portal_pdf(wdir);
        if p2 > 0.0 {
            v += self.sky_through(p, wdir, from, child) * (p1 / (p1 + p2));
        }
        sample(v)
    }

    /// The sky (distant glows) seen from `p` along `dir` straight through
    /// transparent surfaces, as an ambient ray would see it; zero if anything
    /// else is in the way.
    pub(super) fn sky_through(&self, p: DVec3, dir: DVec3, from: Option<u32>, ctx: Ctx) -> DVec3 {
        let mut ray = Ray { org: p, dir };
        let mut from = from;
        let mut coef = DVec3::ONE;
        let mut cext = ctx.cext;
        for _ in 0..MAX_PASSES {
            let Some(h) = self.closest(&ray, from, f64::INFINITY) else {
                if cext.max_element() > 0.0 {
                    return DVec3::ZERO;
                }
                let mut c = ctx;
                c.glow_w = 1.0;
                return coef * self.distant_value(&ray, c);
            };
            if cext.max_element() > 0.0 {
                coef *= (-cext * h.t).exp();
            }
            let m = &self.scene.materials[self.scene.surfaces[h.surf as usize].mat as usize];
            if let Through::Stopped = self.pass_through(m, &mut ray, &h, ctx, &mut coef, &mut cext)
            {
                return DVec3::ZERO;
            }
            if intens(coef) <= 1e-12 {
                return DVec3::ZERO;
            }
            ray.org = h.point;
            from = Some(h.surf);
        }
        DVec3::ZERO
    }
}

/// One division's sample: its value, the reciprocal of its ray's length,
/// where the ray ended.
#[derive(Debug, Clone, Copy)]
pub(super) struct AmbSample {
    pub v: DVec3,
    pub d: f64,
    pub p: DVec3,
}

/// A sampled hemisphere.
pub(super) struct Hemi {
    pub ns: usize,
    pub ux: DVec3,
    pub uy: DVec3,
    pub samples: Vec<AmbSample>,
    portals: [u32; MAX_PORTALS],
    np: usize,
}
