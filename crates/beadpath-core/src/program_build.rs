//! A print's moves built from its toolpath: the packed move table
//! ([`crate::program_moves`]) of a program, from a short list of building steps the
//! exporter reads off the print (`beadpath.export.program.build_print_program`: the
//! layers and passes, which plan legs a stroke prints and which way, the travels' points)
//! and the legs' geometry as flat elements. The steps that need the nozzle's position
//! (skip a move that goes nowhere, climb over what was printed, check that a stroke starts
//! where the nozzle is, a pump stop between two strokes that meet, arcs as circumscribed
//! chords) run here, one row per move.
//!
//! Every length and distance is computed as Python computes it ([`crate::py_norm`]),
//! so the table is the one the exporter's Python moves packed into before.

use crate::arc_chords::arc_chords;
use crate::program_moves::{MoveArc, COLUMNS};
use crate::py_norm::{py_dist2, py_dist3, py_hypot};

/// Element ends closer than this (mm) are one point; a move shorter than it is skipped.
pub const GAP: f64 = 1e-6;

/// Numbers per element row: `[is_arc, ax, ay, bx, by, cx, cy, r, start, sweep]`.
pub const ELEMENT_COLUMNS: usize = 10;

/// Numbers per step row: `[code, c1, ..., c9]` (see [`Step`]).
pub const STEP_COLUMNS: usize = 10;

/// The most moves one build may make (1.5 GB of table; 80 times the 30-layer astar
/// floor plan): steps that ask for more are refused before memory runs out.
pub const MAX_MOVES: usize = 10_000_000;

/// The most chords one arc may become.
pub const MAX_ARC_CHORDS: usize = 1_000_000;

/// One element of a leg in the direction it was planned: from `a` to `b`, along `arc`
/// when it has one (its ends are `a` and `b`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    /// Start.
    pub a: (f64, f64),
    /// End.
    pub b: (f64, f64),
    /// The arc, or `None` for a line.
    pub arc: Option<MoveArc>,
}

/// What a move belongs to: layer, leg, stroke, structure (-1 for none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Owner {
    /// Layer (0-based).
    pub layer: i64,
    /// The structure's leg.
    pub leg: i64,
    /// The stroke.
    pub stroke: i64,
    /// The structure.
    pub structure: i64,
}

impl Owner {
    /// A travel of `layer` (no leg, stroke or structure).
    #[must_use]
    pub fn travel(layer: i64) -> Self {
        Self {
            layer,
            leg: -1,
            stroke: -1,
            structure: -1,
        }
    }
}

/// One building step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// Code 0 `[0, z, layer]`: a lift to `z` from an unknown place (end x, y NaN); the
    /// position is unknown after it.
    LiftUnknown {
        /// Height (mm).
        z: f64,
        /// Layer.
        layer: i64,
    },
    /// Code 1 `[1, print, x, y, z, layer, leg, stroke, structure]`: move to `(x, y, z)`
    /// unless the nozzle is there already.
    Go {
        /// True for a printing move.
        print: bool,
        /// Where to.
        to: [f64; 3],
        /// What the moves belong to.
        owner: Owner,
    },
    /// Code 2 `[2, x, y, check]`: the nozzle must be at `(x, y)` (within [`GAP`]); else
    /// the build stops with [`BuildProblem::Gap`] naming `check`.
    Here {
        /// The point.
        at: (f64, f64),
        /// The check's number (names it in errors).
        check: usize,
    },
    /// Code 3 `[3, z, layer]`: straight up to `z` when the nozzle is lower.
    Climb {
        /// Height (mm).
        z: f64,
        /// Layer.
        layer: i64,
    },
    /// Code 4 `[4]`: remember how many moves there are (for [`Step::Join`]).
    Mark,
    /// Code 5 `[5, z, layer]`: down to `z` when the nozzle is higher; else, when no move
    /// was made since the [`Step::Mark`] and the last one prints, a pump stop (a travel
    /// of no length).
    Join {
        /// Height (mm).
        z: f64,
        /// Layer.
        layer: i64,
    },
    /// Code 6 `[6, first, end, flags, z, layer, leg, stroke, structure, check]`: print
    /// the elements `first..end` at `z`, each checked to start where the nozzle is
    /// (`check` names it). The flags add up: with 1 (`reverse`) in reverse order, each
    /// reversed; with 2 (`travel`) travelling along them (no leg, arcs always as
    /// chords); with 4 (`gap_lift`), where an element does not start at the nozzle,
    /// rising by the last column read as a height (mm), over to it and down, instead of
    /// stopping.
    Print {
        /// First element.
        first: usize,
        /// One past the last element.
        end: usize,
        /// Print them backwards.
        reverse: bool,
        /// Travel along them.
        travel: bool,
        /// Travel over a gap, lifted by this height (mm), instead of stopping.
        gap_lift: Option<f64>,
        /// Height (mm).
        z: f64,
        /// What the moves belong to.
        owner: Owner,
        /// The check's number (names it in errors).
        check: usize,
    },
    /// Code 8 `[8, x, y, count]`: unless the nozzle is within [`GAP`] of `(x, y)` in XY,
    /// skip the next `count` steps.
    UnlessNear {
        /// The point.
        at: (f64, f64),
        /// Steps skipped.
        count: usize,
    },
    /// Code 9 `[9, count]`: skip the next `count` steps.
    Skip {
        /// Steps skipped.
        count: usize,
    },
    /// Code 7 `[7, z, layer]`: a travel straight up or down to `z`.
    Rise {
        /// Height (mm).
        z: f64,
        /// Layer.
        layer: i64,
    },
}

/// Why a build stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildProblem {
    /// A step or element row is not a step or element: its table (`steps` or
    /// `elements`), row, column and value.
    Bad {
        /// `steps` or `elements`.
        table: &'static str,
        /// Row.
        row: usize,
        /// Column.
        column: usize,
        /// Value.
        value: f64,
    },
    /// The nozzle is not where a step or an element starts: the check's number, the
    /// point and the nozzle's position.
    Gap {
        /// The check's number (names it in errors).
        check: usize,
        /// The point.
        at: (f64, f64),
        /// Where the nozzle is (NaN: unknown).
        nozzle: [f64; 3],
    },
    /// More moves than [`MAX_MOVES`], or an arc of more than [`MAX_ARC_CHORDS`] chords
    /// (the element's row).
    TooMany {
        /// The element's row, or `None`: too many moves.
        element: Option<usize>,
    },
}

/// A built program: its packed table (row-major, [`COLUMNS`] per move) and the printed
/// length (the elements' lengths, summed in print order).
#[derive(Clone, Debug, PartialEq)]
pub struct Built {
    /// The packed moves.
    pub table: Vec<f64>,
    /// Printed length (mm).
    pub printed: f64,
}

fn whole(v: f64) -> Option<i64> {
    (v.is_finite() && v.fract() == 0.0 && v.abs() <= 9.0e15).then_some(v as i64)
}

/// The elements of packed rows ([`ELEMENT_COLUMNS`] numbers each).
///
/// # Errors
/// The first row whose flag is not 0 or 1 or whose number is not finite.
pub fn elements_from(rows: &[f64]) -> Result<Vec<Element>, BuildProblem> {
    let mut out = Vec::with_capacity(rows.len() / ELEMENT_COLUMNS);
    for (row, r) in rows.chunks(ELEMENT_COLUMNS).enumerate() {
        let bad = |column: usize| BuildProblem::Bad {
            table: "elements",
            row,
            column,
            value: r.get(column).copied().unwrap_or(f64::NAN),
        };
        if r.len() != ELEMENT_COLUMNS {
            return Err(bad(r.len()));
        }
        if r[0] != 0.0 && r[0] != 1.0 {
            return Err(bad(0));
        }
        let last = if r[0] == 1.0 { ELEMENT_COLUMNS } else { 5 };
        if let Some(c) = (1..last).find(|&c| !r[c].is_finite()) {
            return Err(bad(c));
        }
        out.push(Element {
            a: (r[1], r[2]),
            b: (r[3], r[4]),
            arc: (r[0] == 1.0).then_some(MoveArc {
                cx: r[5],
                cy: r[6],
                r: r[7],
                start: r[8],
                sweep: r[9],
            }),
        });
    }
    Ok(out)
}

/// The steps of packed rows ([`STEP_COLUMNS`] numbers each); element indices must lie
/// in `0..=elements`.
///
/// # Errors
/// The first row with an unknown code, a number that is not finite or a count that is
/// not a whole number in range.
#[allow(clippy::too_many_lines)]
pub fn steps_from(rows: &[f64], elements: usize) -> Result<Vec<Step>, BuildProblem> {
    let mut out = Vec::with_capacity(rows.len() / STEP_COLUMNS);
    let total = rows.len() / STEP_COLUMNS;
    for (row, r) in rows.chunks(STEP_COLUMNS).enumerate() {
        let bad = |column: usize| BuildProblem::Bad {
            table: "steps",
            row,
            column,
            value: r.get(column).copied().unwrap_or(f64::NAN),
        };
        if r.len() != STEP_COLUMNS {
            return Err(bad(r.len()));
        }
        let num = |c: usize| {
            if r[c].is_finite() {
                Ok(r[c])
            } else {
                Err(bad(c))
            }
        };
        let int = |c: usize| whole(r[c]).ok_or_else(|| bad(c));
        let index = |c: usize, most: usize| {
            let v = int(c)?;
            usize::try_from(v)
                .ok()
                .filter(|&i| i <= most)
                .ok_or_else(|| bad(c))
        };
        let flag = |c: usize| match r[c] {
            0.0 => Ok(false),
            1.0 => Ok(true),
            _ => Err(bad(c)),
        };
        let owner = |c: usize| -> Result<Owner, BuildProblem> {
            Ok(Owner {
                layer: int(c)?,
                leg: int(c + 1)?,
                stroke: int(c + 2)?,
                structure: int(c + 3)?,
            })
        };
        let step = match r[0] {
            0.0 => Step::LiftUnknown {
                z: num(1)?,
                layer: int(2)?,
            },
            1.0 => Step::Go {
                print: flag(1)?,
                to: [num(2)?, num(3)?, num(4)?],
                owner: owner(5)?,
            },
            2.0 => Step::Here {
                at: (num(1)?, num(2)?),
                check: index(3, usize::MAX)?,
            },
            3.0 => Step::Climb {
                z: num(1)?,
                layer: int(2)?,
            },
            4.0 => Step::Mark,
            5.0 => Step::Join {
                z: num(1)?,
                layer: int(2)?,
            },
            6.0 => {
                let first = index(1, elements)?;
                let end = index(2, elements)?;
                if end < first {
                    return Err(bad(2));
                }
                let flags = index(3, 7)?;
                let gap_lift = flags & 4 != 0;
                Step::Print {
                    first,
                    end,
                    reverse: flags & 1 != 0,
                    travel: flags & 2 != 0,
                    gap_lift: if gap_lift { Some(num(9)?) } else { None },
                    z: num(4)?,
                    owner: owner(5)?,
                    check: if gap_lift { 0 } else { index(9, usize::MAX)? },
                }
            }
            8.0 => Step::UnlessNear {
                at: (num(1)?, num(2)?),
                count: index(3, total - row - 1)?,
            },
            9.0 => Step::Skip {
                count: index(1, total - row - 1)?,
            },
            7.0 => Step::Rise {
                z: num(1)?,
                layer: int(2)?,
            },
            _ => return Err(bad(0)),
        };
        out.push(step);
    }
    Ok(out)
}

fn reversed(a: &MoveArc) -> MoveArc {
    MoveArc {
        start: a.start + a.sweep,
        sweep: -a.sweep,
        ..*a
    }
}

struct Builder {
    rows: Vec<f64>,
    pos: Option<[f64; 3]>,
    count: usize,
}

impl Builder {
    fn push(
        &mut self,
        print: bool,
        start: Option<[f64; 3]>,
        end: [f64; 3],
        arc: Option<&MoveArc>,
        o: Owner,
    ) -> Result<(), BuildProblem> {
        if self.count >= MAX_MOVES {
            return Err(BuildProblem::TooMany { element: None });
        }
        let s = start.unwrap_or([f64::NAN; 3]);
        let length = match (arc, start) {
            (Some(a), _) => a.r * a.sweep.abs(),
            (None, None) => 0.0,
            (None, Some(s)) => py_hypot(end[0] - s[0], end[1] - s[1]),
        };
        let (has_arc, a) = match arc {
            Some(a) => (1.0, [a.cx, a.cy, a.r, a.start, a.sweep]),
            None => (0.0, [0.0; 5]),
        };
        #[allow(clippy::cast_precision_loss)]
        let row: [f64; COLUMNS] = [
            f64::from(u8::from(print)),
            if start.is_some() { 1.0 } else { 0.0 },
            s[0],
            s[1],
            s[2],
            end[0],
            end[1],
            end[2],
            has_arc,
            a[0],
            a[1],
            a[2],
            a[3],
            a[4],
            o.layer as f64,
            o.leg as f64,
            o.stroke as f64,
            o.structure as f64,
            length,
        ];
        self.rows.extend_from_slice(&row);
        self.count += 1;
        Ok(())
    }

    /// A move to `end` unless the nozzle is within [`GAP`] of it.
    fn go(
        &mut self,
        print: bool,
        end: [f64; 3],
        arc: Option<&MoveArc>,
        o: Owner,
    ) -> Result<(), BuildProblem> {
        if let Some(p) = self.pos {
            if py_dist3(p, end) <= GAP {
                return Ok(());
            }
        }
        self.push(print, self.pos, end, arc, o)?;
        self.pos = Some(end);
        Ok(())
    }

    fn here(&self, at: (f64, f64), check: usize) -> Result<(), BuildProblem> {
        let nozzle = self.pos.unwrap_or([f64::NAN; 3]);
        // an unknown position (NaN) is no place to start from either
        if py_dist2((nozzle[0], nozzle[1]), at) > GAP || self.pos.is_none() {
            return Err(BuildProblem::Gap { check, at, nozzle });
        }
        Ok(())
    }

    fn last_prints(&self) -> bool {
        self.count > 0 && self.rows[(self.count - 1) * COLUMNS] == 1.0
    }
}

/// Build the moves of `steps` over `elements` (see the module docs); arcs stay arcs
/// when `keep_arcs`, else become circumscribed chords within `tolerance`
/// ([`arc_chords`]).
///
/// # Errors
/// [`BuildProblem::Gap`] when a step or an element does not start where the nozzle is,
/// [`BuildProblem::TooMany`] past the limits; a step that needs a position before any
/// is known is a gap too.
pub fn build_moves(
    steps: &[Step],
    elements: &[Element],
    tolerance: f64,
    keep_arcs: bool,
) -> Result<Built, BuildProblem> {
    let mut b = Builder {
        rows: Vec::with_capacity(COLUMNS * (steps.len() + elements.len()).min(1 << 20)),
        pos: None,
        count: 0,
    };
    let mut printed = 0.0;
    let mut mark = 0usize;
    let mut i = 0;
    while i < steps.len() {
        let step = steps[i];
        i += 1;
        match step {
            Step::UnlessNear { at, count } => {
                let near = b.pos.is_some_and(|p| py_dist2((p[0], p[1]), at) <= GAP);
                if !near {
                    i += count;
                }
            }
            Step::Skip { count } => i += count,
            Step::LiftUnknown { z, layer } => {
                b.push(
                    false,
                    None,
                    [f64::NAN, f64::NAN, z],
                    None,
                    Owner::travel(layer),
                )?;
                b.pos = None;
            }
            Step::Go { print, to, owner } => b.go(print, to, None, owner)?,
            Step::Here { at, check } => b.here(at, check)?,
            Step::Climb { z, layer } => {
                let cur = b.pos.ok_or(BuildProblem::Gap {
                    check: usize::MAX,
                    at: (f64::NAN, f64::NAN),
                    nozzle: [f64::NAN; 3],
                })?;
                if cur[2] < z - GAP {
                    b.go(false, [cur[0], cur[1], z], None, Owner::travel(layer))?;
                }
            }
            Step::Mark => mark = b.count,
            Step::Join { z, layer } => {
                let cur = b.pos.ok_or(BuildProblem::Gap {
                    check: usize::MAX,
                    at: (f64::NAN, f64::NAN),
                    nozzle: [f64::NAN; 3],
                })?;
                if cur[2] > z + GAP {
                    b.go(false, [cur[0], cur[1], z], None, Owner::travel(layer))?;
                } else if b.count == mark && b.last_prints() {
                    b.push(false, Some(cur), cur, None, Owner::travel(layer))?;
                }
            }
            Step::Rise { z, layer } => {
                let cur = b.pos.ok_or(BuildProblem::Gap {
                    check: usize::MAX,
                    at: (f64::NAN, f64::NAN),
                    nozzle: [f64::NAN; 3],
                })?;
                b.go(false, [cur[0], cur[1], z], None, Owner::travel(layer))?;
            }
            Step::Print {
                first,
                end,
                reverse,
                travel,
                gap_lift,
                z,
                owner,
                check,
            } => {
                let run = &elements[first..end];
                let print = !travel;
                let owner = if travel {
                    Owner::travel(owner.layer)
                } else {
                    owner
                };
                for k in 0..run.len() {
                    let idx = if reverse { run.len() - 1 - k } else { k };
                    let el = &run[idx];
                    let (a, to, arc) = if reverse {
                        (el.b, el.a, el.arc.as_ref().map(reversed))
                    } else {
                        (el.a, el.b, el.arc)
                    };
                    match gap_lift {
                        None => b.here(a, check)?,
                        Some(lift) => {
                            let cur = b.pos.ok_or(BuildProblem::Gap {
                                check: usize::MAX,
                                at: a,
                                nozzle: [f64::NAN; 3],
                            })?;
                            if py_dist2((cur[0], cur[1]), a) > GAP {
                                // not continuous here: up, over and down
                                let t = Owner::travel(owner.layer);
                                b.go(false, [cur[0], cur[1], z + lift], None, t)?;
                                b.go(false, [a.0, a.1, z + lift], None, t)?;
                                b.go(false, [a.0, a.1, z], None, t)?;
                            }
                        }
                    }
                    if print {
                        printed += match &arc {
                            Some(arc) => arc.r * arc.sweep.abs(),
                            None => py_dist2(a, to),
                        };
                    }
                    match &arc {
                        None => b.go(print, [to.0, to.1, z], None, owner)?,
                        Some(arc) if keep_arcs && print => {
                            b.go(true, [to.0, to.1, z], Some(arc), owner)?;
                        }
                        Some(arc) => {
                            let steps = chord_count(arc, tolerance);
                            if steps > MAX_ARC_CHORDS {
                                return Err(BuildProblem::TooMany {
                                    element: Some(first + idx),
                                });
                            }
                            for q in arc_chords(arc, tolerance).into_iter().skip(1) {
                                b.go(print, [q.0, q.1, z], None, owner)?;
                            }
                        }
                    }
                }
            }
        }
    }
    Ok(Built {
        table: b.rows,
        printed,
    })
}

/// How many chords [`arc_chords`] makes of `arc` (without making them).
fn chord_count(arc: &MoveArc, tolerance: f64) -> usize {
    let r = arc.r;
    let dmax = if r > 0.0 {
        2.0 * (r / (r + tolerance)).acos()
    } else {
        std::f64::consts::FRAC_PI_2
    };
    let steps = (arc.sweep.abs() / dmax.min(std::f64::consts::FRAC_PI_4) - 1e-12).ceil();
    if steps.is_finite() && steps < 1e15 {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = steps.max(1.0) as usize;
        n
    } else {
        usize::MAX
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn go(x: f64, y: f64, z: f64) -> Step {
        Step::Go {
            print: false,
            to: [x, y, z],
            owner: Owner::travel(0),
        }
    }

    #[test]
    fn a_stroke_prints_its_elements_and_a_gap_is_named() {
        let els = [
            Element {
                a: (0.0, 0.0),
                b: (10.0, 0.0),
                arc: None,
            },
            Element {
                a: (10.0, 0.0),
                b: (10.0, 10.0),
                arc: None,
            },
        ];
        let owner = Owner {
            layer: 0,
            leg: 2,
            stroke: 1,
            structure: 0,
        };
        let steps = [
            Step::LiftUnknown { z: 50.0, layer: 0 },
            go(0.0, 0.0, 50.0),
            go(0.0, 0.0, 5.0),
            go(0.0, 0.0, 5.0), // no motion: skipped
            Step::Print {
                first: 0,
                end: 2,
                reverse: false,
                travel: false,
                gap_lift: None,
                z: 5.0,
                owner,
                check: 7,
            },
            Step::Mark,
            Step::Join { z: 5.0, layer: 0 }, // strokes meet: a pump stop
            Step::Print {
                first: 0,
                end: 2,
                reverse: true,
                travel: false,
                gap_lift: None,
                z: 5.0,
                owner,
                check: 8,
            },
            Step::Rise { z: 50.0, layer: 0 },
        ];
        let built = build_moves(&steps, &els, 0.05, false).unwrap();
        let rows: Vec<&[f64]> = built.table.chunks(COLUMNS).collect();
        // lift, approach, descend, 2 prints, pump stop, 2 prints, rise
        assert_eq!(rows.len(), 9);
        assert!(rows[0][5].is_nan() && rows[1][1] == 0.0);
        assert_eq!(rows[5][0], 0.0);
        assert_eq!(&rows[5][2..5], &rows[5][5..8]);
        assert_eq!(&rows[7][5..8], &[0.0, 0.0, 5.0]);
        assert_eq!(rows[8][7], 50.0);
        assert!((built.printed - 40.0).abs() < 1e-12);
        // a second forward stroke starts at (0, 0), but the nozzle is at (10, 10)
        let mut gap = steps;
        gap[7] = steps[4];
        assert_eq!(
            build_moves(&gap, &els, 0.05, false),
            Err(BuildProblem::Gap {
                check: 7,
                at: (0.0, 0.0),
                nozzle: [10.0, 10.0, 5.0]
            })
        );
    }

    #[test]
    fn bad_rows_are_named_and_arcs_become_chords() {
        let e = steps_from(&[6.0, 0.0, 3.0, 0.0, 1.0, 0.0, -1.0, -1.0, -1.0, 0.0], 2);
        assert!(matches!(
            e,
            Err(BuildProblem::Bad {
                table: "steps",
                row: 0,
                column: 2,
                ..
            })
        ));
        let e = elements_from(&[0.0, f64::NAN, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(matches!(e, Err(BuildProblem::Bad { column: 1, .. })));
        let half = std::f64::consts::PI;
        let els = elements_from(&[1.0, 10.0, 0.0, -10.0, 0.0, 0.0, 0.0, 10.0, 0.0, half]).unwrap();
        let steps = [
            go(10.0, 0.0, 1.0),
            Step::Print {
                first: 0,
                end: 1,
                reverse: false,
                travel: false,
                gap_lift: None,
                z: 1.0,
                owner: Owner::travel(0),
                check: 0,
            },
        ];
        let chords = build_moves(&steps, &els, 0.05, false).unwrap();
        let kept = build_moves(&steps, &els, 0.05, true).unwrap();
        assert!(chords.table.len() / COLUMNS > 4);
        assert_eq!(kept.table.len() / COLUMNS, 2);
        assert_eq!(kept.table[COLUMNS + 8], 1.0);
        assert_eq!(
            build_moves(&steps, &els, 1e-300, false).unwrap_err(),
            BuildProblem::TooMany { element: Some(0) }
        );
    }

    #[test]
    fn a_plan_lifts_over_gaps_and_skips_by_the_nozzles_place() {
        let els = elements_from(&[
            0.0, 0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
            0.0, 20.0, 0.0, 30.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ])
        .unwrap();
        let mut rows = vec![
            1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, -1.0, -1.0, 0.0, // to the start
            6.0, 0.0, 2.0, 4.0, 1.0, 0.0, 3.0, -1.0, -1.0, 5.0, // print, gaps lifted by 5
            8.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, // unless at (0, 0): skip 2
            1.0, 0.0, 99.0, 99.0, 1.0, 0.0, -1.0, -1.0, -1.0, 0.0, // (skipped)
            9.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, // skip 1
            6.0, 0.0, 2.0, 7.0, 1.0, 0.0, 3.0, -1.0, -1.0, 0.0, // travel back, gaps at z
        ];
        let steps = steps_from(&rows, els.len()).unwrap();
        let built = build_moves(&steps, &els, 0.05, false).unwrap();
        let ends: Vec<[f64; 3]> = built
            .table
            .chunks(COLUMNS)
            .map(|r| [r[5], r[6], r[7]])
            .collect();
        // to the start, print, up, over, down, print; then the travel back over the
        // gap at the same height
        assert_eq!(ends[1], [10.0, 0.0, 1.0]);
        assert_eq!(
            ends[2..5],
            [[10.0, 0.0, 6.0], [20.0, 0.0, 6.0], [20.0, 0.0, 1.0]]
        );
        assert_eq!(ends[5], [30.0, 0.0, 1.0]);
        assert!(built
            .table
            .chunks(COLUMNS)
            .skip(6)
            .all(|r| r[0] == 0.0 && r[15] == -1.0));
        assert_eq!(
            ends[6..],
            [[20.0, 0.0, 1.0], [10.0, 0.0, 1.0], [0.0, 0.0, 1.0]]
        );
        assert!((built.printed - 20.0).abs() < 1e-12);
        // a skip past the end is refused
        rows[2 * STEP_COLUMNS + 3] = 9.0;
        assert!(steps_from(&rows, els.len()).is_err());
    }
}
