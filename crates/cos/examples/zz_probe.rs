//! scratch
use mrbp_cos::*;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(2)
        .map(|s| s.parse().unwrap())
        .collect();
    let map = load_map(std::path::Path::new(&std::env::args().nth(1).unwrap())).unwrap();
    let pts: Vec<Point> = a.chunks(2).map(|c| Point::new(c[0], c[1])).collect();
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            if sees(&map, pts[i], pts[j], 8.0) {
                println!("{i}-{j} sees (d {:.2})", pts[i].distance(pts[j]));
            }
        }
    }
}
