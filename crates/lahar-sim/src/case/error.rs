//! Errors in case files: every message names the file, the key (with line and column where
//! the TOML source gives them) and the reason.

use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub struct CaseError {
    pub file: PathBuf,
    /// Dotted key path, e.g. `fluid[0].rho0`; empty for file-level problems.
    pub key: String,
    /// 1-based line and column.
    pub location: Option<(usize, usize)>,
    pub reason: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((l, c)) = self.location {
            write!(f, ":{l}:{c}")?;
        }
        if !self.key.is_empty() {
            write!(f, ": key `{}`", self.key)?;
        }
        write!(f, ": {}", self.reason)
    }
}

impl std::error::Error for CaseError {}

/// Maps key paths and byte offsets of one case file to error locations.
pub struct Locator<'a> {
    pub file: &'a Path,
    pub source: &'a str,
}

impl Locator<'_> {
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let before = &self.source[..offset.min(self.source.len())];
        let line = before.matches('\n').count() + 1;
        let col = before
            .rfind('\n')
            .map_or(before.len(), |p| before.len() - p - 1)
            + 1;
        (line, col)
    }

    /// An error at a key path such as `geometry[2].min` (located when the key exists).
    pub fn at(&self, key: &str, reason: impl Into<String>) -> CaseError {
        CaseError {
            file: self.file.to_path_buf(),
            key: key.to_string(),
            location: self.find(key).map(|o| self.line_col(o)),
            reason: reason.into(),
        }
    }

    /// Byte offset of the value at a key path, or of the deepest part of it that exists.
    fn find(&self, key: &str) -> Option<usize> {
        let doc = toml_edit::ImDocument::parse(self.source).ok()?;
        let mut item: &toml_edit::Item = doc.as_item();
        let mut found = None;
        for part in key.split('.') {
            let (name, index) = match part.split_once('[') {
                Some((n, rest)) => (n, rest.trim_end_matches(']').parse::<usize>().ok()),
                None => (part, None),
            };
            let Some(next) = item.get(name) else { break };
            item = next;
            found = span_start(item).or(found);
            if let Some(i) = index {
                let Some(next) = item.get(i) else { break };
                item = next;
                found = span_start(item).or(found);
            }
        }
        found
    }
}

fn span_start(item: &toml_edit::Item) -> Option<usize> {
    match item {
        toml_edit::Item::Table(t) => t.span(),
        toml_edit::Item::Value(v) => v.span(),
        other => other.span(),
    }
    .map(|s| s.start)
}
