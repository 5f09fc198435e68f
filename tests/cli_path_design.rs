//! Path tracing on the shipped design (issue 4, Must show c): `optimise designs/path.json`
//! brings the tip within 1 % of L of each of its six targets, with the transition penalty
//! the design ships with. (That the penalty reduces the change between successive patterns
//! is shown on a small strip in tests/cli_path.rs, where both runs are cheap.)

use std::process::Command;

#[test]
fn shipped_path_design_reaches_every_target_within_one_percent() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = std::env::temp_dir().join(format!("lce-path-design-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_lce-design"))
        .args([
            "optimise",
            root.join("designs/path.json").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--checkpoint-every",
            "0",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let targets = r["targets"].as_array().unwrap();
    assert_eq!(targets.len(), 6);
    for t in targets {
        let e = t["error_percent_of_length"].as_f64().unwrap();
        eprintln!(
            "{}: error {e:.3}% of L, pattern change {}",
            t["folder"], t["pattern_change"]
        );
        assert!(e < 1.0, "{}: {e}% of L", t["folder"]);
    }
}
