//! Evaluates the paper's FPD on seeded points in a loop, one point at a time: a fixed
//! workload for profilers (`perf record`, `valgrind --tool=callgrind`, whose instruction
//! counts do not depend on machine load).
//!
//! `cargo run --release -p fuzzy-core --example eval_loop -- [t1|it2|tipper|tipper-dense] [REDUCER]
//! [N]` with REDUCER one of exact, km, ekm, eiasc, bmm (IT2 only); `tipper` is fuzzylite's
//! hybrid tipper (a Mamdani and a Takagi-Sugeno output) on points of `[0, 10]^2`, and
//! `tipper-dense` the same with sparse activation off. With `EVAL_LOOP_SINGLE` set, only
//! the one-at-a-time loop runs; with `EVAL_LOOP_CHAIN` also set, each point waits for the
//! previous output, which measures the latency of one evaluation.

#[path = "../tests/common_systems.rs"]
mod common_systems;

use fuzzy_core::TypeReducer;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let kind = args.first().map_or("t1", String::as_str);
    let reducer = match args.get(1).map_or("bmm", String::as_str) {
        "exact" => TypeReducer::Exact,
        "km" => TypeReducer::KarnikMendel,
        "ekm" => TypeReducer::Ekm,
        "eiasc" => TypeReducer::Eiasc,
        _ => TypeReducer::Bmm { m: 0.3, n: 0.7 },
    };
    let n: usize = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let alpha = (kind == "it2").then_some(0.3);
    let tipper = kind.starts_with("tipper");
    let system = if tipper {
        common_systems::fuzzylite_hybrid_tipper()
    } else {
        common_systems::fpd(alpha, reducer)
    };
    let mut plan = system.compile().expect("the system compiles");
    if kind == "tipper-dense" {
        plan.set_sparse(false);
    }
    let n_outputs = plan.n_outputs();
    let mut scratch = fuzzy_core::Scratch::new(&plan);
    // A small LCG: the same points on every run, no dependency.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    // The FPD's inputs are in [-1, 1], the tipper's in [0, 10].
    let (scale, offset) = if tipper { (5.0, 5.0) } else { (1.0, 0.0) };
    let points: Vec<[f64; 2]> = (0..n)
        .map(|_| [scale * next() + offset, scale * next() + offset])
        .collect();
    let mut out = vec![0.0; n_outputs];
    let mut sum = 0.0;
    let start = std::time::Instant::now();
    // With EVAL_LOOP_CHAIN set, each point waits for the previous output (`0 * y` is 0
    // for finite y): the time is then the latency of one evaluation, not its throughput.
    let chain = std::env::var_os("EVAL_LOOP_CHAIN").is_some();
    let mut previous = 0.0;
    for p in &points {
        let x = if chain {
            [p[0] + 0.0 * previous, p[1]]
        } else {
            *p
        };
        plan.eval(&x, &mut scratch, &mut out);
        previous = out[0];
        sum += out.iter().sum::<f64>();
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / n as f64;
    println!("{kind} {reducer:?}: {ns:.1} ns per evaluation (checksum {sum})");
    // Profilers of the one-at-a-time path want nothing else in the run.
    if std::env::var_os("EVAL_LOOP_SINGLE").is_some() {
        return;
    }
    let columns: Vec<Vec<f64>> = (0..2)
        .map(|i| points.iter().map(|p| p[i]).collect())
        .collect();
    let inputs: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let mut columns_out = vec![vec![0.0; n]; n_outputs];
    let mut batch = fuzzy_core::batch::BatchScratch::new(&plan);
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let mut outs: Vec<&mut [f64]> = columns_out.iter_mut().map(Vec::as_mut_slice).collect();
        let start = std::time::Instant::now();
        plan.eval_batch(&inputs, &mut batch, &mut outs)
            .expect("columns of equal length");
        best = best.min(start.elapsed().as_secs_f64() * 1e9 / n as f64);
    }
    let sum: f64 = columns_out.iter().flatten().sum();
    println!("{kind} {reducer:?} batch: {best:.2} ns per point, best of 5 (checksum {sum})");
    if tipper {
        return;
    }
    let start = std::time::Instant::now();
    let mut sum = 0.0;
    for p in &points {
        sum += hand_t1(std::hint::black_box(p[0]), p[1]);
    }
    let ns = start.elapsed().as_secs_f64() * 1e9 / n as f64;
    println!("hand-written dense T1 FPD: {ns:.1} ns per call (checksum {sum})");
}

/// A hand-written sparse 5 x 5 FPD (type 1): the floor for one call on this machine.
#[inline(never)]
pub fn hand_t1(e: f64, de: f64) -> f64 {
    const T: [[f64; 5]; 5] = [
        [-1.0, -1.0, -1.0, -0.5, 0.0],
        [-1.0, -1.0, -0.5, 0.0, 0.5],
        [-1.0, -0.5, 0.0, 0.5, 1.0],
        [0.5, 0.0, 0.5, 1.0, 1.0],
        [0.0, 0.5, 1.0, 1.0, 1.0],
    ];
    let grades = |x: f64| {
        let mut mu = [0.0; 5];
        for (k, m) in mu.iter_mut().enumerate() {
            let b = -1.0 + 0.5 * k as f64;
            *m = (1.0 - (x - b).abs() * 2.0).max(0.0);
        }
        mu
    };
    let (me, md) = (grades(e), grades(de));
    let (mut sw, mut swz) = (0.0, 0.0);
    for r in 0..5 {
        for c in 0..5 {
            let w = md[r] * me[c];
            sw += w;
            swz += w * T[r][c];
        }
    }
    swz / sw
}
