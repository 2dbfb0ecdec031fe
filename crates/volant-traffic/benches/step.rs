//! Cost of one aircraft step of the TGF dynamics (seed 003 sections 2.13-2.14): the
//! integrator alone, and with the air sample and the control-law outputs a full step also
//! needs. The aim is >= 5 million aircraft-steps per second per core with the full control
//! laws (chapter 5), so the dynamics must stay well under 200 ns.
//!
//! "full control laws + integrator" is one `TrafficAircraft::advance`: the chapter 5 region
//! logic with the general law, the chapter 7 heading logic and the integrator, flying a
//! climb with a turn (the air sample is the one of the step, as in the other cases).
//!
//! The guidance steps (chapter 8) are what an aircraft on a route adds to its step: the
//! rhumb-line point of its position, then one step of route following on a segment, or of
//! an automatic capture 5 nm beside it.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use volant_env::atmosphere::StandardDay;
use volant_env::{Atmosphere, Wind};
use volant_math::geodesy::{Geodetic, WGS84};
use volant_math::units::{M_PER_FT, M_PER_NMI};
use volant_traffic::eom::steady_flight_controls;
use volant_traffic::guidance::{Airspace, CaptureMethod, Situation};
use volant_traffic::{
    AirSample, AircraftState, AircraftType, Configuration, Integrator, LongitudinalOutputs,
    SpeedTarget, TrafficAircraft,
};

fn bench(c: &mut Criterion) {
    let ty = AircraftType::builtin("a320").unwrap();
    let integ = Integrator::new(&ty, 0.5).unwrap();
    let s0 = AircraftState {
        lat_rad: 0.7,
        lon_rad: -1.2,
        altitude_m: 20_000.0 * M_PER_FT,
        tas_m_s: 200.0,
        heading_rad: 1.0,
        bank_rad: 0.3,
        mass_kg: ty.mass.reference_kg,
        ..Default::default()
    };
    let air = AirSample::calm(StandardDay.state(s0.altitude_m).unwrap());
    let mut controls = steady_flight_controls(&s0, &ty, Configuration::default(), &air.air);
    controls.bank_cmd_rad = 0.4;
    c.bench_function("integrator step", |b| {
        let mut s = s0;
        b.iter(|| {
            integ
                .step(&mut s, black_box(&controls), black_box(&air))
                .unwrap();
            if s.bank_rad > 0.39 {
                s = s0;
            }
        })
    });
    let wind = Wind::Calm;
    c.bench_function("air sample + outputs + step", |b| {
        let mut s = s0;
        b.iter(|| {
            let air = AirSample::sample(&StandardDay, &wind, s.altitude_m).unwrap();
            let y = LongitudinalOutputs::of(&s, &air.air);
            black_box(y);
            integ.step(&mut s, black_box(&controls), &air).unwrap();
            if s.bank_rad > 0.39 {
                s = s0;
            }
        })
    });
    let air0 = AirSample::calm(StandardDay.state(s0.altitude_m).unwrap());
    let mut level = s0;
    level.bank_rad = 0.0;
    let mut ac0 = TrafficAircraft::new(&ty, level, &air0, 0.5).unwrap();
    let mut clearance = *ac0.control.clearance();
    clearance.altitude_m = 24_000.0 * M_PER_FT;
    clearance.heading_rad = 3.0;
    clearance.speed = SpeedTarget::Mach(0.72);
    ac0.command(clearance).unwrap();
    c.bench_function("full control laws + integrator", |b| {
        let mut ac = ac0.clone();
        let mut n = 0u32;
        b.iter(|| {
            let air = AirSample::sample(&StandardDay, &wind, ac.state.altitude_m).unwrap();
            black_box(ac.advance(black_box(&air)).unwrap());
            n += 1;
            if n == 1200 {
                ac.clone_from(&ac0);
                n = 0;
            }
        })
    });
    c.bench_function("full control laws + integrator, fixed air", |b| {
        let mut ac = ac0.clone();
        let mut n = 0u32;
        b.iter(|| {
            black_box(ac.advance(black_box(&air0)).unwrap());
            n += 1;
            if n == 1200 {
                ac.clone_from(&ac0);
                n = 0;
            }
        })
    });
}

fn guidance(c: &mut Criterion) {
    let laws = volant_traffic::ControlLaws::new(&AircraftType::builtin("a320").unwrap()).unwrap();
    let mut airspace = Airspace::default();
    airspace.add_fix("A", 40.0, -75.0).unwrap();
    airspace.add_fix("B", 40.8, -74.6).unwrap();
    airspace.add_fix("C", 41.5, -74.9).unwrap();
    let route = airspace.add_route("R", &["A", "B", "C"]).unwrap();
    let (bearing, _) =
        WGS84.rhumb_line(&airspace.fixes()[0].position, &airspace.fixes()[1].position);
    let on = WGS84.rhumb_destination(&airspace.fixes()[0].position, bearing, 10.0 * M_PER_NMI);
    let beside =
        WGS84.rhumb_destination(&on, bearing + std::f64::consts::FRAC_PI_2, 5.0 * M_PER_NMI);
    // Converging on the segment at 1 deg, so that the capture on it merges at once.
    let situation = |p: &Geodetic| Situation {
        position: WGS84.rhumb_point(p),
        heading_rad: bearing + 0.0175,
        track_rad: bearing + 0.0175,
        turn_radius_m: 4_000.0,
        fte_m: 0.0,
        fte_track_rad: 0.0,
    };
    c.bench_function("guidance: rhumb point of the position", |b| {
        b.iter(|| WGS84.rhumb_point(black_box(&on)))
    });
    for (name, at) in [("route following", on), ("automatic capture", beside)] {
        let now = situation(&at);
        let mut g = laws.guidance();
        g.capture(
            &airspace,
            route,
            CaptureMethod::Automatic,
            bearing,
            &now,
            &mut |_| {},
        );
        g.step(&airspace, &now, &mut |_| {});
        let mode = g.mode().label();
        assert_eq!(
            mode,
            if at == on {
                "route"
            } else {
                "capture-automatic"
            }
        );
        c.bench_function(&format!("guidance: {name} step"), |b| {
            b.iter(|| g.step(&airspace, black_box(&now), &mut |_| {}))
        });
    }
}

criterion_group!(benches, bench, guidance);
criterion_main!(benches);
