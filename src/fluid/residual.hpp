#pragma once
// Spatial residual of the artificial-compressibility system (paper Eq. 1,
// NUMERICS §1.3-1.5), pre-multiplied by Gamma^{-1} = diag(beta,1,1,1):
//   V dW/dtau = -R(W),   R = sum_l (F^l - F^l_v + d^l)_{+1/2} - (...)_{-1/2} - V f.
#include <array>
#include <cstddef>
#include <vector>

#include "fluid/params.hpp"
#include "fluid/physical_time.hpp"
#include "fluid/state.hpp"
#include "grid/index.hpp"

namespace hibmpm {

class Grid;
struct Metrics;
class NodeFlags;
struct DissipationClosure;

/// The terms of R* that are not fluxes, added at the fluid nodes in the same pass as the fluxes:
/// the momentum's V a0 X of the BDF2 physical-time term (NUMERICS §1.6.1) and a source S that does
/// not depend on Q (the BDF history V (a1 Q^n + a2 Q^{n-1}), or a coarse level's FAS forcing),
/// precomputed so that the pass reads one array for it, not two or three.
struct ResidualSources {
  double a0 = 0.0;                   // 0: steady
  const FlowState* x = nullptr;      // the state a0 acts on (Q, or the stage start when point implicit)
  std::array<const double*, 4> s{};  // per equation (p, u, v, w): S, or null for none
};

/// R(Q) on the owned nodes, plus the sources if given; R = 0 at every node that is not fluid.
/// Q must have valid ghost values (exchanged, boundary conditions applied). R's ghost values
/// are garbage on return. No allocation after the first call on a grid size, no virtual calls.
void compute_residual(const Metrics& metrics, const NodeFlags& flags, const DissipationClosure& closure,
                      const FluidParams& params, const FlowState& q, FlowState& r, const ResidualSources& sources = {});

/// The flux (convective + pressure - viscous + dissipation) of the four equations through the
/// face between the node at offset o and its neighbour o + e_l: the term R at o adds and R at
/// o + e_l subtracts, whatever the kinds of the two nodes. Summed with these signs over the faces
/// of a set of nodes, the faces inside the set cancel, leaving the net flux out of the set: the
/// discrete momentum balance behind a body's force and torque (NUMERICS §2.11). Q must have
/// valid ghost values (exchanged, boundary conditions applied).
std::array<double, 4> compute_face_flux(const Metrics& metrics, const DissipationClosure& closure,
                                        const FluidParams& params, const FlowState& q, int l, std::ptrdiff_t o);

/// Compatibility correction of a closed fluid region (no face fixes its pressure): the
/// continuity residuals of the region sum to beta times the net mass flux through its walls,
/// which the central face flux makes O(h^2) but not zero (and, in the interior of a two-sided
/// body, the interpolated IB velocities too), so the singular pressure problem has no steady
/// solution and the pressure level drifts. Subtracting the region's volume-weighted mean,
/// R_p -= V (sum R_p / sum V) over its fluid nodes, projects R_p onto the compatible range.
/// Applied to every enclosed region (NodeFlags regions >= 1) and to region 0 unless
/// `open_outside`. `volumes` is fluid_volumes(metrics, flags), fixed while the flags are.
/// Collective.
void remove_mass_imbalance(const Metrics& metrics, const NodeFlags& flags, const std::vector<double>& volumes,
                           bool open_outside, FlowState& r);
/// The volume of the fluid nodes of every region, summed over all ranks. Collective.
std::vector<double> fluid_volumes(const Metrics& metrics, const NodeFlags& flags);

/// The faces between an owned fluid node of region 0 and an IB node, with their areas: the faces of the
/// NUMERICS §2.10 correction, found once per change of the flags so that the correction costs
/// as many operations as the body has IB faces, not as the grid has nodes.
struct IbFaceList {
  struct Face {
    std::ptrdiff_t fluid;  // the fluid node, whose continuity residual is corrected
    std::ptrdiff_t lower;  // the face's lower node along l (its area vector is stored there)
    std::ptrdiff_t upper;
    int l;
    double area;  // |S_f|
  };
  std::vector<Face> faces;
  void build(const Metrics& metrics, const NodeFlags& flags);
};

/// NUMERICS §2.10: the IB velocities are interpolated, so the volume flux through the faces
/// between fluid and IB nodes does not sum to zero. The net outflow Phi over their total area A
/// is taken off every such face: R_p -= beta ((Phi - Phi_0) / A) |S_f| at its fluid node. A rigid body
/// displaces no net volume through a closed surface enclosing it, so the target Phi_0 is zero, and
/// -params.ib_volume_growth for bodies whose enclosed volume grows (inflating membranes); without
/// it the net source changes whenever a moving body changes its IB nodes, and at small physical
/// steps the pressure answers with a jump of order (source / dt): spurious force oscillations.
/// `faces` must be built from the current flags. Returns Phi before the correction. Collective.
double correct_ib_volume_flux(const Metrics& metrics, const IbFaceList& faces, const FluidParams& params,
                              const FlowState& q, FlowState& r);

}  // namespace hibmpm
