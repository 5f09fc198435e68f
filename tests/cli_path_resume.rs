//! Checkpoint and resume of a path run (issue 4, Must show d, for the path objective): a path
//! optimisation stopped in the middle of a target, resumed, stopped again exactly at the end
//! of a target and resumed to the end, reaches the same per-target designs, iteration counts,
//! histories and tip positions as an uninterrupted run (to 1e-12; in fact bitwise), and the
//! same path.png and path.gif; so does one stopped at the end of the first target. A damaged
//! checkpoint, one that does not fit its design, or one resumed with another design's file is
//! refused with exit status 2.

mod common;
use common::{json, lce, s};

use std::path::{Path, PathBuf};

use serde_json::Value;

fn design(name: &str, gamma: f64) -> String {
    format!(
        r#"{{"name": "{name}", "geometry": {{"kind": "rectangle", "length": 20.0, "width": 2.0, "thickness": 1.0}},
 "mesh": {{"nx": 20, "ny": 2, "element": "tri"}}, "material": {{"young": 1.0, "poisson": 0.3}},
 "actuation": {{"strain_parallel": -0.1, "strain_perpendicular": 0.0, "director_deg": 0.0, "profile": {{"kind": "exponential", "penetration_depth": 0.1}}}},
 "supports": [{{"edge": "x_min", "kind": "clamped"}}], "probes": {{"tip": [20.0, 1.0, 0.0]}}, "illumination": {{"kind": "optimise"}},
 "objective": {{"kind": "path", "probe": "tip", "targets": [[18.9, 1.0, 6.0], [19.2, 1.0, 5.0], [19.5, 1.0, 4.0]], "transition_penalty": {gamma}}},
 "constraints": {{"illuminated_fraction_max": 0.4}}, "filter": {{"radius": 1.2, "projection": {{"eta": 0.5, "beta_max": 4.0}}}},
 "optimizer": {{"method": "mma", "max_iterations": 60, "tolerance": 1e-3, "move_limit": 0.2}}}}"#
    )
}

fn ok(args: &[&str]) {
    let o = lce(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Exit status 2 and a message containing `words`.
fn refused(args: &[&str], words: &str) {
    let o = lce(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(words),
        "{args:?}: expected '{words}' in: {err}"
    );
}

fn levels(p: &Path) -> Vec<f64> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect()
}

/// history.csv without the timing column.
fn history(p: &Path) -> Vec<String> {
    std::fs::read_to_string(p)
        .unwrap()
        .lines()
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            c[..c.len() - 1].join(",")
        })
        .collect()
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
    let (ra, rb) = (json(&a.join("result.json")), json(&b.join("result.json")));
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
            levels(&a.join(folder).join("pattern.csv")),
            levels(&b.join(folder).join("pattern.csv")),
        );
        assert_eq!(pa.len(), pb.len());
        for (u, v) in pa.iter().zip(&pb) {
            assert!((u - v).abs() <= 1e-12, "{what}: level {u} vs {v}");
        }
        let (sa, sb) = (
            json(&a.join(folder).join("result.json")),
            json(&b.join(folder).join("result.json")),
        );
        close(&sa["objective"], &sb["objective"], &what);
        assert_eq!(sa["iterations"], sb["iterations"], "{what}");
        assert_eq!(
            history(&a.join(folder).join("history.csv")),
            history(&b.join(folder).join("history.csv")),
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
    let dir: PathBuf = std::env::temp_dir().join(format!("lce-path-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("d.json");
    std::fs::write(&f, design("pathresume", 1e-3)).unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));

    // uninterrupted, no checkpoints at all
    ok(&["optimise", s(&f), "--out", s(&a), "--checkpoint-every", "0"]);
    let ra = json(&a.join("result.json"));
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
    ok(&[
        "optimise",
        s(&f),
        "--out",
        s(&b),
        "--checkpoint-every",
        "7",
        "--stop-after",
        &inside.to_string(),
    ]);
    let rb = json(&b.join("result.json"));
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
    ok(&[
        "optimise",
        "--resume",
        s(&b),
        "--stop-after",
        &boundary.to_string(),
    ]);
    let rb = json(&b.join("result.json"));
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
    ok(&["optimise", s(&f), "--resume", s(&b)]);
    same_path(&a, &b);

    // a stop at the end of target 1 (whichever way it ended), resumed without checkpoints
    let c = dir.join("c");
    ok(&[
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
    ok(&["optimise", "--resume", s(&c), "--checkpoint-every", "0"]);
    same_path(&a, &c);

    // a damaged checkpoint: cut short, or one number changed
    let good = std::fs::read_to_string(b.join("checkpoint.json")).unwrap();
    let c = dir.join("damaged");
    std::fs::create_dir_all(&c).unwrap();
    std::fs::write(c.join("checkpoint.json"), &good[..good.len() / 2]).unwrap();
    refused(&["optimise", "--resume", s(&c)], "damaged");
    let mut v: Value = serde_json::from_str(&good).unwrap();
    v["path"]["finished"][0]["rho"][3] = serde_json::json!(0.123);
    std::fs::write(c.join("checkpoint.json"), v.to_string()).unwrap();
    refused(&["optimise", "--resume", s(&c)], "checksum");
    // a checkpoint (without checksum, as older ones) whose state does not fit its design
    let mut v: Value = serde_json::from_str(&good).unwrap();
    v.as_object_mut().unwrap().remove("checksum");
    let other_mesh = v["design"]
        .as_str()
        .unwrap()
        .replace(r#""nx": 20, "ny": 2"#, r#""nx": 20, "ny": 4"#);
    v["design"] = Value::String(other_mesh);
    std::fs::write(c.join("checkpoint.json"), v.to_string()).unwrap();
    refused(&["optimise", "--resume", s(&c)], "does not fit its design");
    // resuming with another design's file
    let g = dir.join("other.json");
    std::fs::write(&g, design("pathresume-other", 0.0)).unwrap();
    refused(
        &["optimise", s(&g), "--resume", s(&b)],
        "belongs to another design",
    );
    // no checkpoint at all
    let e = dir.join("empty");
    std::fs::create_dir_all(&e).unwrap();
    refused(&["optimise", "--resume", s(&e)], "checkpoint.json");

    eprintln!("path resume test: {:.1} s", t0.elapsed().as_secs_f64());
    let _ = std::fs::remove_dir_all(&dir);
}
