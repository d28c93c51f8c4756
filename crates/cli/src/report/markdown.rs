//! `report.md`: the suite's figures as tables beside the paper's, and its plots.

use std::fmt::Write;

use mrbp_sim::experiment::{Figures, GroupFigures, ResultRow, Stats, Status, Summary};

use super::plots::Plot;

/// The report's text. `plots` are linked as `plots/<name>.svg` (a PNG of each sits beside).
pub fn markdown(summary: &Summary, rows: &[ResultRow], plots: &[Plot]) -> String {
    let mut md = String::new();
    // Writing to a String cannot fail: the results of write! are ignored below.
    let _ = writeln!(md, "# Experiment `{}`\n", summary.suite);
    let _ = writeln!(
        md,
        "{} trials. Rebuild this report from `results.csv` with `mrbp report <this folder>`.\n",
        summary.trials
    );
    let _ = writeln!(md, "## Against the paper\n");
    let _ = writeln!(md, "| | paper | ours (MRBP) |\n|---|---|---|");
    let [lo, hi] = summary.paper.messages_until_chain;
    let ours_msgs = summary
        .ours
        .messages_until_chain
        .map_or("-".to_owned(), |[a, b]| format!("{a:.0} to {b:.0}"));
    let _ = writeln!(
        md,
        "| successes | {} | {} |",
        summary.paper.successes, summary.ours.successes
    );
    let _ = writeln!(
        md,
        "| messages until the allocations form a chain | {lo} to {hi} | {ours_msgs} |"
    );
    let _ = writeln!(
        md,
        "| fault trials recovered | {} | {} |\n",
        summary.paper.recoveries, summary.ours.recoveries
    );

    if !summary.methods.is_empty() {
        let _ = writeln!(md, "## Per method (trials without a fault)\n");
        table(&mut md, &summary.methods, false);
    }
    if !summary.faults.is_empty() {
        let _ = writeln!(
            md,
            "## Fault trials (the cut-vertex robot killed once the chain stands)\n"
        );
        let _ = writeln!(
            md,
            "Success here means that a chain stood again after the kill.\n"
        );
        table(&mut md, &summary.faults, true);
    }
    if summary.groups.iter().any(|g| !g.overrides.is_empty()) {
        let _ = writeln!(md, "## Per grid point\n");
        table(&mut md, &summary.groups, false);
    }
    let _ = writeln!(md, "## Plots\n");
    for p in plots {
        let _ = writeln!(
            md,
            "![{}](plots/{}.svg)\n\n{} ([PNG](plots/{}.png))\n",
            p.chart.title, p.name, p.caption, p.name
        );
    }
    idle_teams(&mut md, rows);
    let failed: Vec<&ResultRow> = rows.iter().filter(|r| r.status != Status::Ok).collect();
    if !failed.is_empty() {
        let _ = writeln!(
            md,
            "## Trials that did not complete\n\n| trial | status | why |\n|---|---|---|"
        );
        for r in failed {
            let _ = writeln!(
                md,
                "| {} | {} | {} |",
                r.id,
                r.status.name(),
                // A table cell is one line: a panic's message may hold several.
                r.error
                    .replace('|', "\\|")
                    .replace("\r\n", " ")
                    .replace('\n', " ")
            );
        }
    }
    md
}

/// The trials whose team stood idle longer than [`IDLE_FLAG_S`], if any.
fn idle_teams(md: &mut String, rows: &[ResultRow]) {
    let idle: Vec<&ResultRow> = (rows.iter())
        .filter(|r| r.idle_team_s.is_some_and(|s| s > IDLE_FLAG_S))
        .collect();
    if idle.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "## Teams that stood idle\n\nTrials in which no chain stood and no robot moved for \
         more than {IDLE_FLAG_S} s (`idle_team_s`): the team stopped trying.\n\n\
         | trial | idle, s | success |\n|---|---|---|"
    );
    for r in idle {
        let success = if r.success { "yes" } else { "no" };
        let idle_s = r.idle_team_s.unwrap_or(0.0);
        let _ = writeln!(md, "| {} | {idle_s:.1} | {success} |", r.id);
    }
    md.push('\n');
}

/// A trial whose team stood idle longer than this is listed in the report.
const IDLE_FLAG_S: f64 = 30.0;

fn table(md: &mut String, groups: &[GroupFigures], fault: bool) {
    let _ = writeln!(
        md,
        "| group | grid point | method | trials | successes | messages (median, min-max) | conflict-free after, messages | radio, kB | goal seen, s | time to chain, s | robots beyond minimal | distance, m | held | longest stuck, s (median, min-max) | contacts (median; with robots) | {} |",
        if fault { "recovery, s" } else { "not completed" }
    );
    let _ = writeln!(
        md,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for g in groups {
        let f: &Figures = &g.figures;
        let last = if fault {
            median(&f.recovery_s, 1)
        } else {
            f.not_completed.to_string()
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {}/{} ({:.0}%) | {} | {} | {} | {} | {} | {} | {} | {} | {} | {}; {} | {last} |",
            g.group,
            if g.overrides.is_empty() {
                "-"
            } else {
                &g.overrides
            },
            g.method,
            f.trials,
            f.successes,
            f.trials,
            100.0 * f.success_rate,
            range(&f.messages_until_allocation_chain),
            range(&f.messages_until_agreement),
            median(&f.radio_kb, 0),
            median(&f.time_to_sighting_s, 1),
            median(&f.time_to_chain_s, 1),
            median(&f.extra_robots, 1),
            median(&f.distance_m, 1),
            median(&f.chain_held_fraction, 2),
            range(&f.longest_stuck_s),
            median(&f.contacts, 0),
            median(&f.robot_contacts, 0),
        );
    }
    let _ = writeln!(md);
}

fn median(s: &Option<Stats>, digits: usize) -> String {
    s.as_ref()
        .map_or("-".into(), |s| format!("{:.*}", digits, s.median))
}

fn range(s: &Option<Stats>) -> String {
    s.as_ref().map_or("-".into(), |s| {
        format!("{:.0} ({:.0}-{:.0})", s.median, s.min, s.max)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two rows of a run of `experiments/edge.toml`: one whose team stood idle 268.1 s, one
    /// whose longest idle span was 1.3 s.
    const RESULTS: &str = "id,group,method,scenario,seed,overrides,fault,robots,radio_loss,radio_range_m,duration_s,status,error,success,chain_formed_at_s,goal_sighted_at_s,messages_until_allocation_chain,messages_until_position_chain,messages_until_agreement,messages_total,bytes_sent,chain_robots,minimal_chain_robots,distance_m,chain_held_fraction,chain_at_end,killed,killed_at_s,recovered_at_s,collisions,robot_contacts,longest_stuck_s,idle_team_s
root-at-the-edge-mrbp-s1,base,mrbp,root-at-the-edge,1,,,5,0.0,,300.0,ok,,true,32.2,0.0,22,154,,557,266108,5,5,43.007166060799,1.0,true,,,,0,0,8.0,1.3
root-by-a-door-mrbp-s0,base,mrbp,root-by-a-door,0,,,5,0.0,,300.0,ok,,false,,0.0,,,,549,334459,0,5,38.21147932749825,0.0,false,,,,0,0,0.0,268.1
";

    #[test]
    fn a_team_idle_longer_than_30_s_is_listed_and_a_busy_one_is_not() {
        let rows = mrbp_sim::experiment::csv::parse("results.csv", RESULTS).unwrap();
        assert_eq!(rows.len(), 2);
        let mut md = String::new();
        idle_teams(&mut md, &rows);
        assert!(md.starts_with("## Teams that stood idle\n"), "{md}");
        assert!(
            md.contains("| root-by-a-door-mrbp-s0 | 268.1 | no |"),
            "{md}"
        );
        assert!(!md.contains("root-at-the-edge"), "{md}");
        let mut none = String::new();
        idle_teams(&mut none, &rows[..1]);
        assert_eq!(none, "");
    }
}
