//! The one place that knows the renderer's API: a primary ray's radiance,
//! and the irradiance at the surface a primary ray meets (rpict `-i`).

use glam::DVec3;
use render::geom::Ray;
use render::scene::Scene;
use render::trace::{Options, Tracer};

/// A loaded scene with the options to trace it.
pub struct Backend<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// Renderer options (rtrace's meanings).
    pub options: &'a Options,
}

impl Backend<'_> {
    /// Radiance along a primary ray (or, with `irradiance`, the irradiance
    /// on the surface it meets, facing the ray; light sources keep their
    /// radiance, as in rpict `-i`). `index` names the random stream.
    pub fn value(
        &self,
        org: DVec3,
        dir: DVec3,
        index: u64,
        irradiance: bool,
    ) -> Result<DVec3, String> {
        let t = Tracer::new(self.scene, self.options);
        let v = if irradiance {
            match self.first_hit(org, dir) {
                Some((p, n, light)) if !light => t.irradiance(p, n, index),
                _ => t.radiance(org, dir, index),
            }
        } else {
            t.radiance(org, dir, index)
        };
        if let Some(f) = t.take_failure() {
            return Err(f);
        }
        if !v.is_finite() {
            return Err(
                "the computed value is not finite (a scene or pattern value overflowed)".into(),
            );
        }
        Ok(v)
    }

    /// The first surface a ray meets: point, normal facing the ray, and
    /// whether its material is a light source.
    fn first_hit(&self, org: DVec3, dir: DVec3) -> Option<(DVec3, DVec3, bool)> {
        let surfs = &self.scene.surfaces;
        let ray = Ray { org, dir };
        let eps = 1e-6 * self.scene.size.max(1.0);
        let (s, t) = self
            .scene
            .bvh
            .closest(&ray, eps, f64::INFINITY, |p, r, lo, hi| {
                surfs[p as usize].shape.intersect(r, lo, hi)
            })?;
        let p = org + dir * t;
        let surf = &surfs[s as usize];
        let mut n = surf.shape.normal_at(p);
        if n.dot(dir) > 0.0 {
            n = -n;
        }
        let light = self.scene.materials[surf.mat as usize].kind.is_light();
        Some((p, n, light))
    }
}
