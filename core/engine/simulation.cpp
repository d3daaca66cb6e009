#include "engine/simulation.hpp"

#include "engine/contact_coupling.hpp"
#include "engine/flush_denormals.hpp"
#include "engine/general_simulation.hpp"
#include "engine/rail_system.hpp"
#include "engine/static_equilibrium.hpp"
#include "engine/step_failure.hpp"
#include "foundation/law_host.hpp"
#include "vehicle/static_state.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <vector>

namespace trackdyn::engine {

namespace {
// Four doubles as one AVX2 vector (GCC/clang vector extension); unaligned loads and stores by
// memcpy (an under-aligned vector typedef is GCC-only).
using v4 = double __attribute__((vector_size(32)));
inline v4 load4(const double* p) {
  v4 r;
  __builtin_memcpy(&r, p, sizeof r);
  return r;
}
inline void store4(double* p, v4 x) { __builtin_memcpy(p, &x, sizeof x); }
inline v4 abs4(v4 x) { return x < 0.0 ? -x : x; }
inline v4 max4(v4 x, v4 y) { return x > y ? x : y; }
/// The largest lane; NaN if `poison` (sum of |x| * 0 over the values seen) is not zero.
inline double reduce_max(v4 m, v4 poison) {
  if (poison[0] + poison[1] + poison[2] + poison[3] != 0.0) return std::numeric_limits<double>::quiet_NaN();
  return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

}  // namespace

struct Simulation::Impl {
  // sizes
  std::size_t n = 0, nv = 0, nc = 0, nodes = 0;
  // linear rail matrices
  solver::SymmetricBandMatrix K, M, C, Khat, A;
  // History r_hat = M hm + C hc, hm = a0 u + a2 v + a3 a, hc = a1 u + a4 v + a5 a (Newmark).
  solver::BandOperator Mop, Cop;
  std::span<double> hm, hc;
  // Newmark's linear maps as coefficients (from integrator::ImplicitCoefficients, schemes.hpp):
  //   a' = fa[0] u' + fa[1] u + fa[2] v + fa[3] a,  v' = fv[0] u' + ...   (finish)
  //   hm = hm_c[0] u + hm_c[1] v + hm_c[2] a,  hc likewise                 (history)
  //   p = pc[0] u + pc[1] v + pc[2] a (predictor),  vbase = vb_c[0] u + ... (trial velocity)
  std::array<double, 4> fa{}, fv{};
  std::array<double, 3> hm_c{}, hc_c{}, pc{}, vb_c{};
  std::vector<char> constrained;
  std::vector<std::size_t> constrained_list;
  std::unique_ptr<solver::SpdSolver> solver;
  integrator::ImplicitCoefficients ic;  // Newmark (beta, gamma) of the setup
  // Nodal supports: one law host per stretch of nodes with one law (engine/rail_system.hpp's
  // nodal_partition; a single segment for a uniform foundation), in node order.
  struct Segment {
    foundation::LawHost host;
    std::size_t first = 0, count = 0;
    Segment(std::shared_ptr<const plugin::LawInstance> law, std::vector<double> lengths, std::size_t at)
        : host(std::move(law), std::move(lengths)), first(at), count(host.size()) {}
  };
  std::vector<Segment> seg;
  std::vector<double> force_all;  // every node's support force for the recorders (several segments)
  std::vector<std::pair<std::size_t, std::size_t>> constrained_slot;  // (segment, point) of fixed w DOFs
  std::vector<double> kref;                                           // tangent used in A (per node)
  // rail state and work vectors
  // The eight O(n) state and work vectors, carved from one arena (see the constructor).
  std::vector<double> arena;
  std::span<double> u, v, a, uk, d0, rhs_hist;
  // vehicle
  Eigen::MatrixXd Mv, Cv, Kv, Avv, Avv_inv;
  Eigen::VectorXd Q, z, zd, zdd, zk, rv, z_new, zfree, zhm, zhc;
  // contacts
  std::vector<vehicle::ContactPoint> points;
  std::vector<std::size_t> contact_dof;
  std::vector<std::size_t> base;             // first rail DOF of the element under each wheel
  std::vector<std::array<double, 4>> shape;  // B_j entries on that element (constraints zeroed)
  std::vector<char> on_rail;
  std::vector<std::vector<double>> Y;  // A^{-1} B_j
  ContactCoupling coupling;            // the lambda solve (engine/contact_coupling.hpp)
  std::vector<double> contact_force, contact_position, contact_rail_w;
  std::vector<double> force_position, force_value;  // the point forces (SimulationSetup::forces) now
  std::vector<double> winkler_k, winkler_c;  // a varying continuous foundation at the nodes (recorders)
  // Irregularity r_j of this step (m, > 0 opens the gap; all zero when the setup has none):
  // every compression below is z_j - B_j d - r_j.
  std::vector<double> rough;
  std::vector<std::size_t> y_lo, y_hi;  // non-zero window of each Y_j
  // Columns of A^{-1} (modified Newton): Y_j = sum_q N_q A^{-1} e_{b+q} assembled from them;
  // each column is kept between its first and last entry above 1e-17 of its largest, a
  // truncation below rounding (A is dominated by a0 M, whose inverse decays geometrically).
  bool local_columns = false;
  std::vector<std::size_t> col_lo, col_off;
  std::vector<std::size_t> col_len;
  std::vector<double> col_val;
  // A-posteriori acceptance without a solve (see run()).
  bool bound_test = false;
  double inv_norm_w = 0.0;      // max_i sum_{j in w-DOFs} |A^{-1}_ij|
  double contact_factor = 1.0;  // 1 + sum_j ||B_j||_1 bound of the contact coupling
  std::vector<double> f_prev, u_prev_w;
  double umax_committed = 0.0;  // max |u|, |z| of the committed state
  std::vector<double> vbase;    // per support: trial velocity = a1 w + vbase (this step)

  // ---- the step's O(n) passes, fused (every vector is read once or twice per step) -----------

  /// Commit uk as u_{n+1} (when `commit`: v, a from the integrator's update, u <- uk), then
  /// prepare the next step from (u, v, a): history vectors hm, hc, the predictor in uk (0 on
  /// constrained DOFs), the supports' velocity base and, for the law, its first trial point.
  /// Returns max(|u|) over the rail, NaN if any u is not finite.
  template <bool Commit>
  double commit_and_prepare(double a1) {
    if (seg.empty()) return prepare_range<Commit, false>(0, n, nullptr, nullptr, 0, a1);
    double m = 0.0;
    bool finite = true;
    for (auto& sg : seg) {
      const double r = prepare_range<Commit, true>(2 * sg.first, 2 * (sg.first + sg.count),
                                                   sg.host.u().data(), sg.host.v().data(), sg.first, a1);
      finite = finite && !std::isnan(r);
      m = std::max(m, r);
    }
    // Constrained DOFs stay at rest: the supports there see no deflection.
    for (const auto& [g, k] : constrained_slot) {
      seg[g].host.u()[k] = 0.0;
      seg[g].host.v()[k] = vbase[seg[g].first + k];
    }
    return finite ? m : std::numeric_limits<double>::quiet_NaN();
  }
  /// The pass over DOFs [begin, end) (whole nodes); `hu`, `hv` the supports' inputs of the nodes
  /// from `first` on (Supports only).
  template <bool Commit, bool Supports>
  double prepare_range(std::size_t begin, std::size_t end, double* __restrict hu, double* __restrict hv,
                       std::size_t first, double a1) {
    double* __restrict U = u.data();
    double* __restrict V = v.data();
    double* __restrict Acc = a.data();
    double* __restrict UK = uk.data();
    double* __restrict HM = hm.data();
    double* __restrict HC = hc.data();
    double* __restrict vb = Supports ? vbase.data() : nullptr;
    // Coefficients in locals: read through `this`, GCC reloads them after every store.
    const double fa0 = fa[0], fa1 = fa[1], fa2 = fa[2], fa3 = fa[3];
    const double fv0 = fv[0], fv1 = fv[1], fv2 = fv[2], fv3 = fv[3];
    const double hm0 = hm_c[0], hm1 = hm_c[1], hm2 = hm_c[2], hc0 = hc_c[0], hc1 = hc_c[1], hc2 = hc_c[2];
    const double pc0 = pc[0], pc1 = pc[1], pc2 = pc[2], vb0 = vb_c[0], vb1 = vb_c[1], vb2 = vb_c[2];
    v4 m = {0.0, 0.0, 0.0, 0.0}, poison = m;
    // DOFs k (and, for a w DOF, its node k / 2) one at a time; the loop below does four DOFs
    // (two nodes: lanes 0 and 2 are w DOFs) per iteration with the same arithmetic.
    auto dof = [&](std::size_t k) {
      double un = U[k], vn = V[k], an = Acc[k];
      if constexpr (Commit) {
        const double u_new = UK[k];
        const double a_new = fa0 * u_new + fa1 * un + fa2 * vn + fa3 * an;
        vn = fv0 * u_new + fv1 * un + fv2 * vn + fv3 * an;
        an = a_new;
        un = u_new;
        U[k] = un;
        V[k] = vn;
        Acc[k] = an;
      }
      HM[k] = hm0 * un + hm1 * vn + hm2 * an;
      HC[k] = hc0 * un + hc1 * vn + hc2 * an;
      const double pred = pc0 * un + pc1 * vn + pc2 * an;
      UK[k] = pred;
      if (Supports && k % 2 == 0) {
        const double base_velocity = vb0 * un + vb1 * vn + vb2 * an;
        vb[k / 2] = base_velocity;
        hu[k / 2 - first] = pred;
        hv[k / 2 - first] = a1 * pred + base_velocity;
      }
      const double au = std::abs(un);
      poison[0] += au * 0.0;
      m[0] = au > m[0] ? au : m[0];
    };
    std::size_t i = begin;
    for (; i + 4 <= end; i += 4) {
      v4 un = load4(U + i), vn = load4(V + i), an = load4(Acc + i);
      if constexpr (Commit) {
        const v4 u_new = load4(UK + i);
        const v4 a_new = fa0 * u_new + fa1 * un + fa2 * vn + fa3 * an;
        vn = fv0 * u_new + fv1 * un + fv2 * vn + fv3 * an;
        an = a_new;
        un = u_new;
        store4(U + i, un);
        store4(V + i, vn);
        store4(Acc + i, an);
      }
      store4(HM + i, hm0 * un + hm1 * vn + hm2 * an);
      store4(HC + i, hc0 * un + hc1 * vn + hc2 * an);
      const v4 pred = pc0 * un + pc1 * vn + pc2 * an;
      store4(UK + i, pred);
      if constexpr (Supports) {
        const v4 base_velocity = vb0 * un + vb1 * vn + vb2 * an;
        const v4 velocity = a1 * pred + base_velocity;
        const std::size_t node = i / 2, local = node - first;
        vb[node] = base_velocity[0];
        vb[node + 1] = base_velocity[2];
        hu[local] = pred[0];
        hu[local + 1] = pred[2];
        hv[local] = velocity[0];
        hv[local + 1] = velocity[2];
      }
      const v4 au = abs4(un);
      poison += au * 0.0;
      m = max4(m, au);
    }
    for (; i < end; ++i) dof(i);
    // Constrained DOFs stay at rest (u = v = a = 0 there already; this only guards rounding).
    for (const auto d : constrained_list)
      if (d >= begin && d < end) UK[d] = 0.0;
    return reduce_max(m, poison);
  }

  /// d0 = r_hat + (k_ref uk - f) on the support DOFs, 0 on constrained DOFs. `d0_is_r_hat`: d0
  /// already holds r_hat (the first iteration: the history product wrote it there too).
  void assemble_rhs(bool d0_is_r_hat) {
    const double* __restrict R = rhs_hist.data();
    double* __restrict D = d0.data();
    if (!d0_is_r_hat) std::copy(rhs_hist.begin(), rhs_hist.end(), d0.begin());
    for (const auto& sg : seg) {
      const double* __restrict f = sg.host.force().data();
      const double* __restrict kr = kref.data() + sg.first;
      const double* __restrict UK = uk.data() + 2 * sg.first;
      const double* __restrict Rs = R + 2 * sg.first;
      double* __restrict Ds = D + 2 * sg.first;
      const std::size_t count = sg.count;
      for (std::size_t k = 0; k < count; ++k) Ds[2 * k] = Rs[2 * k] + (kr[k] * UK[2 * k] - f[k]);
    }
    for (auto d : constrained_list) D[d] = 0.0;
  }

  /// After a solve: returns max |d0 - uk| (NaN if not finite); keeps this iterate's forces and
  /// support displacements for the a-posteriori bound; sets the law's next trial point to d0.
  double after_solve(double a1) {
    const double* __restrict D = d0.data();
    const double* __restrict UK = uk.data();
    const std::size_t size = n;
    // Two accumulators of each kind: one would chain every iteration on its add's latency.
    v4 m = {0.0, 0.0, 0.0, 0.0}, poison = m, m2 = m, poison2 = m;
    std::size_t i = 0;
    for (; i + 8 <= size; i += 8) {
      const v4 e = abs4(load4(D + i) - load4(UK + i)), e2 = abs4(load4(D + i + 4) - load4(UK + i + 4));
      poison += e * 0.0;
      poison2 += e2 * 0.0;
      m = max4(m, e);
      m2 = max4(m2, e2);
    }
    m = max4(m, m2);
    poison += poison2;
    for (; i + 4 <= size; i += 4) {
      const v4 e = abs4(load4(D + i) - load4(UK + i));
      poison += e * 0.0;
      m = max4(m, e);
    }
    for (; i < size; ++i) {
      const double e = std::abs(D[i] - UK[i]);
      poison[0] += e * 0.0;
      m[0] = e > m[0] ? e : m[0];
    }
    for (auto& sg : seg) {
      const double* __restrict f = sg.host.force().data();
      const double* __restrict vb = vbase.data() + sg.first;
      const double* __restrict Ds = D + 2 * sg.first;
      const double* __restrict UKs = UK + 2 * sg.first;
      double* __restrict hu = sg.host.u().data();
      double* __restrict hv = sg.host.v().data();
      const std::size_t count = sg.count;
      if (bound_test) {
        double* __restrict fp = f_prev.data() + sg.first;
        double* __restrict up = u_prev_w.data() + sg.first;
        for (std::size_t k = 0; k < count; ++k) {
          fp[k] = f[k];
          up[k] = UKs[2 * k];
        }
      }
      for (std::size_t k = 0; k < count; ++k) {
        hu[k] = Ds[2 * k];
        hv[k] = a1 * Ds[2 * k] + vb[k];
      }
    }
    return reduce_max(m, poison);
  }

  /// kref = max(0, dF/du + a1 dF/dv) of the supports' last evaluation, per node.
  void set_reference_tangent() {
    for (const auto& sg : seg)
      for (std::size_t k = 0; k < sg.count; ++k)
        kref[sg.first + k] = std::max(0.0, sg.host.dfdu()[k] + ic.damping * sg.host.dfdv()[k]);
  }
  /// Every segment's law at its trial point: the failing segment, or -1.
  long evaluate_supports(double dt) {
    for (std::size_t g = 0; g < seg.size(); ++g)
      if (seg[g].host.evaluate(dt) != TD_OK) return static_cast<long>(g);
    return -1;
  }
  /// The accepted support forces of every node, for the recorders (several segments).
  void gather_support_forces() {
    if (seg.size() < 2) return;
    for (const auto& sg : seg)
      std::copy(sg.host.force().begin(), sg.host.force().end(),
                force_all.begin() + static_cast<std::ptrdiff_t>(sg.first));
  }
  /// The supports as links to the ground (the static solve's view of them).
  std::vector<StaticLinks> support_links() {
    std::vector<StaticLinks> links;
    for (auto& sg : seg) {
      StaticLinks l;
      l.host = &sg.host;
      for (std::size_t k = 0; k < sg.count; ++k) {
        l.p.push_back(2 * (sg.first + k));
        l.q.push_back(ground_dof);
      }
      l.where = "nodal foundation: ";
      links.push_back(std::move(l));
    }
    return links;
  }
  /// The state at t = 0 other than rest (engine/static_equilibrium.hpp), with the supports' tangent
  /// at that state in kref. s0: the vehicle's load factor at t = 0.
  void initial_state(const SimulationSetup& su, double s0) {
    const auto kind = su.initial.kind;
    if (kind == InitialKind::rest) {
      // At rest; point forces already on at t = 0 accelerate the rail: M a(0) = F(0).
      bool loaded = false;
      std::vector<RailPoint> pts;
      std::vector<double> f0;
      for (const auto& f : su.forces) {
        loaded = loaded || f.force[0] != 0.0;
        pts.push_back(rail_point(su.track, f.start_position, constrained, {}));
        f0.push_back(f.force[0]);
      }
      if (!loaded) return;
      const std::vector<double> rest(n, 0.0);
      const auto acc = initial_acceleration(M, K, C, constrained_list, pts, f0, rest, rest, {});
      std::copy(acc.begin(), acc.end(), a.begin());
      return;
    }
    const auto& tm = su.track;
    std::vector<StaticLinks> links = support_links();
    std::vector<RailPoint> wheels, points_f;
    std::vector<double> forces_0;
    for (std::size_t j = 0; j < nc; ++j)
      wheels.push_back(rail_point(tm, points[j].start_position, constrained, {}));
    for (const auto& f : su.forces) {
      points_f.push_back(rail_point(tm, f.start_position, constrained, {}));
      forces_0.push_back(f.force[0]);
    }
    const auto nvi = static_cast<Eigen::Index>(nv);
    std::vector<std::size_t> wheel_dofs(contact_dof);
    if (kind == InitialKind::static_equilibrium) {
      StaticProblem p;
      p.stiffness = &K;
      p.constrained = constrained_list;
      p.links = links;
      p.vehicle = su.vehicle.get();
      p.load_factor = s0;
      p.contacts = wheels;
      p.irregularity = rough;
      p.forces = points_f;
      p.force = forces_0;
      p.contact = su.contact;
      p.relax_dt = su.initial.relax_dt;
      const StaticSolution sol = solve_static(p);
      std::copy(sol.q.begin(), sol.q.end(), u.begin());
      z = sol.z;
      contact_force = sol.contact_force;
    } else {
      if (su.initial.u.size() != n || su.initial.v.size() != n)
        throw std::invalid_argument("simulation: the given initial fields need one value per rail DOF");
      for (std::size_t i = 0; i < n; ++i) {
        u[i] = constrained[i] ? 0.0 : su.initial.u[i];
        v[i] = constrained[i] ? 0.0 : su.initial.v[i];
      }
      relax_links(links, u, su.initial.relax_dt, 10);
      std::vector<double> zw(nc);
      for (std::size_t j = 0; j < nc; ++j) zw[j] = rail_deflection(u, wheels[j]) + rough[j];
      if (nv) z = vehicle::suspension_equilibrium(Kv, s0 * Q, wheel_dofs, zw);
    }
    zd = Eigen::VectorXd::Zero(nvi);
    if (nv) {
      Eigen::VectorXd r = s0 * Q - Kv * z;
      for (std::size_t j = 0; j < nc; ++j) r[static_cast<Eigen::Index>(contact_dof[j])] -= contact_force[j];
      zdd = Mv.ldlt().solve(r);
    }
    zk = rv = z_new = zfree = z;
    for (std::size_t j = 0; j < nc; ++j) contact_rail_w[j] = rail_deflection(u, wheels[j]);
    // The supports at the initial state: their force (the step-0 view), their tangent (for A).
    for (auto& sg : seg) {
      for (std::size_t k = 0; k < sg.count; ++k) {
        sg.host.u()[k] = u[2 * (sg.first + k)];
        sg.host.v()[k] = v[2 * (sg.first + k)];
      }
      if (sg.host.evaluate(su.dt) != TD_OK)
        throw failure::law_failed_at_start(sg.host, "", "at the initial state");
    }
    set_reference_tangent();
    gather_support_forces();
    std::fill(a.begin(), a.end(), 0.0);
    if (kind == InitialKind::given) {
      // Consistent initial acceleration: M a(0) = F(0) - K u - C v - f(u, v).
      std::vector<double> f_links(seg.empty() ? 0 : n, 0.0);
      for (const auto& sg : seg)
        for (std::size_t k = 0; k < sg.count; ++k) f_links[2 * (sg.first + k)] = sg.host.force()[k];
      const auto acc = initial_acceleration(M, K, C, constrained_list, points_f, forces_0, u, v, f_links);
      std::copy(acc.begin(), acc.end(), a.begin());
    }
  }

  double dot_B(std::size_t j, std::span<const double> x) const {
    const auto& s = shape[j];
    const std::size_t b = base[j];
    return s[0] * x[b] + s[1] * x[b + 1] + s[2] * x[b + 2] + s[3] * x[b + 3];
  }
  void fill_B(std::size_t j) {
    auto& y = Y[j];
    std::fill(y.begin(), y.end(), 0.0);
    if (!on_rail[j]) return;
    for (std::size_t q = 0; q < 4; ++q) y[base[j] + q] = shape[j][q];
  }
  /// Solve A d = rhs (in place in `d`) and, when `with_Y`, A Y_j = B_j for every wheel; the first
  /// wheel's solve is fused with d's.
  void solve(std::span<double> d, bool with_Y) {
    if (!with_Y) {
      solver->solve_in_place(d);
      return;
    }
    if (local_columns) {
      solver->solve_in_place(d);
      for (std::size_t j = 0; j < nc; ++j) {
        auto& y = Y[j];
        for (std::size_t i = y_lo[j]; i < y_hi[j]; ++i) y[i] = 0.0;
        y_lo[j] = n;
        y_hi[j] = 0;
        if (!on_rail[j]) {
          y_lo[j] = 0;
          continue;
        }
        for (std::size_t q = 0; q < 4; ++q) {
          const double w = shape[j][q];
          if (w == 0.0) continue;
          const std::size_t c = base[j] + q;
          const double* col = col_val.data() + col_off[c];
          const std::size_t lo = col_lo[c];
          for (std::size_t i = 0; i < col_len[c]; ++i) y[lo + i] += w * col[i];
          y_lo[j] = std::min(y_lo[j], lo);
          y_hi[j] = std::max(y_hi[j], lo + col_len[c]);
        }
        if (y_lo[j] > y_hi[j]) y_lo[j] = y_hi[j] = 0;
      }
    } else {
      for (std::size_t j = 0; j < nc; ++j) fill_B(j);
      if (nc == 0) {
        solver->solve_in_place(d);
      } else {
        solver->solve_in_place(d, Y[0]);
        for (std::size_t j = 1; j < nc; ++j) solver->solve_in_place(Y[j]);
      }
      for (std::size_t j = 0; j < nc; ++j) {
        y_lo[j] = 0;
        y_hi[j] = n;
      }
    }
    auto& G = coupling.coupling_matrix();
    for (std::size_t i = 0; i < nc; ++i)
      for (std::size_t j = 0; j < nc; ++j)
        G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = on_rail[i] ? dot_B(i, Y[j]) : 0.0;
  }
  /// B_j . x for every contact into `out` (0 off the rail: B_j is zero there).
  void rail_at_contacts(std::span<const double> x, std::span<double> out) const {
    for (std::size_t j = 0; j < nc; ++j) out[j] = on_rail[j] ? dot_B(j, x) : 0.0;
  }
};

Simulation::Simulation(SimulationSetup setup) : setup_(std::move(setup)), impl_(std::make_unique<Impl>()) {
  if (setup_.solver.general_engine || !needs_general_engine(setup_).empty()) {
    general_ = std::make_unique<GeneralSimulation>(setup_);
    return;
  }
  Impl& s = *impl_;
  const auto& tm = setup_.track;
  const auto& mesh = tm.mesh;
  if (!setup_.vehicle) throw std::invalid_argument("simulation: no vehicle");
  s.n = mesh.dofs();
  s.nodes = mesh.nodes();
  {
    integrator::SchemeChoice newmark;  // (the fast engine runs Newmark only)
    newmark.beta = setup_.newmark_beta;
    newmark.gamma = setup_.newmark_gamma;
    s.ic = integrator::implicit_coefficients(newmark, setup_.dt);
  }

  auto rail = assemble_rail_system(tm);
  s.K = std::move(rail.K);
  s.M = std::move(rail.M);
  s.C = std::move(rail.C);
  s.constrained.assign(s.n, 0);
  s.constrained_list = rail.constrained;
  for (auto d : rail.constrained) s.constrained[d] = 1;

  s.Mop = solver::BandOperator(s.M);
  s.Cop = solver::BandOperator(s.C);
  {
    // The step's linear maps (see Impl): a' = acc_du (u' - u) + acc_v v + acc_a a, and so on.
    const auto& c = s.ic;
    s.fa = {c.acc_du, -c.acc_du, c.acc_v, c.acc_a};
    s.fv = {c.vel_du, -c.vel_du, c.vel_v, c.vel_a};
    s.hm_c = {c.m_u, c.m_v, c.m_a};
    s.hc_c = {c.c_u, c.c_v, c.c_a};
    s.pc = {1.0, c.pred_v, c.pred_a};
    s.vb_c = {-c.vel_du, c.vel_v, c.vel_a};
  }
  s.Khat = s.K;
  s.Khat.add_scaled(s.ic.mass, s.M);
  s.Khat.add_scaled(s.ic.damping, s.C);

  s.kref.assign(s.nodes, 0.0);
  for (const auto& g : nodal_partition(tm)) {
    std::vector<double> lengths(g.count);
    for (std::size_t k = 0; k < g.count; ++k) lengths[k] = mesh.tributary_length(g.first + k);
    auto& sg = s.seg.emplace_back(g.law, std::move(lengths), g.first);
    sg.host.set_unilateral(tm.unilateral_supports);
    if (g.shift_a != 1.0 || g.shift_b != 1.0) sg.host.set_temperature_shift(g.shift_a, g.shift_b);
  }
  if (!s.seg.empty()) {
    // Reference tangent: the law at rest from its virgin state.
    for (auto& sg : s.seg) {
      std::fill(sg.host.u().begin(), sg.host.u().end(), 0.0);
      std::fill(sg.host.v().begin(), sg.host.v().end(), 0.0);
      if (sg.host.evaluate(setup_.dt) != TD_OK) throw failure::law_failed_at_start(sg.host, "", "at rest");
    }
    s.set_reference_tangent();
    s.vbase.assign(s.nodes, 0.0);
    if (s.seg.size() > 1) {
      s.force_all.assign(s.nodes, 0.0);
      s.gather_support_forces();
    }
    for (const auto d : s.constrained_list) {
      if (d % 2 != 0) continue;
      for (std::size_t g = 0; g < s.seg.size(); ++g)
        if (d / 2 >= s.seg[g].first && d / 2 < s.seg[g].first + s.seg[g].count)
          s.constrained_slot.emplace_back(g, d / 2 - s.seg[g].first);
    }
  }

  {
    // The step's passes stream these eight vectors side by side. Each starts on its own 64-byte
    // line offset modulo 4 KiB (a stride of a multiple of 4 KiB plus k cache lines), so that
    // loads of one and stores of another never alias in the 4 KiB store-forwarding check, which
    // otherwise costs ~15 % of the linear passage depending on where malloc put them.
    const std::size_t page = 512, stride = (s.n + page - 1) / page * page + 8;  // doubles
    s.arena.assign(8 * stride + 8, 0.0);
    double* base = s.arena.data();
    base += (8 - (reinterpret_cast<std::uintptr_t>(base) / sizeof(double)) % 8) % 8;  // 64-byte aligned
    std::size_t k = 0;
    for (auto* vec : {&s.u, &s.v, &s.a, &s.uk, &s.d0, &s.rhs_hist, &s.hm, &s.hc})
      *vec = std::span<double>(base + stride * k++, s.n);
  }

  const auto& veh = *setup_.vehicle;
  s.nv = veh.dofs();
  s.Mv = veh.mass();
  s.Cv = veh.damping();
  s.Kv = veh.stiffness();
  s.Q = veh.external_force();
  s.Avv = s.Kv + s.ic.mass * s.Mv + s.ic.damping * s.Cv;
  s.Avv_inv = s.nv ? Eigen::MatrixXd(s.Avv.inverse()) : Eigen::MatrixXd(0, 0);
  if (!setup_.load_factor.empty() && setup_.load_factor.size() != setup_.steps + 1)
    throw std::invalid_argument("simulation: load_factor needs steps + 1 samples");
  const double s0 = setup_.load_factor.empty() ? 1.0 : setup_.load_factor[0];
  // At rest with the suspension in static equilibrium and the wheels at z = 0 (no contact
  // compression yet): z(0) = initial_displacement(), Mv z''(0) = Q - Kv z(0).
  s.z = veh.initial_displacement();
  if (static_cast<std::size_t>(s.z.size()) != s.nv)
    throw std::invalid_argument("simulation: the vehicle's initial displacement has the wrong size");
  if (!setup_.load_factor.empty()) s.z *= s0;  // the suspension's equilibrium under s(0) Q
  s.zd = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.nv));
  s.zdd = s.nv ? Eigen::VectorXd(s.Mv.ldlt().solve(s0 * s.Q - s.Kv * s.z)) : Eigen::VectorXd(0);
  s.zk = s.z;
  s.rv = s.z;
  s.z_new = s.z;
  s.zfree = s.z;
  s.zhm = s.z;
  s.zhc = s.z;

  s.points = veh.contact_points();
  s.nc = s.points.size();
  s.contact_dof.resize(s.nc);
  for (std::size_t j = 0; j < s.nc; ++j) s.contact_dof[j] = s.points[j].dof;
  s.base.assign(s.nc, 0);
  s.shape.assign(s.nc, {0, 0, 0, 0});
  s.on_rail.assign(s.nc, 0);
  s.Y.assign(s.nc, std::vector<double>(s.n, 0.0));
  s.coupling.setup(setup_, s.contact_dof, s.Avv_inv);
  s.contact_force.assign(s.nc, 0.0);
  s.contact_position.assign(s.nc, 0.0);
  s.contact_rail_w.assign(s.nc, 0.0);
  s.rough.assign(s.nc, 0.0);
  if (!setup_.contact_irregularity.empty())
    for (std::size_t j = 0; j < s.nc; ++j) s.rough[j] = setup_.contact_irregularity[j][0];
  for (std::size_t j = 0; j < s.nc; ++j) s.contact_position[j] = s.points[j].start_position;
  check_forces(setup_);
  s.force_position.assign(setup_.forces.size(), 0.0);
  s.force_value.assign(setup_.forces.size(), 0.0);
  for (std::size_t k = 0; k < setup_.forces.size(); ++k) {
    s.force_position[k] = setup_.forces[k].start_position;
    s.force_value[k] = setup_.forces[k].force[0];
  }
  s.initial_state(setup_, s0);

  s.A = s.Khat;
  for (std::size_t i = 0; i < s.nodes; ++i) s.A.add(2 * i, 2 * i, s.kref[i]);
  for (auto d : s.constrained_list) s.A.set_identity_row(d);
  s.solver = solver::make_spd_solver(setup_.solver.linear_solver);
  s.solver->factor(s.A);
  s.y_lo.assign(s.nc, 0);
  s.y_hi.assign(s.nc, s.n);

  if (!setup_.solver.full_newton) {
    // Columns of A^{-1}: n solves once (A is fixed), kept in their non-negligible windows.
    s.local_columns = true;
    s.col_lo.resize(s.n);
    s.col_off.resize(s.n);
    s.col_len.resize(s.n);
    std::vector<double> x(s.n);
    for (std::size_t c = 0; c < s.n; ++c) {
      std::fill(x.begin(), x.end(), 0.0);
      x[c] = 1.0;
      if (!s.constrained[c]) s.solver->solve_in_place(x);
      double xmax = 0.0, wsum = 0.0;
      for (std::size_t i = 0; i < s.n; ++i) {
        xmax = std::max(xmax, std::abs(x[i]));
        if (i % 2 == 0 && !s.constrained[i]) wsum += std::abs(x[i]);
      }
      // Symmetric A: row sums = column sums. Constrained DOFs carry no residual (R = 0 there).
      if (!s.constrained[c]) s.inv_norm_w = std::max(s.inv_norm_w, wsum);
      std::size_t lo = 0, hi = s.n;
      while (lo < hi && std::abs(x[lo]) <= 1e-17 * xmax) ++lo;
      while (hi > lo && std::abs(x[hi - 1]) <= 1e-17 * xmax) --hi;
      if (!s.local_columns) continue;  // over budget: only the norm is still needed
      // Budget: the columns decay fast when a0 M dominates A (small dt); if they do not, keeping
      // them would cost O(n^2) memory, so fall back to one extra solve per step for Y.
      if (s.col_val.size() + (hi - lo) > setup_.solver.column_budget) {
        s.local_columns = false;
        std::vector<double>().swap(s.col_val);
        continue;
      }
      s.col_lo[c] = lo;
      s.col_len[c] = hi - lo;
      s.col_off[c] = s.col_val.size();
      s.col_val.insert(s.col_val.end(), x.begin() + static_cast<std::ptrdiff_t>(lo),
                       x.begin() + static_cast<std::ptrdiff_t>(hi));
    }
    s.y_hi.assign(s.nc, s.local_columns ? 0 : s.n);
    if (!s.seg.empty() && setup_.contact.kind == contact::ContactKind::linear) {
      s.bound_test = true;
      // |B_j . x| <= (|N1| + |N3| + |N2| + |N4|) ||x||_inf <= (1 + h/4) ||x||_inf per wheel.
      s.contact_factor = 1.0 + static_cast<double>(s.nc) * (1.0 + 0.25 * mesh.h);
      s.f_prev.assign(s.nodes, 0.0);
      s.u_prev_w.assign(s.nodes, 0.0);
    }
  }
}

Simulation::~Simulation() = default;

RunStatistics Simulation::run(std::span<recorder::Recorder* const> recorders,
                              const std::function<void(double)>& progress) {
  if (general_) return general_->run(recorders, progress);
  Impl& s = *impl_;
  const auto& mesh = setup_.track.mesh;
  const double dt = setup_.dt;
  const double speed = setup_.vehicle->speed();
  const auto& opt = setup_.solver;
  const bool nonlinear_supports = !s.seg.empty();
  const bool contact_exact = setup_.contact.kind == contact::ContactKind::linear;
  const auto& ic = s.ic;
  const double a1 = ic.damping;
  RunStatistics stats;
  const auto t_start = std::chrono::steady_clock::now();
  FlushDenormals flush_denormals;  // engine/flush_denormals.hpp

  recorder::StepView view;
  view.mesh = &mesh;
  view.rail = &setup_.track.rail;
  view.u = s.u;
  view.v = s.v;
  view.a = s.a;
  view.z = {s.z.data(), s.nv};
  view.zd = {s.zd.data(), s.nv};
  view.zdd = {s.zdd.data(), s.nv};
  view.contact_force = s.contact_force;
  view.contact_position = s.contact_position;
  view.contact_rail_deflection = s.contact_rail_w;
  view.contact_dof = s.contact_dof;
  if (!setup_.contact_irregularity.empty()) view.contact_irregularity = s.rough;
  // The supports' forces of the accepted evaluation (the law's output buffer, valid until the next
  // step's first evaluation; at step 0 the evaluation at rest).
  view.support_force = s.seg.empty()       ? std::span<const double>{}
                       : s.seg.size() == 1 ? s.seg[0].host.force()
                                           : std::span<const double>(s.force_all);
  view.load_position = s.force_position;
  view.load_force = s.force_value;
  view.winkler_stiffness = setup_.track.winkler_stiffness;
  view.winkler_damping = setup_.track.winkler_damping;
  foundation_at_nodes(setup_.track, s.winkler_k, s.winkler_c);
  view.winkler_node_stiffness = s.winkler_k;
  view.winkler_node_damping = s.winkler_c;
  for (auto* r : recorders) r->record(view);
  s.commit_and_prepare<false>(a1);

  const std::size_t progress_every = std::max<std::size_t>(1, setup_.steps / 100);
  const bool has_rough = !setup_.contact_irregularity.empty();
  const bool has_factor = !setup_.load_factor.empty();

  for (std::size_t step = 1; step <= setup_.steps; ++step) {
    const double t1 = static_cast<double>(step) * dt;
    auto where = [&]() {
      return failure::where(t1, step, s.nc > 0, s.nc > 0 ? s.points[0].start_position + speed * t1 : 0.0);
    };
    // Contact geometry at t_{n+1}.
    for (std::size_t j = 0; j < s.nc; ++j) {
      const double x = s.points[j].start_position + speed * t1;
      s.contact_position[j] = x;
      if (has_rough) s.rough[j] = setup_.contact_irregularity[j][step];
      s.on_rail[j] = (x >= 0.0 && x <= mesh.length) ? 1 : 0;
      std::size_t e = 0;
      double xi = 0.0;
      mesh.locate(x, e, xi);
      s.base[j] = 2 * e;
      const auto sh = track::rail_shape(setup_.track.rail, xi, mesh.h);
      for (int q = 0; q < 4; ++q) s.shape[j][q] = (s.on_rail[j] && !s.constrained[2 * e + q]) ? sh.n[q] : 0.0;
    }
    bool y_ready = false;  // Y = A^{-1} B for this step's wheel positions

    // History terms.
    // (d0 receives a copy in the same pass: the first iteration's right-hand side starts from it)
    solver::BandOperator::multiply2(s.Mop, s.hm, s.Cop, s.hc, s.rhs_hist, s.d0);
    // Point forces at t_{n+1} on the right-hand side (both copies).
    for (std::size_t k = 0; k < setup_.forces.size(); ++k) {
      const auto& f = setup_.forces[k];
      const double x = f.start_position + f.speed * t1, P = f.force[step];
      s.force_position[k] = x;
      s.force_value[k] = P;
      if (P == 0.0) continue;
      const RailPoint pt = rail_point(setup_.track, x, s.constrained, {});
      for (std::size_t q = 0; q < 4; ++q) {
        s.rhs_hist[pt.dof[q]] += pt.shape[q] * P;
        s.d0[pt.dof[q]] += pt.shape[q] * P;
      }
    }
    // The vehicle's history (hm, hc of the rail's, on z): preallocated, no allocation here.
    s.zhm = ic.m_u * s.z + ic.m_v * s.zd + ic.m_a * s.zdd;
    s.zhc = ic.c_u * s.z + ic.c_v * s.zd + ic.c_a * s.zdd;
    if (has_factor)
      s.rv = setup_.load_factor[step] * s.Q;
    else
      s.rv = s.Q;  // (noalias products: no temporaries, no allocation in the step loop)
    s.rv.noalias() += s.Mv * s.zhm;
    s.rv.noalias() += s.Cv * s.zhc;
    s.zfree.noalias() = s.Avv_inv * s.rv;  // vehicle response with no contact force
    const Eigen::VectorXd& zfree = s.zfree;

    // The rail's predictor (uk), the supports' velocity base and the law's first trial point were
    // set by commit_and_prepare() at the end of the last step.
    for (std::size_t i = 0; i < s.nv; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      s.zk[ii] = ic.predict(s.z[ii], s.zd[ii], s.zdd[ii]);
    }

    bool converged = false;
    int it = 0;
    double last_correction = 0.0;
    bool set_consistent = false;  // the contact set that produced uk holds at uk
    // Displacement scale of the tolerance: the largest of the predictor and the last state.
    // (the committed state's maximum, computed for the divergence check of the last step)
    double uscale = std::max(1e-6, s.umax_committed);
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(s.nv); ++i)
      uscale = std::max(uscale, std::max(std::abs(s.zk[i]), std::abs(s.z[i])));
    for (it = 1; it <= opt.max_iterations; ++it) {
      // Supports: evaluate the law at the iterate.
      if (nonlinear_supports) {
        ++stats.law_evaluations;
        if (const long g = s.evaluate_supports(dt); g >= 0) {
          const auto& sg = s.seg[static_cast<std::size_t>(g)];
          const long long idx = sg.host.failed_index();
          const std::size_t node = sg.first + static_cast<std::size_t>(std::max(0LL, idx));
          throw failure::law_failed(
              sg.host, where(), "",
              idx >= 0 ? failure::support_at("node", node, mesh.node_position(node)) : "", t1, step);
        }
        // A-posteriori test without a solve (modified Newton, linear contact): uk solved the step
        // with the forces f_prev of the previous iterate, so its residual lives on the support
        // DOFs only, R_i = f_prev_i - f_i + k_ref_i (uk_i - u_prev_i), and the correction it would
        // cause is bounded by ||dU||_inf <= c_B ||A^{-1}||_{inf,w} ||R||_inf (see header).
        if (it > 1 && s.bound_test && set_consistent) {
          double rmax = 0.0;
          for (const auto& sg : s.seg) {
            const double* __restrict fp = s.f_prev.data() + sg.first;
            const double* __restrict fk = sg.host.force().data();
            const double* __restrict kr = s.kref.data() + sg.first;
            const double* __restrict uk = s.uk.data() + 2 * sg.first;
            const double* __restrict up = s.u_prev_w.data() + sg.first;
            const char* __restrict fixed = s.constrained.data() + 2 * sg.first;
            const std::size_t count = sg.count;
            double r0 = 0.0, r1 = 0.0;
            std::size_t i = 0;
            for (; i + 2 <= count; i += 2) {
              const double e0 = fixed[2 * i] ? 0.0 : std::abs(fp[i] - fk[i] + kr[i] * (uk[2 * i] - up[i]));
              const double e1 =
                  fixed[2 * i + 2]
                      ? 0.0
                      : std::abs(fp[i + 1] - fk[i + 1] + kr[i + 1] * (uk[2 * i + 2] - up[i + 1]));
              r0 = e0 > r0 ? e0 : r0;
              r1 = e1 > r1 ? e1 : r1;
            }
            for (; i < count; ++i) {
              const double e0 = fixed[2 * i] ? 0.0 : std::abs(fp[i] - fk[i] + kr[i] * (uk[2 * i] - up[i]));
              r0 = e0 > r0 ? e0 : r0;
            }
            rmax = std::max(rmax, std::max(r0, r1));
          }
          const double bound = s.contact_factor * s.inv_norm_w * rmax;
          last_correction = bound;
          if (bound <= opt.rtol * uscale) {
            ++stats.bound_accepts;
            s.rail_at_contacts(s.uk, s.coupling.rail_at_iterate());
            s.coupling.forces_at(setup_.contact, s.zk, s.coupling.rail_at_iterate(), s.rough, s.on_rail,
                                 s.contact_force);
            converged = true;
            break;
          }
        }
        if (opt.full_newton) {
          s.A = s.Khat;
          for (const auto& sg : s.seg)
            for (std::size_t k = 0; k < sg.count; ++k) {
              const std::size_t i = sg.first + k;
              s.kref[i] = sg.host.dfdu()[k] + a1 * sg.host.dfdv()[k];
              s.A.add(2 * i, 2 * i, s.kref[i]);
            }
          for (auto d : s.constrained_list) s.A.set_identity_row(d);
          s.solver->factor(s.A);
          ++stats.factorisations;
          y_ready = false;
        }
      }

      // Rail right-hand side and solve with the fixed matrix.
      s.assemble_rhs(it == 1);
      s.solve(s.d0, !y_ready);
      ++stats.linear_solves;
      y_ready = true;

      // Contacts: linearise at the iterate, solve the small system for lambda
      // (engine/contact_coupling.hpp), add lambda_j Y_j to the rail and the vehicle's response.
      s.rail_at_contacts(s.uk, s.coupling.rail_at_iterate());
      s.rail_at_contacts(s.d0, s.coupling.rail_free());
      s.coupling.solve(setup_.contact, s.zk, zfree, s.rough, s.on_rail);
      for (std::size_t j = 0; j < s.nc; ++j) {
        const double l = s.coupling.lambda()[static_cast<Eigen::Index>(j)];
        if (l == 0.0) continue;
        const auto& y = s.Y[j];
        for (std::size_t i = s.y_lo[j]; i < s.y_hi[j]; ++i) s.d0[i] += l * y[i];
      }
      s.coupling.vehicle_response(zfree, s.Avv_inv, s.z_new);

      // Convergence from the size of the correction.
      double du = s.after_solve(a1);
      for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(s.nv); ++i)
        du = std::max(du, std::abs(s.z_new[i] - s.zk[i]));
      if (!std::isfinite(du)) throw NumericalFailure("non-finite displacement " + where(), t1, step);
      s.rail_at_contacts(s.d0, s.coupling.rail_free());
      const bool same_set = s.coupling.same_set(s.z_new, s.coupling.rail_free(), s.rough, s.on_rail);
      last_correction = du;
      const auto accepted =
          accept_iteration(nonlinear_supports, du <= opt.rtol * uscale, same_set, contact_exact);
      if (accepted == Acceptance::iterate) {
        converged = true;  // commit the iterate uk, at which the laws were evaluated
        for (std::size_t j = 0; j < s.nc; ++j)
          s.contact_force[j] = s.coupling.force_at_iterate()[static_cast<Eigen::Index>(j)];
        break;
      }
      if (accepted == Acceptance::solution) {
        // Linear supports: d0 solves the step exactly for this contact linearisation.
        std::swap(s.uk, s.d0);
        s.zk = s.z_new;
        s.rail_at_contacts(s.uk, s.coupling.rail_at_iterate());
        s.coupling.forces_at(setup_.contact, s.zk, s.coupling.rail_at_iterate(), s.rough, s.on_rail,
                             s.contact_force);
        converged = true;
        break;
      }
      set_consistent = same_set && contact_exact;
      std::swap(s.uk, s.d0);
      s.zk = s.z_new;
    }
    if (!converged)
      throw failure::not_converged(opt.max_iterations, where(), last_correction, opt.rtol, t1, step);
    stats.iterations += static_cast<std::size_t>(it);
    stats.max_iterations = std::max(stats.max_iterations, it);

    // Commit (and prepare the next step's predictor and history in the same pass).
    const double umax_rail = s.commit_and_prepare<true>(a1);
    // The vehicle's Newmark update (zhm, zhc as work vectors: du, a_{n+1}).
    s.zhm = s.zk - s.z;
    s.zhc = ic.acc_du * s.zhm + ic.acc_v * s.zd + ic.acc_a * s.zdd;
    s.zd = ic.vel_du * s.zhm + ic.vel_v * s.zd + ic.vel_a * s.zdd;
    s.zdd = s.zhc;
    s.z = s.zk;
    if (nonlinear_supports) {
      for (auto& sg : s.seg) sg.host.commit();  // (the view reads the accepted forces in place)
      s.gather_support_forces();
    }
    for (std::size_t j = 0; j < s.nc; ++j) s.contact_rail_w[j] = s.on_rail[j] ? s.dot_B(j, s.u) : 0.0;
    const double umax =
        std::isnan(umax_rail) || s.nv == 0 ? umax_rail : std::max(umax_rail, s.z.cwiseAbs().maxCoeff());
    s.umax_committed = umax;
    if (!(umax <= opt.max_deflection)) throw failure::diverging(where(), umax, opt.max_deflection, t1, step);

    view.step = step;
    view.time = t1;
    view.iterations = it;
    view.u = s.u;
    view.v = s.v;
    view.a = s.a;
    for (auto* r : recorders) r->record(view);
    if (progress && (step % progress_every == 0 || step == setup_.steps))
      progress(static_cast<double>(step) / static_cast<double>(setup_.steps));
  }
  for (auto* r : recorders) r->finish();
  stats.steps = setup_.steps;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return stats;
}

}  // namespace trackdyn::engine
