//! One coded packet through the chain (docs/coded-sim.md section 3): its K
//! information bits (secret first, then the coset bits) drawn, encoded, mapped
//! to n 38.211 QAM symbols, sent symbol by symbol through the slot's channel
//! (phase I AN z, phase II forwarding, every impairment of the channel model),
//! then each receiver forms its unbiased observation of s with its own
//! effective noise variance, computes exact LLRs and decodes.

use super::code::PacketCode;
use crate::sim::chain::channel::{Block, Channel, Received};
use crate::sim::chain::fading::{bob_signal_noise, eve_signal_noise};
use crate::sim::chain::source::Emitted;
use crate::sim::chain::source::cn;
use crate::sim::joint_eve::lmmse_combiner;
use crate::sim::normal::standard_normal;
use crate::sim::qam::NrQam;
use num_complex::Complex64;
use rand::Rng;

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

/// Draw `k` uniform bits.
fn draw_bits<R: Rng + ?Sized>(k: usize, out: &mut Vec<u8>, rng: &mut R) {
    out.clear();
    while out.len() < k {
        let w = rng.next_u64();
        let take = (k - out.len()).min(64);
        out.extend((0..take).map(|i| ((w >> i) & 1) as u8));
    }
}

/// Send one packet over `ch` and decode it at every receiver of `plan`.
pub fn run_packet<C: Channel, R: Rng + ?Sized>(
    ch: &C,
    plan: &PacketPlan,
    code: &mut PacketCode,
    qam: &NrQam,
    ws: &mut Workspace,
    rng: &mut R,
) -> PacketOutcome {
    let qm = qam.bits_per_symbol();
    let (k, e) = (code.k(), code.e());
    let n = e / qm;
    draw_bits(k, &mut ws.info, rng);
    code.encode(&ws.info, &mut ws.coded);
    for l in ws.llr.iter_mut() {
        l.clear();
        l.resize(e, 0.0);
    }
    let mut t = 0usize;
    while t < n {
        let len = (plan.coherence as usize).min(n - t);
        let b = ch.block(rng);
        let (c_b, n_b) = bob_signal_noise(&b, plan.an_keep);
        let bob = OneTap::new(c_b, n_b);
        let (c_e, n_e) = eve_signal_noise(&b);
        let eve = OneTap::new(c_e, n_e);
        let joint = JointTap::new(&b);
        let an = b.bob_an() * plan.an_keep;
        ws.ls_y.clear();
        ws.ls_z.clear();
        for u in t..t + len {
            let s = qam.map(&ws.coded[u * qm..(u + 1) * qm]);
            let em = Emitted {
                s,
                bits: 0,
                z: cn(rng),
            };
            let nu: [f64; 8] =
                std::array::from_fn(|_| standard_normal(rng) * std::f64::consts::FRAC_1_SQRT_2);
            let y: Received = ch.transmit(&b, &em, &nu);
            let bits = u * qm..(u + 1) * qm;
            if plan.ls {
                ws.ls_y.push(y.yb);
                ws.ls_z.push(em.z);
            } else {
                let r = (y.yb - an * em.z) * bob.inv;
                qam.llrs(r, bob.sigma2, &mut ws.llr[0][bits.clone()]);
            }
            if plan.baseline {
                qam.llrs(y.ye2 * eve.inv, eve.sigma2, &mut ws.llr[1][bits.clone()]);
            }
            if plan.joint {
                let ye1 = joint.v1 * em.z + y.nu_e1;
                let r = joint.w1c * ye1 + joint.w2c * y.ye2;
                qam.llrs(r, joint.sigma2, &mut ws.llr[2][bits]);
            }
        }
        if plan.ls {
            ls_block_llrs(&b, qam, t, ws);
        }
        t += len;
    }
    let mut out = PacketOutcome::default();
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
