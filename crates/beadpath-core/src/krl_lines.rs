//! The KUKA KRL motion lines of a program's moves, the per-move part of
//! `beadpath.export.krl.to_krl`: `LIN {X .., Y .., Z .., A .., B .., C ..} C_DIS` to each
//! move's end, or an arc's pieces of at most 90 deg as `CIRC {X,Y,Z}, {X,Y,Z,A,B,C} C_DIS`.
//! Python writes everything around them (speeds, triggers, events, sub-programs, the
//! `.dat`) and passes in only numbers and the orientation's fixed text it formatted.
//!
//! Numbers come out as Python writes them: positions `f"{v:.{d}f}"` (Rust's fixed
//! notation rounds the exact binary value half to even, and keeps the sign of `-0`, as
//! Python's does), the tool's A angle of a heading `f"{(a + h + 180) % 360 - 180:.3f}"`
//! with Python's floored `%` ([`py_mod`]).

use crate::program_moves::ProgramMove;
use crate::robot_targets::arc_pieces;
use std::fmt::Write;

/// Python's `x % y` of floats: the remainder with the sign of `y` (`+0` or `-0` as `y`
/// when it is exact).
#[must_use]
pub fn py_mod(x: f64, y: f64) -> f64 {
    let m = x % y;
    if m == 0.0 {
        0.0_f64.copysign(y)
    } else if (y < 0.0) != (m < 0.0) {
        m + y
    } else {
        m
    }
}

/// How the frames are written.
#[derive(Clone, Debug, PartialEq)]
pub struct KrlFrames {
    /// Decimals of X, Y, Z.
    pub decimals: usize,
    /// The tool's A angle (deg) with no heading.
    pub a: f64,
    /// `a` as Python writes it (`f"{a:g}"`), for the moves without a heading.
    pub a_text: String,
    /// The rest of a full frame after A: `B ..,C ..` as Python writes it.
    pub bc_text: String,
    /// Arcs as `CIRC` (else `LIN` to their end).
    pub circ: bool,
}

/// Write `{X x,Y y,Z z` (no closing brace) with `d` decimals to `out`.
fn write_position(out: &mut String, p: [f64; 3], d: usize) {
    let _ = write!(out, "{{X {:.d$},Y {:.d$},Z {:.d$}", p[0], p[1], p[2]);
}

/// The motion lines of each move with a start, all in one text a line each, and how many
/// each move has (none for a move without a start): `headings[i]` (deg) turns the tool's
/// A angle for move `i` (empty `headings`: `a_text` throughout).
#[must_use]
pub fn krl_motions(moves: &[ProgramMove], f: &KrlFrames, headings: &[f64]) -> (String, Vec<u32>) {
    let d = f.decimals;
    let mut text = String::with_capacity(moves.len() * 64);
    let mut counts = Vec::with_capacity(moves.len());
    let mut angle = String::new();
    for (i, m) in moves.iter().enumerate() {
        if m.start.is_none() {
            counts.push(0);
            continue;
        }
        angle.clear();
        match headings.get(i) {
            Some(h) => {
                let _ = write!(angle, "{:.3}", py_mod(f.a + h + 180.0, 360.0) - 180.0);
            }
            None => angle.push_str(&f.a_text),
        }
        let full = |text: &mut String, p: [f64; 3]| {
            write_position(text, p, d);
            let _ = write!(text, ",A {angle},{}}} C_DIS", f.bc_text);
        };
        match m.arc {
            Some(arc) if f.circ => {
                let pieces = arc_pieces(&arc, m.end[2]);
                for (via, to) in &pieces {
                    if !text.is_empty() {
                        text.push('\n');
                    }
                    text.push_str("CIRC ");
                    write_position(&mut text, *via, d);
                    text.push_str("}, ");
                    full(&mut text, *to);
                }
                counts.push(u32::try_from(pieces.len()).unwrap_or(u32::MAX));
            }
            _ => {
                if !text.is_empty() {
                    text.push('\n');
                }
                text.push_str("LIN ");
                full(&mut text, m.end);
                counts.push(1);
            }
        }
    }
    (text, counts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(circ: bool) -> KrlFrames {
        KrlFrames {
            decimals: 2,
            a: 0.0,
            a_text: "0".into(),
            bc_text: "B 90,C 0".into(),
            circ,
        }
    }

    fn line(a: Option<[f64; 3]>, b: [f64; 3]) -> ProgramMove {
        ProgramMove::straight(true, a, b)
    }

    #[test]
    fn python_modulo_takes_the_divisors_sign() {
        assert_eq!(py_mod(-190.0, 360.0), 170.0);
        assert_eq!(py_mod(540.0, 360.0), 180.0);
        assert!(py_mod(-360.0, 360.0).is_sign_positive());
        assert_eq!(py_mod(5.0, -360.0), -355.0);
    }

    #[test]
    fn lines_and_headings_are_written_like_python() {
        let moves = [
            line(None, [1.0, 2.0, 3.0]),
            line(Some([0.0; 3]), [0.125, -0.001, 1e6]),
        ];
        let (text, counts) = krl_motions(&moves, &frames(false), &[]);
        assert_eq!(counts, vec![0, 1]);
        assert_eq!(text, "LIN {X 0.12,Y -0.00,Z 1000000.00,A 0,B 90,C 0} C_DIS");
        let (text, _) = krl_motions(&moves, &frames(false), &[0.0, 190.0]);
        assert!(text.contains(",A -170.000,"), "{text}");
    }

    #[test]
    fn a_half_circle_is_two_circ_pieces() {
        let m = ProgramMove::half_circle(5.0);
        let (text, counts) = krl_motions(&[m], &frames(true), &[]);
        assert_eq!(counts, vec![2]);
        let lines: Vec<&str> = text.split('\n').collect();
        assert!(lines[0].starts_with("CIRC {X 0.71,Y 0.71,Z 5.00}, {X 0.00,Y 1.00,Z 5.00,A 0"));
        let (_, counts) = krl_motions(&[m], &frames(false), &[]);
        assert_eq!(counts, vec![1]);
    }
}
