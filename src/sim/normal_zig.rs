//! The ziggurat of the chain's block normals (docs/statistics.md "Random
//! numbers"): [`LAYERS`] boxes of equal area over exp(-x^2/2), built at first
//! use from one constant ([`ZIG_R`]) with `libm` (pure Rust, so the tables have
//! the same bits on every machine), each box's width packed with its
//! fast-accept bound into one 64-bit entry so that the vectorised first try
//! needs one table load ([`first_try`]); and the steps after a failed first
//! try ([`slow`]): the wedge test with an exp-free squeeze, the base strip and
//! the tail.

use rand::Rng;
use std::sync::LazyLock;

/// Boxes of the ziggurat; a word's low 10 bits pick one.
pub const LAYERS: usize = 1024;

/// R, the start of the tail: the largest f64 for which the boxes close at the
/// top (`F[LAYERS] >= 1`); the bisection [`bisect_r`] finds it (tested).
pub const ZIG_R: f64 = 4.03884984611068;

/// Bits of the fast-accept bound kept in a packed width's low mantissa bits.
const Q_BITS: u32 = 16;
const Q_MASK: u64 = (1 << Q_BITS) - 1;
/// |v| < 2^53, so `|v| >> 37` are its top 16 bits.
const Q_SHIFT: u32 = 53 - Q_BITS;
/// 2^53: a word's signed odd integer v in (-2^53, 2^53) times width / 2^53 is x.
const TWO53: f64 = 9_007_199_254_740_992.0;

/// The ziggurat's tables (docs/statistics.md "Random numbers").
#[derive(Debug, Clone)]
pub struct ZigTables {
    /// Box i's width / 2^53 as f64 bits, its low 16 bits the fast bound q_i:
    /// a draw of box i with |v| < q_i 2^37 lies under the density.
    pub packed: [u64; LAYERS],
    /// `x[i]` = f^-1(F[i]), box i's edge under the curve (`x[0]` = R + T(R)/f(R),
    /// `x[1]` = R, `x[LAYERS]` = 0).
    pub x: [f64; LAYERS + 1],
    /// `f[i]`: box i spans heights [f[i], f[i+1]) (`f[1]` = f(R), f[LAYERS] >= 1).
    pub f: [f64; LAYERS + 1],
    /// The common box area (base box: width times f(R)).
    pub area: f64,
}

impl ZigTables {
    /// Box i's width (the packed entry as a float, times 2^53).
    pub fn width(&self, i: usize) -> f64 {
        f64::from_bits(self.packed[i]) * TWO53
    }
}

/// The tables of [`ZIG_R`], built once.
pub fn tables() -> &'static ZigTables {
    static T: LazyLock<ZigTables> =
        LazyLock::new(|| build(ZIG_R).expect("the ziggurat closes at ZIG_R (tested)"));
    &T
}

/// The unnormalised normal density f(x) = exp(-x^2/2).
fn dens(x: f64) -> f64 {
    libm::exp(-0.5 * x * x)
}

/// f^-1(y) for y in (0, 1], 0 for y >= 1.
fn dens_inv(y: f64) -> f64 {
    if y >= 1.0 {
        0.0
    } else {
        libm::sqrt(-2.0 * libm::log(y))
    }
}

/// The smallest packed entry whose width is >= `edge` and whose low bits are `q`.
fn pack_up(edge: f64, q: u64) -> u64 {
    let b = (edge / TWO53).to_bits();
    let p = (b & !Q_MASK) | q;
    if p < b { p + (1 << Q_BITS) } else { p }
}

/// The fast bound of a box of width `width` whose points with x < `next` lie
/// under the density: floor(2^16 next / width) - 1 (one step of margin).
fn fast_bound(next: f64, width: f64) -> u64 {
    ((next / width * (1u64 << Q_BITS) as f64) as u64).saturating_sub(1)
}

/// Box entry over `edge` whose next edge is `next_of(width)`: the bound is
/// lowered until it is valid for the width it is packed into.
fn packed_box(edge: f64, next_of: impl Fn(f64) -> f64) -> (u64, f64) {
    let mut q = fast_bound(next_of(edge), edge);
    loop {
        let p = pack_up(edge, q);
        let width = f64::from_bits(p) * TWO53;
        let next = next_of(width);
        let valid = fast_bound(next, width);
        if valid >= q {
            return (p, next);
        }
        q = valid;
    }
}

/// Why a trial R gives no tables.
#[derive(Debug, PartialEq)]
pub enum Closure {
    /// The boxes reach f = 1 before the last one: R is too small.
    Early,
    /// The last box ends below f = 1: R is too large.
    Open,
}

/// The tables for tail start `r`: the base box has width >= R + T(R)/f(R) and
/// area `area` = width f(R); box i >= 1 has width >= f^-1(F[i]) and height
/// area / width, so every box has the same area whatever the rounding of widths.
pub fn build(r: f64) -> Result<ZigTables, Closure> {
    let fr = dens(r);
    let tail = (std::f64::consts::PI / 2.0).sqrt() * libm::erfc(r / std::f64::consts::SQRT_2);
    let x0 = r + tail / fr;
    let mut t = ZigTables {
        packed: [0; LAYERS],
        x: [0.0; LAYERS + 1],
        f: [0.0; LAYERS + 1],
        area: 0.0,
    };
    let (p0, _) = packed_box(x0, |_| r);
    t.area = f64::from_bits(p0) * TWO53 * fr;
    t.packed[0] = p0;
    (t.x[0], t.x[1], t.f[1]) = (x0, r, fr);
    for i in 1..LAYERS {
        let (fi, a) = (t.f[i], t.area);
        let (p, next) = packed_box(t.x[i], |w| dens_inv(fi + a / w));
        t.packed[i] = p;
        t.f[i + 1] = fi + a / (f64::from_bits(p) * TWO53);
        t.x[i + 1] = next;
        if t.f[i + 1] >= 1.0 && i + 1 < LAYERS {
            return Err(Closure::Early);
        }
    }
    if t.f[LAYERS] >= 1.0 {
        Ok(t)
    } else {
        Err(Closure::Open)
    }
}

/// The largest R in (3, 5) whose boxes close (bisection to adjacent floats).
pub fn bisect_r() -> f64 {
    let (mut lo, mut hi) = (3.0f64, 5.0f64);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return lo;
        }
        match build(mid) {
            Ok(_) | Err(Closure::Early) => lo = mid,
            Err(Closure::Open) => hi = mid,
        }
    }
}

/// A word's box (low 10 bits) and odd integer v in (-2^53, 2^53) (top 53 bits).
#[inline(always)]
pub(crate) fn split(w: u64) -> (usize, i64) {
    (
        (w & (LAYERS as u64 - 1)) as usize,
        ((w >> 11) as i64) * 2 + 1 - (1i64 << 53),
    )
}

/// The first try of word `w`: x = v width / 2^53 and whether it passed the
/// fast test |v| < q 2^37 (integer ops and one IEEE multiply: same bits on
/// every instruction set).
#[inline(always)]
pub(crate) fn first_try(w: u64, packed: &[u64; LAYERS]) -> (f64, bool) {
    let (i, v) = split(w);
    let e = packed[i];
    (
        (v as f64) * f64::from_bits(e),
        (v.unsigned_abs() >> Q_SHIFT) < (e & Q_MASK),
    )
}

/// The ziggurat after the failed first try of word `w`: box 0's strip and the
/// tail, box i's wedge (squeeze, else exp), and on rejection a new try with a
/// word of `rng`.
#[cold]
#[inline(never)]
pub(crate) fn slow<R: Rng + ?Sized>(rng: &mut R, mut w: u64, t: &ZigTables) -> f64 {
    loop {
        let (x, fast) = first_try(w, &t.packed);
        if fast {
            return x;
        }
        let i = split(w).0;
        let ax = x.abs();
        if i == 0 {
            // Width >= x[0]: [R, x[0]) enters the tail, beyond it rejects.
            if ax < ZIG_R {
                return x;
            }
            if ax < t.x[0] {
                return tail(rng, x < 0.0);
            }
        } else if ax <= t.x[i + 1] {
            return x;
        } else if ax < t.x[i] {
            let (f_top, f_bot) = (t.f[i + 1], t.f[i]);
            let y = f_top + (f_bot - f_top) * uniform01(rng);
            let below = wedge_squeeze(ax, y, t.x[i + 1], t.x[i], f_top.min(1.0), f_bot)
                .unwrap_or_else(|| y < libm::exp(-0.5 * x * x));
            if below {
                return x;
            }
        }
        w = rng.next_u64();
    }
}

/// Margin of the squeeze's bounds (heights in [0, 1]; f64 error ~1e-16).
const SQUEEZE_MARGIN: f64 = 1e-12;

/// Whether height `y` at |x| = `ax` in a wedge over [a, b] (f(a) = `fa`,
/// f(b) = `fb`) is below the density, when bounds decide it: f is convex on
/// [1, inf) (chord above, tangents below) and concave on [0, 1] (the
/// reverse); on the top box (a = 0) 1 - t <= exp(-t) <= 1 - t + t^2/2 with
/// t = x^2/2 (tighter there); None when y is within the band (then exp).
#[inline]
pub fn wedge_squeeze(ax: f64, y: f64, a: f64, b: f64, fa: f64, fb: f64) -> Option<bool> {
    if a == 0.0 {
        let t = 0.5 * ax * ax;
        if y < 1.0 - t - SQUEEZE_MARGIN {
            return Some(true);
        }
        if y >= 1.0 - t + 0.5 * t * t + SQUEEZE_MARGIN {
            return Some(false);
        }
        return None;
    }
    let chord = fa + (fb - fa) * ((ax - a) / (b - a));
    let tangent_a = fa * (1.0 - a * (ax - a));
    let tangent_b = fb * (1.0 + b * (b - ax));
    if a >= 1.0 {
        if y >= chord + SQUEEZE_MARGIN {
            return Some(false);
        }
        if y < tangent_a.max(tangent_b) - SQUEEZE_MARGIN {
            return Some(true);
        }
    } else if b <= 1.0 {
        if y < chord - SQUEEZE_MARGIN {
            return Some(true);
        }
        if y >= tangent_a.min(tangent_b) + SQUEEZE_MARGIN {
            return Some(false);
        }
    }
    None
}

/// 53-bit uniform on [0, 1).
#[inline]
fn uniform01<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// 52-bit uniform on (0, 1).
#[inline]
fn open01<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    super::normal::with_exponent(rng.next_u64() >> 12, 0) - (1.0 - f64::EPSILON / 2.0)
}

/// The normal tail beyond R (Marsaglia's exponential rejection).
fn tail<R: Rng + ?Sized>(rng: &mut R, negative: bool) -> f64 {
    let (mut x, mut y) = (1.0f64, 0.0f64);
    while -2.0 * y < x * x {
        x = libm::log(open01(rng)) / ZIG_R;
        y = libm::log(open01(rng));
    }
    if negative { x - ZIG_R } else { ZIG_R - x }
}
