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

/// Steps from `l` along the rows' targets (a row's heaviest entry) until a row that advises
/// nothing (its location links to the start).
fn steps_to_start(model: &mrbp_cos::ChainOfSight, l: mrbp_cos::LocationId) -> usize {
    let psi = model.psi();
    let mut at = l.index();
    for steps in 0..model.lattice().len() {
        if psi.is_uniform_row(at) {
            return steps;
        }
        let (columns, weights) = psi.row(at);
        let best = weights
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
            .map(|(k, _)| columns[k] as usize)
            .expect("a row that advises has entries");
        at = best;
    }
    panic!("the targets from {l:?} loop");
}

#[test]
fn following_fewest_links_targets_from_the_goal_builds_a_minimal_chain() {
    use mrbp_cos::{minimal_chain, ChainOfSight, CosParams, PsiTarget};

    let params = CosParams {
        psi_target: PsiTarget::FewestLinks,
        ..CosParams::default()
    };
    let mut longer_with_geodesic = 0;
    let mut goals = 0;
    for seed in [2, 3] {
        let kind = if seed == 3 {
            FloorKind::Hall
        } else {
            FloorKind::Office
        };
        let map = generate_floor(&spec(kind, seed)).unwrap();
        let start = Point::new(16.0, 11.5);
        let (Ok(fewest), Ok(geodesic)) = (
            ChainOfSight::build(map.clone(), start, params, None),
            ChainOfSight::build(map, start, CosParams::default(), None),
        ) else {
            panic!("seed {seed}: the start is free on every generated floor");
        };
        for gx in (3..31).step_by(4) {
            for gy in (3..21).step_by(3) {
                let goal = Point::new(gx as f64 + 0.25, gy as f64 + 0.25);
                let Some(chain) = minimal_chain(&fewest, &[goal]) else {
                    continue;
                };
                let Some(&end) = chain.last() else {
                    continue;
                };
                goals += 1;
                assert_eq!(
                    steps_to_start(&fewest, end) + 1,
                    chain.len(),
                    "seed {seed}, goal {goal:?}"
                );
                longer_with_geodesic +=
                    usize::from(steps_to_start(&geodesic, end) + 1 > chain.len());
            }
        }
    }
    assert!(goals >= 20, "only {goals} goals reached");
    println!("{longer_with_geodesic} of {goals} chains are longer with geodesic targets");
}
