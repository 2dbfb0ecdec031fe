//! GPS navigation error (seed 003 section 9.2): the Selective Availability error as three
//! independent second-order Gauss-Markov processes in the local north, east and vertical
//! axes, with the parameters of Table 9.2.
//!
//! The axes are uncorrelated, as the seed assumes. Table 9.2's "horizontal position sigma"
//! of 37.3 m and its correlation of -0.3 do not describe the distance of the believed
//! position from the true one: they satisfy `sqrt(sigma_N^2 + sigma_E^2 + 2 rho sigma_N
//! sigma_E)`, the sigma of the sum of the two errors (digest section 3.2), while the rms
//! horizontal distance is `sqrt(sigma_N^2 + sigma_E^2)` = 44.6 m whatever the correlation.
//! That is what this model gives (and what a correlation would not change).
//!
//! The scale factor is eq 9.35's `c^2 = 4 beta sigma_v^3 / sigma_p` (0.0039, 0.0041 and
//! 0.0181 for north, east and vertical): the table's single `c^2 = 0.0021` matches none of
//! them (digest section 3.2), while eq 9.35 is what makes the stationary sigmas those of
//! the table, which is what the model is fitted to.

use volant_sim::random::{GaussMarkov2, GaussMarkov2Step, ProcessError};

/// Damping factor of every axis (Table 9.2).
pub const BETA: f64 = 0.55;
/// North position and velocity sigmas, m and m/s (Table 9.2).
pub const NORTH: (f64, f64) = (31.0, 0.38);
/// East position and velocity sigmas, m and m/s (Table 9.2).
pub const EAST: (f64, f64) = (32.0, 0.39);
/// Vertical position and velocity sigmas, m and m/s (Table 9.2).
pub const VERTICAL: (f64, f64) = (67.0, 0.82);

/// The three processes discretized at a time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsModel {
    /// North, east and vertical, in that order.
    pub axes: [GaussMarkov2Step; 3],
}

impl GpsModel {
    /// Table 9.2's processes at step `dt_s` (the seed does not give the GPS step; the
    /// simulation's is used).
    pub fn new(dt_s: f64) -> Result<Self, ProcessError> {
        let axis = |(p, v): (f64, f64)| GaussMarkov2::new(p, v, BETA)?.discretize(dt_s);
        Ok(Self {
            axes: [axis(NORTH)?, axis(EAST)?, axis(VERTICAL)?],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Digest section 3.2: omega_0 = sigma_v / sigma_p = 0.012258 (north), and c^2 from
    /// eq 9.35 is 0.003894 / 0.004078 / 0.018105 for north / east / vertical.
    #[test]
    fn table_9_2_parameters() {
        for ((p, v), c2) in [(NORTH, 0.003894), (EAST, 0.004078), (VERTICAL, 0.018105)] {
            let gm = GaussMarkov2::new(p, v, BETA).unwrap();
            assert!((gm.c2() - c2).abs() < 5e-7, "{}", gm.c2());
        }
        let n = GaussMarkov2::new(NORTH.0, NORTH.1, BETA).unwrap();
        assert!((n.omega0() - 0.012258).abs() < 1e-6);
        assert!(GpsModel::new(0.5).is_ok());
    }
}
