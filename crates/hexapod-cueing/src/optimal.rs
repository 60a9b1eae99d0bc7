//! Optimal washout (Sivan, Ish-Shalom & Huang 1982; in the form of Telban
//! & Cardullo, NASA CR-2005-213747): the filters from the vehicle's motion
//! to the platform's are not chosen but computed, offline, as the
//! linear-quadratic regulator of a model that holds
//!
//! - the vestibular model's error states — the otoliths and canals driven
//!   by the difference of the platform's and the (scaled) vehicle's
//!   specific force and angular velocity, their outputs the perceived
//!   errors (the model is linear, so the difference of two perceptions is
//!   the perception of the difference);
//! - the platform's motion: displacement and velocity (from its
//!   acceleration), attitude (from its angular velocity), coupled to the
//!   otoliths by gravity on the tilt (`f_x = a_x − g·θ`, `f_y = a_y + g·φ`);
//! - the vehicle's motion as the output of a first-order filter of white
//!   noise of bandwidth `input_bandwidth_rad_s` (what the law expects of
//!   the input it cannot see ahead);
//!
//! and the cost `∫ force_weight·ê_f² + rate_weight·ê_ω² +
//! position_weight·x² + velocity_weight·ẋ² + angle_weight·θ² +
//! acceleration_weight·ẍ² + angular_rate_weight·θ̇²`. The regulator `u = −K_z z − K_a u_vehicle` is
//! the washout: a linear system from the vehicle's motion to the
//! platform's, whose transfer matrix is Telban & Cardullo's `W(s)`; it is
//! run in that state-space form, discretized exactly for inputs held over
//! a step, with the cost sampled (`Q·h`, `R·h`) and the Riccati equation
//! solved in discrete time ([`super::riccati`]).
//!
//! Four independent channels: surge with pitch, sway with roll, heave,
//! yaw. The tilt — the platform's roll and pitch rate beyond the scaled
//! vehicle's — is limited to `tilt_rate_limit_rad_s`; the limited rate is
//! what the channel's states integrate, so the regulator sees the motion
//! the platform really makes. The filters make the head's motion; the
//! pilot-eye-point transform gives the {P} origin's, as in the classical
//! washout. Allocates nothing per step.

use nalgebra::{DMatrix, SMatrix, SVector, Vector3};

use hexapod_core::input::{read_table, table_checker, TableError};
use serde::Deserialize;

use super::cue::Cue;
use super::law::{CueingLaw, LawConfig, LawSetup};
use super::lti::companion;
use super::perception::{canal, otolith, G_M_S2};
use super::riccati::{lqr, spectral_radius, RiccatiError};
use super::LawError;

/// The optimal washout's tuning: the scales on the vehicle's motion and
/// the weights of the cost (one set for every axis), as `[cueing.optimal]`
/// gives them (each key defaults to [`OptimalParams::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptimalParams {
    /// Factor on the vehicle's specific force (its departure from 1 g) [-].
    pub force_scale: f64,
    /// Factor on the vehicle's angular velocity [-].
    pub rate_scale: f64,
    /// Weight of the perceived specific-force error [1/(m/s²)²].
    pub force_weight: f64,
    /// Weight of the perceived angular-velocity error [1/(rad/s)²].
    pub rate_weight: f64,
    /// Weight of the displacement from home [1/m²].
    pub position_weight: f64,
    /// Weight of the velocity [1/(m/s)²].
    pub velocity_weight: f64,
    /// Weight of the attitude [1/rad²].
    pub angle_weight: f64,
    /// Weight of the acceleration [1/(m/s²)²].
    pub acceleration_weight: f64,
    /// Weight of the angular velocity [1/(rad/s)²].
    pub angular_rate_weight: f64,
    /// Bandwidth of the noise filter that models the vehicle's motion [rad/s].
    pub input_bandwidth_rad_s: f64,
    /// The largest tilt rate [rad/s] (the file gives °/s).
    #[serde(
        rename = "tilt_rate_limit_deg_s",
        deserialize_with = "crate::config::degrees"
    )]
    pub tilt_rate_limit_rad_s: f64,
}

/// Where the search for the one tuning starts (`cueing::tune`), set by
/// hand to a tuning that keeps the legs inside their strokes on the
/// shipped signals: the perceived-force error per 0.1 m/s², the
/// perceived-rate error per 0.32 rad/s, the displacement per 18 mm, the
/// velocity per 0.1 m/s, the attitude per 0.2 rad, the acceleration per
/// 2 m/s², the angular velocity per 1 rad/s; the input a 1 rad/s process;
/// the vehicle's force whole and a tenth of its rotation.
pub const START: OptimalParams = OptimalParams {
    force_scale: 1.0,
    rate_scale: 0.1,
    force_weight: 100.0,
    rate_weight: 10.0,
    position_weight: 3000.0,
    velocity_weight: 100.0,
    angle_weight: 25.0,
    acceleration_weight: 0.25,
    angular_rate_weight: 1.0,
    input_bandwidth_rad_s: 1.0,
    tilt_rate_limit_rad_s: 0.052_359_877_559_829_88, // 3 °/s
};

impl Default for OptimalParams {
    /// The one tuning the shipped cueing scenarios run, found by
    /// `cargo run --release -p hexapod-sim --example tune_optimal` from
    /// [`START`] (`docs/motion-cueing.md`).
    fn default() -> Self {
        Self {
            force_scale: 1.0,
            rate_scale: 0.2,
            force_weight: 100.0,
            rate_weight: 139.130_434_782_608_72,
            position_weight: 887.311_446_317_657_7,
            velocity_weight: 1.5625,
            angle_weight: 196.0,
            acceleration_weight: 0.000_976_562_5,
            angular_rate_weight: 0.0625,
            input_bandwidth_rad_s: 0.091_107_871_720_116_63,
            tilt_rate_limit_rad_s: 3f64.to_radians(),
        }
    }
}

/// Why the filters could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimalError {
    /// A weight or scale is not a positive finite number.
    #[error("the optimal washout's {name} must be a positive finite number (got {value})")]
    Invalid {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The regulator of a channel could not be found.
    #[error("the optimal washout's {channel} channel: {source}")]
    Riccati {
        /// `surge`, `sway`, `heave` or `yaw`.
        channel: &'static str,
        /// Why.
        source: RiccatiError,
    },
    /// The regulator found does not make the channel stable.
    #[error("the optimal washout's {channel} channel is not stable (spectral radius {radius})")]
    Unstable {
        /// The channel.
        channel: &'static str,
        /// Its closed loop's spectral radius.
        radius: f64,
    },
}

/// What a channel holds: a translational axis (otoliths, displacement and
/// velocity), a rotational one (canals about `canal_axis`, attitude), or
/// both, coupled by gravity on the tilt with `tilt_sign`.
#[derive(Debug, Clone, Copy)]
struct Layout {
    name: &'static str,
    translation: bool,
    canal_axis: Option<usize>,
    /// `f = a + tilt_sign·g·θ` (small angles): −1 for surge with pitch,
    /// +1 for sway with roll.
    tilt_sign: f64,
}

/// A channel's matrices as designed (dense, offline).
#[derive(Debug, Clone)]
struct Design {
    /// `z⁺ = Φ z + Γ_u u + Γ_a a` for the platform's command `u` and the
    /// vehicle's motion `a` held over the step.
    phi: DMatrix<f64>,
    gamma_u: DMatrix<f64>,
    gamma_a: DMatrix<f64>,
    /// `u = −K_z z − K_a a`.
    k_z: DMatrix<f64>,
    k_a: DMatrix<f64>,
    /// The closed loop's spectral radius (with the vehicle's model).
    radius: f64,
    /// The Riccati doubling's passes.
    passes: usize,
}

/// `exp([[A, B], [0, 0]]·h)` split into `e^{Ah}` and `∫₀ʰ e^{Aτ} dτ B`.
fn hold(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let mut big = DMatrix::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(a);
    big.view_mut((0, n), (n, m)).copy_from(b);
    let e = (big * h).exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// The channel `l`'s regulator for `p` at steps of `h` seconds. States
/// `z`: [otoliths (2)] [canals (3)] [displacement, velocity] [attitude];
/// commands and the vehicle's motion: [acceleration] [angular velocity].
fn design(l: Layout, p: &OptimalParams, h: f64) -> Result<Design, OptimalError> {
    let (oto, can) = (otolith(), l.canal_axis.map(canal));
    let n_o = if l.translation { 2 } else { 0 };
    let n_c = if can.is_some() { 3 } else { 0 };
    let n_t = if l.translation { 2 } else { 0 };
    let n_r = usize::from(can.is_some());
    let nz = n_o + n_c + n_t + n_r;
    let m = usize::from(l.translation) + n_r;
    let (i_o, i_c, i_p, i_th) = (0, n_o, n_o + n_c, n_o + n_c + n_t);
    let (u_a, u_w) = (0, usize::from(l.translation));
    let mut a = DMatrix::zeros(nz, nz);
    let mut bu = DMatrix::zeros(nz, m);
    let mut ba = DMatrix::zeros(nz, m);
    let mut q = DMatrix::zeros(nz, nz);
    let mut r = DMatrix::zeros(m, m);
    if l.translation {
        let (ao, bo, co, _) = companion(&oto);
        a.view_mut((i_o, i_o), (2, 2)).copy_from(&ao);
        // the otoliths feel a + σ·g·θ − f_vehicle
        bu.view_mut((i_o, u_a), (2, 1)).copy_from(&bo);
        ba.view_mut((i_o, u_a), (2, 1)).copy_from(&(-&bo));
        if n_r == 1 {
            let coupling = &bo * (l.tilt_sign * G_M_S2);
            a.view_mut((i_o, i_th), (2, 1)).copy_from(&coupling);
        }
        q.view_mut((i_o, i_o), (2, 2))
            .copy_from(&(&co * co.transpose() * p.force_weight));
        a[(i_p, i_p + 1)] = 1.0;
        bu[(i_p + 1, u_a)] = 1.0;
        q[(i_p, i_p)] = p.position_weight;
        q[(i_p + 1, i_p + 1)] = p.velocity_weight;
        r[(u_a, u_a)] = p.acceleration_weight;
    }
    if let Some(tf) = &can {
        let (ac, bc, cc, _) = companion(tf);
        a.view_mut((i_c, i_c), (3, 3)).copy_from(&ac);
        bu.view_mut((i_c, u_w), (3, 1)).copy_from(&bc);
        ba.view_mut((i_c, u_w), (3, 1)).copy_from(&(-&bc));
        q.view_mut((i_c, i_c), (3, 3))
            .copy_from(&(&cc * cc.transpose() * p.rate_weight));
        bu[(i_th, u_w)] = 1.0;
        q[(i_th, i_th)] = p.angle_weight;
        r[(u_w, u_w)] = p.angular_rate_weight;
    }
    // the design model: the vehicle's motion a first-order noise process
    let nx = nz + m;
    let mut a_aug = DMatrix::zeros(nx, nx);
    a_aug.view_mut((0, 0), (nz, nz)).copy_from(&a);
    a_aug.view_mut((0, nz), (nz, m)).copy_from(&ba);
    for k in 0..m {
        a_aug[(nz + k, nz + k)] = -p.input_bandwidth_rad_s;
    }
    let mut b_aug = DMatrix::zeros(nx, m);
    b_aug.view_mut((0, 0), (nz, m)).copy_from(&bu);
    let (ad, bd) = hold(&a_aug, &b_aug, h);
    let mut q_aug = DMatrix::zeros(nx, nx);
    q_aug.view_mut((0, 0), (nz, nz)).copy_from(&(&q * h));
    let reg = lqr(&ad, &bd, &q_aug, &(&r * h)).map_err(|source| OptimalError::Riccati {
        channel: l.name,
        source,
    })?;
    let radius = spectral_radius(&(&ad - &bd * &reg.gain));
    if radius.is_nan() || radius >= 1.0 {
        return Err(OptimalError::Unstable {
            channel: l.name,
            radius,
        });
    }
    // the law as it runs: the vehicle's motion measured, held over a step
    let mut b_run = DMatrix::zeros(nz, 2 * m);
    b_run.view_mut((0, 0), (nz, m)).copy_from(&bu);
    b_run.view_mut((0, m), (nz, m)).copy_from(&ba);
    let (phi, gamma) = hold(&a, &b_run, h);
    Ok(Design {
        phi,
        gamma_u: gamma.columns(0, m).into_owned(),
        gamma_a: gamma.columns(m, m).into_owned(),
        k_z: reg.gain.columns(0, nz).into_owned(),
        k_a: reg.gain.columns(nz, m).into_owned(),
        radius,
        passes: reg.passes,
    })
}

/// A channel as it runs: fixed-size, `N` states, `M` commands.
#[derive(Debug, Clone, PartialEq)]
struct Channel<const N: usize, const M: usize> {
    phi: SMatrix<f64, N, N>,
    gamma_u: SMatrix<f64, N, M>,
    gamma_a: SMatrix<f64, N, M>,
    k_z: SMatrix<f64, M, N>,
    k_a: SMatrix<f64, M, M>,
    z: SVector<f64, N>,
    radius: f64,
    passes: usize,
}

impl<const N: usize, const M: usize> Channel<N, M> {
    fn new(l: Layout, p: &OptimalParams, h: f64) -> Result<Self, OptimalError> {
        let d = design(l, p, h)?;
        assert_eq!((d.phi.nrows(), d.gamma_u.ncols()), (N, M), "channel size");
        Ok(Self {
            phi: SMatrix::from_fn(|i, j| d.phi[(i, j)]),
            gamma_u: SMatrix::from_fn(|i, j| d.gamma_u[(i, j)]),
            gamma_a: SMatrix::from_fn(|i, j| d.gamma_a[(i, j)]),
            k_z: SMatrix::from_fn(|i, j| d.k_z[(i, j)]),
            k_a: SMatrix::from_fn(|i, j| d.k_a[(i, j)]),
            z: SVector::zeros(),
            radius: d.radius,
            passes: d.passes,
        })
    }

    /// The command for the vehicle's motion `a` now.
    #[inline]
    fn command(&self, a: &SVector<f64, M>) -> SVector<f64, M> {
        -(self.k_z * self.z + self.k_a * a)
    }

    /// One step with command `u` and the vehicle's motion `a` held.
    #[inline]
    fn advance(&mut self, u: &SVector<f64, M>, a: &SVector<f64, M>) {
        self.z = self.phi * self.z + self.gamma_u * u + self.gamma_a * a;
    }
}

/// The optimal washout, stepped at a fixed rate.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalWashout {
    params: OptimalParams,
    /// Surge with pitch, sway with roll: [otoliths 2, canals 3, x, ẋ, θ].
    surge: Channel<8, 2>,
    sway: Channel<8, 2>,
    /// Heave: [otoliths 2, z, ż].
    heave: Channel<4, 1>,
    /// Yaw: [canals 3, ψ].
    yaw: Channel<4, 1>,
    head_m: Vector3<f64>,
}

impl OptimalWashout {
    /// The law for `params` stepped every `h_s` seconds, at rest: its
    /// filters computed.
    pub fn new(params: OptimalParams, h_s: f64) -> Result<Self, OptimalError> {
        let named = [
            ("force_scale", params.force_scale),
            ("rate_scale", params.rate_scale),
            ("force_weight", params.force_weight),
            ("rate_weight", params.rate_weight),
            ("position_weight", params.position_weight),
            ("velocity_weight", params.velocity_weight),
            ("angle_weight", params.angle_weight),
            ("acceleration_weight", params.acceleration_weight),
            ("angular_rate_weight", params.angular_rate_weight),
            ("input_bandwidth_rad_s", params.input_bandwidth_rad_s),
            ("tilt_rate_limit_rad_s", params.tilt_rate_limit_rad_s),
        ];
        for (name, value) in named {
            if !(value.is_finite() && value > 0.0) {
                return Err(OptimalError::Invalid { name, value });
            }
        }
        let layout = |name, translation, canal_axis, tilt_sign| Layout {
            name,
            translation,
            canal_axis,
            tilt_sign,
        };
        Ok(Self {
            surge: Channel::new(layout("surge", true, Some(1), -1.0), &params, h_s)?,
            sway: Channel::new(layout("sway", true, Some(0), 1.0), &params, h_s)?,
            heave: Channel::new(layout("heave", true, None, 0.0), &params, h_s)?,
            yaw: Channel::new(layout("yaw", false, Some(2), 0.0), &params, h_s)?,
            params,
            head_m: Vector3::zeros(),
        })
    }

    /// The same law for a pilot whose head is `head_m` from the {P} origin
    /// (in {P}).
    pub fn with_head(mut self, head_m: Vector3<f64>) -> Self {
        self.head_m = head_m;
        self
    }

    /// Its tuning.
    pub fn params(&self) -> &OptimalParams {
        &self.params
    }

    /// The largest spectral radius of the four channels' closed loops (with
    /// the vehicle's model): below 1, the filters are stable.
    pub fn spectral_radius(&self) -> f64 {
        [
            self.surge.radius,
            self.sway.radius,
            self.heave.radius,
            self.yaw.radius,
        ]
        .into_iter()
        .fold(0.0, f64::max)
    }

    /// The Riccati doubling's passes for each channel: surge, sway,
    /// heave, yaw.
    pub fn design_passes(&self) -> [usize; 4] {
        [
            self.surge.passes,
            self.sway.passes,
            self.heave.passes,
            self.yaw.passes,
        ]
    }

    /// The cue for the vehicle's specific force `force_m_s2` and angular
    /// velocity `rate_rad_s` at the head (head frame) over the next step.
    pub fn step(&mut self, force_m_s2: &Vector3<f64>, rate_rad_s: &Vector3<f64>) -> Cue {
        let p = self.params;
        let f = force_m_s2 * p.force_scale;
        let w = rate_rad_s * p.rate_scale;
        let limit = p.tilt_rate_limit_rad_s;
        let mut cue = Cue::default();
        // surge with pitch (axis 0 of the translation, 1 of the rotation),
        // sway with roll (1 and 0)
        for (channel, t, r) in [(&mut self.surge, 0, 1), (&mut self.sway, 1, 0)] {
            let a = SVector::<f64, 2>::new(f[t], w[r]);
            let mut u = channel.command(&a);
            let tilt = (u[1] - a[1]).clamp(-limit, limit);
            u[1] = a[1] + tilt;
            cue.position_m[t] = channel.z[5];
            cue.velocity_m_s[t] = channel.z[6];
            cue.acceleration_m_s2[t] = u[0];
            cue.rpy_rad[r] = channel.z[7];
            cue.rpy_rate_rad_s[r] = u[1];
            cue.tilt_rate_rad_s[r] = tilt;
            channel.advance(&u, &a);
        }
        // heave: the force's departure from 1 g (scaled like the classical's)
        let a = SVector::<f64, 1>::new(f.z - G_M_S2 * p.force_scale);
        let u = self.heave.command(&a);
        cue.position_m.z = self.heave.z[2];
        cue.velocity_m_s.z = self.heave.z[3];
        cue.acceleration_m_s2.z = u[0];
        self.heave.advance(&u, &a);
        let a = SVector::<f64, 1>::new(w.z);
        let u = self.yaw.command(&a);
        cue.rpy_rad.z = self.yaw.z[3];
        cue.rpy_rate_rad_s.z = u[0];
        self.yaw.advance(&u, &a);
        crate::cue::to_origin(&mut cue, &self.head_m);
        cue
    }
}

/// The law's name in a scenario (`law = "optimal washout"`).
pub const LAW: &str = "optimal washout";

/// The optimal washout's settings: `[cueing.optimal]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimalConfig {
    /// The weights; each key defaults to the shipped tuning.
    #[serde(default)]
    pub optimal: OptimalParams,
}

/// The optimal washout's settings from its keys of a `[cueing]` table, for
/// a law stepped every `step_s` seconds: the regulator is computed now, so
/// that a tuning without one is an error of the file, not of the run.
pub fn config(table: &toml::Table, step_s: f64) -> Result<Box<dyn LawConfig>, TableError> {
    let c: OptimalConfig = read_table(table)?;
    let p = &c.optimal;
    let ck = table_checker();
    for (name, x) in [
        ("force_scale", p.force_scale),
        ("rate_scale", p.rate_scale),
        ("force_weight", p.force_weight),
        ("rate_weight", p.rate_weight),
        ("position_weight", p.position_weight),
        ("velocity_weight", p.velocity_weight),
        ("angle_weight", p.angle_weight),
        ("acceleration_weight", p.acceleration_weight),
        ("angular_rate_weight", p.angular_rate_weight),
        ("input_bandwidth_rad_s", p.input_bandwidth_rad_s),
        (
            "tilt_rate_limit_deg_s",
            p.tilt_rate_limit_rad_s.to_degrees(),
        ),
    ] {
        ck.positive(&format!("optimal.{name}"), x)?;
    }
    OptimalWashout::new(*p, step_s).map_err(|e| {
        ck.invalid(
            "optimal",
            e.to_string(),
            "weights whose regulator exists and is stable",
        )
    })?;
    Ok(Box::new(c))
}

impl LawConfig for OptimalConfig {
    fn law(&self) -> &'static str {
        LAW
    }
    fn build(&self, setup: &LawSetup) -> Result<Box<dyn CueingLaw>, LawError> {
        Ok(Box::new(
            OptimalWashout::new(self.optimal, setup.step_s)?.with_head(setup.head_m),
        ))
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}
