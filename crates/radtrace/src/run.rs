//! What `radtrace` does, as a library call: load the scene files, then
//! stream rays from a reader to a writer in fixed-size chunks (constant
//! memory for any number of sensor points), each chunk traced on all cores.

use crate::error::Error;
use crate::renderer::{Query, Renderer};
use crate::trace::cache::batch_sizes;
use crate::trace::Options;
use glam::DVec3;
use radscene::Loc;
use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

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

/// A run: which scene, how, and how many rays at a time.
#[derive(Debug, Clone)]
pub struct Config {
    /// Scene files, read in order.
    pub files: Vec<PathBuf>,
    /// The renderer's options.
    pub options: Options,
    /// What each output line holds.
    pub quantity: Quantity,
    /// Rays per chunk (memory use is proportional to this, not the input).
    pub chunk: usize,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
}

/// Counts from a finished run.
#[derive(Debug, Default)]
pub struct Stats {
    /// Rays traced.
    pub rays: u64,
    /// Located warnings from loading the scene (each once).
    pub warnings: Vec<String>,
}

/// How far a run has gone, reported after each ray (from the worker
/// threads, so the callback must be cheap and `Sync`).
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// Rays traced so far.
    pub rays: u64,
    /// Input bytes of the rays traced so far (interpolated within a
    /// chunk); against the input's size, when it is a file, this gives the
    /// fraction done.
    pub bytes: u64,
}

/// Largest batch of rays traced against one state of the irradiance cache.
const MAX_BATCH: usize = 256;

/// Loads the scene files (in order, `!command`s run) and builds the
/// renderer for `options`.
pub fn load(files: &[PathBuf], options: &Options) -> Result<Renderer, Error> {
    Renderer::from_files(files, options.clone())
}

/// Loads the scene, then traces every ray read from `input`, one line out
/// per ray.
pub fn run(
    cfg: &Config,
    input: &mut dyn BufRead,
    input_name: &str,
    out: &mut dyn Write,
) -> Result<Stats, Error> {
    let r = load(&cfg.files, &cfg.options)?;
    let mut stats = trace_stream(&r, cfg, input, input_name, out, &|_| {})?;
    let mut w = r.scene().warnings.clone();
    w.append(&mut stats.warnings);
    stats.warnings = w;
    Ok(stats)
}

/// Traces every ray read from `input` through a built renderer and writes
/// one line per ray, calling `progress` after each ray; the warnings
/// returned are the patterns' (compute errors), the scene's own are in
/// [`crate::scene::Scene::warnings`]. Ray `i` (from 0, in input order) uses
/// random stream `i`, whatever the thread count.
pub fn trace_stream(
    r: &Renderer,
    cfg: &Config,
    input: &mut dyn BufRead,
    input_name: &str,
    out: &mut dyn Write,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Stats, Error> {
    let mut stats = Stats::default();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.threads.unwrap_or(0))
        .build()
        .map_err(|e| Error::Threads(e.to_string()))?;
    let chunk = cfg.chunk.max(1);
    let name: Arc<str> = Arc::from(input_name);
    let mut rays: Vec<(DVec3, DVec3)> = Vec::with_capacity(chunk);
    let mut line = String::new();
    let mut lineno = 0u32;
    let mut bytes = 0u64;
    let done = AtomicU64::new(0);
    let mut text = String::with_capacity(chunk * 40);
    loop {
        rays.clear();
        let chunk_start = bytes;
        let mut eof = false;
        while rays.len() < chunk {
            line.clear();
            let n = input.read_line(&mut line)?;
            if n == 0 {
                eof = true;
                break;
            }
            bytes += n as u64;
            lineno = lineno.saturating_add(1);
            if let Some(ray) = parse_ray(&line, &name, lineno)? {
                rays.push(ray);
            }
        }
        if !rays.is_empty() {
            let base = stats.rays;
            let (n, span) = (rays.len() as f64, (bytes - chunk_start) as f64);
            let irradiance = cfg.quantity != Quantity::Radiance;
            let queries: Vec<Query> = rays
                .iter()
                .enumerate()
                .map(|(i, &(org, dir))| Query {
                    irradiance,
                    org,
                    dir,
                    pixel: base + i as u64,
                    sample: 0,
                })
                .collect();
            // Without a cache, batches only pace the progress line (rays are
            // independent); with it, batches grow from one ray (see
            // cache::batch_sizes), so the first rays' records serve the rest.
            let sizes: Vec<usize> = if r.cache().is_none() || base > 0 {
                let m = if r.cache().is_none() { 128 } else { MAX_BATCH };
                let len = queries.len();
                (0..len).step_by(m).map(|a| m.min(len - a)).collect()
            } else {
                batch_sizes(queries.len(), MAX_BATCH)
            };
            let mut results: Vec<Result<DVec3, Error>> = Vec::with_capacity(queries.len());
            let mut at = 0;
            for size in sizes {
                let batch = &queries[at..at + size];
                at += size;
                let out = pool.install(|| r.trace_batch(batch));
                let k = done.fetch_add(size as u64, Ordering::Relaxed) + size as u64;
                let in_chunk = (k - base) as f64;
                progress(Progress {
                    rays: k,
                    bytes: chunk_start + (span * in_chunk / n) as u64,
                });
                results.extend(out);
            }
            text.clear();
            for v in results {
                write_value(&mut text, v?, cfg.quantity);
            }
            out.write_all(text.as_bytes())?;
            stats.rays += rays.len() as u64;
        }
        if eof {
            break;
        }
    }
    out.flush()?;
    for p in &r.scene().patterns {
        stats.warnings.extend(p.warnings());
    }
    Ok(stats)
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

fn parse_ray(line: &str, name: &Arc<str>, lineno: u32) -> Result<Option<(DVec3, DVec3)>, Error> {
    let t = line.trim_start();
    if t.is_empty() || t.starts_with('#') {
        return Ok(None);
    }
    let bad = |col: usize, message: String| Error::Ray {
        loc: Loc {
            file: name.clone(),
            line: lineno,
            col: u32::try_from(col).unwrap_or(u32::MAX),
        },
        message,
    };
    let mut vals = [0.0f64; 6];
    let mut n = 0;
    let mut col = 1 + line.len() - t.len();
    let mut rest = t;
    while !rest.is_empty() {
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let word = &rest[..end];
        if n == 6 {
            return Err(bad(
                col,
                format!("expected 6 numbers (x y z dx dy dz), found more: '{word}'"),
            ));
        }
        let v = radscene::parse_real(word)
            .ok_or_else(|| bad(col, format!("expected a number, found '{word}'")))?;
        vals[n] = v;
        n += 1;
        let after = &rest[end..];
        let trimmed = after.trim_start();
        col += end + (after.len() - trimmed.len());
        rest = trimmed;
    }
    if n != 6 {
        return Err(bad(
            1,
            format!("expected 6 numbers (x y z dx dy dz), found {n}"),
        ));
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
        let name: Arc<str> = Arc::from("in");
        let name = &name;
        assert!(parse_ray("  \n", name, 1).unwrap().is_none());
        let (o, d) = parse_ray("1 2 3 0 0 1\n", name, 1).unwrap().unwrap();
        assert_eq!((o, d), (DVec3::new(1., 2., 3.), DVec3::Z));
        assert_eq!(
            parse_ray("1 2 x 0 0 1", name, 4).unwrap_err().to_string(),
            "in:4:5: expected a number, found 'x'"
        );
        assert_eq!(
            parse_ray("1 2 3", name, 2).unwrap_err().to_string(),
            "in:2:1: expected 6 numbers (x y z dx dy dz), found 3"
        );
        assert_eq!(
            parse_ray("1 2 3 4 5 6 7", name, 2).unwrap_err().to_string(),
            "in:2:13: expected 6 numbers (x y z dx dy dz), found more: '7'"
        );
    }

    #[test]
    fn lux_uses_radiance_weights() {
        assert!((lux(DVec3::ONE) - 179.0).abs() < 1e-9);
    }
}
