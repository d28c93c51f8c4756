//! Replays the committed corpus of the UAI fuzz target (`fuzz/corpus/uai`) as the target does:
//! any file gives a model or an error, never a panic, and a small model it accepts runs loopy
//! BP to marginals that are distributions over its states. Every `.uai` file of the corpus is
//! a valid model (copies of `models/`) and must read as one.

use std::path::{Path, PathBuf};

use mrbp_bp::{loopy_bp, parse_uai, LoopyOptions};

#[test]
fn the_uai_corpus_reads_or_errs_and_its_small_models_give_distributions() {
    let dir: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/uai");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    files.sort();
    let options = LoopyOptions {
        max_iterations: 50,
        ..LoopyOptions::default()
    };
    let mut models = 0;
    for path in files {
        let bytes = std::fs::read(&path).expect("a corpus file");
        let must_read = path.extension().is_some_and(|e| e == "uai");
        let Ok(text) = std::str::from_utf8(&bytes) else {
            assert!(!must_read, "{} is not UTF-8", path.display());
            continue;
        };
        let mrf = match parse_uai(text) {
            Ok(mrf) => mrf,
            Err(e) => {
                assert!(!must_read, "{}: {e}", path.display());
                continue;
            }
        };
        // The target's bounds: it is after the reader, not after big inference.
        let states: usize = mrf.cardinalities().iter().sum();
        if mrf.variables() > 16 || mrf.edges().len() > 32 || states > 4096 {
            continue;
        }
        let outcome = loopy_bp(&mrf, &options).expect("the default options are valid");
        assert_eq!(
            outcome.marginals.len(),
            mrf.variables(),
            "{}",
            path.display()
        );
        for m in &outcome.marginals {
            let sum: f64 = m.as_slice().iter().map(|&p| f64::from(p)).sum();
            assert!(
                (sum - 1.0).abs() < 1e-3,
                "{}: a marginal sums to {sum}",
                path.display()
            );
            assert!(m.as_slice().iter().all(|p| p.is_finite() && *p >= 0.0));
        }
        models += 1;
    }
    assert!(models > 0, "{}: no model ran", dir.display());
}
