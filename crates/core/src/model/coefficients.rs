//! Every hydrodynamic coefficient of the model, derived from the vehicle's geometry (thesis ch. 3, Table 4).

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::added_mass::AddedMass;
use super::conventions::rad_from_deg;
use super::fin::LiftingSurface;
use super::forces::table::PublishedTable;
use super::hull::Spheroid;
use super::quadrature;
use super::vehicle::{self, ErectableFin, FinInflowSpeed, MunkAddedMass, RollDragRadius, Vehicle};

/// Gauss nodes of the cross-flow drag integral over the tail and over the nose, evaluated at every step (the
/// parallel mid-body is integrated exactly, see [`ParallelMidbody`]).
const CROSSFLOW_TAIL_NODES: usize = 12;
const CROSSFLOW_NOSE_NODES: usize = 8;

/// The parallel mid-body as one cross-flow strip of constant radius: there v_a|v_a| is piecewise quadratic in x,
/// so its integral is exact with two Gauss points on each side of the zero of v_a.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallelMidbody {
    /// Aft end (m).
    pub aft_x_m: f64,
    /// Forward end (m).
    pub fwd_x_m: f64,
    /// ½ρ·Cdc·2R_max, drag per unit length and unit of v_a|v_a| (kg/m²).
    pub drag_factor_kg_m2: f64,
}

/// One strip of the hull for the cross-flow drag integral: its station and ½ρ·Cdc·2R(x)·dx.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossflowStrip {
    /// Body x of the strip (m).
    pub x_m: f64,
    /// ½ρ·Cdc·2R(x)·w, the strip's drag per unit of v_a|v_a| (kg/m).
    pub drag_factor_kg_m: f64,
}

/// The added mass the convective (Coriolis) terms use, chosen by the model options (flag 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvectiveAddedMass {
    /// Yv̇ in Xvr = −Yv̇ and Zvp = Yv̇ (kg).
    pub y_vdot: f64,
    /// Zẇ in Xwq = Zẇ and Ywp = −Zẇ (kg).
    pub z_wdot: f64,
    /// Yṙ in Xrr = −Yṙ, Nur_a = Yṙ, Zrp, Mvp (kg·m/rad).
    pub y_rdot: f64,
    /// Zq̇ in Xqq = Zq̇, Muq_a = −Zq̇, Ypq, Nwp (kg·m/rad).
    pub z_qdot: f64,
}

/// An erected fin (the dorsal or the ventral) as the force model sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinSurface {
    /// Area, lift slope and centre of pressure x of the fin: the mean aerodynamic chord's quarter-chord point,
    /// `Planform::sweep_offset_m` aft of the fin's station.
    pub surface: LiftingSurface,
    /// Body z of the fin's centre of pressure (m): −(R + ȳ) above the hull (z is down), +(R + ȳ) below it, ȳ the
    /// mean aerodynamic chord's height (`Planform::mean_chord_height_m`).
    pub z_m: f64,
    /// Cross-flow drag coefficient Cdf.
    pub crossflow_cd: f64,
    /// Default fin angle from the vehicle file (rad).
    pub angle_rad: f64,
    /// Whether the fin's angle follows the dorsal fin's command (a linked ventral fin) rather than its own.
    pub linked: bool,
}

/// Pure-motion reductions of the cross-flow drag integral, for the coefficient tables (Prestero's Yvv, …).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragReductions {
    /// Yvv (kg/m).
    pub yvv: f64,
    /// Yrr (kg·m/rad²).
    pub yrr: f64,
    /// Nvv (kg).
    pub nvv: f64,
    /// Nrr (kg·m²/rad²).
    pub nrr: f64,
    /// Zww (kg/m).
    pub zww: f64,
    /// Zqq (kg·m/rad²).
    pub zqq: f64,
    /// Mww (kg).
    pub mww: f64,
    /// Mqq (kg·m²/rad²).
    pub mqq: f64,
}

/// The complete, derived model of one vehicle configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Coefficients {
    /// Water density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// Mass m = W/g (kg).
    pub mass_kg: f64,
    /// Weight W (N).
    pub weight_n: f64,
    /// Buoyancy B (N).
    pub buoyancy_n: f64,
    /// Principal inertias (Ixx, Iyy, Izz) about the origin (kg·m²).
    pub inertia_kg_m2: Vector3<f64>,
    /// Centre of gravity r_G (m).
    pub center_of_gravity_m: Vector3<f64>,
    /// Centre of buoyancy r_B (m).
    pub center_of_buoyancy_m: Vector3<f64>,
    /// Strip-theory and spheroid added mass.
    pub added_mass: AddedMass,
    /// Added mass of the convective terms.
    pub convective: ConvectiveAddedMass,
    /// Munk moment coefficient Nuv_a = −(Xu̇ − Yv̇) (kg), eq. 32, with the Yv̇ the model options choose.
    pub nuv_munk: f64,
    /// Munk moment coefficient Muw_a = −(Zẇ − Xu̇) (kg).
    pub muw_munk: f64,
    /// Frontal area Af = π·R_max² (m²), eq. 33.
    pub frontal_area_m2: f64,
    /// Axial drag Xuu = −½ρ·Cd·Af (kg/m), eq. 34.
    pub xuu: f64,
    /// Hoerner body-lift slope Cyβ (per rad), eq. 47.
    pub cy_beta_per_rad: f64,
    /// Body lift Yuv_b = −½·Cyβ·ρ·d·l (kg/m), eq. 48–50.
    pub yuv_body: f64,
    /// Body lift Zuw_b = Yuv_b (kg/m).
    pub zuw_body: f64,
    /// Body-lift centre of pressure x_cp = x_nose − f·l (m), eq. 51.
    pub x_cp_m: f64,
    /// One rudder fin's lifting surface (the pair uses twice the area).
    pub rudder: LiftingSurface,
    /// One stern plane's lifting surface.
    pub stern_plane: LiftingSurface,
    /// Rudder cross-flow drag coefficient Cdf.
    pub rudder_crossflow_cd: f64,
    /// Stern-plane cross-flow drag coefficient Cdf.
    pub stern_plane_crossflow_cd: f64,
    /// The dorsal fin, when deployed.
    pub dorsal: Option<FinSurface>,
    /// The ventral fin, when the vehicle has one and it is erected.
    pub ventral: Option<FinSurface>,
    /// Whether the vehicle has a ventral fin at all (erected or not): its force family is shown where it has.
    pub has_ventral_fin: bool,
    /// Prestero's published table, when the vehicle file gives one: it replaces the added-mass cross terms, the
    /// lift, the cross-flow drag and the tail fins' families (`forces::table`).
    pub published_table: Option<PublishedTable>,
    /// Effective fin inflow speed reading (flag 8).
    pub fin_inflow_speed: FinInflowSpeed,
    /// Gauss strips of the hull cross-flow drag integral over the tail and the nose.
    pub crossflow_strips: Vec<CrossflowStrip>,
    /// The parallel mid-body of the cross-flow drag integral.
    pub midbody: ParallelMidbody,
    /// Roll drag Kpp = −2ρ·Cdf·S·r_mean³ (kg·m²/rad²), eq. 38–40.
    pub kpp: f64,
    /// Mean fin radius used for Kpp (m).
    pub roll_drag_radius_m: f64,
    /// Constant thrust X_prop = −Xuu·u_c² (N), eq. 84.
    pub x_prop_n: f64,
    /// Propeller torque K_prop = z_G·W·sin φ_ss (N·m), eq. 85.
    pub k_prop_nm: f64,
    /// Plan area ∫2R dx between the stations (m²).
    pub plan_area_m2: f64,
    /// Hull volume ∫πR² dx between the stations (m³).
    pub volume_m3: f64,
    /// Hull length l (m).
    pub length_m: f64,
    /// Maximum diameter d (m).
    pub diameter_m: f64,
    /// Pure-motion reductions of the cross-flow drag.
    pub drag_reductions: DragReductions,
}

/// The `coeffs --json` names a vehicle file's `[coefficients]` table may set: the values the force families and the
/// mass matrix read. The others (the cross-flow reductions Yvv…Mqq, areas, the spheroid) are reductions the forces
/// do not read; their inputs are overridden instead (see [`not_overridable_reason`]).
pub const OVERRIDABLE: [&str; 21] = [
    "Xudot",
    "Yvdot",
    "Zwdot",
    "Yrdot",
    "Nvdot",
    "Zqdot",
    "Mwdot",
    "Mqdot",
    "Nrdot",
    "Kpdot",
    "Xuu",
    "Yuv_body",
    "Zuw_body",
    "x_cp",
    "Nuv_munk",
    "Muw_munk",
    "Kpp",
    "X_prop",
    "K_prop",
    "fin_lift_slope",
    "mass",
];

/// Why a table name that is not in [`OVERRIDABLE`] cannot be overridden, if it is a table name at all.
pub fn not_overridable_reason(key: &str) -> Option<&'static str> {
    Some(match key {
        "Yvv" | "Yrr" | "Nvv" | "Nrr" | "Zww" | "Zqq" | "Mww" | "Mqq" => {
            "a pure-motion reduction of the cross-flow strip integral, which the forces integrate themselves: \
             change drag.hull_crossflow_cd (or the fins' crossflow_cd) instead"
        }
        "Nuv_body" | "Muw_body" => "the product x_cp·Yuv_body: override x_cp or Yuv_body / Zuw_body instead",
        "Yvdot_hull" => {
            "the hull part of Yvdot that the model options may use for the Munk moment: override \
             Nuv_munk / Muw_munk instead"
        }
        "fin_aspect_ratio" => "an input of fin_lift_slope: override fin_lift_slope instead",
        "plan_area" | "volume" | "frontal_area" | "ellipsoid_a" | "ellipsoid_b" | "ellipsoid_e" => {
            "a property of the hull geometry: change the hull's inputs instead"
        }
        "steady_speed" => "a result of the model, not a coefficient: change X_prop or Xuu instead",
        _ => return None,
    })
}

/// The added masses the convective (Munk-type Coriolis) terms use: with the fins' or the hull's alone (the model
/// option `convective_added_mass`).
fn convective_added_mass(vehicle: &Vehicle, a: &AddedMass) -> ConvectiveAddedMass {
    match vehicle.model.convective_added_mass {
        vehicle::ConvectiveAddedMass::WithFins => ConvectiveAddedMass {
            y_vdot: a.y_vdot,
            z_wdot: a.z_wdot,
            y_rdot: a.y_rdot,
            z_qdot: a.z_qdot,
        },
        vehicle::ConvectiveAddedMass::HullOnly => ConvectiveAddedMass {
            y_vdot: a.y_vdot_hull,
            z_wdot: a.z_wdot_hull,
            y_rdot: a.y_rdot_hull,
            z_qdot: a.z_qdot_hull,
        },
    }
}

/// The hull's cross-flow drag: the parallel midbody's exact term and the strips of the tapered nose and tail
/// (the equations note §6, T35–T40: ½ρ·Cdc·2R(x) per strip, kg/m²·m).
fn crossflow_strips(vehicle: &Vehicle) -> (ParallelMidbody, Vec<CrossflowStrip>) {
    let rho = vehicle.environment.water_density_kg_m3;
    let (hull, st) = (&vehicle.hull, &vehicle.stations);
    let cdc = vehicle.drag.hull_crossflow_cd;
    let (mid_aft, mid_fwd) = (
        hull.tail_start_x_m().max(st.tail_end_x_m),
        hull.nose_end_x_m().min(st.nose_tip_x_m),
    );
    let midbody = ParallelMidbody {
        aft_x_m: mid_aft,
        fwd_x_m: mid_fwd.max(mid_aft),
        drag_factor_kg_m2: 0.5 * rho * cdc * 2.0 * hull.max_radius_m(),
    };
    let strip = |(x, w): (f64, f64)| CrossflowStrip {
        x_m: x,
        drag_factor_kg_m: 0.5 * rho * cdc * 2.0 * hull.radius_m(x) * w,
    };
    let crossflow_strips: Vec<CrossflowStrip> =
        quadrature::composite_nodes(st.tail_end_x_m, midbody.aft_x_m, &[], CROSSFLOW_TAIL_NODES)
            .into_iter()
            .chain(quadrature::composite_nodes(
                midbody.fwd_x_m,
                st.nose_tip_x_m,
                &[],
                CROSSFLOW_NOSE_NODES,
            ))
            .filter(|&(_, w)| w > 0.0)
            .map(strip)
            .collect();
    (midbody, crossflow_strips)
}

/// An erected fin as a lifting surface (the fin-lift model of the equations note §8, T53–T73, at the fin's own
/// angle), its force at its mean aerodynamic chord's quarter-chord point: x = x_station − ȳ·tan Λ, at the height
/// R(x) + ȳ above (`below` false) or below the hull's axis.
pub fn fin_surface(vehicle: &Vehicle, fin: &ErectableFin, below: bool) -> FinSurface {
    let planform = fin.planform();
    let x_m = fin.x_m - planform.sweep_offset_m();
    let height_m = vehicle.hull.radius_m(x_m) + planform.mean_chord_height_m();
    FinSurface {
        surface: LiftingSurface::from_planform(&planform, fin.lift_slope_a0, fin.cd0, x_m),
        z_m: if below { height_m } else { -height_m },
        crossflow_cd: fin.crossflow_cd,
        angle_rad: rad_from_deg(fin.angle_deg),
        linked: fin.linked,
    }
}

/// The cross-flow drag's pure-motion reductions Yvv … Mqq (Prestero's, the equations note §6; kg/m, kg·m/rad², …):
/// the hull's moments of its strips' drag and the fins' pairs at their stations (the dorsal fin one surface).
fn drag_reductions(vehicle: &Vehicle, fins: [Option<&FinSurface>; 2]) -> DragReductions {
    let rho = vehicle.environment.water_density_kg_m3;
    let (hull, st) = (&vehicle.hull, &vehicle.stations);
    let cdc = vehicle.drag.hull_crossflow_cd;
    let mut breaks = hull.kinks_x_m().to_vec();
    breaks.push(0.0);
    let hull_moment = |power: fn(f64) -> f64| -> f64 {
        quadrature::integrate(st.tail_end_x_m, st.nose_tip_x_m, &breaks, |x| {
            0.5 * rho * cdc * 2.0 * hull.radius_m(x) * power(x)
        })
    };
    let fin_pair = |cd: f64, area: f64| 2.0 * 0.5 * rho * cd * area;
    let rudder_pair = fin_pair(vehicle.rudder.crossflow_cd, vehicle.rudder.area_m2);
    let stern_pair = fin_pair(vehicle.stern_plane.crossflow_cd, vehicle.stern_plane.area_m2);
    let (xr, xs) = (vehicle.rudder.x_m, vehicle.stern_plane.x_m);
    // Σ over the erected fins of ½ρ·Cdf·S·g(x_cp): each one surface at its centre of pressure.
    let fins_sum = |g: fn(f64, f64) -> f64| -> f64 {
        fins.iter()
            .flatten()
            .map(|fin| g(0.5 * rho * fin.crossflow_cd * fin.surface.area_m2, fin.surface.x_m))
            .fold(0.0, |a, b| a + b)
    };
    let h0 = hull_moment(|_| 1.0);
    let h1 = hull_moment(|x| x);
    let h_sq = hull_moment(|x| x * x.abs());
    let h3 = hull_moment(|x| x.abs().powi(3));
    DragReductions {
        yvv: -h0 - rudder_pair - fins_sum(|f, _| f),
        yrr: -h_sq - rudder_pair * xr * xr.abs() - fins_sum(|f, x| f * x * x.abs()),
        nvv: -h1 - rudder_pair * xr - fins_sum(|f, x| f * x),
        nrr: -h3 - rudder_pair * xr.abs().powi(3) - fins_sum(|f, x| f * x.abs().powi(3)),
        zww: -h0 - stern_pair,
        zqq: h_sq + stern_pair * xs * xs.abs(),
        mww: h1 + stern_pair * xs,
        mqq: -h3 - stern_pair * xs.abs().powi(3),
    }
}

impl Coefficients {
    /// Derives every coefficient from the vehicle's geometry and inputs.
    pub fn derive(vehicle: &Vehicle) -> Self {
        let rho = vehicle.environment.water_density_kg_m3;
        let hull = &vehicle.hull;
        let st = &vehicle.stations;
        let mass = &vehicle.mass;
        let added_mass = AddedMass::of(vehicle);

        let (munk_y_vdot, munk_z_wdot) = match vehicle.model.munk_added_mass {
            MunkAddedMass::HullOnly => (added_mass.y_vdot_hull, added_mass.z_wdot_hull),
            MunkAddedMass::WithFins => (added_mass.y_vdot, added_mass.z_wdot),
        };
        let x_udot = added_mass.x_udot;
        let convective = convective_added_mass(vehicle, &added_mass);

        let r_max = hull.max_radius_m();
        let frontal_area_m2 = PI * r_max * r_max;
        let xuu = -0.5 * rho * vehicle.drag.axial_cd * frontal_area_m2;

        let length_m = hull.length_m();
        let cy_beta_per_rad = vehicle.body_lift.cy_beta_per_deg * 180.0 / PI;
        let yuv_body = -0.5 * cy_beta_per_rad * rho * hull.diameter_m * length_m;
        let x_cp_m = hull.nose_x_m - vehicle.body_lift.center_of_pressure_fraction * length_m;

        let (midbody, crossflow_strips) = crossflow_strips(vehicle);

        let rudder = vehicle.rudder.lifting_surface();
        let stern_plane = vehicle.stern_plane.lifting_surface();
        let dorsal = vehicle
            .dorsal_fin
            .deployed
            .then(|| fin_surface(vehicle, &vehicle.dorsal_fin, false));
        let ventral = vehicle.erected_ventral_fin().map(|fin| fin_surface(vehicle, fin, true));

        let roll_drag_radius_m = match vehicle.model.roll_drag_radius {
            RollDragRadius::FinMidSpan {} => hull.radius_m(vehicle.rudder.x_m) + 0.5 * vehicle.rudder.span_m,
            RollDragRadius::Fixed { radius_m } => radius_m,
        };
        let kpp = -2.0 * rho * vehicle.rudder.crossflow_cd * vehicle.rudder.area_m2 * roll_drag_radius_m.powi(3);

        let x_prop_n = -xuu * vehicle.propulsion.cruise_speed_m_s.powi(2);
        let k_prop_nm =
            mass.center_of_gravity_m[2] * mass.weight_n * rad_from_deg(vehicle.propulsion.steady_roll_deg).sin();

        let drag_reductions = drag_reductions(vehicle, [dorsal.as_ref(), ventral.as_ref()]);

        let mut coefficients = Self {
            density_kg_m3: rho,
            mass_kg: mass.weight_n / vehicle.environment.gravity_m_s2,
            weight_n: mass.weight_n,
            buoyancy_n: mass.buoyancy_n,
            inertia_kg_m2: Vector3::new(mass.ixx_kg_m2, mass.iyy_kg_m2, mass.izz_kg_m2),
            center_of_gravity_m: Vector3::from(mass.center_of_gravity_m),
            center_of_buoyancy_m: Vector3::from(mass.center_of_buoyancy_m),
            added_mass,
            convective,
            nuv_munk: -(x_udot - munk_y_vdot),
            muw_munk: -(munk_z_wdot - x_udot),
            frontal_area_m2,
            xuu,
            cy_beta_per_rad,
            yuv_body,
            zuw_body: yuv_body,
            x_cp_m,
            rudder,
            stern_plane,
            rudder_crossflow_cd: vehicle.rudder.crossflow_cd,
            stern_plane_crossflow_cd: vehicle.stern_plane.crossflow_cd,
            dorsal,
            ventral,
            has_ventral_fin: vehicle.ventral_fin.is_some(),
            published_table: vehicle.published_table,
            fin_inflow_speed: vehicle.model.fin_inflow_speed,
            crossflow_strips,
            midbody,
            kpp,
            roll_drag_radius_m,
            x_prop_n,
            k_prop_nm,
            plan_area_m2: hull.plan_area_m2(st.tail_end_x_m, st.nose_tip_x_m),
            volume_m3: hull.volume_m3(st.tail_end_x_m, st.nose_tip_x_m),
            length_m,
            diameter_m: hull.diameter_m,
            drag_reductions,
        };
        coefficients.apply_overrides(vehicle);
        coefficients
    }

    /// The value a `[coefficients]` override of `key` sets (the `coeffs --json` names of [`OVERRIDABLE`]).
    fn overridable_mut(&mut self, key: &str) -> Option<&mut f64> {
        let a = &mut self.added_mass;
        Some(match key {
            "Xudot" => &mut a.x_udot,
            "Yvdot" => &mut a.y_vdot,
            "Zwdot" => &mut a.z_wdot,
            "Yrdot" => &mut a.y_rdot,
            "Nvdot" => &mut a.n_vdot,
            "Zqdot" => &mut a.z_qdot,
            "Mwdot" => &mut a.m_wdot,
            "Mqdot" => &mut a.m_qdot,
            "Nrdot" => &mut a.n_rdot,
            "Kpdot" => &mut a.k_pdot,
            "Xuu" => &mut self.xuu,
            "Yuv_body" => &mut self.yuv_body,
            "Zuw_body" => &mut self.zuw_body,
            "x_cp" => &mut self.x_cp_m,
            "Nuv_munk" => &mut self.nuv_munk,
            "Muw_munk" => &mut self.muw_munk,
            "Kpp" => &mut self.kpp,
            "X_prop" => &mut self.x_prop_n,
            "K_prop" => &mut self.k_prop_nm,
            "fin_lift_slope" => &mut self.rudder.lift_slope_per_rad,
            "mass" => &mut self.mass_kg,
            _ => return None,
        })
    }

    /// Sets each overridden coefficient (a name of [`OVERRIDABLE`], checked when the vehicle is loaded). An override
    /// sets that value only; what is derived from it is not re-derived, with two exceptions that are the same
    /// quantity: the convective terms follow an overridden Yv̇, Zẇ, Yṙ or Zq̇ when the model options give them the
    /// with-fins added mass, and `fin_lift_slope` sets the stern planes' CLα with the rudder's.
    fn apply_overrides(&mut self, vehicle: &Vehicle) {
        for (key, &value) in &vehicle.coefficients {
            if let Some(slot) = self.overridable_mut(key) {
                *slot = value;
            }
            let follows = vehicle.model.convective_added_mass == vehicle::ConvectiveAddedMass::WithFins;
            match key.as_str() {
                "Yvdot" if follows => self.convective.y_vdot = value,
                "Zwdot" if follows => self.convective.z_wdot = value,
                "Yrdot" if follows => self.convective.y_rdot = value,
                "Zqdot" if follows => self.convective.z_qdot = value,
                "fin_lift_slope" => self.stern_plane.lift_slope_per_rad = value,
                _ => {}
            }
        }
    }

    /// The spheroid fitted to the hull for Xu̇ (thesis Fig. 7).
    pub fn ellipsoid(&self) -> Spheroid {
        self.added_mass.ellipsoid
    }

    /// Body-lift yaw moment coefficient Nuv_b = x_cp·Yuv_b (kg), eq. 52.
    pub fn nuv_body(&self) -> f64 {
        self.x_cp_m * self.yuv_body
    }

    /// Body-lift pitch moment coefficient Muw_b = −x_cp·Zuw_b (kg), eq. 52.
    pub fn muw_body(&self) -> f64 {
        -self.x_cp_m * self.zuw_body
    }
}
