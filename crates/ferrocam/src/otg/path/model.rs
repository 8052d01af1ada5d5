//! What a path is planned from: per constraint the coefficients a(s), b(s), c(s), d(s)
//! and the limits; the window of feasible path accelerations and the maximum-velocity
//! curve at one point.

use core::cell::{Cell, RefCell};

use super::PathError;
use crate::error::{InvalidValue, check_finite, check_positive};
use crate::otg::Bounds;

/// The coefficients of one constraint at a point s of the path: its value
/// a s̈ + b ṡ² + c (a motor torque, say) and its speed d ṡ (the axis speed).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathRow {
    /// a(s): value per unit path acceleration s̈.
    pub a: f64,
    /// b(s): value per unit ṡ² (centripetal, Coriolis and curvature terms).
    pub b: f64,
    /// c(s): value at rest (gravity, load torque).
    pub c: f64,
    /// d(s): speed per unit path speed ṡ.
    pub d: f64,
}

impl PathRow {
    /// a s̈ + b ṡ² + c for path speed `s_dot` and acceleration `s_ddot`.
    #[must_use]
    pub fn value(&self, s_dot: f64, s_ddot: f64) -> f64 {
        self.a * s_ddot + self.b * s_dot * s_dot + self.c
    }
}

/// The limits of one constraint, constant along the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathLimit {
    /// min ≤ a s̈ + b ṡ² + c ≤ max (a motor torque [N·m], say); min < max.
    pub torque: Bounds,
    /// min ≤ d ṡ ≤ max (an axis speed), min < 0 < max.
    pub speed: Bounds,
    /// min ≤ d/dt (a s̈ + b ṡ² + c) ≤ max, min < 0 < max; `None` for no rate limit
    /// (the value may jump).
    pub torque_rate: Option<Bounds>,
}

impl PathLimit {
    /// Checks that the bounds are finite with torque min < max, speed and rate min < 0 < max.
    ///
    /// # Errors
    /// [`InvalidValue`] naming the first bound that breaks its rule.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        check_finite("torque_min", self.torque.min)?;
        check_finite("torque_max", self.torque.max)?;
        if self.torque.max <= self.torque.min {
            return Err(InvalidValue::new(
                "torque_max",
                "> torque_min",
                self.torque.max,
            ));
        }
        let below = |name, v: f64| {
            if v.is_finite() && v < 0.0 {
                Ok(())
            } else {
                Err(InvalidValue::new(name, "< 0 and finite", v))
            }
        };
        below("speed_min", self.speed.min)?;
        check_positive("speed_max", "> 0 and finite", self.speed.max)?;
        if let Some(r) = self.torque_rate {
            below("torque_rate_min", r.min)?;
            check_positive("torque_rate_max", "> 0 and finite", r.max)?;
        }
        Ok(())
    }
}

/// A path s ∈ [0, S] with K constraints: the coefficients of each at any s and their
/// limits. The motor torques of a robot along a Cartesian path, or the axes of a line in
/// joint space ([`joint_line`](super::joint_line)), are such constraints.
pub trait PathDynamics<const K: usize> {
    /// What an evaluation off the model's domain reports.
    type Error: core::fmt::Debug + core::fmt::Display + Clone;
    /// The length S of the path parameter, > 0.
    fn length(&self) -> f64;
    /// The limits of the K constraints.
    fn limits(&self) -> [PathLimit; K];
    /// The coefficients of the K constraints at `s` ∈ [0, S].
    ///
    /// # Errors
    /// Where the model cannot be evaluated (the planner reports `s` with it).
    fn rows(&self, s: f64) -> Result<[PathRow; K], Self::Error>;
    /// The speed coefficients d_k at `s` ∈ [0, S] alone, bit for bit those of
    /// [`Self::rows`]: all the planner needs where a speed limit sets the maximum-velocity
    /// curve (the samples of a slide along it and their slopes). The default takes them
    /// from [`Self::rows`]; a model that gets them with less work overrides it.
    ///
    /// # Errors
    /// As [`Self::rows`].
    fn speeds(&self, s: f64) -> Result<[f64; K], Self::Error> {
        self.rows(s).map(|rows| rows.map(|row| row.d))
    }
}

/// A [`PathDynamics`] from a closure: `rows(s)` gives the coefficients.
#[derive(Debug, Clone, Copy)]
pub struct PathFn<F, const K: usize> {
    /// The length S.
    pub length: f64,
    /// The limits.
    pub limits: [PathLimit; K],
    /// The coefficients at s.
    pub rows: F,
}

impl<F, E, const K: usize> PathDynamics<K> for PathFn<F, K>
where
    F: Fn(f64) -> Result<[PathRow; K], E>,
    E: core::fmt::Debug + core::fmt::Display + Clone,
{
    type Error = E;
    fn length(&self) -> f64 {
        self.length
    }
    fn limits(&self) -> [PathLimit; K] {
        self.limits
    }
    fn rows(&self, s: f64) -> Result<[PathRow; K], E> {
        (self.rows)(s)
    }
}

/// Which limit governs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// The upper value limit (torque max).
    TorqueMax,
    /// The lower value limit (torque min).
    TorqueMin,
    /// The upper speed limit.
    SpeedMax,
    /// The lower speed limit.
    SpeedMin,
}

impl Limit {
    /// `torque max`, `torque min`, `speed max`, `speed min`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::TorqueMax => "torque max",
            Self::TorqueMin => "torque min",
            Self::SpeedMax => "speed max",
            Self::SpeedMin => "speed min",
        }
    }
}

/// A limit of one constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    /// The constraint, 0-based.
    pub constraint: usize,
    /// Which of its limits.
    pub limit: Limit,
}

/// What sets the maximum-velocity curve at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum CeilingBy {
    /// No limit (the path speed is unbounded there).
    None,
    /// The lower acceleration bound of constraint `lower` meets the upper bound of
    /// constraint `upper`: both at a torque limit.
    Pair { lower: Binding, upper: Binding },
    /// A constraint whose a = 0 there: b ṡ² + c at its limit.
    Row(Binding),
    /// A speed limit.
    Speed(Binding),
}

impl CeilingBy {
    /// The limit to report: the speed or zero-inertia row, or the upper bound of a pair.
    pub(super) fn binding(self) -> Option<Binding> {
        match self {
            Self::None => None,
            Self::Pair { upper, .. } => Some(upper),
            Self::Row(b) | Self::Speed(b) => Some(b),
        }
    }
}

/// The accelerations the constraints allow at speed² x: constraint k with a_k ≠ 0 keeps
/// s̈ ∈ [lo_k + q_k x, hi_k + q_k x]; a row with a = 0 does not bound s̈ (it bounds x, see
/// [`ceiling`]).
#[derive(Debug, Clone, Copy)]
struct Accelerations<const K: usize> {
    /// a_k ≠ 0.
    bounded: [bool; K],
    /// a_k > 0: the lower end comes from the torque minimum, the upper from the maximum.
    rising: [bool; K],
    lo: [f64; K],
    hi: [f64; K],
    q: [f64; K],
}

impl<const K: usize> Accelerations<K> {
    const NONE: Self = Self {
        bounded: [false; K],
        rising: [false; K],
        lo: [0.0; K],
        hi: [0.0; K],
        q: [0.0; K],
    };

    /// The bounds at these rows.
    fn new(rows: &[PathRow; K], limits: &[PathLimit; K]) -> Self {
        let mut out = Self::NONE;
        out.fill(rows, limits);
        out
    }

    /// Sets the bounds of these rows.
    fn fill(&mut self, rows: &[PathRow; K], limits: &[PathLimit; K]) {
        for (k, (row, limit)) in rows.iter().zip(limits).enumerate() {
            self.bounded[k] = row.a != 0.0;
            if row.a == 0.0 {
                continue;
            }
            let (lo, hi) = (limit.torque.min - row.c, limit.torque.max - row.c);
            let (max, min) = (hi / row.a, lo / row.a);
            self.rising[k] = row.a > 0.0;
            (self.lo[k], self.hi[k]) = if row.a > 0.0 { (min, max) } else { (max, min) };
            self.q[k] = -row.b / row.a;
        }
    }

    /// The limit the lower end of constraint `k`'s bounds comes from.
    fn lower(&self, k: usize) -> Binding {
        self.end(k, false)
    }

    /// The limit the upper end comes from.
    fn upper(&self, k: usize) -> Binding {
        self.end(k, true)
    }

    /// The limit the `upper` (else the lower) end of constraint `k`'s bounds comes from: the
    /// torque maximum for the upper end of a constraint whose acceleration coefficient is
    /// positive, the minimum for the lower end, and the other way round when it is negative.
    fn end(&self, k: usize, upper: bool) -> Binding {
        let limit = if self.rising[k] == upper {
            Limit::TorqueMax
        } else {
            Limit::TorqueMin
        };
        Binding {
            constraint: k,
            limit,
        }
    }

    /// [`window`] at speed² `x`.
    fn window(&self, x: f64) -> (f64, f64, Option<Binding>, Option<Binding>) {
        let (mut alpha, mut beta) = (f64::NEG_INFINITY, f64::INFINITY);
        let (mut by_alpha, mut by_beta) = (None, None);
        for (k, &bounded) in self.bounded.iter().enumerate() {
            if !bounded {
                continue;
            }
            let (lo, hi) = (self.lo[k] + self.q[k] * x, self.hi[k] + self.q[k] * x);
            if lo > alpha {
                alpha = lo;
                by_alpha = Some(k);
            }
            if hi < beta {
                beta = hi;
                by_beta = Some(k);
            }
        }
        (
            alpha,
            beta,
            by_alpha.map(|k| self.lower(k)),
            by_beta.map(|k| self.upper(k)),
        )
    }
}

/// The window of path accelerations [α, β] at speed² `x` and the limits that set its
/// ends (the thesis's rule: the slowest constraint governs). Rows with a = 0 do not bound
/// the acceleration (they bound x, see [`ceiling`]).
pub(super) fn window<const K: usize>(
    rows: &[PathRow; K],
    limits: &[PathLimit; K],
    x: f64,
) -> (f64, f64, Option<Binding>, Option<Binding>) {
    Accelerations::new(rows, limits).window(x)
}

/// The maximum-velocity curve at one point: the largest x = ṡ² at which some path
/// acceleration keeps every constraint (the 2-variable linear programme in (s̈, x),
/// solved by its K² pairs of acceleration bounds), and the speed limits; with what sets it.
pub(super) fn ceiling<const K: usize>(
    rows: &[PathRow; K],
    limits: &[PathLimit; K],
) -> (f64, CeilingBy) {
    ceiling_with(rows, limits, &Accelerations::new(rows, limits))[0]
}

/// [`ceiling`] with the rows' acceleration bounds: the lower of the speed limits' and
/// [`window_ceiling`].
fn ceiling_with<const K: usize>(
    rows: &[PathRow; K],
    limits: &[PathLimit; K],
    acc: &Accelerations<K>,
) -> [(f64, CeilingBy); 2] {
    let mut speed = (f64::INFINITY, CeilingBy::None);
    let bind = |constraint, limit| Binding { constraint, limit };
    for (k, row) in rows.iter().enumerate() {
        let limit = if row.d > 0.0 {
            Limit::SpeedMax
        } else if row.d < 0.0 {
            Limit::SpeedMin
        } else {
            continue;
        };
        let b = bind(k, limit);
        let x = speed_ceiling(limits, b, row.d);
        if x < speed.0 {
            speed = (x, CeilingBy::Speed(b));
        }
    }
    let window = window_ceiling(rows, limits, acc);
    [if speed.0 <= window.0 { speed } else { window }, window]
}

/// The largest x = ṡ² at which the window of path accelerations is not empty, with what
/// sets it: where a row without acceleration term (a = 0) reaches a torque limit, or
/// where a lower acceleration bound meets an upper one. Below it the window's ends are
/// smooth in x wherever their binding limits stay; the speed limits do not close it.
fn window_ceiling<const K: usize>(
    rows: &[PathRow; K],
    limits: &[PathLimit; K],
    acc: &Accelerations<K>,
) -> (f64, CeilingBy) {
    let mut best = (f64::INFINITY, CeilingBy::None);
    let bind = |constraint, limit| Binding { constraint, limit };
    for (k, (row, limit)) in rows.iter().zip(limits).enumerate() {
        if row.a == 0.0 {
            if row.b > 0.0 {
                let x = (limit.torque.max - row.c) / row.b;
                if x < best.0 {
                    best = (x, CeilingBy::Row(bind(k, Limit::TorqueMax)));
                }
            } else if row.b < 0.0 {
                let x = (limit.torque.min - row.c) / row.b;
                if x < best.0 {
                    best = (x, CeilingBy::Row(bind(k, Limit::TorqueMin)));
                }
            }
        }
    }
    for (i, &lower) in acc.bounded.iter().enumerate() {
        if !lower {
            continue;
        }
        for (j, &upper) in acc.bounded.iter().enumerate() {
            // lo_i + q_i x ≤ hi_j + q_j x.
            let coefficient = acc.q[i] - acc.q[j];
            if upper && i != j && coefficient > 0.0 {
                let x = (acc.hi[j] - acc.lo[i]) / coefficient;
                if x < best.0 {
                    best = (
                        x,
                        CeilingBy::Pair {
                            lower: acc.lower(i),
                            upper: acc.upper(j),
                        },
                    );
                }
            }
        }
    }
    best
}

/// The ceiling value that `by` alone sets at these rows (∞ for [`CeilingBy::None`]).
pub(super) fn ceiling_of<const K: usize>(
    rows: &[PathRow; K],
    limits: &[PathLimit; K],
    by: CeilingBy,
) -> f64 {
    let bound = |b: Binding| {
        let (row, limit) = (&rows[b.constraint], &limits[b.constraint]);
        match b.limit {
            Limit::TorqueMax => limit.torque.max - row.c,
            Limit::TorqueMin => limit.torque.min - row.c,
            Limit::SpeedMax | Limit::SpeedMin => speed_bound(limit, b.limit),
        }
    };
    match by {
        CeilingBy::None => f64::INFINITY,
        CeilingBy::Speed(b) => speed_ceiling(limits, b, rows[b.constraint].d),
        CeilingBy::Row(b) => bound(b) / rows[b.constraint].b,
        CeilingBy::Pair { lower, upper } => {
            let (ri, rj) = (&rows[lower.constraint], &rows[upper.constraint]);
            let coefficient = -ri.b / ri.a + rj.b / rj.a;
            (bound(upper) / rj.a - bound(lower) / ri.a) / coefficient
        }
    }
}

/// The end of `limit`'s speed bounds that `which` names (the maximum unless
/// [`Limit::SpeedMin`]).
fn speed_bound(limit: &PathLimit, which: Limit) -> f64 {
    if which == Limit::SpeedMin {
        limit.speed.min
    } else {
        limit.speed.max
    }
}

/// The ceiling x = (v / d)² that the speed limit `b` sets where its constraint's speed
/// coefficient is `d`.
fn speed_ceiling<const K: usize>(limits: &[PathLimit; K], b: Binding, d: f64) -> f64 {
    let v = speed_bound(&limits[b.constraint], b.limit) / d;
    v * v
}

/// Most evaluations of the dynamics one plan may make.
pub const MAX_EVALUATIONS: usize = 1_000_000;

/// One evaluated point of the path: its rows, their acceleration bounds and, once asked
/// for, the maximum-velocity curve and the window's ceiling there.
#[derive(Debug, Clone, Copy)]
struct Point<const K: usize> {
    /// NaN for a slot not used yet.
    s: f64,
    rows: [PathRow; K],
    acc: Accelerations<K>,
    /// The maximum-velocity curve and [`window_ceiling`], computed together.
    ceilings: Option<[(f64, CeilingBy); 2]>,
}

impl<const K: usize> Point<K> {
    /// The maximum-velocity curve here, computed once.
    fn ceiling(&mut self, limits: &[PathLimit; K]) -> (f64, CeilingBy) {
        self.ceilings(limits)[0]
    }

    /// Where the window of path accelerations closes here ([`window_ceiling`]).
    fn window_ceiling(&mut self, limits: &[PathLimit; K]) -> f64 {
        self.ceilings(limits)[1].0
    }

    fn ceilings(&mut self, limits: &[PathLimit; K]) -> [(f64, CeilingBy); 2] {
        *self
            .ceilings
            .get_or_insert_with(|| ceiling_with(&self.rows, limits, &self.acc))
    }
}

/// Points the evaluator keeps (the last ones evaluated: a slope's neighbours and the point
/// of a root search that follows them).
const CACHED_POINTS: usize = 4;

/// The dynamics with the check of every evaluation (finite, holdable at rest), a cache of
/// the last points (rows, bounds, and the maximum-velocity curve once asked for: each is
/// computed once per point) and of the last speeds-only evaluation
/// ([`PathDynamics::speeds`], where a speed limit alone is asked for), a count of both
/// kinds bounded by [`MAX_EVALUATIONS`] and the first fault met (the integrators see NaN
/// after it and stop).
pub(super) struct Evaluator<'a, D: PathDynamics<K>, const K: usize> {
    dynamics: &'a D,
    pub(super) limits: [PathLimit; K],
    pub(super) length: f64,
    /// The cached points, replaced in turn from `next`.
    points: RefCell<[Point<K>; CACHED_POINTS]>,
    next: Cell<usize>,
    /// s (NaN before the first) and the speed coefficients of the last speeds-only
    /// evaluation.
    speeds: Cell<(f64, [f64; K])>,
    fault: Cell<Option<PathError<D::Error>>>,
    faulted: Cell<bool>,
    count: Cell<usize>,
}

impl<'a, D: PathDynamics<K>, const K: usize> Evaluator<'a, D, K> {
    /// Checks `limits` and the length.
    pub(super) fn with_limits(
        dynamics: &'a D,
        limits: [PathLimit; K],
    ) -> Result<Self, PathError<D::Error>> {
        let length = check_positive("path length", "> 0 and finite", dynamics.length())?;
        for limit in &limits {
            limit.validate()?;
        }
        let unused = Point {
            s: f64::NAN,
            rows: [PathRow::default(); K],
            acc: Accelerations::NONE,
            ceilings: None,
        };
        Ok(Self {
            dynamics,
            limits,
            length,
            points: RefCell::new([unused; CACHED_POINTS]),
            next: Cell::new(0),
            speeds: Cell::new((f64::NAN, [0.0; K])),
            fault: Cell::new(None),
            faulted: Cell::new(false),
            count: Cell::new(0),
        })
    }

    /// Evaluations made so far.
    pub(super) fn evaluations(&self) -> usize {
        self.count.get()
    }

    fn record(&self, e: PathError<D::Error>) {
        if !self.faulted.get() {
            self.fault.set(Some(e));
            self.faulted.set(true);
        }
    }

    /// `f` of the point at `s` (clamped to [0, S]), evaluated and checked if it is not
    /// cached; `None` once a fault is met.
    fn with_point<R>(&self, s: f64, f: impl FnOnce(&mut Point<K>) -> R) -> Option<R> {
        let s = s.clamp(0.0, self.length);
        let mut points = self.points.borrow_mut();
        if let Some(p) = points.iter_mut().find(|p| p.s == s) {
            return Some(f(p));
        }
        if self.faulted.get() {
            return None;
        }
        let rows = self.evaluate(s)?;
        let i = self.next.get();
        self.next.set((i + 1) % CACHED_POINTS);
        let p = &mut points[i];
        p.s = s;
        p.rows = rows;
        p.acc.fill(&rows, &self.limits);
        p.ceilings = None;
        Some(f(p))
    }

    /// Counts one evaluation; `false` (the fault recorded) past [`MAX_EVALUATIONS`].
    fn count_one(&self) -> bool {
        let n = self.count.get() + 1;
        self.count.set(n);
        if n > MAX_EVALUATIONS {
            self.record(PathError::WorkLimit {
                what: "evaluations of the dynamics",
                limit: MAX_EVALUATIONS,
            });
            return false;
        }
        true
    }

    /// The checked rows at `s`; `None` (the fault recorded) if they fail (inlined into
    /// its one caller, where the rows are kept).
    #[inline(always)]
    fn evaluate(&self, s: f64) -> Option<[PathRow; K]> {
        if !self.count_one() {
            return None;
        }
        let rows = match self.dynamics.rows(s) {
            Ok(rows) => rows,
            Err(error) => {
                self.record(PathError::Dynamics { s, error });
                return None;
            }
        };
        for (k, (row, limit)) in rows.iter().zip(&self.limits).enumerate() {
            if !(row.a.is_finite() && row.b.is_finite() && row.c.is_finite() && row.d.is_finite()) {
                self.record(PathError::NotFinite {
                    s,
                    constraint: k + 1,
                });
                return None;
            }
            if !(limit.torque.min < row.c && row.c < limit.torque.max) {
                self.record(PathError::NotHoldable {
                    s,
                    constraint: k + 1,
                    hold: row.c,
                    min: limit.torque.min,
                    max: limit.torque.max,
                });
                return None;
            }
        }
        Some(rows)
    }

    /// The checked rows at `s` (clamped to [0, S]); `None` once a fault is met.
    pub(super) fn rows(&self, s: f64) -> Option<[PathRow; K]> {
        self.with_point(s, |p| p.rows)
    }

    /// The first fault met, as an error.
    pub(super) fn check(&self) -> Result<(), PathError<D::Error>> {
        if !self.faulted.get() {
            return Ok(());
        }
        match self.fault.take() {
            None => Ok(()),
            Some(e) => {
                self.fault.set(Some(e.clone()));
                Err(e)
            }
        }
    }

    /// [α, β] at (s, x) and what sets them (NaN after a fault).
    pub(super) fn window(&self, s: f64, x: f64) -> (f64, f64, Option<Binding>, Option<Binding>) {
        self.with_point(s, |p| p.acc.window(x))
            .unwrap_or((f64::NAN, f64::NAN, None, None))
    }

    /// [α, β] and what sets them at s and x clamped to [0, X(s)], X the
    /// [`window_ceiling`] (NaN after a fault): the window a curve takes its slope from.
    /// Above X the window is empty and, near a zero-inertia point, its ends move steeply
    /// with x; a speed limit does not close it, and a curve's slope stays smooth where it
    /// crosses one (its step across is not cut short by a kink there).
    pub(super) fn window_within(
        &self,
        s: f64,
        x: f64,
    ) -> (f64, f64, Option<Binding>, Option<Binding>) {
        let limits = &self.limits;
        self.with_point(s, |p| {
            let x = x.max(0.0).min(p.window_ceiling(limits));
            p.acc.window(x)
        })
        .unwrap_or((f64::NAN, f64::NAN, None, None))
    }

    /// The maximum-velocity curve at `s` (NaN after a fault).
    pub(super) fn ceiling(&self, s: f64) -> (f64, CeilingBy) {
        let limits = &self.limits;
        self.with_point(s, |p| p.ceiling(limits))
            .unwrap_or((f64::NAN, CeilingBy::None))
    }

    /// The ceiling `by` alone sets at `s`: for a speed limit from the speed coefficients
    /// alone where `s` is not a cached point.
    pub(super) fn ceiling_of(&self, s: f64, by: CeilingBy) -> f64 {
        if let CeilingBy::Speed(b) = by {
            return self
                .speed(s, b.constraint)
                .map_or(f64::NAN, |d| speed_ceiling(&self.limits, b, d));
        }
        self.with_point(s, |p| ceiling_of(&p.rows, &self.limits, by))
            .unwrap_or(f64::NAN)
    }

    /// The speed coefficient of constraint `k` at `s` (clamped to [0, S]): from a cached
    /// point, else from the last speeds-only evaluation, else a new one, checked finite;
    /// `None` once a fault is met.
    fn speed(&self, s: f64, k: usize) -> Option<f64> {
        let s = s.clamp(0.0, self.length);
        if let Some(p) = self.points.borrow().iter().find(|p| p.s == s) {
            return Some(p.rows[k].d);
        }
        let (at, last) = self.speeds.get();
        if at == s {
            return Some(last[k]);
        }
        if self.faulted.get() || !self.count_one() {
            return None;
        }
        let speeds = match self.dynamics.speeds(s) {
            Ok(speeds) => speeds,
            Err(error) => {
                self.record(PathError::Dynamics { s, error });
                return None;
            }
        };
        if let Some(j) = speeds.iter().position(|d| !d.is_finite()) {
            self.record(PathError::NotFinite {
                s,
                constraint: j + 1,
            });
            return None;
        }
        self.speeds.set((s, speeds));
        Some(speeds[k])
    }
}
