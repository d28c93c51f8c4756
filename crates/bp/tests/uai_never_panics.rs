//! The UAI reader on hostile input: random bytes and mutations of a valid file give an
//! error (naming a line inside the file) or a model, never a panic.

use mrbp_bp::parse_uai;
use proptest::prelude::*;

const VALID: &str = "MARKOV\n3\n2 2 3\n3\n1 0\n2 0 1\n2 1 2\n\n2\n 0.436 0.564\n\n4\n 0.128 0.872\n 0.920 0.080\n\n6\n 0.210 0.333 0.457\n 0.811 0.000 0.189\n";

fn check(text: &str) -> Result<(), TestCaseError> {
    if let Err(err) = parse_uai(text) {
        let lines = text.lines().count().max(1);
        prop_assert!(
            err.line >= 1 && err.line <= lines,
            "line {} of {}",
            err.line,
            lines
        );
    }
    Ok(())
}

proptest! {
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn random_tokens_never_panic(tokens in proptest::collection::vec(
        prop_oneof![
            Just("MARKOV".to_owned()),
            (0u64..5).prop_map(|n| n.to_string()),
            any::<u64>().prop_map(|n| n.to_string()),
            any::<f64>().prop_map(|x| x.to_string()),
            Just("\n".to_owned()),
        ], 0..40)) {
        check(&tokens.join(" "))?;
    }

    /// Replacing, deleting or inserting bytes of a valid file.
    #[test]
    fn mutated_valid_files_never_panic(
        edits in proptest::collection::vec((0usize..200, any::<u8>(), 0u8..3), 1..6),
    ) {
        let mut bytes = VALID.as_bytes().to_vec();
        for (at, byte, op) in edits {
            let at = at % (bytes.len() + 1);
            match op {
                0 if at < bytes.len() => bytes[at] = byte,
                1 if at < bytes.len() => {
                    bytes.remove(at);
                }
                _ => bytes.insert(at, byte),
            }
        }
        check(&String::from_utf8_lossy(&bytes))?;
    }
}

/// Regression: the reader must not trust a count and allocate it up front.
#[test]
fn huge_counts_fail_fast() {
    for text in [
        "MARKOV 1 2 18446744073709551615",
        "MARKOV 1 2 1 1 0 18446744073709551615",
        "MARKOV 2 1048576 1048576 1 2 0 1 1099511627776",
    ] {
        assert!(parse_uai(text).is_err(), "{text}");
    }
}
