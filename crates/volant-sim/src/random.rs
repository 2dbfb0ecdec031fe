//! Gauss-Markov error processes and reproducible random streams.
//!
//! The FAA Target Generation Facility aircraft dynamics model (seed 003) draws its navigation
//! and flight technical errors from Gauss-Markov processes driven by unit Gaussian white
//! noise. This module holds those processes, discretized exactly, and the random numbers
//! that drive them:
//!
//! - [`GaussMarkov2`]: the second-order process of seed 003 section 9.3 (eqs 9.24-9.25),
//!   `x'' + 2 beta omega0 x' + omega0^2 x = c w`, set by its stationary position sigma,
//!   velocity sigma and damping. It models the GPS selective-availability errors (one process
//!   each for North, East and Vertical, Table 9.2) and the flight technical errors of
//!   section 11.1 (eqs 11.1-11.2). [`GaussMarkov2::discretize`] gives the exact transition
//!   over a time step, [`GaussMarkov2Step`] (eqs 9.26-9.41), which draws the initial state
//!   (eqs 9.42-9.43) and advances it (eq 9.26).
//! - [`GaussMarkov1`]: the first-order process, discretized exactly over any increment of
//!   its independent variable. Section 9.4 models ILS localizer beam bending as a spatial
//!   first-order process in the distance from the transmitter (eq 9.46), so the increment is
//!   a distance and the decay rate is per unit distance (eqs 9.47-9.49).
//! - [`stream`] and [`normal`]: a random stream per entity (an aircraft) and purpose (`"gps"`,
//!   `"fte"`, ...), derived from a master seed alone, so a run gives the same numbers at any
//!   thread count and in any order of the entities, and adding an entity leaves the others'
//!   draws unchanged; and the unit normal draws the processes take.
//!
//! The processes take their unit normals as arguments rather than owning a generator, so a
//! caller decides which stream feeds which process, and tests can drive them with chosen
//! numbers.
//!
//! # Reading of the seed
//!
//! * Table 9.2 prints `c^2 = 0.0021` for the GPS processes, but eq 9.35,
//!   `c^2 = 4 beta sigma_v^3 / sigma_p`, gives 0.003894 (North), 0.004078 (East) and 0.018105
//!   (Vertical) from the same table's sigmas and damping; none is 0.0021. Eq 9.35 is used:
//!   it is the value that makes `sigma_p` and `sigma_v` the stationary sigmas (the
//!   continuous process's stationary variances are `c^2 / (4 beta omega0^3)` and
//!   `c^2 / (4 beta omega0)`). The table's `omega_I` is `omega1` (eq 9.30).
//! * Eqs 9.36-9.41 are implemented as printed. `Gamma` is upper triangular with
//!   `Gamma Gamma^T = Q`, a Cholesky-type factor of the step's noise covariance, and the
//!   stationary covariance `S = diag(sigma_p^2, sigma_v^2)` is kept exactly:
//!   `Phi S Phi^T + Q = S`.
//! * Section 9.4 gives the spatial process (eq 9.46) and its change of variable to time
//!   (eqs 9.47-9.49), but no discretization and no parameters. [`GaussMarkov1`] takes the
//!   exact transition of a first-order process with stationary sigma `sigma`:
//!   `x[k+1] = e^(-beta d) x[k] + sigma sqrt(1 - e^(-2 beta d)) w[k]` over an increment `d`.
//!   With `d = v dt` (eq 9.47) and a spatial rate `beta_B(s)` this is the time process of
//!   eq 9.49 with `beta_B(t) = v beta_B(s)` (eq 9.48). The sigma and the rate are the
//!   caller's.

use rand::RngExt;
use rand_distr::StandardNormal;
use rand_pcg::Pcg64Mcg;

/// Why a process cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProcessError {
    /// A parameter is NaN, infinite or outside its range.
    #[error("{parameter} = {value}: expected {expected}")]
    Parameter {
        /// The parameter (`sigma_p`, `beta`, `dt_s`, ...).
        parameter: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}

/// `Ok(value)` if `value` is finite and positive, else the error naming `parameter`.
fn positive(parameter: &'static str, value: f64) -> Result<f64, ProcessError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ProcessError::Parameter {
            parameter,
            value,
            expected: "a finite number > 0",
        })
    }
}

/// Second-order Gauss-Markov process (seed 003 eqs 9.24-9.25): stationary position sigma,
/// velocity sigma, damping.
///
/// `x'' + 2 beta omega0 x' + omega0^2 x = c w` with unit white noise `w`; the state is
/// `[x, v]` with `v = x'`. The natural frequency `omega0` (eq 9.29) and the noise scale `c`
/// (eq 9.35) follow from the sigmas and the damping so that the stationary standard
/// deviations of `x` and `v` are `sigma_p` and `sigma_v`. Units are the caller's:
/// `sigma_v` is in units of `sigma_p` per second when steps are in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov2 {
    sigma_p: f64,
    sigma_v: f64,
    beta: f64,
}

impl GaussMarkov2 {
    /// The process with stationary position sigma `sigma_p`, velocity sigma `sigma_v` (both
    /// finite and positive) and damping `beta`, underdamped: `0 < beta < 1` (section 9.3).
    ///
    /// # Errors
    ///
    /// [`ProcessError::Parameter`] naming a sigma that is not finite and positive, a `beta`
    /// outside (0, 1), or a pair of sigmas whose `omega0 = sigma_v / sigma_p` (eq 9.29) or
    /// `c^2` (eq 9.35) overflows or underflows.
    pub fn new(sigma_p: f64, sigma_v: f64, beta: f64) -> Result<Self, ProcessError> {
        positive("sigma_p", sigma_p)?;
        positive("sigma_v", sigma_v)?;
        if !(beta > 0.0 && beta < 1.0) {
            return Err(ProcessError::Parameter {
                parameter: "beta",
                value: beta,
                expected: "a damping factor in (0, 1) (underdamped)",
            });
        }
        let process = Self {
            sigma_p,
            sigma_v,
            beta,
        };
        // Eqs 9.39 and 9.41 divide c^2 by omega0^3 and omega0: keep both normal numbers.
        let omega0 = process.omega0();
        if !omega0.powi(3).is_normal() {
            return Err(ProcessError::Parameter {
                parameter: "sigma_v / sigma_p",
                value: omega0,
                expected: "a ratio whose cube is a normal f64 (about 1e-100 to 1e100)",
            });
        }
        let c2 = process.c2();
        if !c2.is_normal() {
            return Err(ProcessError::Parameter {
                parameter: "c^2 = 4 beta sigma_v^3 / sigma_p",
                value: c2,
                expected: "a normal f64 (sigmas of moderate size)",
            });
        }
        Ok(process)
    }

    /// Stationary standard deviation of the position `x`.
    pub fn sigma_p(&self) -> f64 {
        self.sigma_p
    }

    /// Stationary standard deviation of the velocity `v = x'`.
    pub fn sigma_v(&self) -> f64 {
        self.sigma_v
    }

    /// Damping factor, in (0, 1).
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Natural frequency `omega0 = sigma_v / sigma_p`, rad per unit time (eq 9.29).
    pub fn omega0(&self) -> f64 {
        self.sigma_v / self.sigma_p
    }

    /// Damped frequency `omega1 = (sigma_v / sigma_p) sqrt(1 - beta^2)`, rad per unit time
    /// (eq 9.30; Table 9.2's `omega_I`).
    pub fn omega1(&self) -> f64 {
        self.omega0() * (1.0 - self.beta * self.beta).sqrt()
    }

    /// Squared noise scale `c^2 = 4 beta sigma_v^3 / sigma_p` (eq 9.35).
    ///
    /// This is eq 9.35, which makes `sigma_p` and `sigma_v` the stationary sigmas. Table 9.2
    /// prints `c^2 = 0.0021` for the GPS processes, inconsistent with eq 9.35 and its own
    /// sigmas (0.003894 North, 0.004078 East, 0.018105 Vertical); eq 9.35 is followed.
    pub fn c2(&self) -> f64 {
        4.0 * self.beta * self.sigma_v.powi(3) / self.sigma_p
    }

    /// The exact transition over a time step `dt_s` (eqs 9.31-9.41).
    ///
    /// `Phi` is eqs 9.31-9.34, `Q` eqs 9.39-9.41 with `c^2` of eq 9.35, and `Gamma` eqs
    /// 9.36-9.38, all as printed. `Q11` (eq 9.39) is a small difference of numbers near
    /// `sigma_p^2` when `omega0 dt_s` is small: its relative accuracy is about
    /// `1e-16 / (beta (omega0 dt_s)^3)` (1e-9 for the GPS processes at 0.5 s), and the
    /// radicand `Q11 - Q12^2 / Q22` of eq 9.36 is taken as zero should rounding make it
    /// negative (for `omega0 dt_s` below about 1e-5, where its true value is below
    /// `1e-16 sigma_p^2`).
    ///
    /// # Errors
    ///
    /// [`ProcessError::Parameter`] for `dt_s` not finite and positive, or so small
    /// (`omega0 dt_s` below about 1e-15) or large that eqs 9.31-9.41 do not give a finite
    /// step with `Q22 > 0`.
    pub fn discretize(&self, dt_s: f64) -> Result<GaussMarkov2Step, ProcessError> {
        positive("dt_s", dt_s)?;
        let beta = self.beta;
        let omega0 = self.omega0();
        let omega1 = self.omega1();
        let c2 = self.c2();

        // Eqs 9.31-9.34.
        let decay = (-beta * omega0 * dt_s).exp();
        let (sin1, cos1) = (omega1 * dt_s).sin_cos();
        let phi11 = decay * (cos1 + beta * (omega0 / omega1) * sin1);
        let phi12 = (1.0 / omega1) * decay * sin1;
        let phi21 = -omega0 * omega0 * phi12;
        let phi22 = decay * (cos1 - beta * (omega0 / omega1) * sin1);

        // Eqs 9.39-9.41.
        let decay2 = (-2.0 * beta * omega0 * dt_s).exp();
        let (sin2, cos2) = (2.0 * omega1 * dt_s).sin_cos();
        let ratio2 = (omega0 / omega1) * (omega0 / omega1);
        let q11 = c2 / (4.0 * beta * omega0.powi(3))
            * (1.0
                - ratio2 * decay2 * (1.0 - beta * beta * cos2 + beta * (omega1 / omega0) * sin2));
        let q12 = c2 / (4.0 * omega1 * omega1) * (decay2 * (1.0 - cos2));
        let q22 = c2 / (4.0 * beta * omega0)
            * (1.0
                - ratio2 * decay2 * (1.0 - beta * beta * cos2 - beta * (omega1 / omega0) * sin2));

        // Eqs 9.36-9.38.
        let gamma22 = q22.sqrt();
        let gamma12 = q12 / gamma22;
        let gamma11 = (q11 - q12 * q12 / q22).max(0.0).sqrt();

        let phi = [[phi11, phi12], [phi21, phi22]];
        let q = [[q11, q12], [q12, q22]];
        let gamma = [[gamma11, gamma12], [0.0, gamma22]];
        let finite = phi
            .iter()
            .chain(&q)
            .chain(&gamma)
            .flatten()
            .all(|v| v.is_finite());
        if !(finite && q22 > 0.0) {
            return Err(ProcessError::Parameter {
                parameter: "dt_s",
                value: dt_s,
                expected: "a step for which eqs 9.31-9.41 give a finite transition with \
                           Q22 > 0 (omega0 * dt_s neither below about 1e-15 nor overflowing)",
            });
        }
        Ok(GaussMarkov2Step {
            phi,
            q,
            gamma,
            sigma_p: self.sigma_p,
            sigma_v: self.sigma_v,
        })
    }
}

/// The process discretized at one time step: `x_{k+1} = Phi x_k + Gamma w_k` (eq 9.26).
///
/// Built by [`GaussMarkov2::discretize`]. The state is `[x, v]`; `w_k` is a pair of
/// independent unit normals, drawn fresh each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov2Step {
    /// State transition `Phi` over the step (eqs 9.27, 9.31-9.34), row-major.
    pub phi: [[f64; 2]; 2],
    /// Covariance `Q` of the noise the step adds (eqs 9.39-9.41), symmetric.
    pub q: [[f64; 2]; 2],
    /// Noise input `Gamma` (eqs 9.28, 9.36-9.38): upper triangular, `Gamma Gamma^T = Q`.
    pub gamma: [[f64; 2]; 2],
    sigma_p: f64,
    sigma_v: f64,
}

impl GaussMarkov2Step {
    /// Eqs 9.42-9.43: the state drawn from the stationary covariance, given two unit normals:
    /// `[sigma_p w1, sigma_v w2]`.
    pub fn initial(&self, w1: f64, w2: f64) -> [f64; 2] {
        [self.sigma_p * w1, self.sigma_v * w2]
    }

    /// Eq 9.26: one step, given two fresh unit normals: `Phi x + Gamma [w1, w2]`.
    pub fn step(&self, x: [f64; 2], w1: f64, w2: f64) -> [f64; 2] {
        let [[p11, p12], [p21, p22]] = self.phi;
        let [[g11, g12], [_, g22]] = self.gamma;
        [
            p11 * x[0] + p12 * x[1] + g11 * w1 + g12 * w2,
            p21 * x[0] + p22 * x[1] + g22 * w2,
        ]
    }
}

/// First-order Gauss-Markov process with stationary sigma `sigma` and decay rate `beta` per
/// unit of the independent variable (time, or distance for the ILS beam bending of eqs
/// 9.46-9.49): `x_{k+1} = e^{-beta d} x_k + sigma sqrt(1 - e^{-2 beta d}) w_k` over an
/// increment `d`.
///
/// The transition is exact for any increment, so the steps need not be equal: a spatial
/// process stepped by the distance flown each time step (eq 9.47) decorrelates with
/// distance, not time, as section 9.4 requires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov1 {
    sigma: f64,
    beta: f64,
}

impl GaussMarkov1 {
    /// The process with stationary sigma `sigma` and decay rate `beta` (correlation length
    /// `1 / beta`), both finite and positive.
    ///
    /// # Errors
    ///
    /// [`ProcessError::Parameter`] naming `sigma` or `beta` if it is not finite and positive.
    pub fn new(sigma: f64, beta: f64) -> Result<Self, ProcessError> {
        Ok(Self {
            sigma: positive("sigma", sigma)?,
            beta: positive("beta", beta)?,
        })
    }

    /// Stationary standard deviation.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Decay rate per unit of the independent variable.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// The state drawn from the stationary distribution, given a unit normal: `sigma w`.
    pub fn initial(&self, w: f64) -> f64 {
        self.sigma * w
    }

    /// One step over `increment` of the independent variable, given a fresh unit normal:
    /// `e^{-beta d} x + sigma sqrt(1 - e^{-2 beta d}) w` with `d = |increment|`.
    ///
    /// Exact for any increment `>= 0`; an increment of 0 leaves `x` unchanged. A negative
    /// increment is taken by its magnitude: the stationary process is reversible, so a step
    /// back along the independent variable (an aircraft closing on the localizer, whose
    /// distance from the transmitter shrinks) has the same law as a step forward.
    pub fn step(&self, x: f64, increment: f64, w: f64) -> f64 {
        let d = increment.abs();
        let decay = (-self.beta * d).exp();
        // 1 - e^{-2 beta d}, without cancellation for small steps.
        let fresh = -(-2.0 * self.beta * d).exp_m1();
        decay * x + self.sigma * fresh.sqrt() * w
    }
}

/// FNV-1a 64-bit offset basis.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
/// FNV-1a 64-bit prime.
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;
/// Byte between entity and purpose in the hash; it never occurs in UTF-8, so
/// `("ab", "c")` and `("a", "bc")` hash different byte strings.
const SEPARATOR: u8 = 0xff;

/// FNV-1a 64 of `bytes`, continuing from `hash`.
fn fnv1a(mut hash: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(FNV_PRIME);
    }
    hash
}

/// One SplitMix64 output; advances `state`.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E3779B97F4A7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
    z ^ (z >> 31)
}

/// A reproducible random stream for one entity (e.g. an aircraft id) and one purpose (e.g.
/// `"gps"`, `"fte"`, `"vor"`), from a master seed: depends only on `(seed, entity, purpose)`,
/// so results are identical at any thread count and adding an entity does not change
/// another's draws.
///
/// The definition, fixed (a test pins its first output):
///
/// 1. `h` = FNV-1a 64 of the bytes of `entity`, a separator byte `0xFF` (never part of
///    UTF-8) and the bytes of `purpose`;
/// 2. a SplitMix64 generator started at `seed` gives one output `m`; a second SplitMix64
///    started at `m ^ h` gives two outputs, `hi` then `lo`;
/// 3. the stream is `Pcg64Mcg::new((hi << 64) | lo)` (the generator forces the state odd).
///
/// Std's `DefaultHasher` is not used: its output may change between Rust releases.
pub fn stream(seed: u64, entity: &str, purpose: &str) -> Pcg64Mcg {
    let mut hash = fnv1a(FNV_OFFSET, entity.as_bytes());
    hash = fnv1a(hash, &[SEPARATOR]);
    hash = fnv1a(hash, purpose.as_bytes());
    let mut seed_state = seed;
    let mut state = splitmix64(&mut seed_state) ^ hash;
    let hi = splitmix64(&mut state);
    let lo = splitmix64(&mut state);
    Pcg64Mcg::new((u128::from(hi) << 64) | u128::from(lo))
}

/// One standard normal draw ([`rand_distr::StandardNormal`], ziggurat).
pub fn normal(rng: &mut Pcg64Mcg) -> f64 {
    rng.sample(StandardNormal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::Rng;

    /// `|got - want| <= rel |want|`, with a message naming the quantity.
    fn assert_rel(what: &str, got: f64, want: f64, rel: f64) {
        assert!(
            (got - want).abs() <= rel * want.abs(),
            "{what}: got {got:e}, want {want:e} (relative error {:e})",
            ((got - want) / want).abs()
        );
    }

    /// One row of the reference table: sigma_p, sigma_v, beta, dt, then omega0, omega1, c2,
    /// phi11, phi12, phi21, phi22, Q11, Q12, Q22, gamma11, gamma12, gamma22.
    type Row = (&'static str, [f64; 4], [f64; 13]);

    /// The digest of seed 003, section 3.3 reference table (dt = 0.5 s unless noted).
    const TABLE: [Row; 7] = [
        (
            "piloted FTE",
            [0.7, 0.011944, 0.5, 0.5],
            [
                0.0170628571,
                0.0147768677,
                4.86834492e-06,
                0.999963711,
                0.497867156,
                -1.44949588e-04,
                0.991468675,
                2.01551989e-07,
                6.03362477e-07,
                2.41346467e-06,
                2.251939e-04,
                3.88380865e-04,
                1.55353296e-03,
            ],
        ),
        (
            "FMS FTE",
            [0.13, 1.444e-3, 0.5, 0.5],
            [
                0.0111076923,
                0.00961954372,
                4.63220982e-08,
                0.999984606,
                0.498611542,
                -6.15191051e-05,
                0.994446182,
                1.92205681e-09,
                5.75814878e-09,
                2.30326547e-08,
                2.19664138e-05,
                3.79411844e-05,
                1.5176513e-04,
            ],
        ),
        (
            "ILS FTE",
            [0.3, 0.06, 0.5, 0.5],
            [
                0.2,
                0.173205081,
                0.00144,
                0.995166585,
                0.475020417,
                -0.0190008167,
                0.900162501,
                5.55923519e-05,
                1.62463965e-04,
                6.50454103e-04,
                3.87475371e-03,
                6.37013623e-03,
                0.0255040017,
            ],
        ),
        (
            "GPS North",
            [31.0, 0.38, 0.55, 0.5],
            [
                0.0122580645,
                0.0102375022,
                0.00389414194,
                0.99998126,
                0.498315178,
                -7.48769112e-05,
                0.993262042,
                1.61436837e-04,
                4.834928e-04,
                1.93397857e-03,
                6.36899503e-03,
                0.0109942139,
                0.0439770232,
            ],
        ),
        (
            "GPS East",
            [32.0, 0.39, 0.55, 0.5],
            [
                0.0121875,
                0.0101785692,
                0.00407818125,
                0.999981475,
                0.498324873,
                -7.40187628e-05,
                0.993300807,
                1.69071362e-04,
                5.06362642e-04,
                2.02545819e-03,
                6.51775868e-03,
                0.0112512303,
                0.0450050907,
            ],
        ),
        (
            "GPS Vertical",
            [67.0, 0.82, 0.55, 0.5],
            [
                0.012238806,
                0.0102214182,
                0.0181046209,
                0.999981318,
                0.498317824,
                -7.46422153e-05,
                0.993272622,
                7.50557133e-04,
                2.24787564e-03,
                8.99153672e-03,
                0.0137328204,
                0.0237058385,
                0.0948237139,
            ],
        ),
        (
            "GPS North, dt = 1.0 s",
            [31.0, 0.38, 0.55, 1.0],
            [
                0.0122580645,
                0.0102375022,
                0.00389414194,
                0.999925207,
                0.99326339,
                -1.49247902e-04,
                0.986532172,
                1.28496392e-03,
                1.92092601e-03,
                3.84191089e-03,
                0.0180143172,
                0.0309911002,
                0.06198315,
            ],
        ),
    ];

    /// The digest of seed 003, section 3.3 reference table: omega0, omega1, c^2, Phi, Q and
    /// Gamma of all seven cases (piloted, FMS and ILS FTE, GPS North, East and Vertical at
    /// dt = 0.5 s, GPS North at dt = 1.0 s). The table prints 7 to 9 significant digits, so
    /// its rounding is below 1e-6 relative; the formulas agree to about 4e-9.
    #[test]
    fn reproduces_the_reference_table() {
        const REL: f64 = 1e-6;
        let names = [
            "omega0", "omega1", "c2", "phi11", "phi12", "phi21", "phi22", "Q11", "Q12", "Q22",
            "gamma11", "gamma12", "gamma22",
        ];
        for (case, [sigma_p, sigma_v, beta, dt], want) in TABLE {
            let gm = GaussMarkov2::new(sigma_p, sigma_v, beta).unwrap();
            let s = gm.discretize(dt).unwrap();
            let got = [
                gm.omega0(),
                gm.omega1(),
                gm.c2(),
                s.phi[0][0],
                s.phi[0][1],
                s.phi[1][0],
                s.phi[1][1],
                s.q[0][0],
                s.q[0][1],
                s.q[1][1],
                s.gamma[0][0],
                s.gamma[0][1],
                s.gamma[1][1],
            ];
            for ((name, g), w) in names.iter().zip(got).zip(want) {
                assert_rel(&format!("{case} {name}"), g, w, REL);
            }
            assert_eq!(s.q[1][0], s.q[0][1], "{case}: Q symmetric");
            assert_eq!(s.gamma[1][0], 0.0, "{case}: Gamma upper triangular");
        }
    }

    /// Eq 9.35 against Table 9.2's printed `c^2 = 0.0021`: the sigmas and damping of the same
    /// table give 0.003894, 0.004078 and 0.018105 (digest of seed 003, section 3.2).
    #[test]
    fn c2_follows_eq_9_35_not_table_9_2() {
        let c2 = |sp, sv| GaussMarkov2::new(sp, sv, 0.55).unwrap().c2();
        assert!((c2(31.0, 0.38) - 0.003894).abs() < 5e-7);
        assert!((c2(32.0, 0.39) - 0.004078).abs() < 5e-7);
        assert!((c2(67.0, 0.82) - 0.018105).abs() < 5e-7);
    }

    /// A step much longer than the envelope time constant `1 / (beta omega0)` forgets the
    /// state: `Phi -> 0`, `Q -> S = diag(sigma_p^2, sigma_v^2)` (digest of seed 003,
    /// section 3.3).
    #[test]
    fn long_step_forgets_the_state() {
        let gm = GaussMarkov2::new(31.0, 0.38, 0.55).unwrap();
        let s = gm.discretize(1e5).unwrap();
        assert!(s.phi.iter().flatten().all(|p| p.abs() < 1e-100));
        assert_rel("Q11", s.q[0][0], 31.0 * 31.0, 1e-12);
        assert_rel("Q22", s.q[1][1], 0.38 * 0.38, 1e-12);
        assert!(s.q[0][1].abs() < 1e-100);
        let x = s.step([1e3, 1e2], 0.0, 0.0);
        assert!(x[0].abs() < 1e-250 && x[1].abs() < 1e-250, "{x:?}");
    }

    proptest! {
        /// The stationary covariance is kept, `Phi S Phi^T + Q = S` with
        /// `S = diag(sigma_p^2, sigma_v^2)`, to 1e-9 of `sqrt(S_ii S_jj)`; and
        /// `Gamma Gamma^T = Q` to 1e-12 of `sqrt(Q_ii Q_jj)`, Gamma upper triangular.
        /// `omega0 dt` spans about 5e-4 to 2e3.
        #[test]
        fn keeps_the_stationary_covariance(
            sigma_p in 0.05f64..0.95,
            sigma_v in 0.05f64..0.95,
            beta in 0.05f64..0.95,
            dt in 0.01f64..100.0,
        ) {
            let gm = GaussMarkov2::new(sigma_p, sigma_v, beta).unwrap();
            let st = gm.discretize(dt).unwrap();
            let s = [sigma_p * sigma_p, sigma_v * sigma_v];
            let (phi, q, g) = (st.phi, st.q, st.gamma);
            for i in 0..2 {
                for j in 0..2 {
                    let pspt: f64 = (0..2).map(|k| phi[i][k] * s[k] * phi[j][k]).sum();
                    let want = if i == j { s[i] } else { 0.0 };
                    let scale = (s[i] * s[j]).sqrt();
                    prop_assert!(
                        (pspt + q[i][j] - want).abs() <= 1e-9 * scale,
                        "(Phi S Phi^T + Q)[{}][{}] = {:e}, want {:e}", i, j, pspt + q[i][j], want
                    );
                    let ggt: f64 = (0..2).map(|k| g[i][k] * g[j][k]).sum();
                    let qscale = (q[i][i] * q[j][j]).sqrt();
                    prop_assert!(
                        (ggt - q[i][j]).abs() <= 1e-12 * qscale,
                        "(Gamma Gamma^T)[{}][{}] = {:e}, Q = {:e}", i, j, ggt, q[i][j]
                    );
                }
            }
            prop_assert_eq!(g[1][0], 0.0);
        }

        /// The first-order step keeps the stationary variance:
        /// `e^{-2 beta d} sigma^2 + sigma^2 (1 - e^{-2 beta d}) = sigma^2`, read off the step's
        /// linear coefficients.
        #[test]
        fn first_order_keeps_the_stationary_variance(
            sigma in 0.01f64..100.0,
            beta in 1e-4f64..10.0,
            d in 0.0f64..1e3,
        ) {
            let gm = GaussMarkov1::new(sigma, beta).unwrap();
            let a = gm.step(1.0, d, 0.0);
            let b = gm.step(0.0, d, 1.0);
            prop_assert!((a - (-beta * d).exp()).abs() <= 1e-15);
            let var = a * a * sigma * sigma + b * b;
            prop_assert!((var - sigma * sigma).abs() <= 1e-14 * sigma * sigma);
        }
    }

    /// A seeded long run of GPS North (sigma_p = 31 m, sigma_v = 0.38 m/s, beta = 0.55) at
    /// dt = 0.5 s: the rms position and velocity are within 3 % of the sigmas. 2,000,000
    /// steps span about 2,000 envelope time constants `1 / (beta omega0)` = 148 s, so the
    /// rms has a statistical spread of about 0.6 %; the stream is seeded, so the result is
    /// fixed.
    #[test]
    fn long_run_rms_matches_the_sigmas() {
        let gm = GaussMarkov2::new(31.0, 0.38, 0.55).unwrap();
        let s = gm.discretize(0.5).unwrap();
        let mut rng = stream(2024, "test", "gps north");
        let mut x = s.initial(normal(&mut rng), normal(&mut rng));
        let n = 2_000_000;
        let (mut sum_p, mut sum_v) = (0.0, 0.0);
        for _ in 0..n {
            x = s.step(x, normal(&mut rng), normal(&mut rng));
            sum_p += x[0] * x[0];
            sum_v += x[1] * x[1];
        }
        let rms_p = (sum_p / f64::from(n)).sqrt();
        let rms_v = (sum_v / f64::from(n)).sqrt();
        assert_rel("rms position", rms_p, 31.0, 0.03);
        assert_rel("rms velocity", rms_v, 0.38, 0.03);
    }

    /// The first-order stationary variance on numbers, and a seeded long run: 1,000,000
    /// steps of 0.5 with beta = 0.1 (50,000 correlation lengths, a spread of about 0.6 % in
    /// the variance) give a variance within 3 % of sigma^2 and a mean within 0.03 sigma.
    #[test]
    fn first_order_variance_and_long_run() {
        let (sigma, beta, d): (f64, f64, f64) = (2.5, 0.1, 0.5);
        let e2 = (-2.0 * beta * d).exp();
        assert_rel(
            "formula",
            e2 * sigma * sigma + sigma * sigma * (1.0 - e2),
            sigma * sigma,
            1e-15,
        );
        let gm = GaussMarkov1::new(sigma, beta).unwrap();
        assert_rel("decay", gm.step(1.0, d, 0.0), (-beta * d).exp(), 1e-15);
        assert_rel(
            "noise",
            gm.step(0.0, d, 1.0),
            sigma * (1.0 - e2).sqrt(),
            1e-12,
        );

        let mut rng = stream(2024, "test", "beam bending");
        let mut x = gm.initial(normal(&mut rng));
        let n = 1_000_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            x = gm.step(x, d, normal(&mut rng));
            sum += x;
            sum2 += x * x;
        }
        let mean = sum / f64::from(n);
        let var = sum2 / f64::from(n) - mean * mean;
        assert!(mean.abs() < 0.03 * sigma, "mean {mean}");
        assert_rel("variance", var, sigma * sigma, 0.03);
    }

    /// An increment of 0 leaves the state unchanged, whatever the noise; a negative
    /// increment steps as its magnitude.
    #[test]
    fn first_order_zero_increment_is_identity() {
        let gm = GaussMarkov1::new(0.3, 1e-3).unwrap();
        for x in [-1.7, 0.0, 0.25, 1e6] {
            for w in [-3.0, 0.0, 2.5] {
                assert_eq!(gm.step(x, 0.0, w), x);
            }
        }
        assert_eq!(gm.step(0.4, -120.0, 0.7), gm.step(0.4, 120.0, 0.7));
        assert_eq!(gm.initial(-2.0), -0.6);
        assert_eq!((gm.sigma(), gm.beta()), (0.3, 1e-3));
    }

    /// The state is drawn from the stationary sigmas (eqs 9.42-9.43) and a step is
    /// `Phi x + Gamma w` (eq 9.26).
    #[test]
    fn initial_and_step_apply_the_equations() {
        let gm = GaussMarkov2::new(0.7, 0.011944, 0.5).unwrap();
        assert_eq!(
            (gm.sigma_p(), gm.sigma_v(), gm.beta()),
            (0.7, 0.011944, 0.5)
        );
        let s = gm.discretize(0.5).unwrap();
        assert_eq!(s.initial(2.0, -1.0), [1.4, -0.011944]);
        let (x, w) = ([0.3, -0.002], [0.5, -1.5]);
        let got = s.step(x, w[0], w[1]);
        for (i, g) in got.into_iter().enumerate() {
            let want: f64 = (0..2)
                .map(|k| s.phi[i][k] * x[k] + s.gamma[i][k] * w[k])
                .sum();
            assert_rel("step", g, want, 1e-15);
        }
    }

    /// The same (seed, entity, purpose) gives the same draws; changing any of them, or
    /// moving a byte across the entity/purpose boundary, gives different ones.
    #[test]
    fn streams_are_reproducible_and_distinct() {
        let first = |seed, entity, purpose| {
            let mut rng = stream(seed, entity, purpose);
            [rng.next_u64(), rng.next_u64(), rng.next_u64()]
        };
        let base = first(1, "AAL1", "gps");
        assert_eq!(base, first(1, "AAL1", "gps"));
        let mut a = stream(1, "AAL1", "gps");
        let mut b = stream(1, "AAL1", "gps");
        for _ in 0..100 {
            assert_eq!(normal(&mut a).to_bits(), normal(&mut b).to_bits());
        }
        for other in [
            first(2, "AAL1", "gps"),
            first(1, "AAL2", "gps"),
            first(1, "AAL1", "fte"),
            first(1, "AAL1", ""),
            first(1, "", "AAL1gps"),
        ] {
            for (o, b) in other.iter().zip(&base) {
                assert_ne!(o, b);
            }
        }
        assert_ne!(first(0, "ab", "c"), first(0, "a", "bc"));
    }

    /// Pins the stream definition (FNV-1a 64 with the separator byte, SplitMix64 mixing,
    /// Pcg64Mcg): a change of the hashing or mixing changes every seeded run, and is caught
    /// here.
    #[test]
    fn stream_definition_is_pinned() {
        assert_eq!(fnv1a(FNV_OFFSET, b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(FNV_OFFSET, b"a"), 0xaf63dc4c8601ec8c); // published FNV-1a 64 vector
        let mut s = 0;
        assert_eq!(splitmix64(&mut s), 0xe220a8397b1dcdaf); // SplitMix64 from state 0
        // This pins the stream definition: the first u64 of stream(1, "AAL1", "gps"), also
        // computed independently from the published FNV-1a, SplitMix64 and PCG-64 MCG
        // (XSL RR) definitions.
        assert_eq!(stream(1, "AAL1", "gps").next_u64(), 0x9c1b_7a81_88db_c9f9);
    }

    /// Seeded unit normals have mean 0 and variance 1.
    #[test]
    fn normal_draws_are_unit_normals() {
        let mut rng = stream(7, "test", "normal");
        let n = 200_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let w = normal(&mut rng);
            sum += w;
            sum2 += w * w;
        }
        let mean = sum / f64::from(n);
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert_rel("variance", sum2 / f64::from(n) - mean * mean, 1.0, 0.01);
    }

    /// Each bad parameter is a [`ProcessError::Parameter`] naming it.
    #[test]
    fn bad_parameters_are_named() {
        let name = |e: ProcessError| match e {
            ProcessError::Parameter { parameter, .. } => parameter,
        };
        for (sp, sv, beta, want) in [
            (0.0, 0.4, 0.5, "sigma_p"),
            (-1.0, 0.4, 0.5, "sigma_p"),
            (f64::NAN, 0.4, 0.5, "sigma_p"),
            (f64::INFINITY, 0.4, 0.5, "sigma_p"),
            (31.0, 0.0, 0.5, "sigma_v"),
            (31.0, f64::NAN, 0.5, "sigma_v"),
            (31.0, 0.4, 0.0, "beta"),
            (31.0, 0.4, 1.0, "beta"),
            (31.0, 0.4, -0.5, "beta"),
            (31.0, 0.4, f64::NAN, "beta"),
            (1e200, 1e-200, 0.5, "sigma_v / sigma_p"),
            (1e-300, 1e200, 0.5, "sigma_v / sigma_p"),
        ] {
            let e = GaussMarkov2::new(sp, sv, beta).unwrap_err();
            assert_eq!(name(e.clone()), want, "{e}");
            assert!(e.to_string().starts_with(want), "{e}");
        }
        let gm = GaussMarkov2::new(31.0, 0.38, 0.55).unwrap();
        for dt in [0.0, -0.5, f64::NAN, f64::INFINITY, 1e-300] {
            assert_eq!(name(gm.discretize(dt).unwrap_err()), "dt_s", "dt = {dt}");
        }
        for (sigma, beta, want) in [
            (0.0, 0.1, "sigma"),
            (f64::NAN, 0.1, "sigma"),
            (1.0, 0.0, "beta"),
            (1.0, f64::INFINITY, "beta"),
        ] {
            assert_eq!(name(GaussMarkov1::new(sigma, beta).unwrap_err()), want);
        }
        let e = GaussMarkov2::new(31.0, 0.38, 1.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "beta = 1.5: expected a damping factor in (0, 1) (underdamped)"
        );
    }
}
