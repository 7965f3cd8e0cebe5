//! Our engine on the points of `benches/peers/run.sh`: one evaluation at a time, and in
//! batch on one and two threads. Prints `RESULT ours <system> <mode> <n> <ns per eval>`
//! lines and writes the one-at-a-time outputs as raw little-endian f64 columns.
//!
//! Usage: `fuzzy-peers-ours <dir> <n_fpd> <n_tipper> <repetitions> [system]`, with the points in
//! `<dir>/fpd_points.bin` and `<dir>/tipper_points.bin` (column-major f64) and outputs
//! written to `<dir>/out/ours_<system>.bin`.

#[path = "../../../../fuzzy-core/tests/common_systems.rs"]
mod common_systems;

use fuzzy_core::batch::BatchScratch;
use fuzzy_core::*;
use std::hint::black_box;
use std::time::Instant;

fn read_columns(path: &str, n_columns: usize, n: usize) -> Vec<Vec<f64>> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let all: Vec<f64> = bytes.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes"))).collect();
    let total = all.len() / n_columns;
    assert!(n <= total, "{path} holds {total} points, {n} asked");
    (0..n_columns).map(|c| all[c * total..c * total + n].to_vec()).collect()
}

fn write_columns(path: &str, columns: &[Vec<f64>]) {
    let bytes: Vec<u8> = columns.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("{path}: {e}"));
}

/// CPU time of the calling thread in seconds: on a machine shared with other jobs, wall
/// time also counts the time the scheduler gave to them.
fn thread_seconds() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// One evaluation at a time, as a control loop calls it.
fn single(plan: &Plan, columns: &[Vec<f64>], repetitions: usize) -> (f64, Vec<Vec<f64>>) {
    let n = columns[0].len();
    let mut scratch = Scratch::new(plan);
    let mut out = vec![vec![0.0; n]; plan.n_outputs()];
    let mut x = vec![0.0; plan.n_inputs()];
    let mut y = vec![0.0; plan.n_outputs()];
    let times = (0..repetitions)
        .map(|_| {
            let start = thread_seconds();
            for k in 0..n {
                for (i, column) in columns.iter().enumerate() {
                    x[i] = column[k];
                }
                plan.eval(black_box(&x), &mut scratch, &mut y);
                for (o, &v) in y.iter().enumerate() {
                    out[o][k] = v;
                }
            }
            (thread_seconds() - start) * 1e9 / n as f64
        })
        .collect();
    (median(times), out)
}

/// One thread: thread CPU time; two threads: wall time (the point is the elapsed time).
fn batch(plan: &Plan, columns: &[Vec<f64>], repetitions: usize, threads: usize) -> (f64, Vec<Vec<f64>>) {
    let n = columns[0].len();
    let mut scratch = BatchScratch::new(plan);
    let mut out = vec![vec![0.0; n]; plan.n_outputs()];
    let inputs: Vec<&[f64]> = columns.iter().map(|c| c.as_slice()).collect();
    let times = (0..repetitions)
        .map(|_| {
            let mut outputs: Vec<&mut [f64]> = out.iter_mut().map(|c| c.as_mut_slice()).collect();
            if threads == 1 {
                let start = thread_seconds();
                plan.eval_batch(black_box(&inputs), &mut scratch, &mut outputs).expect("matching columns");
                (thread_seconds() - start) * 1e9 / n as f64
            } else {
                let start = Instant::now();
                plan.par_eval_batch(black_box(&inputs), &mut scratch, &mut outputs).expect("matching columns");
                start.elapsed().as_secs_f64() * 1e9 / n as f64
            }
        })
        .collect();
    (median(times), out)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (dir, n_fpd, n_tipper, repetitions, only) = match args.as_slice() {
        [_, dir, n_fpd, n_tipper, repetitions] => (dir, n_fpd, n_tipper, repetitions, None),
        [_, dir, n_fpd, n_tipper, repetitions, only] => (dir, n_fpd, n_tipper, repetitions, Some(only.as_str())),
        _ => {
            eprintln!("usage: fuzzy-peers-ours <dir> <n_fpd> <n_tipper> <repetitions> [system]");
            std::process::exit(2);
        }
    };
    let parse = |s: &str| s.parse::<usize>().expect("a count");
    let (n_fpd, n_tipper, repetitions) = (parse(n_fpd), parse(n_tipper), parse(repetitions));
    let fpd_points = read_columns(&format!("{dir}/fpd_points.bin"), 2, n_fpd);
    let tipper_points = read_columns(&format!("{dir}/tipper_points.bin"), 2, n_tipper);
    rayon::ThreadPoolBuilder::new().num_threads(2).build_global().ok();

    let bmm = TypeReducer::Bmm { m: 0.3, n: 0.7 };
    let systems: Vec<(&str, System, &Vec<Vec<f64>>)> = vec![
        ("t1_fpd", common_systems::fpd(None, TypeReducer::Exact), &fpd_points),
        ("tipper", common_systems::fuzzylite_hybrid_tipper(), &tipper_points),
        ("it2_fpd_km", common_systems::fpd(Some(0.3), TypeReducer::KarnikMendel), &fpd_points),
        ("it2_fpd_eiasc", common_systems::fpd(Some(0.3), TypeReducer::Eiasc), &fpd_points),
        ("it2_fpd_bmm", common_systems::fpd(Some(0.3), bmm), &fpd_points),
        ("it2_fpd_exact", common_systems::fpd(Some(0.3), TypeReducer::Exact), &fpd_points),
    ];
    // PEERS_THREADS=1: one-at-a-time and one-thread batches only (run.sh pins that process
    // to one CPU); 2: two-thread batches only (unpinned); unset: all.
    let modes = std::env::var("PEERS_THREADS").unwrap_or_default();
    let thread_counts: &[usize] = match modes.as_str() {
        "1" => &[1],
        "2" => &[2],
        _ => &[1, 2],
    };
    for (name, system, columns) in systems {
        if only.is_some_and(|only| only != name) {
            continue;
        }
        let plan = system.compile().expect("valid system");
        let n = columns[0].len();
        let (ns, out) = single(&plan, columns, if modes == "2" { 1 } else { repetitions });
        if modes != "2" {
            println!("RESULT ours {name} single {n} {ns:.3}");
            write_columns(&format!("{dir}/out/ours_{name}.bin"), &out);
        }
        for &threads in thread_counts {
            let (ns, batch_out) = batch(&plan, columns, repetitions, threads);
            let same = out.iter().flatten().zip(batch_out.iter().flatten()).all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
            assert!(same, "{name}: batch on {threads} thread(s) differs from one-at-a-time evaluation");
            println!("RESULT ours {name} batch{threads} {n} {ns:.3}");
        }
    }
}
