//! `hexapod.Model`: a mechanism read from its TOML file, and batched
//! kinematics and dynamics on it, N poses a call.

use std::path::PathBuf;
use std::sync::Mutex;

use hexapod_core::dynamics::{self, FrictionMode};
use hexapod_core::kinematics::{
    forward, inverse_position, out_of_range, FkError, FkOptions, IkError,
};
use hexapod_core::{Data, DynamicsError, Model, Pose, TaskVector};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use numpy::ndarray::{Array1, Array2};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::batch::{self, finite, Done, RowError, Rows};
use crate::errors::{row_error, Kind, ModelFileError};

/// A quaternion's norm may differ from 1 by this before it is refused (as
/// the command line's batch commands do).
const QUATERNION_NORM_SLACK: f64 = 1e-3;

/// A parallel manipulator read from its model file: geometry, inertia,
/// joint ranges, drives, friction. Immutable; every method takes N rows
/// (arrays of shape (N, k), or (k,) for one) of float64 in SI units, poses
/// and twists in the base frame {B}, quaternions [w, x, y, z].
#[pyclass(name = "Model", module = "hexapod", frozen)]
pub struct PyModel {
    model: Model,
    scratch: Mutex<Data>,
}

fn ik_error(e: IkError) -> RowError {
    RowError::new(Kind::Unreachable, e.to_string())
}

fn fk_error(e: FkError) -> RowError {
    let kind = match e {
        FkError::OutOfRange { .. } => Kind::Input,
        FkError::Unreachable { .. } => Kind::Unreachable,
        _ => Kind::NotConverged,
    };
    RowError::new(kind, e.to_string())
}

fn dynamics_error(e: DynamicsError) -> RowError {
    let kind = match e {
        DynamicsError::Kinematics(_) => Kind::Unreachable,
        DynamicsError::Overflow => Kind::Overflow,
        _ => Kind::Singular,
    };
    RowError::new(kind, e.to_string())
}

/// The pose of a position row and a quaternion row.
fn pose(position: &[f64], quaternion: &[f64]) -> Result<Pose, RowError> {
    finite("position", position)?;
    finite("quaternion", quaternion)?;
    let q = Quaternion::new(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
    let norm = q.norm();
    if (norm - 1.0).abs() > QUATERNION_NORM_SLACK {
        return Err(RowError::new(
            Kind::Input,
            format!("quaternion has norm {norm}: expected a unit quaternion [w, x, y, z]"),
        ));
    }
    Ok(Pose {
        position_m: Vector3::new(position[0], position[1], position[2]),
        rotation: UnitQuaternion::new_normalize(q),
    })
}

fn task(linear: &[f64], angular: &[f64]) -> TaskVector {
    TaskVector::new(
        linear[0], linear[1], linear[2], angular[0], angular[1], angular[2],
    )
}

/// The pose must be inside every joint's range (as the command line's
/// dynamics commands ask).
fn in_range(model: &Model, data: &mut Data, pose: &Pose) -> Result<(), RowError> {
    inverse_position(model, data, pose).map_err(ik_error)?;
    if let Some((i, q)) = out_of_range(model, data) {
        let r = model.legs()[i].range;
        return Err(RowError::new(
            Kind::Input,
            format!(
                "leg {} joint at {q:.6} m is outside its range [{}, {}] m at this pose",
                i + 1,
                r.min_m,
                r.max_m
            ),
        ));
    }
    Ok(())
}

/// `errors`: `"raise"` or `"nan"`.
fn nan_mode(errors: &str) -> PyResult<bool> {
    match errors {
        "raise" => Ok(false),
        "nan" => Ok(true),
        other => Err(PyValueError::new_err(format!(
            "errors={other:?}: expected \"raise\" (a typed exception naming the first bad row) or \"nan\" (NaN rows and a mask)"
        ))),
    }
}

/// The results of a batch: raise for the first bad row, or give the
/// arrays (and the mask with `errors="nan"`).
fn finish<'py>(
    py: Python<'py>,
    done: &Done,
    nan: bool,
    single: bool,
    outputs: Vec<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    if let (false, Some((row, e))) = (nan, &done.first) {
        return Err(row_error(py, e.kind, *row, &e.message));
    }
    let mut items = outputs;
    if nan {
        items.push(done.mask(py, single)?);
    }
    if items.len() == 1 {
        return Ok(items.pop().expect("one item"));
    }
    Ok(PyTuple::new(py, items)?.into_any())
}

/// Rows of zeros when an optional argument is not given.
fn optional(
    py: Python<'_>,
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    width: usize,
    n: usize,
    single: bool,
) -> PyResult<Rows> {
    match obj {
        Some(o) => batch::rows(py, name, o, width),
        None => Ok(Rows {
            values: vec![0.0; n * width],
            n,
            width,
            single,
        }),
    }
}

/// The external force and moment rows (zeros where not given), one per
/// row of `position`.
fn wrench_rows(
    py: Python<'_>,
    force: Option<&Bound<'_, PyAny>>,
    moment: Option<&Bound<'_, PyAny>>,
    position: &Rows,
) -> PyResult<(Rows, Rows)> {
    let (n, single) = (position.n, position.single);
    let ef = optional(py, "external_force", force, 3, n, single)?;
    let em = optional(py, "external_moment", moment, 3, n, single)?;
    batch::same_n(&[
        ("position", position),
        ("external_force", &ef),
        ("external_moment", &em),
    ])?;
    Ok((ef, em))
}

fn friction_mode(friction: bool) -> FrictionMode {
    if friction {
        FrictionMode::Included
    } else {
        FrictionMode::Excluded
    }
}

impl PyModel {
    fn wrap(model: Model) -> Self {
        let scratch = Mutex::new(model.make_data());
        PyModel { model, scratch }
    }
}

#[pymethods]
impl PyModel {
    /// Read a model file (TOML, `docs/model-format.md`).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Model::load(&path)
            .map(Self::wrap)
            .map_err(|e| ModelFileError::new_err(e.to_string()))
    }

    /// A model from TOML text; `source` names it in errors and anchors
    /// nothing else.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<string>".into()))]
    fn from_toml(text: &str, source: PathBuf) -> PyResult<Self> {
        Model::from_toml_str(text, &source)
            .map(Self::wrap)
            .map_err(|e| ModelFileError::new_err(e.to_string()))
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_string()
    }

    /// Its description.
    #[getter]
    fn description(&self) -> String {
        self.model.description().to_string()
    }

    /// The kind of leg: "ups" (legs that change length) or "pus" (sliders on
    /// rails with constant-length links).
    #[getter]
    fn leg_kind(&self) -> &'static str {
        self.model.legs()[0].kind.name()
    }

    /// The home pose: (position [m] (3,), quaternion [w, x, y, z] (4,)).
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let h = self.model.home();
        let q = h.rotation.into_inner();
        let p = Array1::from_vec(h.position_m.iter().copied().collect()).into_pyarray(py);
        let q = Array1::from_vec(vec![q.w, q.i, q.j, q.k]).into_pyarray(py);
        PyTuple::new(py, [p.into_any(), q.into_any()])
    }

    /// The actuated coordinates at home [m] (6,): leg lengths or slider positions.
    #[getter]
    fn home_joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let mut data = self.scratch.lock().expect("no panic under the lock");
        let q = inverse_position(&self.model, &mut data, self.model.home())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Array1::from_vec(q.iter().copied().collect()).into_pyarray(py))
    }

    /// Each joint's range [m] (6, 2): [min, max] per leg.
    #[getter]
    fn joint_ranges<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let v: Vec<f64> = self
            .model
            .legs()
            .iter()
            .flat_map(|l| [l.range.min_m, l.range.max_m])
            .collect();
        Array2::from_shape_vec((6, 2), v)
            .expect("6 × 2")
            .into_pyarray(py)
    }

    /// The platform's mass, with its payload [kg].
    #[getter]
    fn platform_mass_kg(&self) -> f64 {
        self.model.platform().mass_kg
    }

    /// The platform's centre of mass in {P} [m] (3,).
    #[getter]
    fn platform_com_m<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        Array1::from_vec(self.model.platform().com_m.iter().copied().collect()).into_pyarray(py)
    }

    /// The platform's inertia about its centre of mass, axes of {P} [kg·m²] (3, 3).
    #[getter]
    fn platform_inertia_kg_m2<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        let i = self.model.platform().inertia_com_kg_m2;
        Array2::from_shape_fn((3, 3), |(r, c)| i[(r, c)]).into_pyarray(py)
    }

    /// Everything that moves: platform and every leg body [kg].
    #[getter]
    fn moving_mass_kg(&self) -> f64 {
        self.model.moving_mass_kg()
    }

    /// Gravity in {B} [m/s²] (3,).
    #[getter]
    fn gravity_m_s2<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        Array1::from_vec(self.model.gravity_b_m_s2().iter().copied().collect()).into_pyarray(py)
    }

    /// The names of the dynamic parameters, in the regressor's column order,
    /// with their units.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        dynamics::regressor::parameter_names(&self.model)
    }

    /// The model's dynamic parameters (P,), in the regressor's order:
    /// `regressor(...) @ parameters` is the generalized force.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let p = dynamics::regressor::parameters(&self.model);
        let n = self.model.layout().len();
        Array1::from_vec(p.iter().take(n).copied().collect()).into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "<hexapod.Model {:?} ({} legs)>",
            self.model.name(),
            self.leg_kind()
        )
    }

    /// Inverse kinematics: the actuated coordinates [m] (N, 6) of poses
    /// `position` [m] (N, 3) and `quaternion` [w, x, y, z] (N, 4). A joint
    /// outside its range is still given (see `joint_ranges`); a pose a leg
    /// cannot reach is an `UnreachableError` naming the row, or with
    /// `errors="nan"` a NaN row and `False` in the mask returned beside.
    #[pyo3(signature = (position, quaternion, *, errors = "raise"))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        quaternion: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let nan = nan_mode(errors)?;
        let ([p, q], n, single) = batch::all_rows(
            py,
            [("position", position, 3), ("quaternion", quaternion, 4)],
        )?;
        let model = &self.model;
        let done = batch::run(py, model, &self.scratch, n, 6, |data, i, out| {
            let pose = pose(p.row(i), q.row(i))?;
            let joints = inverse_position(model, data, &pose).map_err(ik_error)?;
            out.copy_from_slice(joints.as_slice());
            Ok(())
        });
        let joints = done.array(py, 0, 6, single, &[]).into_any();
        finish(py, &done, nan, single, vec![joints])
    }

    /// The Jacobian (N, 6, 6) from the platform twist [v; ω] (in {B}) to
    /// the joint rates q̇ at each pose, so that q̇ = J @ [v, ω].
    #[pyo3(signature = (position, quaternion, *, errors = "raise"))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        quaternion: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let nan = nan_mode(errors)?;
        let ([p, q], n, single) = batch::all_rows(
            py,
            [("position", position, 3), ("quaternion", quaternion, 4)],
        )?;
        let model = &self.model;
        let done = batch::run(py, model, &self.scratch, n, 36, |data, i, out| {
            let pose = pose(p.row(i), q.row(i))?;
            inverse_position(model, data, &pose).map_err(ik_error)?;
            for r in 0..6 {
                for c in 0..6 {
                    out[6 * r + c] = data.jacobian[(r, c)];
                }
            }
            Ok(())
        });
        let j = done.array(py, 0, 36, single, &[6, 6]).into_any();
        finish(py, &done, nan, single, vec![j])
    }

    /// Forward kinematics: the poses (position (N, 3), quaternion (N, 4),
    /// w ≥ 0) whose actuated coordinates are `joints` [m] (N, 6), by Newton's
    /// method from `guess` (a (position, quaternion) pair of arrays; home
    /// for every row when None) to `tolerance_m`.
    #[pyo3(signature = (joints, guess = None, *, tolerance_m = 1e-12, max_iterations = 30, errors = "raise"))]
    #[allow(clippy::too_many_arguments)]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        joints: &Bound<'py, PyAny>,
        guess: Option<&Bound<'py, PyAny>>,
        tolerance_m: f64,
        max_iterations: usize,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let nan = nan_mode(errors)?;
        if !(tolerance_m.is_finite() && tolerance_m > 0.0) {
            return Err(PyValueError::new_err(format!(
                "tolerance_m={tolerance_m}: expected a positive number of metres"
            )));
        }
        let j = batch::rows(py, "joints", joints, 6)?;
        let (n, single) = (j.n, j.single);
        let home = self.model.home();
        let hq = home.rotation.into_inner();
        let (gp, gq) = match guess {
            None => (
                Rows {
                    values: home
                        .position_m
                        .iter()
                        .copied()
                        .cycle()
                        .take(3 * n)
                        .collect(),
                    n,
                    width: 3,
                    single,
                },
                Rows {
                    values: [hq.w, hq.i, hq.j, hq.k]
                        .iter()
                        .copied()
                        .cycle()
                        .take(4 * n)
                        .collect(),
                    n,
                    width: 4,
                    single,
                },
            ),
            Some(g) => {
                let (gp, gq): (Bound<'py, PyAny>, Bound<'py, PyAny>) =
                    g.extract().map_err(|_| {
                        PyValueError::new_err(
                            "guess: expected a (position, quaternion) pair of arrays",
                        )
                    })?;
                (
                    batch::rows(py, "guess[0] (position)", &gp, 3)?,
                    batch::rows(py, "guess[1] (quaternion)", &gq, 4)?,
                )
            }
        };
        batch::same_n(&[
            ("joints", &j),
            ("guess position", &gp),
            ("guess quaternion", &gq),
        ])?;
        let options = FkOptions {
            tolerance_m,
            max_iterations,
        };
        let model = &self.model;
        let done = batch::run(py, model, &self.scratch, n, 7, |data, i, out| {
            let row = j.row(i);
            finite("joints", row)?;
            let start = pose(gp.row(i), gq.row(i))?;
            let q = TaskVector::from_row_slice(row);
            let sol = forward(model, data, &q, &start, &options).map_err(fk_error)?;
            let r = sol.pose.rotation.into_inner();
            // q and −q are one rotation: the one with w ≥ 0, and no −0.0
            let s = if r.w < 0.0 { -1.0 } else { 1.0 };
            let p = sol.pose.position_m;
            out.copy_from_slice(&[
                p.x + 0.0,
                p.y + 0.0,
                p.z + 0.0,
                s * r.w + 0.0,
                s * r.i + 0.0,
                s * r.j + 0.0,
                s * r.k + 0.0,
            ]);
            Ok(())
        });
        let position = done.array(py, 0, 3, single, &[]).into_any();
        let quaternion = done.array(py, 3, 7, single, &[]).into_any();
        finish(py, &done, nan, single, vec![position, quaternion])
    }

    /// Forward dynamics: the platform's linear [m/s²] (N, 3) and angular
    /// [rad/s²] (N, 3) acceleration in {B} under actuator `forces` [N] (N, 6)
    /// at the state (pose, `velocity` [m/s], `angular_velocity` [rad/s]),
    /// with an optional external force [N] and moment [N·m] on the platform
    /// (in {B}, about the {P} origin) and the joints' friction unless
    /// `friction=False`. A pose with a joint outside its range is an
    /// `InputError`.
    #[pyo3(signature = (position, quaternion, velocity, angular_velocity, forces, *, friction = true, external_force = None, external_moment = None, errors = "raise"))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        quaternion: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
        angular_velocity: &Bound<'py, PyAny>,
        forces: &Bound<'py, PyAny>,
        friction: bool,
        external_force: Option<&Bound<'py, PyAny>>,
        external_moment: Option<&Bound<'py, PyAny>>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let nan = nan_mode(errors)?;
        let ([p, q, v, w, f], n, single) = batch::all_rows(
            py,
            [
                ("position", position, 3),
                ("quaternion", quaternion, 4),
                ("velocity", velocity, 3),
                ("angular_velocity", angular_velocity, 3),
                ("forces", forces, 6),
            ],
        )?;
        let (ef, em) = wrench_rows(py, external_force, external_moment, &p)?;
        let mode = friction_mode(friction);
        let model = &self.model;
        let done = batch::run(py, model, &self.scratch, n, 6, |data, i, out| {
            let pose = pose(p.row(i), q.row(i))?;
            for (name, r) in [
                ("velocity", v.row(i)),
                ("angular_velocity", w.row(i)),
                ("external_force", ef.row(i)),
                ("external_moment", em.row(i)),
                ("forces", f.row(i)),
            ] {
                finite(name, r)?;
            }
            in_range(model, data, &pose)?;
            let twist = task(v.row(i), w.row(i));
            let wrench = task(ef.row(i), em.row(i));
            let forces = TaskVector::from_row_slice(f.row(i));
            let acc = dynamics::forward(model, data, &pose, &twist, &forces, &wrench, mode)
                .map_err(dynamics_error)?;
            out.copy_from_slice(acc.as_slice());
            Ok(())
        });
        let linear = done.array(py, 0, 3, single, &[]).into_any();
        let angular = done.array(py, 3, 6, single, &[]).into_any();
        finish(py, &done, nan, single, vec![linear, angular])
    }

    /// Inverse dynamics: the actuator forces [N] (N, 6) that give the
    /// platform the linear [m/s²] and angular [rad/s²] accelerations (in
    /// {B}) at the state, with the optional external wrench and friction as
    /// in `forward_dynamics`.
    #[pyo3(signature = (position, quaternion, velocity, angular_velocity, linear_acceleration, angular_acceleration, *, friction = true, external_force = None, external_moment = None, errors = "raise"))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        quaternion: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
        angular_velocity: &Bound<'py, PyAny>,
        linear_acceleration: &Bound<'py, PyAny>,
        angular_acceleration: &Bound<'py, PyAny>,
        friction: bool,
        external_force: Option<&Bound<'py, PyAny>>,
        external_moment: Option<&Bound<'py, PyAny>>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let nan = nan_mode(errors)?;
        let ([p, q, v, w, a, al], n, single) = batch::all_rows(
            py,
            [
                ("position", position, 3),
                ("quaternion", quaternion, 4),
                ("velocity", velocity, 3),
                ("angular_velocity", angular_velocity, 3),
                ("linear_acceleration", linear_acceleration, 3),
                ("angular_acceleration", angular_acceleration, 3),
            ],
        )?;
        let (ef, em) = wrench_rows(py, external_force, external_moment, &p)?;
        let mode = friction_mode(friction);
        let model = &self.model;
        let done = batch::run(py, model, &self.scratch, n, 6, |data, i, out| {
            let pose = pose(p.row(i), q.row(i))?;
            for (name, r) in [
                ("velocity", v.row(i)),
                ("angular_velocity", w.row(i)),
                ("linear_acceleration", a.row(i)),
                ("angular_acceleration", al.row(i)),
                ("external_force", ef.row(i)),
                ("external_moment", em.row(i)),
            ] {
                finite(name, r)?;
            }
            in_range(model, data, &pose)?;
            let twist = task(v.row(i), w.row(i));
            let accel = task(a.row(i), al.row(i));
            let wrench = task(ef.row(i), em.row(i));
            let f = dynamics::inverse(model, data, &pose, &twist, &accel, &wrench, mode)
                .map_err(dynamics_error)?;
            out.copy_from_slice(f.as_slice());
            Ok(())
        });
        let forces = done.array(py, 0, 6, single, &[]).into_any();
        finish(py, &done, nan, single, vec![forces])
    }

    /// The regressor Y (N, 6, P) of the dynamics in linear form at each
    /// state: `Y @ parameters` is `M·ẍ + h + Jᵀ·f(q̇)`, the generalized force
    /// on the platform [N, N·m] (friction columns included); its columns are
    /// named by `parameter_names`.
    #[pyo3(signature = (position, quaternion, velocity, angular_velocity, linear_acceleration, angular_acceleration, *, errors = "raise"))]
    #[allow(clippy::too_many_arguments)]
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        position: &Bound<'py, PyAny>,
        quaternion: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
        angular_velocity: &Bound<'py, PyAny>,
        linear_acceleration: &Bound<'py, PyAny>,
        angular_acceleration: &Bound<'py, PyAny>,
        errors: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let nan = nan_mode(errors)?;
        let ([p, q, v, w, a, al], n, single) = batch::all_rows(
            py,
            [
                ("position", position, 3),
                ("quaternion", quaternion, 4),
                ("velocity", velocity, 3),
                ("angular_velocity", angular_velocity, 3),
                ("linear_acceleration", linear_acceleration, 3),
                ("angular_acceleration", angular_acceleration, 3),
            ],
        )?;
        let cols = self.model.layout().len();
        let model = &self.model;
        let done = batch::run(py, model, &self.scratch, n, 6 * cols, |data, i, out| {
            let pose = pose(p.row(i), q.row(i))?;
            for (name, r) in [
                ("velocity", v.row(i)),
                ("angular_velocity", w.row(i)),
                ("linear_acceleration", a.row(i)),
                ("angular_acceleration", al.row(i)),
            ] {
                finite(name, r)?;
            }
            inverse_position(model, data, &pose).map_err(ik_error)?;
            let y = dynamics::regressor::regressor(
                model,
                data,
                &task(v.row(i), w.row(i)),
                &task(a.row(i), al.row(i)),
            );
            for r in 0..6 {
                for c in 0..cols {
                    out[cols * r + c] = y[(r, c)];
                }
            }
            Ok(())
        });
        let y = done.array(py, 0, 6 * cols, single, &[6, cols]).into_any();
        finish(py, &done, nan, single, vec![y])
    }
}
