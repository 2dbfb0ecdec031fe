//! A fixed workload for profilers and for a quick timing of one ARES RK4 step (the
//! `ares_rk4_step` benchmark's work): 10,000 steps from the 1000 m, 150 m/s trim, each
//! restarted from the trim.
//!
//! ```sh
//! cargo run --release -p volant-sixdof --example profile_step -- --time
//! valgrind --tool=callgrind --toggle-collect='*profile_step*run*' \
//!     target/release/examples/profile_step          # instructions per 10,000 steps
//! ```
//!
//! `--time` repeats the workload 200 times and prints the fastest and the median time per
//! step: on a shared machine the minimum is the stable figure, the median the typical one
//! (criterion's mean carries the interruptions). `docs/PERFORMANCE.md` quotes both.

use volant_sim::{Integrator, Method};
use volant_sixdof::aircraft::trim::{TrimCondition, trim_steady};
use volant_sixdof::aircraft::vehicle::AircraftModel;

const STEPS: usize = 10_000;

/// The profiled workload (a separate function so callgrind can collect it alone).
#[inline(never)]
fn run(model: &AircraftModel, it: &mut Integrator, x: &mut [f64], x0: &[f64], u: &[f64]) {
    for _ in 0..STEPS {
        x.copy_from_slice(x0);
        it.step(model, 0.0, std::hint::black_box(&mut *x), u, 0.002)
            .expect("an RK4 step from the trim");
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = AircraftModel::ares()?;
    let trim = trim_steady(
        &model,
        &TrimCondition {
            altitude_m: 1000.0,
            airspeed_m_s: 150.0,
            climb_angle_rad: 0.0,
            turn_rate_rad_s: 0.0,
        },
    )?;
    let mut it = Integrator::new(Method::Rk4, model.n_states())?;
    let mut x = trim.x.clone();
    run(&model, &mut it, &mut x, &trim.x, &trim.u);
    if std::env::args().any(|a| a == "--time") {
        let mut per_step_ns: Vec<f64> = (0..200)
            .map(|_| {
                let t = std::time::Instant::now();
                run(&model, &mut it, &mut x, &trim.x, &trim.u);
                t.elapsed().as_secs_f64() / STEPS as f64 * 1e9
            })
            .collect();
        per_step_ns.sort_by(f64::total_cmp);
        println!(
            "ARES RK4 step: min {:.1} ns, median {:.1} ns",
            per_step_ns[0],
            per_step_ns[per_step_ns.len() / 2]
        );
    }
    Ok(())
}
