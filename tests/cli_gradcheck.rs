//! `lce-design gradcheck`: the adjoint gradients of the position and tip-displacement
//! objectives, through filter and projection (β 1 and 8), on a flat strip and a wide plate,
//! agree with central finite differences to 1e-5 on the components above 1e-3 of the largest.

mod common;
use common::{lce, s, Design, Scratch};

/// The clamped `length` × `width` shell on `nx` × `ny` cells with an optimised illumination,
/// the objective still to be given.
fn design([length, width]: [f64; 2], [nx, ny]: [usize; 2]) -> Design {
    Design::cantilever("gc", [length, width], [nx, ny], -0.05)
        .optimised()
        .area_limit(0.5)
        .filter(2.5)
        .projection(0.5, 16.0)
        .mma(10, 1e-4, 0.2)
}

fn gradcheck(design: &Design, tag: &str, beta: f64) -> serde_json::Value {
    let dir = Scratch::new(tag);
    let f = dir.design("d.json", design);
    let out = lce(&[
        "gradcheck",
        s(&f),
        "--samples",
        "6",
        "--beta",
        &beta.to_string(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn adjoint_gradients_match_central_differences() {
    for (geom, size, cells) in [
        ("strip", [20.0, 3.0], [16, 2]),
        ("plate", [12.0, 12.0], [8, 8]),
    ] {
        for (name, design) in [
            (
                "position",
                design(size, cells).position("tip", [14.0, 1.5, 9.0]),
            ),
            (
                "tip",
                design(size, cells).tip_displacement("x_max", [0.0, 0.0, 1.0]),
            ),
        ] {
            for beta in [1.0, 8.0] {
                let r = gradcheck(&design, &format!("{geom}-{name}-{beta}"), beta);
                let e = r["max_rel_error"].as_f64().unwrap();
                eprintln!("{geom} {name} beta {beta}: max_rel_error {e:e}");
                assert_eq!(r["samples"], 6);
                assert!(e < 1e-5, "{geom} {name} beta {beta}: {e:e}");
            }
        }
    }
}
