//! A small, fast random stream per ray (SplitMix64 seeding a xoshiro256++
//! state), so that a ray's samples depend only on (seed, ray index) and not
//! on which thread traced it.

/// One ray's random stream.
pub struct Rng {
    s: [u64; 4],
}

fn splitmix(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// The stream for ray `index` of a run with `seed`.
    pub fn new(seed: u64, index: u64) -> Rng {
        let mut x = seed ^ index.wrapping_mul(0xD6E8_FEB8_6659_FD93).rotate_left(17);
        let _ = splitmix(&mut x);
        Rng {
            s: [
                splitmix(&mut x),
                splitmix(&mut x),
                splitmix(&mut x),
                splitmix(&mut x),
            ],
        }
    }

    /// The stream for sample `sample` of pixel (or sensor point) `pixel`:
    /// sample 0 is [`Rng::new`]`(seed, pixel)`, so a one-sample run and a
    /// point run draw the same numbers; later samples get their own seeds.
    pub fn for_sample(seed: u64, pixel: u64, sample: u32) -> Rng {
        if sample == 0 {
            return Rng::new(seed, pixel);
        }
        let mut x = u64::from(sample) ^ 0x5851_F42D_4C95_7F2D;
        Rng::new(seed ^ splitmix(&mut x), pixel)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let r = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        r
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = {
            let mut r = Rng::new(1, 5);
            (0..4).map(|_| r.next_u64()).collect()
        };
        let b: Vec<u64> = {
            let mut r = Rng::new(1, 5);
            (0..4).map(|_| r.next_u64()).collect()
        };
        let c: Vec<u64> = {
            let mut r = Rng::new(1, 6);
            (0..4).map(|_| r.next_u64()).collect()
        };
        assert_eq!(a, b);
        assert_ne!(a, c);
        let first = |mut r: Rng| r.next_u64();
        assert_eq!(first(Rng::for_sample(1, 5, 0)), a[0]);
        assert_ne!(first(Rng::for_sample(1, 5, 1)), a[0]);
        assert_ne!(
            first(Rng::for_sample(1, 5, 1)),
            first(Rng::for_sample(1, 5, 2))
        );
        let mut r = Rng::new(0, 0);
        let mean = (0..100_000).map(|_| r.next_f64()).sum::<f64>() / 100_000.0;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
    }
}
