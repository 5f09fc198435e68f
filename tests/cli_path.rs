//! Path objective: one pattern per target, written to its own folder with every output, a
//! target's kept best design reported with that iteration's objective, the path pictures
//! written, and the transition penalty at least halves the change between successive
//! patterns. The targets here are the tips of bands of exactly the allowed area, on the
//! boundary of what the strip can reach, and the 30 × 2 mesh cannot tune them: errors of
//! 1–3 % of L are printed, not asserted. The shipped six-target design is held to 1 % in
//! cli_path_design.rs.

mod common;
use common::{history_objectives, result, run_ok, s, Design, Scratch};

/// The 30 × 4 strip tracing three tip positions with transition penalty `gamma`.
fn design(gamma: f64) -> Design {
    Design::cantilever("pathsmall", [30.0, 4.0], [30, 2], -0.1)
        .optimised()
        .path(
            "tip",
            &[
                [26.814, 2.0, 11.499],
                [27.460, 2.0, 9.320],
                [28.105, 2.0, 7.141],
            ],
        )
        .transition_penalty(gamma)
        .area_limit(0.4)
        .filter(1.2)
        .projection(0.5, 16.0)
        .mma(80, 1e-5, 0.2)
}

fn optimise(gamma: f64, tag: &str) -> serde_json::Value {
    let dir = Scratch::new(tag);
    let f = dir.design("d.json", &design(gamma));
    let out = dir.join("out");
    run_ok(&["optimise", s(&f), "--out", s(&out)]);
    for k in 1..=3 {
        for file in [
            "result.json",
            "pattern.csv",
            "pattern.png",
            "deformed.png",
            "history.csv",
            "shape.vtu",
        ] {
            assert!(
                out.join(format!("target-{k:02}")).join(file).exists(),
                "target {k}: {file}"
            );
        }
    }
    // a target that reports its kept best design reports that iteration's evaluation
    for k in 1..=3 {
        let sub = out.join(format!("target-{k:02}"));
        let r = result(&sub);
        if let Some(it) = r["best_iteration"].as_u64() {
            let j = history_objectives(&sub.join("history.csv"))[it as usize - 1];
            let reported = r["objective"].as_f64().unwrap();
            // the report re-solves the kept design from another start: both equilibria meet
            // the Newton tolerance (1e-8 of the reference force) but are not the same state,
            // and the tip may differ by a few 1e-8 L. With J = |x_tip − target|²/L² that
            // moves J by 2|x_tip − target|/L · δ/L, so allow a tip difference of 2.5e-7 L;
            // another design of the run differs far more
            let allowed = 1e-6 * j.abs() + 5e-7 * j.abs().sqrt();
            assert!(
                (j - reported).abs() <= allowed,
                "target {k}: best iteration {it} had J = {j}, reported {reported}"
            );
        }
    }
    assert!(out.join("path.png").exists());
    let gif = std::fs::read(out.join("path.gif")).unwrap();
    assert_eq!(&gif[0..6], b"GIF89a");
    // one image descriptor (0x2C after a graphic control block) per target at least
    assert!(gif.windows(2).filter(|w| w == &[0x00, 0x2C]).count() >= 3);
    result(&out)
}

#[test]
fn transition_penalty_reduces_pattern_changes() {
    let total = |r: &serde_json::Value| -> f64 {
        let t = r["targets"].as_array().unwrap();
        assert_eq!(t.len(), 3);
        for x in t {
            eprintln!(
                "target {}: error {:.3}% of L",
                x["folder"],
                x["error_percent_of_length"].as_f64().unwrap()
            );
        }
        t.iter()
            .skip(1)
            .map(|x| x["pattern_change"].as_f64().unwrap())
            .sum()
    };
    let free = total(&optimise(0.0, "free"));
    let penalised = total(&optimise(1e-3, "pen"));
    eprintln!("mean |Δρ| summed over the path: {free:.4} without, {penalised:.4} with the penalty");
    assert!(penalised < 0.5 * free, "{penalised} vs {free}");
}
