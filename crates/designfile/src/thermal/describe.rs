//! The lines of `lce-design check` for the `thermal` section.

use std::fmt::Write as _;

use crate::format::num;

use super::{Order, Stretch, Thermal, ThermalDirector, ThicknessProfile};

/// The thermal section in words: the order and stretch laws, T_ref, the director, the heat
/// problem and its source.
pub(crate) fn describe(t: &Thermal) -> String {
    let mut s = String::new();
    let w = &mut s;
    let order = match t.order {
        Order::Landau { a0, b, c, t_s, .. } => format!(
            "Landau-de Gennes A0 = {}, B = {}, C = {}, T_s = {} K",
            num(a0),
            num(b),
            num(c),
            num(t_s)
        ),
        Order::Transition {
            t_ni, t_s, q_ni, ..
        } => format!(
            "Landau-de Gennes from T_ni = {} K, T_s = {} K, Q_ni = {}",
            num(t_ni),
            num(t_s),
            num(q_ni)
        ),
        Order::SecondOrder { a0, c, t_s } => format!(
            "second-order Landau A0 = {}, C = {}, T_s = {} K",
            num(a0),
            num(c),
            num(t_s)
        ),
    };
    let smoothing = t
        .order
        .smoothing()
        .map(|w| format!(", jump smoothed over {} K", num(w)))
        .unwrap_or_default();
    let stretch = match t.stretch {
        Stretch::QPlusOne {} => "lambda = Q + 1".to_string(),
        Stretch::Linear { slope, offset } => {
            format!("lambda = {} Q + {}", num(slope), num(offset))
        }
        Stretch::FreelyJointedChain {} => {
            "freely jointed chain, lambda = ((1 + 2Q)/(1 - Q))^(1/3)".to_string()
        }
    };
    let director = match t.director {
        None => match &t.director_file {
            Some(path) => format!("director per element from {}", path.display()),
            None => format!("director at {} deg from x", num(t.director_deg)),
        },
        Some(ThermalDirector::AlongWalls) => format!(
            "director along the walls (the solid cells at {} deg from x)",
            num(t.director_deg)
        ),
    };
    let _ = writeln!(
        w,
        "thermal:      order {order}{smoothing}; stretch {stretch}; stress free at T_ref = {} K; \
         {director}",
        num(t.reference_temperature),
    );
    if let Some(ThicknessProfile::Linear {
        face_difference,
        points,
    }) = t.profile
    {
        let _ = writeln!(
            w,
            "              through the thickness: linear, the lit face {} (T_c - T_ref) hotter \
             than the dark face, {points} Gauss-Legendre layers",
            num(face_difference)
        );
    }
    let h = &t.heat;
    let source = match (h.power, h.intensity) {
        (Some(p), _) => format!("incident power {} W over the lit cells", num(p)),
        (None, Some(i)) => format!("incident intensity {} W/m^2 on the lit cells", num(i)),
        (None, None) => String::new(),
    };
    let fixed: Vec<String> = h
        .fixed
        .iter()
        .map(|f| format!("{} at {} K", f.set, num(f.temperature)))
        .collect();
    let _ = writeln!(
        w,
        "              heat (SI, lengths in {}): k = {} W/(m K), h_c = {} W/(m^2 K) from both \
         faces, T_inf = {} K, absorptance {}; {source}; fixed temperatures: {}",
        t.length_unit.name(),
        num(h.conductivity),
        num(h.film_coefficient),
        num(h.ambient),
        num(h.absorptance),
        if fixed.is_empty() {
            "none".to_string()
        } else {
            fixed.join(", ")
        }
    );
    if let Some((tr, heat_capacity)) = t.transient_heat() {
        let _ = writeln!(
            w,
            "              transient: {} s in {} steps ({}), rho c = {} J/(m^3 K), the shell \
             at {} output times",
            num(tr.duration),
            tr.steps,
            tr.scheme.name(),
            num(heat_capacity),
            tr.outputs
        );
    }
    s
}
