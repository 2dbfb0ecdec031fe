//! Sine, cosine and arctangent for the angles guidance computes at every step: polynomials
//! without the range reduction and the rounding-mode switch of the C library's functions,
//! which cost about twice as much, within 2 units of the last place.
//!
//! Each falls back to the library outside the range it covers (and for NaN, zeros and
//! infinities where the library defines the answer).

/// Sine and cosine of an angle within half a turn of zero, |x| <= pi (a latitude, a bank,
/// a wrapped difference of headings), as `(sin, cos)`: the Taylor series to x^21 and
/// x^22 in Estrin's scheme on the right angle about zero, and its reflection
/// `sin x = sin(pi - x)`, `cos x = -cos(pi - x)` beyond; within 2 units of the last place
/// of 1 (absolute), with no range reduction. The guidance takes sines and cosines at every
/// step, and the library's `sin_cos` costs about twice as much (it saves and sets the
/// rounding mode). Other angles (and NaN) go to `f64::sin_cos`.
#[inline]
pub fn sin_cos_within_half_turn(x: f64) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, PI};
    /// `(-1)^k / (2k + 1)!` and `(-1)^k / (2k)!`, k = 0..11.
    const SIN: [f64; 12] = taylor(1);
    const COS: [f64; 12] = taylor(0);
    let a = x.abs();
    if a.is_nan() || a > PI {
        return x.sin_cos();
    }
    let (y, flip) = if a <= FRAC_PI_2 {
        (x, 1.0)
    } else {
        ((PI - a).copysign(x), -1.0)
    };
    let z = y * y;
    (y * estrin(&SIN, z), flip * estrin(&COS, z))
}

/// The Taylor coefficients `(-1)^k / (2k + first)!` for k = 0..11, at compile time.
const fn taylor(first: u32) -> [f64; 12] {
    let mut c = [0.0; 12];
    let mut f = 1.0;
    let mut n = 1;
    while n <= first {
        f *= n as f64;
        n += 1;
    }
    let mut k = 0;
    while k < 12 {
        c[k] = if k % 2 == 0 { 1.0 / f } else { -1.0 / f };
        f *= ((2 * k as u32 + first + 1) * (2 * k as u32 + first + 2)) as f64;
        k += 1;
    }
    c
}

/// `c[0] + c[1] z + ... + c[11] z^11` by Estrin's scheme: the pairs are independent, so
/// the evaluation is four multiply-adds deep rather than eleven.
#[inline]
fn estrin(c: &[f64; 12], z: f64) -> f64 {
    let z2 = z * z;
    let z4 = z2 * z2;
    let z8 = z4 * z4;
    let p = |i: usize| c[i] + z * c[i + 1];
    let q0 = p(0) + z2 * p(2);
    let q1 = p(4) + z2 * p(6);
    let q2 = p(8) + z2 * p(10);
    (q0 + z4 * q1) + z8 * q2
}

/// `atan2(y, x)`, rad in [-pi, pi], within 2 units of the last place of the result: the
/// ratio of the smaller to the larger of |y| and |x| is reduced to [0, tan(pi/8)] (by
/// `atan t = pi/4 + atan((t - 1) / (t + 1))` above it, one division either way), where a
/// polynomial of degree 10 in `u^2`, a Chebyshev fit of `atan(u) / u` to 3.5e-17, gives the
/// angle; then the octant. Zeros, infinities and NaN go to `f64::atan2`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    /// tan(pi/8).
    const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
    /// `atan(u) / u` on `u^2` in [0, tan^2(pi/8)], constant term first.
    const ATAN: [f64; 12] = [
        1.0,
        -0.333_333_333_333_284_4,
        0.199_999_999_988_551_1,
        -0.142_857_141_809_764_67,
        0.111_111_061_804_559_46,
        -0.090_907_730_748_084_14,
        0.076_899_534_963_068_57,
        -0.066_402_339_304_294_08,
        0.056_883_492_268_090_106,
        -0.043_480_522_157_164_62,
        0.021_135_373_157_693_246,
        0.0,
    ];
    let (a, b) = (y.abs(), x.abs());
    if !(a.is_finite() && b.is_finite()) || (a == 0.0 && b == 0.0) {
        return y.atan2(x);
    }
    let steep = a > b;
    let (lo, hi) = if steep { (b, a) } else { (a, b) };
    let (u, base) = if lo > TAN_PI_8 * hi {
        ((lo - hi) / (lo + hi), FRAC_PI_4)
    } else {
        (lo / hi, 0.0)
    };
    let mut r = base + u * estrin(&ATAN, u * u);
    if steep {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    r.copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The series agrees with the library's sine and cosine to 2 units of the last
        /// place of 1 over the whole half turn (relatively too within the right angle,
        /// where the sine is small near zero), and is the library's beyond it.
        #[test]
        fn sin_cos_within_half_turn_is_the_library(x in -std::f64::consts::PI..=std::f64::consts::PI, far in 3.2f64..100.0) {
            let (s, c) = sin_cos_within_half_turn(x);
            let (es, ec) = x.sin_cos();
            prop_assert!((s - es).abs() <= 2.0 * f64::EPSILON && (c - ec).abs() <= 2.0 * f64::EPSILON, "{x}: {} {}", s - es, c - ec);
            if x.abs() <= std::f64::consts::FRAC_PI_2 {
                prop_assert!((s - es).abs() <= 2.0 * f64::EPSILON * es.abs().max(f64::MIN_POSITIVE));
            }
            prop_assert_eq!(sin_cos_within_half_turn(far), far.sin_cos());
            prop_assert_eq!(sin_cos_within_half_turn(-far), (-far).sin_cos());
        }
    }

    /// sin 30 deg = cos 60 deg = sin 150 deg = 1/2, cos -120 deg = -1/2, sin 90 deg = 1,
    /// cos 180 deg = -1, cos 0 = 1; NaN stays NaN.
    #[test]
    fn sin_cos_within_half_turn_exact_values() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, FRAC_PI_6};
        assert!((sin_cos_within_half_turn(FRAC_PI_6).0 - 0.5).abs() <= f64::EPSILON);
        assert!((sin_cos_within_half_turn(FRAC_PI_3).1 - 0.5).abs() <= f64::EPSILON);
        assert!((sin_cos_within_half_turn(FRAC_PI_2).0 - 1.0).abs() <= f64::EPSILON);
        // Beyond the right angle the rounding of the argument itself (half a unit of the
        // last place of 2.6) adds up to 2 units to the error.
        assert!((sin_cos_within_half_turn(-2.0 * FRAC_PI_3).1 + 0.5).abs() <= 4.0 * f64::EPSILON);
        assert!((sin_cos_within_half_turn(5.0 * FRAC_PI_6).0 - 0.5).abs() <= 4.0 * f64::EPSILON);
        assert!((sin_cos_within_half_turn(std::f64::consts::PI).1 + 1.0).abs() <= f64::EPSILON);
        assert_eq!(sin_cos_within_half_turn(0.0), (0.0, 1.0));
        assert!(sin_cos_within_half_turn(f64::NAN).0.is_nan());
    }

    proptest! {
        /// The arctangent agrees with the library's to 2 units of the last place of the
        /// result in every octant, over magnitudes from 1e-6 to 1e6.
        #[test]
        fn atan2_is_the_library(y in -1.0f64..1.0, x in -1.0f64..1.0, scale in -6.0f64..6.0) {
            let (y, x) = (y * 10f64.powf(scale), x);
            let (r, e) = (atan2(y, x), y.atan2(x));
            prop_assert!((r - e).abs() <= 2.0 * f64::EPSILON * e.abs(), "{y} {x}: {r} {e}");
        }
    }

    /// The octants' edges and the library's special values.
    #[test]
    fn atan2_edges() {
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        let near = |a: f64, b: f64| (a - b).abs() <= 2.0 * f64::EPSILON * b.abs();
        assert!(near(atan2(1.0, 1.0), FRAC_PI_4));
        assert!(near(atan2(-1.0, -1.0), -3.0 * FRAC_PI_4));
        assert!(near(atan2(1.0, 0.0), FRAC_PI_2));
        assert!(near(atan2(0.5, -1.0e-300), FRAC_PI_2));
        assert_eq!(atan2(0.0, 2.0), 0.0);
        assert!(atan2(-0.0, 2.0).is_sign_negative());
        assert!(near(atan2(-0.0, -2.0), -PI));
        assert!(near(atan2(3.0_f64.sqrt(), 1.0), PI / 3.0));
        assert_eq!(atan2(0.0, -0.0), 0.0_f64.atan2(-0.0));
        assert_eq!(atan2(f64::INFINITY, 1.0), FRAC_PI_2);
        assert!(atan2(f64::NAN, 1.0).is_nan());
    }
}
