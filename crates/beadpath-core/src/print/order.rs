//! The print order: which stroke follows which, and where each one starts.
//!
//! A stroke can be entered in several ways: an open one forwards (from its first
//! vertex) or backwards, a closed one at any of its vertices (it ends where it starts),
//! or only at the seam vertex when the print says so. The cost of an order is the
//! straight-line length of the moves between strokes (the planned travels are at least
//! as long, equal where nothing is in the way), with the move from the last stroke back
//! to the first when there is more than one layer. `auto` starts from the best
//! nearest-neighbour tour (every first stroke and entry tried), chooses the entries of
//! an order exactly (a shortest path over the strokes' entries), and improves the order
//! by reversing runs of it (2-opt) while that shortens it; it is never longer than the
//! nearest-neighbour tour it starts from.

use crate::geometry::Point;
use crate::print::Stroke;

/// Most entries of a closed stroke considered (every `ceil(n / MAX_ENTRIES)`-th vertex
/// of one with more).
pub const MAX_ENTRIES: usize = 64;

/// Most first strokes the nearest-neighbour tour is tried from (evenly spread).
pub const MAX_FIRSTS: usize = 64;

/// The work (strokes squared, summed over the tries) the nearest-neighbour tours may take.
const NN_WORK: usize = 20_000_000;

/// Most strokes of an order improved by 2-opt (a pass is cubic in them).
pub const MAX_TWO_OPT: usize = 400;

/// How a stroke is entered: `entry` is the vertex a closed stroke starts at, or `0`
/// (forwards) / `1` (backwards) for an open one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Choice {
    /// Index of the stroke.
    pub stroke: usize,
    /// See the type's docs.
    pub entry: usize,
}

/// The ways into stroke `s`: `(entry, first point, last point)`.
fn options(s: &Stroke, seam: Option<usize>) -> Vec<(usize, Point, Point)> {
    let v = &s.vertices;
    if s.closed {
        match seam {
            Some(k) => {
                let k = k % v.len();
                vec![(k, v[k], v[k])]
            }
            // every vertex, or every few of a stroke with many (the DP is quadratic in them)
            None => {
                let step = v.len().div_ceil(MAX_ENTRIES);
                (0..v.len())
                    .step_by(step)
                    .map(|k| (k, v[k], v[k]))
                    .collect()
            }
        }
    } else {
        let (a, b) = (v[0], v[v.len() - 1]);
        vec![(0, a, b), (1, b, a)]
    }
}

/// An order with its entries and straight-line cost.
#[derive(Clone, Debug)]
pub struct Tour {
    /// The strokes in print order, each with its entry.
    pub choices: Vec<Choice>,
    /// Straight-line length (mm) of the moves between strokes in one layer.
    pub within: f64,
    /// Straight-line length (mm) of the move from the last stroke back to the first.
    pub back: f64,
}

impl Tour {
    /// The cost the order minimises: the moves of `layers` layers.
    #[must_use]
    pub fn cost(&self, layers: usize) -> f64 {
        self.within * layers as f64 + self.back * layers.saturating_sub(1) as f64
    }
}

/// The order of `strokes`: `given` keeps the list order (open strokes forwards, closed
/// ones from their first vertex or `seam`); otherwise the tour of the module docs, over
/// `layers` layers.
#[must_use]
pub fn tour(strokes: &[Stroke], given: bool, seam: Option<usize>, layers: usize) -> Tour {
    let opts: Vec<Vec<(usize, Point, Point)>> = strokes.iter().map(|s| options(s, seam)).collect();
    if strokes.is_empty() {
        return Tour {
            choices: Vec::new(),
            within: 0.0,
            back: 0.0,
        };
    }
    if given {
        let choices: Vec<Choice> = (0..strokes.len())
            .map(|s| Choice {
                stroke: s,
                entry: if strokes[s].closed {
                    seam.map_or(0, |k| k % strokes[s].vertices.len())
                } else {
                    0
                },
            })
            .collect();
        return measure(&opts, choices);
    }
    let nn = nearest_neighbour(&opts, layers);
    // 2-opt on the tour with its entries: reversing a run flips its open strokes
    let mut cur: Vec<(usize, Point, Point, usize)> = nn
        .choices
        .iter()
        .map(|c| {
            let o = opts[c.stroke]
                .iter()
                .find(|o| o.0 == c.entry)
                .unwrap_or(&opts[c.stroke][0]);
            (c.stroke, o.1, o.2, o.0)
        })
        .collect();
    let flip = |x: &(usize, Point, Point, usize)| -> (usize, Point, Point, usize) {
        if strokes[x.0].closed {
            *x
        } else {
            (x.0, x.2, x.1, 1 - x.3)
        }
    };
    let cost_of = |at: &dyn Fn(usize) -> (usize, Point, Point, usize), n: usize| -> f64 {
        let mut within = 0.0;
        for k in 1..n {
            within += (at(k).1 - at(k - 1).2).norm();
        }
        let back = if n > 0 {
            (at(0).1 - at(n - 1).2).norm()
        } else {
            0.0
        };
        within * layers as f64 + back * layers.saturating_sub(1) as f64
    };
    let n = cur.len();
    let mut best_cost = cost_of(&|k| cur[k], n);
    // a pass is cubic in the strokes: only for orders that small
    let passes = if n <= MAX_TWO_OPT { 50 } else { 0 };
    for _pass in 0..passes {
        let mut improved = false;
        for i in 0..n {
            for j in i + 1..n {
                let c = cost_of(
                    &|k| {
                        if k >= i && k <= j {
                            flip(&cur[i + j - k])
                        } else {
                            cur[k]
                        }
                    },
                    n,
                );
                if c < best_cost - 1e-9 {
                    cur[i..=j].reverse();
                    for x in &mut cur[i..=j] {
                        *x = flip(x);
                    }
                    best_cost = c;
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
    // the entries of the order found, chosen exactly: never longer than it is
    let order: Vec<usize> = cur.iter().map(|x| x.0).collect();
    let two_opt = measure(
        &opts,
        cur.iter()
            .map(|x| Choice {
                stroke: x.0,
                entry: x.3,
            })
            .collect(),
    );
    let exact = best_entries(&opts, &order, layers);
    let mut best = if exact.cost(layers) < two_opt.cost(layers) {
        exact
    } else {
        two_opt
    };
    if nn.cost(layers) < best.cost(layers) {
        best = nn;
    }
    best
}

/// The tour of `choices` as they are.
fn measure(opts: &[Vec<(usize, Point, Point)>], choices: Vec<Choice>) -> Tour {
    let pick = |c: &Choice| {
        *opts[c.stroke]
            .iter()
            .find(|o| o.0 == c.entry)
            .unwrap_or(&opts[c.stroke][0])
    };
    let mut within = 0.0;
    for k in 1..choices.len() {
        within += (pick(&choices[k]).1 - pick(&choices[k - 1]).2).norm();
    }
    let back = match (choices.first(), choices.last()) {
        (Some(f), Some(l)) => (pick(f).1 - pick(l).2).norm(),
        _ => 0.0,
    };
    Tour {
        choices,
        within,
        back,
    }
}

/// The best nearest-neighbour tour over every first stroke and entry.
fn nearest_neighbour(opts: &[Vec<(usize, Point, Point)>], layers: usize) -> Tour {
    let n = opts.len();
    let mut best: Option<Tour> = None;
    // each try is quadratic in the strokes: fewer tries for many strokes
    let tries = (NN_WORK / (n * n).max(1)).clamp(1, MAX_FIRSTS);
    for first in (0..n).step_by(n.div_ceil(tries).max(1)) {
        for o in &opts[first] {
            let mut done = vec![false; n];
            done[first] = true;
            let mut choices = vec![Choice {
                stroke: first,
                entry: o.0,
            }];
            let mut at = o.2;
            for _ in 1..n {
                let mut pick: Option<(f64, usize, usize, Point)> = None;
                for (s, so) in opts.iter().enumerate().filter(|(s, _)| !done[*s]) {
                    for q in so {
                        let d = (q.1 - at).norm();
                        if pick.is_none_or(|p| d < p.0) {
                            pick = Some((d, s, q.0, q.2));
                        }
                    }
                }
                let Some((_, s, entry, exit)) = pick else {
                    break;
                };
                done[s] = true;
                choices.push(Choice { stroke: s, entry });
                at = exit;
            }
            let t = measure(opts, choices);
            if best
                .as_ref()
                .is_none_or(|b| t.cost(layers) < b.cost(layers))
            {
                best = Some(t);
            }
        }
    }
    best.unwrap_or(Tour {
        choices: Vec::new(),
        within: 0.0,
        back: 0.0,
    })
}

/// Most entries of the first stroke tried when the move back to it counts.
const FIRST_ENTRIES: usize = 8;

/// The entries of `order` that make its cost least: a shortest path over the strokes'
/// entries, for each of (up to [`FIRST_ENTRIES`]) entries of the first stroke.
fn best_entries(opts: &[Vec<(usize, Point, Point)>], order: &[usize], layers: usize) -> Tour {
    let first = &opts[order[0]];
    let mut best: Option<Tour> = None;
    for f in first.iter().take(if layers > 1 {
        FIRST_ENTRIES
    } else {
        usize::MAX
    }) {
        // cost[k]: least within-cost ending with entry k of the current stroke
        let mut cost: Vec<f64> = vec![0.0];
        let mut prev_exit: Vec<Point> = vec![f.2];
        let mut back: Vec<Vec<usize>> = Vec::new();
        let mut cur_opts: Vec<(usize, Point, Point)> = vec![*f];
        for &s in &order[1..] {
            let so = &opts[s];
            let mut next = vec![f64::INFINITY; so.len()];
            let mut from = vec![0usize; so.len()];
            for (k, q) in so.iter().enumerate() {
                for (j, &c) in cost.iter().enumerate() {
                    let d = c + (q.1 - prev_exit[j]).norm();
                    if d < next[k] {
                        next[k] = d;
                        from[k] = j;
                    }
                }
            }
            back.push(from);
            cost = next;
            prev_exit = so.iter().map(|q| q.2).collect();
            cur_opts = so.clone();
        }
        // the move back to the first stroke's entry
        let total = |k: usize| {
            cost[k]
                + if layers > 1 {
                    (f.1 - cur_opts[k].2).norm()
                } else {
                    0.0
                }
        };
        let Some(k) = (0..cost.len()).min_by(|&a, &b| total(a).total_cmp(&total(b))) else {
            continue;
        };
        // walk back
        let mut entries = vec![0usize; order.len()];
        let mut at = k;
        for (pos, from) in back.iter().enumerate().rev() {
            entries[pos + 1] = at;
            at = from[at];
        }
        let choices: Vec<Choice> = order
            .iter()
            .enumerate()
            .map(|(pos, &s)| Choice {
                stroke: s,
                entry: if pos == 0 {
                    f.0
                } else {
                    opts[s][entries[pos]].0
                },
            })
            .collect();
        let t = measure(opts, choices);
        if best
            .as_ref()
            .is_none_or(|b| t.cost(layers) < b.cost(layers))
        {
            best = Some(t);
        }
    }
    best.unwrap_or_else(|| {
        measure(
            opts,
            order
                .iter()
                .map(|&s| Choice {
                    stroke: s,
                    entry: opts[s][0].0,
                })
                .collect(),
        )
    })
}
