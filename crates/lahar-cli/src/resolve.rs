//! Finding a case: a path to a TOML file, or the name of a shipped case in `cases/`.

use lahar_sim::case::{Case, CaseError};
use std::path::{Path, PathBuf};

/// Where shipped cases live: `./cases`, else the repository's `cases/` next to this crate.
fn shipped(name: &str) -> Option<PathBuf> {
    let file = format!("{name}.toml");
    [
        PathBuf::from("cases"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases"),
    ]
    .into_iter()
    .map(|d| d.join(&file))
    .find(|p| p.is_file())
}

pub fn case(name: &str) -> Result<Case, CaseError> {
    let path = Path::new(name);
    if path.is_file() {
        return Case::load(path);
    }
    match shipped(name) {
        Some(p) => Case::load(&p),
        None => Case::load(path),
    }
}
