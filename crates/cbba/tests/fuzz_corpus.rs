//! Replays the committed corpus of the `cbba_bulletin` fuzz target (`fuzz/corpus/`) through
//! the decoder and an agent, with the target's own checks: every file named `valid-*`
//! decodes and re-encodes to itself, every `invalid-*` file is refused and leaves the agent
//! as it was.

use mrbp_cbba::{Agent, AgentConfig, Bulletin};

const TASKS: usize = 3;
const AGENTS: usize = 5;

#[test]
fn the_bulletin_corpus_decodes_or_is_refused_as_its_names_say() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/cbba_bulletin");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("the corpus is committed")
        .map(|e| e.expect("a corpus entry").path())
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{} files", files.len());
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&path).unwrap();
        // As the fuzz target: the byte after magic and version names the sender.
        let from = bytes.get(5).map_or(1, |b| u32::from(*b) % AGENTS as u32);
        let decoded = Bulletin::decode(&bytes, from, TASKS, AGENTS);
        let mut agent = Agent::new(0, AGENTS, TASKS, AgentConfig::default(), 0).unwrap();
        agent.set_scores(&[Some(0.5), Some(0.25), None]);
        let before = agent.claims().to_vec();
        let merged = agent.handle_datagram(1_000, from, &bytes);
        assert!(agent.bundle().len() <= 1, "{name}");
        if name.starts_with("valid-") {
            let b = decoded.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(
                Bulletin::decode(&b.encode(), from, TASKS, AGENTS),
                Ok(b),
                "{name}"
            );
            assert!(merged.is_ok(), "{name}");
        } else {
            assert!(decoded.is_err(), "{name} decoded");
            assert!(merged.is_err(), "{name} merged");
            assert_eq!(
                agent.claims(),
                before.as_slice(),
                "{name} changed the agent"
            );
        }
    }
}
