//! The physical system in linear SI units, derived from a validated scenario.

/// A point on the ground plane or the UAV's horizontal position, metres.
pub type Point = [f64; 2];

/// Everything the model, the solver and the simulator need, in SI units
/// (m, s, W, linear gains). Built by [`crate::scenario::Scenario::system`].
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// UAV flying height H (m).
    pub height: f64,
    /// Bob's ground position w_b (m).
    pub bob: Point,
    /// Eve's ground position w_e (m).
    pub eve: Point,
    /// Initial position w_i (m).
    pub start: Point,
    /// Final position w_f (m).
    pub end: Point,
    /// UAV speed V (m/s).
    pub speed: f64,
    /// Mission time T (s).
    pub duration: f64,
    /// Number of slots N.
    pub slots: usize,
    /// Reference SNR gamma0 = beta0 / N0 (W^-1 m^2, linear).
    pub gamma0: f64,
    /// G2G path-loss exponent eta (> 2).
    pub eta: f64,
    /// Network average power P_ave (W).
    pub p_ave: f64,
    /// Power budget of the two nodes (C5-C8).
    pub budget: Budget,
    /// Fixed AN split alpha_bar used by the benchmark schemes.
    pub alpha_bar: f64,
}

/// Average and peak power limits (W): C5-C8.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Alice's average power Pa_bar (C5).
    pub pa_bar: f64,
    /// Alice's peak power Pa_hat (C6).
    pub pa_hat: f64,
    /// Bob's average power Pb_bar (C7).
    pub pb_bar: f64,
    /// Bob's peak power Pb_hat (C8).
    pub pb_hat: f64,
}

impl System {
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
