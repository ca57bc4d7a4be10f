//! A print program's moves as flat records: the one form the program-wide computations
//! of the core (timing, [`crate::program_timing`]; G-code lines, [`crate::gcode_lines`])
//! read. Python's exporter builds its moves (`beadpath.export.program.Move`) and packs
//! them, one row per move, in the column order of [`COLUMNS`].

/// How many numbers describe one move (the columns of a packed move table).
pub const COLUMNS: usize = 19;

/// A planar arc a move runs along: centre, radius, start angle and signed sweep (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveArc {
    /// Centre x (mm).
    pub cx: f64,
    /// Centre y (mm).
    pub cy: f64,
    /// Radius (mm).
    pub r: f64,
    /// Start angle (rad).
    pub start: f64,
    /// Signed sweep (rad, > 0 counter-clockwise).
    pub sweep: f64,
}

impl MoveArc {
    /// The point at fraction `t` of the sweep.
    #[must_use]
    pub fn point(&self, t: f64) -> (f64, f64) {
        let a = self.start + t * self.sweep;
        (self.cx + self.r * a.cos(), self.cy + self.r * a.sin())
    }
}

/// One move of a program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgramMove {
    /// True for a printing move, false for a travel.
    pub print: bool,
    /// Where it starts; `None` for the first move (the position is unknown before it).
    pub start: Option<[f64; 3]>,
    /// Where it ends (the first move's x and y may be NaN: a lift from anywhere).
    pub end: [f64; 3],
    /// The arc it runs along, or `None` for a straight move.
    pub arc: Option<MoveArc>,
    /// Layer (0-based).
    pub layer: i64,
    /// The structure's leg, -1 for none.
    pub leg: i64,
    /// The stroke of a print, -1 for none.
    pub stroke: i64,
    /// The structure of a print, -1 for none.
    pub structure: i64,
    /// Length of the move's projection on XY (mm), as the exporter computed it.
    pub xy_length: f64,
}

/// Why a packed row cannot be a move: the row and what is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct RowProblem {
    /// The row (move index).
    pub row: usize,
    /// The column's name.
    pub field: &'static str,
    /// The offending value.
    pub value: f64,
}

fn whole(v: f64) -> Option<i64> {
    // the i64 range that f64 holds exactly; bigger counts are no index
    (v.is_finite() && v.fract() == 0.0 && v.abs() <= 9.0e15).then_some(v as i64)
}

impl ProgramMove {
    /// A straight move from `start` to `end` on layer 0 of no stroke (for tests).
    #[cfg(test)]
    #[must_use]
    pub fn straight(print: bool, start: Option<[f64; 3]>, end: [f64; 3]) -> Self {
        Self {
            print,
            start,
            end,
            arc: None,
            layer: 0,
            leg: 0,
            stroke: -1,
            structure: -1,
            xy_length: 0.0,
        }
    }

    /// A printing half circle about the origin of radius 1 at height `z`, from (1, 0)
    /// to (-1, 0) counter-clockwise (for tests).
    #[cfg(test)]
    #[must_use]
    pub fn half_circle(z: f64) -> Self {
        let arc = MoveArc {
            cx: 0.0,
            cy: 0.0,
            r: 1.0,
            start: 0.0,
            sweep: std::f64::consts::PI,
        };
        Self {
            arc: Some(arc),
            ..Self::straight(true, Some([1.0, 0.0, z]), [-1.0, 0.0, z])
        }
    }

    /// The move of a packed row: `[print, has_start, sx, sy, sz, ex, ey, ez, has_arc, cx,
    /// cy, r, start, sweep, layer, leg, stroke, structure, xy_length]` (flags 0 or 1).
    ///
    /// # Errors
    /// The first column that is not a flag, a whole number or (where a number is needed)
    /// finite; the end's x and y may be NaN only on the first row.
    pub fn from_row(row: usize, r: &[f64]) -> Result<Self, RowProblem> {
        let bad = |field: &'static str, value: f64| RowProblem { row, field, value };
        let flag = |i: usize, field: &'static str| match r.get(i).copied() {
            Some(v) if v == 0.0 || v == 1.0 => Ok(v == 1.0),
            v => Err(bad(field, v.unwrap_or(f64::NAN))),
        };
        let num = |i: usize, field: &'static str| match r.get(i).copied() {
            Some(v) if v.is_finite() => Ok(v),
            v => Err(bad(field, v.unwrap_or(f64::NAN))),
        };
        let int = |i: usize, field: &'static str| {
            let v = r.get(i).copied().unwrap_or(f64::NAN);
            whole(v).ok_or_else(|| bad(field, v))
        };
        let print = flag(0, "kind")?;
        let start = if flag(1, "start")? {
            Some([num(2, "start.x")?, num(3, "start.y")?, num(4, "start.z")?])
        } else {
            None
        };
        let first = row == 0 && start.is_none();
        let xy = |i: usize, field: &'static str| {
            let v = r.get(i).copied().unwrap_or(f64::NAN);
            if v.is_finite() || (first && v.is_nan()) {
                Ok(v)
            } else {
                Err(bad(field, v))
            }
        };
        let end = [xy(5, "end.x")?, xy(6, "end.y")?, num(7, "end.z")?];
        let arc = if flag(8, "arc")? {
            Some(MoveArc {
                cx: num(9, "arc.cx")?,
                cy: num(10, "arc.cy")?,
                r: num(11, "arc.r")?,
                start: num(12, "arc.start")?,
                sweep: num(13, "arc.sweep")?,
            })
        } else {
            None
        };
        Ok(Self {
            print,
            start,
            end,
            arc,
            layer: int(14, "layer")?,
            leg: int(15, "leg")?,
            stroke: int(16, "stroke")?,
            structure: int(17, "structure")?,
            xy_length: num(18, "xy_length")?,
        })
    }
}

/// The moves of a packed table (`rows` of [`COLUMNS`] numbers each, row-major).
///
/// # Errors
/// The first bad row ([`ProgramMove::from_row`]); a table whose length is not a whole
/// number of rows is reported as row `len / COLUMNS`, field `columns`.
pub fn moves_from_table(table: &[f64]) -> Result<Vec<ProgramMove>, RowProblem> {
    if !table.len().is_multiple_of(COLUMNS) {
        return Err(RowProblem {
            row: table.len() / COLUMNS,
            field: "columns",
            #[allow(clippy::cast_precision_loss)]
            value: (table.len() % COLUMNS) as f64,
        });
    }
    table
        .chunks_exact(COLUMNS)
        .enumerate()
        .map(|(i, r)| ProgramMove::from_row(i, r))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row() -> Vec<f64> {
        vec![
            1.0, 1.0, 0.0, 0.0, 5.0, 10.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 3.0, -1.0,
            -1.0, 10.0,
        ]
    }

    #[test]
    fn a_row_reads_and_bad_values_are_named() {
        let m = ProgramMove::from_row(3, &row()).unwrap();
        assert!(m.print && m.arc.is_none() && m.layer == 2 && m.leg == 3);
        let mut r = row();
        r[7] = f64::INFINITY;
        let e = ProgramMove::from_row(3, &r).unwrap_err();
        assert_eq!((e.row, e.field), (3, "end.z"));
        let mut r = row();
        r[14] = 1e300;
        assert_eq!(ProgramMove::from_row(0, &r).unwrap_err().field, "layer");
        let mut r = row();
        r[5] = f64::NAN;
        assert_eq!(ProgramMove::from_row(1, &r).unwrap_err().field, "end.x");
        assert!(moves_from_table(&r[..5]).is_err());
    }
}
