//! Generates a large, valid MOG stream for the streaming benchmark
//! (`scripts/bench/mog-stream.sh`): a grid of "rooms", each a floor with a
//! punched hole, walls, a triangle fan, a small mesh block, a pipe and a
//! lamp, under a handful of materials, until at least `--bytes` are written.
//! Deterministic: the same size gives the same bytes.
//!
//! Usage: `cargo run --release -p mog --example genmog -- --bytes 1100000000 > big.mog`

use glam::DVec3;
use mog::write::Writer;
use mog::*;
use std::io::{self, BufWriter, Write};

/// Counts the bytes going through.
struct Counting<W> {
    inner: W,
    n: u64,
}

impl<W: Write> Write for Counting<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let k = self.inner.write(buf)?;
        self.n += k as u64;
        Ok(k)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

fn square(o: DVec3, s: f64) -> Vec<DVec3> {
    vec![
        o,
        o + DVec3::new(s, 0.0, 0.0),
        o + DVec3::new(s, s, 0.0),
        o + DVec3::new(0.0, s, 0.0),
    ]
}

fn main() -> io::Result<()> {
    let mut bytes: u64 = 1_100_000_000;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--bytes" => {
                bytes = args
                    .next()
                    .and_then(|v| v.parse::<f64>().ok())
                    .map(|v| v as u64)
                    .unwrap_or_else(|| {
                        eprintln!("genmog: expected a size after '--bytes'");
                        std::process::exit(2)
                    })
            }
            _ => {
                eprintln!("genmog: unknown argument '{a}'; usage: genmog [--bytes N]");
                std::process::exit(2);
            }
        }
    }
    let out = Counting {
        inner: BufWriter::with_capacity(1 << 20, io::stdout().lock()),
        n: 0,
    };
    let mut w = Writer::new(out, &format!("# genmog --bytes {bytes}"))?;
    w.write(&Record::Units(Units::Metre))?;
    let mut room = 0u64;
    while w.get_mut().n < bytes {
        let (i, j) = ((room % 1000) as f64, (room / 1000) as f64);
        // Survey-like coordinates, millimetre steps.
        let o = DVec3::new(500_000.0 + i * 4.001, 6_000_000.0 + j * 4.003, 12.5);
        w.write(&Record::Material(format!("{:05}", 1 + room % 7)))?;
        w.write(&Record::Object(format!("building/room {room}")))?;
        let mut hole = square(o + DVec3::new(1.0, 1.0, 0.0), 0.5);
        hole.reverse();
        w.write(&Record::Polygon(Polygon {
            outer: square(o, 4.0),
            holes: vec![hole],
        }))?;
        for k in 0..4 {
            let a = o + DVec3::new(k as f64, 0.0, 0.0);
            w.write(&Record::Polygon(Polygon {
                outer: vec![
                    a,
                    a + DVec3::new(1.0, 0.0, 0.0),
                    a + DVec3::new(1.0, 0.0, 2.7),
                    a + DVec3::new(0.0, 0.0, 2.7),
                ],
                holes: vec![],
            }))?;
        }
        // A concave L-shaped ceiling piece.
        let c = o + DVec3::new(0.0, 0.0, 2.7);
        w.write(&Record::Polygon(Polygon {
            outer: vec![
                c,
                c + DVec3::new(0.0, 2.0, 0.0),
                c + DVec3::new(2.0, 2.0, 0.0),
                c + DVec3::new(2.0, 1.0, 0.0),
                c + DVec3::new(1.0, 1.0, 0.0),
                c + DVec3::new(1.0, 0.0, 0.0),
            ],
            holes: vec![],
        }))?;
        let m = o + DVec3::new(2.0, 2.0, 1.0);
        w.write(&Record::Vertices(Vertices {
            positions: vec![m, m + DVec3::X, m + DVec3::new(1.0, 1.0, 0.0), m + DVec3::Y],
            normals: None,
            uvs: None,
        }))?;
        w.write(&Record::Face(Face {
            indices: vec![0, 1, 2],
        }))?;
        w.write(&Record::Face(Face {
            indices: vec![0, 2, 3],
        }))?;
        w.write(&Record::Cylinder(Cylinder {
            p0: o + DVec3::new(3.5, 3.5, 0.0),
            p1: o + DVec3::new(3.5, 3.5, 2.7),
            radius: 0.05,
            capped: false,
        }))?;
        w.write(&Record::Sphere(Sphere {
            centre: o + DVec3::new(2.0, 2.0, 2.4),
            radius: 0.15,
        }))?;
        room += 1;
    }
    w.finish()?;
    eprintln!("genmog: {room} rooms, {} bytes", w.get_mut().n);
    Ok(())
}
