//! Replays the committed corpora of the map fuzz targets (`fuzz/corpus/ros_map`,
//! `fuzz/corpus/movingai`) through the same readers: nothing panics, and every file named
//! `valid-*` reads as a map.

use std::path::{Path, PathBuf};

use mrbp_cos::{parse_movingai, parse_ros, Point};

fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let path = e.expect("a directory entry").path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&path).expect("a corpus file"))
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} is empty", dir.display());
    files
}

#[test]
fn the_ros_map_corpus_reads_or_errs_and_its_valid_files_read() {
    for (name, bytes) in corpus("ros_map") {
        let split = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
        let Ok(yaml) = std::str::from_utf8(&bytes[..split]) else {
            assert!(!name.starts_with("valid"), "{name} is not UTF-8");
            continue;
        };
        let image = bytes.get(split + 1..).unwrap_or(&[]).to_vec();
        let read = parse_ros(Path::new("maps/fuzz.yaml"), yaml, |_| Ok(image));
        if name.starts_with("valid") {
            let map = read.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(map.width() > 0);
        }
    }
}

#[test]
fn the_movingai_corpus_reads_or_errs_and_its_valid_files_read() {
    for (name, bytes) in corpus("movingai") {
        let text = String::from_utf8_lossy(&bytes);
        let read = parse_movingai(Path::new("fuzz.map"), &text, 0.05, Point::default());
        if name.starts_with("valid") {
            let map = read.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(map.width() > 0);
        }
    }
}
