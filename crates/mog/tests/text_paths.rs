//! The paths that spare a record per face and a print per coordinate give
//! what the plain ones give: `Reader::next_faces` and the kept vertex text
//! read the same records as the iterator, at any buffer size, and the
//! writer's copying paths write the same bytes as `Writer::write`.

use mog::read::Reader;
use mog::text::VertexText;
use mog::{Face, Loc, Located, Record};
use proptest::prelude::*;
use std::io::BufReader;
use std::sync::Arc;

/// Records read by runs of faces and kept text, faces given back one by
/// one, with each table's text.
fn read_by_runs(text: &str, buf: usize) -> (Vec<Located>, Vec<Option<VertexText>>) {
    let mut r = Reader::new(BufReader::with_capacity(buf, text.as_bytes()), "t.mog");
    r.keep_vertex_text(true);
    let file: Arc<str> = Arc::from("t.mog");
    let mut slot = Located {
        loc: Loc::new(file.clone(), 0, 0),
        record: Record::Face(Face::default()),
    };
    let (mut idx, mut ar) = (Vec::new(), Vec::new());
    let (mut out, mut texts) = (Vec::new(), Vec::new());
    loop {
        let (first, n) = r.next_faces(&mut idx, &mut ar, 7);
        if n > 0 {
            assert_eq!(ar.len(), n);
            let mut at = 0;
            for (k, &a) in ar.iter().enumerate() {
                out.push(Located {
                    loc: Loc::new(file.clone(), first + k as u32, 1),
                    record: Record::Face(Face {
                        indices: idx[at..at + a as usize].to_vec(),
                    }),
                });
                at += a as usize;
            }
            continue;
        }
        match r.next_into(&mut slot) {
            None => break,
            Some(res) => res.unwrap(),
        }
        if let Record::Vertices(_) = slot.record {
            texts.push(r.take_vertex_text());
        }
        out.push(slot.clone());
    }
    (out, texts)
}

/// Writes `recs` by the copying paths: tables with their text, runs of
/// faces in one call.
fn write_by_runs(recs: &[Located], texts: &[Option<VertexText>]) -> Vec<u8> {
    let mut w = mog::write::Writer::new(Vec::new(), "# t").unwrap();
    let mut texts = texts.iter();
    let (mut idx, mut ar) = (Vec::new(), Vec::new());
    let flush = |w: &mut mog::write::Writer<Vec<u8>>, idx: &mut Vec<u32>, ar: &mut Vec<u32>| {
        if !ar.is_empty() {
            w.write_faces(idx, ar).unwrap();
        }
        idx.clear();
        ar.clear();
    };
    for rec in recs {
        match &rec.record {
            Record::Face(f) => {
                idx.extend_from_slice(&f.indices);
                ar.push(f.indices.len() as u32);
            }
            Record::Vertices(_) => {
                flush(&mut w, &mut idx, &mut ar);
                match texts.next().unwrap() {
                    Some(t) => w.write_vertices_text(&rec.record, t).unwrap(),
                    None => w.write(&rec.record).unwrap(),
                }
            }
            r => {
                flush(&mut w, &mut idx, &mut ar);
                w.write(r).unwrap();
            }
        }
    }
    flush(&mut w, &mut idx, &mut ar);
    w.finish().unwrap();
    w.into_inner()
}

fn write_plain(recs: &[Located]) -> Vec<u8> {
    let mut w = mog::write::Writer::new(Vec::new(), "# t").unwrap();
    for r in recs {
        w.write(&r.record).unwrap();
    }
    w.finish().unwrap();
    w.into_inner()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn runs_and_text_read_and_write_as_records(text in testkit::meshgen::mog_mesh(), buf in prop::sample::select(vec![1usize, 7, 64, 8192])) {
        let plain: Vec<Located> = Reader::new(text.as_bytes(), "t.mog").collect::<Result<_, _>>().unwrap();
        let (runs, texts) = read_by_runs(&text, buf);
        prop_assert_eq!(&runs, &plain);
        // Each table's text is its positions' (checked number by number),
        // and present exactly where all three of a vertex's tokens are
        // canonical decimals.
        let tables: Vec<&Located> = plain.iter().filter(|r| matches!(r.record, Record::Vertices(_))).collect();
        prop_assert_eq!(tables.len(), texts.len());
        let lines: Vec<&str> = text.lines().collect();
        for (rec, t) in tables.iter().zip(&texts) {
            let (Record::Vertices(v), Some(t)) = (&rec.record, t) else { panic!("no text kept") };
            prop_assert!(t.agrees_with(&v.positions));
            for i in 0..v.positions.len() {
                let line = lines[rec.loc.line as usize + i];
                let canonical = line.split([' ', '\t']).filter(|s| !s.is_empty())
                    .all(|tok| numtext::canonical_decimal(tok.as_bytes()).is_some());
                prop_assert_eq!(t.get(i).is_some(), canonical, "{}", line);
            }
        }
        prop_assert_eq!(write_by_runs(&runs, &texts), write_plain(&plain));
    }
}

#[test]
fn a_run_stops_before_a_face_out_of_range_and_the_reader_says_so() {
    let text = "mog 1\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 2\nface 0 1 3\n";
    let mut r = Reader::new(text.as_bytes(), "t.mog");
    let mut slot = Located {
        loc: Loc::new(Arc::from("t.mog"), 0, 0),
        record: Record::Face(Face::default()),
    };
    // The version line and the table by records first.
    r.next_into(&mut slot).unwrap().unwrap();
    let (mut idx, mut ar) = (Vec::new(), Vec::new());
    let (first, n) = r.next_faces(&mut idx, &mut ar, 100);
    assert_eq!(
        (first, n, &idx[..], &ar[..]),
        (6, 1, &[0, 1, 2][..], &[3][..])
    );
    assert_eq!(r.next_faces(&mut idx, &mut ar, 100).1, 0);
    let e = r.next_into(&mut slot).unwrap().unwrap_err();
    let plain = Reader::new(text.as_bytes(), "t.mog")
        .find_map(Result::err)
        .unwrap();
    assert_eq!(e.to_string(), plain.to_string());
    assert!(e.to_string().starts_with("t.mog:7:1:"), "{e}");
}

#[test]
fn no_run_before_a_table_or_the_version_line() {
    let text = "mog 1\nface 0 1 2\n";
    let mut r = Reader::new(text.as_bytes(), "t.mog");
    let (mut idx, mut ar) = (Vec::new(), Vec::new());
    assert_eq!(r.next_faces(&mut idx, &mut ar, 100).1, 0);
    let mut slot = Located {
        loc: Loc::new(Arc::from("t.mog"), 0, 0),
        record: Record::Face(Face::default()),
    };
    assert!(r.next_into(&mut slot).unwrap().is_err());
}

#[test]
fn the_copying_writers_refuse_what_write_refuses() {
    let mut w = mog::write::Writer::new(Vec::new(), "# t").unwrap();
    // No table yet.
    assert!(w.write_faces(&[0, 1, 2], &[3]).is_err());
    let v = Record::Vertices(mog::Vertices {
        positions: vec![glam::DVec3::ZERO, glam::DVec3::X, glam::DVec3::Y],
        normals: None,
        uvs: None,
    });
    let mut t = VertexText::new();
    for p in ["0 0 0", "1 0 0", "0 1 0"] {
        let toks: Vec<&[u8]> = p.split(' ').map(str::as_bytes).collect();
        assert!(t.push_tokens([toks[0], toks[1], toks[2]]));
    }
    w.write_vertices_text(&v, &t).unwrap();
    let good = w.get_mut().len();
    for (idx, ar) in [
        (&[0u32, 1, 3][..], &[3u32][..]),
        (&[0, 1][..], &[2][..]),
        (&[0, 1, 2][..], &[4][..]),
    ] {
        let e = w.write_faces(idx, ar).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput, "{idx:?} {ar:?}");
        assert_eq!(w.get_mut().len(), good, "nothing written for {idx:?}");
    }
    w.write_faces(&[0, 1, 2, 2, 1, 0], &[3, 3]).unwrap();
    w.finish().unwrap();
    assert_eq!(
        String::from_utf8(w.into_inner()).unwrap(),
        "mog 1\n# t\nvertices 3\n0 0 0\n1 0 0\n0 1 0\nface 0 1 2\nface 2 1 0\n"
    );
}
