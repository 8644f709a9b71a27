//! Direct light and shadows: shadow rays to every light source, real and
//! virtual (mirror images, as `virtuals.c`).

use super::*;

impl Tracer<'_> {
    /// Sum over light sources of `coef(ldir, omega)` times the source's
    /// radiance arriving at `p` (after what shadow rays pass through).
    pub(super) fn direct<F>(
        &self,
        p: DVec3,
        from: Option<u32>,
        ctx: Ctx,
        rng: &mut Rng,
        coef: F,
    ) -> DVec3
    where
        F: Fn(DVec3, f64) -> DVec3,
    {
        let mut sum = DVec3::ZERO;
        let top = ctx.amb_depth == 0 && !ctx.specular;
        for (i, d) in self.scene.distant.iter().enumerate() {
            if !d.sampled {
                continue;
            }
            let ldir = self.distant_dir(d, rng);
            let c = coef(ldir, d.omega);
            if intens(c) <= 0.0 {
                continue;
            }
            sum += c * self.shadow(p, ldir, f64::INFINITY, from, Target::Distant(i), ctx);
        }
        for src in &self.scene.sources {
            self.local_samples(src, p, top, rng, |ldir, omega, tmax| {
                let c = coef(ldir, omega);
                if intens(c) > 0.0 {
                    sum += c * self.shadow(p, ldir, tmax, from, Target::Surface(src.surface), ctx);
                }
            });
        }
        // Sources seen in mirrors: sampled as seen from the point's mirror
        // image (where the real source is seen straight), the directions
        // mapped back through the mirrors.
        for (vi, v) in self.scene.virtuals.iter().enumerate() {
            if v.relays > self.opt.dr {
                continue;
            }
            let (planes, root) = (&v.planes, v.root);
            let back = |mut d: DVec3| {
                for &(n, _) in planes.iter().rev() {
                    d = sc::reflect_dir(d, n);
                }
                d
            };
            match root {
                Parent::Distant(i) => {
                    let d = &self.scene.distant[i];
                    let ldir = back(self.distant_dir(d, rng));
                    let c = coef(ldir, d.omega);
                    if intens(c) > 0.0 {
                        sum += c * self.relay_shadow(p, ldir, f64::INFINITY, from, vi, ctx);
                    }
                }
                Parent::Local(k) => {
                    let src = &self.scene.sources[k];
                    let mut pi = p;
                    for &(n, off) in planes {
                        pi = sc::reflect_point(pi, n, off);
                    }
                    self.local_samples(src, pi, top, rng, |ldir, omega, tmax| {
                        let ldir = back(ldir);
                        let c = coef(ldir, omega);
                        if intens(c) > 0.0 {
                            sum += c * self.relay_shadow(p, ldir, tmax, from, vi, ctx);
                        }
                    });
                }
                Parent::Virtual(_) => {}
            }
        }
        sum
    }

    /// The direction to aim at a distant source: its centre, as rtrace
    /// with its default -dj 0; with jitter, anywhere within that fraction
    /// of the disc.
    pub(super) fn distant_dir(&self, d: &sc::Distant, rng: &mut Rng) -> DVec3 {
        if self.opt.dj > 0.0 {
            let ct = 1.0 - rng.next_f64() * (1.0 - d.cos_half) * self.opt.dj.min(1.0);
            let st = (1.0 - ct * ct).max(0.0).sqrt();
            let phi = TAU * rng.next_f64();
            let (u, v) = d.dir.any_orthonormal_pair();
            (d.dir * ct + (u * phi.cos() + v * phi.sin()) * st).normalize()
        } else {
            d.dir
        }
    }

    /// Calls `f(direction, solid angle, distance limit)` for each sample of
    /// a local source seen from `p` (stratified; more samples for sources
    /// that look large, as `-ds` asks, at the top level only).
    pub(super) fn local_samples<F>(
        &self,
        src: &sc::LocalSource,
        p: DVec3,
        top: bool,
        rng: &mut Rng,
        mut f: F,
    ) where
        F: FnMut(DVec3, f64, f64),
    {
        let surf = &self.scene.surfaces[src.surface as usize];
        let shape = &surf.shape;
        let centre = shape.bounds().centre();
        let dist_c = (centre - p).length();
        if !(dist_c > 0.0) {
            return;
        }
        let nsamp = if top && self.opt.ds > 0.0 {
            let k = (shape.size() / dist_c / self.opt.ds).ceil().clamp(1.0, 8.0) as usize;
            k * k
        } else {
            1
        };
        let ns = (nsamp as f64).sqrt().round().max(1.0) as usize;
        for k in 0..ns * ns {
            let (a, b) = ((k % ns) as f64, (k / ns) as f64);
            let u = (a + rng.next_f64()) / ns as f64;
            let v = (b + rng.next_f64()) / ns as f64;
            let (ldir, omega, tmax) = match *shape {
                crate::geom::Shape::Sphere { centre, radius, .. } => {
                    let dc = centre - p;
                    let d2 = dc.length_squared();
                    if d2 <= radius * radius {
                        continue;
                    }
                    let cos_max = (1.0 - radius * radius / d2).max(0.0).sqrt();
                    let ct = 1.0 - u * (1.0 - cos_max);
                    let st = (1.0 - ct * ct).max(0.0).sqrt();
                    let axis = dc / d2.sqrt();
                    let (e1, e2) = axis.any_orthonormal_pair();
                    let phi = TAU * v;
                    let ldir = (axis * ct + (e1 * phi.cos() + e2 * phi.sin()) * st).normalize();
                    (
                        ldir,
                        TAU * (1.0 - cos_max) / (ns * ns) as f64,
                        d2.sqrt() + radius,
                    )
                }
                _ => {
                    let (q, nq) = shape.sample_area(u, v);
                    let dv = q - p;
                    let d2 = dv.length_squared();
                    if !(d2 > 0.0) {
                        continue;
                    }
                    let dist = d2.sqrt();
                    let ldir = dv / dist;
                    let cos_src = -ldir.dot(nq);
                    if cos_src <= FTINY {
                        continue; // the back of a light is dark
                    }
                    let omega = (shape.area() * cos_src / d2 / (ns * ns) as f64).min(TAU);
                    (ldir, omega, dist * (1.0 + 1e-7) + self.eps * 10.0)
                }
            };
            if src.prox.is_finite() && tmax > src.prox {
                continue;
            }
            f(ldir, omega, tmax);
        }
    }

    /// A shadow ray towards virtual source `vi`: it must meet the front of
    /// the source's mirror (before `tmax`) to go on from there.
    pub(super) fn relay_shadow(
        &self,
        p: DVec3,
        ldir: DVec3,
        tmax: f64,
        from: Option<u32>,
        vi: usize,
        ctx: Ctx,
    ) -> DVec3 {
        let v = &self.scene.virtuals[vi];
        if ldir.dot(v.normal) >= -FTINY {
            return DVec3::ZERO; // the back of a mirror relays nothing
        }
        let ray = Ray { org: p, dir: ldir };
        let shape = &self.scene.surfaces[v.mirror as usize].shape;
        let Some(t) = shape.intersect(&ray, self.eps, tmax) else {
            return DVec3::ZERO;
        };
        let reach = t * (1.0 + 1e-7) + self.eps * 10.0;
        self.shadow(p, ldir, reach, from, Target::Relay(vi, tmax - t), ctx)
    }

    /// Does this material stop every shadow ray that is not aimed at it?
    pub(super) fn blocks_shadows(&self, m: &Material) -> bool {
        match &m.kind {
            MatKind::Normal { .. } => true,
            // A mirror with an alternate is passed by shadow rays as that
            // alternate (void: as nothing, at the top level; see `shadow`).
            MatKind::Mirror { alt, .. } => match *alt {
                Alt::None => true,
                Alt::Void => false,
                Alt::Mat(i) => {
                    let am = &self.scene.materials[i as usize];
                    matches!(am.kind, MatKind::Mirror { .. }) || self.blocks_shadows(am)
                }
            },
            MatKind::Trans {
                rough,
                trans,
                tspec,
                ..
            } => rough * rough > FTINY || !(trans * tspec > FTINY),
            MatKind::Glass { color, .. } => !(color.max_element() > 1e-15),
            MatKind::Dielectric { .. } => false,
            MatKind::Light { .. } | MatKind::Glow { .. } | MatKind::Spot { .. } => true,
            MatKind::Illum { alt, .. } => match self.alt_material(*alt) {
                Some(am) => self.blocks_shadows(am),
                None => false,
            },
        }
    }

    /// The radiance a shadow ray brings back from its target source, times
    /// what it passed through on the way.
    pub(super) fn shadow(
        &self,
        p: DVec3,
        ldir: DVec3,
        tmax: f64,
        from: Option<u32>,
        target: Target,
        ctx: Ctx,
    ) -> DVec3 {
        let surfs = &self.scene.surfaces;
        let tgt_surf = match target {
            Target::Surface(s) => Some(s),
            Target::Relay(vi, _) => Some(self.scene.virtuals[vi].mirror),
            Target::Distant(_) => None,
        };
        let ray = Ray { org: p, dir: ldir };
        let eps = self.eps;
        // Fast any-hit rejection: an opaque occluder anywhere before the source.
        let blocked = self.scene.bvh.any(&ray, eps, tmax, |s, r, lo, hi| {
            if Some(s) == tgt_surf || (Some(s) == from && surfs[s as usize].shape.is_flat()) {
                return false;
            }
            let m = &self.scene.materials[surfs[s as usize].mat as usize];
            self.blocks_shadows(m) && surfs[s as usize].shape.intersect(r, lo, hi).is_some()
        });
        if blocked {
            return DVec3::ZERO;
        }
        let mut coef = DVec3::ONE;
        let mut ray = ray;
        let mut from = from;
        let mut tleft = tmax;
        let mut cext = ctx.cext;
        for _ in 0..MAX_PASSES {
            let Some(h) = self.closest(&ray, from, tleft) else {
                if cext.max_element() > 0.0 {
                    return DVec3::ZERO;
                }
                return match target {
                    Target::Distant(i) => {
                        let d = &self.scene.distant[i];
                        if ray.dir.dot(d.dir) < d.cos_half {
                            return DVec3::ZERO;
                        }
                        let m = &self.scene.materials[d.mat as usize];
                        let color = match &m.kind {
                            MatKind::Light { color }
                            | MatKind::Illum { color, .. }
                            | MatKind::Spot { color, .. } => *color,
                            _ => return DVec3::ZERO,
                        };
                        let hit = HitInfo {
                            point: ray.org + ray.dir * FHUGE,
                            normal: -ray.dir,
                            dir: ray.dir,
                            dist: FHUGE,
                            rdot: 1.0,
                            depth: ctx.level,
                            uv: None,
                        };
                        coef * color * DVec3::from(self.patterns(m, &hit).colour)
                    }
                    Target::Surface(_) | Target::Relay(..) => DVec3::ZERO,
                };
            };
            if cext.max_element() > 0.0 {
                coef *= (-cext * h.t).exp();
            }
            let m = &self.scene.materials[surfs[h.surf as usize].mat as usize];
            if Some(h.surf) == tgt_surf {
                let rod = -ray.dir.dot(h.normal);
                if rod < 0.0 {
                    return DVec3::ZERO;
                }
                if let Target::Relay(vi, rest) = target {
                    return coef * self.relay_on(vi, rest, &ray, &h, cext, ctx);
                }
                return coef * self.light_value(m, &ray, &h, ctx);
            }
            let m = match &m.kind {
                MatKind::Illum { alt, .. } => match self.alt_material(*alt) {
                    Some(am) => am,
                    None => {
                        tleft -= h.t;
                        ray.org = h.point;
                        from = Some(h.surf);
                        continue;
                    }
                },
                // As m_mirror.c: a shadow ray not aimed at this mirror's own
                // image passes a void alternate unless it comes from an
                // ambient or specular sample (double counting), and meets
                // any other alternate as that material.
                MatKind::Mirror { alt, .. } => match *alt {
                    Alt::Void if ray.dir.dot(h.normal) > 0.0 || !(ctx.ambient || ctx.specular) => {
                        tleft -= h.t;
                        ray.org = h.point;
                        from = Some(h.surf);
                        continue;
                    }
                    Alt::Mat(i) => {
                        let am = &self.scene.materials[i as usize];
                        if matches!(am.kind, MatKind::Mirror { .. }) {
                            return DVec3::ZERO;
                        }
                        am
                    }
                    _ => return DVec3::ZERO,
                },
                _ => m,
            };
            match self.pass_through(m, &mut ray, &h, ctx, &mut coef, &mut cext) {
                Through::Stopped => return DVec3::ZERO,
                Through::Straight => tleft -= h.t,
                // A bent ray no longer runs to the sampled point.
                Through::Bent if tgt_surf.is_some() => tleft = f64::INFINITY,
                Through::Bent => {}
            }
            if intens(coef) <= 1e-12 {
                return DVec3::ZERO;
            }
            ray.org = h.point;
            from = Some(h.surf);
        }
        DVec3::ZERO
    }

    /// A shadow ray aimed at virtual source `vi` has met its mirror at `h`:
    /// reflected there (as m_mirror.c does for a source ray: the mirror's
    /// colour and patterns, its texture ignored), it goes on to the parent.
    pub(super) fn relay_on(
        &self,
        vi: usize,
        rest: f64,
        ray: &Ray,
        h: &SHit,
        cext: DVec3,
        ctx: Ctx,
    ) -> DVec3 {
        let v = &self.scene.virtuals[vi];
        let m = &self.scene.materials[self.scene.surfaces[v.mirror as usize].mat as usize];
        let MatKind::Mirror { color, .. } = &m.kind else {
            return DVec3::ZERO;
        };
        let mcolor = *color * DVec3::from(self.patterns(m, &Self::hit_info(ray, h, ctx)).colour);
        if intens(mcolor) <= 0.0 {
            return DVec3::ZERO;
        }
        let dir = sc::reflect_dir(ray.dir, h.normal).normalize();
        let mut c = ctx;
        c.cext = cext;
        let from = Some(v.mirror);
        let beyond = match v.parent {
            Parent::Distant(i) => {
                self.shadow(h.point, dir, f64::INFINITY, from, Target::Distant(i), c)
            }
            Parent::Local(k) => {
                let s = self.scene.sources[k].surface;
                self.shadow(h.point, dir, rest, from, Target::Surface(s), c)
            }
            Parent::Virtual(j) => self.relay_shadow(h.point, dir, rest, from, j, c),
        };
        mcolor * beyond
    }
}
