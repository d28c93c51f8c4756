//! Writes the shipped floor to `maps/` and prints minimal-chain sizes for candidate goals.
//!
//! Run from the repository root: `cargo run --release -p mrbp-cos --example floor_chains`.

use std::path::Path;

use mrbp_cos::{floor, minimal_chain, save_ros, ChainOfSight, CosParams, Point};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let map = floor();
    std::fs::create_dir_all("maps")?;
    save_ros(&map, Path::new("maps/floor.yaml"))?;
    let start = Point::new(2.0, 10.0);
    let model = ChainOfSight::build(map, start, CosParams::default(), None)?;
    println!(
        "locations: {}, psi nonzeros: {}",
        model.lattice().len(),
        model.psi().nonzeros()
    );
    let goals = [
        (4.0, 15.0),
        (2.0, 18.0),
        (6.0, 18.5),
        (10.0, 5.0),
        (13.0, 15.0),
        (14.0, 18.5),
        (20.0, 18.5),
        (16.5, 5.0),
        (13.0, 2.0),
        (21.0, 2.0),
        (26.0, 16.0),
        (29.0, 4.0),
        (25.0, 2.0),
        (35.0, 18.5),
        (38.5, 2.0),
        (38.5, 10.0),
        (35.0, 10.0),
        (3.0, 2.0),
        (9.0, 2.0),
        (19.0, 18.5),
        (28.5, 18.5),
        (29.5, 1.0),
    ];
    for (x, y) in goals {
        let g = Point::new(x, y);
        let chain = minimal_chain(&model, &[g]);
        let text = chain.map(|c| {
            let pts: Vec<String> = c
                .iter()
                .map(|&id| {
                    let p = model.lattice().point(id);
                    format!("({:.2}, {:.2})", p.x, p.y)
                })
                .collect();
            format!("{} robots: {}", c.len(), pts.join(" "))
        });
        println!(
            "goal ({x}, {y}): {}",
            text.unwrap_or_else(|| "no chain".into())
        );
    }
    Ok(())
}
