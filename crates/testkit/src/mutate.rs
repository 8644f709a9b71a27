//! A seeded, bounded, structure-aware mutator and the fuzz driver every
//! parser's `fuzz_*` test shares.
//!
//! Blind byte flips rarely get past a parser's first check; the mutants that
//! find panics are *almost* valid: a number replaced by 0, -1, 1e308, NaN or
//! a huge count, a token duplicated or deleted, a line cut short, a JSON
//! value replaced by one of the wrong type, an index pushed past the end, a
//! value nested 200 deep. [`mutate`] applies one to four such edits to a
//! valid seed file, chosen by a [`Rng`] seeded from the test, so a run is
//! reproducible: the same seed and iteration give the same mutant.
//!
//! [`fuzz`] runs a parser over `FUZZ_ITERS` mutants (a small default in CI),
//! counts ok / error / panic / slow, prints one summary line that
//! `scripts/fuzz` collects into `docs/robustness.md`, writes every panicking
//! or slow mutant to a file so it can become a regression case, and fails
//! if there was any. A watchdog aborts the process (after saving the mutant)
//! if one input runs for longer than the hang limit, so a hang cannot stall
//! CI.
//!
//! ```
//! use testkit::mutate::{mutate, Format, Rng};
//! let mut rng = Rng::new(7);
//! let seed = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
//! let a = mutate(seed, Format::Text, &mut rng, 1 << 16);
//! let b = mutate(seed, Format::Text, &mut Rng::new(7), 1 << 16);
//! assert_eq!(a, b, "same seed, same mutant");
//! assert!(a.len() <= 1 << 16);
//! ```

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// splitmix64: small, fast, good enough for choosing mutations.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
    /// One of `items`.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// What the seed is, so the mutator knows its structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Line- and token-oriented text (OBJ, MOG, EAGLE ASCII, Radiance, .cal).
    Text,
    /// JSON (glTF).
    Json,
    /// A GLB container: its JSON chunk is mutated as JSON and re-packed with
    /// consistent lengths half the time, the raw bytes otherwise.
    Glb,
}

/// Numbers that break parsers: zero, negative, huge, tiny, not finite,
/// counts that would allocate the world, integer edges.
pub const EXTREMES: &[&str] = &[
    "0",
    "-1",
    "1",
    "-0",
    "1e308",
    "-1e308",
    "1e309",
    "4e-324",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1000000000",
    "4294967295",
    "4294967296",
    "2147483648",
    "9223372036854775807",
    "18446744073709551616",
    "99999999999999999999999",
    "0.5",
    "3",
    "65535",
    "256",
    "-2147483649",
];

fn is_space(b: u8) -> bool {
    b == b' ' || (b'\t'..=b'\r').contains(&b)
}

/// Byte ranges of whitespace-separated tokens.
fn tokens(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        while i < s.len() && is_space(s[i]) {
            i += 1;
        }
        let st = i;
        while i < s.len() && !is_space(s[i]) {
            i += 1;
        }
        if i > st {
            out.push((st, i));
        }
    }
    out
}

fn lines(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut st = 0;
    for (i, &b) in s.iter().enumerate() {
        if b == b'\n' {
            out.push((st, i + 1));
            st = i + 1;
        }
    }
    if st < s.len() {
        out.push((st, s.len()));
    }
    out
}

fn splice(s: &[u8], (a, b): (usize, usize), with: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(s.len() - (b - a) + with.len());
    out.extend_from_slice(&s[..a]);
    out.extend_from_slice(with);
    out.extend_from_slice(&s[b..]);
    out
}

fn looks_numeric(t: &[u8]) -> bool {
    !t.is_empty()
        && t.iter()
            .all(|c| c.is_ascii_digit() || b"+-.eE/".contains(c))
        && t.iter().any(u8::is_ascii_digit)
}

/// One generic (byte/token/line) edit.
fn text_edit(s: &[u8], rng: &mut Rng) -> Vec<u8> {
    let toks = tokens(s);
    let ls = lines(s);
    match rng.below(13) {
        12 if !toks.is_empty() => {
            // A token nested deep in brackets: recursive-descent parsers
            // must bound their depth.
            let d = *rng.pick(&[64usize, 1000, 100_000]);
            let (open, close) = *rng.pick(&[("(", ")"), ("-(", ")"), ("[", "]"), ("{", "}"), ("f(", ")")]);
            let (a, b) = *rng.pick(&toks);
            let mut with = open.repeat(d).into_bytes();
            with.extend_from_slice(&s[a..b]);
            with.extend_from_slice(close.repeat(d).as_bytes());
            splice(s, (a, b), &with)
        }
        0 if !s.is_empty() => {
            let mut v = s.to_vec();
            let i = rng.below(v.len());
            v[i] ^= 1 << rng.below(8);
            v
        }
        1 if !s.is_empty() => {
            let mut v = s.to_vec();
            let i = rng.below(v.len());
            v[i] = *rng.pick(b"\0\n\r\t \\/\"'#{}[]:,-.0123456789eE\xff\xc3");
            v
        }
        2 => {
            // Truncate: a file cut short anywhere.
            let n = rng.below(s.len() + 1);
            s[..n].to_vec()
        }
        3 | 4 if !toks.is_empty() => {
            // A number (or any token) replaced by an extreme.
            let numeric: Vec<_> = toks
                .iter()
                .copied()
                .filter(|&(a, b)| looks_numeric(&s[a..b]))
                .collect();
            let t = if !numeric.is_empty() && rng.below(4) != 0 {
                *rng.pick(&numeric)
            } else {
                *rng.pick(&toks)
            };
            splice(s, t, rng.pick(EXTREMES).as_bytes())
        }
        5 if !toks.is_empty() => {
            // Duplicate a token.
            let (a, b) = *rng.pick(&toks);
            let mut with = s[a..b].to_vec();
            with.push(b' ');
            with.extend_from_slice(&s[a..b]);
            splice(s, (a, b), &with)
        }
        6 if !toks.is_empty() => splice(s, *rng.pick(&toks), b""),
        7 if toks.len() >= 2 => {
            // Swap two tokens (a keyword into a number's place and back).
            let mut i = rng.below(toks.len());
            let mut j = rng.below(toks.len());
            if i > j {
                std::mem::swap(&mut i, &mut j);
            }
            if i == j {
                return s.to_vec();
            }
            let (ti, tj) = (toks[i], toks[j]);
            let mut out = s[..ti.0].to_vec();
            out.extend_from_slice(&s[tj.0..tj.1]);
            out.extend_from_slice(&s[ti.1..tj.0]);
            out.extend_from_slice(&s[ti.0..ti.1]);
            out.extend_from_slice(&s[tj.1..]);
            out
        }
        8 if !ls.is_empty() => {
            // Duplicate a line, maybe many times.
            let (a, b) = *rng.pick(&ls);
            let times = *rng.pick(&[1usize, 2, 10, 100]);
            let with: Vec<u8> = s[a..b].repeat(times + 1);
            splice(s, (a, b), &with)
        }
        9 if !ls.is_empty() => splice(s, *rng.pick(&ls), b""),
        10 if !ls.is_empty() => {
            // Move a line elsewhere (use before definition).
            let (a, b) = *rng.pick(&ls);
            let line = s[a..b].to_vec();
            let rest = splice(s, (a, b), b"");
            let at = rng.below(rest.len() + 1);
            splice(&rest, (at, at), &line)
        }
        _ if !toks.is_empty() => {
            // Copy a token from elsewhere over another (keywords into args).
            let (a, b) = *rng.pick(&toks);
            let from = s[a..b].to_vec();
            splice(s, *rng.pick(&toks), &from)
        }
        _ => s.to_vec(),
    }
}

/// JSON tokens: (start, end, kind) with kind b'n' number, b's' string,
/// b'l' literal, or the punctuation byte itself.
fn json_tokens(s: &[u8]) -> Vec<(usize, usize, u8)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        if is_space(c) {
            i += 1;
        } else if c == b'"' {
            let st = i;
            i += 1;
            while i < s.len() && s[i] != b'"' {
                i += if s[i] == b'\\' { 2 } else { 1 };
            }
            i = (i + 1).min(s.len());
            out.push((st, i, b's'));
        } else if c == b'-' || c.is_ascii_digit() {
            let st = i;
            while i < s.len() && (s[i].is_ascii_digit() || b"+-.eE".contains(&s[i])) {
                i += 1;
            }
            out.push((st, i, b'n'));
        } else if c.is_ascii_alphabetic() {
            let st = i;
            while i < s.len() && s[i].is_ascii_alphabetic() {
                i += 1;
            }
            out.push((st, i, b'l'));
        } else {
            out.push((i, i + 1, c));
            i += 1;
        }
    }
    out
}

/// The span of the value starting at token `k` (a scalar, or a bracketed
/// array/object up to its matching close).
fn value_span(toks: &[(usize, usize, u8)], k: usize) -> (usize, usize) {
    let (a, b, kind) = toks[k];
    if kind != b'[' && kind != b'{' {
        return (a, b);
    }
    let mut depth = 0i32;
    for &(_, e, t) in &toks[k..] {
        match t {
            b'[' | b'{' => depth += 1,
            b']' | b'}' => {
                depth -= 1;
                if depth == 0 {
                    return (a, e);
                }
            }
            _ => {}
        }
    }
    (a, toks.last().map_or(b, |t| t.1))
}

/// One JSON-aware edit.
fn json_edit(s: &[u8], rng: &mut Rng) -> Vec<u8> {
    let toks = json_tokens(s);
    // Values: scalars not followed by ':' (keys), and brackets.
    let values: Vec<usize> = (0..toks.len())
        .filter(|&k| {
            let t = toks[k].2;
            let key = t == b's' && toks.get(k + 1).is_some_and(|n| n.2 == b':');
            !key && matches!(t, b'n' | b's' | b'l' | b'[' | b'{')
        })
        .collect();
    if values.is_empty() {
        return text_edit(s, rng);
    }
    let k = *rng.pick(&values);
    let span = value_span(&toks, k);
    let (a, b, kind) = toks[k];
    match rng.below(8) {
        0 | 1 if kind == b'n' => {
            // An index or count pushed past the end, or an extreme.
            let n: i64 = std::str::from_utf8(&s[a..b])
                .ok()
                .and_then(|t| t.parse().ok())
                .unwrap_or(0);
            let with = match rng.below(4) {
                0 => n.saturating_add(1).to_string(),
                1 => n.saturating_add(1000).to_string(),
                2 => n.saturating_sub(1).to_string(),
                _ => rng.pick(EXTREMES).to_string(),
            };
            splice(s, span, with.as_bytes())
        }
        2 => {
            // A value of the wrong type.
            let with = *rng.pick(&[
                "\"x\"",
                "[]",
                "{}",
                "null",
                "true",
                "0",
                "-1",
                "[0]",
                "{\"a\":0}",
                "1.5",
                "\"\"",
            ]);
            splice(s, span, with.as_bytes())
        }
        3 => {
            // Deep nesting.
            let d = *rng.pick(&[64usize, 200, 5000]);
            let with = if rng.below(2) == 0 {
                format!("{}0{}", "[".repeat(d), "]".repeat(d))
            } else {
                format!("{}0{}", "{\"a\":".repeat(d), "}".repeat(d))
            };
            splice(s, span, with.as_bytes())
        }
        4 => {
            // Another value of the document in its place (a string enum
            // into another's place, an object into an array's).
            let j = *rng.pick(&values);
            let other = value_span(&toks, j);
            let with = s[other.0..other.1].to_vec();
            splice(s, span, &with)
        }
        5 => {
            // Delete the value with its key or its comma.
            let mut st = span.0;
            if k >= 2 && toks[k - 1].2 == b':' {
                st = toks[k - 2].0;
            }
            let mut en = span.1;
            if let Some(n) = toks.iter().find(|t| t.0 >= en) {
                if n.2 == b',' {
                    en = n.1;
                }
            }
            splice(s, (st, en), b"")
        }
        6 if kind == b'[' => {
            // An array of many copies of its first element.
            let inner = value_span(&toks, k + 1);
            if inner.0 >= span.1 || toks.get(k + 1).is_some_and(|t| t.2 == b']') {
                return s.to_vec();
            }
            let el = std::str::from_utf8(&s[inner.0..inner.1]).unwrap_or("0");
            let n = *rng.pick(&[2usize, 10, 1000]);
            let with = format!("[{}]", vec![el; n].join(","));
            splice(s, span, with.as_bytes())
        }
        _ => text_edit(s, rng),
    }
}

fn glb_parts(s: &[u8]) -> Option<(Vec<u8>, Vec<u8>)> {
    if s.len() < 20 || &s[..4] != b"glTF" {
        return None;
    }
    let u = |at: usize| u32::from_le_bytes([s[at], s[at + 1], s[at + 2], s[at + 3]]) as usize;
    let jl = u(12);
    let json = s.get(20..20 + jl)?.to_vec();
    let rest = s.get(20 + jl..).unwrap_or(&[]).to_vec();
    Some((json, rest))
}

fn glb_pack(json: &[u8], rest: &[u8]) -> Vec<u8> {
    let mut j = json.to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + rest.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(&0x4E4F_534Au32.to_le_bytes());
    out.extend_from_slice(&j);
    out.extend_from_slice(rest);
    out
}

/// A mutant of `seed`: one to four edits of the kind `format` suggests, cut
/// to at most `max_len` bytes.
pub fn mutate(seed: &[u8], format: Format, rng: &mut Rng, max_len: usize) -> Vec<u8> {
    let mut s = seed.to_vec();
    let edits = 1 + rng.below(4);
    for _ in 0..edits {
        s = match format {
            Format::Text => text_edit(&s, rng),
            Format::Json => {
                if rng.below(5) == 0 {
                    text_edit(&s, rng)
                } else {
                    json_edit(&s, rng)
                }
            }
            Format::Glb => match glb_parts(&s) {
                Some((json, rest)) if rng.below(2) == 0 => {
                    let j = json_edit(&json, rng);
                    glb_pack(&j, &rest)
                }
                _ => text_edit(&s, rng),
            },
        };
        s.truncate(max_len);
    }
    s
}

/// What a fuzz run saw.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Counts {
    /// Mutants run.
    pub runs: u64,
    /// Accepted (exit 0).
    pub ok: u64,
    /// Refused with an error (exit 1).
    pub err: u64,
    /// Panicked.
    pub panics: u64,
    /// Took longer than the time limit.
    pub slow: u64,
    /// The longest single run.
    pub max_ms: u64,
}

/// How many mutants: `FUZZ_ITERS` if set, else `default` (keep it small:
/// every parser's test runs in CI).
pub fn iterations(default: u64) -> u64 {
    std::env::var("FUZZ_ITERS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Where failing mutants are written: `FUZZ_OUT` or the system temp dir.
fn out_dir() -> PathBuf {
    std::env::var_os("FUZZ_OUT")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("fuzz-failures"))
}

fn save(name: &str, i: u64, bytes: &[u8]) -> PathBuf {
    let dir = out_dir();
    let _ = std::fs::create_dir_all(&dir);
    let p = dir.join(format!("{name}-{i}.bin"));
    let _ = std::fs::write(&p, bytes);
    p
}

/// Runs `parse` over `iterations(default_iters)` mutants of the `seeds`
/// and fails on any panic or any run slower than `limit`. `parse` returns
/// `Ok` for an accepted input and `Err` for a refused one; the summary line
/// `fuzz NAME: runs R ok A err E panics P slow S max_ms M` goes to stdout.
/// `FUZZ_SEED` changes the seed (default 1).
pub fn fuzz<E>(
    name: &str,
    seeds: &[Vec<u8>],
    format: Format,
    default_iters: u64,
    limit: Duration,
    parse: impl Fn(&[u8]) -> Result<(), E>,
) -> Counts {
    drive(name, seeds, format, iterations(default_iters), limit, parse)
}

fn drive<E>(
    name: &str,
    seeds: &[Vec<u8>],
    format: Format,
    iters: u64,
    limit: Duration,
    parse: impl Fn(&[u8]) -> Result<(), E>,
) -> Counts {
    assert!(!seeds.is_empty(), "fuzz {name}: no seed files");
    let seed: u64 = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    let max_len = seeds.iter().map(Vec::len).max().unwrap_or(0) * 4 + 4096;
    // The watchdog: a single input running past the hang limit would stall
    // the run for ever; save it and abort instead.
    let hang = limit.max(Duration::from_secs(10)) * 3;
    let current: Arc<Mutex<(u64, Vec<u8>)>> = Arc::new(Mutex::new((0, Vec::new())));
    let started = Arc::new(AtomicU64::new(u64::MAX));
    let done = Arc::new(AtomicBool::new(false));
    let t0 = Instant::now();
    let dog = {
        let (current, started, done) = (current.clone(), started.clone(), done.clone());
        let name = name.to_string();
        std::thread::spawn(move || {
            while !done.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(100));
                let s = started.load(Ordering::Relaxed);
                if s != u64::MAX && t0.elapsed().as_millis() as u64 > s + hang.as_millis() as u64 {
                    let c = current.lock().unwrap_or_else(|e| e.into_inner());
                    let p = save(&name, c.0, &c.1);
                    eprintln!(
                        "fuzz {name}: mutant {} hangs (> {hang:?}); saved to {}",
                        c.0,
                        p.display()
                    );
                    std::process::abort();
                }
            }
        })
    };
    let mut rng = Rng::new(seed);
    let mut c = Counts::default();
    let mut failures = Vec::new();
    for i in 0..iters {
        let base = &seeds[rng.below(seeds.len())];
        let m = mutate(base, format, &mut rng, max_len);
        {
            let mut cur = current.lock().unwrap_or_else(|e| e.into_inner());
            cur.0 = i;
            cur.1.clear();
            cur.1.extend_from_slice(&m);
        }
        let st = Instant::now();
        started.store(t0.elapsed().as_millis() as u64, Ordering::Relaxed);
        let r = catch_unwind(AssertUnwindSafe(|| parse(&m)));
        started.store(u64::MAX, Ordering::Relaxed);
        let ms = st.elapsed().as_millis() as u64;
        c.runs += 1;
        c.max_ms = c.max_ms.max(ms);
        match r {
            Ok(Ok(())) => c.ok += 1,
            Ok(Err(_)) => c.err += 1,
            Err(_) => {
                c.panics += 1;
                failures.push(format!("panic: {}", save(name, i, &m).display()));
            }
        }
        if st.elapsed() > limit {
            c.slow += 1;
            failures.push(format!("slow ({ms} ms): {}", save(name, i, &m).display()));
        }
    }
    done.store(true, Ordering::Relaxed);
    let _ = dog.join();
    println!(
        "fuzz {name}: runs {} ok {} err {} panics {} slow {} max_ms {}",
        c.runs, c.ok, c.err, c.panics, c.slow, c.max_ms
    );
    assert!(
        failures.is_empty(),
        "fuzz {name}: {} failing mutant(s) (seed {seed}); keep each as a regression file:\n{}",
        failures.len(),
        failures
            .iter()
            .take(20)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutants_are_bounded_and_reproducible() {
        let seed = br#"{"a":[1,2,{"b":"c"}],"d":3.5}"#;
        let mut r1 = Rng::new(3);
        let mut r2 = Rng::new(3);
        let mut changed = 0;
        for _ in 0..500 {
            let a = mutate(seed, Format::Json, &mut r1, 256);
            assert_eq!(a, mutate(seed, Format::Json, &mut r2, 256));
            assert!(a.len() <= 256);
            changed += usize::from(a != seed);
        }
        assert!(changed > 400, "only {changed} of 500 mutants differ");
    }

    #[test]
    fn json_values_span_their_brackets() {
        let s = br#"{"a":[1,[2]],"b":3}"#;
        let t = json_tokens(s);
        let k = t.iter().position(|x| x.2 == b'[').unwrap();
        let (a, b) = value_span(&t, k);
        assert_eq!(&s[a..b], b"[1,[2]]");
    }

    #[test]
    fn glb_repacks_with_consistent_lengths() {
        let g = glb_pack(b"{}", b"");
        assert_eq!(g.len(), 24);
        let (j, rest) = glb_parts(&g).unwrap();
        assert_eq!(j, b"{}  ");
        assert!(rest.is_empty());
        assert_eq!(u32::from_le_bytes([g[8], g[9], g[10], g[11]]), 24);
    }

    #[test]
    fn the_driver_counts_and_catches_panics() {
        let seeds = vec![b"1 2 3".to_vec()];
        let c = drive(
            "selftest",
            &seeds,
            Format::Text,
            200,
            Duration::from_secs(5),
            |b| {
                if b.starts_with(b"1 2") {
                    Ok(())
                } else {
                    Err(())
                }
            },
        );
        assert_eq!(c.runs, 200);
        assert_eq!(c.ok + c.err, 200);
        assert!(c.ok > 0 && c.err > 0, "{c:?}");
        let r = catch_unwind(|| {
            drive(
                "selftest-panics",
                &seeds,
                Format::Text,
                50,
                Duration::from_secs(5),
                |b| {
                    assert!(b.len() < 3, "boom");
                    Ok::<(), ()>(())
                },
            )
        });
        assert!(r.is_err(), "a panicking parser fails the fuzz test");
    }
}
