//! VOR/DME navigation (seed 003 section 9.1): the position an aircraft believes it is at
//! when it measures its range and bearing from a station, and which station it uses.
//!
//! The measured range and bearing carry biases (eq 9.16): the station's (ground) and the
//! receiver's (airborne). The sigmas are those of FAA AC 90-45A as the seed quotes them:
//! DME ground 0.05 nm, DME airborne 0.25 nm or 1.5 % of the range (the larger), VOR ground
//! 0.95 deg, VOR airborne 1.5 deg. Biases are drawn once: a station's when the airspace is
//! built (unless the scenario gives them), an aircraft's when it is equipped; the airborne
//! DME bias is a unit normal drawn once and scaled by the range at each evaluation (the
//! digest's reading of a range-dependent sigma). Slant range is not modelled (section
//! 9.1.1).
//!
//! The position error is the exact one of eqs 9.5 and 9.10 ([`position_error`]); the
//! linearised eq 9.15 ([`position_error_linear`]) is kept for comparison (it differs by
//! 2 % of the error at a 1.5 deg bias).

use crate::guidance::geometry::{Ne, angle_between, norm};
use volant_math::RhumbPoint;
use volant_math::units::{M_PER_NMI, RAD_PER_DEG};

/// DME ground equipment, 1 sigma, m (AC 90-45A: 0.05 nm).
pub const DME_GROUND_SIGMA_M: f64 = 0.05 * M_PER_NMI;
/// DME airborne equipment, 1 sigma, m (AC 90-45A: 0.25 nm, or [`DME_AIRBORNE_FRACTION`]
/// of the range when larger).
pub const DME_AIRBORNE_SIGMA_M: f64 = 0.25 * M_PER_NMI;
/// DME airborne equipment, 1 sigma as a fraction of the range (AC 90-45A: 1.5 %).
pub const DME_AIRBORNE_FRACTION: f64 = 0.015;
/// VOR ground equipment, 1 sigma, rad (AC 90-45A: 0.95 deg).
pub const VOR_GROUND_SIGMA_RAD: f64 = 0.95 * RAD_PER_DEG;
/// VOR airborne equipment, 1 sigma, rad (AC 90-45A: 1.5 deg).
pub const VOR_AIRBORNE_SIGMA_RAD: f64 = 1.5 * RAD_PER_DEG;

/// A station's ground biases: the bearing bias in each quadrant of the compass rose around
/// it (Figure 9.2: north-east, south-east, south-west, north-west of the station, by the
/// bearing from it) and the range bias.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GroundBias {
    /// Bearing bias in each quadrant, rad, clockwise (the bearing reads this much more).
    pub bearing_rad: [f64; 4],
    /// Range bias, m (the range reads this much more).
    pub range_m: f64,
}

impl GroundBias {
    /// One bearing bias for the whole compass rose ("for now, it may be easier to only have
    /// one bias per VOR/DME", section 9.1.1).
    pub fn uniform(bearing_rad: f64, range_m: f64) -> Self {
        Self {
            bearing_rad: [bearing_rad; 4],
            range_m,
        }
    }

    /// Biases drawn with the AC 90-45A ground sigmas from two unit normals: one bearing
    /// bias for the whole rose.
    pub fn drawn(bearing_normal: f64, range_normal: f64) -> Self {
        Self::uniform(
            bearing_normal * VOR_GROUND_SIGMA_RAD,
            range_normal * DME_GROUND_SIGMA_M,
        )
    }

    /// The bearing bias for an aircraft whose vector from the station is `from_station`
    /// (north, east).
    fn bearing_for(&self, from_station: Ne) -> f64 {
        let q = match (from_station[0] >= 0.0, from_station[1] >= 0.0) {
            (true, true) => 0,
            (false, true) => 1,
            (false, false) => 2,
            (true, false) => 3,
        };
        self.bearing_rad[q]
    }
}

/// A VOR/DME station.
#[derive(Debug, Clone, PartialEq)]
pub struct Navaid {
    /// Its identifier.
    pub name: String,
    /// Where it is, prepared for rhumb lines.
    pub point: RhumbPoint,
    /// Its ground biases.
    pub bias: GroundBias,
}

/// An aircraft's DME bias.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DmeBias {
    /// Drawn: this many sigmas of `max(0.25 nm, 1.5 % of the range)`.
    Sigmas(f64),
    /// Given, m.
    Metres(f64),
}

/// An aircraft's receiver biases, drawn once (or given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirborneBias {
    /// VOR bearing bias, rad.
    pub bearing_rad: f64,
    /// DME bias.
    pub range: DmeBias,
}

impl Default for AirborneBias {
    fn default() -> Self {
        Self {
            bearing_rad: 0.0,
            range: DmeBias::Metres(0.0),
        }
    }
}

impl AirborneBias {
    /// Biases from two unit normals, with the AC 90-45A airborne sigmas.
    pub fn drawn(bearing_normal: f64, range_normal: f64) -> Self {
        Self {
            bearing_rad: bearing_normal * VOR_AIRBORNE_SIGMA_RAD,
            range: DmeBias::Sigmas(range_normal),
        }
    }

    /// The DME bias at range `range_m`, m.
    pub fn range_m(&self, range_m: f64) -> f64 {
        match self.range {
            DmeBias::Sigmas(z) => z * (DME_AIRBORNE_FRACTION * range_m).max(DME_AIRBORNE_SIGMA_M),
            DmeBias::Metres(m) => m,
        }
    }
}

/// Eqs 9.5 and 9.10: the error of the position measured from a station, north and east,
/// m, for the true vector `from_station` from the station to the aircraft (range `rho`,
/// bearing `B`), the range error `d_range_m` and the bearing error `d_bearing_rad`:
/// `(rho + d_rho) [cos(B + dB), sin(B + dB)] - rho [cos B, sin B]`. Zero at the station.
pub fn position_error(from_station: Ne, d_range_m: f64, d_bearing_rad: f64) -> Ne {
    let rho = norm(from_station);
    if rho < 1e-6 {
        return [0.0, 0.0];
    }
    let (cb, sb) = (from_station[0] / rho, from_station[1] / rho);
    let (sd, cd) = volant_math::trig::sin_cos_within_half_turn(d_bearing_rad);
    let r = rho + d_range_m;
    [
        r * (cb * cd - sb * sd) - from_station[0],
        r * (sb * cd + cb * sd) - from_station[1],
    ]
}

/// Eq 9.15: the linearised error, `[[cos B, -rho sin B], [sin B, rho cos B]] [d_rho, dB]`,
/// for range `rho_m` and bearing `bearing_rad` from the station.
pub fn position_error_linear(
    rho_m: f64,
    bearing_rad: f64,
    d_range_m: f64,
    d_bearing_rad: f64,
) -> Ne {
    let (sb, cb) = bearing_rad.sin_cos();
    [
        cb * d_range_m - rho_m * sb * d_bearing_rad,
        sb * d_range_m + rho_m * cb * d_bearing_rad,
    ]
}

/// The error of the position an aircraft with receiver biases `airborne` measures from
/// station `navaid`, north and east, m, given its true vector `from_station` from it.
pub fn measured_error(navaid: &Navaid, airborne: &AirborneBias, from_station: Ne) -> Ne {
    let rho = norm(from_station);
    let d_range = navaid.bias.range_m + airborne.range_m(rho);
    let d_bearing = navaid.bias.bearing_for(from_station) + airborne.bearing_rad;
    position_error(from_station, d_range, d_bearing)
}

/// Eqs 9.22-9.23 (with the four vectors the digest restores): of two candidate stations,
/// the one whose radial the segment lies along best: the larger dot product of the unit
/// vectors from the segment's trailing and leading fixes to it. `to_*` are the rhumb
/// vectors from the trailing and the leading fix to each candidate. True for the first
/// (ties go to it).
pub fn first_is_on_radial(
    trailing_to_first: Ne,
    leading_to_first: Ne,
    trailing_to_second: Ne,
    leading_to_second: Ne,
) -> bool {
    // The larger dot product of unit vectors is the smaller angle between them.
    angle_between(trailing_to_first, leading_to_first)
        <= angle_between(trailing_to_second, leading_to_second)
}

#[cfg(test)]
mod tests {
    use super::*;

    const NM: f64 = M_PER_NMI;

    /// Digest section 3.1.1 worked example: rho = 50 nm, B = 45 deg, dB = 1.5 deg,
    /// d_rho = 0.25 nm. Linear (eq 9.15): dx = -0.74882 nm, dy = 1.10238 nm; exact (eqs 9.5,
    /// 9.10): dx = -0.76552, dy = 1.09472.
    #[test]
    fn worked_example_eqs_9_5_9_10_9_15() {
        let b = 45.0 * RAD_PER_DEG;
        let v = [50.0 * NM * b.cos(), 50.0 * NM * b.sin()];
        let lin = position_error_linear(50.0 * NM, b, 0.25 * NM, 1.5 * RAD_PER_DEG);
        assert!((lin[0] / NM + 0.74882).abs() < 1e-5, "{}", lin[0] / NM);
        assert!((lin[1] / NM - 1.10238).abs() < 1e-5, "{}", lin[1] / NM);
        let exact = position_error(v, 0.25 * NM, 1.5 * RAD_PER_DEG);
        assert!((exact[0] / NM + 0.76552).abs() < 1e-5, "{}", exact[0] / NM);
        assert!((exact[1] / NM - 1.09472).abs() < 1e-5, "{}", exact[1] / NM);
        assert_eq!(position_error([0.0, 0.0], NM, 0.1), [0.0, 0.0]);
    }

    /// The combined VOR sigma sqrt(0.95^2 + 1.5^2) = 1.7755 deg puts an aircraft 50 nm
    /// out 1.5494 nm across the radial (digest section 3.1.1, linearised); the airborne DME sigma is
    /// 0.25 nm to 16.7 nm and 1.5 % of the range beyond.
    #[test]
    fn ac_90_45a_sigmas() {
        let s = (VOR_GROUND_SIGMA_RAD.powi(2) + VOR_AIRBORNE_SIGMA_RAD.powi(2)).sqrt();
        assert!((s / RAD_PER_DEG - 1.7755).abs() < 1e-4);
        let lin = position_error_linear(50.0 * NM, 0.0, 0.0, s);
        assert!((lin[1] / NM - 1.5494).abs() < 1e-4, "{}", lin[1] / NM);
        // The exact form: 50 nm sin(1.7755 deg).
        let e = position_error([50.0 * NM, 0.0], 0.0, s);
        assert!((e[1] / NM - 50.0 * s.sin()).abs() < 1e-9, "{}", e[1] / NM);
        let unit = AirborneBias::drawn(0.0, 1.0);
        assert!((unit.range_m(10.0 * NM) / NM - 0.25).abs() < 1e-12);
        assert!((unit.range_m(100.0 * NM) / NM - 1.5).abs() < 1e-12);
    }

    /// Figure 9.2's quadrants, by the bearing from the station; a positive bearing bias
    /// moves the measured position clockwise round the station.
    #[test]
    fn quadrant_biases_and_their_sense() {
        let n = Navaid {
            name: "X".into(),
            point: RhumbPoint {
                lat: 0.0,
                lon: 0.0,
                isometric: 0.0,
                arc: 0.0,
            },
            bias: GroundBias {
                bearing_rad: [0.01, 0.02, 0.03, 0.04],
                range_m: 0.0,
            },
        };
        let none = AirborneBias::default();
        for (v, k) in [
            ([1.0, 1.0], 0),
            ([-1.0, 1.0], 1),
            ([-1.0, -1.0], 2),
            ([1.0, -1.0], 3),
        ] {
            assert_eq!(n.bias.bearing_for(v), n.bias.bearing_rad[k]);
        }
        // North of the station, a clockwise bias reads the aircraft east of where it is.
        let e = measured_error(&n, &none, [10.0 * NM, 0.0]);
        assert!(e[1] > 0.0 && (e[1] - 10.0 * NM * 0.01f64.sin()).abs() < 1e-6);
    }

    /// A segment along a radial of the first station and across the second's picks the
    /// first, and the other way round.
    #[test]
    fn dot_product_rule_eqs_9_22_9_23() {
        // Segment from (0, 0) to (10, 0) nm east-north; first station at (30, 0.5), on the
        // segment's line extended; second at (5, 20), beside it.
        let (t, l) = ([0.0, 0.0], [10.0, 0.0]);
        let s1 = [30.0, 0.5];
        let s2 = [5.0, 20.0];
        let to = |from: Ne, s: Ne| [s[0] - from[0], s[1] - from[1]];
        assert!(first_is_on_radial(
            to(t, s1),
            to(l, s1),
            to(t, s2),
            to(l, s2)
        ));
        assert!(!first_is_on_radial(
            to(t, s2),
            to(l, s2),
            to(t, s1),
            to(l, s1)
        ));
    }
}
