// phasemesh/relax.h -- Relax: move every node by the displacement of a
// finite-element solve in which each element wants to shrink by its
// inhomogeneity and to become equiaxed (OOF2's Relax in relaxation.py and the
// SkeletonRelaxationRate property; doc/method.md section 3.14).
//
//   relax(mesh, runs, np) -> Relax_report
//
// Each iteration:
// 1. The skeleton becomes a mesh of linear elements (T3 triangles, Q4 quads
//    integrated with 2x2 Gauss points) of one isotropic elastic material,
//    c11 = 1 and c12 = 0.5 in plane strain (OOF2's default IsotropicElasticity,
//    an in-plane displacement), so c44 = (c11 - c12) / 2 = 0.25.
// 2. Every element carries a stress offset (OOF2's flux offset) made of its
//    homogeneity energy e = 1 - H and its shape tensor S, the deviatoric second
//    moment of its corners about their mean over the moment's trace,
//    S = [[xx - yy, 2 xy], [2 xy, yy - xx]] / (2 (xx + yy)):
//      offset = gamma [ alpha (1 + e) e (c11 + 2 c12) I + (1 - alpha) C : S ],
//    that is offset_xx = 2 gamma alpha (1 + e) e + 0.5 gamma (1 - alpha) S_xx,
//    offset_yy the same with S_yy = -S_xx, and offset_xy = 0.5 gamma
//    (1 - alpha) S_xy. A positive isotropic offset is a tension the element
//    relieves by contracting: inhomogeneous elements shrink (the paper's
//    words), elongated ones shorten along their long axis.
// 3. Dirichlet conditions from the nodes' mobility: u_x = 0 on the left and
//    right sides, u_y = 0 on the bottom and top (nodes slide along the sides,
//    corners stay). On a periodic skeleton (phasemesh/periodicity.h) a side
//    node and its image share their unknown along the side (OOF2's periodic
//    conditions), so they move alike and stay partners. The static problem K u = -sum_e int B^T offset is solved
//    by conjugate gradients with an incomplete Cholesky preconditioner,
//    relative tolerance 1e-5, at most 1,000 iterations (OOF2: CG with ILU,
//    the same numbers).
// 4. Every node moves by its displacement, its fixed coordinates kept; pinned
//    nodes stay (the solve does not know of pins, as in OOF2).
// The loop stops after `number_of_iterations` iterations, or when the solver
// does not converge (that iteration's moves are not made: OOF2 moves the nodes
// by whatever the failed solve left), or when an iteration would make an
// element illegal: OOF2 stops *after* such an iteration and leaves the
// skeleton illegal; phasemesh undoes that iteration, so that no modifier
// leaves an illegal element. An illegal skeleton is not relaxed at all (OOF2
// runs no iteration either). New coordinates are exact sums of the old ones and
// the double displacements, so under Epeck they are exact points.
//
// Named parameters: alpha (0.3, in [0, 1]), gamma (0.5, finite; OOF2's "node
// mobility"), number_of_iterations (1, at most 100000), geom_traits, visitor;
// Invalid_parameter otherwise, the mesh untouched. Needs Eigen 3.3 (CMake
// target phasemesh::relax). Relax trades homogeneity for shape and need not
// lower the energy: OOF2 only reports the change.
#ifndef PHASEMESH_RELAX_H
#define PHASEMESH_RELAX_H

#include <phasemesh/internal/lazy_double.h>
#include <phasemesh/internal/named_parameter_check.h>
#include <phasemesh/internal/node_mover.h>
#include <phasemesh/internal/rollback.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace phasemesh {

/// OOF2's Relax parameters.
constexpr double relax_default_gamma = 0.5;
constexpr double relax_solver_tolerance = 1e-5;
constexpr int relax_solver_max_iterations = 1000;
/// The most iterations relax accepts (as Iteration_control).
constexpr std::size_t relax_max_iterations = 100000;

/// What relax did.
struct Relax_report {
  std::size_t iterations = 0;        ///< iterations whose moves were kept
  bool converged = true;             ///< false: the last solve failed, its moves were not made
  bool stopped_by_illegal = false;   ///< the skeleton was illegal, or an iteration would have made it so (undone)
  std::size_t solver_iterations = 0; ///< conjugate-gradient iterations of the last solve
  double energy_before = 0;          ///< sum of element energies (at alpha) before
  double energy_after = 0;           ///< and after
};

namespace internal {

/// Relax's material: OOF2's default IsotropicElasticity in plane strain.
constexpr double relax_c11 = 1.0, relax_c12 = 0.5, relax_c44 = 0.5 * (relax_c11 - relax_c12);

/// The element matrices of Relax for one element with corners (x[k], y[k]),
/// k < n (3 or 4, counter-clockwise), under the stress offset
/// (sxx, syy, sxy): the stiffness (2n x 2n, dofs x0 y0 x1 y1 ...) and the
/// load -int B^T offset.
struct Relax_element_system {
  std::size_t n = 0;
  std::array<std::array<double, 8>, 8> k{};
  std::array<double, 8> f{};
};

inline Relax_element_system relax_element_system(const double* x, const double* y, std::size_t n,
                                                 const std::array<double, 3>& offset) {
  // Plane strain, Voigt order (xx, yy, xy) with the engineering shear strain.
  const double d[3][3] = {{relax_c11, relax_c12, 0}, {relax_c12, relax_c11, 0}, {0, 0, relax_c44}};
  Relax_element_system s;
  s.n = n;
  // Adds w * B^T D B and -w * B^T offset for the shape-function gradients
  // (gx[i], gy[i]).
  auto add = [&](const double* gx, const double* gy, double w) {
    for (std::size_t i = 0; i < n; ++i) {
      const double bi[2][3] = {{gx[i], 0, gy[i]}, {0, gy[i], gx[i]}}; // rows: dof x, dof y of node i
      for (int a = 0; a < 2; ++a) {
        double db[3] = {0, 0, 0}; // D B_ia^T
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) db[r] += d[r][c] * bi[a][c];
        s.f[2 * i + a] -= w * (bi[a][0] * offset[0] + bi[a][1] * offset[1] + bi[a][2] * offset[2]);
        for (std::size_t j = 0; j < n; ++j) {
          const double bj[2][3] = {{gx[j], 0, gy[j]}, {0, gy[j], gx[j]}};
          for (int b = 0; b < 2; ++b)
            s.k[2 * i + a][2 * j + b] += w * (bj[b][0] * db[0] + bj[b][1] * db[1] + bj[b][2] * db[2]);
        }
      }
    }
  };
  if (n == 3) {
    const double twice_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    double gx[3], gy[3];
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t j = (i + 1) % 3, l = (i + 2) % 3;
      gx[i] = (y[j] - y[l]) / twice_area;
      gy[i] = (x[l] - x[j]) / twice_area;
    }
    add(gx, gy, 0.5 * twice_area);
    return s;
  }
  // Q4: N_i = (1 + xi xi_i)(1 + eta eta_i) / 4, 2 x 2 Gauss points of weight 1.
  const double xi_i[4] = {-1, 1, 1, -1}, eta_i[4] = {-1, -1, 1, 1};
  const double g = 1 / std::sqrt(3.0);
  for (double xi : {-g, g})
    for (double eta : {-g, g}) {
      double dxi[4], deta[4];
      for (int i = 0; i < 4; ++i) {
        dxi[i] = 0.25 * xi_i[i] * (1 + eta * eta_i[i]);
        deta[i] = 0.25 * eta_i[i] * (1 + xi * xi_i[i]);
      }
      double j11 = 0, j12 = 0, j21 = 0, j22 = 0; // d(x, y) / d(xi, eta)
      for (int i = 0; i < 4; ++i) {
        j11 += dxi[i] * x[i];
        j12 += dxi[i] * y[i];
        j21 += deta[i] * x[i];
        j22 += deta[i] * y[i];
      }
      const double det = j11 * j22 - j12 * j21;
      double gx[4], gy[4];
      for (int i = 0; i < 4; ++i) {
        gx[i] = (j22 * dxi[i] - j12 * deta[i]) / det;
        gy[i] = (-j21 * dxi[i] + j11 * deta[i]) / det;
      }
      add(gx, gy, det);
    }
  return s;
}

/// The stress offset of OOF2's SkeletonRelaxationRate for an element with
/// homogeneity energy e and corners (x[k], y[k]), k < n.
inline std::array<double, 3> relax_offset(const double* x, const double* y, std::size_t n, double e,
                                          double alpha, double gamma) {
  double cx = 0, cy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    cx += x[k];
    cy += y[k];
  }
  cx /= double(n);
  cy /= double(n);
  double xx = 0, yy = 0, xy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    xx += (x[k] - cx) * (x[k] - cx);
    yy += (y[k] - cy) * (y[k] - cy);
    xy += (x[k] - cx) * (y[k] - cy);
  }
  double trace = xx + yy;
  if (trace == 0) trace = 1; // as OOF2
  const double s_xx = (xx - yy) / (2 * trace), s_xy = xy / trace;
  const double isotropic = alpha * gamma * (1 + e) * e * (relax_c11 + 2 * relax_c12);
  // C : S for a traceless S (S_yy = -S_xx, S_zz = 0); the shear term doubled
  // as OOF2's off-diagonal sum.
  const double deviatoric_xx = (1 - alpha) * gamma * (relax_c11 - relax_c12) * s_xx;
  return {isotropic + deviatoric_xx, isotropic - deviatoric_xx, 2 * (1 - alpha) * gamma * relax_c44 * s_xy};
}

} // namespace internal

namespace internal {
/// The named parameters relax reads (doc/named_parameters.md).
struct Relax_reads : Reads<internal_np::alpha_t, internal_np::gamma_t, CGAL::internal_np::number_of_iterations_t,
            CGAL::internal_np::visitor_t> {};
} // namespace internal

template <class Mesh, class NamedParameters = parameters::Default_named_parameters>
Relax_report relax(Mesh& mesh, const Category_runs& runs, const NamedParameters& np = parameters::default_values()) {
  internal::check_named_parameters<internal::Relax_reads>(np);
  using parameters::choose_parameter;
  using parameters::get_parameter;
  using Kernel = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel;
  using Vertex = typename Mesh::Vertex_index;
  using Face = typename Mesh::Face_index;
  using FT = typename Kernel::FT;
  using ET = internal::Exact_value_type<FT>;
  const Kernel gt = choose_parameter<Kernel>(get_parameter(np, CGAL::internal_np::geom_traits));
  const double alpha = choose_parameter(get_parameter(np, internal_np::alpha), 0.3);
  const double gamma = choose_parameter(get_parameter(np, internal_np::gamma), relax_default_gamma);
  const std::size_t iterations = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 1);
  if (!(alpha >= 0 && alpha <= 1)) throw Invalid_parameter("relax: alpha must be in [0, 1]");
  if (!std::isfinite(gamma)) throw Invalid_parameter("relax: gamma must be finite");
  if (iterations > relax_max_iterations) throw Invalid_parameter("relax: at most 100000 iterations");

  internal::Rollback<Mesh> rollback(mesh); // the strong guarantee
  internal::Node_mover<Mesh, Kernel> mover(mesh, runs, gt, Acceptance_criterion::unconditional(alpha));
  auto visitor = internal::visitor_of(np);
  internal::unwrap_visitor(visitor).started("relax");
  Relax_report report;
  report.energy_before = mover.total_energy();
  auto any_illegal = [&](const std::vector<Face>& faces) {
    for (Face f : faces)
      if (mover.measure(f).illegal) return true;
    return false;
  };
  std::vector<Face> all_faces(mesh.faces().begin(), mesh.faces().end());
  report.stopped_by_illegal = any_illegal(all_faces);
  const auto pinned = pinned_map(mesh);
  const auto mobility = mobility_map(mesh);
  const std::size_t vertex_slots = mesh.num_vertices() + mesh.number_of_removed_vertices();
  // The unknowns: the coordinates a node's mobility lets move. On a periodic
  // skeleton (phasemesh/periodicity.h) a side node and its image share theirs
  // (OOF2's periodic boundary conditions: the displacement along the side is
  // the same on both sides, so the partners stay matched); the node mover's
  // partners are those side nodes' pairs.
  mover.move_partners(true);
  std::vector<int> dof(2 * vertex_slots, -1);
  int unknowns = 0;
  for (Vertex v : mesh.vertices()) {
    const Mobility m = get(mobility, v);
    const Vertex u = mover.partner_of(v);
    const bool tied = u != Vertex() && std::size_t(u) < std::size_t(v); // its image has its unknowns already
    for (int k = 0; k < 2; ++k)
      if (k == 0 ? can_move_x(m) : can_move_y(m))
        dof[2 * std::size_t(v) + std::size_t(k)] = tied ? dof[2 * std::size_t(u) + std::size_t(k)] : unknowns++;
  }
  while (!report.stopped_by_illegal && report.iterations < iterations && unknowns > 0) {
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd load = Eigen::VectorXd::Zero(unknowns);
    for (Face f : all_faces) {
      std::array<double, 4> x{}, y{};
      std::array<std::size_t, 4> node{};
      std::size_t n = 0;
      for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
        x[n] = internal::x_to_double<Kernel>(mesh.point(v)); // CGAL::to_double, without lazy nodes
        y[n] = internal::y_to_double<Kernel>(mesh.point(v));
        node[n++] = std::size_t(v);
      }
      // (With alpha 0 the homogeneity has no weight and need not be measured.)
      const double e = alpha > 0 ? 1 - mover.measure(f).homogeneity : 0.0;
      const auto s = internal::relax_element_system(x.data(), y.data(), n,
                                                    internal::relax_offset(x.data(), y.data(), n, e, alpha, gamma));
      for (std::size_t i = 0; i < 2 * n; ++i) {
        const int row = dof[2 * node[i / 2] + i % 2];
        if (row < 0) continue; // a fixed coordinate: zero displacement
        load[row] += s.f[i];
        for (std::size_t j = 0; j < 2 * n; ++j) {
          const int column = dof[2 * node[j / 2] + j % 2];
          if (column >= 0) entries.emplace_back(row, column, s.k[i][j]);
        }
      }
    }
    Eigen::SparseMatrix<double> stiffness(unknowns, unknowns);
    stiffness.setFromTriplets(entries.begin(), entries.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        solver;
    solver.setTolerance(relax_solver_tolerance);
    solver.setMaxIterations(relax_solver_max_iterations);
    solver.compute(stiffness);
    Eigen::VectorXd u;
    if (solver.info() == Eigen::Success) u = solver.solve(load);
    report.solver_iterations = solver.info() == Eigen::Success ? std::size_t(solver.iterations()) : 0;
    if (solver.info() != Eigen::Success || !u.allFinite()) {
      report.converged = false;
      break;
    }
    typename internal::Node_mover<Mesh, Kernel>::Moves moves, back;
    for (Vertex v : mesh.vertices()) {
      if (get(pinned, v)) continue;
      const int ix = dof[2 * std::size_t(v)], iy = dof[2 * std::size_t(v) + 1];
      const double dx = ix >= 0 ? u[ix] : 0, dy = iy >= 0 ? u[iy] : 0;
      if (dx == 0 && dy == 0) continue;
      const auto& here = internal::exact_point(mesh.point(v));
      back.emplace_back(v, mesh.point(v));
      moves.emplace_back(v, mover.clamp_exact(v, ET(here.x() + ET(dx)), ET(here.y() + ET(dy))));
    }
    mover.commit(moves);
    if (any_illegal(all_faces)) {
      mover.commit(back);
      report.stopped_by_illegal = true;
      break;
    }
    ++report.iterations;
    internal::unwrap_visitor(visitor).progress("relax", report.iterations, iterations);
  }
  report.energy_after = mover.total_energy();
  mover.store_measures();
  internal::unwrap_visitor(visitor).finished("relax");
  return report;
}

} // namespace phasemesh

#endif // PHASEMESH_RELAX_H
