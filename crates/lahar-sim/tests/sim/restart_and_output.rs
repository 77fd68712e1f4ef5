//! Output and restart: a resumed run is bit-identical to the uninterrupted one; VTU files are
//! read back by VTK's own XML reader and by meshio; every file is complete.

use crate::common::*;
use lahar_sim::backend::Cpu;
use lahar_sim::case;
use lahar_sim::run::{Ended, Run};
use std::process::Command;
use std::sync::atomic::AtomicBool;

/// The dam breaks below read a sensor with a face and a time window on the back wall, under
/// the collapsing column: its averaged column must resume and land on its times as the raw
/// ones do.
const AVERAGED_SENSOR: (&str, &str) = (
    "position = [0.82, 0.021]\nnormal = [1.0, 0.0]",
    "position = [3.22, 0.1]\nnormal = [-1.0, 0.0]\ndiameter = 0.04\nwindow = 0.005",
);

fn coarse_dam_break() -> lahar_sim::case::Case {
    shipped_with(
        "dam_break_2d",
        &[
            ("dp = 0.01", "dp = 0.03"),
            ("vtu_interval = 0.02", "vtu_interval = 0.01"),
            AVERAGED_SENSOR,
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

/// `case` run to `t2` in one go, and stopped at `t1` and resumed from its checkpoint: the
/// same particles bit for bit, and the same series and `files`.
fn resumed_as_whole(case: &lahar_sim::case::Case, t1: f64, t2: f64, files: &[&str]) {
    let stop = AtomicBool::new(false);
    let whole_dir = temp_dir(&format!("whole-{}", case.name()));
    let mut whole = start(case, &whole_dir);
    assert_eq!(whole.advance(t2, &stop, |_, _| {}).unwrap(), Ended::Reached);

    let split_dir = temp_dir(&format!("split-{}", case.name()));
    let mut first = start(case, &split_dir);
    first.advance(t1, &stop, |_, _| {}).unwrap();
    let stopped_at = first.sim.time;
    drop(first);
    let mut second = Run::resume(
        case,
        case::build::<2>(case).unwrap(),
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
    for file in ["diagnostics.csv"].iter().chain(files) {
        let a = std::fs::read_to_string(whole_dir.join(file)).unwrap();
        let b = std::fs::read_to_string(split_dir.join(file)).unwrap();
        assert_eq!(a, b, "{file}");
    }
}

#[test]
fn a_resumed_run_is_bit_identical_to_the_uninterrupted_one() {
    resumed_as_whole(
        &coarse_dam_break(),
        0.02,
        0.04,
        &["dam_break_2d.pvd", "probes.csv", "gauges.csv"],
    );
}

/// A sealed box resumes on the volume it held from the start, and the lamp's on its rest
/// volume's start too: both come from the case, not from the checkpoint's state.
#[test]
fn a_resumed_sealed_box_is_bit_identical_to_the_uninterrupted_one() {
    for (name, dp, coarse, follows_rest) in [
        ("two_layers", "0.02", "0.05", false),
        ("lava_lamp_2d", "0.030303", "0.07", true),
    ] {
        let case = shipped_with(name, &[(&format!("dp = {dp}"), &format!("dp = {coarse}"))]);
        let sealed = case::build::<2>(&case).unwrap().model.physics.sealed;
        assert_eq!(
            sealed.map(|s| s.rest.is_some()),
            Some(follows_rest),
            "{name}"
        );
        resumed_as_whole(&case, 0.005, 0.01, &["probes.csv"]);
    }
}

/// Snapshots land on their times (the step is shortened to meet them); probe and gauge rows
/// too, interpolated, so that halving `probe_interval` changes neither the trajectory nor the
/// rows the two runs share.
#[test]
fn outputs_land_on_their_requested_times() {
    let stop = AtomicBool::new(false);
    let run_with = |probe_interval: &str| {
        let case = shipped_with(
            "dam_break_2d",
            &[
                ("dp = 0.01", "dp = 0.03"),
                (
                    "vtu_interval = 0.02",
                    &format!("vtu_interval = 0.0045\n{probe_interval}"),
                ),
                AVERAGED_SENSOR,
            ],
        );
        let dir = temp_dir(&format!("times{}", probe_interval.len()));
        let mut run = start(&case, &dir);
        run.advance(0.03, &stop, |_, _| {}).unwrap();
        (run, dir)
    };
    let (coarse, coarse_dir) = run_with("probe_interval = 0.002");
    let (fine, fine_dir) = run_with("probe_interval = 0.0001");
    assert_bit_identical(&coarse.sim.model.particles, &fine.sim.model.particles);
    let pvd = std::fs::read_to_string(coarse_dir.join("dam_break_2d.pvd")).unwrap();
    let times: Vec<f64> = pvd
        .lines()
        .filter_map(|l| {
            l.split("timestep=\"")
                .nth(1)?
                .split('"')
                .next()?
                .parse()
                .ok()
        })
        .collect();
    assert_eq!(times.len(), 7, "{pvd}");
    for (k, t) in times.iter().enumerate() {
        assert!((t - 0.0045 * k as f64).abs() < 1e-12, "snapshot {k} at {t}");
    }
    let probes = std::fs::read_to_string(coarse_dir.join("probes.csv")).unwrap();
    assert!(
        probes.starts_with("t,P1_p,P1_vx,P1_vy,P1_p_mean\n"),
        "{probes}"
    );
    // Wet, on the face as a whole.
    let last: Vec<&str> = probes.lines().last().unwrap().split(',').collect();
    assert!(last[4].parse::<f64>().is_ok(), "{last:?}");
    for file in ["probes.csv", "gauges.csv"] {
        let rows = |dir: &std::path::Path| -> Vec<String> {
            let text = std::fs::read_to_string(dir.join(file)).unwrap();
            text.lines().skip(1).map(str::to_string).collect()
        };
        let (coarse_rows, fine_rows) = (rows(&coarse_dir), rows(&fine_dir));
        // One row at each multiple of the interval up to the time the runs stopped at.
        let expected = |interval: f64| (coarse.sim.time / interval + 1e-9).floor() as usize + 1;
        assert_eq!(coarse_rows.len(), expected(0.002), "{file}");
        assert_eq!(fine_rows.len(), expected(0.0001), "{file}");
        for (k, row) in coarse_rows.iter().enumerate() {
            assert!(
                row.starts_with(&format!("{:.6},", 0.002 * k as f64)),
                "{row}"
            );
            assert_eq!(row, &fine_rows[20 * k], "{file} at row {k}");
        }
    }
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

/// VTK's Python package (the reader ParaView uses) and meshio must be installed (the README's
/// test script installs both). Outside CI a missing one skips the test with a message; under
/// CI=true it fails.
fn python_with_readers() -> Option<&'static str> {
    let ok = Command::new("python3")
        .args(["-c", "import meshio, vtkmodules.vtkIOXML"])
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        return Some("python3");
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("meshio or vtk is not installed (pip install meshio vtk): required under CI");
    }
    eprintln!("skipping: meshio or vtk is not installed (pip install meshio vtk)");
    None
}

/// Reads each VTU named on the command line with VTK's XML reader and with meshio, checks that
/// both see the same points, vertex cells and arrays, and prints per array its count, its sum
/// and its index-weighted sum (which a mix-up of arrays or of their order changes).
const READ_BACK: &str = r#"
import sys, meshio, numpy as np
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.util.numpy_support import vtk_to_numpy
for path in sys.argv[1:]:
    errors = []
    r = vtkXMLUnstructuredGridReader()
    r.AddObserver(vtkCommand.ErrorEvent, lambda *a: errors.append(a))
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    assert not errors and r.GetErrorCode() == 0, f"{path}: VTK reader error"
    n = g.GetNumberOfPoints()
    assert g.GetNumberOfCells() == n and all(g.GetCellType(i) == 1 for i in range(n))
    pd = g.GetPointData()
    via_vtk = {"position": vtk_to_numpy(g.GetPoints().GetData())}
    for i in range(pd.GetNumberOfArrays()):
        via_vtk[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i))
    m = meshio.read(path)
    assert len(m.points) == n and sum(len(c.data) for c in m.cells) == n
    via_meshio = {"position": m.points, **m.point_data}
    assert sorted(via_vtk) == sorted(via_meshio), (sorted(via_vtk), sorted(via_meshio))
    for name, a in sorted(via_vtk.items()):
        b = np.asarray(via_meshio[name]).reshape(a.shape)
        assert np.array_equal(a, b), f"{path}: {name} differs between VTK and meshio"
        a = a.reshape(n, -1).astype(float)
        w = np.arange(1, n + 1, dtype=float)[:, None]
        print(path, name, a.size, repr(float(a.sum())), repr(float((w * a).sum())))
"#;

/// The same checksums as `READ_BACK` prints, from the particles written (vectors padded to
/// 3 components).
fn checksums(p: &lahar_sim::particles::Particles, dim: usize) -> Vec<(String, usize, f64, f64)> {
    let f = &p.fields;
    let n = f.len();
    let sums = |data: &dyn Fn(usize, usize) -> f64, comps: usize| {
        let out = if comps == 1 { 1 } else { 3 };
        let (mut s, mut w) = (0.0, 0.0);
        for i in 0..n {
            for k in 0..comps {
                let v = data(i, k);
                s += v;
                w += (i + 1) as f64 * v;
            }
        }
        (n * out, s, w)
    };
    let mut out = Vec::new();
    for (idx, field) in f.real.iter().enumerate() {
        let position = idx == p.core.x.0;
        if !position && !field.role.written() {
            continue;
        }
        let name = if position { "position" } else { field.name };
        let comps = if position { dim } else { field.comps };
        let (count, s, w) = sums(&|i, k| field.data[i * field.comps + k], comps);
        out.push((name.to_string(), count, s, w));
    }
    for field in f.int.iter().filter(|x| x.role.written()) {
        let (count, s, w) = sums(&|i, _| f64::from(field.data[i]), 1);
        out.push((field.name.to_string(), count, s, w));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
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
fn vtu_files_are_read_back_by_vtk_and_meshio_for_any_particle_count() {
    let Some(python) = python_with_readers() else {
        return;
    };
    let dir = temp_dir("vtu_readers");
    let mut files = Vec::new();
    let mut expected = Vec::new();
    for (dim, case) in [
        (2, coarse_dam_break()),
        (
            3,
            shipped_with("hydrostatic_3d", &[("dp = 0.025", "dp = 0.1")]),
        ),
    ] {
        let written = if dim == 2 {
            initial_snapshot::<2>(&case, &dir.join("2"))
        } else {
            initial_snapshot::<3>(&case, &dir.join("3"))
        };
        let n = written.len();
        // Counts of every residue modulo 3 and 4 (base64 groups 3 bytes; values are 4 and 8
        // bytes), down to a single particle.
        let top = n - n % 12 - 12;
        for count in [
            1,
            2,
            3,
            4,
            5,
            6,
            7,
            8,
            9,
            12,
            top - 1,
            top,
            top + 1,
            top + 2,
            n,
        ] {
            let mut part = written.clone();
            let kept: Vec<u32> = (0..count as u32).collect();
            part.fields.gather(&kept);
            let path = dir.join(format!("{dim}d_{count}.vtu"));
            lahar_sim::output::vtu::write(&path, &part, dim, 0.5).unwrap();
            expected.push((path.display().to_string(), checksums(&part, dim)));
            files.push(path);
        }
    }
    let out = Command::new(python)
        .arg("-c")
        .arg(READ_BACK)
        .args(&files)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "a reader failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for (path, sums) in expected {
        let read: Vec<Vec<&str>> = text
            .lines()
            .map(|l| l.split(' ').collect::<Vec<_>>())
            .filter(|l| l[0] == path)
            .collect();
        let names: Vec<&str> = read.iter().map(|l| l[1]).collect();
        let want: Vec<&str> = sums.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(names, want, "{path}: arrays");
        for (l, (name, count, s, w)) in read.iter().zip(&sums) {
            assert_eq!(
                l[2].parse::<usize>().unwrap(),
                *count,
                "{path}: {name} size"
            );
            for (got, want) in [(l[3], s), (l[4], w)] {
                let got: f64 = got.parse().unwrap();
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "{path}: {name}: read {got}, wrote {want}"
                );
            }
        }
    }
}

/// Three fluid particles of still water moved by hand: one through the left wall and out of
/// the domain, one out over the top, one half a dp into the floor. `removed.csv` lists the two
/// removed with how they left, and `diagnostics.csv` counts them and the one behind the floor.
#[test]
fn removed_fluid_is_listed_with_how_it_left() {
    // Diagnostics every 4 ms (end / 500).
    let case = shipped_with(
        "hydrostatic_2d",
        &[("dp = 0.02", "dp = 0.05"), ("end = 10.0", "end = 2.0")],
    );
    let dir = temp_dir("removed");
    let mut run = Run::create(
        &case,
        case::build::<2>(&case).unwrap(),
        Cpu::default(),
        &dir,
        None,
    )
    .unwrap();
    let (dp, space) = (run.sim.model.dp, run.sim.model.space.clone());
    let c = run.sim.model.particles.core;
    let f = &mut run.sim.model.particles.fields;
    let fluid: Vec<usize> = (0..f.len())
        .filter(|&i| f.ints(c.kind)[i] == lahar_sim::particles::Kind::FLUID)
        .collect();
    let (leak, splash, sunk) = (fluid[0], fluid[1], fluid[fluid.len() / 2]);
    let ids: Vec<u32> = [leak, splash].iter().map(|&i| f.ints(c.id)[i]).collect();
    let x = f.vector_mut::<2>(c.x);
    x[leak] = [space.min[0] - 0.1 * dp, 0.2];
    x[splash] = [0.5, space.max[1] + 0.1 * dp];
    x[sunk][1] = -0.5 * dp;
    let v = f.vector_mut::<2>(c.v);
    v[leak] = [-1.0, 0.0];
    v[splash] = [0.3, 1.0];
    run.advance(0.01, &AtomicBool::new(false), |_, _| {})
        .unwrap();
    assert_eq!(run.fluid.open_side, 1, "{:?}", run.fluid);
    assert_eq!(run.fluid.through_wall, 1, "{:?}", run.fluid);
    let removed = std::fs::read_to_string(dir.join("removed.csv")).unwrap();
    let rows: Vec<&str> = removed.lines().collect();
    assert_eq!(rows[0], "t,id,x,y,vx,vy,exit");
    assert_eq!(rows.len(), 3, "{removed}");
    for (id, exit) in ids.iter().zip(["through_wall", "open_side"]) {
        assert!(
            rows.iter()
                .any(|r| r.split(',').nth(1) == Some(&id.to_string()) && r.ends_with(exit)),
            "{id} {exit}: {removed}"
        );
    }
    let diagnostics = std::fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let header: Vec<&str> = diagnostics.lines().next().unwrap().split(',').collect();
    // The row after the first step (the first is the set-up's, before the particles moved).
    let row: Vec<&str> = diagnostics.lines().nth(2).unwrap().split(',').collect();
    let col = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(col("behind_walls"), "1", "{diagnostics}");
    assert_eq!(col("left_through_wall"), "1", "{diagnostics}");
    assert_eq!(col("left_open_side"), "1", "{diagnostics}");
    let depth: f64 = col("behind_walls_depth_dp").parse().unwrap();
    assert!((depth - 0.5).abs() < 0.01, "{depth}");
}
