//! The linear-time QC encoder: bit-exact against ldpc-toolbox's generic
//! (Gaussian-elimination) encoder on small (BG, Z), and H x = 0 on every (BG, Z).

use ldpc_toolbox::encoder::Encoder;
use ldpc_toolbox::gf2::GF2;
use ndarray::Array1;
use num_traits::{One, Zero};
use rand::{Rng, RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use uavsec::coding::{BaseGraph, NrLdpc};
use uavsec::test_support::coding::base_graph::{kb_columns, lifting_sizes};

/// A code on `bg` whose Z_c is exactly `z` (K' = K_b (Z_prev) + 1 or so).
fn code_with_z(bg: BaseGraph, z: usize) -> NrLdpc {
    // Largest K' with this Z: K_b Z, K_b as the standard picks it for that K'.
    let k = (1..=bg.systematic_cols() * z)
        .rev()
        .find(|&k| {
            uavsec::coding::select_lifting_size(bg, k) == Some(z) && kb_columns(bg, k) * z >= k
        })
        .expect("some K' selects this Z");
    NrLdpc::with_base_graph(bg, k, 2 * bg.cols() * z).unwrap()
}

fn random_bits(rng: &mut impl Rng, n: usize) -> Vec<u8> {
    (0..n).map(|_| rng.random_range(0..2u8)).collect()
}

/// H x over GF(2) with ldpc-toolbox's sparse H (an independent route to the shifts' use).
fn syndrome_weight(c: &NrLdpc, x: &[u8]) -> usize {
    let h = c.graph().toolbox_matrix();
    (0..h.num_rows())
        .filter(|&r| h.iter_row(r).fold(0u8, |a, &j| a ^ x[j]) != 0)
        .count()
}

#[test]
fn every_bg_and_z_gives_codewords() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20);
    for bg in [BaseGraph::Bg1, BaseGraph::Bg2] {
        for z in lifting_sizes() {
            let c = code_with_z(bg, z);
            assert_eq!(c.lifting_size(), z);
            let info = random_bits(&mut rng, c.k());
            let x = c.encode_codeword(&info);
            assert_eq!(x.len(), bg.cols() * z);
            assert_eq!(&x[..c.k()], &info[..], "systematic");
            assert!(
                x[c.k()..c.k_padded()].iter().all(|&b| b == 0),
                "fillers are 0"
            );
            assert_eq!(syndrome_weight(&c, &x), 0, "{bg:?} Z={z}");
        }
    }
}

#[test]
fn bit_exact_against_toolbox_generic_encoder() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    for (bg, z) in [
        (BaseGraph::Bg2, 2),
        (BaseGraph::Bg2, 5),
        (BaseGraph::Bg2, 13),
        (BaseGraph::Bg1, 2),
        (BaseGraph::Bg1, 7),
    ] {
        let c = code_with_z(bg, z);
        let reference = Encoder::from_h(&c.graph().toolbox_matrix()).unwrap();
        for _ in 0..5 {
            let info = random_bits(&mut rng, c.k());
            let x = c.encode_codeword(&info);
            let msg: Array1<GF2> = x[..c.k_padded()]
                .iter()
                .map(|&b| if b == 1 { GF2::one() } else { GF2::zero() })
                .collect();
            let want: Vec<u8> = reference
                .encode(&msg)
                .iter()
                .map(|&b| u8::from(b == GF2::one()))
                .collect();
            assert_eq!(x, want, "{bg:?} Z={z}");
        }
    }
}

#[test]
fn rate_matched_encode_is_bit_selection_of_the_codeword() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(22);
    for (k, e) in [(100, 150), (1000, 1500), (4000, 5000), (300, 5000)] {
        let c = NrLdpc::new(k, e).unwrap();
        let info = random_bits(&mut rng, k);
        let full = c.encode_codeword(&info);
        assert_eq!(c.encode(&info), c.rate_match(&full), "K'={k} E={e}");
    }
}
