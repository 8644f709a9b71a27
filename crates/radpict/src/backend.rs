//! The one place that knows the renderer's API beyond its batches: what to
//! ask for a primary ray, radiance or (rpict `-i`) the irradiance at the
//! surface it meets.

use glam::DVec3;
use radtrace::geom::Ray;
use radtrace::renderer::Query;
use radtrace::Renderer;

/// The renderer query for a primary ray: its radiance, or with
/// `irradiance` the irradiance on the surface it meets, facing the ray
/// (light sources and misses keep their radiance, as in rpict `-i`).
/// `pixel` names the random stream.
pub fn query(r: &Renderer, org: DVec3, dir: DVec3, pixel: u64, irradiance: bool) -> Query {
    if irradiance {
        if let Some((p, n, false)) = first_hit(r, org, dir) {
            return Query {
                irradiance: true,
                org: p,
                dir: n,
                pixel,
                sample: 0,
            };
        }
    }
    Query {
        irradiance: false,
        org,
        dir,
        pixel,
        sample: 0,
    }
}

/// The first surface a ray meets: point, normal facing the ray, and
/// whether its material is a light source.
fn first_hit(r: &Renderer, org: DVec3, dir: DVec3) -> Option<(DVec3, DVec3, bool)> {
    let scene = r.scene();
    let surfs = &scene.surfaces;
    let ray = Ray { org, dir };
    let eps = 1e-6 * scene.size.max(1.0);
    let (s, t) = scene
        .bvh
        .closest(&ray, eps, f64::INFINITY, |p, ray, lo, hi| {
            surfs[p as usize].shape.intersect(ray, lo, hi)
        })?;
    let p = org + dir * t;
    let surf = &surfs[s as usize];
    let mut n = surf.shape.normal_at(p);
    if n.dot(dir) > 0.0 {
        n = -n;
    }
    let light = scene.materials[surf.mat as usize].kind.is_light();
    Some((p, n, light))
}
