//! Dormand-Prince 5(4) with FSAL, a PI step-size controller and 4th-order dense output.
//!
//! Coefficients and controller are those of Hairer, Norsett and Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., section II.5 (Table 5.2) and II.6 (dense output,
//! eq. 6.12 and the `CONTD5` construction), and section IV.2 (PI control, `beta = 0.04`).

use super::StepError;
use crate::variables::Num;
use serde::{Deserialize, Serialize};
use serde_with::serde_as;

/// Right-hand side of an ODE with a fixed-size state.
pub trait Rhs<const N: usize> {
    fn derivatives(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]);

    /// The derivatives at `(t, x)` as a value.
    fn derivatives_at(&self, t: f64, x: &[f64; N]) -> [f64; N] {
        let mut dx = [0.0; N];
        self.derivatives(t, x, &mut dx);
        dx
    }
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// PI controller constants (Hairer's DOPRI5 defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO: f64 = 0.2 - BETA * 0.75;
/// Bounds of the step-size ratio: at most 5x smaller, at most 10x larger per step.
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;
/// Sub-steps allowed in one call to [`Dopri5::step_towards`] before giving up.
const MAX_ATTEMPTS: usize = 100_000;

/// Dense output of the last accepted step: `x(t0 + theta h)` for `theta` in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dense<const N: usize> {
    pub t0: f64,
    pub h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    /// The interpolated state at `t` (Hairer's `CONTD5`).
    pub fn at(&self, t: f64) -> [f64; N] {
        let theta = (t - self.t0) / self.h;
        let theta1 = 1.0 - theta;
        let r = &self.r;
        std::array::from_fn(|i| {
            r[0][i] + theta * (r[1][i] + theta1 * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i])))
        })
    }
}

/// Integrator state: settings, step-size hint and the FSAL derivative. Plain data, so an FMU
/// state is a copy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per state.
    pub atol: [f64; N],
    /// Which states enter the error norm (absolute angles do not).
    pub in_norm: [bool; N],
    /// Step-size hint carried across calls and events; 0 = choose one.
    h: f64,
    /// Previous error (PI controller memory), in `[ERR_MIN, 1]` once a step was accepted.
    err_old: f64,
    /// `BETA ln(err_old)`, kept with it: the controller's factor is then one `log` and one
    /// `exp` per accepted step instead of two of each.
    beta_ln_err_old: f64,
    /// Derivative at the current point, valid when `fsal` is true.
    k1: [f64; N],
    fsal: bool,
    dense: Dense<N>,
    /// Accepted and rejected steps since creation (diagnostics and benchmarks).
    pub accepted: u64,
    pub rejected: u64,
}

/// What the integrator carries from one call to the next, beyond its settings (which follow
/// from the parameters): the part of an FMU state that is the integrator's. The dense output
/// is not in it: every accepted step rewrites it before anything reads it.
#[serde_as]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Memory<const N: usize> {
    h: f64,
    err_old: f64,
    #[serde_as(as = "[_; N]")]
    k1: [f64; N],
    fsal: bool,
    accepted: u64,
    rejected: u64,
}

/// The largest step count a restored integrator may have: far beyond any run (2^62 steps at
/// [`super::MAX_STEPS_PER_ADVANCE`] per communication step is 2^41 steps of the most
/// demanding kind), and far enough from `u64::MAX` that counting on cannot overflow.
const MAX_COUNT: u64 = 1 << 62;

/// The smallest error the PI controller remembers (a step with a smaller error counts as this).
const ERR_MIN: f64 = 1e-4;
/// `ln(ERR_MIN)` (checked by a test).
const LN_ERR_MIN: f64 = -9.210_340_371_976_182;

/// An accepted step.
pub struct Accepted<const N: usize> {
    pub t: f64,
    pub x: [f64; N],
}

impl<const N: usize> Dopri5<N> {
    pub fn new(rtol: f64, atol: [f64; N], in_norm: [bool; N]) -> Dopri5<N> {
        Dopri5 {
            rtol,
            atol,
            in_norm,
            h: 0.0,
            err_old: ERR_MIN,
            beta_ln_err_old: BETA * LN_ERR_MIN,
            k1: [0.0; N],
            fsal: false,
            dense: Dense {
                t0: 0.0,
                h: 1.0,
                r: [[0.0; N]; 5],
            },
            accepted: 0,
            rejected: 0,
        }
    }

    /// Forget the stored derivative: the right-hand side changed (mode switch or state jump).
    /// The step-size hint is kept.
    pub fn restart(&mut self) {
        self.fsal = false;
    }

    /// What the integrator carries between calls ([`Memory`]).
    pub fn memory(&self) -> Memory<N> {
        Memory {
            h: self.h,
            err_old: self.err_old,
            k1: self.k1,
            fsal: self.fsal,
            accepted: self.accepted,
            rejected: self.rejected,
        }
    }

    /// Takes `memory` over after checking that an integrator can have it: a finite
    /// non-negative step-size hint, a controller memory in `[1e-4, 1]`, a finite stored
    /// derivative (where it is valid) and counts below 2^62.
    pub fn install(&mut self, memory: &Memory<N>) -> Result<(), String> {
        let Memory {
            h,
            err_old,
            k1,
            fsal,
            accepted,
            rejected,
        } = *memory;
        if !(h.is_finite() && h >= 0.0) {
            return Err(format!(
                "the integrator's step-size hint h ({h}) must be a finite number >= 0",
                h = Num(h)
            ));
        }
        if !(ERR_MIN..=1.0).contains(&err_old) {
            return Err(format!(
                "the integrator's controller memory err_old ({e}) must lie in [{ERR_MIN:e}, 1] \
                 (the error of an accepted step, at least {ERR_MIN:e})",
                e = Num(err_old)
            ));
        }
        if fsal && let Some((i, d)) = k1.iter().enumerate().find(|(_, d)| !d.is_finite()) {
            return Err(format!(
                "the integrator's stored derivative k1[{i}] ({d}) must be a finite number",
                d = Num(*d)
            ));
        }
        for (name, count) in [("accepted", accepted), ("rejected", rejected)] {
            if count > MAX_COUNT {
                return Err(format!(
                    "the integrator's count of {name} steps ({count}) must be at most 2^62"
                ));
            }
        }
        (self.h, self.err_old, self.k1, self.fsal) = (h, err_old, k1, fsal);
        self.beta_ln_err_old = BETA * libm::log(err_old);
        (self.accepted, self.rejected) = (accepted, rejected);
        Ok(())
    }

    /// Dense output of the last accepted step.
    pub fn dense(&self) -> &Dense<N> {
        &self.dense
    }

    /// Weighted RMS norm of `e` with scale `atol + rtol * max(|a|, |b|)` over the norm states,
    /// computed without overflow for huge ratios (infinite or NaN only if a ratio is).
    fn norm(&self, e: &[f64; N], a: &[f64; N], b: &[f64; N]) -> f64 {
        let ratio = |i: usize| e[i] / (self.atol[i] + self.rtol * a[i].abs().max(b[i].abs()));
        let used = (0..N).filter(|&i| self.in_norm[i]);
        let largest = used.clone().map(|i| ratio(i).abs()).fold(0.0, f64::max);
        if largest == 0.0 || !largest.is_finite() {
            return largest;
        }
        let (sum, n) = used.fold((0.0, 0.0), |(sum, n), i| {
            (sum + (ratio(i) / largest).powi(2), n + 1.0)
        });
        largest * (sum / n).sqrt()
    }

    /// Starting step size (Hairer's `HINIT`), bounded by `h_max`.
    fn initial_step<S: Rhs<N>>(&self, sys: &S, t: f64, x: &[f64; N], h_max: f64) -> f64 {
        let zero = [0.0; N];
        let dnf = self.norm(&self.k1, x, &zero);
        let dny = self.norm(x, x, &zero);
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * dny / dnf
        };
        h = h.min(h_max);
        let x1: [f64; N] = std::array::from_fn(|i| x[i] + h * self.k1[i]);
        let mut f1 = [0.0; N];
        sys.derivatives(t + h, &x1, &mut f1);
        let df: [f64; N] = std::array::from_fn(|i| f1[i] - self.k1[i]);
        let der2 = self.norm(&df, x, &zero) / h;
        // Hairer's DER12 = max(|f'|, |f|) in the same norm.
        let der12 = der2.abs().max(dnf);
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            power(0.01 / der12, 0.2)
        };
        let h = (100.0 * h).min(h1).min(h_max);
        // Derivatives too large to measure (norms overflowing to infinity) give no usable
        // estimate; start small and let the controller find the size.
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6 * h_max
        }
    }

    /// Takes one accepted step from `(t, x)` towards `t_end` (never past it; the step that
    /// reaches it lands on `t_end` exactly). Rejected attempts are retried with a smaller step.
    pub fn step_towards<S: Rhs<N>>(
        &mut self,
        sys: &S,
        t: f64,
        x: &[f64; N],
        t_end: f64,
    ) -> Result<Accepted<N>, StepError> {
        if !self.fsal {
            sys.derivatives(t, x, &mut self.k1);
            self.fsal = true;
        }
        let span = t_end - t;
        if self.h <= 0.0 || !self.h.is_finite() {
            self.h = self.initial_step(sys, t, x, span);
        }
        let h_min = 16.0 * f64::EPSILON * t.abs().max(1.0);
        let mut h = self.h;
        let mut rejected = false;
        for _ in 0..MAX_ATTEMPTS {
            // Land exactly on t_end when the step would reach (or nearly reach) it.
            let last = t + 1.01 * h >= t_end;
            let h_try = if last { span } else { h };
            if !(h_try > 0.0 && t + h_try > t) {
                return Err(StepError::new(format!(
                    "integrator: step size {h_try:e} at t = {t} makes no progress",
                    t = Num(t)
                )));
            }
            let (x_new, k7, err, stages) = self.attempt(sys, t, x, h_try);
            if err <= 1.0 {
                // err^EXPO / err_old^BETA: a step with no error (err = 0, ln = -inf) gives the
                // smallest factor, as the quotient of the powers did.
                let ln_err = libm::log(err);
                let fac = (libm::exp(EXPO * ln_err - self.beta_ln_err_old) / SAFETY)
                    .clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                // Right after a rejection the step may not grow (Hairer's DOPRI5).
                let h_next = if rejected {
                    (h_try / fac).min(h_try)
                } else {
                    h_try / fac
                };
                // A step shortened to land on t_end says nothing against the longer one.
                self.h = if last { h_next.max(h) } else { h_next };
                self.err_old = err.max(ERR_MIN);
                // ln(max(err, ERR_MIN)), the logarithm being monotone.
                self.beta_ln_err_old = BETA * ln_err.max(LN_ERR_MIN);
                self.dense = dense_from(t, h_try, x, &x_new, &self.k1, &k7, &stages);
                self.k1 = k7;
                self.accepted += 1;
                let t_new = if last { t_end } else { t + h_try };
                return Ok(Accepted { t: t_new, x: x_new });
            }
            self.rejected += 1;
            rejected = true;
            let fac = (power(err, EXPO) / SAFETY).min(1.0 / FAC_MIN);
            h = h_try / fac;
            if !h.is_finite() || h < h_min {
                return Err(StepError::new(format!(
                    "integrator: step size {h:e} at t = {t} fell below the minimum {h_min:e} \
                     (error estimate {err:e}); the model is too stiff or not smooth here",
                    t = Num(t)
                )));
            }
        }
        Err(StepError::new(format!(
            "integrator: more than {MAX_ATTEMPTS} step attempts at t = {t}",
            t = Num(t)
        )))
    }

    /// One Dormand-Prince attempt of size `h`: new state, derivative there, error norm, and the
    /// stages needed for dense output.
    #[allow(clippy::type_complexity)]
    fn attempt<S: Rhs<N>>(
        &self,
        sys: &S,
        t: f64,
        x: &[f64; N],
        h: f64,
    ) -> ([f64; N], [f64; N], f64, [[f64; N]; 4]) {
        let k1 = &self.k1;
        let mut k2 = [0.0; N];
        let mut k3 = [0.0; N];
        let mut k4 = [0.0; N];
        let mut k5 = [0.0; N];
        let mut k6 = [0.0; N];
        let mut k7 = [0.0; N];
        let y: [f64; N] = std::array::from_fn(|i| x[i] + h * A21 * k1[i]);
        sys.derivatives(t + C2 * h, &y, &mut k2);
        let y: [f64; N] = std::array::from_fn(|i| x[i] + h * (A31 * k1[i] + A32 * k2[i]));
        sys.derivatives(t + C3 * h, &y, &mut k3);
        let y: [f64; N] =
            std::array::from_fn(|i| x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]));
        sys.derivatives(t + C4 * h, &y, &mut k4);
        let y: [f64; N] = std::array::from_fn(|i| {
            x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
        });
        sys.derivatives(t + C5 * h, &y, &mut k5);
        let y: [f64; N] = std::array::from_fn(|i| {
            x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
        });
        sys.derivatives(t + h, &y, &mut k6);
        let x_new: [f64; N] = std::array::from_fn(|i| {
            x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i])
        });
        sys.derivatives(t + h, &x_new, &mut k7);
        let e: [f64; N] = std::array::from_fn(|i| {
            h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
        });
        let err = self.norm(&e, x, &x_new);
        (x_new, k7, err, [k3, k4, k5, k6])
    }
}

/// `x^y` for `x >= 0` as `exp(y ln x)`, for the step-size controller: the same bits on every
/// platform (libm, see `.clippy.toml`) at close to the cost of glibc's `pow` (22 ns against
/// 18.5 ns, and 49 ns for `libm::pow`, measured in a loop on the development machine): for
/// the first step and a rejected one; an accepted step takes its `log` and `exp` directly, the
/// old error's `log` kept. A heuristic's factor does not need `pow`'s last bit.
fn power(x: f64, y: f64) -> f64 {
    libm::exp(y * libm::log(x))
}

fn dense_from<const N: usize>(
    t0: f64,
    h: f64,
    x: &[f64; N],
    x_new: &[f64; N],
    k1: &[f64; N],
    k7: &[f64; N],
    stages: &[[f64; N]; 4],
) -> Dense<N> {
    let [k3, k4, k5, k6] = stages;
    let mut r = [[0.0; N]; 5];
    for i in 0..N {
        let dy = x_new[i] - x[i];
        let bspl = h * k1[i] - dy;
        r[0][i] = x[i];
        r[1][i] = dy;
        r[2][i] = bspl;
        r[3][i] = dy - h * k7[i] - bspl;
        r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    Dense { t0, h, r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_remembered_error_has_the_logarithm_kept() {
        assert_eq!(LN_ERR_MIN, libm::log(ERR_MIN));
        let s = Dopri5::new(1e-6, [1e-9; 2], [true; 2]);
        assert_eq!(s.beta_ln_err_old, BETA * LN_ERR_MIN);
    }

    /// x'' = -x: x = cos t, v = -sin t.
    struct Oscillator;
    impl Rhs<2> for Oscillator {
        fn derivatives(&self, _t: f64, x: &[f64; 2], dx: &mut [f64; 2]) {
            dx[0] = x[1];
            dx[1] = -x[0];
        }
    }

    fn run(rtol: f64, t_end: f64) -> ([f64; 2], u64) {
        let mut s = Dopri5::new(rtol, [rtol; 2], [true; 2]);
        let (mut t, mut x) = (0.0, [1.0, 0.0]);
        while t < t_end {
            let a = s.step_towards(&Oscillator, t, &x, t_end).unwrap();
            t = a.t;
            x = a.x;
        }
        assert_eq!(t, t_end, "lands exactly");
        (x, s.accepted)
    }

    #[test]
    fn oscillator_error_scales_with_tolerance() {
        let t_end = 10.0_f64;
        let exact = [libm::cos(t_end), -libm::sin(t_end)];
        for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let (x, _) = run(rtol, t_end);
            let err = (x[0] - exact[0]).abs().max((x[1] - exact[1]).abs());
            // Global error of a tolerance-controlled 5th-order method: a small multiple of
            // rtol over ten radians.
            assert!(err < 50.0 * rtol, "rtol {rtol}: error {err}");
        }
    }

    #[test]
    fn dense_output_is_fourth_order_accurate() {
        let mut s = Dopri5::new(1e-8, [1e-8; 2], [true; 2]);
        let a = s.step_towards(&Oscillator, 0.0, &[1.0, 0.0], 0.5).unwrap();
        let d = *s.dense();
        for k in 0..=10 {
            let t = d.t0 + d.h * f64::from(k) / 10.0;
            let x = d.at(t);
            assert!((x[0] - libm::cos(t)).abs() < 1e-7, "t {t}");
            assert!((x[1] + libm::sin(t)).abs() < 1e-7, "t {t}");
        }
        let end = d.at(a.t);
        assert!((end[0] - a.x[0]).abs() < 1e-15 && (end[1] - a.x[1]).abs() < 1e-15);
    }

    /// Constant derivative: every step is exact and the step size grows.
    struct Ramp;
    impl Rhs<1> for Ramp {
        fn derivatives(&self, _t: f64, _x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = 3.0;
        }
    }

    /// A derivative so large that squared error ratios overflow.
    struct Huge;
    impl Rhs<1> for Huge {
        fn derivatives(&self, _t: f64, _x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = 1e200;
        }
    }

    #[test]
    fn huge_derivatives_advance_or_fail_but_never_stall() {
        let mut s = Dopri5::new(1e-6, [1e-6], [true]);
        let (mut t, mut x) = (0.0, [0.0]);
        for _ in 0..1000 {
            if t >= 1e-3 {
                break;
            }
            match s.step_towards(&Huge, t, &x, 1e-3) {
                Ok(a) => {
                    assert!(a.t > t, "progress");
                    (t, x) = (a.t, a.x);
                }
                Err(e) => panic!("{}", e.message),
            }
        }
        assert_eq!(t, 1e-3);
        assert!((x[0] / 1e197 - 1.0).abs() < 1e-9, "{}", x[0]);
    }

    #[test]
    fn constant_derivative_is_integrated_exactly() {
        let mut s = Dopri5::new(1e-6, [1e-6], [true]);
        let (mut t, mut x) = (0.0, [2.0]);
        while t < 1.0 {
            let a = s.step_towards(&Ramp, t, &x, 1.0).unwrap();
            (t, x) = (a.t, a.x);
        }
        assert!((x[0] - 5.0).abs() < 1e-14);
        assert!(s.accepted < 10, "{} steps", s.accepted);
    }
}
