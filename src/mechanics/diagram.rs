//! The compact push-function diagram (the paper's Figure 13).
//!
//! One line over `[0, 360)`: `x` at each convergent (stable) orientation,
//! `|` at each divergent one, `-` between, and `o` at both ends for the
//! wrap-around at 360°. Where a stable and a divergent orientation fall in one
//! cell the cell shows `#`.

use std::f64::consts::TAU;

use crate::angle;
use crate::mechanics::push::PushFunction;

/// Minimum diagram width: the two wrap marks and one cell.
pub const MIN_WIDTH: usize = 3;

/// The cell (0-based, among the `width - 2` inner cells) of an angle.
pub fn diagram_cell(theta: f64, width: usize) -> usize {
    let inner = width.saturating_sub(2).max(1);
    let f = angle::wrap_2pi(theta) / TAU;
    ((f * inner as f64) as usize).min(inner - 1)
}

/// The diagram's inner cells (without the wrap marks), one `char` each.
pub fn diagram_cells(pf: &PushFunction, width: usize) -> Vec<char> {
    let inner = width.saturating_sub(2).max(1);
    let mut cells = vec!['-'; inner];
    for s in &pf.stable {
        cells[diagram_cell(s.angle, width)] = 'x';
    }
    for d in &pf.divergent {
        let c = &mut cells[diagram_cell(d.angle, width)];
        *c = if *c == 'x' || *c == '#' { '#' } else { '|' };
    }
    cells
}

/// The compact diagram as a line of exactly `max(width, 3)` characters.
pub fn diagram(pf: &PushFunction, width: usize) -> String {
    let mut s = String::with_capacity(width.max(MIN_WIDTH));
    s.push('o');
    s.extend(diagram_cells(pf, width.max(MIN_WIDTH)));
    s.push('o');
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;

    #[test]
    fn triangle_diagram() {
        let part = Part::new("t", &[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        // 36 inner cells of 10° each: x at 63°, 180°, 270°; | at 135°, 206°, 345°.
        let d = diagram(&pf, 38);
        assert_eq!(d.chars().count(), 38);
        assert_eq!(d, "o------x------|----x-|------x------|-o");
    }

    #[test]
    fn any_width() {
        let part = Part::new("t", &[[0.0, 0.0], [60.0, 0.0], [0.0, 30.0]], None).unwrap();
        let pf = PushFunction::from_part(&part).unwrap();
        for w in 0..200 {
            assert_eq!(diagram(&pf, w).chars().count(), w.max(MIN_WIDTH));
        }
        assert_eq!(diagram(&pf, 3), "o#o");
    }
}
