//! Exact unit conversion constants.
//!
//! Volant works in SI inside every library. These constants convert at the edges: file
//! formats that declare imperial units, CLI flags that name them, and tests that quote a
//! document's number (seed 003 is written in feet, knots, pounds and degrees Rankine).
//! Every value here is exact by definition (international foot of 1959, international
//! nautical mile, avoirdupois pound with standard gravity), not a rounded approximation.

/// Standard acceleration of gravity, m/s^2 (exact, CGPM 1901).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.806_65;

/// Metres per international foot (exact).
pub const M_PER_FT: f64 = 0.3048;
/// Metres per international nautical mile (exact).
pub const M_PER_NMI: f64 = 1852.0;
/// Metres per second per knot (exact: 1852 m per 3600 s).
pub const M_S_PER_KT: f64 = 1852.0 / 3600.0;
/// Metres per second per foot per minute (exact).
pub const M_S_PER_FT_MIN: f64 = M_PER_FT / 60.0;
/// Metres per statute mile (exact).
pub const M_PER_MI: f64 = 1609.344;
/// Kilograms per avoirdupois pound (exact).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Newtons per pound-force (exact: one pound mass under standard gravity).
pub const N_PER_LBF: f64 = KG_PER_LB * STANDARD_GRAVITY_M_S2;
/// Kilograms per slug (exact: one lbf accelerates one slug at 1 ft/s^2).
pub const KG_PER_SLUG: f64 = N_PER_LBF / M_PER_FT;
/// Kelvin per degree Rankine (exact).
pub const K_PER_DEG_R: f64 = 5.0 / 9.0;
/// Pascals per pound-force per square foot (exact).
pub const PA_PER_PSF: f64 = N_PER_LBF / (M_PER_FT * M_PER_FT);
/// Pascals per inch of mercury (conventional, 0 degC: 3386.389 Pa).
pub const PA_PER_INHG: f64 = 3386.389;
/// Kilograms per cubic metre per slug per cubic foot (exact).
pub const KG_M3_PER_SLUG_FT3: f64 = KG_PER_SLUG / (M_PER_FT * M_PER_FT * M_PER_FT);
/// Newton-metres per foot-pound-force (exact).
pub const NM_PER_FTLBF: f64 = N_PER_LBF * M_PER_FT;
/// Kilogram square metres per slug square foot (exact).
pub const KGM2_PER_SLUGFT2: f64 = KG_PER_SLUG * M_PER_FT * M_PER_FT;
/// Metres per flight level (one flight level is 100 ft of pressure altitude).
pub const M_PER_FLIGHT_LEVEL: f64 = 100.0 * M_PER_FT;

/// Radians per degree.
pub const RAD_PER_DEG: f64 = std::f64::consts::PI / 180.0;
/// Degrees per radian.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Converts degrees to radians.
#[inline]
pub fn deg_to_rad(deg: f64) -> f64 {
    deg * RAD_PER_DEG
}

/// Converts radians to degrees.
#[inline]
pub fn rad_to_deg(rad: f64) -> f64 {
    rad * DEG_PER_RAD
}

/// Wraps an angle to (-pi, pi].
///
/// Angles within one turn of the range (the differences of wrapped angles, which is what
/// the control laws and the guidance wrap at every step) take one addition; others the
/// floating-point remainder, which costs tens of nanoseconds.
#[inline]
pub fn wrap_pi(angle_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let a = if angle_rad > -PI && angle_rad <= PI {
        angle_rad
    } else if angle_rad > PI && angle_rad <= 3.0 * PI {
        angle_rad - TAU
    } else if angle_rad <= -PI && angle_rad > -3.0 * PI {
        angle_rad + TAU
    } else {
        (angle_rad + PI).rem_euclid(TAU) - PI
    };
    if a <= -PI || a > PI { PI } else { a }
}

/// Wraps an angle to [0, 2 pi); as [`wrap_pi`], one addition within one turn of the range.
#[inline]
pub fn wrap_two_pi(angle_rad: f64) -> f64 {
    use std::f64::consts::TAU;
    let a = if (0.0..TAU).contains(&angle_rad) {
        angle_rad
    } else if (-TAU..0.0).contains(&angle_rad) {
        angle_rad + TAU
    } else if (TAU..2.0 * TAU).contains(&angle_rad) {
        angle_rad - TAU
    } else {
        angle_rad.rem_euclid(TAU)
    };
    if (0.0..TAU).contains(&a) || a.is_nan() {
        a
    } else {
        0.0
    }
}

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

#[cfg(test)]
mod tests {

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
    use super::*;

    /// The project's list of exact constants: lbf = 4.4482216152605 N,
    /// slug = 14.593902937206364 kg, degR = 5/9 K, kt = 1852/3600 m/s.
    #[test]
    fn derived_constants_match_their_definitions() {
        assert_eq!(N_PER_LBF, 4.448_221_615_260_5);
        assert!((KG_PER_SLUG - 14.593_902_937_206_364).abs() < 1e-12);
        assert_eq!(K_PER_DEG_R, 5.0 / 9.0);
        assert!((M_S_PER_KT - 0.514_444_444_444_444_4).abs() < 1e-15);
        // 1 slug/ft^3 = 515.378818 kg/m^3 (NIST SP 811 appendix B.8).
        assert!((KG_M3_PER_SLUG_FT3 - 515.378_818).abs() < 1e-5);
        // 1 psf = 47.88026 Pa (NIST SP 811 appendix B.8).
        assert!((PA_PER_PSF - 47.880_26).abs() < 1e-5);
    }

    #[test]
    fn wrapping_stays_in_range() {
        use std::f64::consts::PI;
        assert_eq!(wrap_pi(PI), PI);
        assert_eq!(wrap_pi(-PI), PI);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap_two_pi(-PI / 2.0) - 3.0 * PI / 2.0).abs() < 1e-15);
        assert_eq!(wrap_two_pi(0.0), 0.0);
        assert!(wrap_pi(f64::NAN).is_nan() && wrap_two_pi(f64::NAN).is_nan());
        assert_eq!(wrap_two_pi(-1e-300), 0.0);
    }

    /// Both wraps agree with the remainder they replace, to rounding, across many turns,
    /// and stay in range.
    #[test]
    fn wrapping_matches_the_remainder() {
        use std::f64::consts::{PI, TAU};
        let mut x = -1000.0_f64;
        while x < 1000.0 {
            let p = wrap_pi(x);
            let t = wrap_two_pi(x);
            assert!(p > -PI && p <= PI && (0.0..TAU).contains(&t), "{x}");
            let p_ref = (x + PI).rem_euclid(TAU) - PI;
            let t_ref = x.rem_euclid(TAU);
            assert!(
                (p - p_ref).abs() < 1e-12 || (p - p_ref).abs() > TAU - 1e-12,
                "{x}"
            );
            assert!(
                (t - t_ref).abs() < 1e-12 || (t - t_ref).abs() > TAU - 1e-12,
                "{x}"
            );
            x += 0.0137;
        }
    }
}
