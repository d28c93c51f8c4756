//! `results.csv`: one [`ResultRow`] per line under a fixed header (RFC 4180 quoting), written
//! a line at a time so that a suite interrupted midway keeps every finished trial, and read
//! back strictly: a malformed file is rejected with its line and column.

use std::fmt::Display;
use std::str::FromStr;

use super::row::{ResultRow, Status};
use super::ExperimentError;

/// The columns of `results.csv`, in order.
pub const COLUMNS: [&str; 30] = [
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
    "messages_until_allocation_chain",
    "messages_until_position_chain",
    "messages_total",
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
    "wall_s",
];

/// The header line, with its newline.
pub fn header() -> String {
    format!("{}\n", COLUMNS.join(","))
}

/// A row as one CSV line, with its newline.
pub fn line(r: &ResultRow) -> String {
    fn opt<T: Display>(v: &Option<T>) -> String {
        v.as_ref().map(ToString::to_string).unwrap_or_default()
    }
    let fields = [
        r.id.clone(),
        r.group.clone(),
        r.method.name().to_owned(),
        r.scenario.clone(),
        r.seed.to_string(),
        r.overrides.clone(),
        r.fault.clone(),
        opt(&r.robots),
        opt(&r.radio_loss),
        opt(&r.radio_range_m),
        opt(&r.duration_s),
        r.status.name().to_owned(),
        r.error.clone(),
        r.success.to_string(),
        opt(&r.chain_formed_at_s),
        opt(&r.messages_until_allocation_chain),
        opt(&r.messages_until_position_chain),
        opt(&r.messages_total),
        opt(&r.chain_robots),
        opt(&r.minimal_chain_robots),
        opt(&r.distance_m),
        opt(&r.chain_held_fraction),
        opt(&r.chain_at_end),
        opt(&r.killed),
        opt(&r.killed_at_s),
        opt(&r.recovered_at_s),
        opt(&r.collisions),
        opt(&r.robot_contacts),
        opt(&r.longest_stuck_s),
        format!("{:.3}", r.wall_s),
    ];
    let quoted: Vec<String> = fields.iter().map(|f| quote(f)).collect();
    format!("{}\n", quoted.join(","))
}

/// Parses a whole `results.csv`. `file` names it in errors. A last line cut short (a suite
/// killed mid-write) is an error like any other: the user decides whether to delete it.
pub fn parse(file: &str, text: &str) -> Result<Vec<ResultRow>, ExperimentError> {
    let bad = |line: usize, reason: String| ExperimentError::Csv {
        file: file.to_owned(),
        line,
        reason,
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h == COLUMNS.join(",") => {}
        Some((_, h)) => {
            return Err(bad(
                1,
                format!("the header is `{h}`, expected `{}`", COLUMNS.join(",")),
            ))
        }
        None => return Err(bad(1, "the file is empty: no header".into())),
    }
    let mut rows = Vec::new();
    for (i, text) in lines {
        let n = i + 1;
        if text.is_empty() {
            continue;
        }
        let fields = split(text).map_err(|r| bad(n, r))?;
        if fields.len() != COLUMNS.len() {
            return Err(bad(
                n,
                format!("{} fields, expected {}", fields.len(), COLUMNS.len()),
            ));
        }
        rows.push(row(&fields).map_err(|r| bad(n, r))?);
    }
    Ok(rows)
}

fn row(f: &[String]) -> Result<ResultRow, String> {
    let col = |name: &'static str| -> (&'static str, &str) {
        // Every name asked for below is one of COLUMNS, and `f` has one field per column.
        let k = COLUMNS.iter().position(|c| *c == name).unwrap_or(0);
        (name, f[k].as_str())
    };
    Ok(ResultRow {
        id: text(col("id"))?,
        group: col("group").1.to_owned(),
        method: req(col("method"))?,
        scenario: col("scenario").1.to_owned(),
        seed: req(col("seed"))?,
        overrides: col("overrides").1.to_owned(),
        fault: col("fault").1.to_owned(),
        robots: opt(col("robots"))?,
        radio_loss: opt(col("radio_loss"))?,
        radio_range_m: opt(col("radio_range_m"))?,
        duration_s: opt(col("duration_s"))?,
        status: {
            let (name, v) = col("status");
            Status::parse(v).ok_or_else(|| format!("column `{name}`: unknown status `{v}`"))?
        },
        error: col("error").1.to_owned(),
        success: req(col("success"))?,
        chain_formed_at_s: opt(col("chain_formed_at_s"))?,
        messages_until_allocation_chain: opt(col("messages_until_allocation_chain"))?,
        messages_until_position_chain: opt(col("messages_until_position_chain"))?,
        messages_total: opt(col("messages_total"))?,
        chain_robots: opt(col("chain_robots"))?,
        minimal_chain_robots: opt(col("minimal_chain_robots"))?,
        distance_m: opt(col("distance_m"))?,
        chain_held_fraction: opt(col("chain_held_fraction"))?,
        chain_at_end: opt(col("chain_at_end"))?,
        killed: opt(col("killed"))?,
        killed_at_s: opt(col("killed_at_s"))?,
        recovered_at_s: opt(col("recovered_at_s"))?,
        collisions: opt(col("collisions"))?,
        robot_contacts: opt(col("robot_contacts"))?,
        longest_stuck_s: opt(col("longest_stuck_s"))?,
        wall_s: req(col("wall_s"))?,
    })
}

fn text((name, v): (&str, &str)) -> Result<String, String> {
    if v.is_empty() {
        return Err(format!("column `{name}` is empty"));
    }
    Ok(v.to_owned())
}

fn req<T: FromStr>((name, v): (&str, &str)) -> Result<T, String>
where
    T::Err: Display,
{
    v.parse()
        .map_err(|e| format!("column `{name}`: `{v}` does not parse: {e}"))
}

fn opt<T: FromStr>((name, v): (&str, &str)) -> Result<Option<T>, String>
where
    T::Err: Display,
{
    if v.is_empty() {
        return Ok(None);
    }
    req((name, v)).map(Some)
}

/// A field quoted when it holds a comma, a quote or a line break.
fn quote(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_owned()
    }
}

/// The fields of one line, quotes undone.
fn split(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut field = String::new();
    let mut chars = line.chars().enumerate().peekable();
    let mut quoted = false;
    let mut at_start = true;
    while let Some((i, c)) = chars.next() {
        match (quoted, c) {
            (false, '"') if at_start => quoted = true,
            (false, '"') => return Err(format!("column {}: a quote inside a bare field", i + 1)),
            (false, ',') => {
                fields.push(std::mem::take(&mut field));
                at_start = true;
                continue;
            }
            (true, '"') => {
                if chars.peek().is_some_and(|&(_, n)| n == '"') {
                    chars.next();
                    field.push('"');
                } else {
                    quoted = false;
                    if chars.peek().is_some_and(|&(_, n)| n != ',') {
                        return Err(format!("column {}: text after a closing quote", i + 2));
                    }
                }
            }
            (_, c) => field.push(c),
        }
        at_start = false;
    }
    if quoted {
        return Err("a quoted field is not closed".into());
    }
    fields.push(field);
    Ok(fields)
}

#[cfg(test)]
mod tests {
    use super::*;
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

    #[test]
    fn a_row_round_trips_through_its_line_with_quotes_and_commas() {
        let r = sample();
        let text = format!("{}{}", header(), line(&r));
        assert_eq!(parse("r.csv", &text).expect("parses"), vec![r]);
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
