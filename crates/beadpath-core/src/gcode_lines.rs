//! The G-code lines of a program's moves (Marlin / RepRap dialect), the numeric part of
//! `beadpath.export.gcode`: layer and leg comments, `G0` / `G1` / `G2` / `G3` with the
//! words that changed (X Y when the position does, Z when the height does, I J for an
//! arc, the rotary axis when the heading turns, E per printing move, F when the feed
//! changes), and the process events between moves whose words depend on that state
//! (E of a retraction or priming, a turn in place). Lines that carry user text (pump
//! commands, waits) are written by Python and passed in whole.
//!
//! Numbers are written as Python writes them: `{:.d}` (Rust's fixed notation rounds the
//! exact binary value half to even, as Python's does) and [`number`] trims trailing
//! zeros the way `beadpath.export.gcode.number` does.

use crate::program_moves::ProgramMove;
use std::collections::HashMap;
use std::fmt::Write;

/// `x` with at most `d` decimals, trailing zeros dropped (`-0` is `0`).
#[must_use]
pub fn number(x: f64, d: usize) -> String {
    let mut s = format!("{x:.d$}");
    if s.contains('.') {
        let t = s.trim_end_matches('0').trim_end_matches('.').len();
        s.truncate(t);
    }
    if s == "-0" || s.is_empty() {
        "0".to_string()
    } else {
        s
    }
}

/// `x` rounded to one decimal as Python's `round(x, 1)` does (the correctly rounded
/// decimal, read back).
#[must_use]
pub fn round1(x: f64) -> f64 {
    if !x.is_finite() {
        return x;
    }
    format!("{x:.1}").parse().unwrap_or(x)
}

/// How the program's moves are written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GcodeFormat {
    /// Decimals of X, Y, Z, I, J.
    pub xy_decimals: usize,
    /// Decimals of E.
    pub e_decimals: usize,
    /// Relative E (`M83`); absolute otherwise.
    pub relative: bool,
    /// Feed of printing moves (mm/min).
    pub print_feed: f64,
    /// Feed of travels (mm/min).
    pub travel_feed: f64,
    /// The rotary axis letter that follows the heading ("" for none).
    pub axis: String,
    /// The program's bead area (mm²).
    pub bead_area: f64,
    /// The feedstock's area (mm², 1 for volumetric E).
    pub feed_area: f64,
    /// Each stroke's bead area (a print); others use `bead_area`.
    pub areas: HashMap<i64, f64>,
    /// Each layer's z, as the layer comments show it.
    pub layer_z: HashMap<i64, f64>,
}

/// A process event before a move whose line the writer makes.
#[derive(Clone, Debug, PartialEq)]
pub enum GcodeEvent {
    /// A whole line, written as it is.
    Line(String),
    /// An E move of `amount` (negative: back) followed by `tail` (its F word and
    /// comment); the next motion repeats its feed.
    Extrude {
        /// E amount (mm or mm³).
        amount: f64,
        /// The rest of the line after the E word, e.g. `" F1800 ; retract"`.
        tail: String,
    },
    /// A turn of the nozzle in place to `heading` (deg), when there is a rotary axis.
    Turn(f64),
}

/// What the machine was last told.
#[derive(Clone, Debug, Default)]
struct State {
    z: Option<f64>,
    f: Option<f64>,
    xy: Option<(String, String)>,
    layer: Option<i64>,
    leg: Option<i64>,
    kind: Option<bool>,
    stroke: i64,
    e_total: f64,
    a: Option<f64>,
}

/// The writer of a program's move lines.
struct Writer<'a> {
    fmt: &'a GcodeFormat,
    st: State,
    out: String,
    z_eps: f64,
}

impl Writer<'_> {
    fn line(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }

    fn rotary(&mut self, heading: f64) -> Option<String> {
        if self.fmt.axis.is_empty() || self.st.a.is_some_and(|a| (heading - a).abs() <= 5e-4) {
            return None;
        }
        self.st.a = Some(heading);
        Some(format!("{}{}", self.fmt.axis, number(heading, 3)))
    }

    fn event(&mut self, e: &GcodeEvent) {
        match e {
            GcodeEvent::Line(s) => self.line(s),
            GcodeEvent::Extrude { amount, tail } => {
                let de = self.fmt.e_decimals;
                let word = if self.fmt.relative {
                    format!("E{amount:.de$}")
                } else {
                    self.st.e_total += amount;
                    format!("E{:.de$}", self.st.e_total)
                };
                let l = format!("G1 {word}{tail}");
                self.line(&l);
                self.st.f = None;
            }
            GcodeEvent::Turn(h) => {
                if let Some(w) = self.rotary(*h) {
                    let l = format!("G1 {w} ; turn the nozzle in place");
                    self.line(&l);
                }
            }
        }
    }

    fn motion(&mut self, m: &ProgramMove, heading: Option<f64>, speed: Option<f64>) {
        let (dx, de) = (self.fmt.xy_decimals, self.fmt.e_decimals);
        if Some(m.layer) != self.st.layer {
            self.st.layer = Some(m.layer);
            self.st.leg = None;
            self.st.kind = None;
            let z = self.fmt.layer_z.get(&m.layer).copied().unwrap_or(f64::NAN);
            let l = format!(";LAYER:{} Z={z:.dx$}", m.layer);
            self.line(&l);
        }
        let moved = m.start.is_none_or(|s| s != m.end);
        if m.print
            && (Some(m.leg) != self.st.leg
                || self.st.kind != Some(true)
                || m.stroke != self.st.stroke)
        {
            let l = if m.stroke >= 0 {
                format!(
                    "; stroke {} structure {} leg {}",
                    m.stroke, m.structure, m.leg
                )
            } else if m.leg < 0 {
                "; purge line".to_string()
            } else {
                format!("; leg {}", m.leg)
            };
            self.line(&l);
        } else if !m.print && self.st.kind != Some(false) {
            self.line(if moved { "; travel" } else { "; pump stop" });
        }
        self.st.leg = Some(m.leg);
        self.st.kind = Some(m.print);
        self.st.stroke = m.stroke;
        let mut words = String::with_capacity(64);
        words.push_str(if !m.print {
            "G0"
        } else if let Some(arc) = &m.arc {
            if arc.sweep > 0.0 {
                "G3"
            } else {
                "G2"
            }
        } else {
            "G1"
        });
        let mut n = 1;
        let [x, y, z] = m.end;
        if !x.is_nan() {
            let xy = (number(x, dx), number(y, dx));
            if self.st.xy.as_ref() != Some(&xy) || m.arc.is_some() || !moved {
                let _ = write!(words, " X{} Y{}", xy.0, xy.1);
                n += 2;
                self.st.xy = Some(xy);
            }
        }
        if self.st.z.is_none_or(|z0| (z - z0).abs() > self.z_eps) {
            let _ = write!(words, " Z{}", number(z, dx));
            n += 1;
            self.st.z = Some(z);
        }
        if let (Some(arc), Some(s)) = (&m.arc, m.start) {
            let _ = write!(
                words,
                " I{} J{}",
                number(arc.cx - s[0], dx),
                number(arc.cy - s[1], dx)
            );
            n += 2;
        }
        if let Some(h) = heading {
            if let Some(w) = self.rotary(h) {
                words.push(' ');
                words.push_str(&w);
                n += 1;
            }
        }
        if m.print {
            let area = self
                .fmt
                .areas
                .get(&m.stroke)
                .copied()
                .unwrap_or(self.fmt.bead_area);
            let e = area * m.xy_length / self.fmt.feed_area;
            if self.fmt.relative {
                let _ = write!(words, " E{e:.de$}");
            } else {
                self.st.e_total += e;
                let _ = write!(words, " E{:.de$}", self.st.e_total);
            }
            n += 1;
        }
        let mut f = if m.print {
            self.fmt.print_feed
        } else {
            self.fmt.travel_feed
        };
        if m.print {
            if let Some(v) = speed {
                f = round1(v * 60.0);
            }
        }
        if self.st.f != Some(f) {
            let _ = write!(words, " F{}", number(f, 1));
            n += 1;
            self.st.f = Some(f);
        }
        if n > 1 {
            self.line(&words);
        }
    }
}

/// The lines (each ending in a newline) of `moves` under `fmt`, with `events[i]` before
/// move `i` (`moves.len()`: after the last); `headings` and `speeds` per move when the
/// nozzle follows the tangent or the flow follows the motion (empty otherwise).
#[must_use]
pub fn gcode_lines(
    moves: &[ProgramMove],
    fmt: &GcodeFormat,
    events: &[(usize, GcodeEvent)],
    headings: &[f64],
    speeds: &[f64],
) -> String {
    #[allow(clippy::cast_possible_wrap, clippy::cast_possible_truncation)]
    let z_eps = 10f64.powf(-(fmt.xy_decimals as f64)) / 2.0;
    let mut w = Writer {
        fmt,
        st: State {
            stroke: -1,
            ..State::default()
        },
        out: String::with_capacity(moves.len() * 48),
        z_eps,
    };
    let mut ev = events.iter().peekable();
    for (i, m) in moves.iter().enumerate() {
        while let Some((_, e)) = ev.next_if(|(k, _)| *k <= i) {
            w.event(e);
        }
        w.motion(m, headings.get(i).copied(), speeds.get(i).copied());
    }
    for (_, e) in ev {
        w.event(e);
    }
    w.out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_trimmed_like_python() {
        assert_eq!(number(1.5, 3), "1.5");
        assert_eq!(number(2.0, 3), "2");
        assert_eq!(number(-0.0001, 3), "0");
        assert_eq!(number(-1.25, 1), "-1.2");
        assert_eq!(number(0.0, 0), "0");
        assert!((round1(1.23456) - 1.2).abs() < 1e-15);
    }

    #[test]
    fn a_layer_writes_only_what_changes() {
        let mut fmt = GcodeFormat {
            xy_decimals: 3,
            e_decimals: 5,
            relative: true,
            print_feed: 3600.0,
            travel_feed: 9000.0,
            bead_area: 2.0,
            feed_area: 1.0,
            ..GcodeFormat::default()
        };
        fmt.layer_z.insert(0, 5.0);
        let mv = |print: bool, start: Option<[f64; 3]>, end: [f64; 3], xy: f64| ProgramMove {
            print,
            start,
            end,
            arc: None,
            layer: 0,
            leg: if print { 0 } else { -1 },
            stroke: -1,
            structure: -1,
            xy_length: xy,
        };
        let moves = [
            mv(false, None, [f64::NAN, f64::NAN, 10.0], 0.0),
            mv(false, Some([0.0, 0.0, 10.0]), [0.0, 0.0, 5.0], 0.0),
            mv(true, Some([0.0, 0.0, 5.0]), [10.0, 0.0, 5.0], 10.0),
        ];
        let text = gcode_lines(
            &moves,
            &fmt,
            &[(2, GcodeEvent::Line("M3".into()))],
            &[],
            &[],
        );
        assert_eq!(
            text,
            ";LAYER:0 Z=5.000\n; travel\nG0 Z10 F9000\nG0 X0 Y0 Z5\nM3\n; leg 0\nG1 X10 Y0 E20.00000 F3600\n"
        );
    }
}
