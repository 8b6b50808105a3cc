//! Eve off her nominal position: the true-position closed forms reduce to
//! today's bit for bit; the worst case over the disk equals a brute-force
//! minimum over disk points; the tangent of max(||w-e|| - r, 0)^2 is a global
//! under-estimator.

use crate::common;
use common::paper_system;
use rand::prelude::*;
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::model::eve_region::*;
use uavsec::model::link::g2g_mean_gain;
use uavsec::model::{Point, Schedule, SlotLink, System, baseline_trajectory, distance};

fn random_schedule(sys: &System, rng: &mut impl Rng) -> Schedule {
    let s = Schedule::try_constant(&baseline_trajectory(sys), 0.0, 0.0, 0.0).unwrap();
    let (x, y, mut pa, mut pb, mut alpha) = s.into_parts();
    for n in 0..x.len() {
        pa[n] = sys.budget().pa_hat() * rng.random::<f64>();
        pb[n] = sys.budget().pb_hat() * rng.random::<f64>();
        alpha[n] = rng.random();
    }
    Schedule::new(x, y, pa, pb, alpha).unwrap()
}

#[test]
fn true_position_equal_to_nominal_is_todays_numbers_bit_for_bit() {
    let sys = paper_system();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let s = random_schedule(&sys, &mut rng);
    for n in 0..s.len() {
        let w = s.position(n);
        let a = SlotLink::at(&sys, w, s.pa()[n], s.pb()[n], s.alpha()[n]);
        let b = link_with_eve_at(&sys, w, s.pa()[n], s.pb()[n], s.alpha()[n], sys.eve());
        assert_eq!(a, b);
        assert_eq!(a.secrecy_rate().to_bits(), b.secrecy_rate().to_bits());
    }
    assert_eq!(
        secrecy_rates_with_eve_at(&s, &sys, sys.eve()),
        s.secrecy_rates(&sys)
    );
    let g = g2g_mean_gain(sys.gamma0(), distance(sys.bob(), sys.eve()), sys.eta());
    assert_eq!(g2g_mean_gain_at(&sys, sys.eve()).to_bits(), g.to_bits());
    // Eve moved nearer the trajectory's hover point (Bob) hears more.
    let near = link_with_eve_at(&sys, [0.0, 0.0], 1e-3, 1e-3, 0.5, [10.0, 0.0]);
    assert!(near.h_ae() > SlotLink::at(&sys, [0.0, 0.0], 1e-3, 1e-3, 0.5).h_ae());
}

#[test]
fn radius_zero_reduces_bit_for_bit() {
    let sys = paper_system();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    let s = random_schedule(&sys, &mut rng);
    assert_eq!(
        worst_case_secrecy_rates(&s, &sys, 0.0),
        s.secrecy_rates(&sys)
    );
    assert_eq!(
        worst_case_asr(&s, &sys, 0.0).to_bits(),
        s.asr(&sys).to_bits()
    );
    for n in 0..s.len() {
        let w = s.position(n);
        let e = sys.eve();
        let d2 = (w[0] - e[0]) * (w[0] - e[0]) + (w[1] - e[1]) * (w[1] - e[1]);
        assert_eq!(disk_distance_sq(w, e, 0.0).to_bits(), d2.to_bits());
    }
}

fn random_point(rng: &mut impl Rng, e: Point, r: f64) -> Point {
    // Mix of points inside the disk, on its boundary, at e, and far away.
    let th = std::f64::consts::TAU * rng.random::<f64>();
    let rad = match rng.random_range(0..4) {
        0 => r * rng.random::<f64>(),
        1 => r,
        2 => 0.0,
        _ => r + 300.0 * rng.random::<f64>(),
    };
    [e[0] + rad * th.cos(), e[1] + rad * th.sin()]
}

#[test]
fn tangent_is_a_global_under_estimator_tight_at_the_expansion_point() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let e = [100.0, 0.0];
    for _ in 0..10_000 {
        let r = [0.0, 10.0, 25.0, 50.0 * rng.random::<f64>()][rng.random_range(0..4)];
        let w0 = random_point(&mut rng, e, r);
        let w = random_point(&mut rng, e, r);
        let f = disk_distance_sq(w, e, r);
        let t = disk_distance_sq_tangent(w, w0, e, r);
        // Rounding of the tangent's terms (magnitude up to ~1e6 m^2).
        let tol = 1e-9 * (1.0 + f.abs() + disk_distance_sq(w0, e, r));
        assert!(
            t <= f + tol,
            "tangent {t} > f {f} at w {w:?}, w0 {w0:?}, r {r}"
        );
        assert_eq!(
            disk_distance_sq_tangent(w0, w0, e, r),
            disk_distance_sq(w0, e, r)
        );
    }
}

#[test]
fn gradient_matches_finite_differences() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    let e = [100.0, 0.0];
    let r = 25.0;
    for _ in 0..1000 {
        let w = random_point(&mut rng, e, r);
        let d = distance(w, e);
        if (d - r).abs() < 1e-3 || d < 1e-3 {
            continue; // the kink at the boundary is C1 but f'' jumps; skip it
        }
        let g = disk_distance_sq_gradient(w, e, r);
        let h = 1e-4;
        for k in 0..2 {
            let (mut wp, mut wm) = (w, w);
            wp[k] += h;
            wm[k] -= h;
            let fd = (disk_distance_sq(wp, e, r) - disk_distance_sq(wm, e, r)) / (2.0 * h);
            assert!(
                (fd - g[k]).abs() <= 1e-6 * (1.0 + g[k].abs()),
                "{fd} vs {}",
                g[k]
            );
        }
    }
}

/// The closed-form worst case against the minimum of the rate over a polar grid
/// of 200 radii x 720 angles of the disk (plus the nearest point itself): the
/// closed form never exceeds a grid value and the grid minimum is within the
/// grid's resolution of it.
#[test]
fn worst_case_is_the_minimum_over_the_disk() {
    let sys = paper_system();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    for _ in 0..60 {
        let r = [5.0, 25.0, 50.0, 150.0][rng.random_range(0..4)];
        let w = [
            300.0 * rng.random::<f64>() - 100.0,
            400.0 * rng.random::<f64>() - 200.0,
        ];
        let (pa, pb, alpha) = (
            4e-3 * rng.random::<f64>(),
            4e-3 * rng.random::<f64>(),
            rng.random(),
        );
        let wc = worst_case_link(&sys, w, pa, pb, alpha, r).secrecy_rate();
        let at = |p: Point| link_with_eve_at(&sys, w, pa, pb, alpha, p).secrecy_rate();
        let mut grid_min = f64::INFINITY;
        for i in 0..=200 {
            for j in 0..720 {
                let (rad, th) = (
                    r * i as f64 / 200.0,
                    std::f64::consts::TAU * j as f64 / 720.0,
                );
                let v = at([sys.eve()[0] + rad * th.cos(), sys.eve()[1] + rad * th.sin()]);
                assert!(
                    wc <= v + 1e-12,
                    "worst case {wc} above a disk point's rate {v}"
                );
                grid_min = grid_min.min(v);
            }
        }
        let p = worst_case_eve_position(w, sys.eve(), r);
        assert!(distance(p, sys.eve()) <= r * (1.0 + 1e-12));
        assert!((at(p) - wc).abs() <= 1e-12 * (1.0 + wc));
        assert!(
            grid_min - wc <= 2e-3 * (wc + 1e-3),
            "grid {grid_min} vs closed form {wc}"
        );
    }
}

/// A disk larger than the whole flight region: Eve may be under the UAV in
/// every slot; the worst case is finite and the gain is gamma0 / H^2.
#[test]
fn huge_disk_gives_eve_under_the_uav() {
    let sys = paper_system();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(6);
    let s = random_schedule(&sys, &mut rng);
    let wc = worst_case_asr(&s, &sys, 1e6);
    assert!(wc.is_finite() && wc >= 0.0 && wc <= s.asr(&sys));
    for n in 0..s.len() {
        let g = worst_case_eve_gain(&sys, s.position(n), 1e6);
        assert_eq!(g, sys.gamma0() / (sys.height() * sys.height()));
        assert_eq!(
            worst_case_eve_position(s.position(n), sys.eve(), 1e6),
            s.position(n)
        );
    }
}
