//! A fixed workload for profilers and for a quick timing of one traffic aircraft step with
//! the full control laws (the `full control laws + integrator` benchmark's work): an A320
//! at FL200 climbing to FL240 while turning to heading 172 deg and changing to M0.72,
//! 100,000 steps of 0.5 s with the air sampled each step, restarted every 1,200 steps.
//!
//! ```sh
//! cargo run --release -p volant-traffic --example profile_tgf -- --time
//! valgrind --tool=callgrind --toggle-collect='*profile_tgf*run*' \
//!     target/release/examples/profile_tgf           # instructions per 100,000 steps
//! ```
//!
//! `--time` repeats the workload 100 times and prints the fastest and the median time per
//! aircraft step (see `docs/PERFORMANCE.md`).

use volant_env::atmosphere::StandardDay;
use volant_env::{Atmosphere, Wind};
use volant_math::units::M_PER_FT;
use volant_traffic::{AirSample, AircraftState, AircraftType, SpeedTarget, TrafficAircraft};

const STEPS: usize = 100_000;

/// The profiled workload (a separate function so callgrind can collect it alone).
#[inline(never)]
fn run(start: &TrafficAircraft) -> f64 {
    let mut ac = start.clone();
    for n in 1..=STEPS {
        let air = AirSample::sample(&StandardDay, &Wind::Calm, ac.state.altitude_m)
            .expect("the standard day covers the flight");
        std::hint::black_box(ac.advance(std::hint::black_box(&air)).expect("a step"));
        if n % 1200 == 0 {
            ac.clone_from(start);
        }
    }
    ac.state.altitude_m
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ty = AircraftType::builtin("a320")?;
    let s0 = AircraftState {
        lat_rad: 0.7,
        lon_rad: -1.2,
        altitude_m: 20_000.0 * M_PER_FT,
        tas_m_s: 200.0,
        heading_rad: 1.0,
        mass_kg: ty.mass.reference_kg,
        ..Default::default()
    };
    let air0 = AirSample::calm(StandardDay.state(s0.altitude_m)?);
    let mut start = TrafficAircraft::new(&ty, s0, &air0, 0.5)?;
    let mut clearance = *start.control.clearance();
    clearance.altitude_m = 24_000.0 * M_PER_FT;
    clearance.heading_rad = 3.0;
    clearance.speed = SpeedTarget::Mach(0.72);
    start.command(clearance)?;
    run(&start);
    if std::env::args().any(|a| a == "--time") {
        let mut per_step_ns: Vec<f64> = (0..100)
            .map(|_| {
                let t = std::time::Instant::now();
                std::hint::black_box(run(&start));
                t.elapsed().as_secs_f64() / STEPS as f64 * 1e9
            })
            .collect();
        per_step_ns.sort_by(f64::total_cmp);
        println!(
            "traffic aircraft step: min {:.1} ns, median {:.1} ns",
            per_step_ns[0],
            per_step_ns[per_step_ns.len() / 2]
        );
    }
    Ok(())
}
