//! 5G NR LDPC sizes against TS 38.212 by hand: base graph (7.2.2), K_b and Z_c
//! (5.2.2, Table 5.3.2-1), fillers, N_cb and k0 (5.4.2.1), and the range errors.

use uavsec::coding::{BaseGraph, CodeError, NrLdpc, select_base_graph};

/// (K', E) -> (BG, Z_c, K, F, N_cb), each worked out by hand from 38.212.
#[test]
fn sizes_match_hand_worked_examples() {
    let cases = [
        // A <= 292 -> BG2; K' <= 192 -> K_b = 6; 6*16 < 100 <= 6*18.
        (100, 300, BaseGraph::Bg2, 18, 180, 80, 50 * 18),
        // A <= 3824, R = 0.667 <= 0.67 -> BG2; K_b = 10; 10*96 < 1000 <= 10*104.
        (1000, 1500, BaseGraph::Bg2, 104, 1040, 40, 50 * 104),
        // A = 3000 <= 3824 but R = 0.75 > 0.67 -> BG1; 22*128 < 3000 <= 22*144.
        (3000, 4000, BaseGraph::Bg1, 144, 3168, 168, 66 * 144),
        // A > 3824, R = 0.8 -> BG1; 22*176 < 4000 <= 22*192.
        (4000, 5000, BaseGraph::Bg1, 192, 4224, 224, 66 * 192),
        // Largest BG1 block: Z = 384, no filler.
        (8448, 9000, BaseGraph::Bg1, 384, 8448, 0, 66 * 384),
        // R = 0.2 -> BG2; K_b = 10: 10*352 < 3800 <= 10*384.
        (3800, 19000, BaseGraph::Bg2, 384, 3840, 40, 50 * 384),
        // K_b = 8 for 192 < K' <= 560: 8*26 = 208 >= 200; 8*24 = 192 < 200.
        (200, 1000, BaseGraph::Bg2, 26, 260, 60, 50 * 26),
        // K_b = 9 for 560 < K' <= 640: 9*64 = 576 >= 570; 9*60 = 540 < 570.
        (570, 1200, BaseGraph::Bg2, 64, 640, 70, 50 * 64),
    ];
    for (k, e, bg, z, kpad, f, ncb) in cases {
        let c = NrLdpc::new(k, e).unwrap();
        assert_eq!(c.base_graph(), bg, "K'={k} E={e}");
        assert_eq!(c.lifting_size(), z, "K'={k} E={e}");
        assert_eq!(c.k_padded(), kpad, "K'={k}");
        assert_eq!(c.filler_bits(), f, "K'={k}");
        assert_eq!(c.ncb(), ncb, "K'={k}");
        assert_eq!(c.k0(), 0);
        assert_eq!((c.k(), c.e()), (k, e));
        assert_eq!(c.selection().len(), e);
    }
}

#[test]
fn base_graph_rule_boundaries() {
    assert_eq!(select_base_graph(292, 0.9), BaseGraph::Bg2);
    assert_eq!(select_base_graph(293, 0.9), BaseGraph::Bg1);
    assert_eq!(select_base_graph(3824, 0.67), BaseGraph::Bg2);
    assert_eq!(select_base_graph(3824, 0.6701), BaseGraph::Bg1);
    assert_eq!(select_base_graph(3825, 0.5), BaseGraph::Bg1);
    assert_eq!(select_base_graph(8000, 0.25), BaseGraph::Bg2);
}

#[test]
fn lifting_sizes_are_table_5_3_2_1() {
    let zs = uavsec::test_support::coding::base_graph::lifting_sizes();
    assert_eq!(zs.len(), 51);
    let table: [&[usize]; 8] = [
        &[2, 4, 8, 16, 32, 64, 128, 256],
        &[3, 6, 12, 24, 48, 96, 192, 384],
        &[5, 10, 20, 40, 80, 160, 320],
        &[7, 14, 28, 56, 112, 224],
        &[9, 18, 36, 72, 144, 288],
        &[11, 22, 44, 88, 176, 352],
        &[13, 26, 52, 104, 208],
        &[15, 30, 60, 120, 240],
    ];
    for set in table {
        for z in set {
            assert!(zs.contains(z), "Z = {z}");
        }
    }
}

#[test]
fn out_of_range_sizes_name_the_quantity() {
    let err = |k, e| NrLdpc::new(k, e).unwrap_err();
    assert_eq!(err(0, 100).quantity(), "k_info");
    assert_eq!(err(8449, 20000).quantity(), "k_info");
    // R <= 0.25 picks BG2, whose single block holds at most 3840 bits.
    let e = err(4000, 20000);
    assert!(
        matches!(
            e,
            CodeError::InfoBits {
                max: 3840,
                base_graph: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("3840"), "{e}");
    assert_eq!(err(100, 0).quantity(), "e_bits");
    assert_eq!(err(100, (1 << 21) + 1).quantity(), "e_bits");
    assert_eq!(err(100, 100).quantity(), "code_rate");
    assert!(err(100, 100).to_string().contains("0.95"));
    assert!(NrLdpc::new(95, 100).is_ok());
    assert!(NrLdpc::new(96, 100).is_err());
}
