//! Helpers shared by the integration tests.
#![allow(dead_code)]

use lahar_sim::backend::Cpu;
use lahar_sim::case::{self, Case, Setup};
use lahar_sim::run::Run;
use std::path::{Path, PathBuf};

pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn shipped(name: &str) -> Case {
    Case::load(&repo_root().join("cases").join(format!("{name}.toml"))).expect("shipped case loads")
}

/// A shipped case with some keys replaced: `edits` are (old line, new line) pairs.
pub fn shipped_with(name: &str, edits: &[(&str, &str)]) -> Case {
    let case = shipped(name);
    let mut src = case.source.clone();
    for (old, new) in edits {
        assert!(src.contains(old), "{name}: `{old}` not found");
        src = src.replacen(old, new, 1);
    }
    Case::parse(&case.path, src).expect("edited case parses")
}

pub fn inline(source: &str) -> Result<Case, lahar_sim::case::CaseError> {
    Case::parse(Path::new("inline.toml"), source.to_string())
}

pub fn setup<const D: usize>(case: &Case) -> Setup<D> {
    case::build::<D>(case).unwrap_or_else(|e| panic!("{e}"))
}

pub fn quiet<const D: usize>(case: &Case) -> Run<D, Cpu<D>> {
    Run::quiet(setup::<D>(case), Cpu::default())
}

/// Steps a run `n` times, panicking with the diagnostic on failure.
pub fn steps<const D: usize>(run: &mut Run<D, Cpu<D>>, n: usize) {
    for _ in 0..n {
        run.sim.step().unwrap_or_else(|e| panic!("{e}"));
    }
}

/// A fresh temporary directory for one test.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lahar-test-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every field of two runs' particles, compared bit for bit after ordering by id.
pub fn assert_bit_identical(
    a: &lahar_sim::particles::Particles,
    b: &lahar_sim::particles::Particles,
) {
    assert_eq!(a.len(), b.len(), "particle counts differ");
    let order = |p: &lahar_sim::particles::Particles| {
        let id = p.fields.ints(p.core.id);
        let mut o: Vec<usize> = (0..p.len()).collect();
        o.sort_by_key(|&i| id[i]);
        o
    };
    let (oa, ob) = (order(a), order(b));
    for (fa, fb) in a.fields.real.iter().zip(&b.fields.real) {
        if fa.role == lahar_sim::fields::Role::Scratch {
            continue;
        }
        let c = fa.comps;
        for (&i, &j) in oa.iter().zip(&ob) {
            for k in 0..c {
                let (x, y) = (fa.data[i * c + k], fb.data[j * c + k]);
                assert!(
                    x.to_bits() == y.to_bits(),
                    "field {} differs: {x} vs {y}",
                    fa.name
                );
            }
        }
    }
}

/// Each fluid particle's (id, position, density) of a 2-D model, by id.
pub fn fluid_state(model: &lahar_sim::model::Model<2>) -> Vec<(u32, [f64; 2], f64)> {
    use lahar_sim::particles::Kind;
    let (c, f) = (model.particles.core, &model.particles.fields);
    let mut v: Vec<(u32, [f64; 2], f64)> = (0..model.particles.len())
        .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
        .map(|i| (f.ints(c.id)[i], f.vector::<2>(c.x)[i], f.scalar(c.rho)[i]))
        .collect();
    v.sort_by_key(|p| p.0);
    v
}
