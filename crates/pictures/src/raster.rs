//! Element-exact rasterisation of the pattern pictures: which pixels (by their centres) each
//! element polygon covers, in pixel coordinates, without seams or overlaps between
//! neighbours; and the band of pixels just outside the covered region that the pattern
//! picture draws as the domain's outline.

/// The pixels within `thickness` pixels (8-neighbourhood steps) outside the covered region
/// of `raster` (`w` × `h`, row by row): the outline band, the covered pixels left untouched.
pub(crate) fn outline_pixels(
    raster: &[Option<u8>],
    w: usize,
    h: usize,
    thickness: usize,
) -> Vec<bool> {
    let mut inside: Vec<bool> = raster.iter().map(|v| v.is_some()).collect();
    let mut out = vec![false; w * h];
    for _ in 0..thickness {
        let mut grow = Vec::new();
        for r in 0..h {
            for c in 0..w {
                if inside[r * w + c] {
                    continue;
                }
                let mut near = false;
                for dr in -1i64..=1 {
                    for dc in -1i64..=1 {
                        let (rr, cc) = (r as i64 + dr, c as i64 + dc);
                        if rr >= 0
                            && cc >= 0
                            && (rr as usize) < h
                            && (cc as usize) < w
                            && inside[rr as usize * w + cc as usize]
                        {
                            near = true;
                        }
                    }
                }
                if near {
                    grow.push(r * w + c);
                }
            }
        }
        for i in grow {
            inside[i] = true;
            out[i] = true;
        }
    }
    out
}

/// Grey levels (0..=255) of the pixels whose centres lie in an element (None elsewhere);
/// `polys` in pixel coordinates. The crossing rule with half-open spans is consistent on
/// shared edges, so adjacent elements leave neither gaps nor overlaps.
pub(crate) fn rasterise(
    polys: &[Vec<(f64, f64)>],
    level: &[f64],
    w: u32,
    h: u32,
) -> Vec<Option<u8>> {
    let mut raster: Vec<Option<u8>> = vec![None; (w as usize) * (h as usize)];
    for (e, pix) in polys.iter().enumerate() {
        let (mut cmin, mut cmax, mut rmin, mut rmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(c, r) in pix {
            cmin = cmin.min(c);
            cmax = cmax.max(c);
            rmin = rmin.min(r);
            rmax = rmax.max(r);
        }
        let c0 = (cmin - 0.5).ceil().max(0.0) as i64;
        let c1 = ((cmax - 0.5).floor() as i64).min(w as i64 - 1);
        let r0 = (rmin - 0.5).ceil().max(0.0) as i64;
        let r1 = ((rmax - 0.5).floor() as i64).min(h as i64 - 1);
        let grey = (level[e].clamp(0.0, 1.0) * 255.0).round() as u8;
        let mut xs: Vec<f64> = Vec::new();
        for r in r0..=r1 {
            let yc = r as f64 + 0.5;
            xs.clear();
            for i in 0..pix.len() {
                let (mut xa, mut ya) = pix[i];
                let (mut xb, mut yb) = pix[(i + 1) % pix.len()];
                if (ya > yc) != (yb > yc) {
                    // The same arithmetic whichever way round the edge is walked, so that
                    // the two elements sharing it agree exactly on the crossing.
                    if (ya, xa) > (yb, xb) {
                        std::mem::swap(&mut xa, &mut xb);
                        std::mem::swap(&mut ya, &mut yb);
                    }
                    xs.push(xa + (yc - ya) / (yb - ya) * (xb - xa));
                }
            }
            xs.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
            for pair in xs.chunks(2) {
                if pair.len() < 2 {
                    break;
                }
                // Pixel centres c + 0.5 in [pair[0], pair[1]).
                let ca = ((pair[0] - 0.5).ceil() as i64).max(c0);
                let cb = (((pair[1] - 0.5).ceil() as i64) - 1).min(c1);
                for c in ca..=cb {
                    raster[(r as usize) * (w as usize) + c as usize] = Some(grey);
                }
            }
        }
    }
    raster
}
