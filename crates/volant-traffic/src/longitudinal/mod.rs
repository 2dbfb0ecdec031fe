//! The longitudinal functional logic of seed 003 chapter 5: region management in the
//! speed-altitude plane (Regions 1-7, 25, 55) and the constant-vertical-speed mode
//! (Region 8), altitude capture, ramped speed capture, the Mach/CAS crossover, the throttle
//! spooling lag of section 5.3, bumpless transfer between regions and the C_L and thrust
//! limits, flying the one gain set of chapter 6 through the general law of eq 4.15.
//!
//! [`LongitudinalLaws`] holds what is fixed per aircraft type (gains, limits, constants, all
//! `Copy`); [`LongitudinalControl`] is one aircraft's memory (region, integrators, K_h,
//! desired speed, spool state; `Copy`). [`LongitudinalControl::step`] turns a
//! [`LongitudinalTarget`] into `[C_L, T]` once per step with no allocation.
//!
//! What the seed leaves open and is chosen here (each also noted where it is implemented):
//! - **Bumpless transfer.** On entering a region (or switching between IAS and Mach, or on a
//!   new command) the integrators are set by [`bumpless_integrators`] so that the law's
//!   first output is the C_L and thrust of the step before; the desired speed restarts at
//!   the actual speed (eqs 5.9-5.10) and K_h is recomputed (eq 5.8).
//! - **Limits and anti-windup.** C_L is limited to [0, C_L max of the configuration]: the
//!   seed gives no C_L limits (digest 10(a)); zero is the no-negative-lift bound of a
//!   transport and C_L max the stall. Thrust is limited to [idle, maximum climb thrust]
//!   (eq 2.143 and the type's idle ratio) and then by the spool rate. When a limit or the
//!   spool rate binds, the integrator of that channel is back-calculated to the applied
//!   value, so it never winds up.
//! - **Spool lag for every thrust change**, in all regions (section 5.3's title says Regions
//!   1-6, its text "when the thrust controller returns a thrust that differs from the current
//!   thrust"; digest 5.8 recommends all).
//! - **Mach ramp.** 0.0022 Mach/s (the 1 kt/s equivalent the text intends), not the printed
//!   0.02 (digest item 25); snap band 0.011, the 5 kt equivalent. The desired speed never
//!   runs past the command ([`SpeedRamp::step`]).
//! - **Regions 25 and 55** latch their rate at entry (the seed: "a constant descent rate").
//! - **Region 8** (the seed gives no level-off) hands over to the plane once the K_h capture
//!   of eq 5.7 would ask for less than the commanded rate, so Region 7 picks up with eq 5.8
//!   giving exactly the commanded rate; it also ends when the speed error exceeds SP_error
//!   ("bumped into speed-altitude plane management"). Either way the vertical-speed mode is
//!   over until a new vertical speed is commanded.
//! - **Thrust feed-forward in the speed loop (Regions 3 and 6).** The speed-only law damps
//!   the phugoid with `-k_b14 h'` (eqs 5.3-5.4 as corrected, digest 5.2). The gain was
//!   designed on the linear model about *level* flight (chapter 4), where that term acts on
//!   the perturbation of h'; in absolute form (digest 5.2) a steady climb or descent at
//!   rate h'_ss leaves a bias `k_b14 h'_ss` (about 0.8 in C_L at 3,900 ft/min for the DC-9)
//!   that only the speed integral can remove, i.e. the integral of the speed error has to
//!   reach `k_b14 h'_ss / k_i1s`. That is what made the initiation transients: +8.6 kt in
//!   the 280 kt climb, -5.5 kt in the 300 kt descent (seed section 12.1: 1.5 kt). Here the
//!   damping acts on `h' - h'_ff` instead, with `h'_ff = (T - T_entry) V / (m g (1 + ER))`
//!   the climb rate the thrust change made since region entry (full thrust spooling up, or
//!   idle spooling down, eq 5.30) sustains at constant speed, and ER the energy ratio of
//!   flight at constant IAS or Mach ([`capture::constant_speed_energy_ratio`]): the reference
//!   of the damping term moves with the steady state the region's throttle drives the
//!   aircraft to, so the integrator has only the residual to carry. This is an engineering
//!   correction, not the seed's printed law; at entry `h'_ff = 0` and the transfer stays
//!   bumpless; the other regions (no `k_b14`) are unchanged. Measured: +0.55 kt in the
//!   climb, -0.27 kt in the descent.
//! - **Speed-mode switch in Regions 3 and 6 (the Mach/CAS crossover, section 12.2).** At a
//!   switch between Mach and IAS the steady climb rate the same thrust minus drag sustains
//!   changes by the ratio of the energy ratios, `(1 + ER_old) / (1 + ER_new)` (0.72 from
//!   M0.76 to 320 KCAS at 24,900 ft: the descent has to flatten from 3,440 to about
//!   2,480 ft/min). With the damping still referenced to the old rate, the speed integral
//!   alone had to bend the path, and the IAS overshot 320 kt by 2.3 kt, 15 s after the
//!   switch. Here the damping reference also moves by `h'_switch ((1 + ER_old) / (1 +
//!   ER_new) - 1)`, entered through a first-order lag of [`SWITCH_RATE_TAU_S`] so that it is
//!   zero at the switch (the transfer stays bumpless). Not in the seed (section 12.2 only
//!   asks for "no undesirable transients"); measured: the overshoot is 0.61 kt.
//! - **C_L feed-forward in Regions 2 and 5 (level speed changes, section 12.3).** Eq 5.2
//!   flies C_L on h' alone; a speed change at constant altitude needs C_L to follow
//!   `W / (q S)` as q changes (0.52 -> 0.30 from 250 to 330 kt at 10,000 ft and
//!   130,000 lb), and the PI of section 4.4.1 only follows that ramp with a lag, which made
//!   19-47 ft of drift against the seed's "about 10 ft". Here C_L = `W / (q S)` + the eq
//!   5.2 law, whose integrator is set bumplessly for the sum, so the PI only trims the
//!   residual (the bank of a turn, the flight path). Measured drift: 3-15 ft.
//! - **Thrust feed-forward in Regions 7 and 8.** Eqs 5.5-5.6 fly thrust on speed alone, so
//!   at a level-off from an idle descent the thrust only rose once the speed had fallen
//!   (1.54 kt low in V&V-2, 1.83 kt in V&V-3). Here T = `W (1 + ER) h' / V` (the thrust that
//!   holds the speed at the present climb rate, with ER of the speed mode flown) + the eq
//!   5.5-5.6 law, its integrator set bumplessly for the sum; in level flight the term is
//!   zero. It follows the actual h' rather than eq 5.7's desired one: the desired rate steps
//!   at the 70 ft K_h reset (Fig 5.3) and made 0.48 kt in the V&V-1 level-off, the actual
//!   rate 0.25 kt. Not in the seed; measured through the level-offs: 0.13 kt (V&V-2),
//!   0.14 kt (V&V-3).
//! - **Spool lead in level speed changes (Regions 2 and 5, then 7; section 12.3).** Regions
//!   2 and 5 fly full thrust or idle (sections 5.2.1.4.2 and 5.2.1.4.4) until the speed
//!   error is inside SP_error (10 kt), and the thrust then moves only at eq 5.30's rate (the
//!   full range in k_lag = 20 s, section 5.3). In V&V-5 (DC-9, 10,000 ft, 250 -> 330 kt)
//!   the 12,300 lbf excess of full thrust over the 10,700 lbf drag at 330 kt took 10.7 s to
//!   spool off and added about 9 kt, so the Region 7 speed law, entered 10 kt short, could
//!   not stop the speed before +2.79 kt (V&V-4 at idle 1.54 kt; the DC-9 +-24 kt change at
//!   15,000 ft 2.4 / 1.8 kt; an A320 250 -> 290 kt at 12,000 ft 8.4 kt). Here, from the
//!   entry into Region 2 (5) until the speed error first changes sign (or another region or
//!   a new command), the commanded thrust is at most (at least) `T_req +- sqrt(2 m r_p
//!   |V_c - V|)`: T_req the drag at the commanded true airspeed with the present lift, r_p
//!   [`SPOOL_LEAD_RATE_FRACTION`] of the eq 5.30 rate. An excess dT spooling off at r_p
//!   adds `dT^2 / (2 m r_p)` of speed, so the bound is the excess the remaining error can
//!   absorb, and the thrust reaches T_req as the speed reaches V_c. In Region 7 a binding
//!   bound back-calculates the thrust integrator (the anti-windup below), so the law takes
//!   over bumplessly when it releases; the bound only moves the thrust target, which the
//!   applied thrust follows at the spool rate, so no transfer steps the thrust. Not in the
//!   seed; measured overshoots: 0.03 kt (V&V-4), 0.18 kt (V&V-5), 0.18 / 0.10 kt (+-24 kt),
//!   and the speed is inside 1.5 kt sooner (V&V-5 at 62 s instead of 75 s). Sections 12.1,
//!   12.2 and 12.4 never fly Region 2 or 5 and are unchanged.
//! - **Energy share (eq 5.20)** uses the thrust actually applied (spooling) and the drag at
//!   the previous step's C_L.

pub mod capture;
pub mod regions;

use volant_env::AtmosphereState;
use volant_env::airdata;
use volant_math::units::{M_S_PER_FT_MIN, STANDARD_GRAVITY_M_S2};

use crate::aircraft_type::{AircraftType, DragPolar, Engine, FlapConfig};
use crate::longitudinal_design::{
    DesignError, GainSchedule, Gains, bumpless_integrators, design_gain_schedule,
    general_control_law,
};
pub use capture::{SpeedRamp, crossover_pressure_pa};
pub use regions::{LiftLoop, PlaneBounds, Region, SpeedMode, Throttle, plane_region};

/// Energy ratio of Region 1 (climb and accelerate), eq 5.20: the BADA value 2.3.
pub const ER_CLIMB_ACCELERATE: f64 = 2.3;
/// Energy ratio of Region 4 (descend and decelerate): 1.0, which the document's tests
/// favoured over BADA's 2.3 (section 5.2.1.4.9).
pub const ER_DESCEND_DECELERATE: f64 = 1.0;
/// The constant rate of Regions 25 and 55, 500 ft/min (sections 5.2.1.4.3 and 5.2.1.4.5).
pub const REGION_25_55_RATE_M_S: f64 = 500.0 * M_S_PER_FT_MIN;

/// Time constant with which the climb-rate change of a speed-mode switch enters the speed
/// loop's h' damping, s (module docs, "Speed-mode switch"): 1/omega of the chapter 6
/// phugoid target (omega = 0.25 rad/s, section 6.4). Measured on V&V-3 (the IAS overshoot
/// past 320 kt after the switch): 0.28 kt at 2 s, 0.46 kt at 3 s, 0.61 kt at 4 s, 0.73 kt at
/// 5 s, 1.01 kt at 8 s, 1.25 kt at 12 s; at 2 s the switch makes the largest C_L change of
/// the run (0.057 in one second).
pub const SWITCH_RATE_TAU_S: f64 = 4.0;

/// The share of the eq 5.30 spool rate the spool lead plans with (module docs, "Spool
/// lead"): following the lead curve then asks for this share of the rate, and the rest is
/// headroom for what the curve leaves out (the drag still rising toward T_req as the speed
/// comes up, the 0.5 s step). Measured overshoots (V&V-5 / V&V-4 / DC-9 +24 kt / -24 kt):
/// 1.0: 0.89 / 0.42 / 0.56 / 0.30 kt; 0.9: 0.21 / 0.24 / 0.22 / 0.20 kt; 0.75: 0.18 / 0.03 /
/// 0.18 / 0.10 kt; 0.5: 0.06 / 0.13 / 0.16 / 0.17 kt with the capture 1-3 s later.
pub const SPOOL_LEAD_RATE_FRACTION: f64 = 0.75;

/// The commanded speed (chapter 5's V_IAS,c or M_c, or the Mach/CAS pair of section 12.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpeedTarget {
    /// Indicated (= calibrated) airspeed, m/s.
    Ias(f64),
    /// Mach number.
    Mach(f64),
    /// A Mach/CAS schedule: the Mach above the altitude where the two are equal, the CAS
    /// below it (a Mach/CAS descent or a CAS/Mach climb).
    MachCas {
        /// Mach number.
        mach: f64,
        /// Calibrated airspeed, m/s.
        cas_m_s: f64,
    },
}

impl SpeedTarget {
    /// The speed mode flown at static pressure `p_pa` and the commanded value in it.
    /// `crossover_pa` is [`crossover_pressure_pa`] for a Mach/CAS pair.
    #[inline]
    pub fn active(&self, p_pa: f64, crossover_pa: f64) -> (SpeedMode, f64) {
        match *self {
            Self::Ias(v) => (SpeedMode::Ias, v),
            Self::Mach(m) => (SpeedMode::Mach, m),
            Self::MachCas { mach, cas_m_s } => {
                if p_pa < crossover_pa {
                    (SpeedMode::Mach, mach)
                } else {
                    (SpeedMode::Ias, cas_m_s)
                }
            }
        }
    }

    /// The calibrated airspeed and the Mach number this target asks for at static pressure
    /// `p_pa` (for envelope checks).
    pub fn cas_and_mach_at(&self, p_pa: f64) -> (f64, f64) {
        let x = self.crossover_pa();
        match self.active(p_pa, x) {
            (SpeedMode::Ias, v) => (v, airdata::mach_from_cas(v, p_pa)),
            (SpeedMode::Mach, m) => (airdata::cas_from_mach(m, p_pa), m),
        }
    }

    /// The crossover pressure of a Mach/CAS pair, Pa (0 for the single targets, where it is
    /// not used).
    pub fn crossover_pa(&self) -> f64 {
        match *self {
            Self::MachCas { mach, cas_m_s } => crossover_pressure_pa(mach, cas_m_s),
            _ => 0.0,
        }
    }
}

/// What the longitudinal logic flies to: the commanded outputs y_c of chapter 5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalTarget {
    /// Commanded altitude h_c, m.
    pub altitude_m: f64,
    /// Commanded speed.
    pub speed: SpeedTarget,
    /// Commanded vertical speed h'_c, m/s (Region 8), if any.
    pub vertical_speed_m_s: Option<f64>,
    crossover_pa: f64,
}

impl LongitudinalTarget {
    /// A target (the crossover pressure of a Mach/CAS pair is computed here, once).
    pub fn new(altitude_m: f64, speed: SpeedTarget, vertical_speed_m_s: Option<f64>) -> Self {
        Self {
            altitude_m,
            speed,
            vertical_speed_m_s,
            crossover_pa: speed.crossover_pa(),
        }
    }

    /// The speed mode and commanded speed at static pressure `p_pa`.
    #[inline]
    pub fn active_speed(&self, p_pa: f64) -> (SpeedMode, f64) {
        self.speed.active(p_pa, self.crossover_pa)
    }
}

/// Per-type data of the longitudinal laws: the chapter 6 gain set and the limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalLaws {
    /// C_L on h' (section 4.4.1): Regions 1, 2, 4, 5, 25, 55.
    pub altitude_rate: Gains,
    /// C_L on speed with h' damping (section 4.4.2), indexed by [`SpeedMode`]: Regions 3, 6.
    pub speed: [Gains; 2],
    /// C_L on h', thrust on speed (section 4.4.3), indexed by [`SpeedMode`]: Regions 7, 8.
    pub level: [Gains; 2],
    /// Wing area, m^2.
    pub wing_area_m2: f64,
    /// Drag polar of the configuration the gains were designed in.
    pub polar: DragPolar,
    /// Lowest C_L commanded.
    pub cl_min: f64,
    /// Highest C_L commanded: C_L max of the configuration.
    pub cl_max: f64,
    /// Engine data.
    pub engine: Engine,
    /// k_lag of eq 5.30, s.
    pub spool_time_s: f64,
    /// Speed ramps, indexed by [`SpeedMode`].
    pub ramps: [SpeedRamp; 2],
    /// Speed-altitude plane bounds, indexed by [`SpeedMode`].
    pub bounds: [PlaneBounds; 2],
}

impl LongitudinalLaws {
    /// Designs the chapter 6 gain set of `ty` (clean configuration, section 6.3 reference,
    /// section 6.4 targets) and gathers the limits. Done once per type.
    pub fn new(ty: &AircraftType) -> Result<Self, DesignError> {
        let flaps = FlapConfig::Clean;
        let s: GainSchedule = design_gain_schedule(ty, flaps)?;
        let k = capture::mach_per_ias_at_the_ramp_point();
        Ok(Self {
            altitude_rate: s.altitude_rate,
            speed: [s.speed_ias, s.speed_mach],
            level: [s.level_ias, s.level_mach],
            wing_area_m2: ty.aero.wing_area_m2,
            polar: ty.aero.polars[flaps.index()],
            cl_min: 0.0,
            cl_max: ty.aero.cl_max[flaps.index()],
            engine: ty.engine,
            spool_time_s: ty.engine.kind.spool_time_s(),
            ramps: [
                SpeedRamp::for_mode(SpeedMode::Ias, k),
                SpeedRamp::for_mode(SpeedMode::Mach, k),
            ],
            bounds: [
                PlaneBounds::for_mode(SpeedMode::Ias),
                PlaneBounds::for_mode(SpeedMode::Mach),
            ],
        })
    }

    /// The most the thrust may change in one step at altitude `h_m`, N (eq 5.30).
    #[inline]
    pub fn spool_step_n(&self, h_m: f64, dt_s: f64) -> f64 {
        self.engine.max_thrust_n(h_m) * dt_s / self.spool_time_s
    }
}

/// One aircraft's longitudinal memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalControl {
    region: Region,
    mode: SpeedMode,
    integrators: [f64; 2],
    k_h_per_s: f64,
    speed_desired: f64,
    climb_rate_desired_m_s: f64,
    latched_rate_m_s: f64,
    cl: f64,
    thrust_n: f64,
    /// The thrust applied when the present region was entered: the base of the thrust
    /// feed-forward into the speed loop's h' damping (module docs, "Thrust feed-forward").
    entry_thrust_n: f64,
    /// The change of the steady climb rate a Mach/IAS switch inside a speed-loop region asks
    /// for, m/s (module docs, "Speed-mode switch"), and the part of it applied so far.
    switch_rate_target_m_s: f64,
    switch_rate_m_s: f64,
    vertical_speed_active: bool,
    reenter: bool,
    /// The direction of a level speed change under way (+1 accelerating from Region 2, -1
    /// decelerating from Region 5, 0 none): while it is set, the spool-down lead bounds the
    /// thrust (module docs, "Spool lead").
    approach: f64,
}

impl LongitudinalControl {
    /// Starts from the controls in force (`cl`, `thrust_n`, e.g. a trim): the first step
    /// enters its region bumplessly from them.
    pub fn new(cl: f64, thrust_n: f64) -> Self {
        Self {
            region: Region::SteadyLevel,
            mode: SpeedMode::Ias,
            integrators: [cl, thrust_n],
            k_h_per_s: capture::K_H_NOMINAL_PER_S,
            speed_desired: 0.0,
            climb_rate_desired_m_s: 0.0,
            latched_rate_m_s: 0.0,
            cl,
            thrust_n,
            entry_thrust_n: thrust_n,
            switch_rate_target_m_s: 0.0,
            switch_rate_m_s: 0.0,
            vertical_speed_active: false,
            reenter: true,
            approach: 0.0,
        }
    }

    /// A new command: the next step re-enters its region (bumpless, with a new desired-speed
    /// ramp and K_h) and a commanded vertical speed arms Region 8.
    pub fn command(&mut self, target: &LongitudinalTarget) {
        self.reenter = true;
        self.vertical_speed_active = target.vertical_speed_m_s.is_some();
    }

    /// The region of the last step.
    pub fn region(&self) -> Region {
        self.region
    }

    /// The speed mode of the last step.
    pub fn speed_mode(&self) -> SpeedMode {
        self.mode
    }

    /// The desired speed y_d of the last step (m/s of IAS or Mach, per [`Self::speed_mode`]).
    pub fn speed_desired(&self) -> f64 {
        self.speed_desired
    }

    /// The desired altitude rate of the last step, m/s (the actual rate in the speed-loop
    /// Regions 3 and 6, which do not control it).
    pub fn climb_rate_desired_m_s(&self) -> f64 {
        self.climb_rate_desired_m_s
    }

    /// The C_L applied by the last step.
    pub fn cl(&self) -> f64 {
        self.cl
    }

    /// The thrust applied by the last step (the spool state), N.
    pub fn thrust_n(&self) -> f64 {
        self.thrust_n
    }

    /// True while Region 8 is armed.
    pub fn vertical_speed_active(&self) -> bool {
        self.vertical_speed_active
    }

    /// One step of the chapter 5 logic for an aircraft at `tas_m_s`, `gamma_rad`,
    /// `altitude_m` with mass `mass_kg` in the air `air`: returns `[C_L, T]`.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        laws: &LongitudinalLaws,
        target: &LongitudinalTarget,
        tas_m_s: f64,
        gamma_rad: f64,
        altitude_m: f64,
        mass_kg: f64,
        air: &AtmosphereState,
        dt_s: f64,
    ) -> [f64; 2] {
        let ias = airdata::cas_from_tas(tas_m_s, air);
        let mach = tas_m_s / air.speed_of_sound_m_s;
        let hdot = tas_m_s * gamma_rad.sin();
        let y = [ias, mach, altitude_m, hdot];
        let (mode, speed_c) = target.active_speed(air.pressure_pa);
        let col = mode as usize;
        let e_s = speed_c - y[col];
        let e3 = target.altitude_m - altitude_m;
        let bounds = &laws.bounds[col];

        // Region 8 while armed (section 5.2.1.5), else the plane (section 5.2.1.4).
        if self.vertical_speed_active {
            let vs = target.vertical_speed_m_s.unwrap_or(0.0);
            let bumped = e_s.abs() > bounds.speed_error;
            let arrived = e3 * vs <= 0.0 || capture::K_H_NOMINAL_PER_S * e3.abs() <= vs.abs();
            if bumped || arrived {
                self.vertical_speed_active = false;
            }
        }
        let region = if self.vertical_speed_active {
            Region::VerticalSpeed
        } else {
            plane_region(e_s, e3, bounds)
        };

        let entering = self.reenter || region != self.region || mode != self.mode;
        if entering {
            // A Mach/IAS switch inside a speed-loop region (the Mach/CAS crossover): the
            // steady climb rate at the region's thrust scales by (1 + ER_old) / (1 + ER_new).
            let switch = !self.reenter && region == self.region && mode != self.mode;
            self.switch_rate_target_m_s = if switch && region.lift_loop() == LiftLoop::Speed {
                let er_old = capture::constant_speed_energy_ratio(self.mode, mach, air.pressure_pa);
                let er_new = capture::constant_speed_energy_ratio(mode, mach, air.pressure_pa);
                hdot * ((1.0 + er_old) / (1.0 + er_new) - 1.0)
            } else {
                0.0
            };
            self.switch_rate_m_s = 0.0;
            self.entry_thrust_n = self.thrust_n;
            self.speed_desired = y[col];
            if region.captures_altitude() {
                self.k_h_per_s = capture::entry_k_h(e3, hdot);
            }
            // A level speed change starts in Region 2 or 5 and is carried on into Region 7;
            // any other region, or a new command, ends it.
            self.approach = match region {
                Region::LevelAccelerate => 1.0,
                Region::LevelDecelerate => -1.0,
                Region::SteadyLevel if !self.reenter => self.approach,
                _ => 0.0,
            };
            self.latched_rate_m_s = match region {
                Region::DescendAccelerate => hdot.min(-REGION_25_55_RATE_M_S),
                Region::ClimbDecelerate => hdot.max(REGION_25_55_RATE_M_S),
                _ => 0.0,
            };
        }
        self.speed_desired = laws.ramps[col].step(self.speed_desired, speed_c, y[col], dt_s);

        let energy_share = |er: f64| {
            let q = airdata::dynamic_pressure(air.density_kg_m3, tas_m_s);
            let drag = q * laws.wing_area_m2 * laws.polar.cd(self.cl);
            (self.thrust_n - drag) * tas_m_s / (mass_kg * STANDARD_GRAVITY_M_S2 * (1.0 + er))
        };
        let hdot_d = match region {
            Region::SteadyLevel | Region::LevelAccelerate | Region::LevelDecelerate => {
                let (r, k) = capture::desired_climb_rate(self.k_h_per_s, e3);
                self.k_h_per_s = k;
                r
            }
            Region::VerticalSpeed => target.vertical_speed_m_s.unwrap_or(0.0),
            Region::ClimbAccelerate => energy_share(ER_CLIMB_ACCELERATE),
            Region::DescendDecelerate => energy_share(ER_DESCEND_DECELERATE),
            Region::DescendAccelerate | Region::ClimbDecelerate => self.latched_rate_m_s,
            Region::Descend | Region::Climb => hdot,
        };
        self.climb_rate_desired_m_s = hdot_d;

        // The speed loop's h' damping acts on h' less the climb rate the region's own thrust
        // change since entry sustains at constant speed (see `entry_thrust_n`), less the
        // part applied so far of the change a speed-mode switch asks for.
        let er = capture::constant_speed_energy_ratio(mode, mach, air.pressure_pa);
        let weight_n = mass_kg * STANDARD_GRAVITY_M_S2;
        let hdot_ff = match region.lift_loop() {
            LiftLoop::Speed => {
                (self.thrust_n - self.entry_thrust_n) * tas_m_s / (weight_n * (1.0 + er))
                    + self.switch_rate_m_s
            }
            _ => 0.0,
        };
        // Feed-forwards of the level regions (module docs): C_L for L = W in Regions 2 and
        // 5, thrust for the present climb rate at constant speed in Regions 7 and 8.
        let q = airdata::dynamic_pressure(air.density_kg_m3, tas_m_s);
        let u_ff = [
            match region {
                Region::LevelAccelerate | Region::LevelDecelerate => {
                    weight_n / (q * laws.wing_area_m2)
                }
                _ => 0.0,
            },
            match region.lift_loop() {
                LiftLoop::AltitudeRateWithThrustOnSpeed => weight_n * (1.0 + er) * hdot / tas_m_s,
                _ => 0.0,
            },
        ];
        let mut y = y;
        y[3] -= hdot_ff;
        let mut yd = y;
        yd[col] = self.speed_desired;
        yd[3] = hdot_d - hdot_ff;
        let gains = match region.lift_loop() {
            LiftLoop::AltitudeRate => &laws.altitude_rate,
            LiftLoop::Speed => &laws.speed[col],
            LiftLoop::AltitudeRateWithThrustOnSpeed => &laws.level[col],
        };
        if entering {
            self.integrators =
                bumpless_integrators(gains, [self.cl - u_ff[0], self.thrust_n - u_ff[1]], &yd, &y);
        }
        let mut u = general_control_law(gains, &mut self.integrators, &yd, &y, dt_s);
        u[0] += u_ff[0];
        u[1] += u_ff[1];

        // Limits: C_L in [cl_min, cl_max]; thrust in [idle, T_max], then the spool rate
        // (eq 5.30).
        let cl = u[0].clamp(laws.cl_min, laws.cl_max);
        let t_max = laws.engine.max_thrust_n(altitude_m);
        let t_idle = laws.engine.idle_thrust_n(altitude_m);
        let throttle = region.throttle();
        let t_cmd = match throttle {
            Throttle::Full => t_max,
            Throttle::Idle => t_idle,
            Throttle::Modulated => u[1].clamp(t_idle, t_max),
        };
        // Spool lead (module docs): during a level speed change the excess of thrust over the
        // drag at the commanded speed may be no more than the spool rate can remove before
        // the remaining speed error is used up.
        if self.approach * e_s <= 0.0 {
            self.approach = 0.0;
        }
        let t_cmd = if self.approach != 0.0 {
            let v_c = match mode {
                SpeedMode::Ias => airdata::tas_from_cas(speed_c, air),
                SpeedMode::Mach => speed_c * air.speed_of_sound_m_s,
            };
            let q_c = airdata::dynamic_pressure(air.density_kg_m3, v_c);
            let t_req = q_c * laws.wing_area_m2 * laws.polar.cd(cl * q / q_c);
            let rate = SPOOL_LEAD_RATE_FRACTION * t_max / laws.spool_time_s;
            let lead = (2.0 * mass_kg * rate * (v_c - tas_m_s).abs()).sqrt();
            if self.approach > 0.0 {
                t_cmd.min(t_req + lead).max(t_idle)
            } else {
                t_cmd.max(t_req - lead).min(t_max)
            }
        } else {
            t_cmd
        };
        let spool = t_max * dt_s / laws.spool_time_s;
        let thrust = self.thrust_n + (t_cmd - self.thrust_n).clamp(-spool, spool);

        // Anti-windup: a limited channel's integrator is back-calculated to the applied
        // value.
        let cl_limited = u[0] < laws.cl_min || u[0] > laws.cl_max;
        let thrust_limited = throttle == Throttle::Modulated && (thrust - u[1]).abs() > 1e-9;
        if cl_limited || thrust_limited {
            let back = bumpless_integrators(gains, [cl - u_ff[0], thrust - u_ff[1]], &yd, &y);
            if cl_limited {
                self.integrators[0] = back[0];
            }
            if thrust_limited {
                self.integrators[1] = back[1];
            }
        }

        self.switch_rate_m_s += (self.switch_rate_target_m_s - self.switch_rate_m_s)
            * (dt_s / SWITCH_RATE_TAU_S).min(1.0);
        self.region = region;
        self.mode = mode;
        self.reenter = false;
        self.cl = cl;
        self.thrust_n = thrust;
        [cl, thrust]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use volant_env::Atmosphere;
    use volant_env::atmosphere::StandardDay;
    use volant_math::units::{M_PER_FT, M_S_PER_KT};

    const DT: f64 = 0.5;

    fn dc9() -> (LongitudinalLaws, f64) {
        let ty = AircraftType::builtin("dc9").unwrap();
        (LongitudinalLaws::new(&ty).unwrap(), ty.mass.reference_kg)
    }

    fn air(h_m: f64) -> AtmosphereState {
        StandardDay.state(h_m).unwrap()
    }

    /// Entering a region through each feed-forward (the C_L one of Regions 2/5, the thrust
    /// one of Region 7 at a level-off, the switch term of the Mach/CAS crossover) is
    /// bumpless: with the state unchanged, the first output of the new region is the last
    /// output of the old one (the speed and climb-rate errors are zero, so the integral
    /// step adds nothing).
    #[test]
    fn feed_forwards_enter_bumplessly() {
        let (laws, m) = dc9();
        let h = 10_000.0 * M_PER_FT;
        let a = air(h);
        let v = airdata::tas_from_cas(300.0 * M_S_PER_KT, &a);
        let q = airdata::dynamic_pressure(a.density_kg_m3, v);
        let w = m * STANDARD_GRAVITY_M_S2;

        // Level at 300 KIAS, then a 330 kt command: Region 2, C_L feed-forward W / (q S).
        let cl0 = w / (q * laws.wing_area_m2);
        let t0 = q * laws.wing_area_m2 * laws.polar.cd(cl0);
        let mut c = LongitudinalControl::new(cl0, t0);
        let hold = LongitudinalTarget::new(h, SpeedTarget::Ias(300.0 * M_S_PER_KT), None);
        let [cl_a, _] = c.step(&laws, &hold, v, 0.0, h, m, &a, DT);
        assert_eq!(c.region(), Region::SteadyLevel);
        let fast = LongitudinalTarget::new(h, SpeedTarget::Ias(330.0 * M_S_PER_KT), None);
        c.command(&fast);
        let [cl_b, _] = c.step(&laws, &fast, v, 0.0, h, m, &a, DT);
        assert_eq!(c.region(), Region::LevelAccelerate);
        assert!((cl_b - cl_a).abs() < 1e-12, "{cl_a} -> {cl_b}");

        // An idle descent at 2,000 ft/min reaching its level: Region 7 with the thrust
        // feed-forward W (1 + ER) h' / V entered at the idle thrust.
        let gamma = (-2000.0 * M_S_PER_FT_MIN / v).asin();
        let t_idle = laws.engine.idle_thrust_n(h);
        let mut c = LongitudinalControl::new(cl0, t_idle);
        let down = LongitudinalTarget::new(h - 5000.0 * M_PER_FT, hold.speed, None);
        c.command(&down);
        c.step(&laws, &down, v, gamma, h, m, &a, DT);
        let [cl_a, t_a] = c.step(&laws, &down, v, gamma, h, m, &a, DT);
        assert_eq!(c.region(), Region::Descend);
        let level = LongitudinalTarget::new(h - 300.0 * M_PER_FT, hold.speed, None);
        c.command(&level);
        let [cl_b, t_b] = c.step(&laws, &level, v, gamma, h, m, &a, DT);
        assert_eq!(c.region(), Region::SteadyLevel);
        assert!((cl_b - cl_a).abs() < 1e-12, "{cl_a} -> {cl_b}");
        assert!((t_b - t_a).abs() < 1e-6, "{t_a} -> {t_b}");

        // The M0.76 / 320 kt crossover in an idle descent (Region 3): the switch from Mach to
        // IAS, 1 m below the crossover, leaves C_L where it was and then moves it.
        let x_m = airdata::pressure_altitude_m(crossover_pressure_pa(0.76, 320.0 * M_S_PER_KT));
        let pair = LongitudinalTarget::new(
            10_000.0 * M_PER_FT,
            SpeedTarget::MachCas {
                mach: 0.76,
                cas_m_s: 320.0 * M_S_PER_KT,
            },
            None,
        );
        let (above, below) = (air(x_m + 1.0), air(x_m - 1.0));
        let v = 0.76 * above.speed_of_sound_m_s;
        let gamma = (-3400.0 * M_S_PER_FT_MIN / v).asin();
        let mut c = LongitudinalControl::new(0.34, laws.engine.idle_thrust_n(x_m));
        c.command(&pair);
        let mut cl_a = 0.0;
        for _ in 0..3 {
            [cl_a, _] = c.step(&laws, &pair, v, gamma, x_m + 1.0, m, &above, DT);
        }
        assert_eq!(
            (c.region(), c.speed_mode()),
            (Region::Descend, SpeedMode::Mach)
        );
        let vb = 0.76 * below.speed_of_sound_m_s;
        let [cl_b, _] = c.step(&laws, &pair, vb, gamma, x_m - 1.0, m, &below, DT);
        assert_eq!(
            (c.region(), c.speed_mode()),
            (Region::Descend, SpeedMode::Ias)
        );
        assert!((cl_b - cl_a).abs() < 1e-4, "{cl_a} -> {cl_b}");
        // The descent has to flatten by (1 + ER_Mach) / (1 + ER_CAS) - 1 of its rate: the
        // switch term pulls C_L up over the next steps.
        let [cl_c, _] = c.step(&laws, &pair, vb, gamma, x_m - 1.0, m, &below, DT);
        assert!(cl_c > cl_b + 1e-3, "{cl_b} -> {cl_c}");
    }

    /// The spool lead of a level speed change (module docs, "Spool lead"): after a Region 2
    /// (5) entry, the thrust in Region 7 is bounded by the drag at the commanded speed plus
    /// (minus) the excess the remaining error can absorb while spooling at the planned rate,
    /// so full thrust 3 kt (idle 1 kt) from the command starts spooling at the full eq 5.30
    /// rate; a new command entering Region 7 directly is not bounded.
    #[test]
    fn spool_lead_bounds_the_thrust_of_a_level_speed_change() {
        let (laws, m) = dc9();
        let h = 10_000.0 * M_PER_FT;
        let a = air(h);
        let w = m * STANDARD_GRAVITY_M_S2;
        let (t_max, t_idle) = (laws.engine.max_thrust_n(h), laws.engine.idle_thrust_n(h));
        let spool = laws.spool_step_n(h, DT);
        let level_cl = |kias: f64| {
            let v = airdata::tas_from_cas(kias * M_S_PER_KT, &a);
            (
                v,
                w / (airdata::dynamic_pressure(a.density_kg_m3, v) * laws.wing_area_m2),
            )
        };
        for (from, near, to, t0) in [(315.0, 327.0, 330.0, t_max), (265.0, 251.0, 250.0, t_idle)] {
            let target = LongitudinalTarget::new(h, SpeedTarget::Ias(to * M_S_PER_KT), None);
            let (v0, cl0) = level_cl(from);
            let mut c = LongitudinalControl::new(cl0, t0);
            c.command(&target);
            let [_, t_a] = c.step(&laws, &target, v0, 0.0, h, m, &a, DT);
            assert_eq!(t_a, t0, "{from} -> {to}");
            let (v1, cl1) = level_cl(near);
            let [cl_b, t_b] = c.step(&laws, &target, v1, 0.0, h, m, &a, DT);
            assert_eq!(c.region(), Region::SteadyLevel);
            let (vc, _) = level_cl(to);
            let q = airdata::dynamic_pressure(a.density_kg_m3, v1);
            let q_c = airdata::dynamic_pressure(a.density_kg_m3, vc);
            let t_req = q_c * laws.wing_area_m2 * laws.polar.cd(cl_b * q / q_c);
            let r = SPOOL_LEAD_RATE_FRACTION * t_max / laws.spool_time_s;
            let lead = (2.0 * m * r * (vc - v1).abs()).sqrt();
            if to > from {
                assert!(t_req + lead < t0 - spool, "{t_req} {lead}");
                assert!((t_b - (t0 - spool)).abs() < 1e-6, "{t0} -> {t_b}");
            } else {
                assert!(t_req - lead > t0 + spool, "{t_req} {lead}");
                assert!((t_b - (t0 + spool)).abs() < 1e-6, "{t0} -> {t_b}");
            }
            // The same state reached by a new command straight into Region 7: the eq
            // 5.5-5.6 law alone, entered bumplessly, holds the thrust where it was.
            let mut c = LongitudinalControl::new(cl1, t0);
            c.command(&target);
            let [_, t_c] = c.step(&laws, &target, v1, 0.0, h, m, &a, DT);
            assert_eq!(c.region(), Region::SteadyLevel);
            assert!((t_c - t0).abs() < 0.5 * spool, "{t0} -> {t_c}");
        }
    }
}
