#include "solid/mpm_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hibmpm {

MpmSolver::MpmSolver(MaterialPoints points, VolumeMaterial material, double rho0, const MpmParams& params)
    : pts_(std::move(points)), prm_(params), material_(material), rho0_(rho0) {
  update_stress();  // sigma consistent with the initial F
}

MpmSolver::MpmSolver(const SurfaceMesh& reference, MembraneLaw law, double areal_density, MembraneModel model,
                     const MpmParams& params)
    : prm_(params), membrane_(true), mlaw_(law), mmodel_(model), areal_density_(areal_density),
      tris_(reference.triangles) {
  // Lumped mass rho h0 sum(Delta S)/3 (NUMERICS §3.1); V0 holds the lumped reference area.
  const std::vector<double> a = vertex_areas(reference.vertices, reference.triangles);
  for (std::size_t i = 0; i < reference.vertices.size(); ++i) pts_.add(reference.vertices[i], areal_density * a[i], a[i]);
  if (model == MembraneModel::Triangles) {
    tri_membrane_ = TriangleMembrane(reference);
  } else {
    if (!std::holds_alternative<MembraneMooneyRivlin>(law))
      throw std::invalid_argument("MpmSolver: the edge membrane model needs the Mooney-Rivlin law");
    edge_membrane_ = EdgeMembrane(reference);
  }
}

void MpmSolver::step(double dt) {
  map_mass_to_grid();            // (1)
  map_momentum_to_grid();        // (2)
  compute_internal_force();      // (3)
  compute_external_force();      // (4)
  update_grid_velocity(dt);      // (5)
  map_velocity_to_points();      // (6)
  update_positions(dt);          // (7)
  if (membrane_) return;         // membranes: stretches come from the mesh (NUMERICS §3.4)
  map_displacement_to_grid(dt);  // (8)
  incremental_deformation_gradient();  // (9)
  total_deformation_gradient();  // (10)
  green_lagrange_strain();       // (11)
  update_stress();               // (12)
}

int MpmSolver::advance(double dt_fluid) {
  const int n = std::max(1, int(std::ceil(dt_fluid / stable_dt())));
  for (int i = 0; i < n; ++i) step(dt_fluid / n);
  return n;
}

double MpmSolver::stable_dt() const {
  double vmax = 0.0;
  for (const Vec3& v : pts_.v) vmax = std::max(vmax, v.norm());
  if (!membrane_) {
    const double M = std::visit([](const auto& m) { return m.p_wave_modulus(); }, material_);
    return prm_.cfl * prm_.h / (std::sqrt(M / rho0_) + vmax);
  }
  double lmin = prm_.h;
  for (const Tri& t : tris_)
    for (int e = 0; e < 3; ++e) lmin = std::min(lmin, (pts_.x[t[(e + 1) % 3]] - pts_.x[t[e]]).norm());
  const double Ks = std::visit([](const auto& m) { return m.area_modulus(); }, mlaw_);
  return prm_.cfl * lmin / (std::sqrt(Ks / areal_density_) + vmax);
}

// (1) Paper: m_i = sum_s m_s S_i(x_s^n). Re-fits the grid to the body first (NUMERICS §3.2) and
// caches S_i, grad S_i at the OLD positions for steps (2)-(9).
void MpmSolver::map_mass_to_grid() {
  const std::size_t n = pts_.size();
  grid_.fit(pts_.x, prm_.h, prm_.pad_cells, prm_.grid_anchor);
  st_.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    st_[s] = grid_.stencil(pts_.x[s]);
    for (int c = 0; c < 8; ++c) {
      const long i = st_[s].base + grid_.corner_offset(c);
      grid_.mass[i] += pts_.m[s] * st_[s].w[c];
      if (pts_.fixed[s] && st_[s].w[c] > 0.0) grid_.fixed[i] = 1;
    }
  }
}

// (2) Paper: m_i v_i = sum_s m_s v_s S_i. NUMERICS §3.3: store the momentum p_i and form
// v_i = p_i / m_i only where m_i > cutoff * max m_i (else v_i = 0). APIC adds m_s B_s grad S_i.
void MpmSolver::map_momentum_to_grid() {
  const bool apic = prm_.transfer == Transfer::Apic;
  for (std::size_t s = 0; s < pts_.size(); ++s)
    for (int c = 0; c < 8; ++c) {
      const long i = st_[s].base + grid_.corner_offset(c);
      Vec3 ps = st_[s].w[c] * pts_.v[s];
      if (apic) ps += pts_.B[s] * st_[s].dw[c];
      grid_.momentum[i] += pts_.m[s] * ps;
    }
  const double mmax = *std::max_element(grid_.mass.begin(), grid_.mass.end());
  const double cut = prm_.mass_cutoff * mmax;
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    grid_.active[i] = grid_.mass[i] > cut && grid_.mass[i] > 0.0;
    grid_.velocity[i] = grid_.active[i] ? Vec3(grid_.momentum[i] / grid_.mass[i]) : Vec3::Zero();
  }
}

// (3) Paper Eq. 20: f_i^int = -sum_s (m_s / rho_s) sigma_s grad S_i(x_s^n), with
// m_s / rho_s = V_s = V0_s det F_s (NUMERICS §3.3). Membranes (3a-3d): per-point mesh force
// (CST triangles or cotangent-weighted edge tensions, NUMERICS §3.4), spread with S_i.
void MpmSolver::compute_internal_force() {
  if (!membrane_) {
    for (std::size_t s = 0; s < pts_.size(); ++s) {
      const Mat3 Vsig = pts_.V0[s] * pts_.F[s].determinant() * pts_.sigma[s];
      for (int c = 0; c < 8; ++c) grid_.force[st_[s].base + grid_.corner_offset(c)] -= Vsig * st_[s].dw[c];
    }
    return;
  }
  fpt_.assign(pts_.size(), Vec3::Zero());
  if (mmodel_ == MembraneModel::Triangles)
    std::visit([&](const auto& law) { tri_membrane_.add_forces(law, pts_.x, fpt_); }, mlaw_);
  else
    edge_membrane_.add_forces(std::get<MembraneMooneyRivlin>(mlaw_), pts_.x, fpt_);
  for (std::size_t s = 0; s < pts_.size(); ++s)  // (3d)
    for (int c = 0; c < 8; ++c) grid_.force[st_[s].base + grid_.corner_offset(c)] += st_[s].w[c] * fpt_[s];
}

// (4) Paper Eqs. 21-23: f_i^ext = sum_s (f_s^ext + m_s b) S_i (NUMERICS §3.3), f_s^ext the
// caller's surface load; plus the membrane follower pressure p * (area vector)/3.
void MpmSolver::compute_external_force() {
  const bool pressurised = membrane_ && pressure_ != 0.0;
  if (pressurised) {
    fpt_.assign(pts_.size(), Vec3::Zero());
    add_pressure_forces(pts_.x, tris_, pressure_, fpt_);
  }
  for (std::size_t s = 0; s < pts_.size(); ++s) {
    Vec3 f = pts_.f_ext[s] + pts_.m[s] * prm_.gravity;
    if (pressurised) f += fpt_[s];
    for (int c = 0; c < 8; ++c) grid_.force[st_[s].base + grid_.corner_offset(c)] += st_[s].w[c] * f;
  }
}

// (5) Paper: v_i^L = v_i + dt f_i / m_i. NUMERICS §3.3 momentum form p_i^L = p_i + dt f_i on active
// nodes, grid BC p^L = 0 on nodes of fixed points; optional local damping (§3.6).
void MpmSolver::update_grid_velocity(double dt) {
  const double a = prm_.local_damping;
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    if (!grid_.active[i] || grid_.fixed[i]) {
      grid_.velocity_L[i] = Vec3::Zero();
      continue;
    }
    Vec3 f = grid_.force[i];
    if (a > 0.0) {
      const double vn = grid_.velocity[i].norm();
      if (vn > 0.0) f -= a * f.norm() * grid_.velocity[i] / vn;
    }
    grid_.velocity_L[i] = (grid_.momentum[i] + dt * f) / grid_.mass[i];
  }
}

// (6) Paper (FLIP): v_s += sum_i (v_i^L - v_i) S_i. NUMERICS §3.3: blend alpha FLIP + (1-alpha) PIC;
// or APIC: v_s = PIC, B_s = sum_i S_i v_i^L (x_i - x_s^n)^T.
void MpmSolver::map_velocity_to_points() {
  const bool apic = prm_.transfer == Transfer::Apic;
  const double alpha = prm_.flip;
  vpic_.resize(pts_.size());
  for (std::size_t s = 0; s < pts_.size(); ++s) {
    Vec3 pic = Vec3::Zero(), dv = Vec3::Zero();
    Mat3 Bs = Mat3::Zero();
    for (int c = 0; c < 8; ++c) {
      const long i = st_[s].base + grid_.corner_offset(c);
      pic += st_[s].w[c] * grid_.velocity_L[i];
      dv += st_[s].w[c] * (grid_.velocity_L[i] - grid_.velocity[i]);
      if (apic) Bs += st_[s].w[c] * grid_.velocity_L[i] * grid_.corner_minus_point(st_[s], c).transpose();
    }
    vpic_[s] = pic;
    if (pts_.fixed[s]) {
      pts_.v[s].setZero();
      pts_.B[s].setZero();
    } else if (apic) {
      pts_.v[s] = pic;
      pts_.B[s] = Bs;
    } else {
      pts_.v[s] = alpha * (pts_.v[s] + dv) + (1.0 - alpha) * pic;
    }
  }
}

// (7) Paper: x_s^{n+1} = x_s^n + dt sum_i v_i^L S_i(x_s^n) (as is).
void MpmSolver::update_positions(double dt) {
  for (std::size_t s = 0; s < pts_.size(); ++s)
    if (!pts_.fixed[s]) pts_.x[s] += dt * vpic_[s];
}

// (8) Paper: Delta u_i = sum_s Delta u_s S_i, which is not mass weighted. NUMERICS §3.3 MUSL remap:
// Delta u_i = dt sum_s m_s v_s^{n+1} S_i(x_s^n) / m_i; 0 on fixed nodes. The APIC affine part is
// left out on purpose: m_s B_s grad S_i does not vanish with S_i, so at small-mass nodes it gives
// Delta u_i ~ 1/m_i and spoils Delta F (seen as J < 0 in the spinning-body test).
void MpmSolver::map_displacement_to_grid(double dt) {
  for (std::size_t s = 0; s < pts_.size(); ++s)
    for (int c = 0; c < 8; ++c)
      grid_.displacement[st_[s].base + grid_.corner_offset(c)] += pts_.m[s] * st_[s].w[c] * pts_.v[s];
  for (std::size_t i = 0; i < grid_.size(); ++i)
    grid_.displacement[i] = (grid_.active[i] && !grid_.fixed[i]) ? Vec3(dt * grid_.displacement[i] / grid_.mass[i])
                                                                  : Vec3::Zero();
}

// (9) Paper: F_{s,n}^{n+1} = sum_i [G_i . Delta u_i + I] (typo). NUMERICS §3.3:
// Delta F_s = I + sum_i Delta u_i (x) grad S_i(x_s^n), gradients at the OLD positions.
void MpmSolver::incremental_deformation_gradient() {
  dF_.resize(pts_.size());
  for (std::size_t s = 0; s < pts_.size(); ++s) {
    Mat3 dF = Mat3::Identity();
    for (int c = 0; c < 8; ++c) dF += grid_.displacement[st_[s].base + grid_.corner_offset(c)] * st_[s].dw[c].transpose();
    dF_[s] = dF;
  }
}

// (10) Paper: F_{s,0}^{n+1} = Delta F_s F_{s,0}^n (left multiplication, as is).
void MpmSolver::total_deformation_gradient() {
  for (std::size_t s = 0; s < pts_.size(); ++s) pts_.F[s] = dF_[s] * pts_.F[s];
}

// (11) Paper: E = (F^T F - I)/2. Output only: the stress below is written in F (NUMERICS §3.3).
void MpmSolver::green_lagrange_strain() {
  for (std::size_t s = 0; s < pts_.size(); ++s) pts_.E[s] = 0.5 * (pts_.F[s].transpose() * pts_.F[s] - Mat3::Identity());
}

// (12) Paper: sigma = sigma(eps) with Eq. 10. NUMERICS §3.5: the boxed Cauchy stress of F
// (push-forward included); V_s = V0 det F is formed where needed.
void MpmSolver::update_stress() {
  std::visit(
      [&](const auto& law) {
        for (std::size_t s = 0; s < pts_.size(); ++s) pts_.sigma[s] = law.cauchy_stress(pts_.F[s]);
      },
      material_);
}

double MpmSolver::kinetic_energy() const { return hibmpm::kinetic_energy(pts_); }

double MpmSolver::strain_energy() const {
  if (membrane_) {
    if (mmodel_ != MembraneModel::Triangles) return 0.0;
    return std::visit([&](const auto& law) { return tri_membrane_.energy(law, pts_.x); }, mlaw_);
  }
  return std::visit(
      [&](const auto& law) {
        double e = 0.0;
        for (std::size_t s = 0; s < pts_.size(); ++s) e += pts_.V0[s] * law.energy(pts_.F[s]);
        return e;
      },
      material_);
}

Vec3 MpmSolver::linear_momentum() const { return hibmpm::linear_momentum(pts_); }

Vec3 MpmSolver::angular_momentum(const Vec3& about) const {
  Vec3 L = hibmpm::angular_momentum(pts_, about);
  if (prm_.transfer != Transfer::Apic) return L;
  // sum_i S_i (x_i - x_s) x B_s grad S_i = eps_abc B_cb, since sum_i (x_i - x_s) (x) grad S_i = I.
  for (std::size_t s = 0; s < pts_.size(); ++s) {
    const Mat3& B = pts_.B[s];
    L += pts_.m[s] * Vec3(B(2, 1) - B(1, 2), B(0, 2) - B(2, 0), B(1, 0) - B(0, 1));
  }
  return L;
}

}  // namespace hibmpm
