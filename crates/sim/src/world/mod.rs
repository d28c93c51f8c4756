//! The physical world: bodies that drive and collide, and their sensors.
