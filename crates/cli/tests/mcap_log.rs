//! `mrbp sim --mcap` writes `run.mcap`, read back here with the `mcap` crate: every channel
//! has its schema, each topic has the messages the run folder's files say it should, and
//! log times never go back.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

#[test]
fn run_mcap_has_a_schema_on_every_channel_the_expected_messages_and_ordered_times() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = tempfile::tempdir().expect("temp dir");
    let status = Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .arg("sim")
        .arg(root.join("scenarios/paper-1.toml"))
        .args(["--duration", "30", "--no-render", "--mcap", "--out"])
        .arg(out.path())
        .env(
            "MRBP_CACHE_DIR",
            Path::new(env!("CARGO_TARGET_TMPDIR")).join("psi-cache"),
        )
        .status()
        .expect("mrbp runs");
    assert!(status.code().is_some(), "mrbp sim ran to its end");
    let bytes = std::fs::read(out.path().join("run.mcap")).expect("run.mcap");
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last = 0u64;
    for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let message = message.expect("a whole message");
        let channel = &message.channel;
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert!(schema.name.starts_with("foxglove."), "{}", schema.name);
        assert_eq!(channel.message_encoding, "json");
        let value: serde_json::Value =
            serde_json::from_slice(&message.data).expect("every message is JSON");
        if channel.topic.ends_with("/belief") {
            assert_eq!(value["fields"][0]["name"], "belief");
            assert_eq!(value["fields"][1]["name"], "evidence");
            let cells =
                value["column_count"].as_u64().unwrap() * value["cell_stride"].as_u64().unwrap();
            assert_eq!(value["row_stride"].as_u64().unwrap(), cells);
            let bytes = value["data"].as_str().unwrap().len() / 4 * 3;
            assert!(bytes as u64 >= cells, "the grid holds at least a row");
        }
        assert!(
            message.log_time >= last,
            "time went back at {}",
            channel.topic
        );
        last = message.log_time;
        *counts.entry(channel.topic.clone()).or_default() += 1;
    }
    let text = |name: &str| std::fs::read_to_string(out.path().join(name)).expect(name);
    let events = text("events.jsonl");
    let poses = text("poses.csv");
    let samples: std::collections::BTreeSet<&str> = poses
        .lines()
        .skip(1)
        .filter_map(|l| l.split(',').next())
        .collect();
    let allocations = events
        .lines()
        .filter(|l| l.contains("\"allocation\""))
        .count();
    assert_eq!(counts.get("/map"), Some(&1));
    assert_eq!(counts.get("/robots"), Some(&samples.len()));
    assert_eq!(counts.get("/events"), Some(&events.lines().count()));
    assert_eq!(
        counts.get("/allocations").copied().unwrap_or(0),
        allocations
    );
    assert!(allocations > 0, "the robots allocated nothing in 30 s");
    // Each robot's beliefs, one grid per sample of beliefs.jsonl, written with --mcap.
    let beliefs = text("beliefs.jsonl");
    for robot in 0..5 {
        let samples = beliefs
            .lines()
            .filter(|l| l.contains(&format!("\"robot\":{robot},")))
            .count();
        assert_eq!(samples, 30, "robot {robot}: one sample a second");
        assert_eq!(
            counts.get(&format!("/robot_{robot}/belief")),
            Some(&samples)
        );
    }
}
