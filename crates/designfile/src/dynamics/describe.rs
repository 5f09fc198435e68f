//! The lines of `lce-design check` for the `dynamics` section.

use std::fmt::Write as _;

use crate::format::{num, vec_str};

use super::DynamicsSection;

/// The dynamics section in words: density and gravity, the time span, steps and output
/// frames, the scheme and damping, the floor and the light's schedule.
pub(crate) fn describe(s: &DynamicsSection) -> String {
    let mut text = String::new();
    let w = &mut text;
    let _ = writeln!(
        w,
        "dynamics:     density {}, gravity {}, t = 0 to {} in steps from {} (within [{}, {}]), \
         {} output frames, rho_inf = {}",
        num(s.density),
        vec_str(&s.gravity),
        num(s.duration),
        num(s.step),
        num(s.min_step()),
        num(s.max_step()),
        s.frame_count(),
        num(s.spectral_radius)
    );
    if let Some(r) = &s.rayleigh {
        let _ = writeln!(
            w,
            "              Rayleigh damping alpha = {}, beta = {}",
            num(r.mass),
            num(r.stiffness)
        );
    }
    if let Some(f) = &s.floor {
        let sets: Vec<String> = f
            .friction_sets
            .iter()
            .map(|set| format!(", mu = {} on {}", num(set.friction), set.set))
            .collect();
        let _ = writeln!(
            w,
            "floor:        through {} with normal {}, penalty {}, gap tolerance {}, mu = {}{}",
            vec_str(&f.point),
            vec_str(&f.normal),
            num(f.penalty),
            num(f.gap_tolerance),
            num(f.friction),
            sets.concat()
        );
    }
    let light = match &s.light {
        Some(l) => format!(
            "ramp up {}, hold {}, ramp down {}, period {}, {} cycle(s), intensity {}{}{}",
            num(l.loading),
            num(l.hold),
            num(l.unloading),
            num(l.period()),
            l.cycles,
            num(l.intensity),
            match &l.direction {
                Some(v) => format!(
                    ", from the direction {} on the sector {} deg facing it, self-shadowing",
                    vec_str(v),
                    num(l.sector())
                ),
                None => String::new(),
            },
            if l.response_time > 0.0 {
                format!(", strain response time {}", num(l.response_time))
            } else {
                String::new()
            }
        ),
        None => "off (no light schedule)".into(),
    };
    let _ = writeln!(w, "light:        {light}");
    for r in s.light.iter().flat_map(|l| &l.regions) {
        let _ = writeln!(
            w,
            "              on {}: from t = {}, ramp up {}, hold {}, ramp down {}, period {}, \
             {} cycle(s)",
            r.regions.join(", "),
            num(r.delay),
            num(r.loading),
            num(r.hold),
            num(r.unloading),
            num(r.period()),
            r.cycles
        );
    }
    text
}
