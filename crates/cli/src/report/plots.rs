//! The report's plots, built from the rows of `results.csv`: success rate, messages until the
//! chain, time to the chain, robots in the chain beyond the minimal chain, distance driven,
//! and the fault trials. Categories are the scenarios, or the grid points of a grid suite.

use std::cmp::Ordering;

use mrbp_sim::experiment::{ResultRow, Status, PAPER};
use mrbp_sim::trial::Method;

use super::chart::{Chart, Kind, Series};
use crate::render::{robot_color, Rgb};

/// A plot: its file stem and its chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Plot {
    /// File stem under `plots/`, e.g. `success`.
    pub name: &'static str,
    /// One line saying what it shows, for the report.
    pub caption: String,
    /// The chart.
    pub chart: Chart,
}

/// Every plot of a suite's rows; plots without data are left out.
pub fn plots(rows: &[ResultRow]) -> Vec<Plot> {
    let plain: Vec<&ResultRow> = rows.iter().filter(|r| r.fault.is_empty()).collect();
    let faults: Vec<&ResultRow> = rows.iter().filter(|r| !r.fault.is_empty()).collect();
    let cats = categories(&plain);
    let metric = |f: &dyn Fn(&ResultRow) -> Option<f64>, only: Option<Method>| {
        series(&plain, &cats, only, &|set| {
            set.iter()
                .filter(|r| r.status == Status::Ok)
                .filter_map(|r| f(r))
                .collect()
        })
    };
    let rate = |set: &[&ResultRow]| {
        if set.is_empty() {
            Vec::new()
        } else {
            vec![set.iter().filter(|r| r.success).count() as f64 / set.len() as f64]
        }
    };
    let chart = |title: &str, y: &str, series: Vec<Series>, kind, y_max, band| Chart {
        title: title.into(),
        y_label: y.into(),
        categories: cats.clone(),
        series,
        kind,
        y_max,
        band,
    };
    let [lo, hi] = PAPER.messages_until_chain;
    let mut out = vec![
        Plot {
            name: "success",
            caption: "Share of trials whose chain stood for the hold time, per method.".into(),
            chart: chart("Success rate", "successes / trials", series(&plain, &cats, None, &rate), Kind::Bars, Some(1.0), None),
        },
        Plot {
            name: "messages",
            caption: format!("MRBP's messages (advice and shared beliefs) until the allocations first formed a chain (dots: trials; bar: median; band: the paper's {lo} to {hi})."),
            chart: chart(
                "Messages until the chain",
                "messages",
                metric(&|r| r.messages_until_allocation_chain.map(|m| m as f64), Some(Method::Mrbp)),
                Kind::Strip,
                None,
                Some((lo as f64, hi as f64, "paper".into())),
            ),
        },
        Plot {
            name: "time",
            caption: "Simulated seconds until the robots' positions formed a chain that stood.".into(),
            chart: chart("Time to the chain", "seconds", metric(&|r| r.chain_formed_at_s, None), Kind::Strip, None, None),
        },
        Plot {
            name: "robots",
            caption: "Robots in the chain at formation minus robots in the minimal chain (0: as few as possible).".into(),
            chart: chart("Robots beyond the minimal chain", "robots", metric(&ResultRow::extra_robots, None), Kind::Strip, None, None),
        },
        Plot {
            name: "distance",
            caption: "Metres driven by the whole team, against the centralised baselines.".into(),
            chart: chart("Distance driven", "metres", metric(&|r| r.distance_m, None), Kind::Strip, None, None),
        },
    ];
    out.extend(fault_plot(&faults));
    out.retain(|p| {
        p.chart
            .series
            .iter()
            .any(|s| s.values.iter().any(|v| !v.is_empty()))
    });
    out
}

/// Seconds from the kill to the re-formed chain, per fault trial; `None` without fault trials.
fn fault_plot(faults: &[&ResultRow]) -> Option<Plot> {
    if faults.is_empty() {
        return None;
    }
    let cats = categories(faults);
    let recovery = series(faults, &cats, None, &|set| {
        set.iter().filter_map(|r| r.recovery_s()).collect()
    });
    let recovered = faults.iter().filter(|r| r.success).count();
    Some(Plot {
        name: "faults",
        caption: format!(
            "Fault trials: seconds from killing the cut-vertex robot until a chain stood again; {recovered} of {} recovered (a trial that never recovered has no dot).",
            faults.len()
        ),
        chart: Chart {
            title: "Recovery after a kill".into(),
            y_label: "seconds".into(),
            categories: cats,
            series: recovery,
            kind: Kind::Strip,
            y_max: None,
            band: None,
        },
    })
}

/// A row's category: its grid point, or its scenario when it has none.
pub fn category(r: &ResultRow) -> String {
    if r.overrides.is_empty() {
        r.scenario.clone()
    } else {
        r.overrides.clone()
    }
}

/// The categories of `rows`, numbers in numeric order (`team.robots=5` before `=10`).
pub fn categories(rows: &[&ResultRow]) -> Vec<String> {
    let mut cats: Vec<String> = rows.iter().map(|r| category(r)).collect();
    cats.sort_by(|a, b| natural(a, b));
    cats.dedup();
    cats
}

/// Orders `key=value` labels by key, then by value as a number (`unlimited` last).
fn natural(a: &str, b: &str) -> Ordering {
    let split = |s: &str| -> (String, Option<f64>) {
        match s.rsplit_once('=') {
            Some((k, "unlimited")) => (k.to_owned(), Some(f64::INFINITY)),
            Some((k, v)) => (k.to_owned(), v.parse().ok()),
            None => (s.to_owned(), None),
        }
    };
    let (ka, va) = split(a);
    let (kb, vb) = split(b);
    ka.cmp(&kb)
        .then_with(|| match (va, vb) {
            (Some(x), Some(y)) => x.total_cmp(&y),
            _ => Ordering::Equal,
        })
        .then_with(|| a.cmp(b))
}

/// One series per method present (or only `only`), `f` applied to each category's rows.
fn series(
    rows: &[&ResultRow],
    cats: &[String],
    only: Option<Method>,
    f: &dyn Fn(&[&ResultRow]) -> Vec<f64>,
) -> Vec<Series> {
    Method::ALL
        .into_iter()
        .filter(|m| only.is_none_or(|o| o == *m))
        .filter(|m| rows.iter().any(|r| r.method == *m))
        .map(|m| Series {
            name: m.name().into(),
            color: method_color(m),
            values: cats
                .iter()
                .map(|c| {
                    let mut set: Vec<&ResultRow> = rows
                        .iter()
                        .copied()
                        .filter(|r| r.method == m && category(r) == *c)
                        .collect();
                    set.sort_by(|a, b| a.id.cmp(&b.id));
                    f(&set)
                })
                .collect(),
        })
        .collect()
}

/// A method's colour in every plot.
pub fn method_color(m: Method) -> Rgb {
    robot_color(match m {
        Method::Mrbp => 0,
        Method::Optimal => 2,
        Method::Greedy => 1,
        Method::Cbba => 3,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_points_sort_by_their_numbers_and_unlimited_last() {
        let mut v = vec![
            "team.robots=10",
            "team.robots=5",
            "radio.range_m=unlimited",
            "radio.range_m=8.0",
        ];
        v.sort_by(|a, b| natural(a, b));
        assert_eq!(
            v,
            [
                "radio.range_m=8.0",
                "radio.range_m=unlimited",
                "team.robots=5",
                "team.robots=10"
            ]
        );
    }
}
