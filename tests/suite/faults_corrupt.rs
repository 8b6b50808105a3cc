//! Damaged files (issue 17 item 4): bytes flipped, overwritten or zeroed in
//! 100 copies of a sweep shard and of a solve file. Every run that reads one
//! (`merge`, `sweep --resume`, `compare`, `simulate --schedule`) must exit 0
//! with the clean file's data or exit 2 naming the file, never 1, a signal,
//! a panic (101), a hang or a wrong result. The runs go in parallel.

use crate::cli_common::{assert_ok, uavsec};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const COPIES: u64 = 100;
/// The time bound of uavsec's own child read (io::untrusted), small here.
const READ_BOUND_S: &str = "5";

/// A run that takes longer than this is a hang (a failure of the test).
const HANG_S: u64 = 60;

/// Run uavsec with `args` and the small read bound.
fn run(args: &[&str]) -> Output {
    run_bounded(args, &[("UAVSEC_READ_TIMEOUT_S", READ_BOUND_S)])
}

/// Run uavsec with `args` and `env`; a run longer than [`HANG_S`] is killed
/// and reported with "hang" on stderr.
pub fn run_bounded(args: &[&str], env: &[(&str, &str)]) -> Output {
    use std::io::Read;
    let mut child = Command::new(env!("CARGO_BIN_EXE_uavsec"))
        .args(args)
        .envs(env.iter().copied())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run uavsec");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut e = Vec::new();
        let _ = err.read_to_end(&mut e);
        e
    });
    let mut stdout = Vec::new();
    let t = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t.elapsed().as_secs() > HANG_S {
            let _ = child.kill();
            let s = child.wait().unwrap();
            let mut e = reader.join().unwrap();
            e.extend_from_slice(format!("hang: no answer in {HANG_S} s").as_bytes());
            return Output {
                status: s,
                stdout,
                stderr: e,
            };
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    let _ = out.read_to_end(&mut stdout);
    Output {
        status,
        stdout,
        stderr: reader.join().unwrap(),
    }
}

/// A small deterministic generator (splitmix64) for the damage.
struct Draw(u64);

impl Draw {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Copy `src` to `dst` with damage number `i`: 1-8 flipped bits, a zeroed
/// 512-byte block, or 1-4 bytes overwritten, at random offsets.
fn damage(src: &Path, dst: &Path, i: u64) {
    let mut b = std::fs::read(src).unwrap();
    let mut d = Draw(i.wrapping_mul(0xA24B_AED4_963E_E407) ^ 17);
    match i % 3 {
        0 => {
            for _ in 0..1 + d.below(8) {
                let o = d.below(b.len());
                b[o] ^= 1 << d.below(8);
            }
        }
        1 => {
            let o = d.below(b.len());
            let end = (o + 512).min(b.len());
            b[o..end].fill(0);
        }
        _ => {
            for _ in 0..1 + d.below(4) {
                let o = d.below(b.len());
                b[o] = d.below(256) as u8;
            }
        }
    }
    std::fs::write(dst, b).unwrap();
}

/// The verdict of one run: Ok(true) if it exited 0, Ok(false) for exit 2
/// naming `file`, Err(text) for anything else.
fn verdict(out: &Output, file: &Path, what: &str) -> Result<bool, String> {
    let err = String::from_utf8_lossy(&out.stderr);
    match out.status.code() {
        Some(0) => Ok(true),
        Some(2) if err.contains(&file.display().to_string()) => Ok(false),
        c => Err(format!("{what}: exit {c:?} ({}): {err}", out.status)),
    }
}

/// Run `check(i)` for i in 0..COPIES on 4 threads; every failure is collected.
fn in_parallel(check: impl Fn(u64) -> Result<bool, String> + Sync) -> (usize, Vec<String>) {
    let next = std::sync::atomic::AtomicU64::new(0);
    let results = std::sync::Mutex::new((0usize, Vec::new()));
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if i >= COPIES {
                        break;
                    }
                    let r = check(i);
                    let mut g = results.lock().unwrap();
                    match r {
                        Ok(ok) => g.0 += usize::from(ok),
                        Err(e) => g.1.push(format!("copy {i}: {e}")),
                    }
                }
            });
        }
    });
    results.into_inner().unwrap()
}

const SWEEP: [&str; 12] = [
    "sweep",
    "--slots",
    "5",
    "--scheme",
    "JTDORA,TDPC",
    "--lambda",
    "0.2,0.5,0.8",
    "--quiet",
    "--threads",
    "1",
    "--shard",
    "",
];

fn sweep_args<'a>(shard: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a: Vec<&str> = SWEEP.to_vec();
    a[11] = shard;
    a.extend(extra);
    a.extend(["--output", out]);
    a
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn damaged_shards_are_refused_or_give_the_clean_merge() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (s0, s1, clean) = (d.join("s0.h5"), d.join("s1.h5"), d.join("clean.h5"));
    assert_ok(&uavsec(&sweep_args("0/2", s(&s0), &[])));
    assert_ok(&uavsec(&sweep_args("1/2", s(&s1), &[])));
    assert_ok(&uavsec(&["merge", s(&clean), s(&s0), s(&s1)]));
    let (ok, failures) = in_parallel(|i| {
        let bad: PathBuf = d.join(format!("bad{i}.h5"));
        damage(&s0, &bad, i);
        let m = d.join(format!("m{i}.h5"));
        let merged = verdict(&run(&["merge", s(&m), s(&bad), s(&s1)]), &bad, "merge")?;
        if merged {
            let c = run(&["compare", s(&m), s(&clean)]);
            if c.status.code() != Some(0) {
                return Err(format!(
                    "merge exit 0 but not the clean merge: {}",
                    String::from_utf8_lossy(&c.stdout)
                ));
            }
        } else if m.exists() {
            return Err("merge refused but left its output".into());
        }
        // An accepted file holds the clean data: compare says identical (0).
        verdict(&run(&["compare", s(&bad), s(&s0)]), &bad, "compare")?;
        let resumed = verdict(
            &run(&sweep_args("0/2", s(&bad), &["--resume"])),
            &bad,
            "--resume",
        )?;
        if resumed {
            let c = run(&["compare", s(&bad), s(&s0)]);
            if c.status.code() != Some(0) {
                return Err(format!(
                    "--resume exit 0 but not the clean shard: {}",
                    String::from_utf8_lossy(&c.stdout)
                ));
            }
        }
        Ok(merged)
    });
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!(
        "damaged shards: {ok} of {COPIES} merged to the clean result, the rest refused (exit 2)"
    );
}

/// The JSON of a simulate run without its wall-clock throughput.
fn simulate_numbers(out: &Output) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for s in v["schemes"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("symbols_per_second");
    }
    v
}

#[test]
fn damaged_solve_files_are_refused_or_give_the_clean_schedule() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sol = d.join("sol.h5");
    assert_ok(&uavsec(&[
        "solve",
        "--slots",
        "5",
        "--scheme",
        "JTDORA,TDPC",
        "--output",
        s(&sol),
    ]));
    let sim = |f: &Path| {
        run(&[
            "simulate",
            "--schedule",
            s(f),
            "--trials",
            "200",
            "--quiet",
            "--json",
        ])
    };
    let clean = sim(&sol);
    assert_ok(&clean);
    let want = simulate_numbers(&clean);
    let (ok, failures) = in_parallel(|i| {
        let bad = d.join(format!("bad{i}.h5"));
        damage(&sol, &bad, i + 1000);
        let out = sim(&bad);
        let read = verdict(&out, &bad, "simulate --schedule")?;
        if read && simulate_numbers(&out) != want {
            return Err("simulate --schedule exit 0 but not the clean file's results".into());
        }
        Ok(read)
    });
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!(
        "damaged solve files: {ok} of {COPIES} read with the clean results, the rest refused (exit 2)"
    );
}
