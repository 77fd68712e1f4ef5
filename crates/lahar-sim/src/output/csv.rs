//! CSV time series kept in memory and rewritten atomically on each flush: a reader never
//! sees a half-written row, and a resumed run keeps exactly the rows up to its restart time.

use std::path::{Path, PathBuf};

pub struct CsvSeries {
    path: PathBuf,
    header: String,
    rows: Vec<(f64, String)>,
}

impl CsvSeries {
    pub fn new(path: PathBuf, header: String) -> Self {
        CsvSeries {
            path,
            header,
            rows: Vec::new(),
        }
    }

    /// Reopens a series written by an earlier run, keeping the rows with `t <= until`
    /// (the first column is the time).
    pub fn resume(path: PathBuf, header: String, until: f64) -> std::io::Result<Self> {
        let mut s = CsvSeries::new(path, header);
        if let Ok(text) = std::fs::read_to_string(&s.path) {
            for line in text.lines().skip(1) {
                let t: f64 = line
                    .split(',')
                    .next()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(f64::INFINITY);
                if t <= until {
                    s.rows.push((t, line.to_string()));
                }
            }
        }
        Ok(s)
    }

    pub fn push(&mut self, t: f64, row: String) {
        self.rows.push((t, row));
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn flush(&self) -> std::io::Result<()> {
        let mut text = String::with_capacity(self.header.len() + 64 * self.rows.len());
        text.push_str(&self.header);
        text.push('\n');
        for (_, r) in &self.rows {
            text.push_str(r);
            text.push('\n');
        }
        super::atomic::write(&self.path, text.as_bytes())
    }
}
