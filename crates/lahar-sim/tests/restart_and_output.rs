//! Output and restart: a resumed run is bit-identical to the uninterrupted one; VTU files are
//! read back by a third-party reader (meshio); every file is complete.

mod common;

use common::*;
use lahar_sim::backend::Cpu;
use lahar_sim::case;
use lahar_sim::run::{Ended, Run};
use std::process::Command;
use std::sync::atomic::AtomicBool;

fn coarse_dam_break() -> lahar_sim::case::Case {
    shipped_with(
        "dam_break_2d",
        &[
            ("dp = 0.01", "dp = 0.03"),
            ("vtu_interval = 0.02", "vtu_interval = 0.01"),
        ],
    )
}

/// A fresh 2-D run of `case` writing into `dir`.
fn start(case: &lahar_sim::case::Case, dir: &std::path::Path) -> Run<2, Cpu<2>> {
    Run::create(
        case,
        case::build::<2>(case).unwrap(),
        Cpu::default(),
        dir,
        None,
    )
    .unwrap()
}

#[test]
fn a_resumed_run_is_bit_identical_to_the_uninterrupted_one() {
    let case = coarse_dam_break();
    let stop = AtomicBool::new(false);
    let (t1, t2) = (0.02, 0.04);

    let whole_dir = temp_dir("whole");
    let mut whole = start(&case, &whole_dir);
    assert_eq!(whole.advance(t2, &stop, |_, _| {}).unwrap(), Ended::Reached);

    let split_dir = temp_dir("split");
    let mut first = start(&case, &split_dir);
    first.advance(t1, &stop, |_, _| {}).unwrap();
    let stopped_at = first.sim.time;
    drop(first);
    let mut second = Run::resume(
        &case,
        case::build::<2>(&case).unwrap(),
        Cpu::default(),
        &split_dir,
    )
    .unwrap();
    assert_eq!(second.sim.time, stopped_at);
    second.advance(t2, &stop, |_, _| {}).unwrap();

    assert_eq!(whole.sim.step, second.sim.step);
    assert_eq!(whole.sim.time.to_bits(), second.sim.time.to_bits());
    assert_bit_identical(&whole.sim.model.particles, &second.sim.model.particles);
    // The resumed run's series carry on where the first stopped, without duplicates.
    let a = std::fs::read_to_string(whole_dir.join("diagnostics.csv")).unwrap();
    let b = std::fs::read_to_string(split_dir.join("diagnostics.csv")).unwrap();
    assert_eq!(a, b);
    let pvd_a = std::fs::read_to_string(whole_dir.join("dam_break_2d.pvd")).unwrap();
    let pvd_b = std::fs::read_to_string(split_dir.join("dam_break_2d.pvd")).unwrap();
    assert_eq!(pvd_a, pvd_b);
}

#[test]
fn no_temporary_files_are_left_behind() {
    let case = coarse_dam_break();
    let dir = temp_dir("atomic");
    let mut run = Run::create(
        &case,
        case::build::<2>(&case).unwrap(),
        Cpu::default(),
        &dir,
        Some(0.01),
    )
    .unwrap();
    run.advance(0.03, &AtomicBool::new(false), |_, _| {})
        .unwrap();
    for entry in walk(&dir) {
        assert!(
            !entry.to_string_lossy().contains(".tmp"),
            "temporary file left: {}",
            entry.display()
        );
    }
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// meshio must be installed (the README's test script installs it). Outside CI a missing
/// meshio skips the test with a message; under CI=true it fails.
fn python_with_meshio() -> Option<&'static str> {
    let ok = Command::new("python3")
        .args(["-c", "import meshio"])
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        return Some("python3");
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("meshio is not installed (pip install meshio): required under CI");
    }
    eprintln!("skipping: meshio is not installed (pip install meshio)");
    None
}

/// Writes the initial outputs of a case into `dir` and returns the particles written.
fn initial_snapshot<const D: usize>(
    case: &lahar_sim::case::Case,
    dir: &std::path::Path,
) -> lahar_sim::particles::Particles {
    let setup = case::build::<D>(case).unwrap();
    let mut run = Run::create(case, setup, Cpu::default(), dir, None).unwrap();
    run.advance(0.0, &AtomicBool::new(false), |_, _| {})
        .unwrap();
    run.sim.model.particles.clone()
}

#[test]
fn vtu_files_are_read_back_by_meshio() {
    let Some(python) = python_with_meshio() else {
        return;
    };
    for (dim, case) in [
        (2, coarse_dam_break()),
        (
            3,
            shipped_with("hydrostatic_3d", &[("dp = 0.025", "dp = 0.1")]),
        ),
    ] {
        let dir = temp_dir(&format!("vtu{dim}"));
        let expected = if dim == 2 {
            initial_snapshot::<2>(&case, &dir)
        } else {
            initial_snapshot::<3>(&case, &dir)
        };
        let vtu = std::fs::read_dir(dir.join("vtu"))
            .unwrap()
            .next()
            .unwrap()
            .unwrap()
            .path();
        let script = r#"
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
pd = m.point_data
order = np.argsort(pd["id"].ravel())
print(len(m.points))
print(repr(float(m.points[order][:, :].sum())))
print(repr(float(pd["velocity"].sum())), repr(float(pd["density"][order].ravel()[0])))
print(sorted(pd.keys()))
"#;
        let out = Command::new(python)
            .arg("-c")
            .arg(script)
            .arg(&vtu)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "meshio failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0].parse::<usize>().unwrap(), expected.len());
        let c = expected.core;
        let x_sum: f64 = expected.fields.scalar(c.x).iter().sum();
        let read_sum: f64 = lines[1].parse().unwrap();
        assert!(
            (read_sum - x_sum).abs() < 1e-9 * x_sum.abs().max(1.0),
            "positions {read_sum} vs {x_sum}"
        );
        let id = expected.fields.ints(c.id);
        let first = (0..expected.len()).min_by_key(|&i| id[i]).unwrap();
        let rho0: f64 = lines[2].split_whitespace().nth(1).unwrap().parse().unwrap();
        assert_eq!(rho0, expected.fields.scalar(c.rho)[first]);
        for name in ["velocity", "pressure", "density", "id", "kind", "fluid"] {
            assert!(
                lines[3].contains(&format!("'{name}'")),
                "{name} missing from {}",
                lines[3]
            );
        }
    }
}
