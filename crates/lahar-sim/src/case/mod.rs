//! Case files: TOML in SI units, read into a [`schema::CaseFile`], checked, and built into a
//! model with every default resolved and reported.

pub mod build;
mod context;
pub mod error;
pub mod faces;
mod initial;
mod pieces;
mod rheology;
pub mod schema;
mod sensors;
mod sizing;
mod thermal;

pub use build::{RunSettings, Setup, build};
pub use error::CaseError;

use error::Locator;
use std::path::{Path, PathBuf};

/// A parsed case file and its source (kept for error locations and for `lahar resume`).
#[derive(Clone, Debug)]
pub struct Case {
    pub path: PathBuf,
    pub source: String,
    pub file: schema::CaseFile,
}

impl Case {
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        let source = std::fs::read_to_string(path).map_err(|e| CaseError {
            file: path.to_path_buf(),
            key: String::new(),
            location: None,
            reason: format!("cannot read the case file: {e}"),
        })?;
        Case::parse(path, source)
    }

    pub fn parse(path: &Path, source: String) -> Result<Case, CaseError> {
        let loc = Locator {
            file: path,
            source: &source,
        };
        let file: schema::CaseFile = toml::from_str(&source).map_err(|e| {
            let location = e.span().map(|s| loc.line_col(s.start));
            CaseError {
                file: path.to_path_buf(),
                key: String::new(),
                location,
                reason: e.message().trim().to_string(),
            }
        })?;
        let case = Case {
            path: path.to_path_buf(),
            source: source.clone(),
            file,
        };
        if !matches!(case.file.dimension, 2 | 3) {
            return Err(case.locator().at(
                "dimension",
                format!("must be 2 or 3, not {}", case.file.dimension),
            ));
        }
        Ok(case)
    }

    pub fn dimension(&self) -> usize {
        self.file.dimension as usize
    }

    /// The case's name: its `name` key, or the file stem.
    pub fn name(&self) -> String {
        self.file.name.clone().unwrap_or_else(|| {
            self.path
                .file_stem()
                .map_or_else(|| "case".to_string(), |s| s.to_string_lossy().into_owned())
        })
    }

    pub fn locator(&self) -> Locator<'_> {
        Locator {
            file: &self.path,
            source: &self.source,
        }
    }
}
