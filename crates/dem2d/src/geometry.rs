//! Plane geometry of polylines and disc pairs, with no knowledge of the world: which side of a
//! polyline a point is on, the normal of its nearest segment, polyline checks, and where two
//! discs touch.
//!
//! Sides. Walking the polyline from its first point to its last, side 2 (bit set) is on the
//! left and side 1 (bit clear) on the right: for a profile y(x) given with increasing x, side 2
//! is above. The joint normal n_j of a segment is its unit left normal, so it points into side 2.
//! A point's side is decided at its nearest point q on the polyline: inside a segment, by the
//! sign of (p - q) . n_segment; at an interior vertex, by the sign of (p - q) . (n_before +
//! n_after) (the angle-weighted pseudo-normal, which is right on both the convex and the concave
//! side of a corner); at either end of the polyline, by the end segment's normal. A point exactly
//! on the polyline (or on the extension of an end segment) is on side 1. Ties between segments
//! go to the lower-numbered one.

use crate::error::{Error, Result};
use crate::particles::Particles;

#[inline]
pub(crate) fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

#[inline]
pub(crate) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Unit left normal of segment i.
#[inline]
fn left_normal(pts: &[[f64; 2]], i: usize) -> [f64; 2] {
    let e = sub(pts[i + 1], pts[i]);
    let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
    [-e[1] / l, e[0] / l]
}

/// Nearest segment to `p` and the parameter t in [0, 1] of the nearest point on it.
fn nearest(pts: &[[f64; 2]], p: [f64; 2]) -> (usize, f64) {
    let mut best = (0, 0.0, f64::INFINITY);
    for i in 0..pts.len() - 1 {
        let e = sub(pts[i + 1], pts[i]);
        let w = sub(p, pts[i]);
        let t = ((w[0] * e[0] + w[1] * e[1]) / (e[0] * e[0] + e[1] * e[1])).clamp(0.0, 1.0);
        let d = [w[0] - t * e[0], w[1] - t * e[1]];
        let d2 = d[0] * d[0] + d[1] * d[1];
        if d2 < best.2 {
            best = (i, t, d2);
        }
    }
    (best.0, best.1)
}

/// Whether `p` lies on side 2 (left) of the polyline; see the module header for the rule.
pub fn side_of(pts: &[[f64; 2]], p: [f64; 2]) -> bool {
    let (i, t) = nearest(pts, p);
    let last = pts.len() - 2;
    let n = if t <= 0.0 && i > 0 {
        let (a, b) = (left_normal(pts, i - 1), left_normal(pts, i));
        [a[0] + b[0], a[1] + b[1]]
    } else if t >= 1.0 && i < last {
        let (a, b) = (left_normal(pts, i), left_normal(pts, i + 1));
        [a[0] + b[0], a[1] + b[1]]
    } else {
        left_normal(pts, i)
    };
    let e = sub(pts[i + 1], pts[i]);
    let q = [pts[i][0] + t * e[0], pts[i][1] + t * e[1]];
    let w = sub(p, q);
    w[0] * n[0] + w[1] * n[1] > 0.0
}

/// Unit normal (into side 2) of the segment nearest `p`.
pub fn normal_at(pts: &[[f64; 2]], p: [f64; 2]) -> [f64; 2] {
    left_normal(pts, nearest(pts, p).0)
}

/// Whether closed segments p1-p2 and q1-q2 share a point.
fn segments_meet(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let (d1, d2) = (
        cross(sub(p2, p1), sub(q1, p1)),
        cross(sub(p2, p1), sub(q2, p1)),
    );
    let (d3, d4) = (
        cross(sub(q2, q1), sub(p1, q1)),
        cross(sub(q2, q1), sub(p2, q1)),
    );
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching or collinear overlap: an endpoint lies on the other segment.
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2], d: f64| {
        d == 0.0
            && c[0] >= a[0].min(b[0])
            && c[0] <= a[0].max(b[0])
            && c[1] >= a[1].min(b[1])
            && c[1] <= a[1].max(b[1])
    };
    on(p1, p2, q1, d1) || on(p1, p2, q2, d2) || on(q1, q2, p1, d3) || on(q1, q2, p2, d4)
}

/// Check a joint polyline: at least 2 finite points, no zero-length segment, no self-intersection.
pub fn validate_polyline(pts: &[[f64; 2]]) -> Result<()> {
    let field = "joint polyline";
    if pts.len() < 2 {
        return Err(Error::invalid(
            field,
            format!("needs at least 2 points, got {}", pts.len()),
        ));
    }
    for (i, p) in pts.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(Error::invalid(
                format!("{field}[{i}]"),
                format!("({}, {}) is not a finite point", p[0], p[1]),
            ));
        }
    }
    let s = pts.len() - 1;
    for i in 0..s {
        if pts[i] == pts[i + 1] {
            return Err(Error::invalid(
                field,
                format!("segment {i} (points {i} and {}) has zero length", i + 1),
            ));
        }
    }
    for i in 0..s {
        let ei = sub(pts[i + 1], pts[i]);
        if i + 1 < s {
            // Neighbours share a point by construction; they must not fold back onto each other.
            let ej = sub(pts[i + 2], pts[i + 1]);
            if cross(ei, ej) == 0.0 && ei[0] * ej[0] + ei[1] * ej[1] < 0.0 {
                return Err(Error::invalid(
                    field,
                    format!("segment {} doubles back over segment {i}", i + 1),
                ));
            }
        }
        for j in i + 2..s {
            if segments_meet(pts[i], pts[i + 1], pts[j], pts[j + 1]) {
                return Err(Error::invalid(
                    field,
                    format!("segments {i} and {j} intersect: a joint must not cross itself"),
                ));
            }
        }
    }
    Ok(())
}

/// The contact point of a pair, as the force pass and the crack log place it: on the line of
/// centres, halfway into the overlap.
pub(crate) fn contact_point(p: &Particles, a: usize, b: usize) -> [f64; 2] {
    let (dx, dy) = (p.x[b] - p.x[a], p.y[b] - p.y[a]);
    let d = (dx * dx + dy * dy).sqrt().max(f64::MIN_POSITIVE);
    let la = p.r[a] - 0.5 * (p.r[a] + p.r[b] - d);
    [p.x[a] + la * dx / d, p.y[a] + la * dy / d]
}

/// Arc length of a polyline.
pub fn arc_length(pts: &[[f64; 2]]) -> f64 {
    pts.windows(2)
        .map(|s| {
            let e = sub(s[1], s[0]);
            (e[0] * e[0] + e[1] * e[1]).sqrt()
        })
        .sum()
}
