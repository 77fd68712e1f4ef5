//! The bad-input corpus: every file in `bad_cases/` must fail with one clear message naming
//! the file, the key (with line and column) and the reason, and never panic.

use lahar_sim::case::{self, Case};
use std::path::Path;

fn expectations(source: &str) -> (String, String) {
    let field = |tag: &str| {
        source
            .lines()
            .find_map(|l| l.strip_prefix(&format!("# {tag}: ")))
            .unwrap_or("")
            .trim()
            .to_string()
    };
    (field("expect"), field("key"))
}

fn error_of(path: &Path) -> case::CaseError {
    let case = match Case::load(path) {
        Ok(c) => c,
        Err(e) => return e,
    };
    let built = match case.dimension() {
        2 => case::build::<2>(&case).map(|_| ()),
        _ => case::build::<3>(&case).map(|_| ()),
    };
    built.expect_err("a bad case must not build")
}

#[test]
fn every_bad_case_fails_with_file_key_location_and_reason() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_cases");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(files.len() >= 20, "corpus too small: {}", files.len());
    for path in files {
        let source = std::fs::read_to_string(&path).unwrap();
        let (expect, key) = expectations(&source);
        let err = error_of(&path);
        let text = err.to_string();
        let name = path.file_name().unwrap().to_string_lossy();
        assert!(
            text.contains(name.as_ref()),
            "{name}: message does not name the file: {text}"
        );
        assert!(
            text.contains(&expect),
            "{name}: expected `{expect}` in: {text}"
        );
        if !key.is_empty() {
            assert_eq!(err.key, key, "{name}: wrong key in: {text}");
        }
        // A key the file does not contain (a missing key) has no location to give.
        let top = err.key.split(['.', '[']).next().unwrap_or("");
        if top.is_empty()
            || source
                .lines()
                .any(|l| l.starts_with(top) || l.contains(&format!("[{top}")))
        {
            assert!(
                err.location.is_some(),
                "{name}: no line and column in: {text}"
            );
        }
    }
}

#[test]
fn a_sound_speed_below_the_automatic_one_warns() {
    let case = crate::common::shipped_with(
        "hydrostatic_2d",
        &[("rho0 = 1000.0", "rho0 = 1000.0\nc0 = 5.0")],
    );
    let setup = case::build::<2>(&case).unwrap();
    assert!(
        setup
            .warnings
            .iter()
            .any(|w| w.contains("c0 = 5") && w.contains("below")),
        "{:?}",
        setup.warnings
    );
}

/// Air given water's sound speed under the Riemann interface pressure: a background of 100 Pa
/// in its equation of state and its own weight compress it by `p / (rho c^2)` = 10.5 %, which
/// warns; at twice the speed (2.7 %), with `two_layers`' own 10 Pa (its pressure term measures
/// from -90 Pa, 1.5 %), and as shipped, with the shared stiffness (0.05 %), nothing warns.
#[test]
fn a_fluid_compressed_by_its_initial_pressure_warns() {
    let riemann = |pressure: &str| {
        let layers = crate::common::shipped("two_layers");
        let source = format!(
            "{}\n[multifluid]\ninterface_pressure = \"riemann\"\n",
            layers.source
        )
        .replace("pressure = 10.0", pressure);
        case::build::<2>(&Case::parse(&layers.path, source).unwrap())
            .unwrap()
            .warnings
    };
    let warned = |w: &Vec<String>| {
        w.iter()
            .any(|w| w.contains("fluid `air`: its initial pressure changes its density"))
    };
    let soft = riemann("pressure = 100.0");
    assert!(warned(&soft), "{soft:?}");
    assert!(
        soft.iter().any(|w| w.contains("by up to 10.5 %")),
        "{soft:?}"
    );
    let stiffer = riemann("pressure = 100.0\nc0 = 62.64");
    assert!(!warned(&stiffer), "{stiffer:?}");
    let own = riemann("pressure = 10.0");
    assert!(!warned(&own), "{own:?}");
    let shipped = case::build::<2>(&crate::common::shipped("two_layers"))
        .unwrap()
        .warnings;
    assert!(!warned(&shipped), "{shipped:?}");
}

#[test]
fn a_missing_file_is_a_clear_error() {
    let err = Case::load(Path::new("no/such/case.toml")).unwrap_err();
    assert!(
        err.to_string().contains("no/such/case.toml") && err.to_string().contains("cannot read")
    );
}
