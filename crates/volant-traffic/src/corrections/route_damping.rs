//! Correction (9), the damping of route following.
//!
//! Reason: route following (eqs 8.3-8.5) steers the desired ground track by the lateral
//! distance alone, `Delta psi = 90 deg delta / r_t`, and the chapter 7 heading logic flies
//! it with `bank = k_psi (psi_d - psi)` (eq 7.8, k_psi = 1). Small errors about a segment
//! then obey, with `x` the track's angle from the segment, `V` the airspeed and the heading
//! lag `tau_psi = V / (g k_psi)`,
//!
//! ```text
//! tau_psi x'' + x' + (pi V / (2 r_t)) x = 0,
//! ```
//!
//! whose damping ratio is `zeta = 1 / (2 sqrt(tau_psi pi V / (2 r_t)))
//! = 1 / (2 sqrt(pi tan(phi_nom) / (2 k_psi)))`: with the 30 deg nominal bank, 0.525 at
//! every speed. Every capture and every segment transition therefore overshoots the
//! segment by about 0.07 turn radii (0.15 nm at 250 KIAS, 10,000 ft) and swings back.
//!
//! The correction adds the track-angle error to the intercept angle, `Delta psi = 90 deg
//! delta / r_t + c sin(x)` (then the 45 deg clamp of eq 8.4), which adds `c` to the
//! damping term: `tau_psi x'' + (1 + c) x' + ... = 0`. With
//! `c = 2 sqrt(pi tan(phi_nom) / (2 k_psi)) - 1` (0.905 at 30 deg) the loop is critically
//! damped. The steady state is unchanged (`x = 0` there), so the FTE offset of eq 8.6 is
//! flown as before; with a flight technical error the term damps the track's angle from
//! the one at which the offset moves (its rate over the speed), not from the segment, so
//! that the wander is followed as closely as the seed's law follows it (damping the track
//! angle itself held a piloted FTE at 300 kt to 78 % of its sigma).

use crate::lateral::K_PSI;
use std::f64::consts::PI;

/// The gain `c` on the sine of the track-angle error that makes route following critically
/// damped with nominal bank `nominal_bank_rad` (0 where the loop is already damped enough).
#[inline]
pub fn gain(nominal_bank_rad: f64) -> f64 {
    (2.0 * (PI * nominal_bank_rad.tan() / (2.0 * K_PSI)).sqrt() - 1.0).max(0.0)
}

/// The damping term of the intercept angle, rad: `c sin(track - segment bearing)`.
#[inline]
pub fn damping_term(gain: f64, track_rad: f64, segment_bearing_rad: f64) -> f64 {
    gain * (track_rad - segment_bearing_rad).sin()
}

/// The damping ratio of route following with nominal bank `nominal_bank_rad` and the
/// damping gain `gain` (0: the seed's law).
pub fn damping_ratio(nominal_bank_rad: f64, gain: f64) -> f64 {
    (1.0 + gain) / (2.0 * (PI * nominal_bank_rad.tan() / (2.0 * K_PSI)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use volant_math::units::RAD_PER_DEG;

    /// The seed's law has damping ratio 0.525 at the 30 deg nominal bank; the gain 0.905
    /// makes it 1; a bank so shallow that the loop is overdamped needs none.
    #[test]
    fn critical_damping() {
        let bank = 30.0 * RAD_PER_DEG;
        assert!((damping_ratio(bank, 0.0) - 0.5250).abs() < 1e-4);
        assert!((gain(bank) - 0.9046).abs() < 1e-4, "{}", gain(bank));
        assert!((damping_ratio(bank, gain(bank)) - 1.0).abs() < 1e-12);
        assert_eq!(gain(5.0 * RAD_PER_DEG), 0.0);
    }

    /// The term steers against the track's angle from the segment, and is zero on it.
    #[test]
    fn damping_term_sign() {
        let c = gain(30.0 * RAD_PER_DEG);
        assert_eq!(damping_term(c, 1.0, 1.0), 0.0);
        assert!(damping_term(c, 0.2, 0.0) > 0.0);
        assert!(damping_term(c, 6.2, 0.0) < 0.0);
    }
}
