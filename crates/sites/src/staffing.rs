//! Whether the robots' positions staff every site: what success means for this problem.

use mrbp_cos::Point;

use crate::Site;

/// A robot within this many metres of a site counts among its staff.
pub const STAFF_RADIUS_M: f64 = 1.5;

/// For each site, the robots (indices into `positions`) that staff it: those within
/// [`STAFF_RADIUS_M`], each counted at the nearest site it is near, the nearest robots first.
/// A robot beyond what a site needs is not counted there.
pub fn staff(sites: &[Site], positions: &[Point]) -> Vec<Vec<usize>> {
    let mut near: Vec<Vec<(f64, usize)>> = vec![Vec::new(); sites.len()];
    for (r, &p) in positions.iter().enumerate() {
        let nearest = (sites.iter().enumerate())
            .map(|(s, site)| (site.point().distance(p), s))
            .filter(|&(d, _)| d <= STAFF_RADIUS_M)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((d, s)) = nearest {
            near[s].push((d, r));
        }
    }
    near.into_iter()
        .zip(sites)
        .map(|(mut robots, site)| {
            robots.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            robots
                .into_iter()
                .take(site.robots as usize)
                .map(|(_, r)| r)
                .collect()
        })
        .collect()
}

/// Whether every site has as many robots as it needs.
pub fn every_site_staffed(sites: &[Site], positions: &[Point]) -> bool {
    staff(sites, positions)
        .iter()
        .zip(sites)
        .all(|(robots, site)| robots.len() == site.robots as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_site_counts_the_robots_near_it_up_to_its_need() {
        let sites = [
            Site {
                at: [0.0, 0.0],
                robots: 2,
            },
            Site {
                at: [10.0, 0.0],
                robots: 1,
            },
        ];
        let at = |x: f64| Point::new(x, 0.0);
        // Two at the first site, one far from both.
        assert!(!every_site_staffed(&sites, &[at(0.5), at(-0.5), at(5.0)]));
        // Three at the first (one too many), one at the second.
        let positions = [at(0.5), at(-0.5), at(1.0), at(10.2)];
        assert_eq!(staff(&sites, &positions), vec![vec![0, 1], vec![3]]);
        assert!(every_site_staffed(&sites, &positions));
        // A robot beyond the radius of every site staffs nothing.
        assert_eq!(staff(&sites, &[at(1.6)]), vec![vec![], vec![]]);
    }
}
