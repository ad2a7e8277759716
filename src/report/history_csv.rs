//! `history.csv`: the decimated time series of a drop, one row per sample.

use std::path::Path;

use crate::case::BuiltCase;
use crate::sim::{HistoryRecord, history_table};

pub fn write_history_csv(path: &Path, case: &BuiltCase, history: &[HistoryRecord]) -> std::io::Result<()> {
    std::fs::write(path, history_table(&case.model, history, 1))
}
