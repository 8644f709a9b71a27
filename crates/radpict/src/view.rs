//! Radiance views: the `-vt -vp -vd -vu -vh -vv -vo -va -vs -vl` options,
//! parsed and written as `rpict` and `rvu` spell them, and the ray through
//! any point of the picture as Radiance's `image.c` computes it (`setview`,
//! `viewray`), for all six lenses. The resolution rule is `normaspect`.
//!
//! Picture coordinates are Radiance's: `x` from 0 at the left edge to 1 at
//! the right, `y` from 0 at the bottom to 1 at the top.

use glam::DVec3;
use std::f64::consts::PI;
use std::fmt;

const FTINY: f64 = 1e-6;

/// The six lenses (`-vt` letter).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lens {
    /// `-vtv`: perspective.
    Perspective,
    /// `-vtl`: parallel (orthographic); `-vh`, `-vv` are sizes in world units.
    Parallel,
    /// `-vta`: angular fisheye (equidistant).
    Angular,
    /// `-vth`: hemispherical fisheye (orthographic projection of the sphere).
    Hemispherical,
    /// `-vts`: planisphere (stereographic).
    Planisphere,
    /// `-vtc`: cylindrical panorama.
    Cylindrical,
}

impl Lens {
    /// The `-vt` letter.
    pub fn letter(self) -> char {
        match self {
            Lens::Perspective => 'v',
            Lens::Parallel => 'l',
            Lens::Angular => 'a',
            Lens::Hemispherical => 'h',
            Lens::Planisphere => 's',
            Lens::Cylindrical => 'c',
        }
    }

    /// The lens of a `-vt` letter.
    pub fn from_letter(c: char) -> Option<Lens> {
        Some(match c {
            'v' => Lens::Perspective,
            'l' => Lens::Parallel,
            'a' => Lens::Angular,
            'h' => Lens::Hemispherical,
            's' => Lens::Planisphere,
            'c' => Lens::Cylindrical,
            _ => return None,
        })
    }
}

/// A view as the options give it (Radiance's `VIEW` before `setview`).
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// `-vt`.
    pub lens: Lens,
    /// `-vp`: view point.
    pub vp: DVec3,
    /// `-vd`: view direction (its length is the focal distance).
    pub vd: DVec3,
    /// `-vu`: view up.
    pub vu: DVec3,
    /// `-vh`: horizontal size, degrees (world units for `-vtl`).
    pub vh: f64,
    /// `-vv`: vertical size.
    pub vv: f64,
    /// `-vo`: fore clipping distance.
    pub vo: f64,
    /// `-va`: aft clipping distance (0: none).
    pub va: f64,
    /// `-vs`: shift, in picture widths.
    pub vs: f64,
    /// `-vl`: lift, in picture heights.
    pub vl: f64,
}

impl Default for View {
    /// Radiance's `STDVIEW`: `-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45`.
    fn default() -> View {
        View {
            lens: Lens::Perspective,
            vp: DVec3::ZERO,
            vd: DVec3::Y,
            vu: DVec3::Z,
            vh: 45.0,
            vv: 45.0,
            vo: 0.0,
            va: 0.0,
            vs: 0.0,
            vl: 0.0,
        }
    }
}

/// What is wrong with view options; `word` is the 0-based index of the
/// offending word in what was parsed (the caller turns it into a column).
#[derive(Debug, Clone, PartialEq)]
pub enum ViewError {
    /// A `-v` option Radiance does not have (`-vx`), or `-vt` with an
    /// unknown lens letter.
    UnknownOption {
        /// Index of the word.
        word: usize,
        /// The word.
        text: String,
    },
    /// An option lacks its numbers or one is not a number.
    BadNumber {
        /// Index of the word that should be a number.
        word: usize,
        /// The option it belongs to.
        option: String,
        /// What was found (empty at the end).
        found: String,
    },
    /// The view cannot be set up (Radiance's `setview` messages).
    Illegal(&'static str),
}

impl fmt::Display for ViewError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ViewError::UnknownOption { text, .. } => write!(
                f,
                "unknown view option '{text}' (expected -vt[vlahsc] -vp -vd -vu -vh -vv -vo -va -vs -vl)"
            ),
            ViewError::BadNumber { option, found, .. } if found.is_empty() => {
                write!(f, "view option '{option}' lacks its numbers")
            }
            ViewError::BadNumber { option, found, .. } => {
                write!(f, "expected a number after '{option}', found '{found}'")
            }
            ViewError::Illegal(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ViewError {}

fn num(s: &str) -> Option<f64> {
    let v: f64 = s.parse().ok()?;
    v.is_finite().then_some(v)
}

impl View {
    /// How many words a view option at `words[i]` takes (itself included),
    /// or `None` if `words[i]` is not a view option.
    pub fn option_len(word: &str) -> Option<usize> {
        let o = word.strip_prefix("-v")?;
        match o {
            "p" | "d" | "u" => Some(4),
            "h" | "v" | "o" | "a" | "s" | "l" => Some(2),
            _ if o.len() == 2 && o.starts_with('t') => Some(1),
            _ => None,
        }
    }

    /// Applies the view options in `words` in order. With `strict`, any word
    /// that is not a view option is an error; without, such words are
    /// skipped, as Radiance's `sscanview` skips them in a header line (so
    /// `rpict -vf v.vf -vh 60` there applies `-vh 60` only). A view option
    /// with bad numbers is an error either way.
    /// Returns how many options were applied.
    pub fn apply(&mut self, words: &[&str], strict: bool) -> Result<usize, ViewError> {
        let mut i = 0;
        let mut n = 0;
        while i < words.len() {
            let w = words[i];
            let Some(len) = View::option_len(w) else {
                if strict {
                    return Err(ViewError::UnknownOption {
                        word: i,
                        text: w.to_string(),
                    });
                }
                i += 1;
                continue;
            };
            let mut vals = [0.0; 3];
            for k in 1..len {
                let found = words.get(i + k).copied().unwrap_or("");
                vals[k - 1] = num(found).ok_or_else(|| ViewError::BadNumber {
                    word: i + k,
                    option: w.to_string(),
                    found: found.to_string(),
                })?;
            }
            let v3 = DVec3::from_array(vals);
            match &w[2..] {
                "p" => self.vp = v3,
                "d" => self.vd = v3,
                "u" => self.vu = v3,
                "h" => self.vh = vals[0],
                "v" => self.vv = vals[0],
                "o" => self.vo = vals[0],
                "a" => self.va = vals[0],
                "s" => self.vs = vals[0],
                "l" => self.vl = vals[0],
                t => {
                    let c = t.chars().nth(1).unwrap_or(' ');
                    self.lens = Lens::from_letter(c).ok_or_else(|| ViewError::UnknownOption {
                        word: i,
                        text: w.to_string(),
                    })?;
                }
            }
            n += 1;
            i += len;
        }
        Ok(n)
    }

    /// Parses a whole option string (`-vtv -vp 1 2 3 ...`), every word a
    /// view option.
    pub fn parse(s: &str) -> Result<View, ViewError> {
        let words: Vec<&str> = s.split_whitespace().collect();
        let mut v = View::default();
        v.apply(&words, true)?;
        Ok(v)
    }

    /// The view options, every one, numbers in shortest round-trip form
    /// (Radiance's `fprintview` order), so `View::parse(v.to_string())`
    /// gives `v` back exactly.
    pub fn options(&self) -> String {
        let g = |x: f64| format!("{}", x + 0.0);
        let v3 = |v: DVec3| format!("{} {} {}", g(v.x), g(v.y), g(v.z));
        format!(
            "-vt{} -vp {} -vd {} -vu {} -vh {} -vv {} -vo {} -va {} -vs {} -vl {}",
            self.lens.letter(),
            v3(self.vp),
            v3(self.vd),
            v3(self.vu),
            g(self.vh),
            g(self.vv),
            g(self.vo),
            g(self.va),
            g(self.vs),
            g(self.vl)
        )
    }

    /// Checks the view and computes its picture vectors (Radiance's
    /// `setview`), with the same messages.
    pub fn setup(&self) -> Result<Camera, ViewError> {
        let il = ViewError::Illegal;
        if self.vo < -FTINY || self.va < -FTINY || (self.va > FTINY && self.va <= self.vo) {
            return Err(il("illegal fore/aft clipping plane"));
        }
        let vdist = self.vd.length();
        if vdist == 0.0 || !vdist.is_finite() {
            return Err(il("zero view direction"));
        }
        if vdist <= FTINY {
            return Err(il("illegal view distance"));
        }
        let vdir = self.vd / vdist;
        let vup = self.vu.normalize_or_zero();
        if vup == DVec3::ZERO {
            return Err(il("zero view up vector"));
        }
        let h = vdir.cross(vup);
        if h.length() == 0.0 {
            return Err(il("view up parallel to view direction"));
        }
        let mut hvec = h.normalize();
        let mut vvec = hvec.cross(vdir);
        let (ih, iv) = ("illegal horizontal view size", "illegal vertical view size");
        if self.vh <= FTINY {
            return Err(il(ih));
        }
        if self.vv <= FTINY {
            return Err(il(iv));
        }
        let half = |a: f64| a * (PI / 180.0 / 2.0);
        let (hn2, vn2) = match self.lens {
            Lens::Parallel => (self.vh, self.vv),
            Lens::Perspective => {
                if self.vh >= 180.0 - FTINY {
                    return Err(il(ih));
                }
                if self.vv >= 180.0 - FTINY {
                    return Err(il(iv));
                }
                (2.0 * half(self.vh).tan(), 2.0 * half(self.vv).tan())
            }
            Lens::Cylindrical => {
                if self.vh > 360.0 + FTINY {
                    return Err(il(ih));
                }
                if self.vv >= 180.0 - FTINY {
                    return Err(il(iv));
                }
                (self.vh * (PI / 180.0), 2.0 * half(self.vv).tan())
            }
            Lens::Angular => {
                if self.vh > 360.0 + FTINY {
                    return Err(il(ih));
                }
                if self.vv > 360.0 + FTINY {
                    return Err(il(iv));
                }
                (self.vh * (PI / 180.0), self.vv * (PI / 180.0))
            }
            Lens::Hemispherical => {
                if self.vh > 180.0 + FTINY {
                    return Err(il(ih));
                }
                if self.vv > 180.0 + FTINY {
                    return Err(il(iv));
                }
                (2.0 * half(self.vh).sin(), 2.0 * half(self.vv).sin())
            }
            Lens::Planisphere => {
                if self.vh >= 360.0 - FTINY {
                    return Err(il(ih));
                }
                if self.vv >= 360.0 - FTINY {
                    return Err(il(iv));
                }
                let f = |a: f64| 2.0 * half(a).sin() / (1.0 + half(a).cos());
                (f(self.vh), f(self.vv))
            }
        };
        if !matches!(self.lens, Lens::Angular | Lens::Planisphere) {
            if self.lens != Lens::Cylindrical {
                hvec *= hn2;
            }
            vvec *= vn2;
        }
        Ok(Camera {
            view: self.clone(),
            vdir,
            hvec,
            vvec,
            hn2: hn2 * hn2,
            vn2: vn2 * vn2,
        })
    }
}

impl fmt::Display for View {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.options())
    }
}

/// A view set up for tracing.
#[derive(Debug, Clone)]
pub struct Camera {
    /// The view it was made from.
    pub view: View,
    vdir: DVec3,
    hvec: DVec3,
    vvec: DVec3,
    hn2: f64,
    vn2: f64,
}

/// A primary ray: origin, unit direction, and the distance to the aft
/// clipping plane along it (0: none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewRay {
    /// Where the ray starts (on the fore clipping plane).
    pub org: DVec3,
    /// Unit direction.
    pub dir: DVec3,
    /// Length to the aft clipping plane, 0 when there is none.
    pub max: f64,
}

impl Camera {
    /// Height over width of the view's picture (Radiance's `viewaspect`).
    pub fn aspect(&self) -> f64 {
        (self.vn2 / self.hn2).sqrt()
    }

    /// The ray through picture point (`x`, `y`), both in [0, 1] from the
    /// bottom left; `None` outside a fisheye's circle (Radiance's `viewray`).
    pub fn ray(&self, x: f64, y: f64) -> Option<ViewRay> {
        let v = &self.view;
        let mut x = x + v.vs - 0.5;
        let mut y = y + v.vl - 0.5;
        let aft = |d: f64| if v.va > FTINY { (v.va - v.vo) * d } else { 0.0 };
        let (org, dir, max) = match v.lens {
            Lens::Parallel => {
                let org = v.vp + v.vo * self.vdir + x * self.hvec + y * self.vvec;
                (org, self.vdir, aft(1.0))
            }
            Lens::Perspective => {
                let d = self.vdir + x * self.hvec + y * self.vvec;
                let org = v.vp + d * v.vo;
                let len = d.length();
                (org, d / len, aft(len))
            }
            Lens::Hemispherical => {
                let z = 1.0 - x * x * self.hn2 - y * y * self.vn2;
                if z < 0.0 {
                    return None;
                }
                let d = z.sqrt() * self.vdir + x * self.hvec + y * self.vvec;
                (v.vp + d * v.vo, d, aft(1.0))
            }
            Lens::Cylindrical => {
                let a = x * v.vh * (PI / 180.0);
                let d = a.cos() * self.vdir + a.sin() * self.hvec + y * self.vvec;
                let org = v.vp + d * v.vo;
                let len = d.length();
                (org, d / len, aft(len))
            }
            Lens::Angular => {
                x *= v.vh / 180.0;
                y *= v.vv / 180.0;
                let d2 = x * x + y * y;
                if d2 > 1.0 {
                    return None;
                }
                let d = d2.sqrt();
                let z = (PI * d).cos();
                let s = if d <= FTINY {
                    PI
                } else {
                    (1.0 - z * z).sqrt() / d
                };
                x *= s;
                y *= s;
                let dir = z * self.vdir + x * self.hvec + y * self.vvec;
                (v.vp + dir * v.vo, dir, aft(1.0))
            }
            Lens::Planisphere => {
                x *= self.hn2.sqrt();
                y *= self.vn2.sqrt();
                let d = x * x + y * y;
                let z = (1.0 - d) / (1.0 + d);
                x *= 1.0 + z;
                y *= 1.0 + z;
                let dir = z * self.vdir + x * self.hvec + y * self.vvec;
                (v.vp + dir * v.vo, dir, aft(1.0))
            }
        };
        // Radiance leaves fisheye directions unnormalized where they are
        // unit by construction; normalize to be exact for the tracer.
        let len = dir.length();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        Some(ViewRay {
            org,
            dir: dir / len,
            max,
        })
    }

    /// Radiance's `normaspect`: given the requested `x`, `y` resolution and
    /// pixel aspect `pa` (height over width of a pixel; 0 means "whatever
    /// fits"), the resolution and pixel aspect of the picture. With `pa` > 0
    /// one of `x`, `y` is reduced so the picture keeps the view's shape.
    pub fn resolution(&self, x: u32, y: u32, pa: f64) -> (u32, u32, f64) {
        let va = self.aspect();
        let (mut xr, mut yr) = (x as f64, y as f64);
        if pa <= FTINY {
            return (x, y, va * xr / yr);
        }
        if va * xr > pa * yr {
            xr = (yr / va * pa + 0.5).floor();
        } else {
            yr = (xr * va / pa + 0.5).floor();
        }
        (xr as u32, yr as u32, pa)
    }
}

/// Where in a text a view was found.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewLine {
    /// 1-based line.
    pub line: usize,
    /// 1-based column where the view options start.
    pub col: usize,
    /// The camera name for `# view NAME ...` comments (gltf2mog), else None.
    pub name: Option<String>,
    /// The words of the line from the first view option on.
    pub options: String,
}

/// Program names whose command lines hold views (Radiance's `isview`), and
/// ours.
const VIEW_PROGRAMS: &[&str] = &[
    "VIEW=", "rpict", "rview", "rvu", "rpiece", "pinterp", "radpict", "vwrays",
];

/// The view lines of a text: Radiance view files and picture headers
/// (lines starting with `VIEW=` or a renderer's name, as `isview` finds
/// them), and the `# view NAME <options>` comments gltf2mog writes into
/// MOG and so into `.rad` files. For a Radiance picture (`#?` first) only
/// the header is read.
pub fn view_lines(text: &str) -> Vec<ViewLine> {
    let picture = text.starts_with("#?");
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if picture && line.is_empty() {
            break;
        }
        let t = line.trim_start();
        let lead = line.len() - t.len();
        if let Some(rest) = t.strip_prefix('#') {
            let r = rest.trim_start();
            if let Some(after) = r.strip_prefix("view ") {
                let after_t = after.trim_start();
                let (name, opts) = after_t
                    .split_once(char::is_whitespace)
                    .unwrap_or((after_t, ""));
                let opts_t = opts.trim_start();
                let col = line.len() - opts_t.len() + 1;
                out.push(ViewLine {
                    line: i + 1,
                    col,
                    name: Some(name.to_string()),
                    options: opts_t.to_string(),
                });
            }
            continue;
        }
        let first = t.split_whitespace().next().unwrap_or("");
        let base = first.rsplit('/').next().unwrap_or(first);
        if VIEW_PROGRAMS.iter().any(|p| base.starts_with(p)) || first.starts_with("-v") {
            // options start at the first word beginning "-v"
            if let Some(pos) = find_word(t, "-v") {
                out.push(ViewLine {
                    line: i + 1,
                    col: lead + pos + 1,
                    name: None,
                    options: t[pos..].to_string(),
                });
            }
        }
    }
    out
}

fn find_word(s: &str, prefix: &str) -> Option<usize> {
    let mut pos = 0;
    for w in s.split_inclusive(char::is_whitespace) {
        if w.trim_start().starts_with(prefix) {
            return Some(pos + (w.len() - w.trim_start().len()));
        }
        pos += w.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_round_trip_exactly() {
        let v = View::parse("-vth -vp 0.1 2 3e-7 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180 -vs 0.25 -vl -0.5 -vo 0.3 -va 7").unwrap();
        assert_eq!(v.lens, Lens::Hemispherical);
        assert_eq!(View::parse(&v.to_string()).unwrap(), v);
        assert_eq!(
            View::default().to_string(),
            "-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45 -vo 0 -va 0 -vs 0 -vl 0"
        );
    }

    #[test]
    fn bad_options_are_located() {
        let e = View::parse("-vtv -vp 1 2").unwrap_err();
        assert_eq!(
            e,
            ViewError::BadNumber {
                word: 4,
                option: "-vp".into(),
                found: "".into()
            }
        );
        let e = View::parse("-vtq").unwrap_err();
        assert!(matches!(e, ViewError::UnknownOption { word: 0, .. }), "{e}");
        let e = View::parse("-vh x").unwrap_err();
        assert_eq!(e.to_string(), "expected a number after '-vh', found 'x'");
        // header lines: other words are skipped, as sscanview does
        let mut v = View::default();
        assert_eq!(
            v.apply(&["rpict", "-vf", "a.vf", "-x", "10", "-vh", "60"], false)
                .unwrap(),
            1
        );
        assert_eq!(v.vh, 60.0);
    }

    #[test]
    fn illegal_views_say_why() {
        let e = |s: &str| View::parse(s).unwrap().setup().unwrap_err().to_string();
        assert_eq!(e("-vd 0 0 0"), "zero view direction");
        assert_eq!(
            e("-vd 0 0 1 -vu 0 0 1"),
            "view up parallel to view direction"
        );
        assert_eq!(e("-vtv -vh 180"), "illegal horizontal view size");
        assert_eq!(e("-vth -vv 190"), "illegal vertical view size");
        assert_eq!(e("-vo 2 -va 1"), "illegal fore/aft clipping plane");
    }

    #[test]
    fn resolution_rule_is_normaspect() {
        // 45 x 45 degrees asked at 16 x 12 with square pixels: 12 x 12
        let c = View::default().setup().unwrap();
        assert_eq!(c.resolution(16, 12, 1.0), (12, 12, 1.0));
        let c = View::parse("-vh 60 -vv 40").unwrap().setup().unwrap();
        let (x, y, _) = c.resolution(512, 512, 1.0);
        assert_eq!(x, 512);
        let want = (512.0 * (20f64.to_radians().tan() / 30f64.to_radians().tan()) + 0.5).floor();
        assert_eq!(y as f64, want);
        // -pa 0: keep the resolution, report the pixel aspect
        let (x, y, pa) = c.resolution(100, 100, 0.0);
        assert_eq!((x, y), (100, 100));
        assert!((pa - c.aspect()).abs() < 1e-12);
    }

    #[test]
    fn centre_ray_is_the_view_direction_for_every_lens() {
        for t in "vlahsc".chars() {
            let v = View::parse(&format!("-vt{t} -vp 1 2 3 -vd 0 2 0 -vh 90 -vv 60")).unwrap();
            let r = v.setup().unwrap().ray(0.5, 0.5).unwrap();
            assert!((r.dir - DVec3::Y).length() < 1e-12, "{t}: {:?}", r.dir);
            assert_eq!(r.org, DVec3::new(1.0, 2.0, 3.0));
        }
    }

    #[test]
    fn fisheye_corners_miss() {
        let c = View::parse("-vth -vh 180 -vv 180")
            .unwrap()
            .setup()
            .unwrap();
        assert!(c.ray(0.01, 0.01).is_none());
        // an angular fisheye is cut only at 180 degrees off axis
        let c = View::parse("-vta -vh 180 -vv 180")
            .unwrap()
            .setup()
            .unwrap();
        assert!(c.ray(0.01, 0.99).is_some());
        let c = View::parse("-vta -vh 360 -vv 360")
            .unwrap()
            .setup()
            .unwrap();
        assert!(c.ray(0.01, 0.99).is_none());
        assert!(c.ray(0.5, 0.99).is_some());
    }

    #[test]
    fn view_lines_are_found_in_files_headers_and_mog_comments() {
        let text =
            "# mog2rad room.mog\n# view Camera_1 -vtv -vp 1 2 3 -vd 0 1 0 -vu 0 0 1 -vv 40\n\
                    rvu -vtv -vp 0 0 1 -vh 50\nvoid plastic x\n";
        let v = view_lines(text);
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].name.as_deref(), Some("Camera_1"));
        assert_eq!((v[0].line, v[0].col), (2, 17));
        assert!(v[0].options.starts_with("-vtv -vp 1 2 3"));
        assert_eq!((v[1].line, v[1].col, v[1].name.clone()), (3, 5, None));
        let pic = "#?RADIANCE\nrpict -x 4\nVIEW= -vth -vh 180\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 1\nrvu -vh 9\n";
        let v = view_lines(pic);
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].options, "-vth -vh 180");
    }
}
