#include "fluid/state.hpp"

namespace hibmpm {

FlowState::FlowState(const Grid& grid, const std::string& prefix)
    : p(grid, prefix + "p"), u(grid, prefix + "u"), v(grid, prefix + "v"), w(grid, prefix + "w") {}

void FlowState::copy_from(const FlowState& o) {
  for (int c = 0; c < 4; ++c) (*this)[c].copy_from(o[c]);
}

void FlowState::fill(double value) {
  for (int c = 0; c < 4; ++c) (*this)[c].fill(value);
}

void FlowState::exchange() { Field::exchange({&p, &u, &v, &w}); }

}  // namespace hibmpm
