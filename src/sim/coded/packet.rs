//! One coded packet through the chain (docs/coded-sim.md section 3): its K
//! information bits (secret first, then the coset bits) drawn, encoded, mapped
//! to n 38.211 QAM symbols, sent symbol by symbol through the slot's channel
//! (phase I AN z, phase II forwarding, every impairment of the channel model),
//! then each receiver forms its unbiased observation of s with its own
//! effective noise variance, computes exact LLRs and decodes.

use super::code::PacketCode;
use super::hard::{HardTally, LevelTable, nearest_level};
use crate::sim::chain::CHUNK;
use crate::sim::chain::channel::{Block, Channel, Received};
use crate::sim::chain::fading::{bob_signal_noise, eve_signal_noise};
use crate::sim::chain::source::Emitted;
use crate::sim::joint_eve::lmmse_combiner;
use crate::sim::normal_block::LANES;
use crate::sim::qam::NrQam;
use crate::sim::rng::ItemStreams;
use num_complex::Complex64;
use rand::Rng;
use std::f64::consts::FRAC_1_SQRT_2;

/// Normals per channel use of a coded packet: z, then nu_a, nu_e1, nu_b, nu_e2.
const PER_SYMBOL: usize = 10;

/// How the receivers of a packet work.
#[derive(Debug, Clone, Copy)]
pub struct PacketPlan {
    /// Symbols per coherence block L (a packet starts a new block).
    pub coherence: u64,
    /// 1 - sqrt(rho): the share of his AN term Bob subtracts.
    pub an_keep: f64,
    /// Bob estimates his AN coefficient by least squares per block.
    pub ls: bool,
    pub baseline: bool,
    pub joint: bool,
    /// Secret bits S (the first S of the K information bits).
    pub secret: usize,
    pub max_iterations: u32,
    /// Also tally the hard decisions before decoding (docs/coded-sim.md
    /// section 7; Bob only with perfect cancellation).
    pub hard: bool,
}

/// Bit and block errors of one receiver on one packet.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RxErrors {
    /// Any of the K information bits wrong.
    pub block_error: bool,
    /// Wrong secret bits.
    pub secret_bit_errors: u64,
    pub iterations: u32,
}

/// The outcome of one packet at Bob, the paper's Eve and the joint Eve.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PacketOutcome {
    pub bob: RxErrors,
    pub eve: RxErrors,
    pub joint: RxErrors,
    /// With `PacketPlan::hard`: Bob's, the paper's Eve's, the joint Eve's tally.
    pub hard: [HardTally; 3],
}

/// Reusable buffers of one worker.
#[derive(Debug, Default)]
pub struct Workspace {
    info: Vec<u8>,
    coded: Vec<u8>,
    llr: [Vec<f32>; 3],
    /// Per symbol of the current block: Bob's sample and z (LS cancellation).
    ls_y: Vec<Complex64>,
    ls_z: Vec<Complex64>,
    /// The hard-decision tables of the current block, per receiver.
    tables: [LevelTable; 3],
}

/// A unit-gain observation r = s + n with its complex noise variance.
#[derive(Debug, Clone, Copy)]
struct OneTap {
    inv: Complex64,
    sigma2: f64,
}

impl OneTap {
    /// y = c s + noise of variance `noise`: equaliser 1 / c and variance noise / |c|^2.
    fn new(c: Complex64, noise: f64) -> Self {
        let p = c.norm_sqr();
        if p > 0.0 {
            OneTap {
                inv: c.inv(),
                sigma2: noise / p,
            }
        } else {
            OneTap {
                inv: Complex64::new(0.0, 0.0),
                sigma2: f64::INFINITY,
            }
        }
    }
}

/// The joint Eve's LMMSE combiner of a block, scaled to an unbiased estimate.
#[derive(Debug, Clone, Copy)]
struct JointTap {
    w1c: Complex64,
    w2c: Complex64,
    sigma2: f64,
    v1: Complex64,
}

impl JointTap {
    /// docs/joint-eve.md: w from (c_s, c_z, d2, v_1), SINR gamma_J; r = w^H y / gamma_J.
    fn new(b: &Block) -> Self {
        let c_s = b.he * b.sa;
        let c_z = b.he * b.fwd * b.kz;
        let d2 = 1.0 + (b.he * b.fwd).norm_sqr();
        let (w, g) = lmmse_combiner(c_s, c_z, d2, b.v1);
        let u = if g > 0.0 { 1.0 / g } else { 0.0 };
        JointTap {
            w1c: w[0].conj() * u,
            w2c: w[1].conj() * u,
            sigma2: if g > 0.0 { 1.0 / g } else { f64::INFINITY },
            v1: b.v1,
        }
    }
}

/// Draw `k` uniform bits, 64 per generator word (lowest bit first).
pub(crate) fn draw_bits<R: Rng + ?Sized>(k: usize, out: &mut Vec<u8>, rng: &mut R) {
    out.clear();
    while out.len() < k {
        let w = rng.next_u64();
        let take = (k - out.len()).min(64);
        out.extend((0..take).map(|i| ((w >> i) & 1) as u8));
    }
}

/// Send one packet over `ch` and decode it at every receiver of `plan`.
/// Per channel use: z, then the channel's four noises, in chunks of
/// [`CHUNK`] symbols from the block generator of `st` (its slow path, the bits
/// and the block coefficients on its scalar generator).
pub fn run_packet<C: Channel>(
    ch: &C,
    plan: &PacketPlan,
    code: &mut PacketCode,
    qam: &NrQam,
    ws: &mut Workspace,
    st: &mut ItemStreams,
) -> PacketOutcome {
    let qm = qam.bits_per_symbol();
    let (k, e) = (code.k(), code.e());
    let n = e / qm;
    let mut buf = [0.0f64; PER_SYMBOL * CHUNK];
    draw_bits(k, &mut ws.info, &mut st.rng);
    code.encode(&ws.info, &mut ws.coded);
    for l in ws.llr.iter_mut() {
        l.clear();
        l.resize(e, 0.0);
    }
    let mut hard = [HardTally::default(); 3];
    let mut t = 0usize;
    while t < n {
        let len = (plan.coherence as usize).min(n - t);
        let b = ch.block(&mut st.rng);
        let (c_b, n_b) = bob_signal_noise(&b, plan.an_keep);
        let bob = OneTap::new(c_b, n_b);
        let (c_e, n_e) = eve_signal_noise(&b);
        let eve = OneTap::new(c_e, n_e);
        let joint = JointTap::new(&b);
        let an = b.bob_an() * plan.an_keep;
        // Which receivers' hard decisions are checked in this block.
        let checked = if plan.hard {
            let on = [!plan.ls, plan.baseline, plan.joint];
            let s2 = [bob.sigma2, eve.sigma2, joint.sigma2];
            let mut c = [false; 3];
            for rx in 0..3 {
                c[rx] = on[rx] && s2[rx] > 0.0 && s2[rx].is_finite();
                if c[rx] {
                    ws.tables[rx].fill(qam.levels(), s2[rx]);
                }
            }
            c
        } else {
            [false; 3]
        };
        ws.ls_y.clear();
        ws.ls_z.clear();
        for u in t..t + len {
            let j = (u - t) % CHUNK;
            if j == 0 {
                let drawn = ((t + len - u).min(CHUNK) * PER_SYMBOL).next_multiple_of(LANES);
                st.normals
                    .fill(&mut buf[..drawn], FRAC_1_SQRT_2, &mut st.rng);
            }
            let nu = &buf[j * PER_SYMBOL..(j + 1) * PER_SYMBOL];
            let sent = &ws.coded[u * qm..(u + 1) * qm];
            let s = qam.map(sent);
            let dims = dimension_indices(sent);
            let em = Emitted {
                s,
                bits: 0,
                z: Complex64::new(nu[0], nu[1]),
            };
            let y: Received = ch.transmit(&b, &em, nu[2..].try_into().unwrap());
            let bits = u * qm..(u + 1) * qm;
            if plan.ls {
                ws.ls_y.push(y.yb);
                ws.ls_z.push(em.z);
            } else {
                let r = (y.yb - an * em.z) * bob.inv;
                qam.llrs(r, bob.sigma2, &mut ws.llr[0][bits.clone()]);
                if checked[0] {
                    tally(&mut hard[0], &ws.tables[0], qam, r, dims);
                }
            }
            if plan.baseline {
                let r = y.ye2 * eve.inv;
                qam.llrs(r, eve.sigma2, &mut ws.llr[1][bits.clone()]);
                if checked[1] {
                    tally(&mut hard[1], &ws.tables[1], qam, r, dims);
                }
            }
            if plan.joint {
                let ye1 = joint.v1 * em.z + y.nu_e1;
                let r = joint.w1c * ye1 + joint.w2c * y.ye2;
                qam.llrs(r, joint.sigma2, &mut ws.llr[2][bits]);
                if checked[2] {
                    tally(&mut hard[2], &ws.tables[2], qam, r, dims);
                }
            }
        }
        if plan.ls {
            ls_block_llrs(&b, qam, t, ws);
        }
        t += len;
    }
    let mut out = PacketOutcome {
        hard,
        ..PacketOutcome::default()
    };
    let which = [(0, true), (1, plan.baseline), (2, plan.joint)];
    for (rx, on) in which {
        if !on {
            continue;
        }
        let d = code.decode(&ws.llr[rx], plan.max_iterations);
        let errs = RxErrors {
            block_error: d.bits != ws.info,
            secret_bit_errors: d.bits[..plan.secret]
                .iter()
                .zip(&ws.info[..plan.secret])
                .filter(|(a, b)| a != b)
                .count() as u64,
            iterations: d.iterations,
        };
        match rx {
            0 => out.bob = errs,
            1 => out.eve = errs,
            _ => out.joint = errs,
        }
    }
    out
}

/// Bob with LS-estimated cancellation: from the block's own samples
/// c_hat = z^H y / ||z||^2 (docs/impairments.md section 2), then r = (y -
/// c_hat z) / c with the noise variance of perfect cancellation (Bob does not
/// know his estimation error: mismatched LLRs, docs/coded-sim.md section 2).
fn ls_block_llrs(b: &Block, qam: &NrQam, t0: usize, ws: &mut Workspace) {
    let qm = qam.bits_per_symbol();
    let (num, den) = ws
        .ls_y
        .iter()
        .zip(&ws.ls_z)
        .fold((Complex64::new(0.0, 0.0), 0.0), |(n, d), (y, z)| {
            (n + z.conj() * y, d + z.norm_sqr())
        });
    let c_hat = if den > 0.0 { num / den } else { num };
    let (c_b, n_b) = bob_signal_noise(b, 1.0);
    let bob = OneTap::new(c_b, n_b);
    for (j, (y, z)) in ws.ls_y.iter().zip(&ws.ls_z).enumerate() {
        let u = t0 + j;
        let r = (y - c_hat * z) * bob.inv;
        qam.llrs(r, bob.sigma2, &mut ws.llr[0][u * qm..(u + 1) * qm]);
    }
}

/// The level indices (real, imaginary) of a symbol's bits b0 b1 .. (38.211:
/// even bits the real part, c0 most significant).
fn dimension_indices(b: &[u8]) -> (usize, usize) {
    let (mut i, mut q) = (0usize, 0usize);
    for pair in b.chunks_exact(2) {
        i = (i << 1) | usize::from(pair[0] & 1);
        q = (q << 1) | usize::from(pair[1] & 1);
    }
    (i, q)
}

/// One symbol's hard decisions (the nearest level per dimension) into `t`,
/// with their exact conditional mean and variance from the block's table.
fn tally(t: &mut HardTally, tab: &LevelTable, qam: &NrQam, r: Complex64, (i, q): (usize, usize)) {
    let lv = qam.levels();
    let (di, dq) = (nearest_level(lv, r.re), nearest_level(lv, r.im));
    t.bits += qam.bits_per_symbol() as u64;
    t.errors += u64::from((di ^ i).count_ones() + (dq ^ q).count_ones());
    t.mean += tab.mean[i] + tab.mean[q];
    t.variance += tab.var[i] + tab.var[q];
}
