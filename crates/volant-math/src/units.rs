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

#[cfg(test)]
mod tests {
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
