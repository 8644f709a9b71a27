//! `mogsplit`: one MOG file per material code and primitive kind, named as
//! in the thesis (`00001_polygons.mog`, `00001_reducers.mog`, ...).
//!
//! Streams: each record goes straight to its file, so memory stays flat
//! whatever the input size; only definitions (`define` blocks, which an
//! `..._instances.mog` file must carry before its instances) and the current
//! vertex table are kept. Files are written under temporary names and renamed
//! only when the whole input has been read, so a bad input leaves no files,
//! and the set of open handles is bounded (least recently used ones are
//! closed and reopened for appending), so thousands of materials work too.

use crate::context::Context;
use crate::error::{Error, ReadError};
use crate::record::*;
use crate::write::format_record;
use std::collections::{BTreeMap, BTreeSet};
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// At most this many output files are open at once.
const MAX_OPEN: usize = 64;

/// The file name for a material code and kind: `CODE_KIND.mog`. Characters
/// a file name cannot hold (`/`, `\`, `%`, `:`, a leading `.`, controls) are
/// written `%XX`, so distinct codes give distinct names.
pub fn file_name(code: &str, kind: Kind) -> String {
    let mut s = String::new();
    for (i, c) in code.chars().enumerate() {
        let bad = matches!(
            c,
            '/' | '\\' | '%' | ':' | '*' | '?' | '"' | '<' | '>' | '|'
        ) || c.is_control()
            || (i == 0 && c == '.');
        if bad {
            let mut b = [0u8; 4];
            for byte in c.encode_utf8(&mut b).bytes() {
                s.push_str(&format!("%{byte:02X}"));
            }
        } else {
            s.push(c);
        }
    }
    format!("{s}_{}.mog", kind.name())
}

struct Out {
    final_path: PathBuf,
    tmp_path: PathBuf,
    file: Option<BufWriter<File>>,
    object: String,
    /// Id of the vertex table last written to this file.
    table: Option<u64>,
    defs: BTreeSet<String>,
    used: u64,
}

/// The files being written; removes the temporaries unless committed.
struct Outs {
    dir: PathBuf,
    by_key: BTreeMap<(String, Kind), Out>,
    open: usize,
    clock: u64,
    committed: bool,
}

impl Drop for Outs {
    fn drop(&mut self) {
        if !self.committed {
            for o in self.by_key.values_mut() {
                o.file = None;
                let _ = fs::remove_file(&o.tmp_path);
            }
        }
    }
}

impl Outs {
    fn writer(&mut self, key: &(String, Kind)) -> Result<&mut Out, Error> {
        self.clock += 1;
        let needs_open = self.by_key.get(key).is_some_and(|o| o.file.is_none());
        if needs_open && self.open >= MAX_OPEN {
            // Close the least recently used open file.
            if let Some(o) = self
                .by_key
                .values_mut()
                .filter(|o| o.file.is_some())
                .min_by_key(|o| o.used)
            {
                if let Some(mut f) = o.file.take() {
                    f.flush()?;
                }
                self.open -= 1;
            }
        }
        let clock = self.clock;
        let o = self.by_key.get_mut(key).expect("created before use");
        if o.file.is_none() {
            let f = OpenOptions::new()
                .append(true)
                .open(&o.tmp_path)
                .map_err(|e| Error::Path {
                    path: o.tmp_path.clone(),
                    message: format!("cannot reopen: {e}"),
                })?;
            o.file = Some(BufWriter::with_capacity(1 << 16, f));
            self.open += 1;
        }
        o.used = clock;
        Ok(o)
    }
}

/// What [`split`] needs to know besides the input.
#[derive(Debug, Clone)]
pub struct SplitOptions {
    /// Where the files go (created if missing).
    pub dir: PathBuf,
    /// The `# ...` provenance line each file starts with after `mog 1`.
    pub provenance: String,
}

fn put(o: &mut Out, buf: &mut String, rec: &Record) -> Result<(), Error> {
    buf.clear();
    format_record(buf, rec);
    o.file
        .as_mut()
        .expect("opened by writer()")
        .write_all(buf.as_bytes())?;
    Ok(())
}

/// Splits a stream into files in `opts.dir`; returns the paths written,
/// sorted. Every file is a complete MOG stream: `mog 1`, the provenance
/// line, the input's leading comments and header directives, the
/// `matinfo` of its material, `material CODE`, then its records with the
/// `object` lines they need (vertex tables before their faces, definitions
/// before their instances). A comment in the body goes with the record after
/// it (trailing ones with the last record).
pub fn split<I>(source: I, opts: &SplitOptions) -> Result<Vec<PathBuf>, Error>
where
    I: IntoIterator<Item = Result<Located, ReadError>>,
{
    fs::create_dir_all(&opts.dir).map_err(|e| Error::Path {
        path: opts.dir.clone(),
        message: format!("cannot create directory: {e}"),
    })?;
    let mut outs = Outs {
        dir: opts.dir.clone(),
        by_key: BTreeMap::new(),
        open: 0,
        clock: 0,
        committed: false,
    };
    let mut ctx = Context::new();
    let mut preamble: Vec<Record> = Vec::new();
    let mut body = false;
    let mut matinfo: BTreeMap<String, Vec<MatInfo>> = BTreeMap::new();
    let mut pending: Vec<Record> = Vec::new();
    let mut table: Option<(u64, Arc<Vertices>)> = None;
    let mut next_table = 0u64;
    let mut defs: BTreeMap<String, Vec<Record>> = BTreeMap::new();
    let mut in_def: Option<(String, Vec<Record>)> = None;
    let mut last: Option<(String, Kind)> = None;
    let mut buf = String::new();

    for r in source {
        let Located { record, .. } = r?;
        ctx.update(&record);
        if !body && (record.is_header() || matches!(record, Record::Comment(_))) {
            preamble.push(record);
            continue;
        }
        body = true;
        if let Some((name, recs)) = &mut in_def {
            if record == Record::EndDef {
                let (name, recs) = (std::mem::take(name), std::mem::take(recs));
                defs.insert(name, recs);
                in_def = None;
            } else {
                recs.push(record);
            }
            continue;
        }
        let kind = match &record {
            Record::Comment(_) => {
                pending.push(record);
                continue;
            }
            Record::Material(_) | Record::Object(_) => continue,
            Record::MatInfo(mi) => {
                // Files of this material already started get it now.
                let keys: Vec<_> = outs
                    .by_key
                    .keys()
                    .filter(|(c, _)| *c == mi.code)
                    .cloned()
                    .collect();
                for k in keys {
                    let o = outs.writer(&k)?;
                    put(o, &mut buf, &record)?;
                }
                matinfo.entry(mi.code.clone()).or_default().push(mi.clone());
                continue;
            }
            Record::Vertices(v) => {
                table = Some((next_table, Arc::new(v.clone())));
                next_table += 1;
                continue;
            }
            Record::Define(name) => {
                in_def = Some((name.clone(), Vec::new()));
                continue;
            }
            rec => rec.kind().expect("a surface or instance record"),
        };
        let key = (ctx.material().to_string(), kind);
        if !outs.by_key.contains_key(&key) {
            create(
                &mut outs,
                &key,
                opts,
                &preamble,
                matinfo.get(&key.0),
                &mut buf,
            )?;
        }
        let o = outs.writer(&key)?;
        if let Record::Instance(i) = &record {
            // Definitions first: their own context does not disturb the file's.
            write_def(o, &mut buf, &defs, &i.name)?;
        }
        for c in pending.drain(..) {
            put(o, &mut buf, &c)?;
        }
        if o.object != ctx.object() {
            o.object = ctx.object().to_string();
            put(o, &mut buf, &Record::Object(o.object.clone()))?;
        }
        if let Record::Face(_) = &record {
            let (id, v) = table
                .as_ref()
                .expect("the reader checks faces follow a table");
            if o.table != Some(*id) {
                put(o, &mut buf, &Record::Vertices((**v).clone()))?;
                o.table = Some(*id);
            }
        }
        put(o, &mut buf, &record)?;
        last = Some(key);
    }
    if let Some(key) = &last {
        let o = outs.writer(key)?;
        for c in pending.drain(..) {
            put(o, &mut buf, &c)?;
        }
    }
    // Everything read: flush, then move the files into place.
    let mut names = Vec::new();
    for o in outs.by_key.values_mut() {
        if let Some(mut f) = o.file.take() {
            f.flush()?;
            f.into_inner()
                .map_err(|e| Error::Io(e.into_error()))?
                .sync_all()
                .ok();
        }
    }
    for o in outs.by_key.values() {
        fs::rename(&o.tmp_path, &o.final_path).map_err(|e| Error::Path {
            path: o.final_path.clone(),
            message: format!("cannot write: {e}"),
        })?;
        names.push(o.final_path.clone());
    }
    outs.committed = true;
    names.sort();
    Ok(names)
}

/// Writes definition `name` (after the definitions it uses) unless the file
/// has it already.
fn write_def(
    o: &mut Out,
    buf: &mut String,
    defs: &BTreeMap<String, Vec<Record>>,
    name: &str,
) -> Result<(), Error> {
    if o.defs.contains(name) {
        return Ok(());
    }
    let recs = defs
        .get(name)
        .expect("the reader checks instances follow their definition");
    for r in recs {
        if let Record::Instance(i) = r {
            write_def(o, buf, defs, &i.name)?;
        }
    }
    put(o, buf, &Record::Define(name.to_string()))?;
    for r in recs {
        put(o, buf, r)?;
    }
    put(o, buf, &Record::EndDef)?;
    o.defs.insert(name.to_string());
    Ok(())
}

fn create(
    outs: &mut Outs,
    key: &(String, Kind),
    opts: &SplitOptions,
    preamble: &[Record],
    matinfo: Option<&Vec<MatInfo>>,
    buf: &mut String,
) -> Result<(), Error> {
    let name = file_name(&key.0, key.1);
    let final_path = outs.dir.join(&name);
    let tmp_path = outs.dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let f = OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .open(&tmp_path)
        .map_err(|e| Error::Path {
            path: tmp_path.clone(),
            message: format!("cannot create: {e}"),
        })?;
    outs.by_key.insert(
        key.clone(),
        Out {
            final_path,
            tmp_path,
            file: None,
            object: String::new(),
            table: None,
            defs: BTreeSet::new(),
            used: 0,
        },
    );
    drop(f);
    let o = outs.writer(key)?;
    let w = o.file.as_mut().expect("opened");
    w.write_all(b"mog 1\n")?;
    w.write_all(opts.provenance.as_bytes())?;
    w.write_all(b"\n")?;
    for r in preamble {
        put(o, buf, r)?;
    }
    for mi in matinfo.into_iter().flatten() {
        put(o, buf, &Record::MatInfo(mi.clone()))?;
    }
    put(o, buf, &Record::Material(key.0.clone()))?;
    Ok(())
}

/// The name to print for a written file: relative to `dir` as the user
/// gave it (no `./` for the current directory).
pub fn display_name(path: &Path) -> String {
    path.strip_prefix(".").unwrap_or(path).display().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_thesis_names_and_stay_distinct() {
        assert_eq!(file_name("00001", Kind::Polygons), "00001_polygons.mog");
        assert_eq!(
            file_name("glass/clear", Kind::Spheres),
            "glass%2Fclear_spheres.mog"
        );
        assert_eq!(file_name(".hidden", Kind::Tori), "%2Ehidden_tori.mog");
        assert_ne!(
            file_name("a%2Fb", Kind::Discs),
            file_name("a/b", Kind::Discs)
        );
    }
}
