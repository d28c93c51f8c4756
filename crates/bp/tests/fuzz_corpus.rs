//! Replays the committed corpus of the UAI fuzz target (`fuzz/corpus/uai`) as the target does:
//! every file reads as a model (the corpus holds valid models only), and loopy BP on it gives
//! marginals that are distributions over each variable's states.

use std::path::{Path, PathBuf};

use mrbp_bp::{loopy_bp, parse_uai, LoopyOptions};

#[test]
fn the_uai_corpus_reads_and_its_models_give_distributions() {
    let dir: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/uai");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} is empty", dir.display());
    let options = LoopyOptions {
        max_iterations: 50,
        ..LoopyOptions::default()
    };
    for path in files {
        let text = std::fs::read_to_string(&path).expect("a corpus file");
        let mrf = parse_uai(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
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
    }
}
