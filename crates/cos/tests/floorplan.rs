//! Generated floors: the same spec gives the same cells, sizes out of range are refused by
//! name, the building is closed (scan rays outside never join the inside), every office floor
//! keeps its corridor passable, and a PNG-backed ROS map reads back cell for cell.

use mrbp_cos::{
    generate_floor, load_map, save_ros_as, DistanceField, FloorKind, FloorSpec, FloorSpecError,
    FreeSpace, Point, RosImage,
};

fn spec(kind: FloorKind, seed: u64) -> FloorSpec {
    FloorSpec {
        kind,
        width_m: 30.0,
        height_m: 20.0,
        resolution: 0.05,
        clutter: true,
        seed,
    }
}

#[test]
fn the_same_spec_gives_the_same_floor_and_another_seed_another() {
    for kind in [FloorKind::Office, FloorKind::Hall] {
        let a = generate_floor(&spec(kind, 4)).unwrap();
        assert_eq!(a, generate_floor(&spec(kind, 4)).unwrap());
        assert_ne!(a, generate_floor(&spec(kind, 5)).unwrap());
    }
}

#[test]
fn sizes_and_resolutions_out_of_range_are_refused() {
    let small = FloorSpec {
        width_m: 8.0,
        ..spec(FloorKind::Office, 0)
    };
    let err = generate_floor(&small).unwrap_err();
    assert!(matches!(err, FloorSpecError::Size { width, .. } if width == 8.0));
    assert!(err.to_string().contains("8 x 20 m"), "{err}");
    let coarse = FloorSpec {
        resolution: 0.5,
        ..spec(FloorKind::Hall, 0)
    };
    assert_eq!(
        generate_floor(&coarse),
        Err(FloorSpecError::Resolution(0.5))
    );
    assert!("tower".parse::<FloorKind>().is_err());
}

#[test]
fn the_inside_is_closed_and_the_corridor_crosses_the_floor_on_every_seed() {
    for seed in 0..12 {
        let kind = if seed % 3 == 2 {
            FloorKind::Hall
        } else {
            FloorKind::Office
        };
        let map = generate_floor(&spec(kind, seed)).unwrap();
        // Every free cell, not only those a robot fits in: a scan ray one cell wide must
        // not join the inside either.
        let free = FreeSpace::inflate(&map, 0.01);
        // The building spans 1.5 to 31.5 m by 1.5 to 21.5 m; start where a corridor or the
        // hall must be: its middle row, the nearest free cell to the left of centre.
        let from = (0..200)
            .map(|k| Point::new(16.5 - 0.05 * k as f64, 0.0))
            .flat_map(|p| (0..200).map(move |j| Point::new(p.x, 11.5 + 0.05 * (j as f64 - 100.0))))
            .find_map(|p| map.cell_of(p).filter(|&c| free.is_free(c)))
            .expect("free space in the middle of the building");
        let field = DistanceField::from_cell(&free, from);
        let inside = |p: Point| p.x > 1.5 && p.x < 31.5 && p.y > 1.5 && p.y < 21.5;
        let mut reached = 0;
        for i in 0..map.len() {
            let cell = map.cell_at(i);
            if field.distance(cell).is_finite() {
                reached += 1;
                assert!(inside(map.center_of(cell)), "seed {seed}: reached outside");
            }
        }
        // Most of the building's free space is one region (furniture and sealed rooms aside).
        assert!(
            reached as f64 > 0.5 * free.free_count() as f64,
            "seed {seed}: {reached} of {} free cells reached",
            free.free_count()
        );
    }
}

#[test]
fn a_png_backed_ros_map_reads_back_cell_for_cell() {
    let map = generate_floor(&spec(FloorKind::Office, 9)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let yaml = dir.path().join("office.yaml");
    save_ros_as(&map, &yaml, RosImage::Png).unwrap();
    assert!(dir.path().join("office.png").exists());
    assert_eq!(load_map(&yaml).unwrap(), map);
}
