//! radtrace: irradiance and radiance from Radiance scene files, like
//! `rtrace -h` without the octree step.

use clap::Parser;
use cliutil::{Failure, Output, Warnings};
use radtrace::run::{Config, Quantity};
use radtrace::trace::Options;
use radtrace::Error;
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

/// Trace rays into Radiance scene files and print one value per ray.
///
/// Reads rays as lines of `x y z dx dy dz` on standard input (or from
/// `-i FILE`) and writes one line per ray: radiance `r g b` along the ray, or
/// with -I the irradiance `r g b` at the point on a surface facing the
/// direction, or with --lux the illuminance 179 (0.265 r + 0.670 g + 0.065 b).
/// The scene files are read in order, `!command` lines run as Radiance runs
/// them; no octree is needed. Options are spelt as rtrace's (-ab, -ad, -lw,
/// -lr, -av, -ds, -dj, -dr, -st, -I, -h), so `rtrace -h -I -ab 2 scene.oct` becomes
/// `radtrace -I -ab 2 scene.rad`. Diffuse interreflection is sampled without
/// an irradiance cache, so -aa, -ar and -as are accepted and have no effect.
#[derive(Parser, Debug)]
#[command(name = "radtrace", version, after_help = EXAMPLES)]
struct Args {
    /// Scene files (.rad), read in order.
    #[arg(required = true, value_name = "FILE.rad")]
    files: Vec<PathBuf>,
    /// Compute irradiance at each point facing its direction (rtrace -I).
    #[arg(long = "I", short = 'I')]
    irradiance: bool,
    /// Print illuminance in lux (implies -I).
    #[arg(long)]
    lux: bool,
    /// Ambient bounces.
    #[arg(long = "ab", default_value_t = 0, value_name = "N")]
    ab: u32,
    /// Ambient divisions (hemisphere samples at the first bounce).
    #[arg(long = "ad", default_value_t = 1024, value_name = "N")]
    ad: u32,
    /// Ambient super-samples (accepted for rtrace compatibility; no effect).
    #[arg(long = "as", value_name = "N")]
    as_: Option<u32>,
    /// Ambient accuracy (accepted for rtrace compatibility; no cache here).
    #[arg(long = "aa", value_name = "X")]
    aa: Option<f64>,
    /// Ambient resolution (accepted for rtrace compatibility; no effect).
    #[arg(long = "ar", value_name = "N")]
    ar: Option<u32>,
    /// Ambient value used below the last bounce.
    #[arg(long = "av", num_args = 3, value_names = ["R", "G", "B"], allow_negative_numbers = true)]
    av: Option<Vec<f64>>,
    /// Ray weight below which Russian roulette decides whether to go on.
    #[arg(long = "lw", default_value_t = 2e-3, value_name = "W")]
    lw: f64,
    /// Maximum reflections (negative: Russian roulette too, limit |N|).
    #[arg(long = "lr", default_value_t = -10, value_name = "N", allow_negative_numbers = true)]
    lr: i32,
    /// Source subdivision: sample area sources so each sample is at most this size/distance.
    #[arg(long = "ds", default_value_t = 0.2, value_name = "X")]
    ds: f64,
    /// Source jitter: 0 aims at distant sources' centres as rtrace does; 1
    /// samples their whole disc (soft sun shadows).
    #[arg(long = "dj", default_value_t = 0.0, value_name = "X")]
    dj: f64,
    /// Specular threshold: rough specular below this is folded into the diffuse sampling.
    #[arg(long = "st", default_value_t = 0.15, value_name = "X")]
    st: f64,
    /// Mirror relays: light from a source reflected by up to N planar
    /// mirrors counts as direct light (virtual sources); 0: none.
    #[arg(long = "dr", default_value_t = 1, value_name = "N")]
    dr: u32,
    /// Hide light sources from primary rays (rtrace -dv-).
    #[arg(long = "dv-off")]
    dv_off: bool,
    /// Do not aim diffuse samples through windows (plain cosine sampling;
    /// same expected value, more noise for daylit rooms).
    #[arg(long)]
    no_portals: bool,
    /// Random seed (same seed and input: same output, any thread count).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads (default: all cores; rtrace's -n).
    #[arg(long = "n", short = 'n', value_name = "N")]
    threads: Option<usize>,
    /// Read rays from FILE instead of standard input (`-` is stdin).
    #[arg(short = 'i', long = "input", value_name = "FILE")]
    input: Option<PathBuf>,
    /// Write to FILE instead of standard output (atomically).
    #[arg(short = 'o', value_name = "FILE")]
    output: Option<PathBuf>,
    /// Start the output with a `# radtrace ...` line (rtrace +h).
    #[arg(long)]
    header: bool,
    /// No header (the default; rtrace -h, accepted for habit's sake).
    #[arg(long = "h")]
    no_header: bool,
    /// Turn warnings into errors.
    #[arg(long)]
    strict: bool,
}

const EXAMPLES: &str = "EXAMPLES:
  Illuminance at one point 0.85 m up, facing up, one ambient bounce:
    echo '2 2 0.85 0 0 1' | radtrace --lux -ab 1 room.rad

  The same as rtrace's habit (irradiance r g b), a sky from gensky in the file:
    radtrace -h -I -ab 2 -ad 512 room.rad < grid.pts > grid.irr

  A million sensor points in constant memory, four threads:
    radtrace --lux -ab 2 -n 4 -i sensors.pts -o lux.txt site.rad sky.rad";

/// Radiance's option spelling (`-ab 2`, `+h`, `-dv-`) to clap's.
fn rewrite(args: impl Iterator<Item = OsString>) -> Vec<OsString> {
    const LONG: &[&str] = &[
        "ab", "ad", "as", "aa", "ar", "av", "lw", "lr", "ds", "dj", "dr", "st", "I",
    ];
    let mut out = Vec::new();
    let mut after_dashdash = false;
    for a in args {
        let s = a.to_string_lossy().into_owned();
        if after_dashdash {
            out.push(a);
            continue;
        }
        if s == "--" {
            after_dashdash = true;
            out.push(a);
            continue;
        }
        match s.as_str() {
            "+h" => out.push("--header".into()),
            "-h" => out.push("--h".into()),
            "-dv" | "-dv-" => out.push("--dv-off".into()),
            "+dv" | "-dv+" => {}
            "-I+" | "+I" => out.push("--I".into()),
            _ => {
                if let Some(name) = s.strip_prefix('-') {
                    if LONG.contains(&name) {
                        out.push(format!("--{name}").into());
                        continue;
                    }
                }
                out.push(a);
            }
        }
    }
    out
}

fn body(args: Args) -> Result<(), Failure> {
    let mut warnings = Warnings::new("radtrace", args.strict);
    for (flag, given) in [
        ("-aa", args.aa.is_some()),
        ("-ar", args.ar.is_some()),
        ("-as", args.as_.is_some()),
    ] {
        if given {
            warnings.warn(
                "option",
                &format!("option '{flag}' has no effect (no irradiance cache)"),
            )?;
        }
    }
    let av = match args.av.as_deref() {
        Some([r, g, b]) => glam::DVec3::new(*r, *g, *b),
        _ => glam::DVec3::ZERO,
    };
    if args.lw.is_nan() || args.lw < 0.0 || !args.lw.is_finite() {
        return Err(cliutil::usage_error(format!(
            "-lw must be a weight >= 0, found '{}'",
            args.lw
        )));
    }
    let options = Options {
        ab: args.ab,
        ad: args.ad,
        lw: args.lw,
        lr: args.lr,
        av,
        ds: args.ds,
        dj: args.dj,
        st: args.st,
        dv: !args.dv_off,
        seed: args.seed,
        portals: !args.no_portals,
        dr: args.dr,
    };
    let quantity = if args.lux {
        Quantity::Lux
    } else if args.irradiance {
        Quantity::Irradiance
    } else {
        Quantity::Radiance
    };
    let cfg = Config {
        files: args.files.clone(),
        options,
        quantity,
        chunk: 4096,
        threads: args.threads,
    };
    let (name, mut input) = cliutil::open_input(args.input.as_deref())?;
    let mut out = Output::create(args.output.as_deref())?;
    if args.header {
        use std::io::Write;
        writeln!(out, "{}", cliutil::provenance_line("radtrace"))?;
    }
    let renderer = radtrace::run::load(&cfg.files, &cfg.options).map_err(run_failure)?;
    for w in &renderer.scene().warnings {
        warnings.warn("scene", w)?;
    }
    let stats =
        radtrace::run::trace_stream(&renderer, &cfg, &mut input, &name, &mut out, &mut |_| {})
            .map_err(run_failure)?;
    for w in &stats.warnings {
        warnings.warn("pattern", w)?;
    }
    warnings.summarize();
    out.finish()
}

fn run_failure(e: Error) -> Failure {
    match e {
        Error::Io(e) => Failure::from(e),
        e => Failure::Input(e.to_string()),
    }
}

fn main() -> ExitCode {
    let raw: Vec<OsString> = std::env::args_os().collect();
    if raw.len() == 2 && raw[1] == "--generate-man" {
        let _: Args = cliutil::parse_args();
        return ExitCode::SUCCESS;
    }
    let args = Args::parse_from(rewrite(raw.into_iter()));
    cliutil::run("radtrace", || body(args))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Args::command().debug_assert();
    }

    #[test]
    fn radiance_spellings_are_accepted() {
        let argv = [
            "radtrace", "-h", "-I", "-ab", "2", "-ad", "64", "-av", "0.1", "0.1", "0.1", "-lr",
            "-8", "-dr", "0", "+h", "a.rad",
        ];
        let a = Args::parse_from(rewrite(argv.iter().map(OsString::from)));
        assert!(a.irradiance && a.header && a.no_header);
        assert_eq!((a.ab, a.ad, a.lr, a.dr), (2, 64, -8, 0));
        assert_eq!(a.av, Some(vec![0.1, 0.1, 0.1]));
    }
}
