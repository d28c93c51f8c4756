//! Every map format against small files written in the test, and every error they can give.

use std::fs;
use std::path::Path;

use mrbp_cos::{load_bitmap, load_map, save_ros, Cell, GridMap, MapError, Point};

/// A 3 x 2 P5 image: top row black, white, grey(205); bottom row white, white, black.
fn pgm(dir: &Path, name: &str) {
    let mut bytes = b"P5\n3 2\n255\n".to_vec();
    bytes.extend_from_slice(&[0, 254, 205, 254, 254, 0]);
    fs::write(dir.join(name), bytes).unwrap();
}

fn yaml(dir: &Path, body: &str) -> std::path::PathBuf {
    let p = dir.join("m.yaml");
    fs::write(&p, body).unwrap();
    p
}

const GOOD: &str = "image: m.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

#[test]
fn ros_trinary_flips_rows_and_counts_unknown_as_occupied() {
    let dir = tempfile::tempdir().unwrap();
    pgm(dir.path(), "m.pgm");
    let map = load_map(&yaml(dir.path(), GOOD)).unwrap();
    assert_eq!((map.width(), map.height(), map.resolution()), (3, 2, 0.5));
    assert_eq!(map.origin(), Point::new(1.0, -2.0));
    // Bottom row (image row 1): free, free, occupied.
    assert!(!map.is_occupied(Cell::new(0, 0)) && map.is_occupied(Cell::new(2, 0)));
    // Top row: occupied, free, unknown -> occupied.
    assert!(map.is_occupied(Cell::new(0, 1)) && !map.is_occupied(Cell::new(1, 1)));
    assert!(map.is_occupied(Cell::new(2, 1)));
}

#[test]
fn ros_negate_inverts_and_png_images_load_too() {
    let dir = tempfile::tempdir().unwrap();
    let img = image::GrayImage::from_raw(2, 1, vec![0, 255]).unwrap();
    img.save(dir.path().join("m.png")).unwrap();
    let body = GOOD
        .replace("m.pgm", "m.png")
        .replace("negate: 0", "negate: 1");
    let map = load_map(&yaml(dir.path(), &body)).unwrap();
    assert!(!map.is_occupied(Cell::new(0, 0)) && map.is_occupied(Cell::new(1, 0)));
}

#[test]
fn ros_errors_name_the_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    pgm(dir.path(), "m.pgm");
    let cases = [
        (GOOD.replace("0.0]", "0.5]"), "origin"),
        (GOOD.replace("[1.0, -2.0, 0.0]", "[1.0, -2.0]"), "origin"),
        (GOOD.replace("0.65", "1.5"), "occupied_thresh"),
        (GOOD.replace("0.196", "-0.1"), "free_thresh"),
        (GOOD.replace("0.196", "0.9"), "free_thresh"),
        (GOOD.replace("0.5\n", "0\n"), "resolution"),
        (GOOD.to_string() + "mode: fancy\n", "mode"),
        (GOOD.replace("negate: 0", "negate: 3"), "negate"),
    ];
    for (body, want) in cases {
        match load_map(&yaml(dir.path(), &body)) {
            Err(MapError::Field { field, path, .. }) => {
                assert_eq!(field, want);
                assert!(path.ends_with("m.yaml"));
            }
            other => panic!("{want}: {other:?}"),
        }
    }
    let missing = GOOD.replace("resolution: 0.5\n", "");
    let err = load_map(&yaml(dir.path(), &missing)).unwrap_err();
    assert!(matches!(err, MapError::Yaml { .. }) && err.to_string().contains("resolution"));
}

#[test]
fn a_missing_or_truncated_image_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let err = load_map(&yaml(dir.path(), GOOD)).unwrap_err();
    assert!(
        matches!(err, MapError::Io { ref path, .. } if path.ends_with("m.pgm")),
        "{err}"
    );
    fs::write(dir.path().join("m.pgm"), b"P5\n3 2\n255\n\x00\x01").unwrap();
    let err = load_map(&yaml(dir.path(), GOOD)).unwrap_err();
    assert!(
        matches!(err, MapError::Image { ref path, .. } if path.ends_with("m.pgm")),
        "{err}"
    );
}

#[test]
fn saved_maps_load_back_equal() {
    let dir = tempfile::tempdir().unwrap();
    let cells: Vec<bool> = (0..35).map(|i| i % 3 == 0).collect();
    let map = GridMap::new(7, 5, 0.05, Point::new(-1.25, 3.0), cells).unwrap();
    let path = dir.path().join("saved.yaml");
    save_ros(&map, &path).unwrap();
    assert_eq!(load_map(&path).unwrap(), map);
}

#[test]
fn bitmaps_take_a_resolution_and_dark_is_occupied() {
    let dir = tempfile::tempdir().unwrap();
    pgm(dir.path(), "b.pgm");
    let path = dir.path().join("b.pgm");
    assert!(matches!(
        load_map(&path),
        Err(MapError::BitmapNeedsResolution { .. })
    ));
    let map = load_bitmap(&path, 0.1, Point::default()).unwrap();
    assert!(map.is_occupied(Cell::new(0, 1)) && !map.is_occupied(Cell::new(2, 1)));
    assert!(map.is_occupied(Cell::new(2, 0)));
    fs::write(&path, b"P5\n3 2\n255\n\x00").unwrap();
    assert!(matches!(
        load_bitmap(&path, 0.1, Point::default()),
        Err(MapError::Image { .. })
    ));
}

#[test]
fn movingai_maps_put_the_first_line_on_top() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.map");
    fs::write(&path, "type octile\nheight 2\nwidth 3\nmap\n.@G\nTOS\n").unwrap();
    let map = load_map(&path).unwrap();
    assert_eq!((map.width(), map.height()), (3, 2));
    assert!(!map.is_occupied(Cell::new(0, 1)) && map.is_occupied(Cell::new(1, 1)));
    assert!(!map.is_occupied(Cell::new(2, 1)));
    assert!((0..3).all(|x| map.is_occupied(Cell::new(x, 0))));
}

#[test]
fn movingai_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.map");
    let cases = [
        ("type grid\nheight 1\nwidth 1\nmap\n.\n", 1),
        ("type octile\nheight x\nwidth 1\nmap\n.\n", 2),
        ("type octile\nheight 1\nwidth 2\nmap\n.\n", 5),
        ("type octile\nheight 3\nwidth 1\nmap\n.\n", 5),
        ("type octile\nheight 1\nwidth 1\n", 0),
        ("type octile\nwidth 1\nheight 1\nmap\n.\n", 2),
    ];
    for (text, want) in cases {
        fs::write(&path, text).unwrap();
        match load_map(&path) {
            Err(MapError::Line { line, .. }) => assert_eq!(line, want, "{text:?}"),
            other => panic!("{text:?}: {other:?}"),
        }
    }
}

#[test]
fn unknown_extensions_are_refused() {
    let err = load_map(Path::new("x.txt")).unwrap_err();
    assert!(matches!(err, MapError::UnknownFormat { .. }));
}

#[test]
fn an_image_that_claims_gigapixels_is_refused_before_it_is_allocated() {
    // A PNG header claiming 100000 x 100000 pixels, and nothing after it.
    let mut png = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut chunk = b"IHDR".to_vec();
    chunk.extend_from_slice(&100_000u32.to_be_bytes());
    chunk.extend_from_slice(&100_000u32.to_be_bytes());
    chunk.extend_from_slice(&[8, 0, 0, 0, 0]);
    png.extend_from_slice(&13u32.to_be_bytes());
    png.extend_from_slice(&chunk);
    png.extend_from_slice(&crc32(&chunk).to_be_bytes());
    let yaml = "image: big.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let err = mrbp_cos::parse_ros(std::path::Path::new("maps/big.yaml"), yaml, |_| Ok(png))
        .unwrap_err()
        .to_string();
    assert!(err.contains("big.png") && err.contains("limit"), "{err}");
}

/// The PNG chunk checksum (CRC-32, polynomial 0xEDB88320).
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}
