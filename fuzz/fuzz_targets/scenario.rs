//! Fuzzes the scenario file: any text must give a checked scenario on a fixed 10 x 10 m room
//! or an error naming the file, never a panic; a scenario it accepts puts every robot inside
//! the room.
#![no_main]

use std::path::PathBuf;

use libfuzzer_sys::fuzz_target;
use mrbp_cos::{GridMap, Point};
use mrbp_sim::{ScenarioFile, ScenarioSource};

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    let Ok(file) = toml::from_str::<ScenarioFile>(text) else {
        return;
    };
    // Bounded teams: a file may ask for a billion robots, which the check refuses only
    // after drawing them.
    if file.team.robots > 64 {
        return;
    }
    let cells = (0..200 * 200)
        .map(|i| {
            let (x, y) = (i % 200, i / 200);
            x == 0 || y == 0 || x == 199 || y == 199
        })
        .collect();
    let map = GridMap::new(200, 200, 0.05, Point::default(), cells).expect("a room");
    let source = ScenarioSource {
        path: PathBuf::from("fuzz.toml"),
        file: file.clone(),
        map,
    };
    if let Ok(s) = source.resolve(file) {
        for p in &s.poses {
            assert!(s.map.is_free_point(p.position()), "{p:?}");
        }
        let _ = s.to_toml();
    }
});
