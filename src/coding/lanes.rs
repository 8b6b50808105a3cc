//! The lane kernels of the fixed-point layered min-sum decoder (docs/coding.md §4):
//! one base-graph row (a layer of Z checks) at a time, every loop over `zp`
//! contiguous i16 lanes (Z rounded up to a multiple of [`LANES`]) with
//! branch-free selects and saturating arithmetic, which the compiler turns
//! into vector code (AVX-512BW or AVX2 chosen at run time, else SSE2).

use super::base_graph::Edge;

/// Lane granularity: Z is padded to a multiple of this (one AVX-512 register of i16).
pub(crate) const LANES: usize = 32;

/// Largest magnitude of an APP or message: i16 saturation, kept symmetric (no -32768).
pub(crate) const VMAX: i16 = i16::MAX;

/// The compressed check messages of one layer (docs/coding.md §4): per check
/// lane the scaled smallest and second-smallest |t|, the edge of the smallest,
/// and the sign product (0 or -1); the per-edge signs live in `signs`.
pub(crate) struct RowMessages<'a> {
    pub min1: &'a mut [i16],
    pub min2: &'a mut [i16],
    pub index: &'a mut [i16],
    pub sign: &'a mut [i16],
}

/// Lane geometry of a code: Z, Z padded to [`LANES`], and the APP block stride.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Geometry {
    pub z: usize,
    pub zp: usize,
    pub stride: usize,
}

impl Geometry {
    /// Z lanes padded to `zp`; each APP block Z + zp long (two copies + padding).
    pub(super) fn new(z: usize) -> Self {
        let zp = z.div_ceil(LANES) * LANES;
        Geometry {
            z,
            zp,
            stride: z + zp,
        }
    }
}

/// Scratch of one layer: t per edge (`deg * zp`), the running minima, the parity.
pub(crate) struct LayerScratch<'a> {
    pub t: &'a mut [i16],
    pub n1: &'a mut [i16],
    pub n2: &'a mut [i16],
    pub nix: &'a mut [i16],
    pub nsp: &'a mut [i16],
    pub parity: &'a mut [i16],
}

/// The normalisation alpha = 0.75 of docs/coding.md §4 in integers: m - floor(m/4).
#[inline(always)]
fn scale(m: i16) -> i16 {
    m - (m >> 2)
}

/// One layer update (docs/coding.md §4). `app` holds each variable block c
/// twice at `c * stride` (Z values, then the same Z again, then padding), so the
/// Z values rotated by shift s are the contiguous `app[c * stride + s..][..zp]`.
/// Pass 1 fuses the gather with the minimum search: t = APP - R_old (R_old
/// rebuilt from the compressed messages and the stored sign of t), the new
/// min1/min2/index/sign product, the new signs. Pass 2 writes APP = t + R_new
/// back and XORs the new APPs per check: returns whether every one of the Z
/// checks of this row holds on the hard decisions just written.
#[inline(always)]
pub(crate) fn layer(
    row: &[Edge],
    g: Geometry,
    app: &mut [i16],
    msg: RowMessages<'_>,
    signs: &mut [i8],
    scr: LayerScratch<'_>,
) -> bool {
    let Geometry { z, zp, stride } = g;
    let (m1, m2) = (&mut msg.min1[..zp], &mut msg.min2[..zp]);
    let (ix, sp) = (&mut msg.index[..zp], &mut msg.sign[..zp]);
    let (n1, n2) = (&mut scr.n1[..zp], &mut scr.n2[..zp]);
    let (nix, nsp) = (&mut scr.nix[..zp], &mut scr.nsp[..zp]);
    n1.fill(VMAX);
    n2.fill(VMAX);
    nix.fill(0);
    nsp.fill(0);
    for (e, edge) in row.iter().enumerate() {
        let base = edge.col as usize * stride + edge.shift as usize;
        let a = &app[base..base + zp];
        let sg = &mut signs[e * zp..(e + 1) * zp];
        let t = &mut scr.t[e * zp..(e + 1) * zp];
        let eu = e as i16;
        for r in 0..zp {
            let mag = if ix[r] == eu { m2[r] } else { m1[r] };
            let neg = (sp[r] ^ sg[r] as i16) < 0;
            let old = if neg { -mag } else { mag };
            let v = a[r].saturating_sub(old).max(-VMAX);
            t[r] = v;
            let m = v.abs();
            let new = m < n1[r];
            n2[r] = if new { n1[r] } else { n2[r].min(m) };
            n1[r] = if new { m } else { n1[r] };
            nix[r] = if new { eu } else { nix[r] };
            nsp[r] ^= v;
            sg[r] = (v >> 15) as i8;
        }
    }
    for r in 0..zp {
        m1[r] = scale(n1[r]);
        m2[r] = scale(n2[r]);
        ix[r] = nix[r];
        sp[r] = nsp[r] >> 15;
    }
    let par = &mut scr.parity[..zp];
    par.fill(0);
    for (e, edge) in row.iter().enumerate() {
        let cb = edge.col as usize * stride;
        let s = edge.shift as usize;
        let t = &scr.t[e * zp..(e + 1) * zp];
        let out = &mut app[cb + s..cb + s + zp];
        let eu = e as i16;
        for r in 0..zp {
            let mag = if ix[r] == eu { m2[r] } else { m1[r] };
            let neg = (sp[r] ^ t[r]) < 0;
            let a = t[r].saturating_add(if neg { -mag } else { mag }).max(-VMAX);
            out[r] = a;
            par[r] ^= a;
        }
        // Restore the two copies: [0, s) from [Z, Z + s), [Z + s, 2Z) from [s, Z).
        app.copy_within(cb + z..cb + z + s, cb);
        app.copy_within(cb + s..cb + z, cb + z + s);
    }
    par[..z].iter().fold(0i16, |acc, &p| acc | p) >= 0
}

/// Whether the hard decisions (sign bits of `app`) satisfy all Z checks of every
/// row in `rows`: the exact syndrome (docs/coding.md §4).
#[inline(always)]
pub(crate) fn syndrome_holds(
    rows: &[Vec<Edge>],
    g: Geometry,
    app: &[i16],
    acc: &mut [i16],
) -> bool {
    let Geometry { z, zp, stride } = g;
    let acc = &mut acc[..zp];
    rows.iter().all(|row| {
        acc.fill(0);
        for edge in row {
            let base = edge.col as usize * stride + edge.shift as usize;
            for (x, &a) in acc.iter_mut().zip(&app[base..base + zp]) {
                *x ^= a;
            }
        }
        acc[..z].iter().fold(0i16, |m, &p| m | p) >= 0
    })
}
