//! Routes kept after use: a least-recently-used cache of distance fields, keyed by target and
//! bounded by the bytes of its fields.
//!
//! A team re-allocates often and comes back to the same few targets, and a route is one
//! full-map Dijkstra: planning a target once and keeping its field saves most of the planning.
//! A route some robot still follows is always kept (its field is in memory anyway) and does
//! not count against the budget; the idle ones are evicted least recently used first.
//! Recency is a logical clock ticked on every lookup, so eviction order depends only on the
//! sequence of lookups and routes followed: a seed reproduces it.

use super::{NavSpace, Route};
use mrbp_cos::Point;
use std::collections::BTreeMap;

/// The routes robots follow, and recently used idle ones up to `budget_bytes` of distance
/// fields (the one just planned is kept however large).
#[derive(Debug, Clone)]
pub struct RouteCache {
    budget_bytes: usize,
    used_bytes: usize,
    clock: u64,
    /// Route and the clock of its last lookup, by the target's coordinate bits.
    entries: BTreeMap<(u64, u64), (Route, u64)>,
    plans: u64,
}

impl RouteCache {
    /// An empty cache holding at most `budget_bytes` of fields.
    pub fn new(budget_bytes: usize) -> Self {
        Self {
            budget_bytes,
            used_bytes: 0,
            clock: 0,
            entries: BTreeMap::new(),
            plans: 0,
        }
    }

    /// The route to `target`, planned over `space` unless cached; `None` when the target is
    /// off the map. A new route evicts the least recently used ones until the budget holds.
    /// A cache serves one space: its routes are keyed by target alone.
    pub fn route(&mut self, space: &NavSpace, target: Point) -> Option<Route> {
        self.get_or_plan(space, target, None)
    }

    /// The route to `target` for a robot at `from`: the cached one if it covers `from`
    /// ([`Route::covers`]), else one planned from there ([`NavSpace::plan_from`]), which
    /// takes the old one's place. `None` when the target is off the map.
    pub fn route_from(&mut self, space: &NavSpace, target: Point, from: Point) -> Option<Route> {
        self.get_or_plan(space, target, Some(from))
    }

    /// The cached route to `target` if it serves a robot at `from` (any cached one without
    /// `from`), else a new plan in its place, from `from` when given.
    fn get_or_plan(
        &mut self,
        space: &NavSpace,
        target: Point,
        from: Option<Point>,
    ) -> Option<Route> {
        self.clock += 1;
        let key = (target.x.to_bits(), target.y.to_bits());
        if let Some((route, used)) = self.entries.get_mut(&key) {
            if from.is_none_or(|p| route.covers(space.free(), p)) {
                *used = self.clock;
                return Some(route.clone());
            }
        }
        if let Some((old, _)) = self.entries.remove(&key) {
            self.used_bytes -= field_bytes(&old);
        }
        let route = match from {
            Some(p) => space.plan_from(target, p),
            None => space.plan(target),
        }?;
        self.plans += 1;
        let bytes = field_bytes(&route);
        while self.idle_bytes() + bytes > self.budget_bytes && self.evict_oldest_idle() {}
        self.used_bytes += bytes;
        self.entries.insert(key, (route.clone(), self.clock));
        Some(route)
    }

    /// Routes held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no route is held.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Bytes of distance fields held, followed or idle.
    pub fn used_bytes(&self) -> usize {
        self.used_bytes
    }

    /// Routes planned so far (lookups the cache could not answer).
    pub fn plans(&self) -> u64 {
        self.plans
    }

    /// Bytes of the fields no robot follows (only the cache holds them).
    fn idle_bytes(&self) -> usize {
        self.entries
            .values()
            .filter(|(r, _)| is_idle(r))
            .map(|(r, _)| field_bytes(r))
            .sum()
    }

    /// Drop the least recently used idle route; false when there is none.
    fn evict_oldest_idle(&mut self) -> bool {
        // Clocks are unique, so the oldest entry is unique: no tie for the map order to break.
        let Some(key) = self
            .entries
            .iter()
            .filter(|(_, (r, _))| is_idle(r))
            .min_by_key(|(_, (_, used))| *used)
            .map(|(k, _)| *k)
        else {
            return false;
        };
        if let Some((route, _)) = self.entries.remove(&key) {
            self.used_bytes -= field_bytes(&route);
        }
        true
    }
}

/// Whether only the cache holds this route's field.
fn is_idle(route: &Route) -> bool {
    std::sync::Arc::strong_count(route.field()) == 1
}

/// Heap bytes of a route's distance field.
fn field_bytes(route: &Route) -> usize {
    std::mem::size_of_val(route.field().as_slice())
}

#[cfg(test)]
mod tests {
    use super::*;
    use mrbp_cos::{FreeSpace, GridMap};
    use std::sync::Arc;

    fn open_free() -> NavSpace {
        let map = GridMap::new(20, 10, 0.1, Point::new(0.0, 0.0), vec![false; 200]).unwrap();
        NavSpace::new(Arc::new(FreeSpace::inflate(&map, 0.0)), None)
    }

    #[test]
    fn a_target_planned_once_is_not_planned_again() {
        let free = open_free();
        let mut cache = RouteCache::new(1 << 20);
        let a = cache.route(&free, Point::new(0.5, 0.5)).unwrap();
        let b = cache.route(&free, Point::new(0.5, 0.5)).unwrap();
        assert!(std::sync::Arc::ptr_eq(a.field(), b.field()));
        assert_eq!(cache.plans(), 1);
        assert_eq!(cache.used_bytes(), 200 * 4);
        assert!(cache.route(&free, Point::new(-1.0, 0.5)).is_none());
    }

    #[test]
    fn the_least_recently_used_route_is_evicted_first() {
        let free = open_free();
        // Room for two fields of 200 cells.
        let mut cache = RouteCache::new(2 * 200 * 4);
        let (a, b, c) = (
            Point::new(0.5, 0.5),
            Point::new(1.5, 0.5),
            Point::new(0.5, 0.7),
        );
        cache.route(&free, a);
        cache.route(&free, b);
        cache.route(&free, a); // b is now the oldest
        cache.route(&free, c);
        assert_eq!(cache.len(), 2);
        assert_eq!(cache.plans(), 3);
        cache.route(&free, a);
        assert_eq!(cache.plans(), 3, "a was kept");
        cache.route(&free, b);
        assert_eq!(cache.plans(), 4, "b was evicted");
        assert!(cache.used_bytes() <= 2 * 200 * 4);
    }

    /// Regression: with more targets in use than the budget holds, every lookup evicted a
    /// route robots were following, and the next robot sent there planned it again.
    #[test]
    fn routes_robots_follow_are_never_evicted() {
        let free = open_free();
        let mut cache = RouteCache::new(200 * 4);
        let targets: Vec<Point> = (0..5)
            .map(|k| Point::new(0.15 + 0.3 * k as f64, 0.5))
            .collect();
        let followed: Vec<Route> = targets
            .iter()
            .map(|&t| cache.route(&free, t).unwrap())
            .collect();
        for &t in &targets {
            cache.route(&free, t);
        }
        assert_eq!(cache.plans(), 5);
        drop(followed);
        cache.route(&free, Point::new(0.5, 0.7));
        assert_eq!(cache.len(), 1, "idle routes over the budget are evicted");
    }

    #[test]
    fn a_field_larger_than_the_budget_is_still_returned() {
        let free = open_free();
        let mut cache = RouteCache::new(10);
        assert!(cache.route(&free, Point::new(0.5, 0.5)).is_some());
        assert!(cache.route(&free, Point::new(1.5, 0.5)).is_some());
        assert_eq!(cache.len(), 1);
    }

    #[test]
    fn a_route_from_a_robot_is_searched_short_and_planned_again_for_one_beyond_it() {
        // 60 m x 2 m of open corridor, 0.1 m cells.
        let map = GridMap::new(600, 20, 0.1, Point::new(0.0, 0.0), vec![false; 12000]).unwrap();
        let space = NavSpace::new(Arc::new(FreeSpace::inflate(&map, 0.0)), None);
        let mut cache = RouteCache::new(1 << 24);
        let target = Point::new(1.0, 1.0);
        let near = cache
            .route_from(&space, target, Point::new(5.0, 1.0))
            .unwrap();
        assert!(near.covers(space.free(), Point::new(5.0, 1.0)));
        // 4 m away, searched to 4 * 1.5 + 10 = 16 m: not 50 m down the corridor.
        assert!(!near.covers(space.free(), Point::new(50.0, 1.0)));
        assert!(near.field().as_slice().len() < 12000 / 2);
        let again = cache
            .route_from(&space, target, Point::new(5.5, 1.0))
            .unwrap();
        assert!(std::sync::Arc::ptr_eq(near.field(), again.field()));
        assert_eq!(cache.plans(), 1);
        let far = cache
            .route_from(&space, target, Point::new(50.0, 1.0))
            .unwrap();
        assert!(far.covers(space.free(), Point::new(50.0, 1.0)));
        assert_eq!(cache.plans(), 2);
        assert_eq!(cache.len(), 1, "the new plan took the old one's place");
        let d = far.distance_at(space.free(), Point::new(5.0, 1.0));
        assert_eq!(d, near.distance_at(space.free(), Point::new(5.0, 1.0)));
    }
}
