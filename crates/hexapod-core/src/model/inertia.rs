//! Inertial parameters of a rigid body and the checks that make them physical.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Mass properties of a rigid body in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInertia {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Centre of mass in the body frame [m].
    pub com_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes [kg·m²].
    pub inertia_com_kg_m2: Matrix3<f64>,
}

/// Number of inertial parameters of a rigid body.
pub const RIGID_BODY_PARAMETERS: usize = 10;

impl RigidInertia {
    /// First moment of mass `m·c` [kg·m].
    pub fn first_moment_kg_m(&self) -> Vector3<f64> {
        self.com_m * self.mass_kg
    }

    /// Inertia tensor about the body-frame origin [kg·m²] (parallel-axis theorem).
    pub fn inertia_origin_kg_m2(&self) -> Matrix3<f64> {
        let c = self.com_m;
        self.inertia_com_kg_m2
            + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass_kg
    }

    /// The ten parameters `[m, m·cx, m·cy, m·cz, Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`,
    /// inertia about the body-frame origin; the order used by the regressor.
    pub fn parameters(&self) -> [f64; RIGID_BODY_PARAMETERS] {
        let h = self.first_moment_kg_m();
        let i = self.inertia_origin_kg_m2();
        [
            self.mass_kg,
            h.x,
            h.y,
            h.z,
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 2)],
        ]
    }
}

/// Why an inertia tensor is not that of a physical body.
#[derive(Debug, Clone, PartialEq)]
pub enum InertiaDefect {
    /// A principal moment is not positive [kg·m²].
    NotPositiveDefinite {
        /// The principal moments, ascending.
        principal_kg_m2: [f64; 3],
    },
    /// One principal moment exceeds the sum of the other two.
    TriangleInequality {
        /// The principal moments, ascending.
        principal_kg_m2: [f64; 3],
    },
}

/// Check that a symmetric inertia tensor is positive definite and that its
/// principal moments obey the triangle inequality `I₁ ≤ I₂ + I₃` (any mass
/// distribution does: each moment is a sum of two second moments).
pub fn check_physical(inertia_kg_m2: &Matrix3<f64>) -> Result<(), InertiaDefect> {
    let eig = SymmetricEigen::new(*inertia_kg_m2);
    let mut p = [eig.eigenvalues[0], eig.eigenvalues[1], eig.eigenvalues[2]];
    p.sort_by(f64::total_cmp);
    if p[0] <= 0.0 {
        return Err(InertiaDefect::NotPositiveDefinite { principal_kg_m2: p });
    }
    // relative slack for the round-off of the eigen-decomposition of a thin rod
    if p[2] > (p[0] + p[1]) * (1.0 + 1e-12) {
        return Err(InertiaDefect::TriangleInequality { principal_kg_m2: p });
    }
    Ok(())
}
