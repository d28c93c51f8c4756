//! What a robot of the task-site problem perceives: how far it is from every site.

/// A robot's observation: the geodesic metres from where it stands to every site
/// (`f32::INFINITY`: it cannot reach that site).
#[derive(Debug, Clone, PartialEq)]
pub struct SiteObservation {
    distance_m: Vec<f32>,
}

impl SiteObservation {
    /// An observation from the distances to every site, in the sites' order.
    pub fn new(distance_m: Vec<f32>) -> Self {
        Self { distance_m }
    }

    /// Geodesic metres to every site.
    pub fn distance_m(&self) -> &[f32] {
        &self.distance_m
    }
}
