//! CSV time series kept in memory and rewritten atomically on each flush: a reader never
//! sees a half-written row, and a resumed run keeps exactly the rows up to its checkpoint.

use std::path::{Path, PathBuf};

pub struct CsvSeries {
    path: PathBuf,
    header: String,
    rows: Vec<String>,
}

impl CsvSeries {
    pub fn new(path: PathBuf, header: String) -> Self {
        CsvSeries {
            path,
            header,
            rows: Vec::new(),
        }
    }

    /// Reopens a series written by an earlier run, keeping its first `rows` rows (those
    /// written up to the checkpoint).
    pub fn resume(path: PathBuf, header: String, rows: usize) -> Self {
        let mut s = CsvSeries::new(path, header);
        if let Ok(text) = std::fs::read_to_string(&s.path) {
            s.rows = text
                .lines()
                .skip(1)
                .take(rows)
                .map(|l| l.to_string())
                .collect();
        }
        s
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    pub fn push(&mut self, row: String) {
        self.rows.push(row);
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn flush(&self) -> std::io::Result<()> {
        let mut text = String::with_capacity(self.header.len() + 64 * self.rows.len());
        text.push_str(&self.header);
        text.push('\n');
        for r in &self.rows {
            text.push_str(r);
            text.push('\n');
        }
        super::atomic::write(&self.path, text.as_bytes())
    }
}
