//! Plane slices of the constant-orientation workspace for pictures: on a
//! grid of positions in a plane of {B}, whether each is feasible (and if not
//! the limit it breaks), the Jacobian's scaled inverse condition, and the
//! sign of its determinant — where the sign differs between neighbours, the
//! parallel singularity's locus runs, inside or outside the workspace.

use nalgebra::{UnitQuaternion, Vector3};

use super::singularity::inverse_condition;
use super::{home_sign, limit_at, Limit};
use crate::data::Data;
use crate::kinematics::inverse_position;
use crate::model::Model;
use crate::pose::Pose;

/// One position of a slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The limit it breaks, `None` when feasible.
    pub limit: Option<Limit>,
    /// The scaled Jacobian's smallest over largest singular value [-]
    /// where every leg reaches (NaN elsewhere).
    pub inverse_condition: f64,
    /// The sign of the Jacobian's determinant relative to home's (+1 home's
    /// side, −1 the other, 0 where a leg does not reach).
    pub side: i8,
}

/// A slice: the plane of axes `axes` (0 x, 1 y, 2 z of {B}) through
/// `through`, over `u_range` × `v_range` [m] in `n × n` cells, row by row
/// along u.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// The two axes of the plane.
    pub axes: (usize, usize),
    /// A point of the plane [m].
    pub through: Vector3<f64>,
    /// The first axis's range [m].
    pub u_range: (f64, f64),
    /// The second axis's range [m].
    pub v_range: (f64, f64),
    /// Cells per side.
    pub n: usize,
    /// `n²` cells, index `row·n + column` with the row along v.
    pub cells: Vec<Cell>,
}

impl Slice {
    /// The position of cell (`column`, `row`)'s centre [m].
    pub fn position(&self, column: usize, row: usize) -> Vector3<f64> {
        let mut p = self.through;
        let du = (self.u_range.1 - self.u_range.0) / self.n as f64;
        let dv = (self.v_range.1 - self.v_range.0) / self.n as f64;
        p[self.axes.0] = self.u_range.0 + (column as f64 + 0.5) * du;
        p[self.axes.1] = self.v_range.0 + (row as f64 + 0.5) * dv;
        p
    }
}

/// The slice of the plane of `axes` through `through` at `rotation`.
pub fn slice(
    model: &Model,
    data: &mut Data,
    rotation: &UnitQuaternion<f64>,
    axes: (usize, usize),
    through: Vector3<f64>,
    (u_range, v_range): ((f64, f64), (f64, f64)),
    n: usize,
) -> Slice {
    let sign = home_sign(model, data);
    let mut s = Slice {
        axes,
        through,
        u_range,
        v_range,
        n,
        cells: Vec::with_capacity(n * n),
    };
    let length = model.characteristic_length_m();
    for row in 0..n {
        for column in 0..n {
            let pose = Pose {
                position_m: s.position(column, row),
                rotation: *rotation,
            };
            let limit = limit_at(model, data, &pose, sign);
            let cell = match inverse_position(model, data, &pose) {
                Ok(_) => Cell {
                    limit,
                    inverse_condition: inverse_condition(data, length),
                    side: if data.jacobian.determinant() * sign > 0.0 {
                        1
                    } else {
                        -1
                    },
                },
                Err(_) => Cell {
                    limit,
                    inverse_condition: f64::NAN,
                    side: 0,
                },
            };
            s.cells.push(cell);
        }
    }
    s
}
