//! Replays the committed corpus of the scenario fuzz target (`fuzz/corpus/scenario`) on the
//! target's own 10 x 10 m room: nothing panics, and every file named `valid-*` resolves.

use std::path::{Path, PathBuf};

use mrbp_cos::{GridMap, Point};
use mrbp_sim::{ScenarioFile, ScenarioSource};

fn room() -> GridMap {
    let cells = (0..200 * 200)
        .map(|i| {
            let (x, y) = (i % 200, i / 200);
            x == 0 || y == 0 || x == 199 || y == 199
        })
        .collect();
    GridMap::new(200, 200, 0.05, Point::default(), cells).unwrap()
}

#[test]
fn the_scenario_corpus_resolves_or_errs_and_its_valid_files_resolve() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/scenario");
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    assert!(!entries.is_empty());
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
        let parsed = toml::from_str::<ScenarioFile>(&text);
        let resolved = parsed.ok().filter(|f| f.team.robots <= 64).map(|file| {
            let source = ScenarioSource {
                path: PathBuf::from("fuzz.toml"),
                file: file.clone(),
                map: room(),
            };
            source.resolve(file)
        });
        if name.starts_with("valid") {
            let s = resolved
                .unwrap_or_else(|| panic!("{name} does not parse"))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(s.poses.iter().all(|p| s.map.is_free_point(p.position())));
        }
    }
}
