//! Fuzzes the MovingAI map reader: any text must give a map or an error naming the line,
//! never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use mrbp_cos::{parse_movingai, Point};

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    if let Ok(map) = parse_movingai(Path::new("fuzz.map"), text, 0.05, Point::default()) {
        assert!(map.width() > 0 && map.height() > 0);
    }
});
