//! The values of the coded-packet arrays of a sweep file (docs/hdf5-layout.md, "Coded
//! packets in a sweep"; layout version 4): per point and scheme, with
//! `coding.code = "nr-ldpc"`.

use crate::sweep::coded::SweepCoded;

/// The per-scheme f64 coded array `name` of a point (None: not a coded f64 array
/// or no coded values).
pub(crate) fn coded_scheme_values(coded: Option<&[SweepCoded]>, name: &str) -> Option<Vec<f64>> {
    let c = coded?;
    let f = |g: fn(&SweepCoded) -> f64| Some(c.iter().map(g).collect());
    match name {
        "ast_coded" => f(|x| x.ast_coded),
        "coded_bler_bob" => f(|x| x.bler_bob),
        "coded_ber_eve" => f(|x| x.ber_eve),
        "coded_ber_joint_eve" => f(|x| x.ber_joint_eve),
        _ => None,
    }
}

/// The per-scheme u64 coded array `name` of a point (None: not a coded count).
pub(crate) fn coded_count_values(coded: Option<&[SweepCoded]>, name: &str) -> Option<Vec<u64>> {
    let c = coded?;
    match name {
        "coded_packets" => Some(c.iter().map(|x| x.packets).collect()),
        "coded_silent_slots" => Some(c.iter().map(|x| x.silent_slots).collect()),
        _ => None,
    }
}
