//! CSV tables as text, through the csv crate (quoting and escaping by a standard writer), with
//! optional `#` comment lines above the header for the units and sources readers skip.

/// The table `header` + `rows` as CSV text, after the `comments` (each written as `# line`).
pub fn csv_text<R, F>(comments: &[String], header: &[&str], rows: R) -> String
where
    R: IntoIterator<Item = Vec<F>>,
    F: AsRef<[u8]>,
{
    let mut out = String::new();
    for c in comments {
        out.push_str("# ");
        out.push_str(c);
        out.push('\n');
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    // Writing into memory cannot fail; a row of another width would be a programming error
    // the tests of each table catch.
    let _ = w.write_record(header);
    for r in rows {
        let _ = w.write_record(r);
    }
    let bytes = w.into_inner().unwrap_or_default();
    out.push_str(&String::from_utf8_lossy(&bytes));
    out
}

/// The named columns of a CSV text as numbers: `#` comment lines and blank lines skipped, a
/// header cell's unit in brackets ignored (`time [s]` is `time`).
pub fn csv_columns(text: &str, names: &[&str]) -> Result<Vec<Vec<f64>>, String> {
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<String> = lines
        .next()
        .ok_or("empty file")?
        .split(',')
        .map(|h| h.split(" [").next().unwrap_or(h).trim().to_string())
        .collect();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .ok_or_else(|| format!("no column `{n}`; the header has {}", header.join(", ")))
        })
        .collect::<Result<_, _>>()?;
    let mut cols = vec![Vec::new(); names.len()];
    for (row, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        for (c, &j) in idx.iter().enumerate() {
            let v = cells
                .get(j)
                .and_then(|t| t.trim().parse::<f64>().ok())
                .ok_or_else(|| {
                    format!(
                        "data row {}: column `{}` is not a number",
                        row + 1,
                        names[c]
                    )
                })?;
            cols[c].push(v);
        }
    }
    Ok(cols)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_and_quotes_are_quoted_and_comments_lead() {
        let t = csv_text(
            &["units: m".into()],
            &["id", "change"],
            [vec!["a".to_string(), "x = 1, y = \"2\"".to_string()]],
        );
        assert_eq!(t, "# units: m\nid,change\na,\"x = 1, y = \"\"2\"\"\"\n");
    }

    #[test]
    fn columns_are_read_by_name_past_comments_and_units() {
        let t = "# source\ntime [s],n [1],x\n0.0,3,9\n0.5,4,9\n";
        assert_eq!(
            csv_columns(t, &["n", "time"]).unwrap(),
            vec![vec![3.0, 4.0], vec![0.0, 0.5]]
        );
        let e = csv_columns(t, &["y"]).unwrap_err();
        assert!(
            e.contains("no column `y`; the header has time, n, x"),
            "{e}"
        );
        let e = csv_columns("a\n1\nz\n", &["a"]).unwrap_err();
        assert!(e.contains("data row 2: column `a` is not a number"), "{e}");
        assert_eq!(csv_columns("", &["a"]).unwrap_err(), "empty file");
    }
}
