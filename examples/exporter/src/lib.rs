//! What a CAD exporter does with the toolchain as a library: every stage of
//! the thesis's pipeline, chained in memory, with no text and no process.
//!
//! ```text
//!  room()  ──► mog::filter::punch ──► mog::filter::triangulate ──► mog::share::share
//!  (MOG records)     Vec<Located>            Vec<Located>                Vec<Located>
//!                                                                            │
//!  materials() + sky(genrad) + mog2rad::convert ──► Vec<radscene::Primitive> ◄┘
//!                                                              │
//!                   radtrace::Renderer::new ──► irradiance ──► lux at the centre
//! ```
//!
//! The same scene through the programs (`mogpunch | mogtri | mogshare |
//! mog2rad`, `genrad --emit --scene`, `radtrace --lux`) gives the same
//! number to the last bit: the stages are the same functions, and every
//! number written as text reads back to the same f64. `tests/pipeline.rs`
//! checks it.
//!
//! ```
//! let lux = exporter::centre_illuminance(&exporter::Settings::default())?;
//! assert!(lux > 0.0 && lux < 10_000.0, "{lux}");
//! # Ok::<(), exporter::Error>(())
//! ```

#![warn(missing_docs)]

use glam::DVec3;
use mog::{Located, Polygon, Record};
use radscene::write::PrimitiveSink;
use radscene::Primitive;
use std::fmt;

/// What to compute.
#[derive(Debug, Clone)]
pub struct Settings {
    /// The sky: genrad's request (Perth, 4 March, 11:00 by default).
    pub sky: genrad::Request,
    /// The renderer's options (rtrace's -ab, -ad, ...).
    pub render: radtrace::Options,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            sky: genrad::Request::perth(3, 4, 11.0),
            render: radtrace::Options {
                ab: 2,
                ad: 256,
                ..radtrace::Options::default()
            },
        }
    }
}

/// The sensor: the room's centre at desk height (0.85 m), facing up.
pub const SENSOR: ([f64; 3], [f64; 3]) = ([2.0, 2.0, 0.85], [0.0, 0.0, 1.0]);

/// What can fail, by stage.
#[derive(Debug)]
pub enum Error {
    /// A MOG stage (punch, triangulate, share).
    Mog(mog::error::Error),
    /// The conversion to Radiance primitives.
    Convert(mog2rad::Error),
    /// The daylight model.
    Sky(genrad::Error),
    /// Building the scene or rendering it.
    Render(radtrace::Error),
    /// Handing primitives to memory (cannot fail, kept for the sink's type).
    Sink(std::io::Error),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Mog(e) => write!(f, "mog: {e}"),
            Error::Convert(e) => write!(f, "mog2rad: {e}"),
            Error::Sky(e) => write!(f, "genrad: {e}"),
            Error::Render(e) => write!(f, "radtrace: {e}"),
            Error::Sink(e) => write!(f, "scene: {e}"),
        }
    }
}

impl std::error::Error for Error {}

fn p(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn poly(pts: &[DVec3]) -> Record {
    Record::Polygon(Polygon {
        outer: pts.to_vec(),
        holes: Vec::new(),
    })
}

/// The model as a CAD program would hand it over: a 4 x 4 x 3 m room (its
/// surfaces facing in), a 2 x 2 m window cut into the south wall as a hole,
/// and the pane in it. Metres, +z up, +y north.
pub fn room() -> Vec<Record> {
    let window = [
        p(1.0, 0.0, 0.8),
        p(3.0, 0.0, 0.8),
        p(3.0, 0.0, 2.8),
        p(1.0, 0.0, 2.8),
    ];
    vec![
        Record::Units(mog::Units::Metre),
        Record::Material("floor".into()),
        Record::Object("room/floor".into()),
        poly(&[p(0., 0., 0.), p(4., 0., 0.), p(4., 4., 0.), p(0., 4., 0.)]),
        Record::Material("ceiling".into()),
        Record::Object("room/ceiling".into()),
        poly(&[p(0., 0., 3.), p(0., 4., 3.), p(4., 4., 3.), p(4., 0., 3.)]),
        Record::Material("wall".into()),
        Record::Object("room/south".into()),
        Record::Polygon(Polygon {
            outer: vec![p(0., 0., 0.), p(0., 0., 3.), p(4., 0., 3.), p(4., 0., 0.)],
            // Any winding: punch orders the loops.
            holes: vec![window.to_vec()],
        }),
        Record::Object("room/north".into()),
        poly(&[p(0., 4., 0.), p(4., 4., 0.), p(4., 4., 3.), p(0., 4., 3.)]),
        Record::Object("room/west".into()),
        poly(&[p(0., 0., 0.), p(0., 4., 0.), p(0., 4., 3.), p(0., 0., 3.)]),
        Record::Object("room/east".into()),
        poly(&[p(4., 0., 0.), p(4., 0., 3.), p(4., 4., 3.), p(4., 4., 0.)]),
        Record::Material("glass".into()),
        Record::Object("room/window".into()),
        poly(&window),
    ]
}

/// The materials of the room's codes (reflectances 0.2 / 0.6 / 0.8, glass
/// of 88 % transmittance, as the thesis's test room).
pub fn materials() -> Vec<Primitive> {
    vec![
        Primitive::generated("void", "plastic", "floor", &[], &[0.2, 0.2, 0.2, 0.0, 0.0]),
        Primitive::generated("void", "plastic", "wall", &[], &[0.6, 0.6, 0.6, 0.0, 0.0]),
        Primitive::generated(
            "void",
            "plastic",
            "ceiling",
            &[],
            &[0.8, 0.8, 0.8, 0.0, 0.0],
        ),
        Primitive::generated("void", "glass", "glass", &[], &[0.96, 0.96, 0.96]),
    ]
}

/// genrad's sky as primitives, with the glow sources of sky and ground (what
/// `genrad --emit --scene` writes), made from genrad's library in memory.
pub fn sky(req: &genrad::Request) -> Result<Vec<Primitive>, Error> {
    let ev = genrad::evaluate(req).map_err(Error::Sky)?;
    let s = genrad::sky_for(req, &ev).map_err(Error::Sky)?;
    Ok(genrad::sky::primitives(&s, true))
}

/// The MOG stages in memory: punch (holes checked and ordered),
/// triangulate, share (vertex tables). Warnings are refused: the model is
/// clean.
pub fn mog_stages(records: Vec<Record>) -> Result<Vec<Located>, Error> {
    let mut refuse = |_: &mog::error::Warning| Err(());
    let mut punched: Vec<Located> = Vec::new();
    mog::filter::punch(
        mog::stream::located("room", records),
        &mut punched,
        false,
        &mut refuse,
    )
    .map_err(Error::Mog)?;
    let mut triangles: Vec<Located> = Vec::new();
    mog::filter::triangulate(
        mog::stream::from_records(punched),
        &mut triangles,
        &mut refuse,
    )
    .map_err(Error::Mog)?;
    let mut shared: Vec<Located> = Vec::new();
    mog::share::share(
        mog::stream::from_records(triangles),
        &mut shared,
        &mog::share::ShareOptions::default(),
    )
    .map_err(Error::Mog)?;
    Ok(shared)
}

/// The whole scene in memory, in the order `radtrace materials.rad sky.rad
/// room.rad` reads it.
pub fn scene(settings: &Settings) -> Result<Vec<Primitive>, Error> {
    let mut prims = materials();
    prims.extend(sky(&settings.sky)?);
    let records = mog_stages(room())?;
    let mut refuse = |_: &mog2rad::Warning| Err(());
    let mut sink: Vec<Primitive> = Vec::new();
    mog2rad::convert(
        mog::stream::from_records(records),
        &mut sink,
        &mog2rad::Options::default(),
        None,
        &mut refuse,
    )
    .map_err(Error::Convert)?;
    sink.finish().map_err(Error::Sink)?;
    prims.extend(sink);
    Ok(prims)
}

/// Illuminance (lux, 179 lm/W) at [`SENSOR`], from the bundled renderer.
pub fn centre_illuminance(settings: &Settings) -> Result<f64, Error> {
    let prims = scene(settings)?;
    let r = radtrace::Renderer::new(&prims, settings.render.clone()).map_err(Error::Render)?;
    let (o, d) = SENSOR;
    // Pixel 0, sample 0: the random stream of the first line of radtrace's
    // input.
    let e = r
        .irradiance(DVec3::from_array(o), DVec3::from_array(d), 0, 0)
        .map_err(Error::Render)?;
    Ok(radtrace::run::lux(e))
}
