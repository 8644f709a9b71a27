//! A small seeded fuzz: mutated LM-63 files either fail with a located
//! error or convert and report; nothing panics, every number written is
//! finite.

use ies2lum::convert::{convert, LampNote, Options};

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

#[test]
fn mutated_files_convert_or_fail_cleanly() {
    let bases = [
        "IESNA:LM-63-2002\n[TEST] 1\n[MANUFAC] A\nTILT=INCLUDE\n2\n3\n0 45 90\n1 .9 .8\n1 -1 1 5 3 1 2 -0.2 -0.2 0.1\n1 1 10\n0 45 90 135 180\n90 180 270\n800 700 500 200 0\n800 650 420 150 0\n800 600 400 100 0\n",
        "IESNA:LM-63-1995\n[TEST] 1\nTILT=NONE\n1 1000 1 3 3 2 1 1 -1 -1\n0.9 1 100\n-90 0 90\n0 45 90\n1 5 1\n1 4 1\n0 1 0\n",
    ];
    let alphabet = b"0123456789-.,eE []\n\t";
    let mut rng = Rng(0x0123_4567_89AB_CDEF);
    let (mut converted, mut failed) = (0, 0);
    for round in 0..2000 {
        let mut b = bases[round % 2].as_bytes().to_vec();
        for _ in 0..1 + rng.next() % 3 {
            let i = (rng.next() as usize) % b.len();
            match rng.next() % 3 {
                0 => b[i] = alphabet[(rng.next() as usize) % alphabet.len()],
                1 => {
                    b.remove(i);
                }
                _ => b.insert(i, alphabet[(rng.next() as usize) % alphabet.len()]),
            }
        }
        let Ok(p) = lm63::Photometry::parse(&b, "f.ies") else {
            failed += 1;
            continue;
        };
        let _ = ies2lum::report::json("f.ies", &p, 1.0);
        let o = Options {
            lamp: LampNote::Chosen,
            name: "f".into(),
            ..Default::default()
        };
        match convert(&p, &o) {
            Ok(l) => {
                converted += 1;
                for tok in l.rad.split_whitespace().chain(l.dat.split_whitespace()) {
                    if let Ok(v) = tok.parse::<f64>() {
                        assert!(v.is_finite(), "{tok} in {}", l.rad);
                    }
                }
            }
            Err(e) => {
                failed += 1;
                assert!(e.to_string().starts_with("f.ies:"), "{e}");
            }
        }
    }
    assert!(
        converted > 200 && failed > 100,
        "{converted} converted, {failed} failed"
    );
}
