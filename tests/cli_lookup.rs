//! `lce-design inverse lookup` on the shipped sweep (designs/pinch-sweep.json): at the
//! intermediate ratios 0.65, 0.75, 0.85, 0.95 the looked-up pattern, verified by a forward
//! analysis, reaches within 2% of L of the wanted position, and after `--refine 20` within
//! 0.5%; the refined pattern.csv, simulated again, gives the reported tip position. One fit
//! and one lookup run serve both checks (the fit is most of the time).

mod common;
use common::{distance, json, probe_position, result, run_ok as run, s, shipped, Scratch};

#[test]
fn lookup_at_intermediate_ratios_reaches_the_targets() {
    let dir = Scratch::new("lookup");
    let fit = dir.join("fit");
    run(&[
        "inverse",
        "fit",
        s(&shipped("pinch-sweep.json")),
        "--out",
        s(&fit),
    ]);
    let curve = json(&fit.join("curve.json"));
    let r2 = curve["r_squared"].as_f64().unwrap();
    assert!(r2 >= 0.95, "R² {r2}");
    let look = dir.join("look");
    let msg = run(&[
        "inverse",
        "lookup",
        s(&fit.join("curve.json")),
        "--targets",
        "0.65,0.75,0.85,0.95",
        "--refine",
        "20",
        "--out",
        s(&look),
    ]);
    assert!(!msg.contains("extrapolat"), "{msg}");
    let csv = std::fs::read_to_string(look.join("lookup.csv")).unwrap();
    let mut lines = csv.lines();
    // the lookup.csv columns of docs/design-files.md, then the refined ones
    assert_eq!(
        lines.next().unwrap(),
        "ratio,wanted_x,wanted_y,wanted_z,reached_x,reached_y,reached_z,error,error_percent_of_length,\
         refined_x,refined_y,refined_z,refined_error,refined_error_percent_of_length,refine_iterations"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for (r, want) in rows.iter().zip([0.65, 0.75, 0.85, 0.95]) {
        assert_eq!(r.len(), 15);
        assert_eq!(r[0], want);
        assert!(
            (distance(&r[1..4], &r[4..7]) - r[7]).abs() < 1e-9,
            "error column"
        );
        assert!(
            (distance(&r[1..4], &r[9..12]) - r[12]).abs() < 1e-9,
            "refined error column"
        );
        assert!((r[13] - 100.0 * r[12] / 60.0).abs() < 1e-9);
        eprintln!(
            "ratio {}: looked up {:.3}% of L, refined {:.3}% of L",
            r[0], r[8], r[13]
        );
        assert!(r[8] < 2.0, "ratio {}: {}% of L", r[0], r[8]);
        assert!(r[13] < 0.5, "ratio {} refined: {}% of L", r[0], r[13]);
        assert!(r[14] >= 1.0 && r[14] <= 20.0, "refine iterations {}", r[14]);
    }
    assert!(look.join("lookup.md").exists() && look.join("lookup.png").exists());
    let md = std::fs::read_to_string(look.join("lookup.md")).unwrap();
    assert!(md.contains("refined % of L"), "{md}");
    let lookup = json(&look.join("lookup.json"));
    let first = &lookup["targets"][0]["refined"];
    assert_eq!(
        first["error"].as_f64().unwrap(),
        rows[0][12],
        "lookup.json and lookup.csv"
    );
    // the refined outputs, and the refined pattern.csv re-simulates to the reported position
    let refined = look.join("lookup-0.6500").join("refined");
    for f in [
        "result.json",
        "pattern.csv",
        "pattern.png",
        "deformed.png",
        "history.csv",
        "history.png",
        "shape.vtu",
    ] {
        assert!(refined.join(f).exists(), "{f}");
    }
    let res = result(&refined);
    let frac = res["illuminated_fraction"].as_f64().unwrap();
    assert!(frac <= 0.5 + 1e-9, "area limit: {frac}");
    // the reported best iteration: a row of history.csv whose J matches the reported error
    // (L = 60), or the design after the last row's update, which a stop on the target
    // distance does not make (it stops before updating)
    let objectives = common::history_objectives(&refined.join("history.csv"));
    let n_rows = objectives.len();
    let best = res["best_iteration"].as_u64().unwrap() as usize;
    let stop = res["stop"].as_str().unwrap();
    if best <= n_rows {
        let j = objectives[best - 1];
        let err = res["error"].as_f64().unwrap();
        assert!(
            (60.0 * j.max(0.0).sqrt() - err).abs() < 1e-5,
            "best iteration {best}: J = {j} against error {err}"
        );
    } else {
        assert_eq!(best, n_rows + 1, "best iteration {best} of {n_rows} rows");
        assert!(
            !stop.contains("distance to the target"),
            "a stop on the target distance makes no update after row {n_rows}, yet the \
             reported design is iteration {best}"
        );
    }
    let sim = dir.join("sim");
    run(&[
        "simulate",
        s(&shipped("pinch.json")),
        "--pattern",
        s(&refined.join("pattern.csv")),
        "--out",
        s(&sim),
    ]);
    let tip = probe_position(&result(&sim), "tip");
    assert!(
        distance(&tip, &rows[0][9..12]) < 1e-5,
        "re-simulated {tip:?} vs {:?}",
        &rows[0][9..12]
    );
}
