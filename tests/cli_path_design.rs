//! Path tracing on the shipped design: `optimise designs/path.json` brings the tip within 1 %
//! of L of each of its six targets, with the transition penalty the design ships with. (That
//! the penalty reduces the change between successive patterns is checked on a small strip in
//! tests/cli_path.rs, where both runs are cheap.)

mod common;
use common::{result, run_ok, s, shipped, Scratch};

#[test]
fn shipped_path_design_reaches_every_target_within_one_percent() {
    let out = Scratch::new("path");
    run_ok(&[
        "optimise",
        s(&shipped("path.json")),
        "--out",
        s(&out),
        "--checkpoint-every",
        "0",
    ]);
    let r = result(&out);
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
