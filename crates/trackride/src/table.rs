//! Reading numeric CSV tables by column name, with errors that name the file, line and column.

use std::collections::HashMap;
use std::path::Path;

use anyhow::Result;

use crate::error::usage;

/// A CSV file of numbers: a header row, then one row per sample.
#[derive(Debug, Clone)]
pub struct Table {
    pub headers: Vec<String>,
    /// Column-major: `columns[j][i]` is row i of column j.
    pub columns: Vec<Vec<f64>>,
    index: HashMap<String, usize>,
}

impl Table {
    /// Reads `path`. Every cell must be a finite number; blank lines are skipped.
    pub fn read(path: &Path) -> Result<Self> {
        Self::read_requiring(path, &[])
    }

    /// Reads `path` after checking that its header has every column of `required`, so a missing
    /// column is reported as such, not as whatever bad cell the rows hold.
    pub fn read_requiring(path: &Path, required: &[&str]) -> Result<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| usage(format!("{name}: cannot read: {e}")))?;
        Self::parse_requiring(&name, &text, required)
    }

    /// Parses CSV text; `name` labels errors (`name:LINE: ...`).
    pub fn parse(name: &str, text: &str) -> Result<Self> {
        Self::parse_requiring(name, text, &[])
    }

    /// [`Table::parse`], the header checked for `required` before any row is read.
    pub fn parse_requiring(name: &str, text: &str, required: &[&str]) -> Result<Self> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
        let (_, header_line) = lines.next().ok_or_else(|| usage(format!("{name}: the file is empty")))?;
        let headers: Vec<String> = header_line.split(',').map(|h| h.trim().to_string()).collect();
        let mut index = HashMap::new();
        for (j, h) in headers.iter().enumerate() {
            if index.insert(h.clone(), j).is_some() {
                return Err(usage(format!("{name}:1: column '{h}' appears twice")));
            }
        }
        if let Some(missing) = required.iter().find(|c| !index.contains_key(**c)) {
            return Err(usage(format!("{name}: no column '{missing}' (columns: {})", headers.join(","))));
        }
        let mut columns = vec![Vec::new(); headers.len()];
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != headers.len() {
                return Err(usage(format!(
                    "{name}:{}: expected {} cells, found {}",
                    i + 1,
                    headers.len(),
                    cells.len()
                )));
            }
            for (j, cell) in cells.iter().enumerate() {
                let value: f64 = cell.trim().parse().map_err(|_| {
                    usage(format!(
                        "{name}:{}: column '{}': '{}' is not a number",
                        i + 1,
                        headers[j],
                        cell.trim()
                    ))
                })?;
                if !value.is_finite() {
                    return Err(usage(format!(
                        "{name}:{}: column '{}': value is not finite",
                        i + 1,
                        headers[j]
                    )));
                }
                columns[j].push(value);
            }
        }
        Ok(Self { headers, columns, index })
    }

    /// A table of columns already in memory (a Parquet file's), by header.
    pub fn from_columns(name: &str, headers: Vec<String>, columns: Vec<Vec<f64>>) -> Result<Self> {
        let mut index = HashMap::new();
        for (j, h) in headers.iter().enumerate() {
            if index.insert(h.clone(), j).is_some() {
                return Err(usage(format!("{name}: column '{h}' appears twice")));
            }
        }
        if columns.len() != headers.len() || columns.iter().any(|c| c.len() != columns[0].len()) {
            return Err(usage(format!("{name}: columns of unequal length")));
        }
        Ok(Self { headers, columns, index })
    }

    /// The timeseries a run left in `dir`: timeseries.csv, or timeseries.parquet from `run --format
    /// parquet`; with the file's name for messages. `None` when the folder has neither.
    pub fn read_run_timeseries(dir: &Path) -> Result<Option<(Self, String)>> {
        let csv = dir.join("timeseries.csv");
        if csv.is_file() {
            return Ok(Some((Self::read(&csv)?, csv.display().to_string())));
        }
        let parquet = dir.join("timeseries.parquet");
        if !parquet.is_file() {
            return Ok(None);
        }
        let name = parquet.display().to_string();
        let mut headers = Vec::new();
        let mut columns = Vec::new();
        for (header, data) in crate::parquet::read_table(&parquet).map_err(|e| usage(format!("{e:#}")))? {
            let values = match data {
                crate::parquet::ColumnData::F64(v) => v,
                _ => return Err(usage(format!("{name}: column '{header}' is not a float64 column"))),
            };
            headers.push(header);
            columns.push(values);
        }
        Ok(Some((Self::from_columns(&name, headers, columns)?, name)))
    }

    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    pub fn has(&self, column: &str) -> bool {
        self.index.contains_key(column)
    }

    /// The column named `column`; the error names the file and the missing column.
    pub fn column(&self, name: &str, column: &str) -> Result<&[f64]> {
        self.index.get(column).map(|&j| self.columns[j].as_slice()).ok_or_else(|| {
            usage(format!("{name}: no column '{column}' (columns: {})", self.headers.join(",")))
        })
    }

    /// Sample rate from an evenly spaced time column (Hz); errors when `t` is not increasing and
    /// uniform to 1e-6 relative.
    pub fn sample_rate(&self, name: &str, time_column: &str) -> Result<f64> {
        let t = self.column(name, time_column)?;
        Ok(scenario::reports::sample_rate(name, time_column, t)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_line_and_column() {
        let err = Table::parse("f.csv", "t,z\n0,1\n0.1,x\n").unwrap_err().to_string();
        assert_eq!(err, "f.csv:3: column 'z': 'x' is not a number");
        let t = Table::parse("f.csv", "t,z\n0,1\n0.5,2\n1.0,3\n").unwrap();
        assert_eq!(t.column("f.csv", "z").unwrap(), &[1.0, 2.0, 3.0]);
        assert!((t.sample_rate("f.csv", "t").unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_missing_required_column_is_named_before_a_bad_cell() {
        let err =
            Table::parse_requiring("f.csv", "t,ax\n0,1\n0.1,x\n", &["ax", "bz"]).unwrap_err().to_string();
        assert_eq!(err, "f.csv: no column 'bz' (columns: t,ax)");
    }
}
