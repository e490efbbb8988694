// Kinetics of the technical note §3, eq. (8)–(19), in the general matrix form.
//
//   M_RB nu_dot + M_A nu_r_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r = force      (8)
//   nu_dot = M⁻¹ (force − D(nu_r) nu_r − C_RB(nu) nu − C_A(nu_r) nu_r + M_A nu_c_dot)   (9)
//
// Coriolis matrices use the skew-symmetric momentum parametrisation (Kirchhoff; Fossen 2011
// eq. 6.43 reduced to 3 DOF): with h = M nu,  C(nu) = [[0, 0, −h_v], [0, 0, h_u], [h_v, −h_u, 0]].
// For diagonal matrices this gives exactly eq. (16) and eq. (18) (the Munk moment), and
// nuᵀ C(nu) nu = 0 holds for every symmetric M, not only the diagonal one.
#pragma once

#include "shipstab/kinematics.h"
#include "shipstab/vessel.h"

namespace shipstab {

/// C(nu) of the momentum h = mass * nu (mass symmetric 3×3); skew-symmetric.
Mat3 coriolis_matrix(const Mat3& mass, const Vec3& nu);
/// C_RB(nu), eq. (16) in skew-symmetric form (with the x_g terms for a general vessel).
Mat3 rigid_body_coriolis(const Vessel& vessel, const Vec3& nu);
/// C_A(nu_r), eq. (18); its third row holds the Munk moment (a22 − a11) u_r v_r.
Mat3 added_mass_coriolis(const Vessel& vessel, const Vec3& nu_r);
/// D(nu_r) = D_l + D_nl(nu_r), §3.2 (plus the cubic terms of a general vessel).
Mat3 damping_matrix(const Vessel& vessel, const Vec3& nu_r);
/// D(nu_r) nu_r.
Vec3 damping_force(const Vessel& vessel, const Vec3& nu_r);

/// C(nu) nu for the momentum h = mass nu, without forming the matrix:
/// [−r h_v, r h_u, u h_v − v h_u] (eq. 16 and 18 in the skew-symmetric momentum form).
Vec3 coriolis_force(const Mat3& mass, const Vec3& nu);
/// ∂(C(nu) nu)/∂nu for the momentum h = mass nu (mass symmetric):
///   row u: −r M_v· − h_v e_rᵀ;  row v: r M_u· + h_u e_rᵀ;  row r: u M_v· − v M_u· + h_v e_uᵀ − h_u
///   e_vᵀ.
Mat3 coriolis_force_jacobian(const Mat3& mass, const Vec3& nu);
/// ∂(D(x) x)/∂x at the relative velocity x = nu_r:
///   componentwise: d/dx (q |x| x) = 2 q |x|;  cubic: d/dx (c x² x) = 3 c x²;
///   isotropic (U = |(x_u, x_v)|): ∂(U x_u)/∂x_u = U + x_u²/U, ∂(U x_u)/∂x_v = x_u x_v / U (and
///   symmetric for x_v); every U-term tends to 0 as U → 0 (|x_u²/U| ≤ U), so 0 is used at U = 0.
Mat3 damping_force_jacobian(const Vessel& vessel, const Vec3& nu_r);
/// The analytic ∂nu_dot/∂nu of eq. (9) at heading psi (current included); with
/// w = ∂nu_c/∂ψ = U_c [sin a, −cos a, 0]ᵀ (a = β_c − ψ), nu_c_dot = w r:
///   M⁻¹ (−∂(D nu_r)/∂nu_r − ∂(C_RB nu)/∂nu − ∂(C_A nu_r)/∂nu_r + M_A w e_rᵀ).
Mat3 velocity_jacobian(const Vessel& vessel, const Current& current, double psi, const Vec3& nu);

/// nu_dot of eq. (9) at heading psi (the current depends on it), body velocity nu and force.
Vec3 acceleration(const Vessel& vessel, const Current& current, double psi, const Vec3& nu,
                  const Vec3& force);

struct StateDerivative {
  Vec3 p_dot;   ///< R(ψ) nu, eq. (1)
  Vec3 nu_dot;  ///< eq. (9)
};
/// The state derivative of (p, nu). Allocation-free; does not check finiteness (hot path).
StateDerivative dynamics(const Vessel& vessel, const Current& current, const Vec3& p,
                         const Vec3& nu, const Vec3& force);

/// The same for the state x = [x, y, ψ, u, v, r] into dx (the simulator's hot path: one call,
/// no temporaries); the numbers are those of dynamics().
void state_derivative(const Vessel& vessel, const Current& current, const double* x,
                      const Vec3& force, double* dx);

/// Kinetic energy ½ nuᵀ M_RB nu + ½ nu_rᵀ M_A nu_r [J] (reduces to ½ nuᵀ M nu without current).
double kinetic_energy(const Vessel& vessel, const Current& current, double psi, const Vec3& nu);

}  // namespace shipstab
