//! Sampling: the maps from uniform numbers to directions the tracer uses.

use crate::rng::Rng;
use crate::scene::FTINY;
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// Shirley and Chiu's concentric map from the unit square to the unit disk
/// (Radiance's square2disk), which keeps strata compact.
pub fn square_to_disk(u: f64, v: f64) -> (f64, f64) {
    let a = 2.0 * u - 1.0;
    let b = 2.0 * v - 1.0;
    if a == 0.0 && b == 0.0 {
        return (0.0, 0.0);
    }
    let (r, phi) = if a * a > b * b {
        (a, (PI / 4.0) * (b / a))
    } else {
        (b, PI / 2.0 - (PI / 4.0) * (a / b))
    };
    (r * phi.cos(), r * phi.sin())
}

/// One sample of Radiance's Gaussian specular lobe (gaussamp): a tangent
/// offset of length `d = sqrt(-alpha2 ln r)` in a uniform direction of the
/// (u, v) plane. Returns the offset and `d`. Draws phi first, then r, as
/// rtrace does, so a sample sequence is the same wherever it is used.
pub(super) fn gauss_offset(rng: &mut Rng, alpha2: f64, u: DVec3, v: DVec3) -> (DVec3, f64) {
    let phi = TAU * rng.next_f64();
    let r1 = rng.next_f64();
    let d = if r1 <= FTINY {
        1.0
    } else {
        (alpha2 * -r1.ln()).sqrt()
    };
    ((u * phi.cos() + v * phi.sin()) * d, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_to_disk_stays_in_the_disk() {
        for i in 0..=20 {
            for j in 0..=20 {
                let (x, y) = square_to_disk(i as f64 / 20.0, j as f64 / 20.0);
                assert!(x * x + y * y <= 1.0 + 1e-12);
            }
        }
    }
}
