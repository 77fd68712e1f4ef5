//! The `lahar` binary as a user runs it: exit codes, messages and machine-readable lines.

use std::path::Path;
use std::process::{Command, Output};

fn lahar(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lahar"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .output()
        .expect("lahar runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn check_reports_counts_defaults_and_the_initial_time_step() {
    let o = lahar(&["check", "hydrostatic_2d"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    for needle in [
        "particles: 1718 total, 1250 fluid, 468 wall",
        "memory estimate",
        "fluid[0].c0 =",
        "initial dt =",
        "limited by sound",
        "kernel gradient: normalised on the lattice (its moment there is 0.9739",
    ] {
        assert!(t.contains(needle), "`{needle}` missing from:\n{t}");
    }
}

#[test]
fn a_bad_case_exits_non_zero_with_file_key_and_reason() {
    let o = lahar(&["check", "crates/lahar-sim/tests/bad_cases/negative_dp.toml"]);
    let t = text(&o);
    assert!(!o.status.success());
    assert!(
        t.contains("negative_dp.toml:")
            && t.contains("key `particles.dp`")
            && t.contains("must be positive"),
        "{t}"
    );
    assert!(!t.contains("panicked"), "{t}");
}

#[test]
fn bench_ends_with_a_result_line_per_thread_count() {
    let o = lahar(&["bench", "poiseuille_2d", "--steps", "3", "--threads", "1,2"]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    let last = t
        .lines()
        .rfind(|l| l.starts_with("result:"))
        .expect("result line");
    for key in [
        "case=poiseuille_2d",
        "threads1_ms_per_step=",
        "threads2_particle_steps_per_s=",
        "particles=416",
    ] {
        assert!(last.contains(key), "`{key}` missing from {last}");
    }
}

#[test]
fn bench_of_the_bingham_box_sits_beside_the_papers_table_2() {
    let o = lahar(&[
        "bench",
        "poiseuille_bingham",
        "--ppm",
        "16",
        "--steps",
        "1",
        "--warmup",
        "0",
        "--threads",
        "1",
    ]);
    let t = text(&o);
    assert!(o.status.success(), "{t}");
    // 16 x 16 x (16 + 2 x 3 wall layers) particles, at the viscous limit 0.125 h^2 / (mu_max / rho).
    assert!(
        t.contains("particles=5632") && t.contains("dt=7.3242e-5"),
        "{t}"
    );
    assert!(
        t.contains("paper (GPUSPH, one 2015 TITAN X): 6.1e3 particles, dt 5.5e-5 s"),
        "{t}"
    );
}

#[test]
fn run_writes_paraview_output_and_resume_continues_it() {
    let dir = std::env::temp_dir().join(format!("lahar-cli-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let o = lahar(&[
        "run",
        "poiseuille_2d",
        "--out",
        d,
        "--until",
        "0.05",
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    for f in [
        "poiseuille_2d.pvd",
        "diagnostics.csv",
        "probes.csv",
        "checkpoint.bin",
        "case.toml",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let o = lahar(&["resume", d, "--until", "0.1"]);
    let t = text(&o);
    assert!(o.status.success() && t.contains("from t = 0.05"), "{t}");
    let rows = std::fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let last_t: f64 = rows
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(last_t >= 0.1, "diagnostics end at {last_t}");
}

/// The last row of a run's diagnostics, as columns.
#[cfg(feature = "wgpu")]
/// The last row of `diagnostics.csv`, by column name.
fn last_diagnostics(dir: &Path) -> std::collections::HashMap<String, String> {
    let text = std::fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let header = text.lines().next().unwrap().split(',');
    let last = text.lines().last().unwrap().split(',');
    header
        .zip(last)
        .map(|(h, v)| (h.to_string(), v.to_string()))
        .collect()
}

#[test]
#[cfg(feature = "wgpu")]
fn a_run_on_lavapipe_writes_the_outputs_the_cpu_run_writes() {
    let base = std::env::temp_dir().join(format!("lahar-cli-backends-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let run = |backend: &[&str], name: &str| {
        let dir = base.join(name);
        let dir_s = dir.to_string_lossy().into_owned();
        let mut args = vec!["run", "dam_break_2d", "--until", "0.02", "--out", &dir_s];
        args.extend_from_slice(backend);
        let o = lahar(&args);
        assert!(o.status.success(), "{}", text(&o));
        assert!(
            text(&o).contains(&format!("{} backend", backend[1])),
            "{}",
            text(&o)
        );
        dir
    };
    let cpu = run(&["--backend", "cpu"], "cpu");
    let gpu = run(&["--backend", "wgpu", "--adapter", "llvmpipe"], "gpu");
    for file in [
        "dam_break_2d.pvd",
        "probes.csv",
        "gauges.csv",
        "checkpoint.bin",
    ] {
        assert!(gpu.join(file).is_file(), "{file} missing");
    }
    let count = |d: &Path| std::fs::read_dir(d.join("vtu")).unwrap().count();
    assert_eq!(count(&cpu), count(&gpu), "VTU snapshots");
    // Same steps and limiting term; time, dt, kinetic energy and volume to f32. A step
    // shortened to land on a snapshot time is the remainder of the time to it, whose dt
    // carries the f32 differences of the steps before it.
    let (a, b) = (last_diagnostics(&cpu), last_diagnostics(&gpu));
    assert_eq!(
        (&a["step"], &a["limit"]),
        (&b["step"], &b["limit"]),
        "step and limiting term"
    );
    let dt = (a["limit"] != "output").then_some("dt");
    for col in [Some("t"), dt, Some("kinetic_energy"), Some("volume")]
        .into_iter()
        .flatten()
    {
        let (x, y): (f64, f64) = (a[col].parse().unwrap(), b[col].parse().unwrap());
        assert!((x / y - 1.0).abs() < 1e-4, "column {col}: {x} vs {y}");
    }
}

#[test]
fn a_missing_gpu_backend_is_a_clear_error() {
    let o = lahar(&[
        "run",
        "dam_break_2d",
        "--until",
        "0.001",
        "--backend",
        "cuda",
    ]);
    let t = text(&o);
    if !o.status.success() {
        assert!(
            t.contains("--backend cuda:") && !t.contains("panicked"),
            "{t}"
        );
    }
    let o = lahar(&["parity", "--backend", "cpu"]);
    assert!(!o.status.success());
    assert!(text(&o).contains("name one with --backend"), "{}", text(&o));
}
