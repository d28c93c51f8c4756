//! Navigation: the wavefront planner and VFH+ local obstacle avoidance.
