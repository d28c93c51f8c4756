//! `results.csv`: one [`ResultRow`] per record under a fixed header (RFC 4180, with the `csv`
//! crate: the row's fields are the columns), written a record at a time so that a suite
//! interrupted midway keeps every finished trial, and read back strictly: a malformed file is
//! rejected with its line and column.

use super::row::ResultRow;
use super::ExperimentError;

/// The columns of `results.csv`, in order.
pub const COLUMNS: [&str; 33] = [
    "id",
    "group",
    "method",
    "scenario",
    "seed",
    "overrides",
    "fault",
    "robots",
    "radio_loss",
    "radio_range_m",
    "duration_s",
    "status",
    "error",
    "success",
    "chain_formed_at_s",
    "goal_sighted_at_s",
    "messages_until_allocation_chain",
    "messages_until_position_chain",
    "messages_until_agreement",
    "messages_total",
    "bytes_sent",
    "chain_robots",
    "minimal_chain_robots",
    "distance_m",
    "chain_held_fraction",
    "chain_at_end",
    "killed",
    "killed_at_s",
    "recovered_at_s",
    "collisions",
    "robot_contacts",
    "longest_stuck_s",
    "idle_team_s",
];

/// The header line, with its newline.
pub fn header() -> String {
    format!("{}\n", COLUMNS.join(","))
}

/// A row as one CSV record (RFC 4180 quoting: a field with a comma, a quote or a line break
/// is quoted, so a record may span lines), with its newline.
pub fn line(r: &ResultRow) -> String {
    let mut out = ::csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(::csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing plain fields to memory cannot fail, and the writer's output is UTF-8 because
    // every field is.
    out.serialize(r).expect("a row serialises");
    let bytes = out.into_inner().expect("an in-memory writer flushes");
    String::from_utf8(bytes).expect("CSV of UTF-8 fields is UTF-8")
}

/// Parses a whole `results.csv`. `file` names it in errors. A last line cut short (a suite
/// killed mid-write) is an error like any other: the user decides whether to delete it.
pub fn parse(file: &str, text: &str) -> Result<Vec<ResultRow>, ExperimentError> {
    let bad = |line: u64, reason: String| ExperimentError::Csv {
        file: file.to_owned(),
        line: line as usize,
        reason,
    };
    if text.trim().is_empty() {
        return Err(bad(1, "the file is empty: no header".into()));
    }
    let mut reader = ::csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| bad(line_of(&e).unwrap_or(1), e.to_string()))?;
    if headers.iter().ne(COLUMNS) {
        let found: Vec<&str> = headers.iter().collect();
        return Err(bad(
            1,
            format!(
                "the header is `{}`, expected `{}`",
                found.join(","),
                COLUMNS.join(",")
            ),
        ));
    }
    let mut rows = Vec::new();
    for record in reader.deserialize::<ResultRow>() {
        let row = record.map_err(|e| bad(line_of(&e).unwrap_or(0), reason(&e)))?;
        if row.id.is_empty() {
            let at = rows.len() as u64 + 2;
            return Err(bad(at, "column `id` is empty".into()));
        }
        rows.push(row);
    }
    Ok(rows)
}

/// The line a reading error is on, from 1.
fn line_of(e: &::csv::Error) -> Option<u64> {
    e.position().map(::csv::Position::line)
}

/// What is wrong, naming the column where the reader knows it.
fn reason(e: &::csv::Error) -> String {
    match e.kind() {
        ::csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => {
            format!("{len} fields, expected {expected_len}")
        }
        ::csv::ErrorKind::Deserialize { err, .. } => {
            let column = err
                .field()
                .and_then(|k| COLUMNS.get(k as usize))
                .map_or_else(String::new, |c| format!("column `{c}`: "));
            format!("{column}{}", err.kind())
        }
        _ => e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::row::Status;
    use crate::experiment::spec::TrialSpec;
    use crate::trial::Method;

    fn sample() -> ResultRow {
        let spec = TrialSpec {
            id: "paper-1-greedy-s3".into(),
            group: "base".into(),
            scenario: "x/paper-1.toml".into(),
            method: Method::Greedy,
            seed: 3,
            overrides: vec![],
            fault: None,
            duration_s: None,
        };
        ResultRow {
            chain_formed_at_s: Some(12.25),
            messages_total: Some(40),
            ..ResultRow::failed(&spec, Status::Crashed, "boom, \"said\" it", 1.5)
        }
    }

    /// A row as it reads back: everything but the wall time, which is not a column.
    fn read_back(r: ResultRow) -> ResultRow {
        ResultRow { wall_s: 0.0, ..r }
    }

    #[test]
    fn a_row_round_trips_through_its_line_with_quotes_and_commas() {
        let r = sample();
        let text = format!("{}{}", header(), line(&r));
        assert!(!text.contains("1.5"), "the wall time is written: {text}");
        assert_eq!(parse("r.csv", &text).expect("parses"), vec![read_back(r)]);
    }

    #[test]
    fn a_field_with_a_comma_a_quote_and_a_line_break_round_trips() {
        let r = ResultRow {
            error: "line one, with \"quotes\"\nline two\r\nline three".into(),
            ..sample()
        };
        let text = format!("{}{}{}", header(), line(&r), line(&sample()));
        assert_eq!(
            parse("r.csv", &text).expect("parses"),
            vec![read_back(r), read_back(sample())]
        );
    }

    #[test]
    fn the_columns_are_the_row_fields_in_order() {
        let mut out = ::csv::Writer::from_writer(Vec::new());
        out.serialize(sample()).unwrap();
        let text = String::from_utf8(out.into_inner().unwrap()).unwrap();
        assert_eq!(text.lines().next(), Some(COLUMNS.join(",").as_str()));
    }

    #[test]
    fn a_short_line_is_named_by_its_number() {
        let text = format!("{}{}a,b\n", header(), line(&sample()));
        let err = parse("r.csv", &text).unwrap_err().to_string();
        assert!(err.contains("r.csv") && err.contains("line 3"), "{err}");
    }

    #[test]
    fn a_bad_number_names_line_and_column() {
        let good = line(&sample());
        let bad = good.replacen(",3,", ",three,", 1);
        let err = parse("r.csv", &format!("{}{bad}", header()))
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 2") && err.contains("`seed`"), "{err}");
    }

    #[test]
    fn a_wrong_header_is_rejected() {
        let err = parse("r.csv", "id,method\n").unwrap_err().to_string();
        assert!(err.contains("line 1"), "{err}");
    }
}
