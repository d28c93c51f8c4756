//! Named random streams derived from a run's seed.
//!
//! Every random choice during a run draws from its own stream (robot `i`'s node, the radio),
//! so that adding a robot or a draw in one place leaves the others unchanged. (The random
//! poses of a scenario are drawn before the run, from the scenario's seed itself.)

/// The seed of stream `stream` (a fixed name) for item `index` of a run with seed `seed`:
/// a SplitMix64 mix, so nearby seeds give unrelated streams.
pub fn derive_seed(seed: u64, stream: &str, index: u64) -> u64 {
    let mut h = seed ^ 0x9E37_79B9_7F4A_7C15;
    for b in stream.bytes().chain(index.to_le_bytes()) {
        h = splitmix(h ^ b as u64);
    }
    h
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_by_name_index_and_seed() {
        let a = derive_seed(7, "node", 0);
        assert_ne!(a, derive_seed(7, "node", 1));
        assert_ne!(a, derive_seed(7, "radio", 0));
        assert_ne!(a, derive_seed(8, "node", 0));
        assert_eq!(a, derive_seed(7, "node", 0));
    }
}
