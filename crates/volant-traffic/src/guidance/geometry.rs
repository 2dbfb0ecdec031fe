//! The basic algorithms of lateral guidance (seed 003 sections 8.1-8.5), on north-east
//! vectors in metres and angles in radians.
//!
//! Vectors between the aircraft and the fixes are rhumb-line vectors (eq 8.33 with the
//! rhumb bearing and distance of sections 8.5.4-8.5.5): for an aircraft on a segment's
//! rhumb line the vector to the leading fix lies along the segment exactly, so the lateral
//! distance is zero there. They are taken on the WGS-84 ellipsoid
//! ([`volant_math::RhumbPoint`]) rather than on the seed's sphere of the first point's
//! local radius: the aircraft flies on the ellipsoid, and the sphere would put an aircraft
//! on the line up to 0.7 % of the distance to the fix off it.
//!
//! Corrections of the printed equations, from the digest of the document (followed here,
//! each named where it acts): the intercept clamp of eq 8.4 takes the sign of the whole
//! angle (eq 8.4 as printed takes it from the lateral distance alone, wrong when the FTE
//! term dominates and 0/0 on the line); `l_turn` of eqs 8.11-8.12 is written
//! `1.3 r_t (1 - cos a)`, the same number without the `tan 90 deg * sin 180 deg` of a
//! reversal; the arctangent of section 8.5.4.1 is `atan2`.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use volant_math::units::{STANDARD_GRAVITY_M_S2, wrap_pi};

/// A north-east vector, m.
pub type Ne = [f64; 2];

/// Dot product.
#[inline]
pub fn dot(a: Ne, b: Ne) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Length. (A square root rather than `hypot`, which guards against overflow at a third of
/// the cost of a step: these vectors are at most a few thousand kilometres.)
#[inline]
pub fn norm(a: Ne) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// The bearing of a vector, rad, in (-pi, pi] (0 north, pi/2 east), by
/// [`volant_math::trig::atan2`] (a direct-to and a capture take one at every step).
#[inline]
pub fn bearing(a: Ne) -> f64 {
    volant_math::trig::atan2(a[1], a[0])
}

/// Eqs 8.19-8.21: the radius of a level turn at true airspeed `tas_m_s` and bank
/// `bank_rad`, `V^2 / (g sqrt(n^2 - 1))` with `n = 1 / cos(bank)`, i.e. `V^2 / (g tan(bank))`,
/// m. The seed does not say which bank: the nominal one (30 deg), since the present bank is
/// zero in straight flight.
#[inline]
pub fn turn_radius_m(tas_m_s: f64, bank_rad: f64) -> f64 {
    tas_m_s * tas_m_s / (STANDARD_GRAVITY_M_S2 * bank_rad.tan())
}

/// Eqs 8.1-8.2: the heading that flies ground track `track_d` when the wind turns the
/// ground track `track - heading` off the heading.
#[inline]
pub fn wind_corrected_heading(track_d: f64, track: f64, heading: f64) -> f64 {
    track_d - wrap_pi(track - heading)
}

/// The unit vector along `a` (a segment's direction, `R_s / |R_s|`).
#[inline]
pub fn unit(a: Ne) -> Ne {
    let l = norm(a);
    [a[0] / l, a[1] / l]
}

/// Eqs 8.22-8.23: the lateral distance of the aircraft from a segment (trailing to leading
/// fix) of unit direction `direction` ([`unit()`] of the segment vector, which a route holds:
/// this runs at every step), given the vector `to_leading` from the aircraft to the leading
/// fix: positive right of the segment, m.
#[inline]
pub fn lateral_distance(to_leading: Ne, direction: Ne) -> f64 {
    to_leading[0] * direction[1] - to_leading[1] * direction[0]
}

/// Eq 8.24: the distance to go along a segment of unit direction `direction` to its leading
/// fix, m (negative once past it).
#[inline]
pub fn distance_to_go(to_leading: Ne, direction: Ne) -> f64 {
    dot(to_leading, direction)
}

/// Eqs 8.3-8.6: the intercept angle `Delta psi` of route following at lateral distance
/// `lateral_m` with turn radius `radius_m` and lateral FTE offset `fte_m`: `90 deg delta /
/// r_t + 90 deg delta_FTE / r_t`, plus `damping_rad` (the route-damping correction's term,
/// 0 for the seed's law), clamped to +-45 deg (the clamp of the corrected eq 8.4). The
/// desired ground track is the segment bearing minus it (eq 8.5).
#[inline]
pub fn intercept_angle(lateral_m: f64, fte_m: f64, radius_m: f64, damping_rad: f64) -> f64 {
    (FRAC_PI_2 * (lateral_m + fte_m) / radius_m + damping_rad).clamp(-FRAC_PI_4, FRAC_PI_4)
}

/// Eqs 8.7-8.8 and 8.10: the angle between two vectors, rad in [0, pi] (0 for a zero
/// vector).
#[inline]
pub fn angle_between(a: Ne, b: Ne) -> f64 {
    let l = norm(a) * norm(b);
    if l == 0.0 {
        return 0.0;
    }
    (dot(a, b) / l).clamp(-1.0, 1.0).acos()
}

/// Eq 8.9: the segment transition distance before the leading fix, `margin r_t tan(a/2)`,
/// for the track change `a` at the fix, given `tan_half_turn` = tan(a/2) (which a route
/// computes once per fix: this is evaluated at every step). The printed eq 8.9 has no
/// margin although the text adds "a factor of 1.3"; the margin is a parameter (1.3 by
/// default).
#[inline]
pub fn transition_distance_m(radius_m: f64, tan_half_turn: f64, margin: f64) -> f64 {
    margin * radius_m * tan_half_turn
}

/// Eqs 8.10-8.12: the lateral distance from the segment at which to merge onto it, the
/// lateral distance a turn of radius `r_t` through the angle `a` between the velocity and
/// the segment covers, with the 1.3 margin: `1.3 r_t tan(a/2) sin a = 1.3 r_t (1 - cos a)`,
/// given `cos_angle` = cos a (eq 8.10 gives the cosine; the angle itself is not needed).
#[inline]
pub fn merge_distance_m(radius_m: f64, cos_angle: f64) -> f64 {
    1.3 * radius_m * (1.0 - cos_angle)
}

/// Section 8.4.4.1 (eq 8.18 and the test of Fig 8.20, which the text does not print): a
/// heading intercepts the segment when it closes on it, i.e. the intercept angle
/// `psi_t = psi_r - psi_d` turns toward the segment from the aircraft's side (right of the
/// segment, `delta > 0`: the heading is left of the segment's direction). A parallel heading
/// off the line never intercepts.
#[inline]
pub fn heading_intercepts(heading: f64, segment_bearing: f64, lateral_m: f64) -> bool {
    let psi_t = wrap_pi(segment_bearing - heading);
    lateral_m.signum() * psi_t.sin() > 0.0 || (lateral_m == 0.0 && psi_t.cos() > 0.0)
}

/// Section 8.4.1: the capture segment of a route for an aircraft whose vectors to the
/// route's fixes are `to_fixes` and whose segments have the unit directions `directions`
/// (`directions[i]` from fix `i` to fix `i + 1`). Criterion 1: the segments the aircraft is between the ends of
/// (behind the leading fix and ahead of the trailing one); criterion 2: of those, the
/// nearest laterally; criterion 3, when none qualifies (the aircraft well behind or ahead of
/// the route, or outside a corner): the segment with the nearest trailing fix. Ties go to
/// the lower index; a product of exactly zero does not qualify.
pub fn capture_segment(to_fixes: &[Ne], directions: &[Ne]) -> usize {
    let mut best: Option<(usize, f64)> = None;
    for (i, s) in directions.iter().enumerate() {
        let (trailing, leading) = (to_fixes[i], to_fixes[i + 1]);
        if dot(leading, *s) > 0.0 && dot(trailing, *s) < 0.0 {
            let d = lateral_distance(leading, *s).abs();
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((i, d));
            }
        }
    }
    if let Some((i, _)) = best {
        return i;
    }
    let mut nearest = (0, f64::INFINITY);
    for (i, v) in to_fixes.iter().take(directions.len()).enumerate() {
        let d = norm(*v);
        if d < nearest.1 {
            nearest = (i, d);
        }
    }
    nearest.0
}

/// Eqs 8.13-8.14: the distance of the dynamic fix before the leading fix for an aircraft
/// whose vector to the leading fix is `to_leading`, on a segment of unit direction
/// `direction`: the distance left on the segment less three turn radii, never negative (the
/// seed does not say what happens within three turn radii of the leading fix; the fix is
/// then the leading fix itself).
#[inline]
pub fn dynamic_fix_offset_m(to_leading: Ne, direction: Ne, radius_m: f64) -> f64 {
    (distance_to_go(to_leading, direction) - 3.0 * radius_m).max(0.0)
}

/// The track change at a fix beyond which the turn is a reversal: the transition is not
/// anticipated (its distance, eq 8.9, grows without bound toward 180 deg), the aircraft
/// passes the fix and then turns.
pub const REVERSAL_RAD: f64 = 150.0 * PI / 180.0;

#[cfg(test)]
mod tests {
    use super::*;
    use volant_math::units::{M_PER_FT, M_PER_NMI, M_S_PER_KT, RAD_PER_DEG};

    const NM: f64 = M_PER_NMI;

    /// Digest section 2.5.1: 300 ft/s at 30 deg bank gives 4,845 ft; 250 kt TAS gives
    /// 1.5775 nm, 300 kt 2.2715 nm, 450 kt 5.1109 nm (with g = 32.174 ft/s^2; Volant uses
    /// the exact standard gravity 9.80665 m/s^2 = 32.1740 ft/s^2).
    #[test]
    fn turn_radius_eq_8_19() {
        let b = 30.0 * RAD_PER_DEG;
        assert!((turn_radius_m(300.0 * M_PER_FT, b) / M_PER_FT - 4845.0).abs() < 0.5);
        for (kt, nm) in [(250.0, 1.5775), (300.0, 2.2715), (450.0, 5.1109)] {
            let r = turn_radius_m(kt * M_S_PER_KT, b) / NM;
            assert!((r - nm).abs() < 5e-4, "{kt} kt: {r} nm");
        }
        assert!((turn_radius_m(300.0 * M_PER_FT, 15.0 * RAD_PER_DEG) / NM - 1.7181).abs() < 5e-4);
    }

    /// Digest section 2.3.1 table (r_t = 1.5775 nm, northbound segment): the intercept
    /// angle and the desired ground track for lateral distances 0.1, 0.25, 0.5, 1.0 (clamped)
    /// and -0.3 nm; and the FTE heading bias of eq 8.6, 7.4168 deg for 0.13 nm and 39.9366
    /// deg for 0.7 nm.
    #[test]
    fn route_following_eqs_8_3_to_8_6() {
        let r = 1.5775 * NM;
        for (d_nm, dpsi_deg, track_deg) in [
            (0.1, 5.7052, 354.2948),
            (0.25, 14.2631, 345.7369),
            (0.5, 28.5261, 331.4739),
            (1.0, 45.0, 315.0),
            (-0.3, -17.1157, 17.1157),
        ] {
            let dpsi = intercept_angle(d_nm * NM, 0.0, r, 0.0);
            assert!(
                (dpsi / RAD_PER_DEG - dpsi_deg).abs() < 1e-4,
                "{d_nm}: {dpsi}"
            );
            let track = volant_math::units::wrap_two_pi(0.0 - dpsi) / RAD_PER_DEG;
            assert!((track - track_deg).abs() < 1e-4, "{d_nm}: {track}");
        }
        for (fte_nm, bias_deg) in [(0.13, 7.4168), (0.7, 39.9366)] {
            let bias = intercept_angle(0.0, fte_nm * NM, r, 0.0) / RAD_PER_DEG;
            assert!((bias - bias_deg).abs() < 1e-4, "{fte_nm}: {bias}");
        }
        // The corrected clamp: the FTE term can dominate with the sign of the whole angle.
        assert!((intercept_angle(0.1 * NM, -2.0 * NM, r, 0.0) + FRAC_PI_4).abs() < 1e-15);
        assert_eq!(intercept_angle(0.0, 0.0, r, 0.0), 0.0);
    }

    /// Digest section 2.3.2 table (r_t = 1.5775 nm): the transition distance of eq 8.9
    /// without and with the 1.3 margin, for track changes of 30 to 150 deg.
    #[test]
    fn transition_distance_eq_8_9() {
        let r = 1.5775 * NM;
        for (a, plain, margin) in [
            (30.0, 0.4227, 0.5495),
            (45.0, 0.6534, 0.8494),
            (60.0, 0.9108, 1.1840),
            (90.0, 1.5775, 2.0507),
            (120.0, 2.7323, 3.5520),
            (135.0, 3.8084, 4.9509),
            (150.0, 5.8873, 7.6535),
        ] {
            let x = a * RAD_PER_DEG;
            assert!(
                (transition_distance_m(r, (0.5 * x).tan(), 1.0) / NM - plain).abs() < 1e-4,
                "{a}"
            );
            assert!(
                (transition_distance_m(r, (0.5 * x).tan(), 1.3) / NM - margin).abs() < 1e-4,
                "{a}"
            );
        }
    }

    /// Digest section 2.4.2 (r_t = 1.5775 nm): l_turn = 1.3 r_t (1 - cos a) = 0.2747,
    /// 0.6007, 1.0254, 2.0507, 3.0761, 3.5008, 3.8268 and 4.1015 nm for a = 30 ... 180 deg; and
    /// it equals the printed 1.3 r_t tan(a/2) sin a where that is defined.
    #[test]
    fn merge_distance_eqs_8_10_to_8_12() {
        let r = 1.5775 * NM;
        for (a, nm) in [
            (30.0, 0.2747),
            (45.0, 0.6007),
            (60.0, 1.0254),
            (90.0, 2.0507),
            (120.0, 3.0761),
            (135.0, 3.5008),
            (150.0, 3.8268),
            (180.0, 4.1015),
        ] {
            let x = a * RAD_PER_DEG;
            assert!((merge_distance_m(r, x.cos()) / NM - nm).abs() < 1e-4, "{a}");
            if a < 180.0 {
                let printed = 1.3 * r * (0.5 * x).tan() * x.sin();
                assert!((merge_distance_m(r, x.cos()) - printed).abs() < 1e-6, "{a}");
            }
        }
        // The angle between the velocity and the segment (eq 8.10).
        assert!((angle_between([1.0, 0.0], [0.0, 5.0]) - FRAC_PI_2).abs() < 1e-15);
        assert!((angle_between([1.0, 0.0], [-3.0, 0.0]) - PI).abs() < 1e-15);
    }

    /// Digest section 2.5.2: for a northbound segment, an aircraft 1 nm east of the line
    /// (to the leading fix: 5 nm north, 1 nm west) is 1 nm right; 5 nm to go.
    #[test]
    fn lateral_distance_and_distance_to_go_eqs_8_22_to_8_24() {
        let seg = unit([10.0 * NM, 0.0]);
        let to_leading = [5.0 * NM, -NM];
        assert!((lateral_distance(to_leading, seg) - NM).abs() < 1e-9);
        assert!((distance_to_go(to_leading, seg) - 5.0 * NM).abs() < 1e-9);
        // West of the line: left, negative.
        assert!((lateral_distance([5.0 * NM, 1.0 * NM], seg) + NM).abs() < 1e-9);
    }

    /// Digest section 2.4.1 test vectors (flat, nm): the route (0,0) -> (10,0) -> (10,10)
    /// -> (20,10) with the aircraft at (12, 5): segment 1 is behind it (both products
    /// negative, -120 and -20), segments 2 and 3 qualify (-50/+50, -20/+80) with lateral
    /// distances -2 and -5 nm, so criterion 2 picks segment 2 (index 1). Outside the corner
    /// of (0,0) -> (10,0) -> (10,10) at (12, -2) no segment qualifies, and the nearest
    /// trailing fix (2.828 nm against 12.166 nm) picks segment 2 (index 1).
    #[test]
    fn capture_segment_section_8_4_1() {
        let fixes = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [20.0, 10.0]];
        let segments: Vec<Ne> = fixes
            .windows(2)
            .map(|w| [w[1][0] - w[0][0], w[1][1] - w[0][1]])
            .collect();
        let to = |p: Ne| -> Vec<Ne> { fixes.iter().map(|f| [f[0] - p[0], f[1] - p[1]]).collect() };
        let v = to([12.0, 5.0]);
        assert_eq!(dot(v[0], segments[0]), -120.0);
        assert_eq!(dot(v[1], segments[0]), -20.0);
        assert_eq!(
            (dot(v[1], segments[1]), dot(v[2], segments[1])),
            (-50.0, 50.0)
        );
        assert_eq!(
            (dot(v[2], segments[2]), dot(v[3], segments[2])),
            (-20.0, 80.0)
        );
        let directions: Vec<Ne> = segments.iter().map(|s| unit(*s)).collect();
        assert!((lateral_distance(v[2], directions[1]) + 2.0).abs() < 1e-12);
        assert!((lateral_distance(v[3], directions[2]) + 5.0).abs() < 1e-12);
        assert_eq!(capture_segment(&v, &directions), 1);
        let v = to([12.0, -2.0]);
        assert_eq!(capture_segment(&v[..3], &directions[..2]), 1);
        assert!((norm(v[1]) - 8f64.sqrt()).abs() < 1e-12);
    }

    /// Section 8.4.4.1: right of a northbound segment a north-westerly heading intercepts,
    /// a north-easterly one or a parallel one does not; on the left, the mirror.
    #[test]
    fn intercept_warning_section_8_4_4_1() {
        let d = RAD_PER_DEG;
        assert!(heading_intercepts(315.0 * d, 0.0, 1.0));
        assert!(!heading_intercepts(45.0 * d, 0.0, 1.0));
        assert!(!heading_intercepts(0.0, 0.0, 1.0));
        assert!(heading_intercepts(45.0 * d, 0.0, -1.0));
        assert!(heading_intercepts(100.0 * d, 0.0, -1.0));
        assert!(!heading_intercepts(260.0 * d, 0.0, -1.0));
    }

    /// Eqs 8.1-8.2: a wind that drifts the track 5 deg right of the heading needs a heading
    /// 5 deg left of the desired track.
    #[test]
    fn wind_bias_eqs_8_1_8_2() {
        let d = RAD_PER_DEG;
        let h = wind_corrected_heading(90.0 * d, 95.0 * d, 90.0 * d);
        assert!((h - 85.0 * d).abs() < 1e-12);
        // Across north: track 2 deg, heading 358 deg: a bias of +4 deg, not -356.
        let h = wind_corrected_heading(0.0, 2.0 * d, 358.0 * d);
        assert!((h + 4.0 * d).abs() < 1e-12);
    }
}
