//! The timing of a whole print program: its moves cut into runs of one kind, each run
//! timed from rest to rest by [`crate::timing::profile`], each lift (a vertical move) as
//! a straight move of its height at the travel limits; per move its time, per run its
//! time and the figures of its bead (the slowest inner speed, the length below 90 % of
//! the print speed), per leg the printing time.
//!
//! The rules are those of `beadpath.export.timing.program_timing` (see its docs): a run
//! goes on while the kind stays and each move starts exactly where the last ended; arcs
//! are timed along their circumscribed chords ([`crate::arc_chords`]) with the arc's
//! radius for the centripetal limit. Sums over chords are taken the way numpy's `sum`
//! takes them ([`pairwise_sum`]), so the figures match a numpy computation bit for bit.

use crate::arc_chords::arc_chords;
use crate::geometry::Point;
use crate::program_moves::ProgramMove;
use crate::timing::{profile, Limits};

/// Most chords one program may be timed along (arcs of a huge radius at a tiny
/// tolerance would otherwise ask for unbounded memory).
pub const MAX_CHORDS: usize = 20_000_000;

/// The speeds and limits a program is timed under.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgramLimits {
    /// Print speed (mm/s).
    pub print_speed: f64,
    /// Travel speed (mm/s).
    pub travel_speed: f64,
    /// The machine's limits; `v_max` is replaced by the run's speed.
    pub limits: Limits,
    /// The arc tolerance of the chords (mm).
    pub tolerance: f64,
}

/// One run of moves of one kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunTiming {
    /// True for a print run.
    pub print: bool,
    /// Its first move.
    pub first: usize,
    /// How many moves it has.
    pub moves: usize,
    /// Its time (s): the lifts' first, then the profile's.
    pub time: f64,
    /// The layer of its first move.
    pub layer: i64,
    /// True when it has moves in the plane (a profile was run).
    pub profiled: bool,
    /// The slowest entry speed of its chords after the first (NaN: fewer than two).
    pub inner_min: f64,
    /// Length (mm) below 90 % of the run's speed, summed over its chords.
    pub slow: f64,
    /// Length (mm) of its chords.
    pub length: f64,
}

/// A program's timing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProgramTiming {
    /// Per move, its time (s).
    pub per_move: Vec<f64>,
    /// The runs in order.
    pub runs: Vec<RunTiming>,
    /// The printing time per leg (s), legs in the order they are first printed.
    pub per_leg: Vec<(i64, f64)>,
}

/// What stops a program from being timed.
#[derive(Clone, Debug, PartialEq)]
pub enum TimingProblem {
    /// A move's arc radius is not > 0 (the move's index and the radius).
    Radius(usize, f64),
    /// The chords would be more than [`MAX_CHORDS`] (the move where the count passes it).
    TooManyChords(usize),
}

/// The sum of `values` as numpy's `sum` of a float64 array computes it: pairwise, with
/// eight partial sums in blocks of up to 128.
#[must_use]
pub fn pairwise_sum(values: &[f64]) -> f64 {
    let n = values.len();
    if n < 8 {
        let mut res = 0.0;
        for v in values {
            res += v;
        }
        res
    } else if n <= 128 {
        let mut r = [0.0; 8];
        r.copy_from_slice(&values[..8]);
        let mut i = 8;
        while i < n - n % 8 {
            for (j, rj) in r.iter_mut().enumerate() {
                *rj += values[i + j];
            }
            i += 8;
        }
        let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for v in &values[i..] {
            res += v;
        }
        res
    } else {
        let mut n2 = n / 2;
        n2 -= n2 % 8;
        pairwise_sum(&values[..n2]) + pairwise_sum(&values[n2..])
    }
}

fn same(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
}

/// The runs of `moves`: `(first, end)` index ranges.
fn runs_of(moves: &[ProgramMove]) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for (i, m) in moves.iter().enumerate() {
        if let Some(last) = out.last_mut() {
            let prev = &moves[last.1 - 1];
            if prev.print == m.print && m.start.is_some_and(|s| same(prev.end, s)) {
                last.1 = i + 1;
                continue;
            }
        }
        out.push((i, i + 1));
    }
    out
}

/// The time of a straight move of `length` from rest to rest at `speed`.
fn straight_time(length: f64, speed: f64, a_max: f64) -> f64 {
    let pts = [Point::new(0.0, 0.0), Point::new(length, 0.0)];
    profile(&pts, &[], &Limits::path(speed, a_max, 0.0)).time
}

/// Time `moves` under `lim` (see the module docs).
///
/// # Errors
/// An arc radius that is not > 0, or more chords than [`MAX_CHORDS`].
pub fn program_timing(
    moves: &[ProgramMove],
    lim: &ProgramLimits,
) -> Result<ProgramTiming, TimingProblem> {
    let mut out = ProgramTiming {
        per_move: vec![0.0; moves.len()],
        ..ProgramTiming::default()
    };
    let mut legs: Vec<(i64, f64)> = Vec::new();
    let mut leg_slot: std::collections::HashMap<i64, usize> = std::collections::HashMap::new();
    let mut chords_total = 0usize;
    let mut pts: Vec<Point> = Vec::new();
    let mut radius: Vec<f64> = Vec::new();
    let mut owner: Vec<usize> = Vec::new();
    let mut flat: Vec<usize> = Vec::new();
    for (first, end) in runs_of(moves) {
        let print = moves[first].print;
        let speed = if print {
            lim.print_speed
        } else {
            lim.travel_speed
        };
        let mut lift = 0.0;
        flat.clear();
        for (i, m) in moves.iter().enumerate().take(end).skip(first) {
            match m.start {
                Some(s) if m.xy_length == 0.0 && m.end[2] != s[2] => {
                    let dt =
                        straight_time((m.end[2] - s[2]).abs(), lim.travel_speed, lim.limits.a_max);
                    out.per_move[i] = dt;
                    lift += dt;
                }
                _ if m.start.is_some() || m.arc.is_some() => flat.push(i),
                _ => {}
            }
        }
        let mut run = RunTiming {
            print,
            first,
            moves: end - first,
            time: lift,
            layer: moves[first].layer,
            profiled: !flat.is_empty(),
            inner_min: f64::NAN,
            slow: 0.0,
            length: 0.0,
        };
        if !flat.is_empty() {
            pts.clear();
            radius.clear();
            owner.clear();
            let m0 = &moves[flat[0]];
            let p0 = m0.start.unwrap_or(m0.end);
            pts.push(Point::new(p0[0], p0[1]));
            for (k, &i) in flat.iter().enumerate() {
                let m = &moves[i];
                if let Some(arc) = &m.arc {
                    if arc.r.is_nan() || arc.r <= 0.0 {
                        return Err(TimingProblem::Radius(i, arc.r));
                    }
                    let chord = arc_chords(arc, lim.tolerance);
                    for &(x, y) in &chord[1..] {
                        pts.push(Point::new(x, y));
                        radius.push(arc.r);
                        owner.push(k);
                    }
                } else {
                    pts.push(Point::new(m.end[0], m.end[1]));
                    radius.push(f64::INFINITY);
                    owner.push(k);
                }
                if pts.len() + chords_total > MAX_CHORDS {
                    return Err(TimingProblem::TooManyChords(i));
                }
            }
            chords_total += pts.len();
            let limits = Limits {
                v_max: speed,
                ..lim.limits
            };
            let p = profile(&pts, &radius, &limits);
            run.time += p.time;
            let mut per = vec![0.0; flat.len()];
            for (c, &k) in owner.iter().enumerate() {
                per[k] += p.moves[c].4;
            }
            for (&i, &dt) in flat.iter().zip(per.iter()) {
                out.per_move[i] = dt;
                if print {
                    let leg = moves[i].leg;
                    let slot = *leg_slot.entry(leg).or_insert_with(|| {
                        legs.push((leg, 0.0));
                        legs.len() - 1
                    });
                    legs[slot].1 += dt;
                }
            }
            if print {
                if p.moves.len() > 1 {
                    run.inner_min = p.moves[1..]
                        .iter()
                        .map(|m| m.1)
                        .fold(f64::INFINITY, f64::min);
                }
                let a = lim.limits.a_max;
                let v2 = 0.81 * (speed * speed);
                let below: Vec<f64> = p
                    .moves
                    .iter()
                    .map(|&(l, v0, peak, v1, _)| {
                        if peak < 0.9 * speed {
                            l
                        } else {
                            let b = (0.0f64).max((v2 - v0 * v0) / (2.0 * a))
                                + (0.0f64).max((v2 - v1 * v1) / (2.0 * a));
                            l.min(b)
                        }
                    })
                    .collect();
                run.slow = pairwise_sum(&below);
                let lengths: Vec<f64> = p.moves.iter().map(|m| m.0).collect();
                run.length = pairwise_sum(&lengths);
            }
        }
        out.runs.push(run);
    }
    out.per_leg = legs;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mv(print: bool, start: Option<[f64; 3]>, end: [f64; 3]) -> ProgramMove {
        let xy = start.map_or(0.0, |s| (end[0] - s[0]).hypot(end[1] - s[1]));
        ProgramMove {
            xy_length: xy,
            ..ProgramMove::straight(print, start, end)
        }
    }

    #[test]
    fn the_pairwise_sum_groups_like_numpy() {
        let v: Vec<f64> = (0..300).map(|i| 0.1 * f64::from(i)).collect();
        let plain: f64 = v.iter().sum();
        assert!((pairwise_sum(&v) - plain).abs() < 1e-9);
        assert_eq!(pairwise_sum(&[]), 0.0);
    }

    #[test]
    fn a_lift_and_a_print_run_are_timed_apart() {
        let lim = ProgramLimits {
            print_speed: 50.0,
            travel_speed: 100.0,
            limits: Limits::path(50.0, 100.0, 0.05),
            tolerance: 0.05,
        };
        let moves = [
            mv(false, None, [f64::NAN, f64::NAN, 10.0]),
            mv(false, Some([0.0, 0.0, 10.0]), [0.0, 0.0, 0.0]),
            mv(true, Some([0.0, 0.0, 0.0]), [100.0, 0.0, 0.0]),
        ];
        let t = program_timing(&moves, &lim).unwrap();
        assert_eq!(t.runs.len(), 3);
        // 100 mm at 50 mm/s, 100 mm/s^2: 2.5 s
        assert!((t.per_move[2] - 2.5).abs() < 1e-12);
        // 10 mm at the travel limits: a triangle, 2 sqrt(10 / 100) s
        assert!((t.per_move[1] - 2.0 * 0.1f64.sqrt()).abs() < 1e-12);
        assert_eq!(t.per_leg, vec![(0, 2.5)]);
    }
}
