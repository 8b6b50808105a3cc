//! The physical system in linear SI units, derived from a validated scenario.
//! [`System::new`] and its plain twin [`SystemSpec`] are in `system_spec.rs`.

pub use super::system_spec::SystemSpec;

/// A point on the ground plane or the UAV's horizontal position, metres.
pub type Point = [f64; 2];

/// Everything the model, the solver and the simulator need, in SI units
/// (m, s, W, linear gains). Built by [`crate::scenario::Scenario::system`], or
/// from a [`SystemSpec`] by [`System::new`], which checks the model's domain;
/// read through the accessors named after the fields.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// UAV flying height H (m).
    pub(crate) height: f64,
    /// Bob's ground position w_b (m).
    pub(crate) bob: Point,
    /// Eve's ground position w_e (m).
    pub(crate) eve: Point,
    /// Initial position w_i (m).
    pub(crate) start: Point,
    /// Final position w_f (m).
    pub(crate) end: Point,
    /// UAV speed V (m/s).
    pub(crate) speed: f64,
    /// Mission time T (s).
    pub(crate) duration: f64,
    /// Number of slots N.
    pub(crate) slots: usize,
    /// Reference SNR gamma0 = beta0 / N0 (W^-1 m^2, linear).
    pub(crate) gamma0: f64,
    /// G2G path-loss exponent eta (> 2).
    pub(crate) eta: f64,
    /// Network average power P_ave (W).
    pub(crate) p_ave: f64,
    /// Power budget of the two nodes (C5-C8).
    pub(crate) budget: Budget,
    /// Fixed AN split alpha_bar used by the benchmark schemes.
    pub(crate) alpha_bar: f64,
}

/// Average and peak power limits (W): C5-C8. Built from outside the crate by
/// [`Budget::new`] (every entry finite and >= 0, each peak >= its average).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Alice's average power Pa_bar (C5).
    pub(crate) pa_bar: f64,
    /// Alice's peak power Pa_hat (C6).
    pub(crate) pa_hat: f64,
    /// Bob's average power Pb_bar (C7).
    pub(crate) pb_bar: f64,
    /// Bob's peak power Pb_hat (C8).
    pub(crate) pb_hat: f64,
}

impl Budget {
    /// Alice's average power Pa_bar (W, C5).
    pub fn pa_bar(&self) -> f64 {
        self.pa_bar
    }

    /// Alice's peak power Pa_hat (W, C6).
    pub fn pa_hat(&self) -> f64 {
        self.pa_hat
    }

    /// Bob's average power Pb_bar (W, C7).
    pub fn pb_bar(&self) -> f64 {
        self.pb_bar
    }

    /// Bob's peak power Pb_hat (W, C8).
    pub fn pb_hat(&self) -> f64 {
        self.pb_hat
    }
}

impl System {
    /// UAV flying height H (m).
    pub fn height(&self) -> f64 {
        self.height
    }

    /// Bob's ground position w_b (m).
    pub fn bob(&self) -> Point {
        self.bob
    }

    /// Eve's ground position w_e (m).
    pub fn eve(&self) -> Point {
        self.eve
    }

    /// Initial position w_i (m).
    pub fn start(&self) -> Point {
        self.start
    }

    /// Final position w_f (m).
    pub fn end(&self) -> Point {
        self.end
    }

    /// UAV speed V (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Mission time T (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Number of slots N.
    pub fn slots(&self) -> usize {
        self.slots
    }

    /// Reference SNR gamma0 = beta0 / N0 (W^-1 m^2, linear).
    pub fn gamma0(&self) -> f64 {
        self.gamma0
    }

    /// G2G path-loss exponent eta.
    pub fn eta(&self) -> f64 {
        self.eta
    }

    /// Network average power P_ave (W).
    pub fn p_ave(&self) -> f64 {
        self.p_ave
    }

    /// Power budget of the two nodes (C5-C8).
    pub fn budget(&self) -> Budget {
        self.budget
    }

    /// Fixed AN split alpha_bar used by the benchmark schemes.
    pub fn alpha_bar(&self) -> f64 {
        self.alpha_bar
    }

    /// Slot length delta = T / N (s).
    pub fn slot_length(&self) -> f64 {
        self.duration / self.slots as f64
    }

    /// Maximum displacement per slot d_max = V delta (m).
    pub fn max_step(&self) -> f64 {
        self.speed * self.slot_length()
    }

    /// Time at the centre of slot n (0-based), (n + 1/2) delta (s).
    pub fn slot_time(&self, n: usize) -> f64 {
        (n as f64 + 0.5) * self.slot_length()
    }
}

/// Euclidean distance between two horizontal points.
pub fn distance(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Minimum mission time T_min = |w_f - w_i| N / ((N + 1) V): N + 1 hops of at
/// most V T / N each (model.md, "Mobility").
pub fn minimum_duration(start: Point, end: Point, slots: usize, speed: f64) -> f64 {
    let n = slots as f64;
    distance(start, end) * n / ((n + 1.0) * speed)
}

/// Relative slack of the check T >= T_min: the rounding of [`minimum_duration`].
const MINIMUM_DURATION_SLACK: f64 = 1e-12;

/// True when a mission time of `duration` s is at least the minimum flight
/// time `t_min` s, up to a relative 1e-12 for rounding (false when either is
/// NaN). The one home of this check: [`System::new`] and the scenario's
/// `mobility.duration_s`.
pub fn fits_minimum_duration(duration: f64, t_min: f64) -> bool {
    duration >= t_min * (1.0 - MINIMUM_DURATION_SLACK)
}
