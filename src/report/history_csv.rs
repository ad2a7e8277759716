//! `history.csv`: the decimated time series of a drop, one row per sample.

use std::path::Path;

use crate::case::BuiltCase;
use crate::sim::{HistoryRecord, history_table};

pub fn write_history_csv(path: &Path, case: &BuiltCase, history: &[HistoryRecord]) -> std::io::Result<()> {
    std::fs::write(path, history_table(&case.model, history, 1))
}

/// The columns of a `history.csv` (as `write_history_csv` or the store
/// writes it), by header name. Errors name the line and the column.
pub fn parse_history_csv(text: &str) -> Result<Vec<(String, Vec<f64>)>, String> {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().ok_or("history.csv is empty")?.split(',').map(|h| h.trim().to_string()).collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != header.len() {
            return Err(format!("history.csv line {}: {} values for {} columns", i + 2, cells.len(), header.len()));
        }
        for (k, c) in cells.iter().enumerate() {
            let v = c.trim().parse::<f64>().map_err(|_| format!("history.csv line {}, column {}: '{c}' is not a number", i + 2, header[k]))?;
            columns[k].push(v);
        }
    }
    Ok(header.into_iter().zip(columns).collect())
}
