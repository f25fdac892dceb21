#include "fluid/multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "grid/grid.hpp"
#include "grid/metrics.hpp"
#include "grid/threads.hpp"

namespace hibmpm {

struct Multigrid::Coarse {
  std::unique_ptr<Grid> grid;
  std::unique_ptr<Metrics> metrics;
  std::unique_ptr<FluidLevel> level;
  std::unique_ptr<FlowState> correction;  // Q_c - I Q_f, then prolonged
};

namespace {

// Layout of the next coarser level, or false if some direction cannot be halved.
bool coarse_layout(const Grid& fine, GridLayout& out) {
  out = fine.layout();
  const auto own = fine.ownership();
  for (int d = 0; d < 3; ++d) {
    const int n = fine.n()[d];
    if (fine.periodic(d)) {
      if (n % 2 != 0 || n / 2 < 4) return false;
      out.n[d] = n / 2;
    } else {
      if (n % 2 == 0 || (n - 1) / 2 + 1 < 5) return false;
      out.n[d] = (n - 1) / 2 + 1;
    }
    // Coarse node I lives where fine node 2I does: I in [ceil(s/2), ceil(e/2)).
    out.ownership[d].clear();
    int s = 0;
    for (int m : own[d]) {
      const int e = s + m;
      const int count = (e + 1) / 2 - (s + 1) / 2;
      if (count < Grid::kGhost) return false;
      out.ownership[d].push_back(count);
      s = e;
    }
  }
  return true;
}

// Marks the owned nodes as coarse IB nodes of their own region (fixed injected values) and
// exchanges the flags.
void make_ib(NodeFlags& cf, const std::vector<Int3>& nodes) {
  for (const Int3& p : nodes) cf.set(p[0], p[1], p[2], NodeKind::ib, cf.region(cf.grid().offset(p[0], p[1], p[2])));
  cf.exchange();
}

}  // namespace

Multigrid::Multigrid(const Grid& fine, const BoundaryConditions& bcs, int max_levels) {
  const Grid* finer = &fine;
  for (int l = 1; l < max_levels; ++l) {
    GridLayout layout;
    if (!coarse_layout(*finer, layout)) break;
    auto c = std::make_unique<Coarse>();
    const Grid& f = *finer;
    c->grid = std::make_unique<Grid>(f.comm(), layout, [&f](int i, int j, int k) { return f.x(2 * i, 2 * j, 2 * k); });
    c->metrics = std::make_unique<Metrics>(*c->grid);
    c->level = std::make_unique<FluidLevel>(*c->grid, *c->metrics, bcs);
    c->level->forcing = std::make_unique<FlowState>(*c->grid, "fas_");
    c->level->q_start = std::make_unique<FlowState>(*c->grid, "start_");
    c->correction = std::make_unique<FlowState>(*c->grid, "dq_");
    finer = c->grid.get();
    coarse_.push_back(std::move(c));
  }
  if (coarse_.empty()) return;
  const Grid& cg = *coarse_.back()->grid;
  const double* vol = coarse_.back()->metrics->volume.data();
  double h = 0.0;
  for_each(cg.owned(), [&](int i, int j, int k) { h = std::max(h, std::cbrt(vol[cg.offset(i, j, k)])); });
  MPI_Allreduce(&h, &coarsest_spacing_, 1, MPI_DOUBLE, MPI_MAX, cg.comm());
  for (int d = 0; d < 3; ++d) coarsest_cells_ = std::max(coarsest_cells_, cg.n()[d] - (cg.periodic(d) ? 0 : 1));
}

int auto_coarsest_iterations(double beta, double a0, double spacing, int cells, double cfl) {
  constexpr double pi = std::numbers::pi;
  if (a0 <= 0.0 || spacing <= 0.0) return 1;
  const double rho = std::sqrt(beta) / (a0 * spacing);
  if (rho >= 1.0 / (2.0 * pi)) return 1;
  return int(std::min(50.0, std::ceil(double(cells) * cells / (pi * pi * cfl * rho))));
}

int Multigrid::coarsest_iterations(const FluidParams& prm, const PseudoProblem& pb) const {
  if (prm.multigrid_coarsest_iterations > 0) return prm.multigrid_coarsest_iterations;
  const double a0 = (!pb.steady && prm.point_implicit) ? pb.bdf.a0 : 0.0;
  return auto_coarsest_iterations(prm.beta, a0, coarsest_spacing_, coarsest_cells_,
                                  std::min(prm.cfl, prm.multigrid_coarsest_cfl));
}

Multigrid::~Multigrid() = default;

std::vector<Int3> Multigrid::coarse_sizes() const {
  std::vector<Int3> out;
  for (const auto& c : coarse_) out.push_back(c->grid->n());
  return out;
}

void inject_state(const FlowState& fine, FlowState& coarse) {
  const Grid& cg = coarse.p.grid();
  const Grid& fg = fine.p.grid();
  parallel_for_each(cg.owned(), [&](int i, int j, int k) {
    const auto oc = cg.offset(i, j, k), of = fg.offset(2 * i, 2 * j, 2 * k);
    for (int c = 0; c < 4; ++c) coarse[c].data()[oc] = fine[c].data()[of];
  });
}

void restrict_residual(const FlowState& fr, const NodeFlags& coarse_flags, FlowState& out) {
  const Grid& cg = out.p.grid();
  const Grid& fg = fr.p.grid();
  const std::ptrdiff_t s[3] = {fg.stride(0), fg.stride(1), fg.stride(2)};
  static constexpr double w[3] = {0.5, 1.0, 0.5};
  out.fill(0.0);
  parallel_for_each(cg.owned(), [&](int i, int j, int k) {
    const auto oc = cg.offset(i, j, k);
    if (!coarse_flags.is_fluid(oc)) return;
    const auto of = fg.offset(2 * i, 2 * j, 2 * k);
    for (int c = 0; c < 4; ++c) {
      const double* x = fr[c].data();
      double sum = 0.0;
      for (int b = -1; b <= 1; ++b)
        for (int a = -1; a <= 1; ++a)
          for (int e = -1; e <= 1; ++e) sum += w[e + 1] * w[a + 1] * w[b + 1] * x[of + e * s[0] + a * s[1] + b * s[2]];
      out[c].data()[oc] = sum;
    }
  });
}

void prolong_correction(const FlowState& dc, const NodeFlags& fine_flags, FlowState& fine) {
  const Grid& cg = dc.p.grid();
  const Grid& fg = fine.p.grid();
  const Box& ob = fg.owned();
  const double* __restrict mask = fine_flags.fluid_mask();
  // Fine node i sits on coarse node i/2 (even) or between (i-1)/2 and (i+1)/2 (odd).
  const auto coarse_base = [](int i) { return (i - (i & 1)) / 2; };  // exact for negative periodic ghosts too
  const int ic0 = coarse_base(ob.lo[0]);
  const int nc = coarse_base(ob.hi[0] - 1) + 2 - ic0;
  const int n = ob.extent(0);
  // Row by row: the coarse row (or the sum of the two or four rows the fine row lies between),
  // then the fine row from it, so that both loops run over contiguous memory.
  for_each_row(ob, [&](int j, int k) {
    const int jb = coarse_base(j), kb = coarse_base(k);
    const int rows_j = 1 + (j & 1), rows_k = 1 + (k & 1);
    const double on_node = 1.0 / (rows_j * rows_k), between = 0.5 * on_node;
    thread_local std::vector<double> line;
    line.resize(std::size_t(nc));
    double* __restrict t = line.data();
    const std::ptrdiff_t of = fg.offset(ob.lo[0], j, k);
    const double* __restrict fl = mask + of;
    const int parity = ob.lo[0] & 1;
    for (int c = 0; c < 4; ++c) {
      const double* x = dc[c].data();
      std::fill(t, t + nc, 0.0);
      for (int b = 0; b < rows_k; ++b)
        for (int a = 0; a < rows_j; ++a) {
          const double* __restrict xr = x + cg.offset(ic0, jb + a, kb + b);
          for (int i = 0; i < nc; ++i) t[i] += xr[i];
        }
      double* __restrict y = fine[c].data() + of;
      for (int i = 0; i < n; ++i) {
        const int ib = (i + parity) / 2;  // base of fine node ob.lo[0] + i, relative to ic0
        const double d = ((i + parity) & 1) != 0 ? between * (t[ib] + t[ib + 1]) : on_node * t[ib];
        y[i] = fl[i] != 0.0 ? y[i] + d : y[i];
      }
    }
  });
}

// A coarse fluid node whose two neighbours along one direction are both fixed (a body's IB or
// solid node on one side, a body or the domain boundary on the other) spans a gap one coarse
// cell wide, as under a sphere settling onto a wall. Central differences leave its own
// velocity out of its continuity equation along that direction, so its coarse correction is
// nearly decoupled from the flow and, prolonged, stalls the fine iteration (quick ten Cate
// E4: 145-200 pseudo iterations a solve instead of 57-66 once the gap is 2.5 coarse cells).
void freeze_pinched_nodes(NodeFlags& cf) {
  const Grid& cg = cf.grid();
  const auto fixed = [&](int i, int j, int k) {
    const NodeKind kind = cf(i, j, k);
    return kind != NodeKind::fluid && kind != NodeKind::exterior;
  };
  const auto body = [&](int i, int j, int k) {
    const NodeKind kind = cf(i, j, k);
    return kind == NodeKind::ib || kind == NodeKind::solid;
  };
  std::vector<Int3> pinched;
  for_each(cg.owned(), [&](int i, int j, int k) {
    if (cf(i, j, k) != NodeKind::fluid) return;
    for (int d = 0; d < 3; ++d) {
      const int e[3] = {d == 0, d == 1, d == 2};
      const int lo[3] = {i - e[0], j - e[1], k - e[2]}, hi[3] = {i + e[0], j + e[1], k + e[2]};
      if (fixed(lo[0], lo[1], lo[2]) && fixed(hi[0], hi[1], hi[2]) &&
          (body(lo[0], lo[1], lo[2]) || body(hi[0], hi[1], hi[2]))) {
        pinched.push_back({i, j, k});
        return;
      }
    }
  });
  make_ib(cf, pinched);
}

void Multigrid::restrict_flags(const FluidLevel& fine, const BoundaryConditions& bcs, bool freeze_gaps) {
  const NodeFlags* finer = &fine.flags;
  for (auto& c : coarse_) {
    NodeFlags& cf = c->level->flags;
    const Grid& cg = *c->grid;
    for_each(cg.owned(), [&](int i, int j, int k) {
      const NodeKind kind = (*finer)(2 * i, 2 * j, 2 * k);
      if (cf(i, j, k) != NodeKind::boundary && kind != NodeKind::boundary && kind != NodeKind::exterior)
        cf.set(i, j, k, kind, finer->region(finer->grid().offset(2 * i, 2 * j, 2 * k)));
    });
    cf.exchange();
    // Injection can put a coarse fluid node next to a coarse solid node, or next to a node of
    // another region of a two-sided body (the fine IB layer is thinner than a coarse cell): such
    // nodes become IB nodes of the coarse level, whose injected values stay fixed there (no
    // coarse-level reconstruction), so no coarse flux crosses a body.
    std::vector<Int3> promote;
    for_each(cg.owned(), [&](int i, int j, int k) {
      if (cf(i, j, k) != NodeKind::fluid) return;
      const std::uint8_t region = cf.region(cg.offset(i, j, k));
      for (int c3 = -1; c3 <= 1; ++c3)
        for (int b = -1; b <= 1; ++b)
          for (int a = -1; a <= 1; ++a) {
            const NodeKind kind = cf(i + a, j + b, k + c3);
            const bool other_region = kind != NodeKind::boundary && kind != NodeKind::exterior &&
                                      cf.region(cg.offset(i + a, j + b, k + c3)) != region;
            if (kind == NodeKind::solid || other_region) {
              promote.push_back({i, j, k});
              return;
            }
          }
    });
    make_ib(cf, promote);
    if (freeze_gaps) freeze_pinched_nodes(cf);
    c->level->flags_changed(bcs);
    finer = &cf;
  }
}

void Multigrid::begin_step(const FluidLevel& fine, const BoundaryConditions& bcs) {
  const FluidLevel* finer = &fine;
  for (auto& c : coarse_) {
    FluidLevel& lv = *c->level;
    inject_state(finer->qn, lv.qn);
    inject_state(finer->qnm1, lv.qnm1);
    lv.qn.exchange();
    lv.qnm1.exchange();
    lv.begin_step(bcs);
    finer = &lv;
  }
}

void Multigrid::correct(FluidLevel& fine, const FluidParams& prm, const BoundaryConditions& bcs,
                        const PseudoProblem& pb, int cycle_index) {
  if (coarse_.empty()) return;
  fine.residual(prm, pb, false, fine.r);
  FluidParams coarse = prm;
  coarse.eps2 = prm.multigrid_coarse_eps2;
  visit(0, fine, coarse, bcs, pb, cycle_index);
}

// One visit of coarse level l from the next finer level: FAS forcing, smoothing
// (and deeper visits, twice for a W-cycle), prolongation of the correction.
void Multigrid::visit(std::size_t l, FluidLevel& finer, const FluidParams& prm, const BoundaryConditions& bcs,
                      const PseudoProblem& pb, int cycle_index) {
  Coarse& c = *coarse_[l];
  FluidLevel& lv = *c.level;
  if (l > 0) finer.residual(prm, pb, false, finer.r);  // the finest level's own operator: correct()
  finer.r.exchange();
  inject_state(finer.q, lv.q);
  lv.apply_boundaries(bcs, pb);
  lv.q_start->copy_from(lv.q);
  lv.forcing->fill(0.0);
  lv.residual(prm, pb, false, lv.r);
  restrict_residual(finer.r, lv.flags, *lv.forcing);
  const std::uint8_t* kind = lv.flags.data();
  for (int comp = 0; comp < 4; ++comp) {
    double* f = (*lv.forcing)[comp].data();
    const double* r = lv.r[comp].data();
    for_index_chunks(lv.r[comp].size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t o = b; o < e; ++o) f[o] = kind[o] == std::uint8_t(NodeKind::fluid) ? f[o] - r[o] : 0.0;
    });
  }
  if (l + 1 < coarse_.size()) {
    for (int v = 0; v < cycle_index; ++v) {
      lv.runge_kutta_iteration(prm, bcs, pb, nullptr, nullptr);
      visit(l + 1, lv, prm, bcs, pb, cycle_index);
    }
  } else {
    // The coarsest level carries the smoothest pressure modes; with dt much shorter than its
    // cells' acoustic time they relax like a diffusion at a step ~ dt/h_coarse, which one
    // iteration a visit leaves unsolved on fine grids (docs/performance.md).
    const int iterations = coarsest_iterations(prm, pb);
    FluidParams coarsest = prm;
    if (iterations > 1) coarsest.cfl = std::min(prm.cfl, prm.multigrid_coarsest_cfl);
    for (int it = 0; it < iterations; ++it) lv.runge_kutta_iteration(coarsest, bcs, pb, nullptr, nullptr);
  }
  FlowState& dq = *c.correction;
  for (int comp = 0; comp < 4; ++comp) {
    double* d = dq[comp].data();
    const double* a = lv.q[comp].data();
    const double* b = (*lv.q_start)[comp].data();
    for_index_chunks(dq[comp].size(), [&](std::size_t lo, std::size_t hi) {
      for (std::size_t o = lo; o < hi; ++o) d[o] = a[o] - b[o];
    });
  }
  prolong_correction(dq, finer.flags, finer.q);
  finer.apply_boundaries(bcs, pb);
}

}  // namespace hibmpm
