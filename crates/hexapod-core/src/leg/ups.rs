//! The UPS leg: universal joint at the base point `b`, actuated prismatic
//! joint, spherical joint at the platform joint `a`.
//!
//! With `L = a − b`, `l = |L|` and `u = L/l`, the actuator coordinate is the
//! leg length `q = l` and its gradient is `∂l/∂a = u`. The lower body (mass
//! `m₁`, centre of mass `c₁` from `b`, transverse inertia `I₁`) turns about
//! `b`; the upper body (`m₂`, centre of mass `c₂` from `a` back along the leg,
//! `I₂`) slides in it; the rotor adds the reflected mass `m_r` along the leg.
//! Neither body has inertia about the leg axis, so only the transverse angular
//! velocity `u × u̇` matters and the leg's spin drops out. Numbered equations:
//!
//! ```text
//! (1) l̇ = u·ȧ,   u̇ = (ȧ − u l̇)/l
//! (2) l̈ = u·ä + (|ȧ|² − l̇²)/l,   ü = (ä − u l̈ − 2 u̇ l̇)/l
//! (3) P⊥ = E − u uᵀ  (projection across the leg)
//! (4) T = ½ α l̇² + ½ β |P⊥ȧ|²,   α = m₂ + m_r,   β(l) = m₂ − 2 m₂c₂/l + (J₁ + J₂)/l²
//!     with J₁ = m₁c₁² + I₁ (lower body about b), J₂ = m₂c₂² + I₂ (upper body about a)
//! (5) V = −g·[(m₁ + m₂) b + γ(l) L],   γ(l) = m₂ + (m₁c₁ − m₂c₂)/l
//! ```

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::{across, LegData, LegError, MAX_LEG_PARAMETERS};

/// Number of inertial parameters of a UPS leg.
pub const PARAMETERS: usize = 6;

/// Names of the six inertial parameters of a UPS leg, in regressor order.
pub const PARAMETER_NAMES: [&str; PARAMETERS] = [
    "upper_mass_kg",
    "upper_first_moment_kg_m",
    "upper_inertia_about_platform_joint_kg_m2",
    "lower_inertia_about_base_joint_kg_m2",
    "lower_first_moment_kg_m",
    "rotor_reflected_mass_kg",
];

/// A UPS leg: two slender bodies that turn with the leg, sliding in each other.
#[derive(Debug, Clone, PartialEq)]
pub struct UpsLeg {
    /// Base joint centre in {B} [m] (`bi_b`).
    pub base_joint_b_m: Vector3<f64>,
    /// The cylinder that turns about the base joint; its centre of mass is
    /// `com_from_joint_m` from the base joint along the leg.
    pub lower: LegBody,
    /// The rod that ends in the platform joint; its centre of mass is
    /// `com_from_joint_m` from the platform joint back along the leg.
    pub upper: LegBody,
    /// The drive's moving inertia seen along the leg [kg] (a rotor's `J·(2π/lead)²`).
    pub reflected_mass_kg: f64,
    parameters: [f64; PARAMETERS],
}

/// A slender leg body. It has no inertia about the leg axis, so the leg's spin
/// about its own axis (which the universal joint leaves to the kinematics)
/// carries no energy and drops out of the dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegBody {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Distance of the centre of mass from the body's joint along the leg [m].
    pub com_from_joint_m: f64,
    /// Moment of inertia about a transverse axis through the centre of mass [kg·m²].
    pub transverse_inertia_kg_m2: f64,
}

/// What the workspace analysis asks of a UPS leg (`analysis/volume.rs`).
impl UpsLeg {
    /// The box of platform-joint positions the leg could reach with its
    /// length at most `max_m`, moved by `-arm_b` (the platform origin's box).
    pub fn reach_box(&self, max_m: f64, arm_b: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let c = self.base_joint_b_m - arm_b;
        (c.add_scalar(-max_m), c.add_scalar(max_m))
    }

    /// The length that puts the platform joint at `joint_b_m` (always one).
    pub fn coordinate_at(&self, joint_b_m: &Vector3<f64>) -> Option<f64> {
        Some((joint_b_m - self.base_joint_b_m).norm())
    }

    /// Where, along the line `origin + arm + t·e_axis` of platform-joint
    /// positions, the length reaches `range_m`'s ends (the stroke is a
    /// shell, `|L|² = r²`) and the leg the edges of `cones` — each a half
    /// angle (if any) about a unit axis at a joint (`n·L ≥ cos θ·|L|`):
    /// the values of `t`, pushed to `out`.
    pub fn line_crossings(
        &self,
        range_m: [f64; 2],
        origin: &Vector3<f64>,
        arm_b: &Vector3<f64>,
        axis: usize,
        cones: &[(Option<f64>, Vector3<f64>); 2],
        out: &mut Vec<f64>,
    ) {
        let k = axis;
        let l0 = origin + arm_b - self.base_joint_b_m;
        let (le, l2) = (l0[k], l0.norm_squared());
        for r in range_m {
            let h = le * le - (l2 - r * r);
            if h >= 0.0 {
                out.push(-le - h.sqrt());
                out.push(-le + h.sqrt());
            }
        }
        for (cone, n) in cones {
            let Some(theta) = cone else { continue };
            let c2 = theta.cos().powi(2);
            let nl = n.dot(&l0);
            crate::math::quadratic_roots(
                n[k] * n[k] - c2,
                2.0 * (nl * n[k] - c2 * le),
                nl * nl - c2 * l2,
                out,
            );
        }
    }
}

impl UpsLeg {
    /// A UPS leg; its six inertial parameters θ = [m₂, m₂c₂, m₂c₂² + I₂,
    /// m₁c₁² + I₁, m₁c₁, m_r] are derived here once.
    pub fn new(
        base_joint_b_m: Vector3<f64>,
        lower: LegBody,
        upper: LegBody,
        reflected_mass_kg: f64,
    ) -> Self {
        let (lo, up) = (&lower, &upper);
        let parameters = [
            up.mass_kg,
            up.mass_kg * up.com_from_joint_m,
            up.mass_kg * up.com_from_joint_m.powi(2) + up.transverse_inertia_kg_m2,
            lo.mass_kg * lo.com_from_joint_m.powi(2) + lo.transverse_inertia_kg_m2,
            lo.mass_kg * lo.com_from_joint_m,
            reflected_mass_kg,
        ];
        Self {
            base_joint_b_m,
            lower,
            upper,
            reflected_mass_kg,
            parameters,
        }
    }

    /// The six inertial parameters, in the order of [`PARAMETER_NAMES`].
    #[inline]
    pub fn parameters(&self) -> &[f64] {
        &self.parameters
    }

    /// The same leg with every mass and inertia (the drive's included) scaled by `s` [-].
    pub fn with_inertia_scaled(&self, s: f64) -> Self {
        let scale = |b: &LegBody| LegBody {
            mass_kg: b.mass_kg * s,
            transverse_inertia_kg_m2: b.transverse_inertia_kg_m2 * s,
            ..*b
        };
        Self::new(
            self.base_joint_b_m,
            scale(&self.lower),
            scale(&self.upper),
            self.reflected_mass_kg * s,
        )
    }
}

/// The coefficients of eqs. (4)–(6) at leg length `l`.
struct Coefficients {
    alpha: f64,
    beta: f64,
    beta_prime: f64,
    gamma: f64,
    gamma_prime: f64,
}

impl Coefficients {
    /// The coefficients for the leg state `ld` (its `1/l` from the position kinematics).
    #[inline]
    fn new(ups: &UpsLeg, ld: &LegData) -> Self {
        let [m2, h2, j2, j1, h1, mr] = ups.parameters;
        let inv = ld.inverse_link_length_1_m;
        let inv2 = inv * inv;
        Self {
            alpha: m2 + mr,
            beta: m2 - 2.0 * h2 * inv + (j1 + j2) * inv2,
            beta_prime: 2.0 * h2 * inv2 - 2.0 * (j1 + j2) * inv2 * inv,
            gamma: m2 + (h1 - h2) * inv,
            gamma_prime: -(h1 - h2) * inv2,
        }
    }
}

/// Leg vector, length, unit vector and gradient from the platform joint; a
/// leg whose joints coincide has no direction.
#[inline]
pub fn position(ups: &UpsLeg, ld: &mut LegData) -> Result<f64, LegError> {
    ld.link_b_m = ld.joint_b_m - ups.base_joint_b_m;
    ld.link_length_m = ld.link_b_m.norm();
    if ld.link_length_m <= f64::MIN_POSITIVE.sqrt() {
        return Err(LegError::Degenerate {
            length_m: ld.link_length_m,
        });
    }
    ld.inverse_link_length_1_m = 1.0 / ld.link_length_m;
    ld.axis_b = ld.link_b_m * ld.inverse_link_length_1_m;
    ld.gradient_b = ld.axis_b;
    ld.transmission = 1.0;
    Ok(ld.link_length_m)
}

/// Leg rate and the rate of the unit vector, eq. (1).
#[inline]
pub fn velocity(ld: &mut LegData) -> f64 {
    let u = ld.axis_b;
    let ad = ld.joint_velocity_b_m_s;
    let ld_rate = u.dot(&ad);
    ld.axis_rate_b = (ad - u * ld_rate) * ld.inverse_link_length_1_m;
    ld.gradient_rate_b = ld.axis_rate_b;
    ld_rate
}

/// Leg acceleration and the second derivative of the unit vector, eq. (2).
#[inline]
pub fn acceleration(ld: &mut LegData, qd: f64) -> f64 {
    let (u, inv) = (ld.axis_b, ld.inverse_link_length_1_m);
    let ad = ld.joint_velocity_b_m_s;
    let add = ld.joint_acceleration_b_m_s2;
    let qdd = u.dot(&add) + (ad.norm_squared() - qd * qd) * inv;
    ld.axis_acceleration_b = (add - u * qdd - ld.axis_rate_b * (2.0 * qd)) * inv;
    qdd
}

/// Joint force by Newton-Euler on each body, projected through its Jacobian.
///
/// Each body's centre-of-mass velocity is a linear map of `ȧ` (lower:
/// `(c₁/l) P⊥`; upper: `u uᵀ + ((l − c₂)/l) P⊥`; eq. (1)), and so is its
/// transverse angular velocity (`u × ȧ / l`); the transposed maps take the
/// body's Newton force and Euler torque to the platform joint (virtual work).
pub fn joint_force_newton_euler(
    ups: &UpsLeg,
    ld: &LegData,
    qd: f64,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    let (u, l, inv) = (ld.axis_b, ld.link_length_m, ld.inverse_link_length_1_m);
    let (ud, udd) = (ld.axis_rate_b, ld.axis_acceleration_b);
    let lower = &ups.lower;
    let upper = &ups.upper;

    // lower body: centre of mass b + c₁u, rate of angular momentum I₁ u × ü
    let c1 = lower.com_from_joint_m;
    let newton1 = (udd * c1 - gravity) * lower.mass_kg;
    let euler1 = u.cross(&udd) * lower.transverse_inertia_kg_m2;
    let f1 = across(&u, &newton1) * (c1 * inv) + euler1.cross(&u) * inv;

    // upper body: centre of mass b + (l − c₂)u
    let c2 = upper.com_from_joint_m;
    let acc2 = u * qdd + ud * (2.0 * qd) + udd * (l - c2);
    let newton2 = (acc2 - gravity) * upper.mass_kg;
    let euler2 = u.cross(&udd) * upper.transverse_inertia_kg_m2;
    let f2 = u * u.dot(&newton2) + across(&u, &newton2) * ((l - c2) * inv) + euler2.cross(&u) * inv;

    // rotor: reflected mass along the leg
    let fr = u * (ups.reflected_mass_kg * qdd);
    f1 + f2 + fr
}

/// Joint force from the Lagrangian (4)–(5) in the Cartesian coordinates `a`:
/// `f = d/dt ∂T/∂ȧ − ∂T/∂a + ∂V/∂a`, differentiated by hand:
///
/// ```text
/// (6) f = (α − β) l̈ u + β ä + β' l̇ ȧ − ½ β' (l̇² + |ȧ|²) u − γ g − γ' (g·L) u
///     β' = 2 m₂c₂/l² − 2 (J₁ + J₂)/l³,   γ' = −(m₁c₁ − m₂c₂)/l²
/// ```
pub fn joint_force_lagrange(
    ups: &UpsLeg,
    ld: &LegData,
    qd: f64,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    let u = ld.axis_b;
    let (ad, add) = (ld.joint_velocity_b_m_s, ld.joint_acceleration_b_m_s2);
    // coefficients of eqs. (4)–(6)
    let Coefficients {
        alpha,
        beta,
        beta_prime,
        gamma,
        gamma_prime,
    } = Coefficients::new(ups, ld);

    // eq. (6)
    u * ((alpha - beta) * qdd
        - 0.5 * beta_prime * (qd * qd + ad.norm_squared())
        - gamma_prime * gravity.dot(&ld.link_b_m))
        + add * beta
        + ad * (beta_prime * qd)
        - gravity * gamma
}

/// Joint force in linear form `f = Y θ`, θ = [m₂, m₂c₂, J₂, J₁, m₁c₁, m_r].
///
/// From the Newton-Euler form with the parameters collected:
/// `f = m₂(ä − g) − m₂c₂ (ü + P⊥(ä − g)/l) + (J₁ + J₂) P⊥ü/l − m₁c₁ P⊥g/l + m_r l̈ u`.
/// `J₁` and `J₂` have the same column: only their sum can be identified.
#[inline]
pub fn joint_regressor(
    ld: &LegData,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> SMatrix<f64, 3, MAX_LEG_PARAMETERS> {
    let (u, inv) = (ld.axis_b, ld.inverse_link_length_1_m);
    let udd = ld.axis_acceleration_b;
    let rel = ld.joint_acceleration_b_m_s2 - gravity;
    let turn = across(&u, &udd) * inv;
    let mut y = SMatrix::<f64, 3, MAX_LEG_PARAMETERS>::zeros();
    y.set_column(0, &rel);
    y.set_column(1, &-(udd + across(&u, &rel) * inv));
    y.set_column(2, &turn);
    y.set_column(3, &turn);
    y.set_column(4, &(-across(&u, gravity) * inv));
    y.set_column(5, &(u * qdd));
    y
}

/// The force of gravity on the leg's bodies as seen at the platform joint,
/// `∂V/∂a = −γ g − γ' (g·L) u` [N], eq. (6) at rest.
pub fn gravity_force(ups: &UpsLeg, ld: &LegData, gravity: &Vector3<f64>) -> Vector3<f64> {
    let Coefficients {
        gamma, gamma_prime, ..
    } = Coefficients::new(ups, ld);
    -(gravity * gamma) - ld.axis_b * (gamma_prime * gravity.dot(&ld.link_b_m))
}

/// The Christoffel form `Γ(ȧ, v)` of the leg's inertia [N]: symmetric in
/// `ȧ` and `v`, `C_l(a, ȧ)·v` for the Christoffel matrix `C_l` (so that
/// `Ṁ_l − 2C_l` is skew), and `Γ(ȧ, ȧ)` the velocity terms of eq. (6). With
/// `M_l = β E + (α − β) u uᵀ` and `β = β(l)`, `∂l/∂a = u`, `∂u/∂a = P⊥/l`:
///
/// ```text
/// (9) Γ(ȧ, v) = (α − β) u (u̇·v) − ½ β' l̇ (u·v) u + ½ β' (l̇ v + (u·v) ȧ − (v·ȧ) u)
/// ```
pub fn christoffel(ups: &UpsLeg, ld: &LegData, qd: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (u, ud, ad) = (ld.axis_b, ld.axis_rate_b, ld.joint_velocity_b_m_s);
    let Coefficients {
        alpha,
        beta,
        beta_prime,
        ..
    } = Coefficients::new(ups, ld);
    let uv = u.dot(v);
    u * ((alpha - beta) * ud.dot(v) - 0.5 * beta_prime * (qd * uv + v.dot(&ad)))
        + (v * qd + ad * uv) * (0.5 * beta_prime)
}

/// Effective inertia `α u uᵀ + β P⊥` [kg], eq. (4).
#[inline]
pub fn effective_inertia(ups: &UpsLeg, ld: &LegData) -> Matrix3<f64> {
    let u = ld.axis_b;
    let Coefficients { alpha, beta, .. } = Coefficients::new(ups, ld);
    let uut = u * u.transpose();
    uut * alpha + (Matrix3::identity() - uut) * beta
}

/// Kinetic energy [J], eq. (4).
pub fn kinetic_energy(ups: &UpsLeg, ld: &LegData, qd: f64) -> f64 {
    let u = ld.axis_b;
    let Coefficients { alpha, beta, .. } = Coefficients::new(ups, ld);
    0.5 * alpha * qd * qd + 0.5 * beta * across(&u, &ld.joint_velocity_b_m_s).norm_squared()
}

/// Potential energy [J], eq. (5) written per body.
pub fn potential_energy(ups: &UpsLeg, ld: &LegData, gravity: &Vector3<f64>) -> f64 {
    let (b, u, l) = (ups.base_joint_b_m, ld.axis_b, ld.link_length_m);
    let com1 = b + u * ups.lower.com_from_joint_m;
    let com2 = b + u * (l - ups.upper.com_from_joint_m);
    -gravity.dot(&(com1 * ups.lower.mass_kg + com2 * ups.upper.mass_kg))
}

/// The leg's Lagrangian in momentum form, eqs. (4)–(6) regrouped:
/// `f = d/dt(∂T/∂ȧ) + (∂V/∂a − ∂T/∂a)` with
///
/// ```text
/// (7) ∂T/∂ȧ = M_l ȧ = β ȧ + (α − β) l̇ u
/// (8) ∂V/∂a − ∂T/∂a = −(α − β) l̇ u̇ + ½ β' (l̇² − |ȧ|²) u − γ g − γ' (g·L) u
/// ```
///
/// Returns `(momentum, rest)` [N·s, N]; needs position and velocity kinematics only.
pub fn momentum_terms(
    ups: &UpsLeg,
    ld: &LegData,
    qd: f64,
    gravity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let u = ld.axis_b;
    let ad = ld.joint_velocity_b_m_s;
    let Coefficients {
        alpha,
        beta,
        beta_prime,
        gamma,
        gamma_prime,
    } = Coefficients::new(ups, ld);
    let momentum = ad * beta + u * ((alpha - beta) * qd);
    let rest = ld.axis_rate_b * (-(alpha - beta) * qd)
        + u * (0.5 * beta_prime * (qd * qd - ad.norm_squared())
            - gamma_prime * gravity.dot(&ld.link_b_m))
        - gravity * gamma;
    (momentum, rest)
}
