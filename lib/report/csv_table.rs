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
}
