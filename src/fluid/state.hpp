#pragma once
// The flow state Q = (p, u, v, w) as four contiguous nodal fields (SoA).
#include <string>

#include "grid/field.hpp"

namespace hibmpm {

struct FlowState {
  FlowState(const Grid& grid, const std::string& prefix);
  Field p, u, v, w;

  Field& operator[](int c) { return c == 0 ? p : c == 1 ? u : c == 2 ? v : w; }
  const Field& operator[](int c) const { return c == 0 ? p : c == 1 ? u : c == 2 ? v : w; }
  void copy_from(const FlowState& o);
  void fill(double value);
  void exchange();
};

}  // namespace hibmpm
