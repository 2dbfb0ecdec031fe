//! N-dimensional gridded tables with multilinear interpolation.
//!
//! Aerodynamic coefficients, engine maps and sensor tables are gridded over named
//! variables (Mach, alpha, deflections, ...). A [`Table`] holds the breakpoints of each axis,
//! the values in row-major order (last axis fastest) and, per axis, an explicit policy for
//! inputs outside the breakpoints: clamp to the end value, extrapolate linearly from the end
//! interval, or report an error. Nothing is silently extended.
//!
//! Lookups allocate nothing. Each axis is searched once per lookup (binary search); callers
//! that evaluate several tables over the same axis can search once with [`Axis::bracket`]
//! and pass the brackets to [`Table::eval_brackets`]; several tables over the very same
//! axes are faster still as one [`TableSet`], which finds the cell once and reads all the
//! tables' corner values from neighbouring memory.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The most axes a table may have. Lookups keep their working set on the stack.
pub const MAX_AXES: usize = 6;

/// What a lookup does with an input outside an axis's breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum OutOfRange {
    /// Hold the value at the nearest end breakpoint.
    #[default]
    Clamp,
    /// Extend the end interval's slope.
    Extrapolate,
    /// Return [`TableError::OutOfRange`].
    Error,
}

/// Errors from building or evaluating a table. Messages name the axis and the value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableError {
    /// A table needs between 1 and [`MAX_AXES`] axes.
    #[error("a table needs 1 to {MAX_AXES} axes, got {0}")]
    AxisCount(usize),
    /// An axis without breakpoints.
    #[error("axis '{axis}': no breakpoints")]
    EmptyAxis {
        /// Axis name.
        axis: String,
    },
    /// Breakpoints must be finite and strictly increasing.
    #[error("axis '{axis}': breakpoints not increasing at index {index} ({prev} then {next})")]
    NotIncreasing {
        /// Axis name.
        axis: String,
        /// Index of the offending breakpoint.
        index: usize,
        /// The breakpoint before it.
        prev: f64,
        /// The offending breakpoint.
        next: f64,
    },
    /// Tables combined into a [`TableSet`] must have identical axes.
    #[error("table {index} of the set has different axes from table 0")]
    AxesDiffer {
        /// Index of the first table whose axes differ.
        index: usize,
    },
    /// A breakpoint or value is NaN or infinite.
    #[error("{what} {index} is not finite ({value})")]
    NotFinite {
        /// "axis 'x' breakpoint" or "value".
        what: String,
        /// Its index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The number of values must equal the product of the axis lengths.
    #[error("expected {expected} values (product of axis lengths), got {got}")]
    ValueCount {
        /// Product of the axis lengths.
        expected: usize,
        /// Values supplied.
        got: usize,
    },
    /// The lookup got a different number of inputs than the table has axes.
    #[error("lookup with {got} inputs on a table of {expected} axes")]
    InputCount {
        /// Axes of the table.
        expected: usize,
        /// Inputs supplied.
        got: usize,
    },
    /// An input outside an axis whose policy is [`OutOfRange::Error`].
    #[error("axis '{axis}': value {value} outside [{min}, {max}]")]
    OutOfRange {
        /// Axis name.
        axis: String,
        /// The input.
        value: f64,
        /// First breakpoint.
        min: f64,
        /// Last breakpoint.
        max: f64,
    },
    /// A NaN input.
    #[error("axis '{axis}': input is NaN")]
    NanInput {
        /// Axis name.
        axis: String,
    },
}

/// One axis of a table: a name, strictly increasing breakpoints and an out-of-range policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AxisData", into = "AxisData")]
pub struct Axis {
    name: String,
    breakpoints: Vec<f64>,
    policy: OutOfRange,
    /// `1 / (b[i+1] - b[i])` per interval, so that [`Axis::bracket`] multiplies instead of
    /// dividing (a division's latency sits on every lookup's path).
    inverse_widths: Vec<f64>,
}

/// The serialised form of an axis; deserialising goes through [`Axis::new`]'s checks.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct AxisData {
    name: String,
    breakpoints: Vec<f64>,
    policy: OutOfRange,
}

impl TryFrom<AxisData> for Axis {
    type Error = TableError;
    fn try_from(d: AxisData) -> Result<Self, TableError> {
        Axis::new(d.name, d.breakpoints, d.policy)
    }
}

impl From<Axis> for AxisData {
    fn from(a: Axis) -> Self {
        AxisData {
            name: a.name,
            breakpoints: a.breakpoints,
            policy: a.policy,
        }
    }
}

/// Where an input falls on an axis: the lower breakpoint index and the fraction of the
/// interval (outside [0, 1] only when extrapolating).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bracket {
    /// Index of the lower breakpoint of the interval.
    pub index: usize,
    /// Position within the interval, 0 at `index`, 1 at `index + 1`.
    pub fraction: f64,
}

impl Axis {
    /// Builds an axis, checking the breakpoints are finite and strictly increasing.
    pub fn new(
        name: impl Into<String>,
        breakpoints: Vec<f64>,
        policy: OutOfRange,
    ) -> Result<Self, TableError> {
        let name = name.into();
        if breakpoints.is_empty() {
            return Err(TableError::EmptyAxis { axis: name });
        }
        for (i, &b) in breakpoints.iter().enumerate() {
            if !b.is_finite() {
                return Err(TableError::NotFinite {
                    what: format!("axis '{name}' breakpoint"),
                    index: i,
                    value: b,
                });
            }
        }
        for (i, w) in breakpoints.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(TableError::NotIncreasing {
                    axis: name,
                    index: i + 1,
                    prev: w[0],
                    next: w[1],
                });
            }
        }
        let inverse_widths = breakpoints
            .windows(2)
            .map(|w| 1.0 / (w[1] - w[0]))
            .collect();
        Ok(Self {
            name,
            breakpoints,
            policy,
            inverse_widths,
        })
    }

    /// The axis name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The breakpoints.
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// The out-of-range policy.
    pub fn policy(&self) -> OutOfRange {
        self.policy
    }

    /// Finds the interval holding `x` and the fraction within it, applying the policy.
    /// An axis with one breakpoint is constant along itself: index 0, fraction 0.
    #[inline]
    pub fn bracket(&self, x: f64) -> Result<Bracket, TableError> {
        self.bracket_near(x, usize::MAX)
    }

    /// As [`Axis::bracket`], trying interval `hint` first (e.g. the one found last time):
    /// the same answer, without the binary search when the input has stayed in that
    /// interval, which along a simulated trajectory it nearly always has. Any `hint` is
    /// valid; one that is not the interval (or not an interval) only costs the search.
    #[inline]
    pub fn bracket_near(&self, x: f64, hint: usize) -> Result<Bracket, TableError> {
        let bp = &self.breakpoints;
        let n = bp.len();
        if x.is_nan() {
            return Err(TableError::NanInput {
                axis: self.name.clone(),
            });
        }
        if n == 1 {
            return Ok(Bracket::default());
        }
        let (lo, hi) = (bp[0], bp[n - 1]);
        if (x < lo || x > hi) && self.policy == OutOfRange::Error {
            return Err(TableError::OutOfRange {
                axis: self.name.clone(),
                value: x,
                min: lo,
                max: hi,
            });
        }
        // The last breakpoint at or below x, limited to an interior interval: the hinted
        // interval when x lies in it (the first and last intervals extend outward, as the
        // limit does), else by search.
        let last = n - 2;
        let index =
            if hint <= last && (hint == 0 || bp[hint] <= x) && (hint == last || x < bp[hint + 1]) {
                hint
            } else {
                bp.partition_point(|&b| b <= x).clamp(1, n - 1) - 1
            };
        let fraction = (x - bp[index]) * self.inverse_widths[index];
        let fraction = match self.policy {
            OutOfRange::Clamp => fraction.clamp(0.0, 1.0),
            OutOfRange::Extrapolate | OutOfRange::Error => fraction,
        };
        Ok(Bracket { index, fraction })
    }
}

/// A gridded table of values over up to [`MAX_AXES`] axes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TableData", into = "TableData")]
pub struct Table {
    axes: Vec<Axis>,
    values: Vec<f64>,
    layout: Layout,
}

/// Where the values of a grid of `width` interleaved tables sit in memory: point-major
/// (all tables' values at one grid point together), the last axis fastest.
#[derive(Debug, Clone, PartialEq)]
struct Layout {
    width: usize,
    /// Offset in the values of each corner of a cell from its lowest corner (bit k of the
    /// corner index selects the upper breakpoint of axis k); an axis of one breakpoint adds
    /// nothing, so its upper corner coincides with its lower one.
    corner_offsets: Vec<usize>,
    /// Values between successive breakpoints of each axis.
    strides: [usize; MAX_AXES],
}

impl Layout {
    fn new(axes: &[Axis], width: usize) -> Self {
        let mut strides = [0; MAX_AXES];
        let mut steps = [0; MAX_AXES];
        let mut stride = width;
        for (k, a) in axes.iter().enumerate().rev() {
            strides[k] = stride;
            steps[k] = if a.breakpoints.len() > 1 { stride } else { 0 };
            stride *= a.breakpoints.len();
        }
        let corner_offsets = (0..1usize << axes.len())
            .map(|c| {
                (0..axes.len())
                    .filter(|k| c >> k & 1 == 1)
                    .map(|k| steps[k])
                    .sum()
            })
            .collect();
        Self {
            width,
            corner_offsets,
            strides,
        }
    }

    /// Checks brackets (one per axis) index an interior interval of `axes`.
    fn check(axes: &[Axis], brackets: &[Bracket]) -> Result<(), TableError> {
        if brackets.len() != axes.len() {
            return Err(TableError::InputCount {
                expected: axes.len(),
                got: brackets.len(),
            });
        }
        for (a, b) in axes.iter().zip(brackets) {
            let len = a.breakpoints.len();
            if b.index + 1 >= len.max(2) {
                return Err(TableError::OutOfRange {
                    axis: a.name.clone(),
                    value: b.index as f64,
                    min: 0.0,
                    max: len.saturating_sub(2) as f64,
                });
            }
        }
        Ok(())
    }

    /// Multilinear interpolation of every table of the grid into `out` (length `width`):
    /// gathers the 2^n corners of the bracketing cell, then collapses them one axis at a
    /// time (2^n - 1 linear interpolations per table).
    ///
    /// The tables' values at one grid point sit side by side, so each corner of the cell is
    /// one contiguous run of `width` values: the one-, two- and three-axis cases that aero
    /// data are made of slice those runs once and sweep all tables together (straight-line
    /// code the compiler vectorises, no per-value bounds checks); more axes take the general
    /// collapse.
    #[inline]
    fn interpolate(&self, values: &[f64], brackets: &[Bracket], out: &mut [f64]) {
        let mut base = 0;
        for (k, b) in brackets.iter().enumerate() {
            base += b.index * self.strides[k];
        }
        let w = self.width;
        let out = &mut out[..w];
        let o = &self.corner_offsets;
        // Each corner sliced to exactly `w` values, so the sweeps index without checks.
        let corner = |c: usize| &values[base + o[c]..][..w];
        let lerp = |a: f64, b: f64, f: f64| a + f * (b - a);
        match brackets {
            [x] => {
                let (c0, c1) = (corner(0), corner(1));
                let f = x.fraction;
                for j in 0..w {
                    out[j] = lerp(c0[j], c1[j], f);
                }
            }
            [x, y] => {
                let (c0, c1, c2, c3) = (corner(0), corner(1), corner(2), corner(3));
                let (fx, fy) = (x.fraction, y.fraction);
                for j in 0..w {
                    out[j] = lerp(lerp(c0[j], c1[j], fx), lerp(c2[j], c3[j], fx), fy);
                }
            }
            [x, y, z] => {
                let (c0, c1, c2, c3) = (corner(0), corner(1), corner(2), corner(3));
                let (c4, c5, c6, c7) = (corner(4), corner(5), corner(6), corner(7));
                let (fx, fy, fz) = (x.fraction, y.fraction, z.fraction);
                for j in 0..w {
                    let a = lerp(lerp(c0[j], c1[j], fx), lerp(c2[j], c3[j], fx), fy);
                    let b = lerp(lerp(c4[j], c5[j], fx), lerp(c6[j], c7[j], fx), fy);
                    out[j] = lerp(a, b, fz);
                }
            }
            _ => {
                for (j, y) in out.iter_mut().enumerate() {
                    let v = &values[base + j..];
                    *y = if brackets.len() <= 4 {
                        self.collapse::<16>(v, brackets)
                    } else {
                        self.collapse::<{ 1 << MAX_AXES }>(v, brackets)
                    };
                }
            }
        }
    }

    #[inline]
    fn collapse<const N: usize>(&self, values: &[f64], brackets: &[Bracket]) -> f64 {
        let corners = 1usize << brackets.len();
        let mut v = [0.0; N];
        for (vc, off) in v[..corners].iter_mut().zip(&self.corner_offsets) {
            *vc = values[*off];
        }
        // Axis k is bit k of the corner index: pair corners 2i and 2i+1 along axis 0,
        // which leaves the remaining axes as the bits of i, and repeat.
        let mut len = corners;
        for b in brackets {
            len /= 2;
            for i in 0..len {
                let (lo, hi) = (v[2 * i], v[2 * i + 1]);
                v[i] = lo + b.fraction * (hi - lo);
            }
        }
        v[0]
    }
}

/// The serialised form of a table: axes and row-major values.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct TableData {
    axes: Vec<Axis>,
    values: Vec<f64>,
}

impl TryFrom<TableData> for Table {
    type Error = TableError;
    fn try_from(d: TableData) -> Result<Self, TableError> {
        Table::new(d.axes, d.values)
    }
}

impl From<Table> for TableData {
    fn from(t: Table) -> Self {
        TableData {
            axes: t.axes,
            values: t.values,
        }
    }
}

impl Table {
    /// Builds a table from its axes and its values in row-major order (the last axis varies
    /// fastest), checking the count and that every value is finite.
    pub fn new(axes: Vec<Axis>, values: Vec<f64>) -> Result<Self, TableError> {
        if axes.is_empty() || axes.len() > MAX_AXES {
            return Err(TableError::AxisCount(axes.len()));
        }
        let expected: usize = axes.iter().map(|a| a.breakpoints.len()).product();
        if values.len() != expected {
            return Err(TableError::ValueCount {
                expected,
                got: values.len(),
            });
        }
        if let Some((i, &v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(TableError::NotFinite {
                what: "value".into(),
                index: i,
                value: v,
            });
        }
        Ok(Self {
            layout: Layout::new(&axes, 1),
            axes,
            values,
        })
    }

    /// A one-axis table, the common case of a curve y(x).
    pub fn curve(
        name: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
        policy: OutOfRange,
    ) -> Result<Self, TableError> {
        Self::new(vec![Axis::new(name, x, policy)?], y)
    }

    /// The axes, in order.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// The values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Interpolates the table at `x` (one input per axis, in axis order).
    #[inline]
    pub fn eval(&self, x: &[f64]) -> Result<f64, TableError> {
        let n = self.axes.len();
        if x.len() != n {
            return Err(TableError::InputCount {
                expected: n,
                got: x.len(),
            });
        }
        let mut brackets = [Bracket::default(); MAX_AXES];
        for k in 0..n {
            brackets[k] = self.axes[k].bracket(x[k])?;
        }
        Ok(self.interpolate(&brackets[..n]))
    }

    /// Interpolates with brackets found beforehand by [`Axis::bracket`] on axes equal to
    /// this table's (the caller's responsibility; indices are checked).
    pub fn eval_brackets(&self, brackets: &[Bracket]) -> Result<f64, TableError> {
        Layout::check(&self.axes, brackets)?;
        Ok(self.interpolate(brackets))
    }

    #[inline]
    fn interpolate(&self, brackets: &[Bracket]) -> f64 {
        let mut y = [0.0];
        self.layout.interpolate(&self.values, brackets, &mut y);
        y[0]
    }
}

/// Several tables over identical axes, evaluated together: one cell search, one base
/// offset, and the tables' values at each grid point side by side in memory, so the
/// lookups of an aerodynamic build-up whose terms share (Mach, alpha, deflection) grids
/// cost little more than one.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSet {
    axes: Vec<Axis>,
    values: Vec<f64>,
    layout: Layout,
}

impl TableSet {
    /// Combines `tables` (at least one, all with the same axes: names, breakpoints and
    /// policies); table `j` is output `j` of [`TableSet::eval_brackets_into`].
    pub fn new(tables: &[&Table]) -> Result<Self, TableError> {
        let Some(first) = tables.first() else {
            return Err(TableError::AxisCount(0));
        };
        if let Some(index) = tables.iter().position(|t| t.axes != first.axes) {
            return Err(TableError::AxesDiffer { index });
        }
        let width = tables.len();
        let points = first.values.len();
        let mut values = Vec::with_capacity(points * width);
        for i in 0..points {
            values.extend(tables.iter().map(|t| t.values[i]));
        }
        Ok(Self {
            layout: Layout::new(&first.axes, width),
            axes: first.axes.clone(),
            values,
        })
    }

    /// The shared axes.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Number of tables.
    pub fn width(&self) -> usize {
        self.layout.width
    }

    /// Interpolates every table with brackets found by [`Axis::bracket`] on the set's axes,
    /// writing table `j` to `out[j]`; `out` must hold [`TableSet::width`] values.
    #[inline]
    pub fn eval_brackets_into(
        &self,
        brackets: &[Bracket],
        out: &mut [f64],
    ) -> Result<(), TableError> {
        Layout::check(&self.axes, brackets)?;
        if out.len() < self.layout.width {
            return Err(TableError::InputCount {
                expected: self.layout.width,
                got: out.len(),
            });
        }
        self.layout.interpolate(&self.values, brackets, out);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn axis(name: &str, bp: &[f64], policy: OutOfRange) -> Axis {
        Axis::new(name, bp.to_vec(), policy).unwrap()
    }

    /// A 3-D table of an affine function f = 1 + 2x - 3y + 0.5z is reproduced exactly by
    /// multilinear interpolation anywhere inside the grid and, when extrapolating, outside.
    fn affine_table(policy: OutOfRange) -> Table {
        let xs = [0.0, 1.0, 2.5, 4.0];
        let ys = [-1.0, 0.0, 2.0];
        let zs = [10.0, 20.0];
        let mut v = Vec::new();
        for &x in &xs {
            for &y in &ys {
                for &z in &zs {
                    v.push(1.0 + 2.0 * x - 3.0 * y + 0.5 * z);
                }
            }
        }
        Table::new(
            vec![
                axis("x", &xs, policy),
                axis("y", &ys, policy),
                axis("z", &zs, policy),
            ],
            v,
        )
        .unwrap()
    }

    #[test]
    fn one_d_curve_interpolates_and_clamps() {
        let t = Table::curve(
            "mach",
            vec![0.0, 1.0, 2.0],
            vec![0.0, 10.0, 30.0],
            OutOfRange::Clamp,
        )
        .unwrap();
        assert_eq!(t.eval(&[0.5]).unwrap(), 5.0);
        assert_eq!(t.eval(&[1.5]).unwrap(), 20.0);
        assert_eq!(t.eval(&[2.0]).unwrap(), 30.0);
        assert_eq!(t.eval(&[-1.0]).unwrap(), 0.0);
        assert_eq!(t.eval(&[9.0]).unwrap(), 30.0);
    }

    #[test]
    fn extrapolate_extends_end_slopes() {
        let t = Table::curve(
            "x",
            vec![0.0, 1.0, 2.0],
            vec![0.0, 10.0, 30.0],
            OutOfRange::Extrapolate,
        )
        .unwrap();
        assert_eq!(t.eval(&[-1.0]).unwrap(), -10.0);
        assert_eq!(t.eval(&[3.0]).unwrap(), 50.0);
    }

    #[test]
    fn error_policy_names_axis_and_value() {
        let t = affine_table(OutOfRange::Error);
        let e = t.eval(&[1.0, 5.0, 15.0]).unwrap_err();
        assert_eq!(e.to_string(), "axis 'y': value 5 outside [-1, 2]");
        let e = t.eval(&[f64::NAN, 0.0, 15.0]).unwrap_err();
        assert_eq!(e.to_string(), "axis 'x': input is NaN");
        assert!(matches!(t.eval(&[1.0]), Err(TableError::InputCount { .. })));
    }

    #[test]
    fn bad_definitions_are_reported() {
        let e = Axis::new("alpha", vec![0.0, 2.0, 1.0], OutOfRange::Clamp).unwrap_err();
        assert_eq!(
            e.to_string(),
            "axis 'alpha': breakpoints not increasing at index 2 (2 then 1)"
        );
        let a = axis("a", &[0.0, 1.0], OutOfRange::Clamp);
        let e = Table::new(vec![a.clone()], vec![1.0]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "expected 2 values (product of axis lengths), got 1"
        );
        let e = Table::new(vec![a], vec![1.0, f64::NAN]).unwrap_err();
        assert!(e.to_string().contains("value 1 is not finite"));
        assert!(Table::new(vec![], vec![]).is_err());
    }

    #[test]
    fn single_breakpoint_axis_is_constant() {
        let t = Table::new(
            vec![
                axis("a", &[0.0, 1.0], OutOfRange::Clamp),
                axis("b", &[5.0], OutOfRange::Clamp),
            ],
            vec![1.0, 3.0],
        )
        .unwrap();
        assert_eq!(t.eval(&[0.5, 100.0]).unwrap(), 2.0);
    }

    #[test]
    fn serde_round_trip_validates() {
        let t = affine_table(OutOfRange::Clamp);
        let s = serde_json::to_string(&t).unwrap();
        let back: Table = serde_json::from_str(&s).unwrap();
        assert_eq!(back, t);
        let bad = r#"{"axes":[{"name":"m","breakpoints":[1.0,0.5],"policy":"clamp"}],"values":[1.0,2.0]}"#;
        let e = serde_json::from_str::<Table>(bad).unwrap_err().to_string();
        assert!(e.contains("axis 'm': breakpoints not increasing"), "{e}");
    }

    #[test]
    fn shared_brackets_give_the_same_answer() {
        let t = affine_table(OutOfRange::Clamp);
        let x = [1.7, 0.3, 12.0];
        let b: Vec<Bracket> = t
            .axes()
            .iter()
            .zip(x)
            .map(|(a, v)| a.bracket(v).unwrap())
            .collect();
        assert_eq!(t.eval_brackets(&b).unwrap(), t.eval(&x).unwrap());
        let bad = [Bracket {
            index: 9,
            fraction: 0.0,
        }; 3];
        assert!(t.eval_brackets(&bad).is_err());
    }

    /// A set of two tables (f and 2f - 1 over the same axes) gives each table's own answer;
    /// tables with different axes are refused.
    #[test]
    fn table_set_matches_its_tables() {
        let t = affine_table(OutOfRange::Extrapolate);
        let doubled: Vec<f64> = t.values().iter().map(|v| 2.0 * v - 1.0).collect();
        let u = Table::new(t.axes().to_vec(), doubled).unwrap();
        let set = TableSet::new(&[&t, &u]).unwrap();
        assert_eq!(set.width(), 2);
        for x in [[1.7, 0.3, 12.0], [-0.5, 2.5, 25.0], [4.0, -1.0, 10.0]] {
            let b: Vec<Bracket> = set
                .axes()
                .iter()
                .zip(x)
                .map(|(a, v)| a.bracket(v).unwrap())
                .collect();
            let mut out = [0.0; 2];
            set.eval_brackets_into(&b, &mut out).unwrap();
            assert_eq!(out[0], t.eval(&x).unwrap());
            assert_eq!(out[1], u.eval(&x).unwrap());
        }
        let other = Table::curve("x", vec![0.0, 1.0], vec![0.0, 1.0], OutOfRange::Clamp).unwrap();
        assert_eq!(
            TableSet::new(&[&t, &other]).unwrap_err(),
            TableError::AxesDiffer { index: 1 }
        );
        assert!(TableSet::new(&[]).is_err());
    }

    proptest! {
        /// Any hint, right, wrong or out of range, gives the bracket the search gives.
        #[test]
        fn hinted_bracket_is_the_searched_one(
            x in -3.0f64..14.0, hint in 0usize..12, policy in 0usize..2,
        ) {
            let policy = [OutOfRange::Clamp, OutOfRange::Extrapolate][policy];
            let a = axis("x", &[0.0, 1.0, 2.5, 3.0, 7.0, 8.0, 10.0], policy);
            prop_assert_eq!(a.bracket_near(x, hint).unwrap(), a.bracket(x).unwrap());
            // Exactly on breakpoints too.
            for &b in a.breakpoints() {
                prop_assert_eq!(a.bracket_near(b, hint).unwrap(), a.bracket(b).unwrap());
            }
            prop_assert_eq!(a.bracket_near(x, usize::MAX).unwrap(), a.bracket(x).unwrap());
        }

        #[test]
        fn affine_functions_are_exact(x in 0.0f64..4.0, y in -1.0f64..2.0, z in 10.0f64..20.0) {
            let t = affine_table(OutOfRange::Clamp);
            let f = 1.0 + 2.0 * x - 3.0 * y + 0.5 * z;
            prop_assert!((t.eval(&[x, y, z]).unwrap() - f).abs() < 1e-12);
        }

        #[test]
        fn extrapolated_affine_functions_are_exact(x in -3.0f64..7.0, y in -4.0f64..5.0, z in 0.0f64..30.0) {
            let t = affine_table(OutOfRange::Extrapolate);
            let f = 1.0 + 2.0 * x - 3.0 * y + 0.5 * z;
            prop_assert!((t.eval(&[x, y, z]).unwrap() - f).abs() < 1e-10);
        }

        #[test]
        fn interpolation_stays_within_cell_values(x in -10.0f64..10.0, y in -10.0f64..10.0) {
            // A bilinear table of arbitrary values: the result never leaves [min, max].
            let t = Table::new(
                vec![axis("x", &[-1.0, 0.0, 1.0], OutOfRange::Clamp), axis("y", &[0.0, 2.0], OutOfRange::Clamp)],
                vec![3.0, -1.0, 7.0, 2.0, 0.5, 4.0],
            ).unwrap();
            let v = t.eval(&[x, y]).unwrap();
            prop_assert!((-1.0..=7.0).contains(&v));
        }
    }
}
