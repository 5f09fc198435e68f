//! `lce-design render` (docs/design-files.md, Output (`render`)): the pattern picture again
//! from a run folder (pattern.csv and the design.json copy that simulate and optimise write)
//! or from a pattern file and its design, at report quality (160 mm wide at the given dpi) or
//! as a printable mask at the shell's true size (dpi / 25.4 pixels per mm, no margin), with
//! the dpi in the PNG's pHYs chunk; bad resolutions and patterns of another mesh are rejected
//! with exit status 2.

mod common;
use common::{run, s, Design, Scratch};

use std::path::{Path, PathBuf};

/// A 30 x 4 mm strip, 15 x 2 cells split in triangles (60 elements), lit in x in [10, 20].
fn strip() -> Design {
    Design::cantilever("renderstrip", [30.0, 4.0], [15, 2], -0.05)
        .lit_rects(&[[10.0, 0.0, 20.0, 4.0]])
}

/// A decoded PNG: size, channels per pixel, pixels, and the pHYs resolution (pixels per
/// metre) if present.
struct Png {
    w: u32,
    h: u32,
    channels: usize,
    data: Vec<u8>,
    ppm: Option<(u32, u32, png::Unit)>,
}

impl Png {
    fn read(p: &Path) -> Png {
        let f = std::fs::File::open(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let mut reader = png::Decoder::new(std::io::BufReader::new(f))
            .read_info()
            .unwrap();
        let ppm = reader.info().pixel_dims.map(|d| (d.xppu, d.yppu, d.unit));
        let mut data = vec![0; reader.output_buffer_size()];
        let frame = reader.next_frame(&mut data).unwrap();
        assert_eq!(frame.bit_depth, png::BitDepth::Eight);
        data.truncate(frame.buffer_size());
        Png {
            w: frame.width,
            h: frame.height,
            channels: frame.color_type.samples(),
            data,
            ppm,
        }
    }

    /// Grey value of pixel (column, row) (the first channel).
    fn at(&self, c: u32, r: u32) -> u8 {
        self.data[(r as usize * self.w as usize + c as usize) * self.channels]
    }
}

/// The strip simulated into `dir/run`; returns the design file and the run folder.
fn simulated(dir: &Scratch) -> (PathBuf, PathBuf) {
    let text = strip().text();
    let f = dir.write("strip.json", &text);
    let out = dir.join("run");
    let (code, msg) = run(&["simulate", s(&f), "--out", s(&out)]);
    assert_eq!(code, 0, "{msg}");
    // the folder is self-contained: a copy of the design, the pattern used
    assert_eq!(
        std::fs::read_to_string(out.join("design.json")).unwrap(),
        text
    );
    assert!(out.join("pattern.csv").is_file());
    assert!(out.join("pattern.png").is_file());
    (f, out)
}

#[test]
fn report_and_mask_of_a_simulated_strip() {
    let dir = Scratch::new("ok");
    let (design, out) = simulated(&dir);

    // Report quality: 160 mm wide at the dpi, round(100 * 160 / 25.4) = 630 px; the height
    // is the layout's: margins 2 * 16, scale bar 48, the 30 x 4 domain at 598 px wide:
    // ceil(80 + 598 * 4 / 30) = 160.
    let (code, msg) = run(&["render", s(&out), "--dpi", "100"]);
    assert_eq!(code, 0, "{msg}");
    let report = Png::read(&out.join("pattern-report.png"));
    assert_eq!((report.w, report.h), (630, 160));
    assert_eq!(report.ppm, Some((3937, 3937, png::Unit::Meter)));
    // lit in the middle of the band, dark at x = 5 (domain from column 16, 598 / 30 px/mm)
    let col = |x: f64| (16.0 + x * 598.0 / 30.0) as u32;
    let row = 16 + 40; // y = 2, the strip's middle
    assert_eq!(report.at(col(15.0), row), 255);
    assert_eq!(report.at(col(5.0), row), 0);
    assert_eq!(report.at(col(25.0), row), 0);
    // the default resolution, 300 dpi: 1890 px wide
    let (code, msg) = run(&["render", s(&out)]);
    assert_eq!(code, 0, "{msg}");
    assert_eq!(Png::read(&out.join("pattern-report.png")).w, 1890);

    // Mask at 254 dpi: 10 px/mm, exactly 300 x 40 px, no margin, greyscale.
    let (code, msg) = run(&["render", s(&out), "--mask", "--dpi", "254"]);
    assert_eq!(code, 0, "{msg}");
    assert!(
        msg.contains("30 x 4 mm"),
        "the physical size is stated: {msg}"
    );
    let mask = Png::read(&out.join("pattern-mask.png"));
    assert_eq!((mask.w, mask.h), (300, 40));
    assert_eq!(mask.channels, 1);
    assert_eq!(mask.ppm, Some((10000, 10000, png::Unit::Meter)));
    assert_eq!(mask.at(150, 20), 255, "x = 15 mm is lit");
    assert_eq!(mask.at(50, 20), 0, "x = 5 mm is dark");
    assert_eq!(mask.at(250, 20), 0, "x = 25 mm is dark");
    // element-exact: every row is lit in exactly the columns of x in [10, 20]
    for r in 0..40 {
        for c in 0..300 {
            let lit = (100..200).contains(&c);
            assert_eq!(mask.at(c, r), if lit { 255 } else { 0 }, "pixel ({c}, {r})");
        }
    }

    // A bare pattern file with its design, to a chosen file: 127 dpi = 5 px/mm.
    let bare = dir.join("bare.csv");
    std::fs::copy(out.join("pattern.csv"), &bare).unwrap();
    let to = dir.join("prints/strip-mask.png");
    let (code, msg) = run(&[
        "render",
        s(&bare),
        "--design",
        s(&design),
        "--mask",
        "--dpi",
        "127",
        "--out",
        s(&to),
    ]);
    assert_eq!(code, 0, "{msg}");
    let m = Png::read(&to);
    assert_eq!((m.w, m.h), (150, 20));
    assert_eq!(m.at(75, 10), 255);
    // the design's unit may be given: a strip of 30 x 4 cm at 127 dpi is 50 px/cm
    let (code, msg) = run(&[
        "render",
        s(&out),
        "--mask",
        "--dpi",
        "127",
        "--unit",
        "cm",
        "--out",
        s(&to),
    ]);
    assert_eq!(code, 0, "{msg}");
    assert_eq!((Png::read(&to).w, Png::read(&to).h), (1500, 200));
}

#[test]
fn bad_resolution_and_foreign_patterns_exit_2() {
    let dir = Scratch::new("bad");
    let (design, out) = simulated(&dir);
    let before: Vec<_> = std::fs::read_dir(&out).unwrap().collect();

    for dpi in ["20", "5000", "NaN"] {
        for mask in [false, true] {
            let mut args = vec!["render", s(&out), "--dpi", dpi];
            if mask {
                args.push("--mask");
            }
            let (code, msg) = run(&args);
            assert_eq!(code, 2, "--dpi {dpi}: {msg}");
            assert!(
                msg.contains("--dpi") && msg.contains("[50, 2400]"),
                "names the option and the range: {msg}"
            );
            assert!(!msg.contains("panicked"), "{msg}");
        }
    }

    // a pattern with the wrong number of rows: both files are named
    let short = dir.join("short");
    let csv = std::fs::read_to_string(out.join("pattern.csv")).unwrap();
    let cut: String = csv.lines().take(21).map(|l| format!("{l}\n")).collect();
    dir.write("short/pattern.csv", &cut);
    std::fs::copy(&design, short.join("design.json")).unwrap();
    let (code, msg) = run(&["render", s(&short)]);
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains(s(&short.join("pattern.csv"))) && msg.contains(s(&short.join("design.json"))),
        "names both files: {msg}"
    );
    assert!(msg.contains("60") && msg.contains("20"), "{msg}");

    // as many rows, but of another mesh (30 x 1 cells): the centroids give it away
    let other = dir.design("other.json", &strip().mesh(30, 1));
    let (code, msg) = run(&["render", s(&out.join("pattern.csv")), "--design", s(&other)]);
    assert_eq!(code, 2, "{msg}");
    assert!(
        msg.contains(s(&out.join("pattern.csv"))) && msg.contains(s(&other)),
        "names both files: {msg}"
    );

    // a bare pattern without its design, a folder without design.json
    let lonely = dir.join("lonely");
    std::fs::create_dir_all(&lonely).unwrap();
    std::fs::copy(out.join("pattern.csv"), lonely.join("pattern.csv")).unwrap();
    for input in [lonely.join("pattern.csv"), lonely.clone()] {
        let (code, msg) = run(&["render", s(&input)]);
        assert_eq!(code, 2, "{msg}");
        assert!(
            msg.contains("--design DESIGN.json"),
            "says what to pass: {msg}"
        );
    }
    // the design file itself is not a pattern
    let (code, msg) = run(&["render", s(&design)]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("--design"), "{msg}");
    // an output that is not a PNG, a missing input
    let (code, msg) = run(&["render", s(&out), "--out", s(&dir.join("x.txt"))]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("--out"), "{msg}");
    let (code, msg) = run(&["render", s(&dir.join("missing"))]);
    assert_eq!(code, 2, "{msg}");
    // nothing was written by the failed runs
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), before.len());
    assert!(!dir.join("x.txt").exists());
    assert!(std::fs::read_dir(&lonely).unwrap().count() == 1);
}

#[test]
fn optimise_and_path_folders_carry_the_design() {
    let dir = Scratch::new("opt");
    let optimised = strip()
        .set("name", "renderopt")
        .optimised()
        .position("tip", [29.0, 2.0, 5.0])
        .area_limit(0.4)
        .filter(1.5)
        .mma(2, 1e-4, 0.2);
    let text = optimised.text();
    let f = dir.write("opt.json", &text);
    let out = dir.join("single");
    let (code, msg) = run(&["optimise", s(&f), "--out", s(&out)]);
    assert_eq!(code, 0, "{msg}");
    assert_eq!(
        std::fs::read_to_string(out.join("design.json")).unwrap(),
        text
    );
    let (code, msg) = run(&["render", s(&out), "--mask"]);
    assert_eq!(code, 0, "{msg}");
    // 300 dpi: 30 mm = 354.33 px
    assert_eq!(Png::read(&out.join("pattern-mask.png")).w, 354);

    // a path run: one design.json per target folder; the top folder points there
    let text = optimised
        .path("tip", &[[29.0, 2.0, 5.0], [28.0, 2.0, 7.0]])
        .text();
    let f = dir.write("path.json", &text);
    let out = dir.join("path");
    let (code, msg) = run(&["optimise", s(&f), "--out", s(&out)]);
    assert_eq!(code, 0, "{msg}");
    for k in ["target-01", "target-02"] {
        assert_eq!(
            std::fs::read_to_string(out.join(k).join("design.json")).unwrap(),
            text
        );
    }
    let (code, msg) = run(&["render", s(&out)]);
    assert_eq!(code, 2, "{msg}");
    assert!(msg.contains("target-01"), "{msg}");
    let (code, msg) = run(&["render", s(&out.join("target-02")), "--dpi", "50"]);
    assert_eq!(code, 0, "{msg}");
    assert_eq!(
        Png::read(&out.join("target-02/pattern-report.png")).w,
        315 // round(50 * 160 / 25.4)
    );
}
