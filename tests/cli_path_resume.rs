//! Checkpoint and resume of a path run: a path optimisation stopped in the middle of a target,
//! resumed, stopped again exactly at the end of a target and resumed to the end, reaches the
//! same per-target designs, iteration counts, histories and tip positions as an uninterrupted
//! run (to 1e-12; in fact bitwise), and the same path.png and path.gif; so does one stopped at
//! the end of the first target. A damaged checkpoint, one that does not fit its design, or one
//! resumed with another design's file is refused with exit status 2.

mod common;
use common::{history_without_seconds, json, lce, pattern_levels, result, run_ok, s};
use common::{Design, Scratch};

use std::path::Path;

use serde_json::{json, Value};

/// The 20 × 2 strip on 20 × 2 cells tracing three tip positions with transition penalty
/// `gamma`.
fn design(name: &str, gamma: f64) -> Design {
    Design::cantilever(name, [20.0, 2.0], [20, 2], -0.1)
        .optimised()
        .path(
            "tip",
            &[[18.9, 1.0, 6.0], [19.2, 1.0, 5.0], [19.5, 1.0, 4.0]],
        )
        .transition_penalty(gamma)
        .area_limit(0.4)
        .filter(1.2)
        .projection(0.5, 4.0)
        .mma(60, 1e-3, 0.2)
}

/// Exit status 2 and a standard error containing `words`.
fn refused(args: &[&str], words: &str) {
    let o = lce(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(words),
        "{args:?}: expected '{words}' in: {err}"
    );
}

fn close(a: &Value, b: &Value, what: &str) {
    let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
    assert!(
        (x - y).abs() <= 1e-12 * x.abs().max(1.0),
        "{what}: {x} vs {y}"
    );
}

/// Two finished path runs agree: per target the status, iteration count, reached position,
/// error, pattern change, design (pattern.csv), objective and history, and the path pictures.
fn same_path(a: &Path, b: &Path) {
    let (ra, rb) = (result(a), result(b));
    assert_eq!(rb["status"], ra["status"]);
    assert!(rb.get("stop").is_none());
    let (ta, tb) = (
        ra["targets"].as_array().unwrap(),
        rb["targets"].as_array().unwrap(),
    );
    assert_eq!(ta.len(), tb.len());
    for (k, (x, y)) in ta.iter().zip(tb).enumerate() {
        let what = format!("{}: target {}", b.display(), k + 1);
        assert_eq!(x["iterations"], y["iterations"], "{what}");
        assert_eq!(x["status"], y["status"], "{what}");
        assert!(y.get("stopped").is_none(), "{what}");
        for c in 0..3 {
            close(&x["position"][c], &y["position"][c], &what);
        }
        close(&x["error"], &y["error"], &what);
        if k > 0 {
            close(&x["pattern_change"], &y["pattern_change"], &what);
        }
        let folder = x["folder"].as_str().unwrap();
        let (pa, pb) = (
            pattern_levels(&a.join(folder).join("pattern.csv")),
            pattern_levels(&b.join(folder).join("pattern.csv")),
        );
        assert_eq!(pa.len(), pb.len());
        for (u, v) in pa.iter().zip(&pb) {
            assert!((u - v).abs() <= 1e-12, "{what}: level {u} vs {v}");
        }
        let (sa, sb) = (result(&a.join(folder)), result(&b.join(folder)));
        close(&sa["objective"], &sb["objective"], &what);
        assert_eq!(sa["iterations"], sb["iterations"], "{what}");
        assert_eq!(
            history_without_seconds(&a.join(folder).join("history.csv")),
            history_without_seconds(&b.join(folder).join("history.csv")),
            "{what}"
        );
    }
    // the path pictures are drawn from the same positions, so they are the same files
    for pic in ["path.png", "path.gif"] {
        assert_eq!(
            std::fs::read(a.join(pic)).unwrap(),
            std::fs::read(b.join(pic)).unwrap(),
            "{}: {pic}",
            b.display()
        );
    }
}

#[test]
fn path_run_stopped_inside_a_target_resumes_to_the_same_path() {
    let t0 = std::time::Instant::now();
    let dir = Scratch::new("resume");
    let f = dir.design("d.json", &design("pathresume", 1e-3));
    let (a, b) = (dir.join("a"), dir.join("b"));

    // uninterrupted, no checkpoints at all
    run_ok(&["optimise", s(&f), "--out", s(&a), "--checkpoint-every", "0"]);
    let ra = result(&a);
    let its: Vec<usize> = ra["targets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["iterations"].as_u64().unwrap() as usize)
        .collect();
    assert_eq!(its.len(), 3);
    assert!(its[1] >= 2, "target 2 needs 2 iterations to stop inside it");
    eprintln!("iterations per target: {its:?}");

    // stop inside target 2 (with checkpoints every 7 iterations on the way) ...
    let inside = its[0] + its[1] / 2;
    run_ok(&[
        "optimise",
        s(&f),
        "--out",
        s(&b),
        "--checkpoint-every",
        "7",
        "--stop-after",
        &inside.to_string(),
    ]);
    let rb = result(&b);
    assert_eq!(rb["status"], "max_iterations");
    assert!(rb["stop"].as_str().unwrap().contains("in target 2 of 3"));
    let t = rb["targets"].as_array().unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!(t[1]["stopped"], true);
    assert_eq!(t[1]["iterations"].as_u64().unwrap() as usize, its[1] / 2);
    let ck = json(&b.join("checkpoint.json"));
    assert_eq!(ck["path"]["target"], 1);
    assert_eq!(
        ck["driver"]["iteration"].as_u64().unwrap() as usize,
        its[1] / 2
    );

    // ... resume and stop exactly where target 2 ends ...
    let boundary = its[0] + its[1];
    run_ok(&[
        "optimise",
        "--resume",
        s(&b),
        "--stop-after",
        &boundary.to_string(),
    ]);
    let rb = result(&b);
    assert_eq!(rb["status"], "max_iterations");
    assert!(rb["stop"]
        .as_str()
        .unwrap()
        .contains("before target 3 of 3"));
    assert_eq!(rb["targets"].as_array().unwrap().len(), 2);
    let ck = json(&b.join("checkpoint.json"));
    assert_eq!(ck["path"]["target"], 2);
    assert_eq!(ck["driver"]["iteration"], 0);

    // ... and resume to the end (giving the design file too: it is the checkpoint's)
    run_ok(&["optimise", s(&f), "--resume", s(&b)]);
    same_path(&a, &b);

    // a stop at the end of target 1 (whichever way it ended), resumed without checkpoints
    let c = dir.join("c");
    run_ok(&[
        "optimise",
        s(&f),
        "--out",
        s(&c),
        "--checkpoint-every",
        "0",
        "--stop-after",
        &its[0].to_string(),
    ]);
    let ck = json(&c.join("checkpoint.json"));
    assert_eq!(ck["path"]["target"], 1);
    assert_eq!(ck["driver"]["iteration"], 0);
    run_ok(&["optimise", "--resume", s(&c), "--checkpoint-every", "0"]);
    same_path(&a, &c);

    // a damaged checkpoint: cut short, or one number changed
    let good = std::fs::read_to_string(b.join("checkpoint.json")).unwrap();
    let c = dir.join("damaged");
    dir.write("damaged/checkpoint.json", &good[..good.len() / 2]);
    refused(&["optimise", "--resume", s(&c)], "damaged");
    let mut v: Value = serde_json::from_str(&good).unwrap();
    v["path"]["finished"][0]["rho"][3] = json!(0.123);
    dir.write("damaged/checkpoint.json", &v.to_string());
    refused(&["optimise", "--resume", s(&c)], "checksum");
    // a checkpoint (without checksum, as older ones) whose state does not fit its design:
    // the design it carries has 20 × 4 cells instead of 20 × 2
    let mut v: Value = serde_json::from_str(&good).unwrap();
    v.as_object_mut().unwrap().remove("checksum");
    let mut other_mesh: Value = serde_json::from_str(v["design"].as_str().unwrap()).unwrap();
    assert_eq!(other_mesh["mesh"]["ny"], 2);
    other_mesh["mesh"]["ny"] = json!(4);
    v["design"] = Value::String(other_mesh.to_string());
    dir.write("damaged/checkpoint.json", &v.to_string());
    refused(&["optimise", "--resume", s(&c)], "does not fit its design");
    // resuming with another design's file
    let g = dir.design("other.json", &design("pathresume-other", 0.0));
    refused(
        &["optimise", s(&g), "--resume", s(&b)],
        "belongs to another design",
    );
    // no checkpoint at all
    let e = dir.join("empty");
    std::fs::create_dir_all(&e).unwrap();
    refused(&["optimise", "--resume", s(&e)], "checkpoint.json");

    eprintln!("path resume test: {:.1} s", t0.elapsed().as_secs_f64());
}
