//! Finding a case: a path to a TOML file, or the name of a shipped case in `cases/`.

use lahar_sim::case::{Case, CaseError};
use std::path::{Path, PathBuf};

/// Where shipped cases live: `./cases`, else the repository's `cases/` next to this crate.
fn case_dirs() -> [PathBuf; 2] {
    [
        PathBuf::from("cases"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases"),
    ]
}

fn shipped(name: &str) -> Option<PathBuf> {
    let file = format!("{name}.toml");
    case_dirs()
        .into_iter()
        .map(|d| d.join(&file))
        .find(|p| p.is_file())
}

/// Names of the shipped cases, for error messages.
pub fn shipped_names() -> Vec<String> {
    let dir = case_dirs().into_iter().find(|d| d.is_dir());
    let mut names: Vec<String> = dir
        .and_then(|d| std::fs::read_dir(d).ok())
        .into_iter()
        .flatten()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml")
                .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))?
        })
        .collect();
    names.sort();
    names
}

pub fn case(name: &str) -> Result<Case, CaseError> {
    let path = Path::new(name);
    if path.is_file() {
        return Case::load(path);
    }
    match shipped(name) {
        Some(p) => Case::load(&p),
        None => Err(CaseError {
            file: path.to_path_buf(),
            key: String::new(),
            location: None,
            reason: format!(
                "no such case file, and no shipped case of that name (shipped: {})",
                shipped_names().join(", ")
            ),
        }),
    }
}
