//! The per-move numbers of a robot program: the nozzle's heading along the path
//! (`orientation.mode: tangent`, [`tangent_headings`]) and the RAPID robtargets of each
//! move ([`rapid_targets`]), the numeric part of `beadpath.export.events._headings` and
//! `beadpath.export.rapid.to_rapid`. Python writes the statements around them (speeds,
//! zones, triggers, events) from these texts.
//!
//! Every number comes out with the bits Python computes: degrees and radians with
//! CPython's constants (`180 / pi`, `pi / 180`), lengths by [`crate::py_norm`], `round`
//! half to even, the trigonometry of the C library both call, and the text in fixed
//! notation (Rust's `{:.d}` rounds the exact binary value half to even, as Python's
//! does).

use crate::gcode_lines::number;
use crate::program_moves::{MoveArc, ProgramMove};
use crate::py_norm::py_hypot;
use std::f64::consts::PI;
use std::fmt::Write;

/// CPython's `math.degrees` factor.
const RAD_TO_DEG: f64 = 180.0 / PI;
/// CPython's `math.radians` factor.
const DEG_TO_RAD: f64 = PI / 180.0;

/// The direction (deg) of a move's path at its end (or its start); `None` for a move
/// without a start or without length (at most 1e-9 mm).
#[must_use]
pub fn move_heading(m: &ProgramMove, end: bool) -> Option<f64> {
    let start = m.start?;
    if let Some(arc) = m.arc {
        let ang = arc.start + if end { arc.sweep } else { 0.0 };
        let t = ang + if arc.sweep > 0.0 { PI / 2.0 } else { -PI / 2.0 };
        return Some(t.sin().atan2(t.cos()) * RAD_TO_DEG);
    }
    let (dx, dy) = (m.end[0] - start[0], m.end[1] - start[1]);
    if py_hypot(dx, dy) <= 1e-9 {
        return None;
    }
    Some(dy.atan2(dx) * RAD_TO_DEG)
}

/// `h` plus a whole number of turns, nearest `current`.
fn unwind(h: f64, current: f64) -> f64 {
    h + 360.0 * ((current - h) / 360.0).round_ties_even()
}

/// The nozzle's heading (deg, unwound: no jump of 360) at each move's end, and the turns
/// in place `(before move, heading)`: a printing move whose start turns the nozzle more
/// than `max_step` deg from where it points (or that starts a bead) turns it first.
/// `offset` (deg) is added to the path's direction; travels keep the heading.
#[must_use]
pub fn tangent_headings(
    moves: &[ProgramMove],
    offset: f64,
    max_step: f64,
) -> (Vec<f64>, Vec<(usize, f64)>) {
    let h0 = moves
        .iter()
        .find(|m| m.print)
        .and_then(|m| move_heading(m, false));
    // Python's `(h0 or 0.0)`: a heading of -0 starts from +0
    let mut current = h0.filter(|h| *h != 0.0).unwrap_or(0.0) + offset;
    let mut out = Vec::with_capacity(moves.len());
    let mut turns = Vec::new();
    let mut prev_print = false;
    for (i, m) in moves.iter().enumerate() {
        if m.print {
            if let Some(start) = move_heading(m, false) {
                let want = unwind(start + offset, current);
                if !prev_print || (want - current).abs() > max_step {
                    if (want - current).abs() > 1e-9 {
                        turns.push((i, want));
                    }
                    current = want;
                }
            }
            if let Some(end) = move_heading(m, true) {
                current = unwind(end + offset, current);
            }
        }
        out.push(current);
        prev_print = m.print;
    }
    (out, turns)
}

/// The orientation `q` (scalar first) turned by `heading` deg about the work object's z.
#[must_use]
pub fn turned(q: [f64; 4], heading: f64) -> [f64; 4] {
    let h = heading * DEG_TO_RAD / 2.0;
    let (w1, z1) = (h.cos(), h.sin());
    let [w2, x2, y2, z2] = q;
    [
        w1 * w2 - z1 * z2,
        w1 * x2 - z1 * y2,
        w1 * y2 + z1 * x2,
        w1 * z2 + z1 * w2,
    ]
}

/// `q` as RAPID writes it: each component with at most 6 decimals, trailing zeros
/// dropped, `-0` as `0`, joined by commas.
#[must_use]
pub fn quaternion_text(q: [f64; 4]) -> String {
    q.map(|v| number(v, 6)).join(",")
}

/// Write `x` with `d` decimals to `out`, `0` for a value that reads back as zero
/// (`-0.000`): Python's `"0" if float(s) == 0 else s` of `s = f"{x:.{d}f}"`.
fn write_coordinate(out: &mut String, x: f64, d: usize) {
    let at = out.len();
    let _ = write!(out, "{x:.d$}");
    // reads back as zero: fixed notation of nothing but zeros (and a sign)
    if out.as_bytes()[at..]
        .iter()
        .all(|b| matches!(b, b'0' | b'.' | b'-'))
    {
        out.truncate(at);
        out.push('0');
    }
}

/// Write one robtarget to `out`: position with `d` decimals, the orientation text `q`,
/// no external axes.
fn write_robtarget(out: &mut String, p: [f64; 3], q: &str, d: usize) {
    out.push_str("[[");
    for (k, v) in p.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        write_coordinate(out, *v, d);
    }
    out.push_str("],[");
    out.push_str(q);
    out.push_str("],[0,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]]");
}

/// An arc cut into pieces of at most 90 deg, each as (via point, end point) at height
/// `z`: `beadpath.export.rapid._arc_pieces`, for RAPID's `MoveC` and KRL's `CIRC`.
#[must_use]
pub fn arc_pieces(arc: &MoveArc, z: f64) -> Vec<([f64; 3], [f64; 3])> {
    let n = ((arc.sweep.abs() / (PI / 2.0) - 1e-12).ceil()).max(1.0) as usize;
    (0..n)
        .map(|k| {
            let mid = arc.point((k as f64 + 0.5) / n as f64);
            let end = arc.point((k + 1) as f64 / n as f64);
            ([mid.0, mid.1, z], [end.0, end.1, z])
        })
        .collect()
}

/// The robtargets each move goes to, one per line of the text, and how many each move
/// has: `[end]`, or with `movec` an arc's pieces of at most 90 deg as `via, end, via,
/// end, ...` (at the arc's end height); none for a lift from an unknown position (no
/// start, no x). Positions with `decimals` decimals; the orientation `q` turned by
/// `headings[i]` about z (empty `headings`: `q` throughout).
#[must_use]
pub fn rapid_targets(
    moves: &[ProgramMove],
    decimals: usize,
    q: [f64; 4],
    headings: &[f64],
    movec: bool,
) -> (String, Vec<u32>) {
    let fixed = quaternion_text(q);
    // the last heading's text: consecutive moves mostly share their heading
    let mut last: Option<(u64, String)> = None;
    let mut text = String::with_capacity(moves.len() * 80);
    let mut counts = Vec::with_capacity(moves.len());
    for (i, m) in moves.iter().enumerate() {
        if m.start.is_none() && m.end[0].is_nan() {
            counts.push(0);
            continue;
        }
        let qt = match headings.get(i) {
            Some(h) => {
                if last.as_ref().is_none_or(|(bits, _)| *bits != h.to_bits()) {
                    last = Some((h.to_bits(), quaternion_text(turned(q, *h))));
                }
                last.as_ref().map_or("", |(_, t)| t.as_str())
            }
            None => fixed.as_str(),
        };
        let mut put = |p: [f64; 3]| {
            if !text.is_empty() {
                text.push('\n');
            }
            write_robtarget(&mut text, p, qt, decimals);
        };
        match m.arc {
            Some(arc) if movec && m.start.is_some() => {
                let pieces = arc_pieces(&arc, m.end[2]);
                for (via, end) in &pieces {
                    put(*via);
                    put(*end);
                }
                counts.push(u32::try_from(2 * pieces.len()).unwrap_or(u32::MAX));
            }
            _ => {
                put(m.end);
                counts.push(1);
            }
        }
    }
    (text, counts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(print: bool, a: [f64; 3], b: [f64; 3]) -> ProgramMove {
        ProgramMove::straight(print, Some(a), b)
    }

    #[test]
    fn coordinates_and_quaternions_are_written_like_python() {
        let c = |x: f64, d: usize| {
            let mut s = String::from("x");
            write_coordinate(&mut s, x, d);
            s
        };
        assert_eq!(c(-0.0001, 3), "x0");
        assert_eq!(c(2.5, 0), "x2");
        assert_eq!(c(1.0, 3), "x1.000");
        assert_eq!(quaternion_text([1.0, -0.0, 0.5, 1e-7]), "1,0,0.5,0");
        let q = turned([0.0, 0.0, 1.0, 0.0], 90.0);
        assert_eq!(quaternion_text(q), "0,-0.707107,0.707107,0");
    }

    #[test]
    fn headings_follow_the_path_and_turn_at_corners() {
        let moves = [
            line(false, [0.0, 0.0, 0.0], [10.0, 0.0, 0.0]),
            line(true, [10.0, 0.0, 0.0], [20.0, 0.0, 0.0]),
            line(true, [20.0, 0.0, 0.0], [20.0, 10.0, 0.0]),
            line(true, [20.0, 10.0, 0.0], [20.0, 10.0, 0.0]),
        ];
        let (h, turns) = tangent_headings(&moves, 0.0, 5.0);
        assert_eq!(h, vec![0.0, 0.0, 90.0, 90.0]);
        assert_eq!(turns, vec![(2, 90.0)]);
    }

    #[test]
    fn a_half_circle_is_two_movec_pieces() {
        let m = ProgramMove::half_circle(5.0);
        let (text, counts) = rapid_targets(&[m], 1, [1.0, 0.0, 0.0, 0.0], &[], true);
        assert_eq!(counts, vec![4]);
        let lines: Vec<&str> = text.split('\n').collect();
        assert!(
            lines[3].starts_with("[[-1.0,0,5.0],[1,0,0,0]"),
            "{}",
            lines[3]
        );
        let (text, counts) = rapid_targets(&[m], 1, [1.0, 0.0, 0.0, 0.0], &[], false);
        assert_eq!((text.split('\n').count(), counts), (1, vec![1]));
    }
}
