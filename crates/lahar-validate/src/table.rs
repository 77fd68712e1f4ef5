//! The CSV series runs write (diagnostics, probes, gauges, heat) and reference data, read by
//! column name.

use std::path::Path;

/// Columns of a CSV file with a header row, by name.
#[derive(Clone, Debug)]
pub struct Table {
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    pub fn read(path: &Path) -> Result<Table, String> {
        Table::read_skipping(path, &[])
    }

    /// The table with the text columns `skip` (such as diagnostics.csv's `limit`) left
    /// unread, as NaN.
    pub fn read_skipping(path: &Path, skip: &[&str]) -> Result<Table, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut lines = text.lines();
        let names: Vec<String> = lines
            .next()
            .ok_or(format!("{}: empty", path.display()))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (n, line) in lines.enumerate() {
            for (k, v) in line.split(',').enumerate().take(names.len()) {
                // An empty cell is a probe that read nothing (dry).
                let v: f64 = match v.trim() {
                    _ if skip.contains(&names[k].as_str()) => f64::NAN,
                    "" => f64::NAN,
                    v => v.parse().map_err(|_| {
                        format!("{}: line {}: `{v}` is not a number", path.display(), n + 2)
                    })?,
                };
                columns[k].push(v);
            }
        }
        Ok(Table { names, columns })
    }

    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// Column `y` against column `x`, as points.
    pub fn points(&self, x: &str, y: &str) -> Option<Vec<(f64, f64)>> {
        Some(
            self.column(x)?
                .iter()
                .copied()
                .zip(self.column(y)?.iter().copied())
                .collect(),
        )
    }
}
