//! The PUS leg: an actuated slider on a fixed straight rail, a universal joint
//! on the slider, a link of constant length `l`, a spherical joint at the
//! platform joint `x` (the HexaSlide of Kim, Kim & Ryu; the Hexaglide of
//! Honegger, Codourey & Burdet).
//!
//! The rail starts at `A₀` with unit direction `a`; the slider joint is
//! `A = A₀ + q a`. With `d = x − A₀` the constraint `|d − q a| = l` (Kim et
//! al., eqs. 4–6) gives, on the branch `s = ±1` the model sets,
//!
//! ```text
//! (1) q = a·d + s √k,   k = (a·d)² − d·d + l²           (Kim et al., eq. 7; no real root if k < 0)
//! (2) w = d − q a = l u,   c = u·a = −s √k / l           (link vector; transmission)
//! (3) g = ∂q/∂x = u / c,   q̇ = g·ẋ,   u̇ = (ẋ − q̇ a)/l,   ġ = u̇/c − u (a·u̇)/c²
//! (4) q̈ = (u·ẍ + l |u̇|²)/c,   ü = (ẍ − q̈ a)/l          (from w·ẇ = 0 differentiated)
//! ```
//!
//! `c → 0` is the serial singularity (the link perpendicular to its rail),
//! where `g` is unbounded; the model sets a margin. The bodies are the slider
//! (mass `m_s`, moving along the rail in gravity), the drive's reflected mass
//! `m_r` (acting on `q`, without gravity: a rotor's `J·(2π/lead)²`, none for a
//! linear motor), and the link (mass `m_l`, centre of mass at `c_l` from the
//! slider joint along the link, inertia `I_c` about the centre across the
//! link, none about its axis, so its spin drops out). With `β = m_l c_l` and
//! `J = m_l c_l² + I_c` (the link about the slider joint):
//!
//! ```text
//! (5) T = ½ (m_s + m_r + m_l) q̇² + β q̇ (a·u̇) + ½ J |u̇|²
//!       = ½ A₁ q̇² + B₁ q̇ (a·ẋ) + ½ C₁ |ẋ|²,
//!     A₁ = m_s + m_r + m_l − 2β/l + J/l²,   B₁ = β/l − J/l²,   C₁ = J/l²
//! (6) V = −γ·[(m_s + m_l) A + β u]                        (γ gravity)
//! ```

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::{LegData, LegError, MAX_LEG_PARAMETERS};

/// Number of inertial parameters of a PUS leg.
pub const PARAMETERS: usize = 5;

/// Names of the five inertial parameters of a PUS leg, in regressor order.
/// The slider's and the link's mass have the same column (both ride the
/// slider joint along the rail): only their sum can be identified.
pub const PARAMETER_NAMES: [&str; PARAMETERS] = [
    "slider_mass_kg",
    "reflected_mass_kg",
    "link_mass_kg",
    "link_first_moment_kg_m",
    "link_inertia_about_slider_joint_kg_m2",
];

/// A straight rail: where the slider's coordinate `q` is measured from, and
/// which way it grows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rail {
    /// Start of the rail `A₀` in {B} [m], where `q = 0`.
    pub start_b_m: Vector3<f64>,
    /// Unit direction `a` of the rail in {B} [-].
    pub direction_b: Vector3<f64>,
    /// Length of the rail [m]: `q` may range over `[0, length]`.
    pub length_m: f64,
}

/// The constant-length link: a slender body, no inertia about its own axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkBody {
    /// Mass [kg].
    pub mass_kg: f64,
    /// Distance of the centre of mass from the slider joint along the link [m].
    pub com_from_slider_joint_m: f64,
    /// Moment of inertia about a transverse axis through the centre of mass [kg·m²].
    pub transverse_inertia_kg_m2: f64,
}

/// A PUS leg.
#[derive(Debug, Clone, PartialEq)]
pub struct PusLeg {
    /// The rail the slider runs on.
    pub rail: Rail,
    /// Length of the link between the slider joint and the platform joint [m].
    pub link_length_m: f64,
    /// Which root of (1): `+1` puts the slider ahead of the foot of the
    /// platform joint on the rail, `−1` behind it [-].
    pub branch: f64,
    /// Mass of the slider carriage [kg], moving along the rail in gravity.
    pub slider_mass_kg: f64,
    /// The link.
    pub link: LinkBody,
    /// The drive's moving inertia seen along the rail [kg] (no gravity).
    pub reflected_mass_kg: f64,
    /// Smallest allowed angle between the link and the plane perpendicular to
    /// the rail [rad]; closer is the serial singularity.
    pub singularity_margin_rad: f64,
    min_transmission: f64,
    inverse_link_length_1_m: f64,
    parameters: [f64; PARAMETERS],
}

/// What the workspace analysis asks of a PUS leg (`analysis/volume.rs`).
impl PusLeg {
    /// The box of platform-joint positions the leg could reach with its
    /// slider in `range_m` (the rail's part from 0), moved by `-arm_b`.
    pub fn reach_box(
        &self,
        range_m: [f64; 2],
        arm_b: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let a = self.rail.start_b_m + self.rail.direction_b * range_m[0].max(0.0);
        let b = self.rail.start_b_m + self.rail.direction_b * range_m[1];
        let l = self.link_length_m;
        (
            a.inf(&b).add_scalar(-l) - arm_b,
            a.sup(&b).add_scalar(l) - arm_b,
        )
    }

    /// The slider position that puts the platform joint at `joint_b_m` on
    /// the model's branch, or `None` where the link cannot reach it outside
    /// the serial margin.
    pub fn coordinate_at(&self, joint_b_m: &Vector3<f64>) -> Option<f64> {
        let d = joint_b_m - self.rail.start_b_m;
        let ad = self.rail.direction_b.dot(&d);
        let l = self.link_length_m;
        let k = ad * ad - d.norm_squared() + l * l;
        (k >= (l * self.singularity_margin_rad.sin()).powi(2)).then(|| ad + self.branch * k.sqrt())
    }

    /// Where, along the line `origin + arm + t·e_axis` of platform-joint
    /// positions, the link reaches its serial margin or its singularity
    /// (`k(t) = (a·d)² − d·d + l²` at the margin and at 0) and the slider
    /// `range_m`'s ends (`(q* − a·d)² = k(t)`): the values of `t`, pushed to
    /// `out`. (The passive cones of a PUS leg have no closed form here.)
    pub fn line_crossings(
        &self,
        range_m: [f64; 2],
        origin: &Vector3<f64>,
        arm_b: &Vector3<f64>,
        axis: usize,
        out: &mut Vec<f64>,
    ) {
        use crate::math::quadratic_roots as quadratic;
        let k = axis;
        // d(t) = x_i − A₀ = d0 + t·e
        let d0 = origin + arm_b - self.rail.start_b_m;
        let a = self.rail.direction_b;
        let l = self.link_length_m;
        // k(t) = (a·d)² − d·d + l² = ka t² + kb t + kc
        let (ad0, ae) = (a.dot(&d0), a[k]);
        let (ka, kb, kc) = (
            ae * ae - 1.0,
            2.0 * (ad0 * ae - d0[k]),
            ad0 * ad0 - d0.dot(&d0) + l * l,
        );
        let margin = (l * self.singularity_margin_rad.sin()).powi(2);
        quadratic(ka, kb, kc - margin, out);
        quadratic(ka, kb, kc, out);
        // q(t) = q* ⇔ (q* − a·d)² = k(t): (q* − ad0 − ae t)² − k(t) = 0
        for qs in range_m {
            let e = qs - ad0;
            quadratic(ae * ae - ka, -2.0 * e * ae - kb, e * e - kc, out);
        }
    }
}

impl PusLeg {
    /// A PUS leg; its inertial parameters θ = [m_s, m_r, m_l, m_l c_l,
    /// m_l c_l² + I_c] are derived here once.
    pub fn new(
        rail: Rail,
        link_length_m: f64,
        branch: f64,
        slider_mass_kg: f64,
        link: LinkBody,
        reflected_mass_kg: f64,
        singularity_margin_rad: f64,
    ) -> Self {
        let c = link.com_from_slider_joint_m;
        let parameters = [
            slider_mass_kg,
            reflected_mass_kg,
            link.mass_kg,
            link.mass_kg * c,
            link.mass_kg * c * c + link.transverse_inertia_kg_m2,
        ];
        Self {
            rail,
            link_length_m,
            branch,
            slider_mass_kg,
            link,
            reflected_mass_kg,
            singularity_margin_rad,
            min_transmission: singularity_margin_rad.sin(),
            inverse_link_length_1_m: 1.0 / link_length_m,
            parameters,
        }
    }

    /// The five inertial parameters, in the order of [`PARAMETER_NAMES`].
    #[inline]
    pub fn parameters(&self) -> &[f64] {
        &self.parameters
    }

    /// The same leg with every mass and inertia (the drive's included) scaled by `s` [-].
    pub fn with_inertia_scaled(&self, s: f64) -> Self {
        Self::new(
            self.rail,
            self.link_length_m,
            self.branch,
            self.slider_mass_kg * s,
            LinkBody {
                mass_kg: self.link.mass_kg * s,
                transverse_inertia_kg_m2: self.link.transverse_inertia_kg_m2 * s,
                ..self.link
            },
            self.reflected_mass_kg * s,
            self.singularity_margin_rad,
        )
    }
}

/// The coefficients of eq. (5).
struct Coefficients {
    a1: f64,
    b1: f64,
    c1: f64,
}

impl Coefficients {
    #[inline]
    fn new(pus: &PusLeg) -> Self {
        let [ms, mr, ml, beta, j] = pus.parameters;
        let inv = pus.inverse_link_length_1_m;
        Self {
            a1: ms + mr + ml - 2.0 * beta * inv + j * inv * inv,
            b1: (beta - j * inv) * inv,
            c1: j * inv * inv,
        }
    }
}

/// Slider position, link, transmission and gradient from the platform joint,
/// eqs. (1)–(3); fails where no slider position reaches the joint or the link
/// is within the margin of the serial singularity.
#[inline]
pub fn position(pus: &PusLeg, ld: &mut LegData) -> Result<f64, LegError> {
    let a = pus.rail.direction_b;
    let l = pus.link_length_m;
    let d = ld.joint_b_m - pus.rail.start_b_m;
    let ad = a.dot(&d);
    let k = ad * ad - d.norm_squared() + l * l;
    if k < 0.0 {
        return Err(LegError::Unreachable { discriminant_m2: k });
    }
    let root = k.sqrt();
    let q = ad + pus.branch * root;
    ld.link_b_m = d - a * q;
    ld.link_length_m = l;
    ld.inverse_link_length_1_m = pus.inverse_link_length_1_m;
    ld.axis_b = ld.link_b_m * pus.inverse_link_length_1_m;
    // eq. (2): c = u·a = −s√k/l, exact even where w has round-off
    let c = -pus.branch * root * pus.inverse_link_length_1_m;
    ld.transmission = c;
    if c.abs() < pus.min_transmission {
        return Err(LegError::SerialSingularity {
            angle_deg: c.abs().clamp(0.0, 1.0).asin().to_degrees(),
            margin_deg: pus.singularity_margin_rad.to_degrees(),
        });
    }
    ld.gradient_b = ld.axis_b / c;
    Ok(q)
}

/// Slider rate, link rate and gradient rate, eq. (3).
#[inline]
pub fn velocity(pus: &PusLeg, ld: &mut LegData) -> f64 {
    let a = pus.rail.direction_b;
    let xd = ld.joint_velocity_b_m_s;
    let qd = ld.gradient_b.dot(&xd);
    ld.axis_rate_b = (xd - a * qd) * pus.inverse_link_length_1_m;
    let inv_c = 1.0 / ld.transmission;
    ld.gradient_rate_b = (ld.axis_rate_b - ld.axis_b * (a.dot(&ld.axis_rate_b) * inv_c)) * inv_c;
    qd
}

/// Slider acceleration and the link's second derivative, eq. (4).
#[inline]
pub fn acceleration(pus: &PusLeg, ld: &mut LegData) -> f64 {
    let a = pus.rail.direction_b;
    let xdd = ld.joint_acceleration_b_m_s2;
    let l = pus.link_length_m;
    let qdd = (ld.axis_b.dot(&xdd) + l * ld.axis_rate_b.norm_squared()) / ld.transmission;
    ld.axis_acceleration_b = (xdd - a * qdd) * pus.inverse_link_length_1_m;
    qdd
}

/// Joint force by Newton-Euler on each body, projected through its Jacobian.
///
/// The slider moves with `ȧ_s = a gᵀ ẋ`; the link's centre of mass with
/// `J_c ẋ = ((c_l/l) E + (1 − c_l/l) a gᵀ) ẋ` and its transverse angular
/// velocity with `J_ω ẋ = (1/l)[u]×(E − a gᵀ) ẋ` (eq. 3). The transposed maps
/// take each body's Newton force and Euler torque `I_c u × ü` to the platform
/// joint (virtual work).
pub fn joint_force_newton_euler(
    pus: &PusLeg,
    ld: &LegData,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    let (a, u, g) = (pus.rail.direction_b, ld.axis_b, ld.gradient_b);
    let inv = pus.inverse_link_length_1_m;
    let udd = ld.axis_acceleration_b;

    // slider and drive: along the rail, through a gᵀ
    let slider = g * (pus.slider_mass_kg * (qdd - a.dot(gravity)) + pus.reflected_mass_kg * qdd);

    // link: Newton at the centre of mass A + c_l u, Euler about it
    let cl = pus.link.com_from_slider_joint_m;
    let newton = (a * qdd + udd * cl - gravity) * pus.link.mass_kg;
    let euler = u.cross(&udd) * pus.link.transverse_inertia_kg_m2;
    let moment = euler.cross(&u);
    let link = newton * (cl * inv)
        + g * (a.dot(&newton) * (1.0 - cl * inv))
        + (moment - g * a.dot(&moment)) * inv;
    slider + link
}

/// Joint force from the Lagrangian (5)–(6) in the coordinates `x`:
/// `f = d/dt ∂T/∂ẋ − ∂T/∂x + ∂V/∂x`, differentiated by hand. With `q̇ = g·ẋ`
/// and `g = ∇q`, the terms in `ġ` of the two first parts cancel
/// (`∂q̇/∂x = ∇²q ẋ = ġ`), which leaves
///
/// ```text
/// (7) f = (A₁ q̈ + B₁ a·ẍ) g + B₁ q̈ a + C₁ ẍ − (γ·a)(m_s + m_l − β/l) g − (β/l) γ
/// ```
pub fn joint_force_lagrange(
    pus: &PusLeg,
    ld: &LegData,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    let (a, g) = (pus.rail.direction_b, ld.gradient_b);
    let xdd = ld.joint_acceleration_b_m_s2;
    let Coefficients { a1, b1, c1 } = Coefficients::new(pus);
    let [ms, _, ml, beta, _] = pus.parameters;
    let inv = pus.inverse_link_length_1_m;
    // eq. (7)
    g * (a1 * qdd + b1 * a.dot(&xdd) - a.dot(gravity) * (ms + ml - beta * inv))
        + a * (b1 * qdd)
        + xdd * c1
        - gravity * (beta * inv)
}

/// Joint force in linear form `f = Y θ`, θ = [m_s, m_r, m_l, m_l c_l, J]: eq. (7)
/// with the parameters collected (`ā = a·ẍ`, `γ_a = γ·a`):
///
/// ```text
/// Y = [(q̈ − γ_a) g,  q̈ g,  (q̈ − γ_a) g,  ((γ_a + ā − 2q̈) g + q̈ a − γ)/l,  ((q̈ − ā) g − q̈ a + ẍ)/l²]
/// ```
#[inline]
pub fn joint_regressor(
    pus: &PusLeg,
    ld: &LegData,
    qdd: f64,
    gravity: &Vector3<f64>,
) -> SMatrix<f64, 3, MAX_LEG_PARAMETERS> {
    let (a, g) = (pus.rail.direction_b, ld.gradient_b);
    let xdd = ld.joint_acceleration_b_m_s2;
    let inv = pus.inverse_link_length_1_m;
    let (ga, aa) = (a.dot(gravity), a.dot(&xdd));
    let mut y = SMatrix::<f64, 3, MAX_LEG_PARAMETERS>::zeros();
    let rail_mass = g * (qdd - ga);
    y.set_column(0, &rail_mass);
    y.set_column(1, &(g * qdd));
    y.set_column(2, &rail_mass);
    y.set_column(3, &((g * (ga + aa - 2.0 * qdd) + a * qdd - gravity) * inv));
    y.set_column(4, &((g * (qdd - aa) - a * qdd + xdd) * (inv * inv)));
    y
}

/// The force of gravity on the leg's bodies as seen at the platform joint,
/// `∂V/∂x = −(γ·a)(m_s + m_l − β/l) g − (β/l) γ` [N], from eq. (6).
pub fn gravity_force(pus: &PusLeg, ld: &LegData, gravity: &Vector3<f64>) -> Vector3<f64> {
    let [ms, _, ml, beta, _] = pus.parameters;
    let inv = pus.inverse_link_length_1_m;
    ld.gradient_b * (-pus.rail.direction_b.dot(gravity) * (ms + ml - beta * inv))
        - gravity * (beta * inv)
}

/// The Christoffel form `Γ(ẋ, v)` of the leg's inertia [N]: symmetric in
/// `ẋ` and `v`, `C_l(x, ẋ)·v` for the Christoffel matrix `C_l` (so that
/// `Ṁ_l − 2C_l` is skew), and `Γ(ẋ, ẋ)` the velocity terms of eq. (7). With
/// `M_l = A₁ g gᵀ + B₁ (g aᵀ + a gᵀ) + C₁ E`, constant coefficients and
/// `∂g/∂x = ∇²q` symmetric, the three parts of the Christoffel symbols
/// reduce to one term:
///
/// ```text
/// (10) Γ(ẋ, v) = (A₁ g + B₁ a) (ġ·v),   ġ·v = vᵀ ∇²q ẋ
/// ```
pub fn christoffel(pus: &PusLeg, ld: &LegData, v: &Vector3<f64>) -> Vector3<f64> {
    let Coefficients { a1, b1, .. } = Coefficients::new(pus);
    (ld.gradient_b * a1 + pus.rail.direction_b * b1) * ld.gradient_rate_b.dot(v)
}

/// Effective inertia `A₁ g gᵀ + B₁ (g aᵀ + a gᵀ) + C₁ E` [kg], from eq. (5).
#[inline]
pub fn effective_inertia(pus: &PusLeg, ld: &LegData) -> Matrix3<f64> {
    let (a, g) = (pus.rail.direction_b, ld.gradient_b);
    let Coefficients { a1, b1, c1 } = Coefficients::new(pus);
    let ga = g * a.transpose();
    g * g.transpose() * a1 + (ga + ga.transpose()) * b1 + Matrix3::identity() * c1
}

/// Kinetic energy [J], eq. (5).
pub fn kinetic_energy(pus: &PusLeg, ld: &LegData, qd: f64) -> f64 {
    let a = pus.rail.direction_b;
    let xd = ld.joint_velocity_b_m_s;
    let Coefficients { a1, b1, c1 } = Coefficients::new(pus);
    0.5 * a1 * qd * qd + b1 * qd * a.dot(&xd) + 0.5 * c1 * xd.norm_squared()
}

/// Potential energy [J], eq. (6), from the slider joint `A = x − w`.
pub fn potential_energy(pus: &PusLeg, ld: &LegData, gravity: &Vector3<f64>) -> f64 {
    let slider_joint = ld.joint_b_m - ld.link_b_m;
    let [ms, _, ml, beta, _] = pus.parameters;
    -gravity.dot(&(slider_joint * (ms + ml) + ld.axis_b * beta))
}

/// The leg's Lagrangian in momentum form, eqs. (5)–(7) regrouped:
/// `f = d/dt(∂T/∂ẋ) + (∂V/∂x − ∂T/∂x)` with
///
/// ```text
/// (8) ∂T/∂ẋ = (A₁ q̇ + B₁ a·ẋ) g + B₁ q̇ a + C₁ ẋ
/// (9) ∂V/∂x − ∂T/∂x = −(γ·a)(m_s + m_l − β/l) g − (β/l) γ − (A₁ q̇ + B₁ a·ẋ) ġ
/// ```
///
/// Returns `(momentum, rest)` [N·s, N]; needs position and velocity kinematics only.
pub fn momentum_terms(
    pus: &PusLeg,
    ld: &LegData,
    qd: f64,
    gravity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let (a, g) = (pus.rail.direction_b, ld.gradient_b);
    let xd = ld.joint_velocity_b_m_s;
    let Coefficients { a1, b1, c1 } = Coefficients::new(pus);
    let [ms, _, ml, beta, _] = pus.parameters;
    let inv = pus.inverse_link_length_1_m;
    let p = a1 * qd + b1 * a.dot(&xd);
    let momentum = g * p + a * (b1 * qd) + xd * c1;
    let rest = g * (-a.dot(gravity) * (ms + ml - beta * inv))
        - gravity * (beta * inv)
        - ld.gradient_rate_b * p;
    (momentum, rest)
}
