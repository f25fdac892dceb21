#pragma once
// Spatial residual of the artificial-compressibility system (paper Eq. 1,
// NUMERICS §1.3-1.5), pre-multiplied by Gamma^{-1} = diag(beta,1,1,1):
//   V dW/dtau = -R(W),   R = sum_l (F^l - F^l_v + d^l)_{+1/2} - (...)_{-1/2} - V f.
#include "fluid/params.hpp"
#include "fluid/state.hpp"
#include "grid/index.hpp"

namespace hibmpm {

class Grid;
struct Metrics;
class NodeFlags;
struct DissipationClosure;

/// Nodes whose equations are solved on this rank: owned nodes without the
/// first and last node of every non-periodic direction.
Box interior_box(const Grid& grid);

/// R(Q) on the owned nodes; R = 0 at every node that is not fluid. Q must have
/// valid ghost values (exchanged, boundary conditions applied). R's ghost
/// values are garbage on return. No allocation, no virtual calls.
void compute_residual(const Metrics& metrics, const NodeFlags& flags, const DissipationClosure& closure,
                      const FluidParams& params, const FlowState& q, FlowState& r);

}  // namespace hibmpm
