//! The in-memory entry: a scene built from primitives (parsed by
//! `radscene`, or made by a program without any text), ready to answer
//! rays and irradiance from any number of threads.

use crate::error::Error;
use crate::scene::{self, Scene};
use crate::shading::PatternFiles;
use crate::trace::{Options, Tracer};
use glam::DVec3;
use radscene::Primitive;
use std::path::Path;

/// A built scene and the options to render it with. Every method takes
/// `&self` and is safe to call from many threads at once; a value depends
/// only on the scene, the options (their seed) and the `(pixel, sample)`
/// numbers naming the ray's random stream, never on which thread or in
/// which order it is computed.
pub struct Renderer {
    scene: Scene,
    options: Options,
}

impl Renderer {
    /// Builds the scene from primitives, finding the function, data and
    /// picture files their patterns name along RAYPATH (then the bundled
    /// [`crate::libraries`]).
    pub fn new(prims: &[Primitive], options: Options) -> Result<Renderer, Error> {
        Renderer::with_files(prims, options, &PatternFiles::from_env())
    }

    /// As [`Renderer::new`], with an explicit library path.
    pub fn with_files(
        prims: &[Primitive],
        options: Options,
        files: &PatternFiles,
    ) -> Result<Renderer, Error> {
        let scene = scene::build(prims, files)?;
        Ok(Renderer::from_scene(scene, options))
    }

    /// Reads Radiance scene files (in order, `!command`s run) and builds
    /// the scene.
    pub fn from_files<P: AsRef<Path>>(paths: &[P], options: Options) -> Result<Renderer, Error> {
        let prims = radscene::parse_files(paths)?;
        Renderer::new(&prims, options)
    }

    /// Wraps a scene built already.
    pub fn from_scene(mut scene: Scene, options: Options) -> Renderer {
        scene.set_relays(options.dr);
        Renderer { scene, options }
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The options.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Radiance (RGB, Radiance's W/(sr m2)) arriving at `org` from
    /// direction `dir` (the primary ray from `org` along `dir`, as rtrace's
    /// default output), with the random stream of sample `sample` of pixel
    /// `pixel`. A zero `dir` gives zero, as rtrace's flush request.
    pub fn radiance(
        &self,
        org: DVec3,
        dir: DVec3,
        pixel: u64,
        sample: u32,
    ) -> Result<DVec3, Error> {
        if dir.length_squared() == 0.0 {
            return Ok(DVec3::ZERO);
        }
        let t = Tracer::new(&self.scene, &self.options);
        let v = t.radiance_sample(org, dir, pixel, sample);
        finish(&t, v, pixel)
    }

    /// Irradiance (RGB, Radiance's W/m2) at `point` on a surface facing
    /// `normal` (rtrace -I), with the random stream of (`pixel`, `sample`).
    pub fn irradiance(
        &self,
        point: DVec3,
        normal: DVec3,
        pixel: u64,
        sample: u32,
    ) -> Result<DVec3, Error> {
        if normal.length_squared() == 0.0 {
            return Ok(DVec3::ZERO);
        }
        let t = Tracer::new(&self.scene, &self.options);
        let v = t.irradiance_sample(point, normal, pixel, sample);
        finish(&t, v, pixel)
    }

    /// Illuminance in lux at `point` facing `normal` (stream of point 0):
    /// 179 lm/W times Radiance's RGB weights of the irradiance.
    pub fn illuminance(&self, point: DVec3, normal: DVec3) -> Result<f64, Error> {
        Ok(crate::run::lux(self.irradiance(point, normal, 0, 0)?))
    }

    /// Located warnings so far: the scene's (skipped degenerate surfaces)
    /// and the patterns' counted compute errors.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = self.scene.warnings.clone();
        for p in &self.scene.patterns {
            w.extend(p.warnings());
        }
        w
    }
}

fn finish(t: &Tracer, v: DVec3, index: u64) -> Result<DVec3, Error> {
    if let Some(f) = t.take_failure() {
        return Err(Error::Pattern(f));
    }
    if !v.is_finite() {
        return Err(Error::NotFinite { ray: index + 1 });
    }
    Ok(v)
}
