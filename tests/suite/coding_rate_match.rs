//! Circular-buffer rate matching (TS 38.212 5.4.2.1, rv0, full buffer) against a
//! plain transcription of the standard's pseudo-code with <NULL> fillers.

use uavsec::coding::{FILLER_LLR, NrLdpc};

/// The standard's bit selection written out: d_k = x_{k+2Z} for k < N, <NULL> for
/// fillers; e_k taken from d_{(k0 + j) mod N_cb}, skipping <NULL>.
fn standard_selection(c: &NrLdpc) -> Vec<usize> {
    let z = c.lifting_size();
    let n = c.ncb();
    let d: Vec<Option<usize>> = (0..n)
        .map(|k| {
            let x = k + 2 * z;
            (!(c.k()..c.k_padded()).contains(&x)).then_some(x)
        })
        .collect();
    let mut out = Vec::new();
    let mut j = 0;
    while out.len() < c.e() {
        if let Some(x) = d[(c.k0() + j) % n] {
            out.push(x);
        }
        j += 1;
    }
    out
}

fn cases() -> Vec<NrLdpc> {
    vec![
        NrLdpc::new(100, 150).unwrap(),   // E < N_cb - F: parity tail cut
        NrLdpc::new(100, 820).unwrap(),   // E = N_cb - F exactly (900 - 80)
        NrLdpc::new(100, 2000).unwrap(),  // E > N_cb: repetition, wraps twice
        NrLdpc::new(4000, 5000).unwrap(), // BG1 with fillers
        NrLdpc::new(8448, 8900).unwrap(), // BG1, no filler
    ]
}

#[test]
fn selection_is_the_standards_bit_selection() {
    for c in cases() {
        let want = standard_selection(&c);
        let got: Vec<usize> = c.selection().iter().map(|&i| i as usize).collect();
        assert_eq!(got, want, "K'={} E={}", c.k(), c.e());
        let z = c.lifting_size();
        assert!(
            got.iter().all(|&x| x >= 2 * z),
            "the first 2Z bits are punctured"
        );
        assert!(
            got.iter().all(|&x| !(c.k()..c.k_padded()).contains(&x)),
            "no filler sent"
        );
        assert_eq!(got[0], 2 * z, "k0 = 0 starts at d_0 = x_2Z");
    }
}

#[test]
fn repetition_wraps_with_period_ncb_minus_fillers() {
    let c = NrLdpc::new(100, 2000).unwrap();
    let period = c.ncb() - c.filler_bits();
    assert_eq!(period, 820);
    let s = c.selection();
    for k in period..s.len() {
        assert_eq!(s[k], s[k - period], "k = {k}");
    }
    let rm = c.rate_match(&c.encode_codeword(&[1; 100]));
    assert_eq!(rm, c.encode(&[1; 100]));
}

#[test]
fn de_rate_matching_sums_repeats_and_marks_fillers_and_punctured() {
    let c = NrLdpc::new(100, 2000).unwrap();
    let llr: Vec<f32> = (0..c.e())
        .map(|k| ((k * 37 % 101) as f32 - 50.0) / 7.0)
        .collect();
    let mut full = Vec::new();
    c.rate_recover(&llr, &mut full);
    let mut want = vec![0.0f64; c.n_full()];
    for (k, &x) in standard_selection(&c).iter().enumerate() {
        want[x] += llr[k] as f64;
    }
    let z = c.lifting_size();
    for x in 0..c.n_full() {
        if (c.k()..c.k_padded()).contains(&x) {
            assert_eq!(full[x], FILLER_LLR, "filler {x} is known 0");
        } else if x < 2 * z {
            assert_eq!(full[x], 0.0, "punctured {x}");
        } else {
            assert!((full[x] as f64 - want[x]).abs() < 1e-4, "x = {x}");
        }
    }
    // E = 2000 > 820: every sent position is seen 2 or 3 times.
    let mut count = vec![0; c.n_full()];
    for &x in c.selection() {
        count[x as usize] += 1;
    }
    assert!(count.iter().all(|&n| n == 0 || n == 2 || n == 3));
}

#[test]
fn de_rate_matching_tames_non_finite_llrs() {
    let c = NrLdpc::new(100, 300).unwrap();
    let mut llr = vec![1.0f32; 300];
    llr[0] = f32::INFINITY;
    llr[1] = f32::NEG_INFINITY;
    llr[2] = f32::NAN;
    let mut full = Vec::new();
    c.rate_recover(&llr, &mut full);
    assert!(full.iter().all(|v| v.is_finite()));
    let s = c.selection();
    assert_eq!(full[s[0] as usize], FILLER_LLR);
    assert_eq!(full[s[1] as usize], -FILLER_LLR);
    assert_eq!(full[s[2] as usize], 0.0);
}
