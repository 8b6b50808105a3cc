//! Shared fixtures of the simulator tests.

pub mod corners;
pub mod draws;
pub mod rust_source;

use uavsec::model::{Schedule, System, baseline_trajectory};
use uavsec::scenario::Scenario;
use uavsec::sim::{ClosedForms, Criteria, SimConfig, SimReport, Validation, validate_report};
use uavsec::solver::{Scheme, Solution, solve_scheme};

/// Table 1 at T = 120 s.
pub fn paper_system() -> System {
    Scenario::paper().system().unwrap()
}

/// Table 1 with a mission duration of `duration` s.
pub fn paper_at(duration: f64) -> Scenario {
    let mut sc = Scenario::paper();
    sc.mobility.duration_s = duration;
    sc
}

/// Table 1's system with a mission duration of `duration` s.
pub fn system_at(duration: f64) -> System {
    paper_at(duration).system().unwrap()
}

/// The system of `sc` and `scheme` solved on it with `sc`'s solver settings.
pub fn solve(sc: &Scenario, scheme: Scheme) -> (System, Solution) {
    let sys = sc.system().unwrap();
    let sol = solve_scheme(&sys, scheme, (&sc.solver).try_into().unwrap());
    (sys, sol)
}

/// Table 1 with a given G2G exponent eta.
pub fn system_with_eta(eta: f64) -> System {
    let mut sc = Scenario::paper();
    sc.channel.eta = eta;
    sc.system().unwrap()
}

/// The ANERA schedule: baseline trajectory, average powers, alpha_bar.
pub fn anera(sys: &System) -> Schedule {
    Schedule::average_powers_on(sys, &baseline_trajectory(sys)).unwrap()
}

/// ANERA's trajectory with powers and alpha varied per slot (kept in range),
/// including a slot with Pa = 0, one with Pb = 0 and one with alpha = 1.
pub fn varied(sys: &System) -> Schedule {
    let (x, y, mut pa, mut pb, mut alpha) = anera(sys).into_parts();
    let n = x.len();
    for k in 0..n {
        let t = k as f64 / n as f64;
        pa[k] = sys.budget().pa_hat() * (0.1 + 0.8 * (0.5 + 0.5 * (7.0 * t).sin()));
        pb[k] = sys.budget().pb_hat() * (0.05 + 0.9 * (0.5 + 0.5 * (5.0 * t + 1.0).cos()));
        alpha[k] = 0.1 + 0.85 * (0.5 + 0.5 * (3.0 * t + 0.3).sin());
    }
    pa[3] = 0.0;
    pb[10] = 0.0;
    alpha[20] = 1.0;
    Schedule::new(x, y, pa, pb, alpha).unwrap()
}

/// Keep only the first `n` slots.
pub fn truncate(s: &Schedule, n: usize) -> Schedule {
    Schedule::new(
        s.x()[..n].to_vec(),
        s.y()[..n].to_vec(),
        s.pa()[..n].to_vec(),
        s.pb()[..n].to_vec(),
        s.alpha()[..n].to_vec(),
    )
    .unwrap()
}

/// `validate_report` with the closed forms of the model and the default
/// criteria (family-wise false-alarm probability <= 1e-3).
pub fn validate_default(sys: &System, sched: &Schedule, r: &SimReport) -> Validation {
    validate_report(sys, sched, r, &ClosedForms::default(), Criteria::default()).unwrap()
}

pub fn config(trials: u64) -> SimConfig {
    SimConfig {
        trials,
        batches: 50,
        seed: 12_345,
        ..SimConfig::default()
    }
}
