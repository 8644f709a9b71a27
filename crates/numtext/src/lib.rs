//! Exact number text shared by the toolchain's text writers (MOG's and
//! Radiance's): the fast path for the decimals CAD coordinates mostly are,
//! with a proof that it prints the shortest text that reads back exactly.
//! One crate so that `mog` and `radscene`, neither of which depends on the
//! other, print with one function.
//!
//! ```
//! let mut tmp = [0u8; 24];
//! let n = numtext::short_decimal(-12.5, &mut tmp).unwrap();
//! assert_eq!(&tmp[..n], b"-12.5");
//! assert!(numtext::short_decimal(1e-9, &mut tmp).is_none());
//! ```
#![warn(missing_docs)]

/// The text of `x` when it is a decimal of at most six places in
/// 1e-5 <= |x| < 1e9 (most coordinates CAD files hold), by integer
/// arithmetic; `None` for any other `x`, which takes the general printer.
///
/// Why this is the shortest text, the one the general printer writes: if
/// k / 10^6 == |x| in f64 for an integer k < 10^15, the decimal D = k·10^-6
/// reads back as x (k and 10^6 are exact in f64 and the division rounds
/// correctly, as a correct reader rounds D). D has at most 15 significant
/// digits, and two different decimals of at most 15 digits never read back
/// as the same f64 (10^15 < 2^52: DBL_DIG is 15). So every text that reads
/// back as x and is no longer than D is D: the shortest digits are D's, with
/// its trailing zeros dropped. |x| >= 1e-5 and < 1e9 keeps the plain
/// notation. The tests here compare it with Rust's `{}`, and the writers' own tests
/// with their general printers.
#[inline]
pub fn short_decimal(x: f64, tmp: &mut [u8; 24]) -> Option<usize> {
    let a = x.abs();
    if !(1e-5..1e9).contains(&a) {
        return None;
    }
    // Any integer k with k / 10^6 == a proves the text (below), however
    // it was found: adding 0.5 and truncating is one instruction where
    // `round` is a call into libm.
    let k = (a * 1e6 + 0.5) as u64;
    if k as f64 / 1e6 != a {
        return None;
    }
    // Whole part and six places apart: short chains of small divisions.
    let (whole, mut frac) = ((k / 1_000_000) as u32, (k % 1_000_000) as u32);
    let mut n = 0;
    if x < 0.0 {
        tmp[0] = b'-';
        n = 1;
    }
    // Digits written in place (no copies of a varying length: each would
    // be a call to memcpy).
    let len = 1 + [9, 99, 999, 9_999, 99_999, 999_999, 9_999_999, 99_999_999]
        .iter()
        .filter(|&&b| whole > b)
        .count();
    let mut w = whole;
    for c in tmp[n..n + len].iter_mut().rev() {
        *c = b'0' + (w % 10) as u8;
        w /= 10;
    }
    n += len;
    if frac != 0 {
        tmp[n] = b'.';
        let places = &mut tmp[n + 1..n + 7];
        for c in places.iter_mut().rev() {
            *c = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        let keep = places.iter().rposition(|&c| c != b'0').map_or(0, |i| i + 1);
        n += 1 + keep;
    }
    Some(n)
}

/// The text [`short_decimal`] writes for the number `token` spells, as a
/// part of the token, and the number's value, both from one pass over the
/// digits (no float printed, none read by the general algorithm): for a
/// plain decimal (`-`, digits, optionally `.` and digits) of at most nine
/// whole and six decimal places once leading and trailing zeros are
/// dropped, that is zero or at least 1e-5 in size. Dropping the zeros
/// must leave one run of the token (`0.250000` gives `0.25`, `007` gives
/// `7`); `None` for any other token (`+`, exponents, a negative zero,
/// `-07`, longer or smaller numbers), which takes the reader and the
/// printer. A token of this form is always a finite number.
///
/// Why the text is `short_decimal(token.parse())`: the token's value is
/// D = k·10^-6 for an integer k < 10^15; it reads as x, the f64 nearest D.
/// `short_decimal(x)` finds k again, since x·10^6 is within k·2^-52 < 0.25
/// of k, and writes D's digits without trailing zeros (see its proof),
/// which is what is returned here. x >= 1e-5 and x < 1e9 follow from D's
/// bounds because reading rounds monotonically. Zero is `0`, as the
/// writers print a positive zero. The value is x: D's digits m (< 10^15)
/// and 10^p (p <= 6) are exact in f64 and one division rounds correctly
/// (Clinger's fast path), as `f64::from_str` does. A coordinate copied
/// this way costs a fraction of reading it and printing it again.
///
/// ```
/// assert_eq!(numtext::canonical_decimal(b"-12.500000"), Some((&b"-12.5"[..], -12.5)));
/// assert_eq!(numtext::canonical_decimal(b"0.000"), Some((&b"0"[..], 0.0)));
/// assert_eq!(numtext::canonical_decimal(b"1e3"), None);
/// ```
#[inline]
pub fn canonical_decimal(token: &[u8]) -> Option<(&[u8], f64)> {
    match canonical_decimal_prefix(token) {
        Some((text, x, n)) if n == token.len() => Some((text, x)),
        _ => None,
    }
}

/// [`canonical_decimal`] of the number that starts `bytes`, for a reader
/// that scans a line once: the text, the value and the bytes the number
/// took. The caller checks that what follows ends a token (a blank, the
/// newline): `1.5e3` gives the text of `1.5`, three bytes, and the `e` is
/// no blank.
#[inline]
pub fn canonical_decimal_prefix(bytes: &[u8]) -> Option<(&[u8], f64, usize)> {
    // One loop a byte: faster here than eight bytes at a time
    // (`leading_digits`), for numbers of a few digits on either side.
    let neg = bytes.first() == Some(&b'-');
    let body = &bytes[usize::from(neg)..];
    // m: every digit read; sig: the digits up to the last non-zero one
    // (the text's significand), `places` of them after the point.
    let (mut m, mut i) = (0u64, 0);
    while i < body.len() && body[i].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add(u64::from(body[i] - b'0'));
        i += 1;
    }
    let whole_end = i;
    // Leading zeros of the whole part off, one `0` kept before a point.
    let mut lead = 0;
    while lead + 1 < whole_end && body[lead] == b'0' {
        lead += 1;
    }
    if whole_end == 0 || whole_end - lead > 9 {
        return None;
    }
    let (mut sig, mut places, mut text_end) = (m, 0usize, whole_end);
    if i < body.len() && body[i] == b'.' {
        i += 1;
        let start = i;
        while i < body.len() && body[i].is_ascii_digit() {
            let d = body[i] - b'0';
            m = m.wrapping_mul(10).wrapping_add(u64::from(d));
            i += 1;
            if d != 0 {
                places = i - start;
                if places > 6 {
                    return None;
                }
                (sig, text_end) = (m, i);
            }
        }
        if i == start {
            return None;
        }
    }
    let used = usize::from(neg) + i;
    if sig == 0 {
        // Zero: `0`, never `-0` (the writers differ on a negative zero).
        return if neg {
            None
        } else {
            Some((&body[lead..lead + 1], 0.0, used))
        };
    }
    // Below 1e-5 the writers switch to exponents.
    if places == 6 && sig < 10 {
        return None;
    }
    const POW10: [f64; 7] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6];
    let v = sig as f64 / POW10[places];
    if neg {
        // The sign must stay next to the digits kept.
        return (lead == 0).then(|| (&bytes[..1 + text_end], -v, used));
    }
    Some((&body[lead..text_end], v, used))
}

/// The leading run of ASCII digits of `bytes`: its value and its length.
/// The value is exact for runs of up to 19 digits (callers refuse longer
/// ones by the length). Eight bytes are looked at a time (SWAR: a digit's
/// byte less `0` is below 10 in every lane), so a face line's indices cost
/// a few instructions each rather than a branch a byte.
///
/// ```
/// assert_eq!(numtext::leading_digits(b"123456 7"), (123456, 6));
/// assert_eq!(numtext::leading_digits(b"x"), (0, 0));
/// ```
#[inline]
pub fn leading_digits(bytes: &[u8]) -> (u64, usize) {
    let (mut v, mut n) = (0u64, 0usize);
    while let Some(w) = bytes.get(n..n + 8) {
        let w = u64::from_le_bytes(w.try_into().unwrap_or([0; 8]));
        let t = w ^ 0x3030_3030_3030_3030;
        // High bit set in each lane that is no digit (t >= 10 there).
        let bad = (t.wrapping_add(0x7676_7676_7676_7676) | t) & 0x8080_8080_8080_8080;
        let k = (bad.trailing_zeros() / 8) as usize;
        if k == 0 {
            return (v, n);
        }
        // The k digits to the top lanes (the lanes below become zeros:
        // leading zeros), then pairs, quads and octets of lanes combined.
        let d = t << (8 * (8 - k));
        let d = (d & 0x0F0F_0F0F_0F0F_0F0F).wrapping_mul(2561) >> 8;
        let d = (d & 0x00FF_00FF_00FF_00FF).wrapping_mul(6_553_601) >> 16;
        let d = (d & 0x0000_FFFF_0000_FFFF).wrapping_mul(42_949_672_960_001) >> 32;
        v = v.wrapping_mul(POW10_U64[k]).wrapping_add(d);
        n += k;
        if k < 8 {
            return (v, n);
        }
    }
    while let Some(&c @ b'0'..=b'9') = bytes.get(n) {
        v = v.wrapping_mul(10).wrapping_add(u64::from(c - b'0'));
        n += 1;
    }
    (v, n)
}

const POW10_U64: [u64; 20] = {
    let mut t = [1u64; 20];
    let mut i = 1;
    while i < 20 {
        t[i] = t[i - 1] * 10;
        i += 1;
    }
    t
};

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn short_decimals_are_rusts_text(k in -999_999_999_999_999i64..999_999_999_999_999, places in 0u32..=8) {
            let x = k as f64 / 10f64.powi(places as i32);
            let mut tmp = [0u8; 24];
            if let Some(n) = short_decimal(x, &mut tmp) {
                prop_assert_eq!(std::str::from_utf8(&tmp[..n]).unwrap(), format!("{}", x + 0.0));
            }
        }
    }

    #[test]
    fn the_domain_is_six_places_in_1e_5_to_1e9() {
        let mut tmp = [0u8; 24];
        for (x, want) in [
            (0.00001, Some("0.00001")),
            (123456.654321, Some("123456.654321")),
            (-3.0, Some("-3")),
            (0.0000001, None),
            (1e9, None),
            (0.1234567, None),
        ] {
            let got =
                short_decimal(x, &mut tmp).map(|n| String::from_utf8(tmp[..n].to_vec()).unwrap());
            assert_eq!(got.as_deref(), want, "{x}");
        }
    }

    proptest! {
        #[test]
        fn canonical_text_is_the_short_text_of_the_value(
            neg in any::<bool>(),
            lead in 0usize..3,
            whole in "[0-9]{0,10}",
            point in any::<bool>(),
            frac in "[0-9]{0,9}",
            trail in 0usize..3,
        ) {
            let mut t = String::new();
            if neg { t.push('-'); }
            t.push_str(&"0".repeat(lead));
            t.push_str(&whole);
            if point {
                t.push('.');
                t.push_str(&frac);
                t.push_str(&"0".repeat(trail));
            }
            let got = canonical_decimal(t.as_bytes()).map(|(c, v)| (c.to_vec(), v));
            match t.parse::<f64>() {
                Ok(x) => {
                    let mut want = [0u8; 24];
                    let short = if x == 0.0 && x.is_sign_positive() {
                        Some(b"0".to_vec())
                    } else {
                        short_decimal(x, &mut want).map(|n| want[..n].to_vec())
                    };
                    if let Some((g, v)) = &got {
                        prop_assert_eq!(Some(g.clone()), short, "{}", t);
                        prop_assert_eq!(v.to_bits(), x.to_bits(), "{} value", t);
                    } else {
                        // Refused only outside the domain: nine whole and
                        // six decimal places, zero or at least 1e-5.
                        let a = x.abs();
                        let lead_zeros_after_sign = neg && t.len() > 2 && t.as_bytes()[1] == b'0' && t.as_bytes()[2].is_ascii_digit();
                        let in_domain = !(lead_zeros_after_sign || x == 0.0 && x.is_sign_negative())
                            && (x == 0.0 || (1e-5..1e9).contains(&a))
                            && t.split('.').nth(1).is_none_or(|f| f.trim_end_matches('0').len() <= 6)
                            && !t.is_empty() && !t.ends_with('.') && t != "-" && !t.starts_with("-.") && !t.starts_with('.');
                        prop_assert!(!in_domain, "{} refused", t);
                    }
                }
                Err(_) => prop_assert!(got.is_none(), "{} is no number", t),
            }
        }
    }

    #[test]
    fn canonical_examples() {
        for (t, want) in [
            ("0.010000", Some("0.01")),
            ("000", Some("0")),
            ("0.000", Some("0")),
            ("-0.000", None),
            ("-5", Some("-5")),
            ("-05", None),
            ("-0.5", Some("-0.5")),
            ("00.50", Some("0.5")),
            ("0.0000100", Some("0.00001")),
            ("12.000", Some("12")),
            ("5.", None),
            (".5", None),
            ("+5", None),
            ("1e3", None),
            ("0.00001", Some("0.00001")),
            ("0.000009", None),
            ("999999999.999999", Some("999999999.999999")),
            ("1000000000", None),
            ("1.2345678", None),
            ("1.2345670", Some("1.234567")),
            ("", None),
            ("-", None),
        ] {
            let got = canonical_decimal(t.as_bytes()).map(|(b, v)| {
                assert_eq!(v, t.parse::<f64>().unwrap(), "{t}");
                String::from_utf8(b.to_vec()).unwrap()
            });
            assert_eq!(got.as_deref(), want, "{t}");
        }
    }

    proptest! {
        #[test]
        fn leading_digits_are_the_run_of_digits(digits in "[0-9]{0,19}", tail in "[ a-z\\n/.-]{0,10}") {
            let t = format!("{digits}{tail}");
            let (v, n) = leading_digits(t.as_bytes());
            prop_assert_eq!(n, digits.len());
            if !digits.is_empty() {
                prop_assert_eq!(v, digits.parse::<u64>().unwrap());
            }
        }
    }
}
