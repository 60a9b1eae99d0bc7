//! The model-predictive cueing's quadratic programme and the solver crates
//! that can take it: `min ½·zᵀPz + qᵀz` subject to `G·z = h` on the first
//! rows and `G·z ≤ h` on the others, sparse and of one pattern for the
//! whole run, so that a solver is set up once and then
//! only its numbers change. Clarabel (interior point, pure Rust) is always
//! there; OSQP (ADMM with warm starts, C) comes with the `osqp` feature,
//! since its build needs CMake. `docs/motion-cueing.md` has their times.

/// The solvers hexapod can hand the programme to, by the name a scenario
/// gives (`"clarabel"`, `"osqp"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum QpSolverKind {
    /// Clarabel's interior-point method.
    Clarabel,
    /// OSQP's operator splitting, warm-started (needs the `osqp` feature).
    Osqp,
}

impl QpSolverKind {
    /// The name a scenario gives.
    pub fn name(self) -> &'static str {
        match self {
            QpSolverKind::Clarabel => "clarabel",
            QpSolverKind::Osqp => "osqp",
        }
    }

    /// Whether this build has it.
    pub fn available(self) -> bool {
        match self {
            QpSolverKind::Clarabel => true,
            QpSolverKind::Osqp => cfg!(feature = "osqp"),
        }
    }
}

/// A sparse matrix written entry by entry in the same order at every
/// step: the first pass records the pattern (zeros included, so that the
/// pattern never depends on the numbers), the later ones only replace the
/// values, which duplicates add to.
#[derive(Debug, Clone)]
pub struct Triplets {
    rows: usize,
    cols: usize,
    entries: Vec<(usize, usize)>,
    values: Vec<f64>,
    cursor: usize,
    recorded: bool,
    /// Compressed columns: pointers, row indices, values; and where each
    /// entry goes.
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    nzval: Vec<f64>,
    slot: Vec<usize>,
}

impl Triplets {
    /// An empty `rows × cols` matrix.
    pub fn new(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            entries: Vec::new(),
            values: Vec::new(),
            cursor: 0,
            recorded: false,
            colptr: Vec::new(),
            rowval: Vec::new(),
            nzval: Vec::new(),
            slot: Vec::new(),
        }
    }

    /// Start writing the values again.
    pub fn begin(&mut self) {
        self.cursor = 0;
    }

    /// The next entry, `(row, col) += v`.
    #[inline]
    pub fn add(&mut self, row: usize, col: usize, v: f64) {
        if self.recorded {
            debug_assert_eq!(
                self.entries[self.cursor],
                (row, col),
                "the same order each pass"
            );
            self.values[self.cursor] = v;
        } else {
            debug_assert!(row < self.rows && col < self.cols);
            self.entries.push((row, col));
            self.values.push(v);
        }
        self.cursor += 1;
    }

    /// Done writing: the compressed values summed from the entries (the
    /// pattern made at the first pass).
    pub fn finish(&mut self) {
        if !self.recorded {
            let mut order: Vec<usize> = (0..self.entries.len()).collect();
            order.sort_by_key(|&k| (self.entries[k].1, self.entries[k].0));
            self.slot = vec![0; self.entries.len()];
            self.colptr = vec![0; self.cols + 1];
            let mut last = None;
            for &k in &order {
                let (r, c) = self.entries[k];
                if last != Some((r, c)) {
                    self.rowval.push(r);
                    self.colptr[c + 1] += 1;
                    last = Some((r, c));
                }
                self.slot[k] = self.rowval.len() - 1;
            }
            for c in 0..self.cols {
                self.colptr[c + 1] += self.colptr[c];
            }
            self.nzval = vec![0.0; self.rowval.len()];
            self.recorded = true;
        }
        assert_eq!(
            self.cursor,
            self.entries.len(),
            "the same entries each pass"
        );
        self.nzval.fill(0.0);
        for (k, v) in self.values.iter().enumerate() {
            self.nzval[self.slot[k]] += v;
        }
    }

    /// Rows and columns.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// The values in compressed-column order, as a vector (what Clarabel's
    /// data update takes).
    pub fn compressed_values(&self) -> &Vec<f64> {
        &self.nzval
    }

    /// Column pointers, row indices, values (after [`Triplets::finish`]).
    pub fn csc(&self) -> (&[usize], &[usize], &[f64]) {
        (&self.colptr, &self.rowval, &self.nzval)
    }
}

/// One programme: `P` upper triangular, rows `0..equalities` of `G·z ≤ h`
/// equalities `G·z = h`.
#[derive(Debug, Clone)]
pub struct Qp {
    /// Hessian `P`, its upper triangle (n × n).
    pub p: Triplets,
    /// Linear cost `q` (n).
    pub q: Vec<f64>,
    /// Constraint matrix `G` (m × n).
    pub g: Triplets,
    /// Bounds `h` (m).
    pub h: Vec<f64>,
    /// How many of the first rows are equalities.
    pub equalities: usize,
}

impl Qp {
    /// A programme of `n` unknowns and `m` constraints of which the first
    /// `equalities` are equalities.
    pub fn new(n: usize, m: usize, equalities: usize) -> Self {
        Self {
            p: Triplets::new(n, n),
            q: vec![0.0; n],
            g: Triplets::new(m, n),
            h: vec![0.0; m],
            equalities,
        }
    }

    /// Number of unknowns.
    pub fn n(&self) -> usize {
        self.q.len()
    }

    /// Number of constraints.
    pub fn m(&self) -> usize {
        self.h.len()
    }
}

/// What a solve gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpOutcome {
    /// Whether the solver reports a solution (to its tolerances).
    pub solved: bool,
    /// Its iterations.
    pub iterations: u32,
}

/// A solver set up for programmes of one size.
pub trait QpSolver: Send {
    /// Solve `qp`, starting from `warm` where the method can, within
    /// `max_iterations` and `time_limit_s` seconds from now (infinite:
    /// none; a solve that reaches it stops at its next iteration and is
    /// not solved); the solution is then [`QpSolver::solution`].
    fn solve(&mut self, qp: &Qp, warm: &[f64], max_iterations: u32, time_limit_s: f64)
        -> QpOutcome;
    /// The last solution (n).
    fn solution(&self) -> &[f64];
}

/// The solver of `kind` for programmes of `n` unknowns and `m`
/// constraints; `None` when this build does not have it.
pub fn solver(kind: QpSolverKind, n: usize, m: usize) -> Option<Box<dyn QpSolver>> {
    match kind {
        QpSolverKind::Clarabel => Some(Box::new(ClarabelQp::new(n, m))),
        #[cfg(feature = "osqp")]
        QpSolverKind::Osqp => Some(Box::new(osqp_backend::OsqpQp::new(n, m))),
        #[cfg(not(feature = "osqp"))]
        QpSolverKind::Osqp => None,
    }
}

/// Clarabel, set up at the first solve, its data replaced in place after.
struct ClarabelQp {
    x: Vec<f64>,
    solver: Option<clarabel::solver::DefaultSolver<f64>>,
    max_iterations: u32,
    /// When the solve must stop, in nanoseconds from `epoch` (`u64::MAX`:
    /// never): read by the solver's termination callback at every
    /// iteration, so that a limit can change from solve to solve without
    /// new settings (which would allocate).
    deadline_ns: std::sync::Arc<std::sync::atomic::AtomicU64>,
    epoch: std::time::Instant,
}

impl ClarabelQp {
    fn new(n: usize, _m: usize) -> Self {
        Self {
            x: vec![0.0; n],
            solver: None,
            max_iterations: 0,
            deadline_ns: std::sync::Arc::new(std::sync::atomic::AtomicU64::new(u64::MAX)),
            epoch: std::time::Instant::now(),
        }
    }
}

/// `limit_s` seconds after `now_ns`, in nanoseconds (`u64::MAX` when
/// infinite or past the representable).
fn deadline_after(now_ns: u64, limit_s: f64) -> u64 {
    if limit_s.is_finite() {
        let ns = (limit_s.max(0.0) * 1e9).min(u64::MAX as f64 / 2.0) as u64;
        now_ns.saturating_add(ns)
    } else {
        u64::MAX
    }
}

impl QpSolver for ClarabelQp {
    fn solve(
        &mut self,
        qp: &Qp,
        _warm: &[f64],
        max_iterations: u32,
        time_limit_s: f64,
    ) -> QpOutcome {
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::{
            DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
            ZeroConeT,
        };
        use std::sync::atomic::Ordering;
        let fresh = self.solver.is_none() || self.max_iterations != max_iterations;
        let (pc, pr, pv) = qp.p.csc();
        let (gc, gr, gv) = qp.g.csc();
        if fresh {
            let (n, m) = (qp.n(), qp.m());
            let p = CscMatrix::new(n, n, pc.to_vec(), pr.to_vec(), pv.to_vec());
            let g = CscMatrix::new(m, n, gc.to_vec(), gr.to_vec(), gv.to_vec());
            let settings = DefaultSettingsBuilder::default()
                .verbose(false)
                .presolve_enable(false)
                .input_sparse_dropzeros(false)
                .max_iter(max_iterations)
                // refinement doubles each iteration's cost for digits the
                // cue does not need; the tolerances are a thousandth of
                // the perception's thresholds
                .iterative_refinement_enable(false)
                .tol_gap_abs(1e-6)
                .tol_gap_rel(1e-6)
                .tol_feas(1e-6)
                .build()
                .expect("valid Clarabel settings");
            let cones = [
                ZeroConeT(qp.equalities),
                NonnegativeConeT(m - qp.equalities),
            ];
            match DefaultSolver::new(&p, &qp.q, &g, &qp.h, &cones, settings) {
                Ok(mut s) => {
                    let (deadline, epoch) = (self.deadline_ns.clone(), self.epoch);
                    s.set_termination_callback(move |_info| {
                        epoch.elapsed().as_nanos() as u64 > deadline.load(Ordering::Relaxed)
                    });
                    self.solver = Some(s)
                }
                Err(_) => {
                    return QpOutcome {
                        solved: false,
                        iterations: 0,
                    }
                }
            }
            self.max_iterations = max_iterations;
        }
        let solver = self.solver.as_mut().expect("set up above");
        if !fresh {
            let updated = solver.update_P(qp.p.compressed_values()).is_ok()
                && solver.update_A(qp.g.compressed_values()).is_ok()
                && solver.update_q(&qp.q).is_ok()
                && solver.update_b(&qp.h).is_ok();
            if !updated {
                return QpOutcome {
                    solved: false,
                    iterations: 0,
                };
            }
        }
        let now_ns = self.epoch.elapsed().as_nanos() as u64;
        self.deadline_ns
            .store(deadline_after(now_ns, time_limit_s), Ordering::Relaxed);
        solver.solve();
        let s = &solver.solution;
        let solved = matches!(s.status, SolverStatus::Solved | SolverStatus::AlmostSolved);
        if solved {
            self.x.copy_from_slice(&s.x);
        }
        QpOutcome {
            solved,
            iterations: s.iterations,
        }
    }

    fn solution(&self) -> &[f64] {
        &self.x
    }
}

#[cfg(feature = "osqp")]
mod osqp_backend {
    //! OSQP through the `osqp` crate: set up at the first solve, then its
    //! matrices' values, costs and bounds replaced and the last primal and
    //! dual solution given as the start.

    use std::borrow::Cow;

    use osqp::{CscMatrix, Problem, Settings};

    use super::{Qp, QpOutcome, QpSolver, Triplets};

    /// OSQP's infinity.
    const INFINITY: f64 = 1e30;

    pub(super) struct OsqpQp {
        lower: Vec<f64>,
        x: Vec<f64>,
        y: Vec<f64>,
        problem: Option<Problem>,
        max_iterations: u32,
    }

    impl OsqpQp {
        pub(super) fn new(n: usize, m: usize) -> Self {
            Self {
                lower: vec![-INFINITY; m],
                x: vec![0.0; n],
                y: vec![0.0; m],
                problem: None,
                max_iterations: 0,
            }
        }
    }

    fn csc(t: &Triplets) -> CscMatrix<'_> {
        let (c, r, v) = t.csc();
        let (rows, cols) = t.shape();
        CscMatrix {
            nrows: rows,
            ncols: cols,
            indptr: Cow::Borrowed(c),
            indices: Cow::Borrowed(r),
            data: Cow::Borrowed(v),
        }
    }

    impl QpSolver for OsqpQp {
        fn solve(
            &mut self,
            qp: &Qp,
            warm: &[f64],
            max_iterations: u32,
            time_limit_s: f64,
        ) -> QpOutcome {
            // equalities: both bounds the same
            self.lower[..qp.equalities].copy_from_slice(&qp.h[..qp.equalities]);
            let (p, g) = (csc(&qp.p), csc(&qp.g));
            let reuse = self.max_iterations == max_iterations;
            if let (Some(problem), true) = (self.problem.as_mut(), reuse) {
                problem.update_P_A(p, g);
                problem.update_lin_cost(&qp.q);
                problem.update_bounds(&self.lower, &qp.h);
            } else {
                let settings = Settings::default()
                    .verbose(false)
                    .polish(false)
                    .eps_abs(1e-4)
                    .eps_rel(1e-4)
                    .max_iter(max_iterations)
                    .warm_start(true);
                match Problem::new(p, &qp.q, g, &self.lower, &qp.h, &settings) {
                    Ok(problem) => self.problem = Some(problem),
                    Err(_) => {
                        return QpOutcome {
                            solved: false,
                            iterations: 0,
                        }
                    }
                }
                self.max_iterations = max_iterations;
            }
            let problem = self.problem.as_mut().expect("set up");
            // OSQP takes no limit as "none"; a limit already past is one
            // nanosecond (it stops after its first iteration)
            problem.update_time_limit(
                time_limit_s
                    .is_finite()
                    .then(|| std::time::Duration::from_secs_f64(time_limit_s.clamp(1e-9, 1e6))),
            );
            problem.warm_start(warm, &self.y);
            let status = problem.solve();
            let iterations = status.iter();
            match status {
                osqp::Status::Solved(s) | osqp::Status::SolvedInaccurate(s) => {
                    self.x.copy_from_slice(s.x());
                    self.y.copy_from_slice(s.y());
                    QpOutcome {
                        solved: true,
                        iterations,
                    }
                }
                _ => QpOutcome {
                    solved: false,
                    iterations,
                },
            }
        }

        fn solution(&self) -> &[f64] {
            &self.x
        }
    }
}
