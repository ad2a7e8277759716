//! Stress histories read from text: one value per line, or rows whose last
//! field (`,`, `;` or tab separated) is the value, e.g. `t,value`. A header on
//! the first line and `#` comments are skipped.

/// The values of a history; errors name the line and what was found.
pub fn parse_series(text: &str, origin: &str) -> Result<Vec<f64>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut values = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let field = line.rsplit([',', ';', '\t']).next().unwrap_or(line).trim();
        match field.parse::<f64>() {
            Ok(v) if v.is_finite() => values.push(v),
            _ if values.is_empty() && i == 0 => continue, // header
            _ => return Err(format!("{origin}: line {}: '{field}' is not a finite number", i + 1)),
        }
    }
    if values.is_empty() {
        return Err(format!("{origin}: no values"));
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_values_and_rows_and_names_the_bad_line() {
        assert_eq!(parse_series("\u{feff}t,stress_pa\n0,1e8\n# note\n1e-3;2e8\n\n3e8\n", "s").unwrap(), vec![1e8, 2e8, 3e8]);
        let e = parse_series("1\n2\ninf\n", "s").unwrap_err();
        assert!(e.contains("line 3") && e.contains("'inf'"), "{e}");
        assert!(parse_series("value\n", "s").unwrap_err().contains("no values"));
    }
}
