// fem::ElasticBody: point loads on the polylines and the implicit point
// springs, with the interface compliance and the Woodbury solve, direct or
// by preconditioned conjugate gradients (doc/design.md §2.8).

#include "elastic_body_impl.h"

#ifdef _OPENMP
#  include <omp.h>
#endif

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace fem
{
  namespace
  {
    /// The OpenMP threads a parallel region would have (1 without OpenMP).
    int
    available_threads()
    {
#ifdef _OPENMP
      return omp_get_max_threads();
#else
      return 1;
#endif
    }

    /// body(i) for i = 0, …, n − 1: on the OpenMP threads in chunks of
    /// @p chunk if @p parallel, else in a plain loop (no OpenMP region,
    /// whose entry costs about a microsecond even for one thread).
    template <typename Body>
    void
    for_each_index(const unsigned int n,
                   const bool         parallel,
                   const int          chunk,
                   const Body        &body)
    {
      if (!parallel)
        {
          for (unsigned int i = 0; i < n; ++i)
            body(i);
          return;
        }
#pragma omp parallel for schedule(dynamic, chunk)
      for (unsigned int i = 0; i < n; ++i)
        body(i);
    }

    /// body(first, last) for the parts [first, last) of 0, …, n − 1, one
    /// a thread if @p parallel, else body(0, n).
    template <typename Body>
    void
    for_each_share(const unsigned int n, const bool parallel, const Body &body)
    {
      if (!parallel)
        {
          body(0u, n);
          return;
        }
#pragma omp parallel
      {
#ifdef _OPENMP
        const unsigned long threads = omp_get_num_threads();
        const unsigned long thread  = omp_get_thread_num();
#else
        const unsigned long threads = 1, thread = 0;
#endif
        body(static_cast<unsigned int>(n * thread / threads),
             static_cast<unsigned int>(n * (thread + 1) / threads));
      }
    }
  } // namespace

  // @sect4{Point loads (doc/design.md §2.8)}

  template <int dim>
  void
  ElasticBody<dim>::Impl::clear_point_loads()
  {
    std::fill(point_load.begin(), point_load.end(), 0.);
  }



  // f_a = N_a(ξ) F: the virtual work of the nodal loads equals F·u(ξ) (or
  // F·u of the polyline at t with PointInterpolation::segment).
  template <int dim>
  void
  ElasticBody<dim>::Impl::add_point_load(const unsigned int       polyline,
                                         const unsigned int       segment,
                                         const double             t,
                                         const Tensor<1, dim>    &force,
                                         const PointInterpolation interpolation)
  {
    const auto &pl = polylines.at(polyline);
    for (const auto &[a, N] :
         point_weights(polyline, segment, t, interpolation))
      {
        const auto &node = pl.nodes[a];
        for (unsigned int c = 0; c < dim; ++c)
          if (node.local[c] >= 0)
            point_load[node.local[c]] += N * force[c];
      }
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  ElasticBody<dim>::Impl::polyline_nodal_loads(
    const unsigned int polyline) const
  {
    AssertThrow(polyline < polylines.size(), ExcMessage("no such polyline"));
    const auto         &pl = polylines[polyline];
    std::vector<double> buffer(dim * pl.nodes.size(), 0.);
    for (unsigned int a = 0; a < pl.nodes.size(); ++a)
      for (unsigned int c = 0; c < dim; ++c)
        if (pl.nodes[a].local[c] >= 0)
          buffer[dim * a + c] = point_load[pl.nodes[a].local[c]];
    sum_in_place(buffer, mpi_communicator);
    std::vector<Tensor<1, dim>> loads(pl.nodes.size());
    for (unsigned int a = 0; a < pl.nodes.size(); ++a)
      for (unsigned int c = 0; c < dim; ++c)
        loads[a][c] = buffer[dim * a + c];
    return loads;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::load_resultant(const std::vector<double> &load,
                                         const Point<dim>          &center,
                                         Tensor<1, dim>            &force,
                                         double &moment) const
  {
    double sums[3] = {0., 0., 0.};
    for (unsigned int k = 0; k < n_owned; ++k)
      {
        const unsigned int c = owned_components[k];
        const double       f = load[k];
        sums[c] += f;
        // (x − center) × f e_c
        sums[2] += c == 0 ? -(owned_support_points[k][1] - center[1]) * f :
                            (owned_support_points[k][0] - center[0]) * f;
      }
    Utilities::MPI::sum(ArrayView<const double>(sums, 3),
                        mpi_communicator,
                        ArrayView<double>(sums, 3));
    force[0] = sums[0];
    force[1] = sums[1];
    moment   = sums[2];
  }



  // @sect4{Implicit point springs (doc/design.md §2.8)}

  template <int dim>
  void
  ElasticBody<dim>::Impl::add_point_spring(
    const unsigned int       polyline,
    const unsigned int       segment,
    const double             t,
    const Tensor<1, dim>    &direction,
    const double             stiffness,
    const double             damping,
    const double             reference_displacement,
    const double             reference_velocity,
    const PointInterpolation interpolation,
    const double             position_weight)
  {
    AssertThrow(position_weight > 0. && position_weight <= 1.,
                ExcMessage("a point spring's position weight must lie in "
                           "(0, 1]"));
    AssertThrow(stiffness >= 0. && damping >= 0. && stiffness + damping > 0.,
                ExcMessage("a point spring needs k >= 0, c >= 0, k + c > 0"));
    const auto &pl = polylines.at(polyline);
    PointSpring spring;
    for (const auto &[a, N] :
         point_weights(polyline, segment, t, interpolation))
      {
        const auto &node = pl.nodes[a];
        for (unsigned int c = 0; c < dim; ++c)
          if (N * direction[c] != 0.)
            {
              spring.interface.push_back(node.interface[c]);
              spring.local.push_back(node.local[c]);
              spring.weight.push_back(N * direction[c]);
            }
      }
    spring.stiffness              = stiffness;
    spring.damping                = damping;
    spring.reference_displacement = reference_displacement;
    spring.reference_velocity     = reference_velocity;
    spring.position_weight        = position_weight;
    spring.polyline               = polyline;
    springs.push_back(std::move(spring));
  }



  // S = A⁻¹ on the interface DOFs, one solve per free interface DOF. A is
  // symmetric on the free DOFs, and its prescribed rows are identity rows
  // scaled by d, so columns of free DOFs vanish at the prescribed rows.
  template <int dim>
  void
  ElasticBody<dim>::Impl::compute_interface_compliance()
  {
    const unsigned int n = interface_dofs.size();
    std::vector<char>  constrained(n_owned, 0);
    for (const unsigned int k : constrained_local)
      constrained[k] = 1;
    std::vector<double> prescribed(n, 0.);
    for (unsigned int i = 0; i < n; ++i)
      if (interface_local[i] >= 0 && constrained[interface_local[i]])
        prescribed[i] = 1.;
    sum_in_place(prescribed, mpi_communicator);
    interface_prescribed.assign(n, 0);
    for (unsigned int i = 0; i < n; ++i)
      interface_prescribed[i] = prescribed[i] > 0.;
    std::vector<int> position(n_owned, -1);
    for (unsigned int c = 0; c < constrained_local.size(); ++c)
      position[constrained_local[c]] = c;
    interface_constraint.assign(n, -1);
    for (unsigned int i = 0; i < n; ++i)
      if (interface_local[i] >= 0)
        interface_constraint[i] = position[interface_local[i]];

    interface_compliance.assign(static_cast<std::size_t>(n) * n, 0.);
    std::vector<double> column(n);
    for (unsigned int j = 0; j < n; ++j)
      {
        if (interface_prescribed[j])
          continue;
        correction = 0.;
        if (interface_local[j] >= 0)
          correction.begin()[interface_local[j]] = 1.;
        solver->solve(scratch, correction);
        const double *x = scratch.begin();
        for (unsigned int i = 0; i < n; ++i)
          column[i] = (interface_local[i] >= 0 && !interface_prescribed[i]) ?
                        x[interface_local[i]] :
                        0.;
        sum_in_place(column, mpi_communicator);
        for (unsigned int i = 0; i < n; ++i)
          interface_compliance[static_cast<std::size_t>(i) * n + j] = column[i];
      }
    // A is symmetric, its inverse's columns are so at round-off only: make
    // S exactly symmetric, so that H does not depend on which of S(i, j)
    // and S(j, i) is read (the slots' order differs after a restart).
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < i; ++j)
        {
          double &upper =
            interface_compliance[static_cast<std::size_t>(j) * n + i];
          double &lower =
            interface_compliance[static_cast<std::size_t>(i) * n + j];
          upper = lower = 0.5 * (upper + lower);
        }
    compliance_valid = true;
    slot_position.clear(); // H is gathered anew from the new S
  }



  // A spring's force is −w (κ w·Δu − β), with u = u_n + s Δu and the
  // velocity v = cv Δu − c4 v_n − c5 a_n of the scheme:
  //   κ = k s + c cv, β = k (u_ref − w·u_n) + c (v_ref + c4 w·v_n + c5 w·a_n).
  // The loads enter the right-hand side times φ (2 for step means), so
  // (A + φ W K Wᵀ) Δu = rhs + φ W β, solved by Woodbury: x₀ = A⁻¹ (rhs +
  // φ W β), y = ((φK)⁻¹ + Wᵀ S W)⁻¹ Wᵀ x₀, Δu = x₀ − A⁻¹ W y; then
  // w·Δu = y/(φκ) and the force is −w (y/φ − β).
  template <int dim>
  bool
  ElasticBody<dim>::Impl::solve_with_springs(const double           phi,
                                             const double           cv,
                                             const double           c4,
                                             const double           c5,
                                             const LA::MPI::Vector *shift,
                                             const double shift_factor)
  {
    const unsigned int r = springs.size();
    std::fill(spring_load.begin(), spring_load.end(), 0.);
    spring_force.clear();
    const auto solve_shifted = [&]() {
      solver->solve(increment, rhs);
      if (shift != nullptr)
        increment.add(-shift_factor, *shift);
    };
    if (r == 0)
      {
        solve_shifted();
        return false;
      }
    if (!compliance_valid)
      compute_interface_compliance();

    // w·u, w·v, w·a now; prescribed DOFs take no part.
    std::vector<double> values(3 * r, 0.);
    const double       *u = displacement.begin();
    const double       *v = velocity.begin();
    const double       *a = acceleration.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            {
              values[3 * c] += s.weight[e] * u[s.local[e]];
              values[3 * c + 1] += s.weight[e] * v[s.local[e]];
              values[3 * c + 2] += s.weight[e] * a[s.local[e]];
            }
      }
    sum_in_place(values, mpi_communicator);

    spring_beta.resize(r);
    spring_y.assign(r, 0.);
    std::vector<double> kappa(r);
    double             *b = rhs.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        kappa[c] = phi * (s.stiffness * s.position_weight + s.damping * cv);
        spring_beta[c] =
          s.stiffness * (s.reference_displacement - values[3 * c]) +
          s.damping * (s.reference_velocity + c4 * values[3 * c + 1] +
                       c5 * values[3 * c + 2]);
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            b[s.local[e]] += phi * s.weight[e] * spring_beta[c];
      }
    solve_shifted();

    const double *x0 = increment.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            spring_y[c] += s.weight[e] * x0[s.local[e]];
      }
    sum_in_place(spring_y, mpi_communicator);

    // G = K⁻¹ + Wᵀ S W (the same on every rank: S is replicated), through
    // the interface DOFs the springs touch: H = S there (d × d, d slots
    // kept from the last window), E = H W (d × r), G = Wᵀ E. Then G y =
    // Wᵀ x₀, directly for a few springs, by block-preconditioned CG for
    // many.
    update_touched_compliance();
    const unsigned int d = slot_dofs.size();
    spring_compliance.setZero(d, r);
    // Column by column in the springs' order along the faces, so that the
    // columns of H that neighbouring springs share are read while they are
    // in the cache (each column is the same sum in any order).
    spring_order.resize(r);
    for (unsigned int c = 0; c < r; ++c)
      spring_order[c] = c;
    const auto first_dof = [this](const unsigned int c) {
      const PointVector<unsigned int> &dofs = springs[c].interface;
      return dofs.empty() ? 0u : *std::min_element(dofs.begin(), dofs.end());
    };
    std::stable_sort(spring_order.begin(),
                     spring_order.end(),
                     [&](const unsigned int a, const unsigned int b) {
                       return first_dof(a) < first_dof(b);
                     });
    // On the OpenMP threads (the DEM's, idle during the FE step) when E is
    // large (the 5253-grain frame: r ≈ 360, d ≈ 1600); each column, entry
    // of G and block is the same sum on any number of threads.
    woodbury_in_parallel =
      static_cast<double>(d) * r > parallel_woodbury_size &&
      Utilities::MPI::n_mpi_processes(mpi_communicator) == 1;
    n_threaded_woodbury_steps +=
      woodbury_in_parallel && available_threads() > 1 ? 1 : 0;
    fill_spring_compliance(d);
    if (r <= direct_woodbury_limit)
      solve_woodbury_directly(kappa);
    else
      solve_woodbury_iteratively(kappa);

    correction = 0.;
    double *w  = correction.begin();
    spring_force.resize(r);
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        spring_force[c]      = spring_beta[c] - spring_y[c] / phi;
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            {
              w[s.local[e]] += s.weight[e] * spring_y[c];
              spring_load[s.local[e]] -=
                s.weight[e] * (spring_y[c] / phi - spring_beta[c]);
            }
      }

    // On one rank and while it is cheaper than a solve, the correction's
    // values on the interface are −S W y (S = A⁻¹ there; one row of S per
    // touched DOF): the polylines need no more, the solve for the rest of
    // the body waits for complete_deferred_step(). The rows are read in
    // order, vectorised, against the solve's scattered updates: up to
    // twice A's entries (98 grains: 156 touched of 320 interface DOFs,
    // 41 280 entries). The choice depends on the springs only, not on the
    // slots' history, so that a restart takes the same path.
    const unsigned int n = interface_dofs.size();
    if (!parameters.overlap_solves ||
        Utilities::MPI::n_mpi_processes(mpi_communicator) > 1 ||
        static_cast<double>(touched_scratch.size()) * n >
          2. * static_cast<double>(effective_matrix.n_nonzero_elements()))
      {
        solver->solve(scratch, correction);
        increment.add(-1., scratch);
        return false;
      }
    interface_correction.assign(n, 0.);
    // Distinct arrays (restrict): the loop vectorises, the sums keep their
    // order.
    double *__restrict sw = interface_correction.data();
    for (const unsigned int j : touched_scratch)
      {
        const double c = w[interface_local[j]];
        if (c == 0.)
          continue;
        const double *__restrict row =
          &interface_compliance[static_cast<std::size_t>(j) * n];
        for (unsigned int i = 0; i < n; ++i)
          sw[i] += row[i] * c;
      }
    ++n_deferred_steps;
    interface_increment.resize(n);
    const double *x = increment.begin();
    for (unsigned int i = 0; i < n; ++i)
      interface_increment[i] = x[interface_local[i]] - sw[i];
    return true;
  }



  // E = H W, column by column in spring_order (threads as
  // woodbury_in_parallel says).
  template <int dim>
  void
  ElasticBody<dim>::Impl::fill_spring_compliance(const unsigned int d)
  {
    const unsigned int r = springs.size();
    for_each_index(r, woodbury_in_parallel, 8, [&](const unsigned int q) {
      const unsigned int c  = spring_order[q];
      const PointSpring &sc = springs[c];
      for (unsigned int e = 0; e < sc.weight.size(); ++e)
        spring_compliance.col(c) +=
          sc.weight[e] *
          touched_compliance.col(slot_position[sc.interface[e]]).head(d);
    });
  }



  // A DOF the springs touch for the first time takes the next slot, its row
  // and column gathered from S (one row of S). When the slots outnumber the
  // touched DOFs twice (contacts have moved on), they are rebuilt: S is
  // dense, n × n, and gathering all of H every window would read most of
  // it (7 MB for 1700 grains).
  template <int dim>
  void
  ElasticBody<dim>::Impl::update_touched_compliance()
  {
    const unsigned int n = interface_dofs.size();
    if (slot_position.size() != n)
      {
        slot_position.assign(n, -1);
        slot_dofs.clear();
      }
    std::vector<unsigned int> &touched = touched_scratch;
    touched.clear();
    for (const PointSpring &s : springs)
      for (const unsigned int k : s.interface)
        touched.push_back(k);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    const unsigned int n_touched = touched.size();

    unsigned int n_new = 0;
    for (const unsigned int k : touched)
      n_new += slot_position[k] < 0;
    const unsigned int first_new =
      slot_dofs.size() + n_new > 2 * n_touched + 16 ? 0 : slot_dofs.size();
    if (first_new == 0)
      {
        for (const unsigned int k : slot_dofs)
          slot_position[k] = -1;
        slot_dofs.clear();
      }
    for (const unsigned int k : touched)
      if (slot_position[k] < 0)
        {
          slot_position[k] = slot_dofs.size();
          slot_dofs.push_back(k);
        }
    const unsigned int d = slot_dofs.size();
    if (touched_compliance.rows() < d)
      {
        const Eigen::Index capacity =
          std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * d, 64));
        touched_compliance.conservativeResize(capacity, capacity);
      }
    for (unsigned int a = first_new; a < d; ++a)
      {
        const double *row =
          &interface_compliance[static_cast<std::size_t>(slot_dofs[a]) * n];
        for (unsigned int b = 0; b <= a; ++b)
          touched_compliance(a, b) = touched_compliance(b, a) =
            row[slot_dofs[b]];
      }
  }



  // G y = Wᵀ x₀ with G = K⁻¹ + Wᵀ S W formed and factorised whole (Eigen's
  // blocked LLᵀ: r³/3 operations).
  template <int dim>
  void
  ElasticBody<dim>::Impl::solve_woodbury_directly(
    const std::vector<double> &kappa)
  {
    const unsigned int r = springs.size();
    woodbury.resize(static_cast<std::size_t>(r) * r);
    for (unsigned int j = 0; j < r; ++j)
      woodbury_column(j, kappa, woodbury.data());
    {
      Eigen::Map<Eigen::MatrixXd>             g(woodbury.data(), r, r);
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> cholesky(g);
      AssertThrow(cholesky.info() == Eigen::Success,
                  ExcMessage("the Woodbury matrix of the point springs "
                             "is not positive definite"));
      Eigen::Map<Eigen::VectorXd> y(spring_y.data(), r);
      cholesky.solveInPlace(y);
    }
  }



  // The same system by conjugate gradients, preconditioned by G's diagonal
  // blocks of the springs on one polyline (factorised by LLᵀ): the faces
  // are coupled only through the body, weakly next to the contact
  // compliance. A product with G is one with E = S W (d × r). Converged
  // to 10⁻¹³ of the right-hand side; G is SPD, so CG converges, and it
  // falls back to the direct solve if it has not within 100 iterations.
  template <int dim>
  void
  ElasticBody<dim>::Impl::solve_woodbury_iteratively(
    const std::vector<double> &kappa)
  {
    const unsigned int r = springs.size();
    polyline_springs.resize(polylines.size());
    for (std::vector<unsigned int> &group : polyline_springs)
      group.clear();
    for (unsigned int c = 0; c < r; ++c)
      polyline_springs[springs[c].polyline].push_back(c);
    // G itself (r × r: its lower triangle as the direct solve has it,
    // then the upper one column by column, so that each thread writes whole
    // columns): a product with it reads r² entries, against d × r of E.
    woodbury.resize(static_cast<std::size_t>(r) * r);
    double *g = woodbury.data();
    for_each_index(r, woodbury_in_parallel, 8, [&](const unsigned int j) {
      woodbury_column(j, kappa, g);
    });
    for_each_index(r, woodbury_in_parallel, 8, [&](const unsigned int i) {
      for (unsigned int j = 0; j < i; ++j)
        g[static_cast<std::size_t>(i) * r + j] =
          g[static_cast<std::size_t>(j) * r + i];
    });
    polyline_woodbury.resize(polylines.size());
    polyline_blocks.resize(polylines.size());
    for_each_index(
      polylines.size(), woodbury_in_parallel, 1, [&](const unsigned int p) {
        const std::vector<unsigned int> &group = polyline_springs[p];
        const unsigned int               n     = group.size();
        if (n == 0)
          return;
        Eigen::MatrixXd &block = polyline_blocks[p];
        block.resize(n, n);
        for (unsigned int j = 0; j < n; ++j)
          for (unsigned int i = j; i < n; ++i)
            block(i, j) = g[static_cast<std::size_t>(group[j]) * r + group[i]];
        polyline_woodbury[p].compute(block);
      });
    for (unsigned int p = 0; p < polylines.size(); ++p)
      AssertThrow(polyline_springs[p].empty() ||
                    polyline_woodbury[p].info() == Eigen::Success,
                  ExcMessage("a block of the Woodbury matrix of the point "
                             "springs is not positive definite"));

    // G v column by column, each thread on its share of the rows: every
    // entry the same sum whatever the slots' order (checkpoints rebuild
    // them in another) and the number of threads.
    const auto apply_g = [&](const Eigen::VectorXd &v, Eigen::VectorXd &out) {
      out.setZero(r);
      double *__restrict o = out.data();
      for_each_share(r,
                     woodbury_in_parallel,
                     [&](const unsigned int first, const unsigned int last) {
                       for (unsigned int c = 0; c < r; ++c)
                         {
                           const double *__restrict column =
                             g + static_cast<std::size_t>(c) * r;
                           const double vc = v[c];
                           for (unsigned int i = first; i < last; ++i)
                             o[i] += column[i] * vc;
                         }
                     });
    };
    const auto precondition = [&](const Eigen::VectorXd &v,
                                  Eigen::VectorXd       &out) {
      for (unsigned int p = 0; p < polylines.size(); ++p)
        {
          const std::vector<unsigned int> &group = polyline_springs[p];
          if (group.empty())
            continue;
          polyline_part.resize(group.size());
          for (unsigned int i = 0; i < group.size(); ++i)
            polyline_part[i] = v[group[i]];
          polyline_woodbury[p].solveInPlace(polyline_part);
          for (unsigned int i = 0; i < group.size(); ++i)
            out[group[i]] = polyline_part[i];
        }
    };
    const Eigen::Map<const Eigen::VectorXd> rhs(spring_y.data(), r);
    Eigen::VectorXd &y = cg_solution, &residual = cg_residual,
                    &z = cg_preconditioned, &direction = cg_direction,
                    &g_direction = cg_product;
    y.setZero(r);
    residual = rhs;
    z.resize(r);
    g_direction.resize(r);
    const double tolerance = 1e-13 * rhs.norm();
    precondition(residual, z);
    direction        = z;
    double rho       = residual.dot(z);
    bool   converged = residual.norm() <= tolerance;
    for (unsigned int k = 0; k < 100 && !converged; ++k)
      {
        apply_g(direction, g_direction);
        const double alpha = rho / direction.dot(g_direction);
        y += alpha * direction;
        residual -= alpha * g_direction;
        converged = residual.norm() <= tolerance;
        precondition(residual, z);
        const double rho_next = residual.dot(z);
        direction             = z + (rho_next / rho) * direction;
        rho                   = rho_next;
      }
    if (!converged)
      {
        solve_woodbury_directly(kappa);
        return;
      }
    std::copy(y.data(), y.data() + r, spring_y.begin());
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template void
  ElasticBody<2>::Impl::clear_point_loads();

  template void
  ElasticBody<2>::Impl::add_point_load(const unsigned int,
                                       const unsigned int,
                                       const double,
                                       const Tensor<1, 2> &,
                                       const PointInterpolation);

  template std::vector<Tensor<1, 2>>
  ElasticBody<2>::Impl::polyline_nodal_loads(const unsigned int) const;

  template void
  ElasticBody<2>::Impl::load_resultant(const std::vector<double> &,
                                       const Point<2> &,
                                       Tensor<1, 2> &,
                                       double &) const;

  template void
  ElasticBody<2>::Impl::add_point_spring(const unsigned int,
                                         const unsigned int,
                                         const double,
                                         const Tensor<1, 2> &,
                                         const double,
                                         const double,
                                         const double,
                                         const double,
                                         const PointInterpolation,
                                         const double);

  template void
  ElasticBody<2>::Impl::compute_interface_compliance();

  template bool
  ElasticBody<2>::Impl::solve_with_springs(const double,
                                           const double,
                                           const double,
                                           const double,
                                           const LA::MPI::Vector *,
                                           const double);

  template void
  ElasticBody<2>::Impl::update_touched_compliance();

  template void
  ElasticBody<2>::Impl::fill_spring_compliance(const unsigned int);

  template void
  ElasticBody<2>::Impl::solve_woodbury_directly(const std::vector<double> &);

  template void
  ElasticBody<2>::Impl::solve_woodbury_iteratively(const std::vector<double> &);
} // namespace fem
