//! Micro-benchmark: a pair interaction (kernel gradient, pressure and viscous terms) through
//! the `#[cube]` functions called from host code, against the same formulas in plain Rust.
//! `cargo run --release -p lahar-physics --example host_call_cost` prints the time ratio.

use lahar_physics::kernel::{KernelConsts, wendland_f};
use lahar_physics::pair::{morris_laplacian, pressure};
use std::hint::black_box;
use std::time::Instant;

fn plain_f(q: f64, f_norm: f64) -> f64 {
    if q < 2.0 {
        f_norm * (q - 2.0).powi(3)
    } else {
        0.0
    }
}

fn plain_pressure(m_b: f64, p_a: f64, rho_a: f64, p_b: f64, rho_b: f64, f: f64) -> f64 {
    -m_b * (p_a / (rho_a * rho_a) + p_b / (rho_b * rho_b)) * f
}

fn plain_morris(m_b: f64, mu_a: f64, mu_b: f64, rho_a: f64, rho_b: f64, f: f64) -> f64 {
    let sum = mu_a + mu_b;
    if sum > 0.0 {
        m_b * 4.0 * mu_a * mu_b / (sum * rho_a * rho_b) * f
    } else {
        0.0
    }
}

fn run(label: &str, n: usize, pair: impl Fn(f64, f64) -> f64) -> (f64, f64) {
    let start = Instant::now();
    let mut sum = 0.0;
    for i in 0..n {
        let q = (i % 1000) as f64 * 0.0021;
        sum += pair(black_box(q), black_box(1000.0 + (i % 7) as f64));
    }
    let t = start.elapsed().as_secs_f64();
    println!(
        "{label}: {n} pair evaluations in {:.3} s ({:.2} ns each), sum {sum:e}",
        t,
        t * 1e9 / n as f64
    );
    (t, sum)
}

fn main() {
    let k = KernelConsts::new(3, 0.013);
    let n = 20_000_000;
    let cube = |q: f64, p: f64| {
        let f = wendland_f(q, k.f_norm);
        pressure(0.001, p, 1000.0, 1000.0, 1001.0, f)
            + morris_laplacian(0.001, 1e-3, 1e-3, 1000.0, 1001.0, f)
    };
    let plain = |q: f64, p: f64| {
        let f = plain_f(q, k.f_norm);
        plain_pressure(0.001, p, 1000.0, 1000.0, 1001.0, f)
            + plain_morris(0.001, 1e-3, 1e-3, 1000.0, 1001.0, f)
    };
    // Interleaved repetitions, best of each: a busy machine slows single runs at random.
    let (mut best_cube, mut best_plain, mut identical) = (f64::INFINITY, f64::INFINITY, true);
    for _ in 0..5 {
        let (tc, sc) = run("cube functions", n, cube);
        let (tp, sp) = run("plain Rust    ", n, plain);
        best_cube = best_cube.min(tc);
        best_plain = best_plain.min(tp);
        identical &= sc == sp;
    }
    println!(
        "ratio cube/plain (best of 5) = {:.3}; sums identical: {identical}",
        best_cube / best_plain
    );
    println!(
        "result: bench=host_call_cost ratio={:.3} identical={identical}",
        best_cube / best_plain
    );
}
