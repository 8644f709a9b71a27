//! What `radtrace` does, as a library call: load the scene files, then
//! stream rays from a reader to a writer in fixed-size chunks (constant
//! memory for any number of sensor points), each chunk traced on all cores.

use crate::scene::{self, Scene};
use crate::shading::PatternFiles;
use crate::trace::{Options, Tracer};
use glam::DVec3;
use rayon::prelude::*;
use std::fmt;
use std::io::{self, BufRead, Write};
use std::path::PathBuf;

/// What to compute for each input ray.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Radiance along the ray (rtrace's default value output).
    Radiance,
    /// Irradiance at the point facing the direction (rtrace -I).
    Irradiance,
    /// Illuminance in lux: 179 (0.265 r + 0.670 g + 0.065 b) of the irradiance.
    Lux,
}

#[derive(Debug, Clone)]
pub struct Config {
    pub files: Vec<PathBuf>,
    pub options: Options,
    pub quantity: Quantity,
    /// Rays per chunk (memory use is proportional to this, not the input).
    pub chunk: usize,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
}

/// A run that failed: bad input (located) or I/O.
#[derive(Debug)]
pub enum RunError {
    Input(String),
    Io(io::Error),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Input(m) => f.write_str(m),
            RunError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for RunError {}

impl From<io::Error> for RunError {
    fn from(e: io::Error) -> Self {
        RunError::Io(e)
    }
}

/// Counts from a finished run.
#[derive(Debug, Default)]
pub struct Stats {
    pub rays: u64,
    /// Located warnings from loading the scene (each once).
    pub warnings: Vec<String>,
}

/// Loads the scene files (in order, `!command`s run) and builds the scene.
pub fn load(files: &[PathBuf], pattern_files: &PatternFiles) -> Result<Scene, RunError> {
    let prims = radscene::parse_files(files).map_err(|e| RunError::Input(e.to_string()))?;
    scene::build(&prims, pattern_files).map_err(|e| RunError::Input(e.to_string()))
}

/// Loads the scene, then traces every ray read from `input`, one line out
/// per ray.
pub fn run(
    cfg: &Config,
    input: &mut dyn BufRead,
    input_name: &str,
    out: &mut dyn Write,
) -> Result<Stats, RunError> {
    let files = PatternFiles::from_env();
    let mut scene = load(&cfg.files, &files)?;
    scene.set_relays(cfg.options.dr);
    let mut stats = trace_stream(&scene, cfg, input, input_name, out)?;
    let mut w = scene.warnings.clone();
    w.append(&mut stats.warnings);
    stats.warnings = w;
    Ok(stats)
}

/// Traces every ray read from `input` through a loaded scene and writes
/// one line per ray; the warnings returned are the patterns' (compute
/// errors), the scene's own are in [`Scene::warnings`].
pub fn trace_stream(
    scene: &Scene,
    cfg: &Config,
    input: &mut dyn BufRead,
    input_name: &str,
    out: &mut dyn Write,
) -> Result<Stats, RunError> {
    let mut stats = Stats::default();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.threads.unwrap_or(0))
        .build()
        .map_err(|e| RunError::Input(format!("cannot start worker threads: {e}")))?;
    let chunk = cfg.chunk.max(1);
    let mut rays: Vec<(DVec3, DVec3)> = Vec::with_capacity(chunk);
    let mut line = String::new();
    let mut lineno = 0u64;
    let mut text = String::with_capacity(chunk * 40);
    loop {
        rays.clear();
        let mut eof = false;
        while rays.len() < chunk {
            line.clear();
            if input.read_line(&mut line)? == 0 {
                eof = true;
                break;
            }
            lineno += 1;
            if let Some(r) = parse_ray(&line, input_name, lineno)? {
                rays.push(r);
            }
        }
        if !rays.is_empty() {
            let base = stats.rays;
            let results: Vec<Result<DVec3, String>> = pool.install(|| {
                rays.par_iter()
                    .enumerate()
                    .map(|(i, &(o, d))| {
                        trace_one(scene, &cfg.options, cfg.quantity, o, d, base + i as u64)
                    })
                    .collect()
            });
            text.clear();
            for r in results {
                let v = r.map_err(RunError::Input)?;
                write_value(&mut text, v, cfg.quantity);
            }
            out.write_all(text.as_bytes())?;
            stats.rays += rays.len() as u64;
        }
        if eof {
            break;
        }
    }
    out.flush()?;
    for p in &scene.patterns {
        stats.warnings.extend(p.warnings());
    }
    Ok(stats)
}

fn trace_one(
    scene: &Scene,
    opt: &Options,
    q: Quantity,
    org: DVec3,
    dir: DVec3,
    index: u64,
) -> Result<DVec3, String> {
    if dir.length_squared() == 0.0 {
        return Ok(DVec3::ZERO); // rtrace's flush request: a zero value
    }
    let t = Tracer::new(scene, opt);
    let v = match q {
        Quantity::Radiance => t.radiance(org, dir, index),
        Quantity::Irradiance | Quantity::Lux => t.irradiance(org, dir, index),
    };
    if let Some(f) = t.take_failure() {
        return Err(f);
    }
    if !v.is_finite() {
        return Err(format!(
            "ray {}: the computed value is not finite (a scene or pattern value overflowed)",
            index + 1
        ));
    }
    Ok(v)
}

/// Illuminance from irradiance, Radiance's 179 lm/W with its RGB weights.
pub fn lux(v: DVec3) -> f64 {
    179.0 * (0.265 * v.x + 0.670 * v.y + 0.065 * v.z)
}

fn write_value(s: &mut String, v: DVec3, q: Quantity) {
    use std::fmt::Write as _;
    let f = radscene::format_real;
    let _ = match q {
        Quantity::Lux => writeln!(s, "{}", f(lux(v))),
        _ => writeln!(s, "{}\t{}\t{}", f(v.x), f(v.y), f(v.z)),
    };
}

fn parse_ray(line: &str, name: &str, lineno: u64) -> Result<Option<(DVec3, DVec3)>, RunError> {
    let t = line.trim_start();
    if t.is_empty() || t.starts_with('#') {
        return Ok(None);
    }
    let mut vals = [0.0f64; 6];
    let mut n = 0;
    let mut col = 1 + line.len() - t.len();
    let mut rest = t;
    while !rest.is_empty() {
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let word = &rest[..end];
        if n == 6 {
            return Err(RunError::Input(format!(
                "{name}:{lineno}:{col}: expected 6 numbers (x y z dx dy dz), found more: '{word}'"
            )));
        }
        let v = radscene::parse_real(word).ok_or_else(|| {
            RunError::Input(format!(
                "{name}:{lineno}:{col}: expected a number, found '{word}'"
            ))
        })?;
        vals[n] = v;
        n += 1;
        let after = &rest[end..];
        let trimmed = after.trim_start();
        col += end + (after.len() - trimmed.len());
        rest = trimmed;
    }
    if n != 6 {
        return Err(RunError::Input(format!(
            "{name}:{lineno}:1: expected 6 numbers (x y z dx dy dz), found {n}"
        )));
    }
    Ok(Some((
        DVec3::new(vals[0], vals[1], vals[2]),
        DVec3::new(vals[3], vals[4], vals[5]),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_lines_are_checked_with_locations() {
        assert!(parse_ray("  \n", "in", 1).unwrap().is_none());
        let (o, d) = parse_ray("1 2 3 0 0 1\n", "in", 1).unwrap().unwrap();
        assert_eq!((o, d), (DVec3::new(1., 2., 3.), DVec3::Z));
        assert_eq!(
            parse_ray("1 2 x 0 0 1", "in", 4).unwrap_err().to_string(),
            "in:4:5: expected a number, found 'x'"
        );
        assert_eq!(
            parse_ray("1 2 3", "in", 2).unwrap_err().to_string(),
            "in:2:1: expected 6 numbers (x y z dx dy dz), found 3"
        );
        assert_eq!(
            parse_ray("1 2 3 4 5 6 7", "in", 2).unwrap_err().to_string(),
            "in:2:13: expected 6 numbers (x y z dx dy dz), found more: '7'"
        );
    }

    #[test]
    fn lux_uses_radiance_weights() {
        assert!((lux(DVec3::ONE) - 179.0).abs() < 1e-9);
    }
}
