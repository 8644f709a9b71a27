use clap::Parser;
use cliutil::{input_error, usage_error, Failure};
use ies2lum::convert::{convert, LampNote, Options, OutUnits};
use ies2lum::lamps::LampTable;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Convert IES LM-63 photometry to a Radiance luminaire, as ies2rad does.
///
/// Writes ROOT.rad (the scene description: a brightdata distribution over
/// Radiance's source.cal, a light, and the emitting surface centred on the
/// origin, aimed down -Z, the 0-degree photometric plane along +X), ROOT.dat
/// (the candela table in Radiance watts per steradian, candela / 179), and
/// ROOT%.dat for tilt data (over tilt.cal). ROOT is -o, else the input's
/// name without its extension. Reads LM-63-1986 to -2019; type A
/// photometry is refused, as by ies2rad. The output renders in real
/// Radiance and in radtrace with Radiance's source.cal and tilt.cal on
/// RAYPATH.
///
/// --json writes no files: it prints the totals a designer checks against a
/// data sheet: lumens integrated from the candela table (below and above
/// the horizontal), rated lamp lumens and efficiency, peak candela, beam
/// (50 %) and field (10 %) angles in the principal planes, the LM-63
/// edition, symmetry and opening.
#[derive(Parser, Debug)]
#[command(
    name = "ies2lum",
    version,
    after_help = "EXAMPLES:
  ies2lum -t default downlight.ies            # downlight.rad, downlight.dat
  ies2lum -dm/1000 -o lum/spot spot.ies       # millimetre scene: lum/spot.rad
  ies2lum -m 0.8 -c 1 0.9 0.8 -s panel.ies | oconv - room.rad > room.oct
  ies2lum --json downlight.ies | jq .lumens
  ies2lum --json catalogue/*.ies > totals.jsonl   # one JSON object a line
  ies2lum --list                              # the luminaire library
  ies2lum --define globe-60w >> room.mog      # then: instance lum.globe-60w ...
  ies2lum --fixture spot-narrow -o spot       # spot.rad, lum.spot-narrow.dat"
)]
struct Args {
    /// IES LM-63 files, each converted to its own ROOT (its name without
    /// the extension); `-` or none reads standard input (then -o is needed).
    files: Vec<PathBuf>,
    /// Root name of the output files (ROOT.rad, ROOT.dat, ROOT%.dat).
    #[arg(short = 'o', value_name = "ROOT")]
    output: Option<String>,
    /// Write the scene description to standard output instead of ROOT.rad
    /// (the data files are still written).
    #[arg(short = 's')]
    stdout: bool,
    /// Multiply the output by M (lamp lumen depreciation, dimming, ...).
    #[arg(short = 'm', value_name = "M", default_value_t = 1.0)]
    multiplier: f64,
    /// Colour of the light, RGB (default 1 1 1).
    #[arg(short = 'c', num_args = 3, value_names = ["R", "G", "B"], allow_negative_numbers = true)]
    colour: Option<Vec<f64>>,
    /// Lamp type, looked up in the lamp table (`default`: the -c colour).
    /// Without -t the file's [LAMP] and [LAMPCAT] keywords are looked up,
    /// as ies2rad does; the colour then carries the lamp's depreciation.
    #[arg(short = 't', value_name = "LAMP")]
    lamp: Option<String>,
    /// Lamp table in the layout of Radiance's lamp.tab, found along
    /// RAYPATH unless it names a directory.
    #[arg(short = 'f', value_name = "FILE", default_value = "lamp.tab")]
    lamp_table: String,
    /// Output length unit: m, c, i or f (metres, centimetres, inches, feet),
    /// optionally /N for units of 1/N: -dm/1000 is millimetres.
    #[arg(short = 'd', value_name = "UNITS", default_value = "m")]
    units: String,
    /// Model the luminaire as an illum sphere of radius R (output units)
    /// around it, for a visible fixture model placed inside.
    #[arg(short = 'i', value_name = "R")]
    illum: Option<f64>,
    /// Print the photometric totals as JSON; write no files.
    #[arg(long)]
    json: bool,
    /// Treat warnings (missing keywords, replaced shapes) as errors.
    #[arg(long)]
    strict: bool,
    /// List the luminaire library: name, kind, lumens, description.
    #[arg(long, conflicts_with_all = ["files", "json", "fixture", "define", "eagle"])]
    list: bool,
    /// Write library fixture NAME (at its origin, shining down) as
    /// ROOT.rad with its data files, instead of converting a FILE.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["files", "json", "define", "eagle"])]
    fixture: Option<String>,
    /// Print the MOG `define lum.NAME` block that places fixture NAME in a
    /// model (then `instance lum.NAME m00 ... m23`).
    #[arg(long, value_name = "NAME", conflicts_with_all = ["files", "json", "eagle"])]
    define: Option<String>,
    /// Print the EAGLE `SUBMODEL lum.NAME` block of fixture NAME.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["files", "json"])]
    eagle: Option<String>,
    /// The luminaire library folder (holding index.toml).
    #[arg(long, value_name = "DIR")]
    library: Option<PathBuf>,
}

const PROG: &str = "ies2lum";

fn main() -> std::process::ExitCode {
    let args: Args = cliutil::parse_args();
    cliutil::run(PROG, || run(&args))
}

fn write_file(path: &Path, text: &str) -> Result<(), Failure> {
    let mut out = cliutil::Output::create(Some(path))?;
    out.write_all(text.as_bytes())?;
    out.finish()
}

/// The lamp table, as ies2rad finds it: along RAYPATH (Radiance's default
/// `.:/usr/local/lib/ray` when unset) unless the name holds a `/`.
fn lamp_table(name: &str) -> Result<Option<LampTable>, Failure> {
    let path = if name.contains('/') {
        Some(PathBuf::from(name))
    } else {
        let rp = std::env::var("RAYPATH").unwrap_or_else(|_| ".:/usr/local/lib/ray".into());
        rp.split(':')
            .map(|d| Path::new(if d.is_empty() { "." } else { d }).join(name))
            .find(|p| p.is_file())
    };
    let Some(path) = path.filter(|p| p.is_file()) else {
        return Ok(None);
    };
    let text = std::fs::read(&path)
        .map_err(|e| input_error(format!("{}: cannot open: {e}", path.display())))?;
    let text: String = text.iter().map(|&b| b as char).collect();
    LampTable::parse(&text, &path.display().to_string())
        .map(Some)
        .map_err(|e| input_error(e.to_string()))
}

/// The light's colour and what the header says about it, by ies2rad's rules.
fn choose_lamp(
    a: &Args,
    p: &lm63::Photometry,
    colour: [f64; 3],
    warnings: &mut cliutil::Warnings,
) -> Result<([f64; 3], LampNote), Failure> {
    if a.lamp.as_deref() == Some("default") {
        return Ok((colour, LampNote::Chosen));
    }
    let Some(table) = lamp_table(&a.lamp_table)? else {
        warnings.warn(
            "no-lamp-data",
            &format!(
                "{}: no lamp data (not found along RAYPATH): used the default colour",
                a.lamp_table
            ),
        )?;
        return Ok((colour, LampNote::Chosen));
    };
    match &a.lamp {
        Some(t) => match table.lookup(t) {
            Some(l) => Ok((l.rgb, LampNote::Chosen)),
            None => {
                warnings.warn(
                    "unknown-lamp",
                    &format!("-t {t}: unknown lamp type: used the default colour"),
                )?;
                Ok((colour, LampNote::Chosen))
            }
        },
        None => match table.for_photometry(p) {
            Some(l) => Ok((l.rgb, LampNote::FromLabel(l))),
            None => Ok((colour, LampNote::Unknown)),
        },
    }
}

/// The library commands: --list, --define, --eagle, --fixture.
fn library(a: &Args) -> Result<bool, Failure> {
    if !a.list && a.fixture.is_none() && a.define.is_none() && a.eagle.is_none() {
        return Ok(false);
    }
    let dir = a
        .library
        .clone()
        .unwrap_or_else(ies2lum::library::bundled_dir);
    let lib = ies2lum::library::Library::open(&dir).map_err(|e| input_error(e.to_string()))?;
    let fail = |e: ies2lum::library::LibError| input_error(e.to_string());
    let mut out = cliutil::Output::create(None)?;
    if a.list {
        for e in lib.entries() {
            let kind = match e.kind {
                ies2lum::library::Kind::Globe { .. } => "globe",
                ies2lum::library::Kind::Ies { .. } => "ies",
            };
            writeln!(
                out,
                "lum.{:<20} {kind:<5} {:>6} lm  {}",
                e.name, e.lumens, e.description
            )?;
        }
    } else if let Some(n) = &a.define {
        out.write_all(lib.mog_define(n).map_err(fail)?.as_bytes())?;
    } else if let Some(n) = &a.eagle {
        out.write_all(lib.eagle_submodel(n).map_err(fail)?.as_bytes())?;
    } else if let Some(n) = &a.fixture {
        let fx = lib.fixture(n).map_err(fail)?;
        let root = a
            .output
            .clone()
            .unwrap_or_else(|| n.trim_start_matches("lum.").to_string());
        let dir = Path::new(&root)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        for (f, text) in &fx.data_files {
            write_file(&dir.join(f), text)?;
        }
        let rad = format!("{}\n{}", cliutil::provenance_line(PROG), fx.rad);
        if a.stdout {
            out.write_all(rad.as_bytes())?;
        } else {
            write_file(Path::new(&format!("{root}.rad")), &rad)?;
        }
    }
    out.finish()?;
    Ok(true)
}

fn run(a: &Args) -> Result<(), Failure> {
    if library(a)? {
        return Ok(());
    }
    if !(a.multiplier.is_finite() && a.multiplier > 0.0) {
        return Err(usage_error(format!(
            "-m {}: expected a positive multiplier",
            a.multiplier
        )));
    }
    let units = OutUnits::parse(&a.units).ok_or_else(|| {
        usage_error(format!(
            "-d {}: expected m, c, i or f, optionally followed by /N (e.g. m/1000)",
            a.units
        ))
    })?;
    let colour = match &a.colour {
        Some(c) if c.iter().all(|v| v.is_finite() && *v >= 0.0) => [c[0], c[1], c[2]],
        Some(c) => {
            return Err(usage_error(format!(
                "-c {} {} {}: expected three colour values of 0 or more",
                c[0], c[1], c[2]
            )))
        }
        None => [1.0, 1.0, 1.0],
    };
    if a.files.len() > 1 && (a.output.is_some() || a.stdout) {
        return Err(usage_error(
            "-o and -s take a single input file: expected one FILE, or no -o and -s",
        ));
    }
    if a.files.is_empty() {
        return convert_one(a, None, &units, colour);
    }
    for f in &a.files {
        convert_one(a, Some(f), &units, colour)?;
    }
    Ok(())
}

/// Converts (or reports on) one input file.
fn convert_one(
    a: &Args,
    file: Option<&Path>,
    units: &OutUnits,
    colour: [f64; 3],
) -> Result<(), Failure> {
    let name = cliutil::input_name(file);
    let mut bytes = Vec::new();
    match file {
        Some(p) if p.as_os_str() != "-" => {
            bytes =
                std::fs::read(p).map_err(|e| input_error(format!("{name}: cannot open: {e}")))?
        }
        _ => {
            std::io::stdin().read_to_end(&mut bytes)?;
        }
    }
    let mut p = lm63::Photometry::parse(&bytes, &name).map_err(|e| input_error(e.to_string()))?;
    let mut warnings = cliutil::Warnings::new(PROG, a.strict);
    for w in &p.warnings {
        warnings.warn(
            &format!("{:?}", std::mem::discriminant(&w.kind)),
            &w.to_string(),
        )?;
    }
    let dir = match file {
        Some(f) if f.as_os_str() != "-" => f.parent().map(Path::to_path_buf).unwrap_or_default(),
        _ => PathBuf::new(),
    };
    let mut tilt_name = None;
    if let lm63::Tilt::File { name: tf, .. } = p.tilt.clone() {
        let path = dir.join(&tf);
        let tb = std::fs::read(&path).map_err(|e| {
            input_error(format!(
                "{}: TILT={tf}: cannot open '{}': {e}",
                p.tilt_loc,
                path.display()
            ))
        })?;
        p.resolve_tilt(&tb, &path.display().to_string())
            .map_err(|e| input_error(e.to_string()))?;
        tilt_name = Some(
            Path::new(&tf)
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned(),
        );
    }
    if a.json {
        let mut out = cliutil::Output::create(None)?;
        writeln!(out, "{}", ies2lum::report::json(&name, &p, a.multiplier))?;
        warnings.summarize();
        return out.finish();
    }
    let root = match (&a.output, file) {
        (Some(o), _) => o.clone(),
        (None, Some(f)) if f.as_os_str() != "-" => f
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned(),
        _ => {
            return Err(usage_error(
                "reading standard input: expected -o ROOT to name the output files",
            ))
        }
    };
    // a tilt file's data goes beside the other outputs, named after it
    let tilt_name = tilt_name.map(|t| match root.rfind('/') {
        Some(i) => format!("{}/{t}", &root[..i]),
        None => t,
    });
    let (colour, lamp) = choose_lamp(a, &p, colour, &mut warnings)?;
    let opts = Options {
        multiplier: a.multiplier,
        colour,
        lamp,
        units: units.clone(),
        name: root.clone(),
        tilt_name,
        illum_radius: a.illum,
    };
    let lum = convert(&p, &opts).map_err(|e| input_error(e.to_string()))?;
    for w in &lum.warnings {
        warnings.warn(w, &format!("{name}: {w}"))?;
    }
    let rad = format!("{}\n{}", cliutil::provenance_line(PROG), lum.rad);
    write_file(Path::new(&format!("{root}.dat")), &lum.dat)?;
    if let Some((troot, tdat)) = &lum.tilt {
        write_file(Path::new(&format!("{troot}%.dat")), tdat)?;
    }
    if a.stdout {
        let mut out = cliutil::Output::create(None)?;
        out.write_all(rad.as_bytes())?;
        out.finish()?;
    } else {
        write_file(Path::new(&format!("{root}.rad")), &rad)?;
    }
    warnings.summarize();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Args::command().debug_assert();
    }
}
