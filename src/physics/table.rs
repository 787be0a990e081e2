//! Friction coefficient tables shared by the Cone and Dog clutch models (docs/design/cone.md
//! section 5): 1-D tables `y(x)` and 2-D tables `z(r, c)` with breakpoints given as parameters.
//!
//! The spec's rules, as implemented here:
//!
//! - Interpolation Linear: piecewise linear (1-D), bilinear (2-D).
//! - Interpolation Smooth: modified Akima ("makima"), exactly as
//!   `scipy.interpolate.Akima1DInterpolator(method="makima")` and MATLAB `makima`. Akima's
//!   method (H. Akima, "A new method of interpolation and smooth curve fitting based on local
//!   procedures", J. ACM 17(4), 1970) takes the node slope as a weighted mean of the neighbouring
//!   secants; the modified weights `|m_{i+1} - m_i| + |m_{i+1} + m_i| / 2` are those of Cleve
//!   Moler's 2019 blog "Makima piecewise cubic interpolation" (no overshoot on flat runs, no 0/0).
//!   The pieces are cubic Hermite polynomials with the table values and these node slopes.
//! - Extrapolation Linear: continue with the end slope of the interpolant (the end segment's
//!   secant for Linear, the end node's makima derivative for Smooth); Nearest: hold the end
//!   value; Error: fail with a message naming the value and the range.
//! - 2-D Smooth: makima along the velocity (column) axis in each temperature row, then makima
//!   along temperature through the row values. Extrapolation applies per axis.
//!
//! The lookup runs inside the integrator's right-hand side, so a table is plain `Copy` data in
//! fixed arrays of [`CAPACITY`] and evaluation allocates nothing. Evaluation takes a frozen
//! region ("segment") instead of locating the argument itself: with the region fixed the result
//! is a single polynomial piece, smooth in the argument, as the integrator needs while its mode
//! is frozen. The caller finds the region with [`Axis::segment`], watches [`Axis::edges`] as
//! event indicators, and looks the region up again at each located crossing.

use crate::variables::Num;

/// Largest number of breakpoints on an axis (the fixed size of the stored arrays).
pub const CAPACITY: usize = 10;

/// Points the makima slope helper accepts: the capacity, and the 11 points of
/// docs/design/numerics.md's test case T1, which checks the helper directly.
const MAX_POINTS: usize = 11;

/// Interpolation between breakpoints (the `interpolation_method` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Piecewise linear along each axis (bilinear in 2-D).
    Linear,
    /// Modified Akima (makima) cubic Hermite pieces along each axis.
    Smooth,
}

impl Interpolation {
    /// The parameter's enumeration name, as the messages quote it.
    fn name(self) -> &'static str {
        match self {
            Interpolation::Linear => "Linear",
            Interpolation::Smooth => "Smooth",
        }
    }

    /// Fewest breakpoints the method is defined for: a secant needs two points; makima's
    /// extended secants (`m_{-1} = 2 m_0 - m_1`, ...) need two secants, so three points.
    fn min_points(self) -> usize {
        match self {
            Interpolation::Linear => 2,
            Interpolation::Smooth => 3,
        }
    }
}

/// Behaviour outside the breakpoint range (the `extrapolation_method` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extrapolation {
    /// Continue with the end slope of the interpolant.
    Linear,
    /// Hold the end value.
    Nearest,
    /// Refuse the lookup ([`Axis::segment`] returns an error).
    Error,
}

/// A breakpoint axis: `n` strictly increasing finite values, `2 <= n <= CAPACITY`
/// (`3 <= n` for [`Interpolation::Smooth`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// Breakpoints; entries from `n` on are zero (so that `PartialEq` ignores the caller's unused
    /// parameter elements).
    x: [f64; CAPACITY],
    n: usize,
    /// The breakpoint parameter, for messages.
    name: &'static str,
}

impl Axis {
    /// Validates and stores the first `n` elements of `x`.
    ///
    /// `name` is the breakpoint parameter (e.g. `"w_vector"`), `length_name` its length
    /// parameter (e.g. `"n_w"`). Messages name parameter, value and rule, with 1-based indices
    /// (FMI structured names), e.g. `"n_w (1) must be at least 2 for interpolation_method =
    /// Linear"` or `"w_vector[3] (100) must be greater than w_vector[2] (100) (breakpoints
    /// strictly increasing)"`. Only the first `n` elements are checked.
    pub fn new(
        name: &'static str,
        length_name: &str,
        n: i32,
        x: &[f64; CAPACITY],
        interpolation: Interpolation,
    ) -> Result<Axis, String> {
        let min = interpolation.min_points();
        // A negative length fails the same rule as a too small one.
        let len = match usize::try_from(n) {
            Ok(len) if len >= min => len,
            _ => {
                return Err(format!(
                    "{length_name} ({n}) must be at least {min} for interpolation_method = {}",
                    interpolation.name()
                ));
            }
        };
        if len > CAPACITY {
            return Err(format!(
                "{length_name} ({n}) must be at most {CAPACITY} (the table capacity)"
            ));
        }
        let mut stored = [0.0; CAPACITY];
        for (i, (dst, &v)) in stored.iter_mut().zip(x).take(len).enumerate() {
            if !v.is_finite() {
                return Err(format!(
                    "{name}[{}] ({v}) must be a finite number",
                    i + 1,
                    v = Num(v)
                ));
            }
            // `i - 1` exists for all but the first; both values are finite here, so `<=` is
            // the exact negation of "greater than".
            if let Some(prev) = i.checked_sub(1).map(|j| x[j])
                && v <= prev
            {
                return Err(format!(
                    "{name}[{}] ({v}) must be greater than {name}[{i}] ({prev}) (breakpoints \
                     strictly increasing)",
                    i + 1,
                    v = Num(v),
                    prev = Num(prev)
                ));
            }
            *dst = v;
        }
        Ok(Axis {
            x: stored,
            n: len,
            name,
        })
    }

    /// The breakpoint parameter's name.
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// The breakpoints (the first `n` values).
    pub fn breakpoints(&self) -> &[f64] {
        &self.x[..self.n]
    }

    /// Region holding `arg`: 0 = below `x[0]`; `k` in `1..=n-1` = `[x[k-1], x[k])`; `n` = above
    /// `x[n-1]`.
    ///
    /// Exactly at an interior breakpoint `x[k]` the region is `k + 1` (the one to its right);
    /// exactly `x[0]` gives 1; exactly `x[n-1]` gives `n - 1` (the closed right end belongs to the
    /// table, so an argument resting on it needs no extrapolation and Error accepts it).
    /// With [`Extrapolation::Error`] an argument strictly outside `[x[0], x[n-1]]` is an error
    /// naming `what` (the argument, e.g. `"|w|"`), its value and the range; a NaN argument is
    /// always an error. Only these error paths allocate (the message).
    pub fn segment(
        &self,
        arg: f64,
        extrapolation: Extrapolation,
        what: &str,
    ) -> Result<usize, String> {
        let x = self.breakpoints();
        if arg.is_nan() {
            return Err(format!(
                "{what} (NaN) is not a number, so it has no place on {}",
                self.name
            ));
        }
        let (first, last) = (x[0], x[self.n - 1]);
        if extrapolation == Extrapolation::Error && (arg < first || arg > last) {
            return Err(format!(
                "{what} ({arg}) is outside the range [{first}, {last}] of {} (extrapolation_method = \
                 Error)",
                self.name,
                arg = Num(arg),
                first = Num(first),
                last = Num(last)
            ));
        }
        Ok(region(x, arg))
    }

    /// Two event indicators for region `seg` at `arg`: `[arg - lower edge, upper edge - arg]`.
    ///
    /// Both are positive while `arg` is strictly inside the region and one crosses zero when
    /// `arg` leaves it. An open side (below or above the table) gives 1.0: region 0 gives
    /// `[1.0, x[0] - arg]`, region `n` gives `[arg - x[n-1], 1.0]`. A region past `n` is taken
    /// as `n`.
    pub fn edges(&self, seg: usize, arg: f64) -> [f64; 2] {
        let x = self.breakpoints();
        let n = self.n;
        let lower = if seg == 0 {
            1.0
        } else {
            arg - x[seg.min(n) - 1]
        };
        let upper = if seg >= n { 1.0 } else { x[seg] - arg };
        [lower, upper]
    }
}

/// The region rule of [`Axis::segment`] on any sorted slice (no range check).
fn region(x: &[f64], arg: f64) -> usize {
    let n = x.len();
    if arg > x[n - 1] {
        n
    } else {
        // The number of breakpoints at or below `arg` is the region, except that the right end
        // itself stays in the last interior region. Below `x[0]` the count is 0.
        x.partition_point(|&b| b <= arg).min(n - 1)
    }
}

/// Makima node slopes `out[i]` of the points `(x[i], y[i])`; `x` strictly increasing, all three
/// slices of one length (any length: the capacity only bounds the stored tables).
///
/// With secants `m_i` (`i = 0..n-2`) extended by two on each side (`m_{-1} = 2 m_0 - m_1`,
/// `m_{-2} = 2 m_{-1} - m_0`, `m_{n-1} = 2 m_{n-2} - m_{n-3}`, `m_n = 2 m_{n-1} - m_{n-2}`),
/// `f1 = |m_{i+1} - m_i| + |m_{i+1} + m_i| / 2`, `f2 = |m_{i-1} - m_{i-2}| + |m_{i-1} + m_{i-2}| / 2`
/// and `d_i = (f1 m_{i-1} + f2 m_i) / (f1 + f2)`; where `f1 + f2 <= 1e-9 max(f1 + f2)` (flat
/// data, where the weights vanish) `d_i = (m_{i+1} + m_{i-2}) / 2`, scipy's fill value.
/// Two points (not reachable through [`Axis`]) give the secant at both, as scipy does.
fn makima_slopes(x: &[f64], y: &[f64], out: &mut [f64]) {
    let n = x.len();
    debug_assert!(
        y.len() == n && out.len() == n && n <= MAX_POINTS,
        "makima_slopes: slice lengths differ or exceed the capacity"
    );
    let secant = |i: usize| (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
    if n < 3 {
        out.fill(if n == 2 { secant(0) } else { 0.0 });
        return;
    }
    // The secants with two extended on each side, computed once, in the order of the
    // definition (each extension from the previous): `m[j]` is `m_{j-2}`, `j = 0..=n+2`.
    // This runs inside the right-hand side for 2-D Smooth tables: no division is repeated.
    let mut m = [0.0; MAX_POINTS + 3];
    for (i, mi) in m[2..n + 1].iter_mut().enumerate() {
        *mi = secant(i);
    }
    m[1] = 2.0 * m[2] - m[3];
    m[0] = 2.0 * m[1] - m[2];
    m[n + 1] = 2.0 * m[n] - m[n - 1];
    m[n + 2] = 2.0 * m[n + 1] - m[n];
    // Weights of node i: f1 from m_i, m_{i+1}; f2 from m_{i-2}, m_{i-1}.
    let mut f = [(0.0, 0.0); MAX_POINTS];
    let mut largest = f64::NEG_INFINITY;
    for (i, fi) in f[..n].iter_mut().enumerate() {
        let (a, b, c, e) = (m[i], m[i + 1], m[i + 2], m[i + 3]);
        *fi = (
            (e - c).abs() + 0.5 * (e + c).abs(),
            (b - a).abs() + 0.5 * (b + a).abs(),
        );
        largest = largest.max(fi.0 + fi.1);
    }
    // The cut-off is relative to the largest weight sum of the whole table (as scipy's).
    let cutoff = 1e-9 * largest;
    for (i, d) in out.iter_mut().enumerate() {
        let (f1, f2) = f[i];
        let f12 = f1 + f2;
        *d = if f12 > cutoff {
            (f1 * m[i + 1] + f2 * m[i + 2]) / f12
        } else {
            0.5 * (m[i + 3] + m[i])
        };
    }
}

/// Where `arg` lies on an axis, as the weights that turn node values `y` and slopes `d` into
/// the value of the piece of region `seg` there. Locating does the division once; a 2-D table
/// applies the same weights to every row.
#[derive(Clone, Copy, Debug)]
enum Weights {
    /// Hold the end value `y[e]` (Nearest, or Error, which the caller never reaches).
    Hold(usize),
    /// `y[e] + d[e] * dx`: Linear extrapolation of a Smooth interpolant.
    Tangent(usize, f64),
    /// `a y[k-1] + b y[k]`: a line (inside, or continued for Linear extrapolation).
    Line(usize, f64, f64),
    /// The cubic Hermite piece on `[x[k-1], x[k]]`: `a y[k-1] + b y[k] + c d[k-1] + e d[k]`.
    Cubic(usize, [f64; 4]),
}

impl Weights {
    /// The weights of the piece of region `seg` at `arg` (the region rules of [`Table1::eval`]).
    // Always inlined: returned through memory, the weights cost a store-forwarding stall
    // (measured: 10.5 ns instead of 4 ns per Linear lookup).
    #[inline(always)]
    fn locate(
        x: &[f64],
        interpolation: Interpolation,
        extrapolation: Extrapolation,
        seg: usize,
        arg: f64,
    ) -> Weights {
        let n = x.len();
        let end = if seg == 0 {
            Some(0)
        } else if seg >= n {
            Some(n - 1)
        } else {
            None
        };
        let k = match (end, extrapolation, interpolation) {
            (None, ..) => seg,
            // Error never gets here through `segment`; holding the value keeps eval total.
            (Some(e), Extrapolation::Nearest | Extrapolation::Error, _) => return Weights::Hold(e),
            (Some(e), Extrapolation::Linear, Interpolation::Smooth) => {
                return Weights::Tangent(e, arg - x[e]);
            }
            // The end slope of a piecewise linear interpolant is its end segment's: continue
            // that segment's line (the same formula as inside, so the end node value is exact).
            (Some(_), Extrapolation::Linear, Interpolation::Linear) => seg.clamp(1, n - 1),
        };
        let (x0, x1) = (x[k - 1], x[k]);
        let h = x1 - x0;
        let w = (arg - x0) / h;
        match interpolation {
            // `(1 - w) y0 + w y1` is exact at both nodes (w = 0 and w = h / h = 1 exactly).
            Interpolation::Linear => Weights::Line(k, 1.0 - w, w),
            // The Hermite basis: exactly y0 at w = 0 and exactly y1 at w = 1, so the
            // interpolant is exactly continuous where the region changes at a located event.
            Interpolation::Smooth => {
                let u = 1.0 - w;
                let (w2, u2) = (w * w, u * u);
                Weights::Cubic(
                    k,
                    [
                        (1.0 + 2.0 * w) * u2,
                        w2 * (3.0 - 2.0 * w),
                        h * (w * u2),
                        -h * (w2 * u),
                    ],
                )
            }
        }
    }

    /// The value for node values `y` and node slopes `d` (read only for Smooth).
    #[inline(always)]
    fn apply(self, y: &[f64], d: &[f64]) -> f64 {
        match self {
            Weights::Hold(e) => y[e],
            Weights::Tangent(e, dx) => y[e] + d[e] * dx,
            Weights::Line(k, a, b) => a * y[k - 1] + b * y[k],
            Weights::Cubic(k, [a, b, c, e]) => a * y[k - 1] + b * y[k] + c * d[k - 1] + e * d[k],
        }
    }
}

/// Value at `arg` of the piece of region `seg` of the 1-D interpolant through `(x[i], y[i])`
/// with node slopes `d` (read only for Smooth).
fn eval_piece(
    x: &[f64],
    y: &[f64],
    d: &[f64],
    interpolation: Interpolation,
    extrapolation: Extrapolation,
    seg: usize,
    arg: f64,
) -> f64 {
    Weights::locate(x, interpolation, extrapolation, seg, arg).apply(y, d)
}

/// Rejects Smooth on an axis built for Linear with two breakpoints (makima needs three).
fn check_points(axis: &Axis, interpolation: Interpolation) -> Result<(), String> {
    let min = interpolation.min_points();
    if axis.n < min {
        return Err(format!(
            "{} has {} breakpoints; interpolation_method = {} needs at least {min}",
            axis.name,
            axis.n,
            interpolation.name()
        ));
    }
    Ok(())
}

/// A 1-D table `y(x)` with its node slopes precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table1 {
    axis: Axis,
    /// Values; zero from `n` on.
    y: [f64; CAPACITY],
    /// Makima node slopes for Smooth; all zero (unused) for Linear.
    d: [f64; CAPACITY],
    interpolation: Interpolation,
    extrapolation: Extrapolation,
}

impl Table1 {
    /// Validates the first `n` values of `y` (finite; the message names the element of
    /// `values_name`, e.g. `"mu_kinetic_w_vector[2] (NaN) must be a finite number"`) and
    /// precomputes the node slopes. An axis with too few breakpoints for `interpolation` is
    /// also refused (an axis built for Linear may have two).
    pub fn new(
        axis: Axis,
        values_name: &'static str,
        y: &[f64; CAPACITY],
        interpolation: Interpolation,
        extrapolation: Extrapolation,
    ) -> Result<Table1, String> {
        check_points(&axis, interpolation)?;
        let n = axis.n;
        let mut values = [0.0; CAPACITY];
        for (j, (dst, &v)) in values.iter_mut().zip(y).take(n).enumerate() {
            if !v.is_finite() {
                return Err(format!(
                    "{values_name}[{}] ({v}) must be a finite number",
                    j + 1,
                    v = Num(v)
                ));
            }
            *dst = v;
        }
        let mut d = [0.0; CAPACITY];
        if interpolation == Interpolation::Smooth {
            makima_slopes(axis.breakpoints(), &values[..n], &mut d[..n]);
        }
        Ok(Table1 {
            axis,
            y: values,
            d,
            interpolation,
            extrapolation,
        })
    }

    /// The breakpoint axis.
    pub fn axis(&self) -> &Axis {
        &self.axis
    }

    /// The extrapolation method (the caller passes it to [`Axis::segment`]).
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// Whether the table is monotone in its argument within each region: a Linear table is
    /// linear there; a Smooth (makima) piece may turn. A quantity that follows the table along
    /// a motion monotone in the argument then changes sign at most once per region.
    pub fn monotone_in_each_region(&self) -> bool {
        self.interpolation == Interpolation::Linear
    }

    /// Value of the piece belonging to region `seg` (from [`Axis::segment`]) at `arg`.
    ///
    /// `arg` may lie outside that region: the piece's polynomial is continued, so the result is
    /// smooth in `arg` for a fixed `seg`. Interior region `k`: Linear = the line through
    /// `(x[k-1], y[k-1])`, `(x[k], y[k])`; Smooth = the cubic Hermite piece with the makima node
    /// slopes. Region 0 / `n`: Linear extrapolation = continue with the end slope of the
    /// interpolant (the end segment's secant for Linear, the end node's makima derivative for
    /// Smooth); Nearest = hold the end value; Error = as Nearest (the caller never gets there).
    pub fn eval(&self, seg: usize, arg: f64) -> f64 {
        let n = self.axis.n;
        eval_piece(
            self.axis.breakpoints(),
            &self.y[..n],
            &self.d[..n],
            self.interpolation,
            self.extrapolation,
            seg,
            arg,
        )
    }

    /// (Tests) Looks up the region and evaluates: `self.eval(self.axis.segment(arg, extrapolation,
    /// what)?, arg)`. `what` names the argument in an Error message.
    #[cfg(test)]
    pub fn at(&self, arg: f64, what: &str) -> Result<f64, String> {
        Ok(self.eval(self.axis.segment(arg, self.extrapolation, what)?, arg))
    }
}

/// A 2-D table `z(r, c)`: rows along axis `rows` (e.g. temperature), columns along axis `cols`
/// (e.g. `|w|`); `z[i][j]` is row `i`, column `j`. The makima slopes of each row along the
/// columns are precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table2 {
    rows: Axis,
    cols: Axis,
    /// Values; zero outside the first `n_rows x n_cols`.
    z: [[f64; CAPACITY]; CAPACITY],
    /// Makima slopes of each row along the columns for Smooth; all zero (unused) for Linear.
    d: [[f64; CAPACITY]; CAPACITY],
    interpolation: Interpolation,
    extrapolation: Extrapolation,
}

impl Table2 {
    /// Validates the first `n_rows x n_cols` values of `z` (finite; the message names the element
    /// with 1-based row and column, e.g. `"mu_kinetic_matrix[2,3] (NaN) must be a finite
    /// number"`) and precomputes the row slopes. Axes with too few breakpoints for
    /// `interpolation` are refused as in [`Table1::new`].
    pub fn new(
        rows: Axis,
        cols: Axis,
        values_name: &'static str,
        z: &[[f64; CAPACITY]; CAPACITY],
        interpolation: Interpolation,
        extrapolation: Extrapolation,
    ) -> Result<Table2, String> {
        check_points(&rows, interpolation)?;
        check_points(&cols, interpolation)?;
        let (nr, nc) = (rows.n, cols.n);
        let mut values = [[0.0; CAPACITY]; CAPACITY];
        let mut d = [[0.0; CAPACITY]; CAPACITY];
        for (i, ((dst, src), di)) in values.iter_mut().zip(z).zip(&mut d).take(nr).enumerate() {
            for (j, (v, &s)) in dst.iter_mut().zip(src).take(nc).enumerate() {
                if !s.is_finite() {
                    return Err(format!(
                        "{values_name}[{},{}] ({s}) must be a finite number",
                        i + 1,
                        j + 1,
                        s = Num(s)
                    ));
                }
                *v = s;
            }
            if interpolation == Interpolation::Smooth {
                makima_slopes(cols.breakpoints(), &dst[..nc], &mut di[..nc]);
            }
        }
        Ok(Table2 {
            rows,
            cols,
            z: values,
            d,
            interpolation,
            extrapolation,
        })
    }

    /// The row axis (e.g. temperature).
    pub fn rows(&self) -> &Axis {
        &self.rows
    }

    /// The column axis (e.g. `|w|`).
    pub fn cols(&self) -> &Axis {
        &self.cols
    }

    /// The extrapolation method, applied on both axes.
    pub fn extrapolation(&self) -> Extrapolation {
        self.extrapolation
    }

    /// Value with row region `seg_r` at `r` and column region `seg_c` at `c` (regions from
    /// [`Axis::segment`] of the row and column axes; pieces are continued as in
    /// [`Table1::eval`]).
    ///
    /// Both methods are evaluated as a tensor product: first each row along the column axis at
    /// `(seg_c, c)` (with the column axis's extrapolation), giving one value `r_i` per row, then
    /// the 1-D interpolant through `(rows.x[i], r_i)` at `(seg_r, r)`. For Linear this is the
    /// bilinear patch of the cell (continued linearly, or with the clamped argument, outside).
    /// For Smooth it is MATLAB's makima along the columns, then makima along the rows, whose
    /// node slopes depend on the `r_i` and are computed here in a stack array.
    pub fn eval(&self, seg_r: usize, r: f64, seg_c: usize, c: f64) -> f64 {
        let (nr, nc) = (self.rows.n, self.cols.n);
        let at_c = Weights::locate(
            self.cols.breakpoints(),
            self.interpolation,
            self.extrapolation,
            seg_c,
            c,
        );
        let mut along_c = [0.0; CAPACITY];
        for ((v, zi), di) in along_c.iter_mut().zip(&self.z).zip(&self.d).take(nr) {
            *v = at_c.apply(&zi[..nc], &di[..nc]);
        }
        let mut slopes = [0.0; CAPACITY];
        if self.interpolation == Interpolation::Smooth {
            makima_slopes(self.rows.breakpoints(), &along_c[..nr], &mut slopes[..nr]);
        }
        eval_piece(
            self.rows.breakpoints(),
            &along_c[..nr],
            &slopes[..nr],
            self.interpolation,
            self.extrapolation,
            seg_r,
            r,
        )
    }

    /// (Tests) Looks up both regions and evaluates; `r_what` and `c_what` name the arguments in an
    /// Error message.
    #[cfg(test)]
    pub fn at(&self, r: f64, r_what: &str, c: f64, c_what: &str) -> Result<f64, String> {
        let seg_r = self.rows.segment(r, self.extrapolation, r_what)?;
        let seg_c = self.cols.segment(c, self.extrapolation, c_what)?;
        Ok(self.eval(seg_r, r, seg_c, c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Asserts `|got - want| <= tol`, naming the case.
    #[track_caller]
    fn close(got: f64, want: f64, tol: f64, case: &str) {
        assert!(
            (got - want).abs() <= tol,
            "{case}: got {got}, want {want} (tolerance {tol})"
        );
    }

    /// Pads the first values into a capacity-sized parameter array.
    fn arr(v: &[f64]) -> [f64; CAPACITY] {
        let mut a = [0.0; CAPACITY];
        a[..v.len()].copy_from_slice(v);
        a
    }

    fn axis(name: &'static str, v: &[f64], interpolation: Interpolation) -> Axis {
        let n = i32::try_from(v.len()).unwrap();
        Axis::new(name, "n", n, &arr(v), interpolation).unwrap()
    }

    fn table1(x: &[f64], y: &[f64], i: Interpolation, e: Extrapolation) -> Table1 {
        Table1::new(axis("x_vector", x, i), "y_vector", &arr(y), i, e).unwrap()
    }

    fn table2(r: &[f64], c: &[f64], z: &[&[f64]], i: Interpolation, e: Extrapolation) -> Table2 {
        let mut m = [[0.0; CAPACITY]; CAPACITY];
        for (row, src) in m.iter_mut().zip(z) {
            *row = arr(src);
        }
        Table2::new(
            axis("T_vector", r, i),
            axis("w_vector", c, i),
            "mu_matrix",
            &m,
            i,
            e,
        )
        .unwrap()
    }

    const T1_X: [f64; 11] = [1.0, 2.0, 3.0, 4.0, 5.0, 5.5, 7.0, 8.0, 9.0, 9.5, 10.0];
    const T1_V: [f64; 11] = [0.0, 0.0, 0.0, 0.5, 0.4, 1.2, 1.2, 0.1, 0.0, 0.3, 0.6];

    #[test]
    fn t1_makima_node_slopes() {
        // docs/design/numerics.md T1 (11 points, more than CAPACITY: the private helper on slices).
        let want = [
            0.0,
            0.0,
            0.0,
            0.359375,
            0.325,
            0.643902439024,
            -0.66,
            -0.465384615385,
            0.409090909091,
            0.6,
            0.6,
        ];
        let mut d = [0.0; 11];
        makima_slopes(&T1_X, &T1_V, &mut d);
        for (i, (&got, &w)) in d.iter().zip(&want).enumerate() {
            // The reference slopes are printed with 12 decimals (rounding up to 5e-13).
            close(got, w, 1e-12, &format!("T1 slope {i}"));
        }
    }

    #[test]
    fn t1_makima_values_and_linear_extrapolation() {
        let mut d = [0.0; 11];
        makima_slopes(&T1_X, &T1_V, &mut d);
        let eval = |a: f64| {
            let seg = region(&T1_X, a);
            eval_piece(
                &T1_X,
                &T1_V,
                &d,
                Interpolation::Smooth,
                Extrapolation::Linear,
                seg,
                a,
            )
        };
        let cases = [
            (3.5, 0.205078125),
            (4.25, 0.519677734375),
            (5.25, 0.780068597560976),
            (6.0, 1.416422764227642),
            (6.5, 1.418211382113821),
            (7.5, 0.625673076923077),
            (8.5, -0.059309440559441),
            (9.25, 0.138068181818182),
            (9.75, 0.45),
            (0.0, 0.0),
            (11.0, 1.2),
        ];
        for (a, want) in cases {
            // docs/design/numerics.md's tolerance; a cubic piece is ~20 operations on O(1) numbers
            // (a few 1e-16) and the references have 15 significant digits.
            close(eval(a), want, 1e-13, &format!("T1 y({a})"));
        }
    }

    // Expected values of the Smooth tests below: scipy 1.17.1, computed with this script
    // (makima row by row along the columns, then along the rows; outside the table Linear is the
    // end value plus the end node derivative times the distance, Nearest the end value):
    //
    //   import numpy as np
    //   from scipy.interpolate import Akima1DInterpolator
    //   def mk1(x, y, a, ext):
    //       ak = Akima1DInterpolator(x, y, method="makima")
    //       for end in (0, -1):
    //           if (end == 0 and a < x[0]) or (end == -1 and a > x[-1]):
    //               return y[end] + (float(ak(x[end], nu=1)) * (a - x[end])
    //                                if ext == "Linear" else 0.0)
    //       return float(ak(a))
    //   def mk2(rows, cols, z, r, c, ext):
    //       return mk1(rows, [mk1(cols, zi, c, ext) for zi in z], r, ext)
    //   x = [1, 2, 3, 4, 5, 5.5, 7, 8, 9, 9.5]; v = [0, 0, 0, 0.5, 0.4, 1.2, 1.2, 0.1, 0, 0.3]
    //   ak = Akima1DInterpolator(x, v, method="makima")
    //   print([repr(float(s)) for s in ak(x, nu=1)])
    //   for a in (3.5, 6.0, 8.5, 9.25): print(a, repr(mk1(x, v, a, "Linear")))
    //   for a in (0.0, 10.0): print(a, repr(mk1(x, v, a, "Linear")), repr(mk1(x, v, a, "Nearest")))
    //   print(repr(float(np.polyval(ak.c[:, 5], 7.1 - 5.5))))   # piece [5.5, 7] continued to 7.1
    //   for (r, c) in POINTS: print(repr(mk2(R, C, Z, r, c, "Linear")), repr(mk2(R, C, Z, r, c, "Nearest")))
    //
    // with R, C, Z, POINTS the tables and points of `smooth_2d_3x3_matches_scipy` and
    // `smooth_2d_4x5_matches_scipy`.

    const X10: [f64; 10] = [1.0, 2.0, 3.0, 4.0, 5.0, 5.5, 7.0, 8.0, 9.0, 9.5];
    const V10: [f64; 10] = [0.0, 0.0, 0.0, 0.5, 0.4, 1.2, 1.2, 0.1, 0.0, 0.3];

    #[test]
    fn smooth_1d_ten_points_matches_scipy() {
        let lin = table1(&X10, &V10, Interpolation::Smooth, Extrapolation::Linear);
        let near = table1(&X10, &V10, Interpolation::Smooth, Extrapolation::Nearest);
        let slopes = [
            0.0,
            0.0,
            0.0,
            0.359375,
            0.32499999999999996,
            0.6439024390243903,
            -0.6599999999999999,
            -0.4653846153846153,
            0.2446153846153846,
            0.8015151515151517,
        ];
        for (i, (&got, &want)) in lin.d.iter().zip(&slopes).enumerate() {
            // A slope is a weighted mean of secants: a handful of operations, ~1e-16 each.
            close(got, want, 1e-14, &format!("slope {i}"));
        }
        let inside = [
            (3.5, 0.205078125),
            (6.0, 1.4164227642276421),
            (8.5, -0.03874999999999998),
            (9.25, 0.11519376456876455),
        ];
        for (a, want) in inside {
            // One cubic piece on O(1) numbers: round-off a few 1e-16.
            close(
                lin.at(a, "x").unwrap(),
                want,
                1e-13,
                &format!("Linear y({a})"),
            );
            close(
                near.at(a, "x").unwrap(),
                want,
                1e-13,
                &format!("Nearest y({a})"),
            );
        }
        // Outside: (arg, Linear, Nearest).
        let outside = [(0.0, 0.0, 0.0), (10.0, 0.7007575757575759, 0.3)];
        for (a, want_lin, want_near) in outside {
            close(
                lin.at(a, "x").unwrap(),
                want_lin,
                1e-13,
                &format!("Linear y({a})"),
            );
            close(
                near.at(a, "x").unwrap(),
                want_near,
                1e-13,
                &format!("Nearest y({a})"),
            );
        }
    }

    #[test]
    fn makima_reproduces_lines_and_flat_data() {
        // All secants equal: f1 = f2 = |m|, so every slope is m and each piece is the line.
        let x = [0.0, 1.0, 2.5, 4.0, 7.0];
        let y = x.map(|v| 2.0 - 0.5 * v);
        let t = table1(&x, &y, Interpolation::Smooth, Extrapolation::Linear);
        for a in [-1.0, 0.3, 2.5, 3.9, 7.0, 9.0] {
            // A handful of operations on O(1) values.
            close(
                t.at(a, "x").unwrap(),
                2.0 - 0.5 * a,
                1e-14,
                &format!("line at {a}"),
            );
        }
        // Flat data: all weights vanish and scipy's fill value (the mean of zero secants) is 0.
        let mut d = [1.0; 5];
        makima_slopes(&x, &[3.0; 5], &mut d);
        assert_eq!(d, [0.0; 5]);
        // Two points (not reachable through Axis): the secant at both ends, as scipy.
        let mut d2 = [0.0; 2];
        makima_slopes(&[1.0, 3.0], &[1.0, 2.0], &mut d2);
        assert_eq!(d2, [0.5, 0.5]);
    }

    #[test]
    fn linear_1d_interior_and_exact_at_breakpoints() {
        let x = [0.0, 10.0, 50.0, 100.0];
        let y = [0.3, 0.25, 0.2, 0.18];
        let t = table1(&x, &y, Interpolation::Linear, Extrapolation::Linear);
        for (&a, &want) in x.iter().zip(&y) {
            // The lerp form (1 - w) y0 + w y1 is exact at w = 0 and w = 1.
            assert_eq!(t.at(a, "x").unwrap(), want, "breakpoint {a}");
        }
        // Hand values: 5 is halfway 0.3 -> 0.25; 30 is halfway 0.25 -> 0.2; 75 halfway 0.2 -> 0.18.
        // Two multiplications and an addition: 1e-15 on O(1) values.
        close(t.at(5.0, "x").unwrap(), 0.275, 1e-15, "y(5)");
        close(t.at(30.0, "x").unwrap(), 0.225, 1e-15, "y(30)");
        close(t.at(75.0, "x").unwrap(), 0.19, 1e-15, "y(75)");
    }

    #[test]
    fn linear_1d_extrapolation_linear_and_nearest() {
        let x = [0.0, 10.0, 50.0, 100.0];
        let y = [0.3, 0.25, 0.2, 0.18];
        let lin = table1(&x, &y, Interpolation::Linear, Extrapolation::Linear);
        let near = table1(&x, &y, Interpolation::Linear, Extrapolation::Nearest);
        // End secants: -0.005 per unit on the left, -0.0004 per unit on the right. Round-off of
        // a lerp at |w| <= 2: 1e-15.
        close(lin.at(-10.0, "x").unwrap(), 0.35, 1e-15, "Linear y(-10)");
        close(lin.at(150.0, "x").unwrap(), 0.16, 1e-15, "Linear y(150)");
        assert_eq!(near.at(-10.0, "x").unwrap(), 0.3);
        assert_eq!(near.at(150.0, "x").unwrap(), 0.18);
        // Smooth with Linear extrapolation continues with the end node slope.
        let s = table1(&x, &y, Interpolation::Smooth, Extrapolation::Linear);
        let want = 0.18 + s.d[3] * 20.0;
        close(s.at(120.0, "x").unwrap(), want, 1e-15, "Smooth y(120)");
        let sn = table1(&x, &y, Interpolation::Smooth, Extrapolation::Nearest);
        assert_eq!(sn.at(-1.0, "x").unwrap(), 0.3);
        assert_eq!(sn.at(101.0, "x").unwrap(), 0.18);
    }

    #[test]
    fn error_extrapolation_message() {
        let t = table1(
            &[0.0, 100.0],
            &[1.0, 2.0],
            Interpolation::Linear,
            Extrapolation::Error,
        );
        assert_eq!(
            t.at(-10.0, "T"),
            Err(
                "T (-10) is outside the range [0, 100] of x_vector (extrapolation_method = Error)"
                    .to_string()
            )
        );
        assert_eq!(
            t.at(100.5, "|w|"),
            Err(
                "|w| (100.5) is outside the range [0, 100] of x_vector (extrapolation_method = \
                 Error)"
                    .to_string()
            )
        );
        // The closed ends belong to the table.
        assert_eq!(t.at(0.0, "T"), Ok(1.0));
        assert_eq!(t.at(100.0, "T"), Ok(2.0));
    }

    #[test]
    fn nan_argument_is_rejected() {
        let t = table1(
            &[0.0, 1.0],
            &[1.0, 2.0],
            Interpolation::Linear,
            Extrapolation::Linear,
        );
        assert_eq!(
            t.at(f64::NAN, "|w|"),
            Err("|w| (NaN) is not a number, so it has no place on x_vector".to_string())
        );
    }

    #[test]
    fn segment_rules() {
        let a = axis("w_vector", &[0.0, 1.0, 2.0, 3.0], Interpolation::Linear);
        let seg = |v: f64| a.segment(v, Extrapolation::Linear, "w").unwrap();
        assert_eq!(seg(-0.5), 0, "below");
        assert_eq!(seg(0.0), 1, "x[0] belongs to region 1");
        assert_eq!(seg(0.5), 1);
        assert_eq!(seg(1.0), 2, "interior tie goes right");
        assert_eq!(seg(1.999), 2);
        assert_eq!(seg(2.0), 3, "interior tie goes right");
        assert_eq!(seg(3.0), 3, "closed right end stays in the table");
        assert_eq!(seg(3.0 + 1e-12), 4, "above");
        assert_eq!(seg(f64::INFINITY), 4);
        assert_eq!(seg(f64::NEG_INFINITY), 0);
        // Nearest uses the same regions; Error only refuses outside.
        assert_eq!(a.segment(-0.5, Extrapolation::Nearest, "w"), Ok(0));
        assert_eq!(a.segment(3.0, Extrapolation::Error, "w"), Ok(3));
        assert!(a.segment(-0.5, Extrapolation::Error, "w").is_err());
        assert_eq!(a.breakpoints(), &[0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn edges_are_positive_inside_and_cross_zero_at_the_region_bounds() {
        let a = axis("w_vector", &[0.0, 1.0, 3.0], Interpolation::Linear);
        // Interior region 2 = [1, 3).
        assert_eq!(a.edges(2, 2.5), [1.5, 0.5]);
        assert_eq!(a.edges(2, 1.0), [0.0, 2.0], "lower edge is zero on it");
        let [lo, hi] = a.edges(2, 3.5);
        assert!(lo > 0.0 && hi < 0.0, "left through the top");
        let [lo, hi] = a.edges(2, 0.5);
        assert!(lo < 0.0 && hi > 0.0, "left through the bottom");
        // Open sides give 1.0.
        assert_eq!(a.edges(0, -2.0), [1.0, 2.0]);
        assert_eq!(a.edges(0, 0.5), [1.0, -0.5]);
        assert_eq!(a.edges(3, 5.0), [2.0, 1.0]);
        assert_eq!(a.edges(3, 2.0), [-1.0, 1.0]);
        // Each region's indicators are positive at a point strictly inside it.
        for (seg, v) in [(0, -1.0), (1, 0.5), (2, 2.0), (3, 4.0)] {
            assert_eq!(a.segment(v, Extrapolation::Linear, "w"), Ok(seg));
            let e = a.edges(seg, v);
            assert!(e[0] > 0.0 && e[1] > 0.0, "region {seg} at {v}: {e:?}");
        }
    }

    #[test]
    fn frozen_segment_continues_the_piece() {
        // Linear: region 2 = [1, 3) of the line 0 -> 1 -> 5; at 3.1 it continues that line
        // (slope 2), not the next piece (slope -1).
        let x = [0.0, 1.0, 3.0, 4.0];
        let y = [0.0, 1.0, 5.0, 4.0];
        let t = table1(&x, &y, Interpolation::Linear, Extrapolation::Linear);
        // A lerp at w = 1.05: 1e-15.
        close(t.eval(2, 3.1), 5.2, 1e-15, "line continued");
        close(t.at(3.1, "x").unwrap(), 4.9, 1e-15, "the next piece");
        close(t.eval(2, 0.9), 0.8, 1e-15, "line continued below");
        // Region 0 with Nearest holds the end value even at arguments inside the table.
        let n = table1(&x, &y, Interpolation::Linear, Extrapolation::Nearest);
        assert_eq!(n.eval(0, 2.0), 0.0);
        // Smooth: region 6 = [5.5, 7) continued to 7.1, against scipy's own polynomial of that
        // piece (ak.c[:, 5], see the script above); one cubic on O(1) numbers.
        let s = table1(&X10, &V10, Interpolation::Smooth, Extrapolation::Linear);
        close(s.eval(6, 7.1), 1.129485528455285, 1e-13, "cubic continued");
        assert_eq!(s.axis().segment(7.1, Extrapolation::Linear, "x"), Ok(7));
        assert!(
            (s.at(7.1, "x").unwrap() - s.eval(6, 7.1)).abs() > 1e-3,
            "next piece differs"
        );
        // The pieces agree exactly at the shared breakpoint (continuity at a located event).
        assert_eq!(s.eval(6, 7.0), s.eval(7, 7.0));
        assert_eq!(s.eval(6, 7.0), 1.2);
    }

    #[test]
    fn bilinear_exact() {
        // The 2 x 2 hand case: z(0,0) = 0, z(0,1) = 1, z(1,0) = 2, z(1,1) = 5.
        let rows = [0.0, 1.0];
        let cols = [0.0, 1.0];
        let z: [&[f64]; 2] = [&[0.0, 1.0], &[2.0, 5.0]];
        let near = table2(
            &rows,
            &cols,
            &z,
            Interpolation::Linear,
            Extrapolation::Nearest,
        );
        let lin = table2(
            &rows,
            &cols,
            &z,
            Interpolation::Linear,
            Extrapolation::Linear,
        );
        // Centre: the mean of the corners, 2. All the numbers below are dyadic and exact.
        assert_eq!(near.at(0.5, "T", 0.5, "w").unwrap(), 2.0);
        // Row 0.25 at column 0.75: rows give 0.75 and 4.25, then 0.75 + 0.25 * 3.5 = 1.625.
        assert_eq!(near.at(0.25, "T", 0.75, "w").unwrap(), 1.625);
        // Nearest clamps r = 2 to row 1: 2 -> 5 at c = 0.5 gives 3.5.
        assert_eq!(near.at(2.0, "T", 0.5, "w").unwrap(), 3.5);
        // Nearest in both: the corner.
        assert_eq!(near.at(-1.0, "T", 3.0, "w").unwrap(), 1.0);
        // Linear continues the cell's bilinear z = 2r + c + 2rc: at (2, 0.5): 4 + 0.5 + 2 = 6.5.
        assert_eq!(lin.at(2.0, "T", 0.5, "w").unwrap(), 6.5);
        // At (-1, 3): -2 + 3 - 6 = -5.
        assert_eq!(lin.at(-1.0, "T", 3.0, "w").unwrap(), -5.0);

        // A bilinear function on a 3 x 3 grid is reproduced in every cell and outside (Linear).
        let f = |r: f64, c: f64| 1.0 + 2.0 * r + 0.25 * c + 0.5 * r * c;
        let rs = [0.0, 1.0, 3.0];
        let cs = [0.0, 2.0, 4.0];
        let grid: Vec<Vec<f64>> = rs
            .iter()
            .map(|&r| cs.iter().map(|&c| f(r, c)).collect())
            .collect();
        let zr: Vec<&[f64]> = grid.iter().map(Vec::as_slice).collect();
        let t = table2(&rs, &cs, &zr, Interpolation::Linear, Extrapolation::Linear);
        for (r, c) in [
            (0.5, 1.0),
            (2.0, 3.0),
            (1.0, 2.0),
            (3.0, 4.0),
            (-1.0, 5.0),
            (4.0, -1.0),
        ] {
            // Two lerps on values up to ~20: 1e-14.
            close(
                t.at(r, "T", c, "w").unwrap(),
                f(r, c),
                1e-14,
                &format!("bilinear at ({r}, {c})"),
            );
        }
    }

    /// Checks a 2-D Smooth table against scipy at `(r, c, Linear, Nearest)` points.
    fn check_smooth_2d(r: &[f64], c: &[f64], z: &[&[f64]], cases: &[(f64, f64, f64, f64)]) {
        let lin = table2(r, c, z, Interpolation::Smooth, Extrapolation::Linear);
        let near = table2(r, c, z, Interpolation::Smooth, Extrapolation::Nearest);
        for &(rv, cv, want_lin, want_near) in cases {
            // Two passes of makima (slopes and one cubic each) on O(1) values, and extrapolated
            // slopes times distances of up to ~100 on slopes of ~1e-3: a few 1e-16 each.
            close(
                lin.at(rv, "T", cv, "w").unwrap(),
                want_lin,
                1e-13,
                &format!("Linear ({rv}, {cv})"),
            );
            close(
                near.at(rv, "T", cv, "w").unwrap(),
                want_near,
                1e-13,
                &format!("Nearest ({rv}, {cv})"),
            );
        }
    }

    #[test]
    fn smooth_2d_3x3_matches_scipy() {
        let r = [0.0, 50.0, 100.0];
        let c = [0.0, 10.0, 100.0];
        let z: [&[f64]; 3] = [
            &[0.30, 0.25, 0.20],
            &[0.28, 0.22, 0.19],
            &[0.25, 0.20, 0.16],
        ];
        check_smooth_2d(
            &r,
            &c,
            &z,
            &[
                (25.0, 7.0, 0.24489495640967857, 0.24489495640967857),
                (75.0, 55.0, 0.1476383193399896, 0.1476383193399896),
                (50.0, 10.0, 0.22, 0.22),
                (-10.0, 5.0, 0.2751338133776127, 0.26963458994708994),
                (120.0, 150.0, 0.19836531365313648, 0.16),
                (50.0, -5.0, 0.3186302681992338, 0.28),
                (150.0, 200.0, 0.18274103139013437, 0.16),
            ],
        );
    }

    #[test]
    fn smooth_2d_4x5_matches_scipy() {
        let r = [-20.0, 20.0, 60.0, 120.0];
        let c = [0.0, 5.0, 20.0, 50.0, 200.0];
        let z: [&[f64]; 4] = [
            &[0.40, 0.35, 0.30, 0.32, 0.25],
            &[0.38, 0.36, 0.28, 0.27, 0.22],
            &[0.33, 0.30, 0.31, 0.24, 0.20],
            &[0.30, 0.26, 0.22, 0.21, 0.15],
        ];
        check_smooth_2d(
            &r,
            &c,
            &z,
            &[
                (0.0, 3.0, 0.3744400201919336, 0.3744400201919336),
                (40.0, 12.5, 0.3104064513513503, 0.3104064513513503),
                (100.0, 120.0, 0.17687359876318684, 0.17687359876318684),
                (20.0, 20.0, 0.28, 0.28),
                (-40.0, 30.0, 0.32866516087602377, 0.3069524008625966),
                (90.0, 250.0, 0.19775774619561926, 0.17744693396226416),
                (130.0, -10.0, 0.3953639080130043, 0.3),
                (-30.0, -2.0, 0.43368842390798856, 0.4),
            ],
        );
    }

    #[test]
    fn smooth_2d_with_equal_rows_is_the_1d_table() {
        // Equal rows: the column pass gives one value v for all rows (the same operations as the
        // 1-D table, so bit-identical), makima of a constant has zero slopes, and the row pass
        // gives v (h00 + h01): the Hermite basis sums to 1 up to a few ulp (2e-16 relative).
        let c = [0.0, 5.0, 20.0, 50.0, 200.0];
        let row = [0.40, 0.35, 0.30, 0.32, 0.25];
        let z: [&[f64]; 3] = [&row, &row, &row];
        let t2 = table2(
            &[0.0, 1.0, 2.0],
            &c,
            &z,
            Interpolation::Smooth,
            Extrapolation::Linear,
        );
        let t1 = table1(&c, &row, Interpolation::Smooth, Extrapolation::Linear);
        for cv in [-3.0, 2.0, 30.0, 199.0, 260.0] {
            for rv in [-1.0, 0.5, 1.7, 3.0] {
                let want = t1.at(cv, "w").unwrap();
                close(
                    t2.at(rv, "T", cv, "w").unwrap(),
                    want,
                    1e-15,
                    &format!("({rv}, {cv})"),
                );
            }
        }
    }

    #[test]
    fn error_extrapolation_2d_names_the_argument() {
        let z: [&[f64]; 2] = [&[0.0, 1.0], &[2.0, 5.0]];
        let t = table2(
            &[0.0, 1.0],
            &[0.0, 1.0],
            &z,
            Interpolation::Linear,
            Extrapolation::Error,
        );
        assert_eq!(
            t.at(0.5, "T", 2.0, "|w|"),
            Err(
                "|w| (2) is outside the range [0, 1] of w_vector (extrapolation_method = Error)"
                    .to_string()
            )
        );
        assert_eq!(
            t.at(-0.5, "T", 0.5, "|w|"),
            Err(
                "T (-0.5) is outside the range [0, 1] of T_vector (extrapolation_method = Error)"
                    .to_string()
            )
        );
        assert_eq!(t.at(1.0, "T", 1.0, "|w|"), Ok(5.0));
        assert_eq!(t.extrapolation(), Extrapolation::Error);
    }

    #[test]
    fn validation_messages() {
        let x = arr(&[0.0, 10.0, 100.0, 100.0]);
        let new =
            |n: i32, x: &[f64; CAPACITY], i: Interpolation| Axis::new("w_vector", "n_w", n, x, i);
        assert_eq!(
            new(1, &x, Interpolation::Linear),
            Err("n_w (1) must be at least 2 for interpolation_method = Linear".to_string())
        );
        assert_eq!(
            new(-3, &x, Interpolation::Linear),
            Err("n_w (-3) must be at least 2 for interpolation_method = Linear".to_string())
        );
        assert_eq!(
            Axis::new("T_vector", "n_T", 2, &x, Interpolation::Smooth),
            Err("n_T (2) must be at least 3 for interpolation_method = Smooth".to_string())
        );
        assert_eq!(
            new(11, &x, Interpolation::Linear),
            Err("n_w (11) must be at most 10 (the table capacity)".to_string())
        );
        assert_eq!(
            new(4, &x, Interpolation::Linear),
            Err(
                "w_vector[4] (100) must be greater than w_vector[3] (100) (breakpoints strictly \
                 increasing)"
                    .to_string()
            )
        );
        assert_eq!(
            new(3, &arr(&[0.0, 10.0, 5.0]), Interpolation::Linear),
            Err(
                "w_vector[3] (5) must be greater than w_vector[2] (10) (breakpoints strictly \
                 increasing)"
                    .to_string()
            )
        );
        assert_eq!(
            new(3, &arr(&[0.0, f64::NAN, 5.0]), Interpolation::Linear),
            Err("w_vector[2] (NaN) must be a finite number".to_string())
        );
        assert_eq!(
            new(2, &arr(&[f64::INFINITY, 1.0]), Interpolation::Linear),
            Err("w_vector[1] (inf) must be a finite number".to_string())
        );
        // Only the first n elements are checked (and stored: the rest reads as zero).
        let mut junk = arr(&[0.0, 10.0, 100.0]);
        junk[3] = f64::NAN;
        junk[4] = -1.0;
        let a = new(3, &junk, Interpolation::Smooth).unwrap();
        assert_eq!(
            a,
            new(3, &arr(&[0.0, 10.0, 100.0]), Interpolation::Smooth).unwrap()
        );

        // Table values.
        let a3 = new(3, &arr(&[0.0, 10.0, 100.0]), Interpolation::Smooth).unwrap();
        let mut y = arr(&[0.3, f64::NAN, 0.2]);
        assert_eq!(
            Table1::new(
                a3,
                "mu_kinetic_w_vector",
                &y,
                Interpolation::Smooth,
                Extrapolation::Linear
            ),
            Err("mu_kinetic_w_vector[2] (NaN) must be a finite number".to_string())
        );
        y[1] = 0.25;
        y[5] = f64::NAN; // beyond n: ignored
        assert!(
            Table1::new(
                a3,
                "mu_kinetic_w_vector",
                &y,
                Interpolation::Smooth,
                Extrapolation::Linear
            )
            .is_ok()
        );
        let mut z = [[0.2; CAPACITY]; CAPACITY];
        z[1][2] = f64::NAN;
        assert_eq!(
            Table2::new(
                a3,
                a3,
                "mu_kinetic_matrix",
                &z,
                Interpolation::Smooth,
                Extrapolation::Linear
            ),
            Err("mu_kinetic_matrix[2,3] (NaN) must be a finite number".to_string())
        );
        z[1][2] = 0.2;
        z[3][3] = f64::NAN; // beyond n_rows x n_cols: ignored
        assert!(
            Table2::new(
                a3,
                a3,
                "mu_kinetic_matrix",
                &z,
                Interpolation::Smooth,
                Extrapolation::Linear
            )
            .is_ok()
        );

        // Smooth on an axis built for Linear with two breakpoints.
        let a2 = new(2, &x, Interpolation::Linear).unwrap();
        assert_eq!(
            Table1::new(a2, "y", &y, Interpolation::Smooth, Extrapolation::Linear),
            Err(
                "w_vector has 2 breakpoints; interpolation_method = Smooth needs at least 3"
                    .to_string()
            )
        );
        assert_eq!(
            Table2::new(
                a3,
                a2,
                "z",
                &z,
                Interpolation::Smooth,
                Extrapolation::Linear
            ),
            Err(
                "w_vector has 2 breakpoints; interpolation_method = Smooth needs at least 3"
                    .to_string()
            )
        );
    }
}
