//! The pump's lead and lag in a G-code program: the moves split where the pump is
//! switched, on a packed move table ([`crate::program_moves`]), as
//! `beadpath.export.events` describes (*pump events*).
//!
//! For each bead (a run of printing moves) the pump goes on `lead` mm of travel before
//! the bead's first move (walking back over the travels just before it; where they are
//! shorter, at the first of them, and the lead is what they measure) and off `lag` mm
//! before its end (at its start when the bead is shorter). A move the point falls inside
//! is cut there in two moves that join; the event sits before the second. Lengths are
//! in space (a lift counts its height) and computed as Python computes them
//! ([`crate::py_norm`]), so the cuts fall on the same bits as the exporter's Python did.

use crate::program_moves::COLUMNS;
use crate::py_norm::{py_dist3, py_hypot};

/// A pump event: switched on (true) or off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpEvent {
    /// The move it comes before (the table's length: after the last).
    pub before: usize,
    /// True: on; false: off.
    pub on: bool,
    /// How far ahead of the bead's start (on) or end (off) it is (mm).
    pub ahead: f64,
}

/// The table with its moves split, the events, and how many beads had less travel
/// before them than the lead.
#[derive(Clone, Debug, PartialEq)]
pub struct PumpSplit {
    /// The new packed table.
    pub table: Vec<f64>,
    /// The events, in order.
    pub events: Vec<PumpEvent>,
    /// Beads whose travel before them is shorter than the lead.
    pub short: usize,
}

fn row(t: &[f64], i: usize) -> &[f64] {
    &t[i * COLUMNS..(i + 1) * COLUMNS]
}

fn prints(r: &[f64]) -> bool {
    r[0] == 1.0
}

fn has_start(r: &[f64]) -> bool {
    r[1] == 1.0
}

/// A move's length in space: 0 without a start; an arc's with its rise.
#[must_use]
pub fn move_length(r: &[f64]) -> f64 {
    if !has_start(r) {
        0.0
    } else if r[8] == 1.0 {
        py_hypot(r[11] * r[13].abs(), r[7] - r[4])
    } else {
        py_dist3([r[2], r[3], r[4]], [r[5], r[6], r[7]])
    }
}

/// The runs of printing moves: `(first, last)`.
#[must_use]
pub fn bead_runs(t: &[f64]) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for i in 0..t.len() / COLUMNS {
        if !prints(row(t, i)) {
            continue;
        }
        match out.last_mut() {
            Some(run) if run.1 + 1 == i => run.1 = i,
            _ => out.push((i, i)),
        }
    }
    out
}

/// Where the path is `distance` before move `index`'s start, over the moves of `kind`
/// just before it: `(move, fraction)`, or `None` when they are shorter.
fn at_distance_before(t: &[f64], index: usize, distance: f64, print: bool) -> Option<(usize, f64)> {
    let mut left = distance;
    let mut j = index;
    while j > 0 {
        let r = row(t, j - 1);
        if prints(r) != print || !has_start(r) {
            break;
        }
        let d = move_length(r);
        if d >= left && d > 0.0 {
            return Some((j - 1, 1.0 - left / d));
        }
        left -= d;
        j -= 1;
    }
    None
}

fn chain_start(t: &[f64], index: usize, print: bool) -> usize {
    let mut j = index;
    while j > 0 {
        let r = row(t, j - 1);
        if prints(r) != print || !has_start(r) {
            break;
        }
        j -= 1;
    }
    j
}

/// Move `r` cut at fraction `f` of its length: two rows that join.
fn split(r: &[f64], f: f64) -> ([f64; COLUMNS], [f64; COLUMNS]) {
    let mut a = [0.0; COLUMNS];
    a.copy_from_slice(r);
    let mut b = a;
    let (s, e) = ([r[2], r[3], r[4]], [r[5], r[6], r[7]]);
    let mid = if r[8] == 1.0 {
        let (cx, cy, rad, start, sweep) = (r[9], r[10], r[11], r[12], r[13]);
        let first = sweep * f;
        a[13] = first;
        b[12] = start + sweep * f;
        b[13] = sweep * (1.0 - f);
        a[18] = rad * a[13].abs();
        b[18] = rad * b[13].abs();
        let ang = start + 1.0 * first;
        [
            cx + rad * ang.cos(),
            cy + rad * ang.sin(),
            s[2] + f * (e[2] - s[2]),
        ]
    } else {
        let m = [
            s[0] + f * (e[0] - s[0]),
            s[1] + f * (e[1] - s[1]),
            s[2] + f * (e[2] - s[2]),
        ];
        a[18] = py_hypot(m[0] - s[0], m[1] - s[1]);
        b[18] = py_hypot(e[0] - m[0], e[1] - m[1]);
        m
    };
    a[5..8].copy_from_slice(&mid);
    b[2..5].copy_from_slice(&mid);
    (a, b)
}

/// Split the moves of table `t` for the pump's `lead` and `lag` (mm, >= 0; see the
/// module docs).
#[must_use]
pub fn split_for_pump(t: &[f64], lead: f64, lag: f64) -> PumpSplit {
    let n = t.len() / COLUMNS;
    // move -> (fraction, order, on, mm)
    let mut cuts: Vec<(usize, f64, usize, bool, f64)> = Vec::new();
    let mut short = 0;
    let mut order = 0;
    for (first, last) in bead_runs(t) {
        let found = if lead > 0.0 {
            at_distance_before(t, first, lead, false)
        } else {
            None
        };
        let (at, ahead) = match found {
            Some(at) => (at, lead),
            None => {
                if lead > 0.0 {
                    short += 1;
                }
                let from = if lead > 0.0 {
                    chain_start(t, first, false)
                } else {
                    first
                };
                let mut sum = 0.0;
                for i in from..first {
                    sum += move_length(row(t, i));
                }
                ((from, 0.0), sum)
            }
        };
        cuts.push((at.0, at.1, order, true, ahead));
        order += 1;
        let found = if lag > 0.0 {
            at_distance_before(t, last + 1, lag, true)
        } else {
            None
        };
        let at = found.unwrap_or(if lag > 0.0 {
            (first, 0.0)
        } else {
            (last + 1, 0.0)
        });
        cuts.push((at.0, at.1, order, false, lag));
        order += 1;
    }
    // by move, then fraction, then order (as Python sorts its tuples)
    cuts.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut out: Vec<f64> = Vec::with_capacity(t.len() + cuts.len() * COLUMNS);
    let mut events = Vec::with_capacity(cuts.len());
    let mut c = 0;
    for i in 0..=n {
        let mut rest: Option<[f64; COLUMNS]> = (i < n).then(|| {
            let mut r = [0.0; COLUMNS];
            r.copy_from_slice(row(t, i));
            r
        });
        let mut done = 0.0;
        while c < cuts.len() && cuts[c].0 == i {
            let (_, f, _, on, ahead) = cuts[c];
            c += 1;
            let count = out.len() / COLUMNS;
            match rest {
                Some(r) if f > 1e-12 && f < 1.0 - 1e-12 => {
                    let local = (f - done) / (1.0 - done);
                    let (a, b) = split(&r, local);
                    out.extend_from_slice(&a);
                    events.push(PumpEvent {
                        before: count + 1,
                        on,
                        ahead,
                    });
                    rest = Some(b);
                    done = f;
                }
                _ => {
                    let mut before = count;
                    if let Some(r) = rest {
                        if f >= 1.0 - 1e-12 {
                            out.extend_from_slice(&r);
                            rest = None;
                            before += 1;
                        }
                    }
                    events.push(PumpEvent { before, on, ahead });
                }
            }
        }
        if let Some(r) = rest {
            out.extend_from_slice(&r);
        }
    }
    PumpSplit {
        table: out,
        events,
        short,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mv(print: bool, s: [f64; 3], e: [f64; 3]) -> Vec<f64> {
        let mut r = vec![0.0; COLUMNS];
        r[0] = f64::from(u8::from(print));
        r[1] = 1.0;
        r[2..5].copy_from_slice(&s);
        r[5..8].copy_from_slice(&e);
        r[18] = py_hypot(e[0] - s[0], e[1] - s[1]);
        r
    }

    #[test]
    fn lead_and_lag_cut_the_moves_where_the_pump_switches() {
        let mut t = mv(false, [0.0, 0.0, 0.0], [10.0, 0.0, 0.0]);
        t.extend(mv(true, [10.0, 0.0, 0.0], [30.0, 0.0, 0.0]));
        t.extend(mv(false, [30.0, 0.0, 0.0], [30.0, 5.0, 0.0]));
        let s = split_for_pump(&t, 4.0, 5.0);
        assert_eq!(s.table.len() / COLUMNS, 5);
        let ev: Vec<(usize, bool)> = s.events.iter().map(|e| (e.before, e.on)).collect();
        assert_eq!(ev, vec![(1, true), (3, false)]);
        assert_eq!(s.table[5], 6.0); // the travel cut 4 mm before the bead
        assert_eq!(s.table[2 * COLUMNS + 5], 25.0); // the bead cut 5 mm before its end
        assert_eq!(s.short, 0);
        // a lead longer than the travel: on where the travel begins, its length the lead
        let s = split_for_pump(&t, 40.0, 0.0);
        assert_eq!(
            (s.short, s.events[0].before, s.events[0].ahead),
            (1, 0, 10.0)
        );
        assert_eq!((s.events[1].before, s.events[1].on), (2, false));
        assert_eq!(bead_runs(&t), vec![(1, 1)]);
    }
}
