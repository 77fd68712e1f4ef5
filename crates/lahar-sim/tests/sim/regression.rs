//! Every shipped case against its stored regression series (200 steps, one forced neighbour
//! rebuild, VTU and probe output written): a drift of a diagnostic or a probe fails here, not
//! only a crash. `lahar regress` prints the differences and `lahar regress --update` rewrites
//! the series (say why in the commit).

use crate::common::*;
use lahar_sim::regression::{self, Series, TOLERANCE};

fn series_path(name: &str) -> std::path::PathBuf {
    repo_root().join(format!("crates/lahar-sim/tests/regression/{name}.csv"))
}

fn stored(name: &str) -> Series {
    let path = series_path(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; write it with `lahar regress --update`",
            path.display()
        )
    });
    Series::from_csv(&text).unwrap()
}

#[test]
fn every_shipped_case_reproduces_its_regression_series() {
    let mut names: Vec<String> = std::fs::read_dir(repo_root().join("cases"))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    names.sort();
    let dir = temp_dir("regression");
    let mut failures = Vec::new();
    for name in &names {
        let now = regression::series(&shipped(name), &dir.join(name)).unwrap();
        let out = dir.join(name);
        assert!(
            out.join("vtu").read_dir().unwrap().count() >= 1
                && out.join("diagnostics.csv").is_file(),
            "{name}: the run wrote its output"
        );
        assert!(
            now.rows.last().unwrap()[now.columns.iter().position(|c| c == "sorts").unwrap()] >= 2.0
        );
        for d in stored(name).drifts(&now) {
            failures.push(format!(
                "{name} step {} {}: stored {:e}, now {:e}",
                d.step, d.column, d.stored, d.now
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "drifts beyond {TOLERANCE:e}:\n{}",
        failures.join("\n")
    );
}

/// Particle shifting, an option no shipped case uses, against its own stored series: the 2-D
/// dam break with `[shifting]` added. `LAHAR_UPDATE_SERIES=1` rewrites it (say why in the
/// commit).
#[test]
fn the_dam_break_with_shifting_reproduces_its_regression_series() {
    let base = shipped("dam_break_2d");
    let case =
        lahar_sim::case::Case::parse(&base.path, format!("{}\n[shifting]\n", base.source)).unwrap();
    let now = regression::series(&case, &temp_dir("regression-shifting")).unwrap();
    let name = "dam_break_2d_shifting";
    if std::env::var_os("LAHAR_UPDATE_SERIES").is_some() {
        std::fs::write(series_path(name), now.to_csv()).unwrap();
    }
    let drifts = stored(name).drifts(&now);
    assert!(drifts.is_empty(), "{drifts:?}");
    assert!(
        !stored("dam_break_2d").drifts(&now).is_empty(),
        "shifting left the dam break's series as it was"
    );
}

#[test]
fn a_changed_force_is_a_drift() {
    let case = shipped_with(
        "poiseuille_2d",
        &[("body_force = [1.0e-4, 0.0]", "body_force = [1.1e-4, 0.0]")],
    );
    let now = regression::series(&case, &temp_dir("regression-drift")).unwrap();
    let drifts = stored("poiseuille_2d").drifts(&now);
    assert!(
        drifts.iter().any(|d| d.column == "kinetic_energy"),
        "{drifts:?}"
    );
}

#[test]
fn a_series_reads_back_bit_for_bit() {
    let s = Series {
        columns: vec!["step".into(), "x".into()],
        rows: vec![vec![0.0, 0.1 + 0.2], vec![50.0, -1.0e-300]],
    };
    assert_eq!(Series::from_csv(&s.to_csv()).unwrap(), s);
    let mut moved = s.clone();
    moved.rows[0][1] *= 1.0 + 1e-6;
    assert_eq!(s.drifts(&moved).len(), 1);
    assert!(s.drifts(&s).is_empty());
}
