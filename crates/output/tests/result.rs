//! result.json: the typed files print the fields, nesting and key order (sorted) that the
//! files have always had, non-finite floats as null, and a target row reads back.

use std::collections::BTreeMap;

use lce_output::result::{
    self, MeshSummary, NewtonSummary, Optimised, PathResult, ProbeResult, ShapeResult,
    SolveFailure, Status, TargetRow, Timing,
};

fn shape<X>(run: X) -> ShapeResult<X> {
    let mut probes = BTreeMap::new();
    probes.insert(
        "tip".to_string(),
        ProbeResult {
            reference: [60.0, 5.0, 0.0],
            position: [40.0, 5.0, 30.0],
            displacement: [-20.0, 0.0, 30.0],
            node: 365,
            warning: None,
        },
    );
    ShapeResult {
        design: "pinch".to_string(),
        command: "optimise".to_string(),
        status: Status::Converged,
        mesh: MeshSummary {
            nodes: 671,
            elements: 1200,
            triangles: 1200,
            dofs: 4026,
            equations: Some(3960),
        },
        probes,
        illuminated_fraction: 0.5,
        pattern_center: Some([32.5, 5.0]),
        non_discreteness: 0.046,
        newton: NewtonSummary {
            load_steps: 1,
            iterations: 2,
            secant_steps: 0,
            coarse_iterations: 0,
            final_residual: 1.5e-13,
        },
        load_factor: 1.0,
        strain_energy: 0.034,
        timing: Timing {
            total_s: Some(15.25),
            fem_s: Some(12.0),
            adjoint_s: Some(0.25),
            update_s: Some(2.5),
        },
        failure: None,
        run,
    }
}

/// An optimisation's result.json, as the command line wrote it before the typed form.
const OPTIMISED: &str = r#"{
  "best_iteration": 168,
  "beta": 16.0,
  "command": "optimise",
  "design": "pinch",
  "illuminated_fraction": 0.5,
  "iterations": 168,
  "load_factor": 1.0,
  "mesh": {
    "dofs": 4026,
    "elements": 1200,
    "equations": 3960,
    "nodes": 671,
    "triangles": 1200
  },
  "newton": {
    "coarse_iterations": 0,
    "final_residual": 1.5e-13,
    "iterations": 2,
    "load_steps": 1,
    "secant_steps": 0
  },
  "non_discreteness": 0.046,
  "objective": 3.765969306216771e-9,
  "objective_reported": 0.0036820496333401557,
  "pattern_center": [
    32.5,
    5.0
  ],
  "probes": {
    "tip": {
      "displacement": [
        -20.0,
        0.0,
        30.0
      ],
      "node": 365,
      "position": [
        40.0,
        5.0,
        30.0
      ],
      "reference": [
        60.0,
        5.0,
        0.0
      ]
    }
  },
  "status": "converged",
  "stop": "distance to the target below optimizer.tolerance",
  "strain_energy": 0.034,
  "timing": {
    "adjoint_s": 0.25,
    "fem_s": 12.0,
    "total_s": 15.25,
    "update_s": 2.5
  }
}"#;

#[test]
fn optimise_result_keeps_its_layout() {
    let r = shape(Optimised {
        objective: 3.765969306216771e-9,
        objective_reported: Some(0.0036820496333401557),
        iterations: 168,
        best_iteration: Some(168),
        beta: 16.0,
        stop: Some("distance to the target below optimizer.tolerance".to_string()),
    });
    assert_eq!(result::to_json(&r).unwrap(), OPTIMISED);
}

#[test]
fn simulate_result_has_no_run_fields_and_reports_a_failure() {
    let mut r = shape(());
    r.command = "simulate".to_string();
    r.status = Status::SolveFailed;
    r.failure = Some(SolveFailure {
        last_load_factor: 0.25,
        message: "Newton did not converge".to_string(),
    });
    r.pattern_center = None;
    r.strain_energy = f64::NAN;
    r.timing = Timing {
        total_s: Some(1.0),
        fem_s: Some(0.5),
        ..Timing::default()
    };
    r.probes.get_mut("tip").unwrap().warning = Some("far".to_string());
    let v: serde_json::Value = serde_json::from_str(&result::to_json(&r).unwrap()).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(
        keys,
        [
            "command",
            "design",
            "illuminated_fraction",
            "last_load_factor",
            "load_factor",
            "mesh",
            "message",
            "newton",
            "non_discreteness",
            "pattern_center",
            "probes",
            "status",
            "strain_energy",
            "timing"
        ]
    );
    assert_eq!(v["status"], "solve_failed");
    assert_eq!(v["last_load_factor"], 0.25);
    assert!(v["pattern_center"].is_null() && v["strain_energy"].is_null());
    assert_eq!(
        v["timing"],
        serde_json::json!({"fem_s": 0.5, "total_s": 1.0})
    );
    assert_eq!(v["probes"]["tip"]["warning"], "far");
    // a best_iteration of None is written as null, not left out
    let r = shape(Optimised {
        objective: 1.0,
        objective_reported: None,
        iterations: 3,
        best_iteration: None,
        beta: 1.0,
        stop: None,
    });
    let v: serde_json::Value = serde_json::from_str(&result::to_json(&r).unwrap()).unwrap();
    assert!(v["best_iteration"].is_null());
    assert!(v.get("objective_reported").is_none() && v.get("stop").is_none());
}

#[test]
fn path_result_and_its_rows() {
    let row = |k: usize, stopped: bool| TargetRow {
        folder: format!("target-{k:02}"),
        target: [24.359, 5.0, 47.682],
        position: [30.5, 5.0, 44.75],
        error: 6.9,
        error_percent_of_length: 11.5,
        status: Status::MaxIterations,
        iterations: 4,
        pattern_change: (k > 1).then_some(0.079),
        stopped,
    };
    let r = PathResult {
        design: "path".to_string(),
        command: "optimise".to_string(),
        status: Status::MaxIterations,
        objective_kind: "path".to_string(),
        transition_penalty: 1e-6,
        mesh: MeshSummary {
            nodes: 21,
            elements: 24,
            triangles: 24,
            dofs: 126,
            equations: None,
        },
        targets: vec![row(1, false), row(2, true)],
        timing: Timing {
            total_s: Some(0.17),
            ..Timing::default()
        },
        stop: Some("stopped".to_string()),
    };
    let text = result::to_json(&r).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["transition_penalty"], 1e-6);
    assert!(text.contains("\"transition_penalty\": 1e-6"));
    assert!(v["mesh"].get("equations").is_none());
    let t = v["targets"].as_array().unwrap();
    assert!(t[0]["pattern_change"].is_null() && t[0].get("stopped").is_none());
    assert_eq!(t[1]["stopped"], true);
    let keys: Vec<&str> = t[1]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    assert_eq!(
        keys,
        [
            "error",
            "error_percent_of_length",
            "folder",
            "iterations",
            "pattern_change",
            "position",
            "status",
            "stopped",
            "target"
        ]
    );
    let back: TargetRow = serde_json::from_value(t[1].clone()).unwrap();
    assert_eq!(back, row(2, true));
    // a null error (NaN when written) reads back as NaN
    let mut n = t[0].clone();
    n["error"] = serde_json::Value::Null;
    let back: TargetRow = serde_json::from_value(n).unwrap();
    assert!(back.error.is_nan() && !back.stopped);
}
