//! Height profiles along a closing line, and following one surface along a profile to its edges.

use super::BaselinePredictor;

impl BaselinePredictor {
    /// Follows one surface along a height profile from `start` both ways; returns each end
    /// (index, drop past it) or `None` when an end is blocked. An end is passable when the next
    /// point seen (past any unseen stretch: shadows, steep sides) is deeper by at least
    /// `edge_min_depth + edge_clearance` (room for a fingertip); it is blocked when the surface
    /// rises, drops too little for a fingertip, or is never seen again within the jaw's reach
    /// (a cloud border is no edge).
    pub(super) fn follow(&self, strip: &[(f64, f64)], start: usize) -> Option<[(usize, f64); 2]> {
        let c = &self.config;
        let max_width = c.max_opening - c.width_margin;
        let min_drop = c.edge_min_depth + c.edge_clearance;
        let walk = |step: isize| -> Option<(usize, f64)> {
            let mut at = start;
            loop {
                let next = at as isize + step;
                if next < 0 || next as usize >= strip.len() {
                    // Nothing seen up to the jaw's reach: a cloud border, not an edge.
                    return None;
                }
                let (prev, cand) = (strip[at], strip[next as usize]);
                let rise = prev.1 - cand.1;
                let continues = rise.abs() <= c.edge_step;
                // A gap with the surface going on at the same depth is a hole in it, not an end.
                if !continues {
                    return (-rise >= min_drop).then_some((at, -rise));
                }
                if (cand.0 - strip[start].0).abs() > max_width {
                    return None;
                }
                at = next as usize;
            }
        };
        Some([walk(-1)?, walk(1)?])
    }
}

/// The height profile of `near` (depth, e1, e2 about the seed, all within `reach` of it) along
/// a closing line: the points in a strip `half_h` wide at `offset` across the line (direction
/// cos, sin in the e1-e2 plane), binned every `bin` along it, each bin keeping its point nearest
/// the sensor (the surface a finger meets first) as (position along the line, depth), in line
/// order.
pub(super) fn profile(
    near: &[[f64; 3]],
    cos: f64,
    sin: f64,
    offset: f64,
    half_h: f64,
    bin: f64,
    reach: f64,
) -> Vec<(f64, f64)> {
    // The points in the strip, gathered without a branch per point: most lie outside it.
    let mut inside = vec![0_u32; near.len()];
    let mut count = 0;
    for (k, &[_, u, w]) in near.iter().enumerate() {
        inside[count] = k as u32;
        count += usize::from((cos * w - sin * u - offset).abs() < half_h);
    }
    // Bins indexed from the most negative position possible: a dense array, no hashing. Bin b
    // holds the positions that round to b + first bins; positions are at least first + 1 bins,
    // so the shifted value is positive and the cast floors it.
    let first = -(reach / bin).round() as i64 - 1;
    let len = (2 * (-first) + 1).max(1) as usize;
    let (inv, shift) = (1.0 / bin, 0.5 - first as f64);
    let mut bins = vec![(0.0, f64::INFINITY); len];
    for &k in &inside[..count] {
        let [x, u, w] = near[k as usize];
        let y = cos * u + sin * w;
        let b = ((y * inv + shift) as usize).min(len - 1);
        if x < bins[b].1 {
            bins[b] = (y, x);
        }
    }
    bins.into_iter().filter(|b| b.1.is_finite()).collect()
}
