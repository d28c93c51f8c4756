//! `mrbp infer` end to end: the shipped models, a malformed file, the output file.

use std::path::PathBuf;
use std::process::{Command, Output};

use mrbp_bp::{exact_marginals, parse_mar, parse_uai, EXACT_STATE_LIMIT};

fn model(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name)
}

fn infer(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mrbp"))
        .arg("infer")
        .args(args)
        .output()
        .expect("the mrbp binary runs")
}

#[test]
fn the_shipped_grid_converges_and_prints_one_marginal_per_variable() {
    let out = infer(&[model("grid-3x3.uai").as_os_str()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let marginals = parse_mar(&String::from_utf8_lossy(&out.stdout)).unwrap();
    assert_eq!(marginals.len(), 9);
    for m in &marginals {
        assert_eq!(m.len(), 2);
        assert!((m.iter().sum::<f64>() - 1.0).abs() < 1e-5);
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("converged: true"), "{stderr}");
    assert!(stderr.contains("iterations: "), "{stderr}");
}

#[test]
fn tree_marginals_match_enumeration_under_both_schedules() {
    let path = model("tree.uai");
    let exact = exact_marginals(
        &parse_uai(&std::fs::read_to_string(&path).unwrap()).unwrap(),
        EXACT_STATE_LIMIT,
    )
    .unwrap();
    for schedule in ["flood", "residual"] {
        let out = infer(&[path.as_os_str(), "--schedule".as_ref(), schedule.as_ref()]);
        assert!(out.status.success(), "{schedule}");
        let marginals = parse_mar(&String::from_utf8_lossy(&out.stdout)).unwrap();
        assert_eq!(marginals.len(), exact.len());
        for (m, e) in marginals.iter().zip(&exact) {
            assert_eq!(m.len(), e.len());
            for (&p, &q) in m.iter().zip(e.as_slice()) {
                assert!((p - q as f64).abs() < 1e-5, "{schedule}: {p} vs {q}");
            }
        }
    }
}

#[test]
fn a_malformed_file_exits_2_naming_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.uai");
    std::fs::write(&path, "MARKOV\n2\n2 2\n1\n2 0 1\n4\n1 2 x 4\n").unwrap();
    let out = infer(&[path.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("bad.uai"), "{stderr}");
    assert!(stderr.contains("line 7"), "{stderr}");
}

#[test]
fn a_higher_order_factor_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("triple.uai");
    std::fs::write(&path, "MARKOV\n3\n2 2 2\n1\n3 0 1 2\n8\n1 1 1 1 1 1 1 1\n").unwrap();
    let out = infer(&[path.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("line 5") && stderr.contains("factor 0 has 3 variables"),
        "{stderr}"
    );
}

#[test]
fn output_goes_to_the_file_given_with_o() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("grid.mar");
    let out = infer(&[
        model("grid-3x3.uai").as_os_str(),
        "--schedule".as_ref(),
        "flood".as_ref(),
        "--damping".as_ref(),
        "0.3".as_ref(),
        "-o".as_ref(),
        path.as_os_str(),
    ]);
    assert!(out.status.success());
    assert!(out.stdout.is_empty());
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(parse_mar(&text).unwrap().len(), 9);
}
