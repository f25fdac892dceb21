#pragma once
// Pseudo-time machinery of the dual time stepping (NUMERICS §1.6.2-1.6.5).
#include <array>

#include "fluid/params.hpp"
#include "fluid/state.hpp"

namespace hibmpm {

struct Metrics;
class NodeFlags;

/// Jameson four-stage coefficients alpha_k (NUMERICS §1.6.2).
inline constexpr std::array<double, 4> kRungeKuttaAlpha{0.25, 1.0 / 3.0, 0.5, 1.0};

/// Local pseudo step divided by the cell volume, Delta tau / V, at owned fluid
/// nodes (NUMERICS §1.6.4): the harmonic combination of the convective limit
/// CFL V / sum_l lambda_l and the viscous limit VNN Re V^2 / sum_l |S^l|^2,
///   1/dtau = sum_l lambda_l / (CFL V) + sum_l |S^l|^2 / (VNN Re V^2),
/// clipped to dtau <= dt_clip (pass +inf for no clip). 0 at other nodes.
void local_pseudo_time_step(const Metrics& metrics, const NodeFlags& flags, const FluidParams& params,
                            const FlowState& q, double dt_clip, Field& dtau_over_volume);

/// IRS smoothing coefficient epsilon = max(0, ((CFL/CFL*)^2 - 1)/4) (NUMERICS §1.6.5).
double residual_smoothing_epsilon(const FluidParams& params);

/// Implicit residual smoothing (NUMERICS §1.6.5) of r in place:
/// (1 - eps sum_l delta_l^2) rbar = r, solved by `sweeps` Jacobi sweeps with a
/// ghost exchange each (the unfactored form, so the result does not depend on
/// the domain decomposition). Non-fluid nodes keep rbar = 0 and break the
/// lines (IB/solid/boundary neighbours contribute nothing). rhs, old: scratch.
void smooth_residual(const NodeFlags& flags, double epsilon, int sweeps, FlowState& r, FlowState& rhs,
                     FlowState& old);

}  // namespace hibmpm
