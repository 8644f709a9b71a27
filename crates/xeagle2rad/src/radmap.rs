//! rad's mapping from QUALITY, DETAIL, VARIABILITY, PENUMBRAS, INDIRECT,
//! ZONE and EXPOSURE to rendering options (Radiance's `src/util/rad.c`,
//! `lowqopts` / `medqopts` / `hiqopts`, `pfiltopts`, `ambval`).
//!
//! The bundled renderer takes its settings from this same mapping, so a
//! project renders with the options real `rad` would give rpict. The
//! constants are those of the `rad` that pyradiance 1.3.1 ships (newer than
//! the 2021 source: `-dt .07 -dc .7` at medium quality, `-lw 5e-6` at high);
//! a test compares every combination against `rad -n`.

use crate::options::{Level, ZoneKind};

/// What the mapping needs to know of a project.
#[derive(Debug, Clone, PartialEq)]
pub struct RadInput {
    /// QUALITY.
    pub quality: Level,
    /// DETAIL.
    pub detail: Level,
    /// VARIABILITY.
    pub variability: Level,
    /// PENUMBRAS.
    pub penumbras: bool,
    /// INDIRECT.
    pub indirect: u32,
    /// ZONE's kind.
    pub zone: ZoneKind,
    /// ZONE's box, min and max.
    pub zone_box: ([f64; 3], [f64; 3]),
    /// The octree's cube size: what `getbbox` gives as the scene's largest
    /// extent (rad's `getoctcube` before an octree exists).
    pub cube_size: f64,
    /// EXPOSURE, when the `.rif` sets it.
    pub exposure: Option<f64>,
    /// AMBFILE, when the `.rif` sets it.
    pub ambfile: Option<String>,
    /// XRES, YRES of RESOLUTION.
    pub resolution: (u32, u32),
}

/// The options rad would run rpict and pfilt with.
#[derive(Debug, Clone, PartialEq)]
pub struct RadSettings {
    /// Rendering options common to rtrace and rpict, in rad's order
    /// (`-dp .. -lw ..`), as (option, arguments).
    pub render: Vec<(String, Vec<String>)>,
    /// rpict's own options (`-ps`, `-pt`).
    pub picture: Vec<(String, Vec<String>)>,
    /// The oversampling factor: rpict renders `mult` times the resolution
    /// and pfilt reduces it (1, 2 or 3 for low, medium, high quality).
    pub mult: u32,
    /// pfilt's options, without the `-x /mult -y /mult` reduction.
    pub pfilt: Vec<(String, Vec<String>)>,
}

impl RadSettings {
    /// The rendering options as one command-line string.
    pub fn render_string(&self) -> String {
        join(&self.render)
    }
    /// rpict's own options as one string.
    pub fn picture_string(&self) -> String {
        join(&self.picture)
    }
    /// The value of a rendering option's first argument, if set.
    pub fn get(&self, opt: &str) -> Option<&str> {
        self.render
            .iter()
            .chain(self.picture.iter())
            .rev()
            .find(|(o, _)| o == opt)
            .and_then(|(_, a)| a.first().map(String::as_str))
    }
}

fn join(opts: &[(String, Vec<String>)]) -> String {
    let mut s = String::new();
    for (o, args) in opts {
        if !s.is_empty() {
            s.push(' ');
        }
        s.push_str(o);
        for a in args {
            s.push(' ');
            s.push_str(a);
        }
    }
    s
}

/// C's `printf("%.2g", x)`, which rad uses for `-ms` and `-av`.
pub fn c_g2(x: f64) -> String {
    c_g(x, 2)
}

/// C's `%.{p}g`.
pub fn c_g(x: f64, p: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let p = p.max(1);
    // The exponent after rounding to p significant digits, as %e gives it.
    let e_form = format!("{:.*e}", p - 1, x);
    let (mant, exp) = e_form.split_once('e').unwrap_or((&e_form, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if exp < -4 || exp >= p as i32 {
        let mant = strip_zeros(mant);
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", exp.abs())
    } else {
        let decimals = (p as i32 - 1 - exp).max(0) as usize;
        strip_zeros(&format!("{:.*}", decimals, x)).to_string()
    }
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

fn opt(o: &str, args: &[&str]) -> (String, Vec<String>) {
    (o.to_string(), args.iter().map(|a| a.to_string()).collect())
}

fn opts(words: &str) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for w in words.split_whitespace() {
        if w.starts_with('-')
            && w.len() > 1
            && !w[1..].starts_with(|c: char| c.is_ascii_digit() || c == '.')
        {
            out.push((w.to_string(), Vec::new()));
        } else if let Some(last) = out.last_mut() {
            last.1.push(w.to_string());
        }
    }
    out
}

/// rad's `ambval`: the ambient value from EXPOSURE, else from the zone.
pub fn ambient_value(exposure: Option<f64>, zone: ZoneKind) -> f64 {
    match exposure {
        Some(e) => 0.18 / e,
        None => match zone {
            ZoneKind::Exterior => 10.0,
            ZoneKind::Interior => 0.01,
        },
    }
}

/// The options `rad` derives for a project.
pub fn settings(inp: &RadInput) -> RadSettings {
    let (lo, hi) = inp.zone_box;
    let siz = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let sum = siz[0] + siz[1] + siz[2];
    let asz = sum / 3.0;
    let di = inp.detail as usize;
    let vi = inp.variability as usize;
    let pen = inp.penumbras;
    let mut render = Vec::new();
    let mut picture = Vec::new();
    let av = c_g2(ambient_value(inp.exposure, inp.zone));
    let ambfile = |render: &mut Vec<(String, Vec<String>)>| {
        if let Some(af) = &inp.ambfile {
            render.push(opt("-af", &[af]));
        }
    };
    match inp.quality {
        Level::Low => {
            let d = inp.cube_size * 3.0 / sum;
            picture.push(opt("-ps", &[["16", "8", "4"][di]]));
            render.push(opt("-dp", &[["64", "128", "256"][di]]));
            render.push(opt(
                "-ar",
                &[&(([8.0, 16.0, 32.0][di] * d) as i64).to_string()],
            ));
            picture.push(opt("-pt", &[".16"]));
            render.push(opt("-ds", &[if pen { ".4" } else { "0" }]));
            render.extend(opts("-dt .1 -dc .5 -dr 0 -ss 0 -st .5"));
            ambfile(&mut render);
            render.extend(opts(
                ["-aa .3 -ad 256", "-aa .25 -ad 512", "-aa .2 -ad 1024"][vi],
            ));
            render.push(opt("-as", &["0"]));
            render.push(opt("-av", &[&av, &av, &av]));
            render.extend(opts("-lr 6 -lw .001"));
        }
        Level::Medium => {
            let d = inp.cube_size / asz;
            picture.push(opt(
                "-ps",
                &[if pen {
                    ["4", "3", "2"][di]
                } else {
                    ["8", "6", "4"][di]
                }],
            ));
            render.push(opt("-dp", &[["256", "512", "1024"][di]]));
            render.push(opt(
                "-ar",
                &[&(([16.0, 32.0, 64.0][di] * d) as i64).to_string()],
            ));
            render.push(opt("-ms", &[&c_g2(asz / [20.0, 40.0, 80.0][di])]));
            picture.push(opt("-pt", &[".08"]));
            render.extend(opts(if pen { "-ds .2 -dj .9" } else { "-ds .3" }));
            render.extend(opts("-dt .07 -dc .7 -dr 1 -ss 1 -st .1"));
            if inp.indirect > 0 {
                render.push(opt("-ab", &[&inp.indirect.to_string()]));
            }
            ambfile(&mut render);
            render.extend(opts(
                [
                    "-aa .2 -ad 329 -as 42",
                    "-aa .15 -ad 800 -as 128",
                    "-aa .1 -ad 1536 -as 392",
                ][vi],
            ));
            render.push(opt("-av", &[&av, &av, &av]));
            render.extend(opts("-lr 8 -lw 1e-4"));
        }
        Level::High => {
            let d = inp.cube_size / asz;
            picture.push(opt("-ps", &[if pen { "1" } else { ["8", "5", "3"][di] }]));
            render.push(opt("-dp", &[["1024", "2048", "4096"][di]]));
            render.push(opt(
                "-ar",
                &[&(([32.0, 64.0, 128.0][di] * d) as i64).to_string()],
            ));
            render.push(opt("-ms", &[&c_g2(asz / [40.0, 80.0, 160.0][di])]));
            picture.push(opt("-pt", &[".04"]));
            render.extend(opts(if pen { "-ds .1 -dj .9" } else { "-ds .2" }));
            render.extend(opts("-dt .04 -dc .9 -dr 3 -ss 16 -st .01"));
            render.push(opt("-ab", &[&(inp.indirect + 1).to_string()]));
            ambfile(&mut render);
            render.extend(opts(
                [
                    "-aa .125 -ad 512 -as 64",
                    "-aa .1 -ad 1536 -as 768",
                    "-aa .075 -ad 4096 -as 2048",
                ][vi],
            ));
            render.push(opt("-av", &[&av, &av, &av]));
            render.extend(opts("-lr 12 -lw 5e-6"));
        }
    }
    let mult = match inp.quality {
        Level::Low => 1,
        Level::Medium => 2,
        Level::High => 3,
    };
    let mut pfilt = Vec::new();
    if let Some(e) = inp.exposure {
        pfilt.push(opt("-1", &[]));
        pfilt.push(opt("-e", &[&crate::options::num(e)]));
    }
    match inp.quality {
        Level::Low => {}
        Level::Medium => pfilt.push(opt("-r", &[".6"])),
        Level::High => pfilt.push(opt("-m", &[".25"])),
    }
    RadSettings {
        render,
        picture,
        mult,
        pfilt,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_g_matches_printf() {
        for (x, s) in [
            (0.0791666, "0.079"),
            (0.18, "0.18"),
            (10.0, "10"),
            (0.0395833, "0.04"),
            (0.01, "0.01"),
            (15.8, "16"),
            (791.6, "7.9e+02"),
            (0.000012, "1.2e-05"),
            (0.0001, "0.0001"),
            (99.6, "1e+02"),
            (-0.5, "-0.5"),
        ] {
            assert_eq!(c_g2(x), s, "{x}");
        }
    }

    #[test]
    fn medium_matches_the_thesis_reception_setting() {
        let s = settings(&RadInput {
            quality: Level::Medium,
            detail: Level::Medium,
            variability: Level::Low,
            penumbras: false,
            indirect: 1,
            zone: ZoneKind::Interior,
            zone_box: ([0.0, 0.0, 0.0], [4.0, 3.0, 2.5]),
            cube_size: 4.0,
            exposure: Some(1.0),
            ambfile: Some("t.amb".into()),
            resolution: (192, 144),
        });
        assert_eq!(
            s.render_string(),
            "-dp 512 -ar 40 -ms 0.079 -ds .3 -dt .07 -dc .7 -dr 1 -ss 1 -st .1 -ab 1 -af t.amb -aa .2 -ad 329 -as 42 -av 0.18 0.18 0.18 -lr 8 -lw 1e-4"
        );
        assert_eq!(s.picture_string(), "-ps 6 -pt .08");
        assert_eq!(s.mult, 2);
        assert_eq!(s.get("-ab"), Some("1"));
    }
}
