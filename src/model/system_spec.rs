//! [`SystemSpec`], the plain twin of [`System`], and the constructors that
//! check the model's domain: [`System::new`] and [`Budget::new`].
//!
//! These bounds are the model's mathematical domain only (where its closed
//! forms are defined), deliberately weaker than the user-facing ranges of
//! `crate::scenario::limits`, which stay the one home of those: for example
//! the model needs H > 0 where a scenario allows [1, 1e4] m, V > 0 where it
//! allows [0.1, 200] m/s, gamma0 > 0 and P_ave > 0 where it allows the dB and
//! dBm ranges that also keep every SNR below `limits::MAX_SNR`, eta > 2 (a G2G
//! exponent steeper than free space) where it allows (2, 10], N >= 1 with no
//! cap where it caps N at `limits::MAX_SLOTS` for problem size.

use super::system::{Budget, Point, System, fits_minimum_duration, minimum_duration};
use crate::error::{Error, Result};

/// The fields of a [`System`] as a plain struct, in SI units: build one,
/// change fields, and check it with [`System::new`]
/// (`let mut s = sys.spec(); s.eta = 3.0; System::new(s)?`).
#[derive(Debug, Clone, PartialEq)]
pub struct SystemSpec {
    /// UAV flying height H (m), > 0.
    pub height: f64,
    /// Bob's ground position w_b (m).
    pub bob: Point,
    /// Eve's ground position w_e (m).
    pub eve: Point,
    /// Initial position w_i (m).
    pub start: Point,
    /// Final position w_f (m).
    pub end: Point,
    /// UAV speed V (m/s), > 0.
    pub speed: f64,
    /// Mission time T (s), > 0 and at least the minimum flight time.
    pub duration: f64,
    /// Number of slots N, >= 1.
    pub slots: usize,
    /// Reference SNR gamma0 = beta0 / N0 (W^-1 m^2, linear), > 0.
    pub gamma0: f64,
    /// G2G path-loss exponent eta, > 2.
    pub eta: f64,
    /// Network average power P_ave (W), > 0.
    pub p_ave: f64,
    /// Power budget of the two nodes (C5-C8), from [`Budget::new`].
    pub budget: Budget,
    /// Fixed AN split alpha_bar used by the benchmark schemes, in [0, 1].
    pub alpha_bar: f64,
}

/// `v` finite and `ok`, or an input error naming `field` and the allowed range
/// (the model constructors' one check: [`System::new`], [`Budget::new`],
/// [`super::SlotLink::new`]).
pub(super) fn check(field: &str, v: f64, ok: bool, allowed: &str) -> Result<()> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!("{v} is out of range; allowed: {allowed}"),
        ))
    }
}

/// Both coordinates of a position finite.
fn point(field: &str, p: Point) -> Result<()> {
    if p.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::input(
            field,
            format!(
                "({}, {}) m is out of range; allowed: finite coordinates (m)",
                p[0], p[1]
            ),
        ))
    }
}

impl System {
    /// The system of `spec`, after checking the model's mathematical domain
    /// (not the scenario's user-facing ranges, which are stricter; see this
    /// file's header): every number finite, H, V, T, gamma0, P_ave > 0,
    /// N >= 1, eta > 2, the budget as by [`Budget::new`], alpha_bar in [0, 1],
    /// and the end reachable from the start, T >= T_min = |w_f - w_i| N / ((N + 1) V).
    /// The error names the field (`system.eta`, `system.budget.pa_hat`, ...)
    /// and the allowed range.
    pub fn new(spec: SystemSpec) -> Result<System> {
        let s = &spec;
        check(
            "system.height",
            s.height,
            s.height > 0.0,
            "finite and > 0 m",
        )?;
        point("system.bob", s.bob)?;
        point("system.eve", s.eve)?;
        point("system.start", s.start)?;
        point("system.end", s.end)?;
        check("system.speed", s.speed, s.speed > 0.0, "finite and > 0 m/s")?;
        check(
            "system.duration",
            s.duration,
            s.duration > 0.0,
            "finite and > 0 s",
        )?;
        if s.slots == 0 {
            return Err(Error::input(
                "system.slots",
                "0 is out of range; allowed: >= 1",
            ));
        }
        check("system.gamma0", s.gamma0, s.gamma0 > 0.0, "finite and > 0")?;
        check("system.eta", s.eta, s.eta > 2.0, "finite and > 2")?;
        check("system.p_ave", s.p_ave, s.p_ave > 0.0, "finite and > 0 W")?;
        s.budget.check()?;
        check(
            "system.alpha_bar",
            s.alpha_bar,
            (0.0..=1.0).contains(&s.alpha_bar),
            "[0, 1]",
        )?;
        let t_min = minimum_duration(s.start, s.end, s.slots, s.speed);
        if !fits_minimum_duration(s.duration, t_min) {
            return Err(Error::input(
                "system.duration",
                format!(
                    "{} s is out of range; allowed: >= the minimum flight time T_min = \
                     |end - start| N / ((N + 1) V) = {t_min:.6} s",
                    s.duration
                ),
            ));
        }
        Ok(System {
            height: spec.height,
            bob: spec.bob,
            eve: spec.eve,
            start: spec.start,
            end: spec.end,
            speed: spec.speed,
            duration: spec.duration,
            slots: spec.slots,
            gamma0: spec.gamma0,
            eta: spec.eta,
            p_ave: spec.p_ave,
            budget: spec.budget,
            alpha_bar: spec.alpha_bar,
        })
    }

    /// The fields as a [`SystemSpec`]: `System::new(sys.spec()) == Ok(sys)`.
    pub fn spec(&self) -> SystemSpec {
        SystemSpec {
            height: self.height,
            bob: self.bob,
            eve: self.eve,
            start: self.start,
            end: self.end,
            speed: self.speed,
            duration: self.duration,
            slots: self.slots,
            gamma0: self.gamma0,
            eta: self.eta,
            p_ave: self.p_ave,
            budget: self.budget,
            alpha_bar: self.alpha_bar,
        }
    }
}

impl Budget {
    /// Average and peak powers (W) of Alice (C5, C6) and Bob (C7, C8): every
    /// entry finite and >= 0, each peak >= its average. The error names the
    /// field (`system.budget.pa_bar`, ...) and the allowed range.
    pub fn new(pa_bar: f64, pa_hat: f64, pb_bar: f64, pb_hat: f64) -> Result<Budget> {
        let b = Budget {
            pa_bar,
            pa_hat,
            pb_bar,
            pb_hat,
        };
        b.check()?;
        Ok(b)
    }

    /// The checks of [`Budget::new`] (also run by [`System::new`]).
    fn check(&self) -> Result<()> {
        let nonnegative = "finite and >= 0 W";
        check(
            "system.budget.pa_bar",
            self.pa_bar,
            self.pa_bar >= 0.0,
            nonnegative,
        )?;
        check(
            "system.budget.pa_hat",
            self.pa_hat,
            self.pa_hat >= self.pa_bar,
            &format!("finite and >= system.budget.pa_bar = {} W", self.pa_bar),
        )?;
        check(
            "system.budget.pb_bar",
            self.pb_bar,
            self.pb_bar >= 0.0,
            nonnegative,
        )?;
        check(
            "system.budget.pb_hat",
            self.pb_hat,
            self.pb_hat >= self.pb_bar,
            &format!("finite and >= system.budget.pb_bar = {} W", self.pb_bar),
        )
    }
}
