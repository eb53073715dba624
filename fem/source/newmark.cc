// fem::ElasticBody: the prescribed displacements (Dirichlet groups) and their
// reactions, the effective matrix and its factorisation, and the Newmark step
// with its deferred completion (doc/design.md §2.7).

#include <deal.II/grid/grid_tools.h>

#include "elastic_body_impl.h"

#include <algorithm>
#include <functional>
#include <map>
#include <vector>

namespace fem
{
  // @sect4{Prescribed displacements}

  template <int dim>
  std::vector<unsigned int>
  ElasticBody<dim>::Impl::owned_boundary_dofs(
    const types::boundary_id boundary_id,
    const ComponentMask     &components) const
  {
    std::vector<unsigned int>            local;
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() &&
            cell->face(f)->boundary_id() == boundary_id)
          {
            cell->face(f)->get_dof_indices(face_dofs);
            for (unsigned int j = 0; j < face_dofs.size(); ++j)
              if (components[fe.face_system_to_component_index(j, f).first] &&
                  locally_owned_dofs.is_element(face_dofs[j]))
                local.push_back(
                  locally_owned_dofs.index_within_set(face_dofs[j]));
          }
    std::sort(local.begin(), local.end());
    local.erase(std::unique(local.begin(), local.end()), local.end());
    check_not_condensed(local,
                        "boundary " + std::to_string(boundary_id) +
                          " (a prescribed displacement)");
    return local;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::Impl::add_dirichlet_boundary(
    const types::boundary_id boundary_id,
    const ComponentMask     &components,
    const double             value,
    const bool               keep_current_shape)
  {
    AssertThrow(components.size() == dim,
                ExcMessage("need a mask of dim entries"));
    DirichletGroup group;
    group.local_dofs     = owned_boundary_dofs(boundary_id, components);
    group.components     = components;
    group.value          = value;
    double       *offset = dirichlet_offset.begin();
    const double *u      = displacement.begin();
    for (const unsigned int k : group.local_dofs)
      offset[k] = keep_current_shape ? u[k] - value : 0.;
    dirichlet_groups.push_back(group);
    invalidate_constraints();
    return dirichlet_groups.size() - 1;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::Impl::add_dirichlet_vertex(const Point<dim>    &vertex,
                                               const ComponentMask &components,
                                               const double         value)
  {
    AssertThrow(components.size() == dim,
                ExcMessage("need a mask of dim entries"));
    const double   tolerance = 1e-10 * GridTools::diameter(triangulation);
    DirichletGroup group;
    for (unsigned int k = 0; k < n_owned; ++k)
      if (components[owned_components[k]] &&
          owned_support_points[k].distance(vertex) < tolerance)
        group.local_dofs.push_back(k);
    const unsigned int n_found =
      Utilities::MPI::sum(static_cast<unsigned int>(group.local_dofs.size()),
                          mpi_communicator);
    AssertThrow(n_found == components.n_selected_components(),
                ExcMessage("no mesh vertex at the given point"));
    check_not_condensed(group.local_dofs, "a prescribed vertex");
    group.components = components;
    group.value      = value;
    double *offset   = dirichlet_offset.begin();
    for (const unsigned int k : group.local_dofs)
      offset[k] = 0.;
    dirichlet_groups.push_back(group);
    invalidate_constraints();
    return dirichlet_groups.size() - 1;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::remove_dirichlet(const unsigned int group)
  {
    AssertThrow(group < dirichlet_groups.size() &&
                  dirichlet_groups[group].active,
                ExcMessage("no such Dirichlet group"));
    dirichlet_groups[group].active = false;
    double *offset                 = dirichlet_offset.begin();
    for (const unsigned int k : dirichlet_groups[group].local_dofs)
      offset[k] = 0.;
    invalidate_constraints();
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::set_dirichlet_value(const unsigned int group,
                                              const double       value)
  {
    AssertThrow(group < dirichlet_groups.size() &&
                  dirichlet_groups[group].active,
                ExcMessage("no such Dirichlet group"));
    dirichlet_groups[group].value = value;
  }



  template <int dim>
  double
  ElasticBody<dim>::Impl::get_dirichlet_value(const unsigned int group) const
  {
    AssertThrow(group < dirichlet_groups.size(),
                ExcMessage("no such Dirichlet group"));
    return dirichlet_groups[group].value;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::invalidate_constraints()
  {
    needs_factorization = true;
    residual_valid      = false;
    collect_constrained_dofs();
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::collect_constrained_dofs()
  {
    // A DOF in several groups takes the value of the last one.
    std::map<unsigned int, unsigned int> group_of_dof;
    for (unsigned int g = 0; g < dirichlet_groups.size(); ++g)
      if (dirichlet_groups[g].active)
        for (const unsigned int k : dirichlet_groups[g].local_dofs)
          group_of_dof[k] = g;
    constrained_local.clear();
    constrained_group.clear();
    for (const auto &[k, g] : group_of_dof)
      {
        constrained_local.push_back(k);
        constrained_group.push_back(g);
      }
  }



  template <int dim>
  Tensor<1, dim>
  ElasticBody<dim>::Impl::reaction_force(const unsigned int group) const
  {
    AssertThrow(group < dirichlet_groups.size(),
                ExcMessage("no such Dirichlet group"));
    compute_residual();
    Tensor<1, dim> force;
    const double  *r = residual.begin();
    const auto    &g = dirichlet_groups[group];
    if (g.active)
      for (const unsigned int k : g.local_dofs)
        force[owned_components[k]] += r[k];
    return Utilities::MPI::sum(force, mpi_communicator);
  }



  // r = M a + C v + K u − f: at the prescribed DOFs, the support's force on
  // the body. reaction_force() reads those rows only: on one rank only they
  // are formed, each the same sum in the same order as a row of the whole
  // product (the same bits).
  template <int dim>
  void
  ElasticBody<dim>::Impl::compute_residual() const
  {
    if (residual_valid)
      return;
    const bool rows_only =
      has_local_columns(stiffness_matrix.trilinos_matrix()) &&
      has_local_columns(mass_matrix.trilinos_matrix());
    // residual = A x (add: residual += A x).
    const auto product = [&](const LA::MPI::SparseMatrix &matrix,
                             const LA::MPI::Vector       &x,
                             const bool                   add) {
      if (!rows_only)
        {
          if (add)
            matrix.vmult_add(residual, x);
          else
            matrix.vmult(residual, x);
          return;
        }
      const Epetra_CrsMatrix &m  = matrix.trilinos_matrix();
      const double           *xp = x.begin();
      double                 *r  = residual.begin();
      for (const unsigned int k : constrained_local)
        {
          const double sum = row_product(m, k, xp);
          r[k]             = add ? r[k] + sum : sum;
        }
    };
    LA::MPI::Vector tmp(displacement);
    if (parameters.integration == TimeIntegration::newmark &&
        parameters.load_timing == LoadTiming::step_mean)
      {
        // The step means ū = u − Δt v/2 + Δt² a/4, v̄ = v − Δt a/2 (a the
        // mean acceleration): r̄ = M a + C v̄ + K ū − f̄.
        const double    dt = last_time_step;
        LA::MPI::Vector v_mean(velocity);
        v_mean.add(-0.5 * dt, acceleration);
        tmp.add(-0.5 * dt, velocity, 0.25 * dt * dt, acceleration);
        tmp.add(parameters.rayleigh_stiffness, v_mean);
        product(stiffness_matrix, tmp, false);
        tmp = acceleration;
        tmp.add(parameters.rayleigh_mass, v_mean);
        product(mass_matrix, tmp, true);
      }
    else if (parameters.integration == TimeIntegration::newmark)
      {
        tmp.add(parameters.rayleigh_stiffness, velocity);
        product(stiffness_matrix, tmp, false);
        tmp = acceleration;
        tmp.add(parameters.rayleigh_mass, velocity);
        product(mass_matrix, tmp, true);
      }
    else
      product(stiffness_matrix, tmp, false);
    if (rows_only)
      {
        double       *r = residual.begin();
        const double *f = load.begin();
        for (const unsigned int k : constrained_local)
          r[k] -= f[k];
      }
    else
      residual.add(-1., load);
    residual_valid = true;
  }



  // @sect4{The effective matrix}

  // A = (1 + c1 α_K) K + (c0 + c1 α_M) M with the rows of the prescribed DOFs
  // replaced by d·I (d = mean diagonal there), factorised with Amesos_Klu
  // (given as Aᵀ, see TransposedDirectSolver).
  template <int dim>
  void
  ElasticBody<dim>::Impl::factorize(const double dt)
  {
    double c_k = 1., c_m = 0.;
    if (parameters.integration == TimeIntegration::newmark)
      {
        const double beta = 0.25, gamma = 0.5;
        const double c0 = 1. / (beta * dt * dt), c1 = gamma / (beta * dt);
        c_k = 1. + c1 * parameters.rayleigh_stiffness;
        c_m = c0 + c1 * parameters.rayleigh_mass;
      }
    effective_stiffness_factor = c_k;
    effective_mass_factor      = c_m;
    effective_matrix.copy_from(stiffness_matrix);
    effective_matrix *= c_k;
    if (c_m != 0.)
      effective_matrix.add(c_m, mass_matrix);

    std::vector<types::global_dof_index> rows;
    rows.reserve(constrained_local.size());
    double diagonal_sum = 0.;
    for (const unsigned int k : constrained_local)
      {
        rows.push_back(locally_owned_dofs.nth_index_in_set(k));
        diagonal_sum += effective_matrix.diag_element(rows.back());
      }
    const double n_rows =
      Utilities::MPI::sum(static_cast<double>(rows.size()), mpi_communicator);
    diagonal_sum   = Utilities::MPI::sum(diagonal_sum, mpi_communicator);
    diagonal_scale = n_rows > 0 ? diagonal_sum / n_rows : 1.;
    // The solver takes Aᵀ: A is symmetric but for its replaced rows, so Aᵀ
    // is the matrix with the columns of the prescribed DOFs replaced.
    std::vector<char> prescribed(dof_handler.n_dofs(), 0);
    for (const std::vector<types::global_dof_index> &part :
         Utilities::MPI::all_gather(mpi_communicator, rows))
      for (const types::global_dof_index k : part)
        prescribed[k] = 1;
    // The condensed DOFs (one rank: local = global) as if prescribed at
    // zero: their rows and columns are empty but for the diagonal.
    for (const unsigned int k : condensed_local)
      prescribed[k] = 1;
    // (end(row) once per row: each call reads the next row's entries.)
    for (const types::global_dof_index row : locally_owned_dofs)
      for (auto entry = effective_matrix.begin(row),
                end   = effective_matrix.end(row);
           entry != end;
           ++entry)
        if (prescribed[entry->column()])
          entry->value() = entry->column() == row ? diagonal_scale : 0.;
    effective_matrix.compress(VectorOperation::insert);

    solver = std::make_unique<TransposedDirectSolver>();
    solver->initialize(effective_matrix);
    compact_mass.reinit(mass_matrix.trilinos_matrix());
    factorized_dt       = dt;
    needs_factorization = false;
    compliance_valid    = false;
    mass_terms_valid    = false;
    ++n_factorizations;
  }



  // @sect4{The mass matrix with the prescribed rows replaced}

  // (The initial acceleration, and the critical time step of
  // body_results.cc.)
  template <int dim>
  ElasticBody<dim>::Impl::MassSolver::MassSolver(const Impl &impl)
    : direct(control)
  {
    matrix.copy_from(impl.mass_matrix);
    std::vector<types::global_dof_index> rows;
    for (const unsigned int k : impl.constrained_local)
      rows.push_back(impl.locally_owned_dofs.nth_index_in_set(k));
    for (const unsigned int k : impl.condensed_local)
      rows.push_back(k);
    matrix.clear_rows(rows, 1.);
    direct.initialize(matrix);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::MassSolver::solve(LA::MPI::Vector       &x,
                                            const LA::MPI::Vector &b)
  {
    direct.solve(x, b);
  }



  // @sect4{Time stepping}

  template <int dim>
  void
  ElasticBody<dim>::Impl::set_initial_condition(
    const std::function<Tensor<1, dim>(const Point<dim> &)> &u0,
    const std::function<Tensor<1, dim>(const Point<dim> &)> &v0)
  {
    Impl   &d = *this;
    double *u = d.displacement.begin();
    double *v = d.velocity.begin();
    for (unsigned int k = 0; k < d.n_owned; ++k)
      {
        u[k] = u0(d.owned_support_points[k])[d.owned_components[k]];
        v[k] = v0(d.owned_support_points[k])[d.owned_components[k]];
      }
    // The retained DOFs carry the state of a condensed body.
    d.zero_condensed(d.displacement);
    d.zero_condensed(d.velocity);
    // M a = f − K u − C v, a = 0 where the displacement is prescribed.
    d.assemble_load(d.load);
    d.previous_point_load = d.point_load;
    std::fill(d.spring_load.begin(), d.spring_load.end(), 0.);
    d.spring_force.clear();
    d.acceleration = 0.;
    if (d.parameters.integration == TimeIntegration::newmark)
      {
        d.scratch = d.displacement;
        d.scratch.add(d.parameters.rayleigh_stiffness, d.velocity);
        d.stiffness_matrix.vmult(d.rhs, d.scratch);
        d.mass_matrix.vmult(d.scratch, d.velocity);
        d.rhs.add(d.parameters.rayleigh_mass, d.scratch);
        d.rhs.sadd(-1., 1., d.load);
        double *r = d.rhs.begin();
        for (const unsigned int k : d.constrained_local)
          r[k] = 0.;
        MassSolver(d).solve(d.acceleration, d.rhs);
      }
    d.mass_terms_valid = false;
    d.ghosts_valid     = false;
    d.residual_valid   = false;
    d.update_polylines();
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::advance(const double dt)
  {
    AssertThrow(dt > 0., ExcMessage("time step must be > 0"));
    Impl      &d       = *this;
    const bool newmark = d.parameters.integration == TimeIntegration::newmark;
    if (d.needs_factorization || (newmark && dt != d.factorized_dt))
      d.factorize(dt);

    d.assemble_load(d.next_load);

    // Newmark constants (β = 1/4, γ = 1/2; doc/design.md §2.7).
    const double beta = 0.25, gamma = 0.5;
    const double c0 = 1. / (beta * dt * dt), c1 = gamma / (beta * dt),
                 c2 = 1. / (beta * dt), c3 = 1. / (2. * beta) - 1.,
                 c4 = gamma / beta - 1., c5 = dt * (gamma / (2. * beta) - 1.);

    // Step means (LoadTiming::step_mean): the loads stand for f̄ and
    //   A Δu = 2 f̄ − 2 K u_n + c2 M v_n,  v_{n+1} = 2 Δu/Δt − v_n
    // (c2 = 4/Δt; the damping terms all sit in A).
    const bool step_mean =
      newmark && d.parameters.load_timing == LoadTiming::step_mean;
    // Newmark: on the free rows K = (A − c_m M)/c_k (A before its prescribed
    // rows are replaced), so −s K z = s c_m M z − s A z and
    //   Δu = A⁻¹ (F + M w) − s z,  w = (mass terms) + s c_m z,
    // one product with M per step instead of one with K and one with M.
    // Step means: F = 2 f̄, s = 2/c_k, z = u_n, mass terms c2 v_n.
    // Otherwise: F = f, s = 1/c_k, z = u − α_K (c4 v + c5 a), mass terms
    // (c2 + α_M c4) v + (c3 + α_M c5) a.
    d.step = {dt, c0, c1, c2, c3, c4, c5, newmark, step_mean};
    const LA::MPI::Vector *shift        = nullptr;
    double                 shift_factor = 0.;
    if (newmark)
      {
        shift_factor = (step_mean ? 2. : 1.) / d.effective_stiffness_factor;
        shift        = step_mean ? &d.displacement : &d.shifted_displacement;
        // M w, unless the worker has formed it at the end of the last step.
        if (!d.mass_terms_valid || d.mass_terms_dt != dt)
          d.compute_mass_terms();
        d.rhs = d.mass_terms;
        d.rhs.add(step_mean ? 2. : 1., d.next_load);
      }
    else
      {
        // Quasi-static: rhs = f − K u.
        d.stiffness_matrix.vmult(d.rhs, d.displacement);
        d.rhs.sadd(-1., 1., d.next_load);
      }

    // Prescribed increments Δu_D = offset + value − u_D.
    double              *r          = d.rhs.begin();
    const double        *u          = d.displacement.begin();
    const double        *offset     = d.dirichlet_offset.begin();
    std::vector<double> &prescribed = d.prescribed_increment;
    const double        *z          = shift ? shift->begin() : nullptr;
    prescribed.resize(d.constrained_local.size());
    for (unsigned int i = 0; i < d.constrained_local.size(); ++i)
      {
        const unsigned int k = d.constrained_local[i];
        prescribed[i] =
          offset[k] + d.dirichlet_groups[d.constrained_group[i]].value - u[k];
        r[k] = d.diagonal_scale * prescribed[i];
        // A x = rhs gives x = Δu + s z there as well.
        if (z != nullptr)
          r[k] += d.diagonal_scale * shift_factor * z[k];
      }
    d.mass_terms_valid = false;
    bool deferred;
    if (step_mean)
      deferred = d.solve_with_springs(2., 1. / dt, 0., 0., shift, shift_factor);
    else if (newmark)
      deferred = d.solve_with_springs(1., c1, c4, c5, shift, shift_factor);
    else
      deferred = d.solve_with_springs(1., 1. / dt, 0., 0.);
    if (!deferred)
      {
        d.complete_step();
        d.update_polylines();
      }
    else
      {
        d.update_interface_state();
        if (d.worker)
          d.worker->run([&d]() { d.complete_deferred_step(); });
        else
          d.complete_deferred_step();
      }
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::complete_step()
  {
    Impl        &d  = *this;
    const double dt = step.dt, c0 = step.c0, c1 = step.c1, c2 = step.c2,
                 c3 = step.c3, c4 = step.c4, c5 = step.c5;
    const bool newmark = step.newmark, step_mean = step.step_mean;
    double    *du = d.increment.begin();
    for (unsigned int i = 0; i < d.constrained_local.size(); ++i)
      du[d.constrained_local[i]] = d.prescribed_increment[i];

    // The spring forces join the point loads of the new state.
    {
      double *f_new = d.next_load.begin();
      for (unsigned int k = 0; k < d.n_owned; ++k)
        f_new[k] += d.spring_load[k];
    }

    // Work of the applied loads, trapezoidal in time (or f̄·Δu).
    {
      const double *f_old = d.load.begin();
      const double *f_new = d.next_load.begin();
      double        w[2]  = {0., 0.};
      if (step_mean)
        for (unsigned int k = 0; k < d.n_owned; ++k)
          {
            w[0] += f_new[k] * du[k];
            w[1] += (d.point_load[k] + d.spring_load[k]) * du[k];
          }
      else
        for (unsigned int k = 0; k < d.n_owned; ++k)
          {
            w[0] += 0.5 * (f_old[k] + f_new[k]) * du[k];
            w[1] +=
              0.5 *
              (d.previous_point_load[k] + d.point_load[k] + d.spring_load[k]) *
              du[k];
          }
      // (No MPI call on one rank: this may run on the worker thread.)
      if (Utilities::MPI::n_mpi_processes(d.mpi_communicator) > 1)
        Utilities::MPI::sum(ArrayView<const double>(w, 2),
                            d.mpi_communicator,
                            ArrayView<double>(w, 2));
      d.external_work += w[0];
      d.point_load_work += w[1];
    }

    if (step_mean)
      {
        // v_{n+1} = 2 Δu/Δt − v_n; a is the step's mean acceleration.
        d.scratch.equ(2. / (dt * dt), d.increment);
        d.scratch.add(-2. / dt, d.velocity);
        d.velocity.sadd(-1., 2. / dt, d.increment);
        d.acceleration.swap(d.scratch);
        // A prescribed DOF moves at its step's rate Δu/Δt (doc/design.md
        // §2.7): 2 Δu/Δt − v_n would alternate about it when the motion
        // starts from rest (the switch to displacement control).
        double *v = d.velocity.begin();
        double *a = d.acceleration.begin();
        for (const unsigned int k : d.constrained_local)
          {
            v[k] = du[k] / dt;
            a[k] = 0.;
          }
      }
    else if (newmark)
      {
        // a_{n+1} = c0 Δu − c2 v_n − c3 a_n, v_{n+1} = c1 Δu − c4 v_n − c5 a_n
        d.scratch.equ(c0, d.increment);
        d.scratch.add(-c2, d.velocity, -c3, d.acceleration);
        d.velocity.sadd(-c4, c1, d.increment);
        if (c5 != 0.)
          d.velocity.add(-c5, d.acceleration);
        d.acceleration.swap(d.scratch);
      }
    else
      {
        d.velocity.equ(1. / dt, d.increment);
        d.acceleration = 0.;
      }
    d.displacement.add(1., d.increment);
    d.load.swap(d.next_load);
    for (unsigned int k = 0; k < d.n_owned; ++k)
      d.previous_point_load[k] = d.point_load[k] + d.spring_load[k];
    d.time += dt;
    d.last_time_step = dt;
    d.ghosts_valid   = false;
    d.residual_valid = false;
  }



  // z and M w of advance() for the state and the step constants in `step`
  // (Newmark).
  template <int dim>
  void
  ElasticBody<dim>::Impl::compute_mass_terms()
  {
    const double alpha_m = parameters.rayleigh_mass;
    const double alpha_k = parameters.rayleigh_stiffness;
    const double c_m     = effective_mass_factor;
    const double s = (step.step_mean ? 2. : 1.) / effective_stiffness_factor;
    const StepConstants   &k     = step;
    const LA::MPI::Vector *shift = &displacement;
    if (k.step_mean)
      scratch.equ(k.c2, velocity);
    else
      {
        shifted_displacement = displacement;
        if (alpha_k != 0.)
          {
            shifted_displacement.add(-alpha_k * k.c4, velocity);
            if (k.c5 != 0.)
              shifted_displacement.add(-alpha_k * k.c5, acceleration);
          }
        shift = &shifted_displacement;
        scratch.equ(k.c2 + alpha_m * k.c4, velocity);
        scratch.add(k.c3 + alpha_m * k.c5, acceleration);
      }
    scratch.add(s * c_m, *shift);
    if (compact_mass.empty())
      mass_matrix.vmult(mass_terms, scratch);
    else
      compact_mass.vmult(mass_terms.begin(), scratch.begin());
    mass_terms_valid = true;
    mass_terms_dt    = k.dt;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::update_interface_state()
  {
    const unsigned int n  = interface_dofs.size();
    const double      *u  = displacement.begin();
    const double      *v  = velocity.begin();
    const double      *a  = acceleration.begin();
    const double       dt = step.dt;
    interface_displacement.resize(n);
    interface_velocity.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const int k = interface_local[i];
        if (interface_constraint[i] >= 0)
          interface_increment[i] =
            prescribed_increment[interface_constraint[i]];
        const double du           = interface_increment[i];
        interface_displacement[i] = u[k] + du;
        // As in complete_step().
        if (step.step_mean)
          interface_velocity[i] = 2. / dt * du - v[k];
        else if (step.newmark)
          interface_velocity[i] =
            step.c1 * du - step.c4 * v[k] - step.c5 * a[k];
        else
          interface_velocity[i] = du / dt;
      }
    for (Polyline &p : polylines)
      for (unsigned int b = 0; b < p.nodes.size(); ++b)
        for (unsigned int c = 0; c < dim; ++c)
          {
            const unsigned int i = p.nodes[b].interface[c];
            p.data.points[b][c] =
              p.data.reference_points[b][c] + interface_displacement[i];
            p.data.velocities[b][c] = interface_velocity[i];
          }
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::complete_deferred_step()
  {
    solver->solve(scratch, correction);
    increment.add(-1., scratch);
    const unsigned int n  = interface_dofs.size();
    double            *du = increment.begin();
    for (unsigned int i = 0; i < n; ++i)
      du[interface_local[i]] = interface_increment[i];
    complete_step();
    double *u = displacement.begin();
    double *v = velocity.begin();
    for (unsigned int i = 0; i < n; ++i)
      {
        u[interface_local[i]] = interface_displacement[i];
        v[interface_local[i]] = interface_velocity[i];
      }
    // The next step's M w, while the caller is busy (the same as advance()
    // would form).
    if (step.newmark)
      compute_mass_terms();
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template std::vector<unsigned int>
  ElasticBody<2>::Impl::owned_boundary_dofs(const types::boundary_id,
                                            const ComponentMask &) const;

  template unsigned int
  ElasticBody<2>::Impl::add_dirichlet_boundary(const types::boundary_id,
                                               const ComponentMask &,
                                               const double,
                                               const bool);

  template unsigned int
  ElasticBody<2>::Impl::add_dirichlet_vertex(const Point<2> &,
                                             const ComponentMask &,
                                             const double);

  template void
  ElasticBody<2>::Impl::remove_dirichlet(const unsigned int);

  template void
  ElasticBody<2>::Impl::set_dirichlet_value(const unsigned int, const double);

  template double
  ElasticBody<2>::Impl::get_dirichlet_value(const unsigned int) const;

  template void
  ElasticBody<2>::Impl::invalidate_constraints();

  template void
  ElasticBody<2>::Impl::collect_constrained_dofs();

  template Tensor<1, 2>
  ElasticBody<2>::Impl::reaction_force(const unsigned int) const;

  template void
  ElasticBody<2>::Impl::compute_residual() const;

  template void
  ElasticBody<2>::Impl::factorize(const double);

  template ElasticBody<2>::Impl::MassSolver::MassSolver(const Impl &);

  template void
  ElasticBody<2>::Impl::MassSolver::solve(LA::MPI::Vector &,
                                          const LA::MPI::Vector &);

  template void
  ElasticBody<2>::Impl::set_initial_condition(
    const std::function<Tensor<1, 2>(const Point<2> &)> &,
    const std::function<Tensor<1, 2>(const Point<2> &)> &);

  template void
  ElasticBody<2>::Impl::advance(const double);

  template void
  ElasticBody<2>::Impl::complete_step();

  template void
  ElasticBody<2>::Impl::compute_mass_terms();

  template void
  ElasticBody<2>::Impl::update_interface_state();

  template void
  ElasticBody<2>::Impl::complete_deferred_step();
} // namespace fem
