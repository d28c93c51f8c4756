//! Fuzzes the ROS map reader: the input is the YAML text, a zero byte, and the image's bytes
//! (PNG or PGM). Any input must give a map or an error, never a panic or a huge allocation.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use mrbp_cos::parse_ros;

fuzz_target!(|bytes: &[u8]| {
    let split = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    let Ok(yaml) = std::str::from_utf8(&bytes[..split]) else {
        return;
    };
    let image = bytes.get(split + 1..).unwrap_or(&[]).to_vec();
    if let Ok(map) = parse_ros(Path::new("maps/fuzz.yaml"), yaml, |_| Ok(image)) {
        assert!(map.width() > 0 && map.height() > 0);
    }
});
