// fem::ElasticBody: the state for checkpoints, in the DOF order of a serial
// enumeration whatever the number of ranks (fem/body_state.h; doc/design.md
// §3, "Checkpoints").

#include "elastic_body_impl.h"

#include <algorithm>
#include <string>
#include <vector>

namespace fem
{
  // @sect4{Checkpoints}

  template <int dim>
  BodyState
  ElasticBody<dim>::Impl::get_state() const
  {
    const Impl &d = *this;
    BodyState   state;
    state.time = d.time;
    d.to_canonical(d.displacement, state.displacement);
    d.to_canonical(d.velocity, state.velocity);
    d.to_canonical(d.acceleration, state.acceleration);
    d.to_canonical(d.load, state.load);
    d.to_canonical(d.previous_point_load, state.point_load);
    d.to_canonical(d.dirichlet_offset, state.dirichlet_offset);
    state.external_work   = d.external_work;
    state.point_load_work = d.point_load_work;
    state.time_step       = d.last_time_step;
    return state;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::set_state(const BodyState &state)
  {
    Impl &d = *this;
    d.from_canonical(state.displacement, d.displacement);
    d.from_canonical(state.velocity, d.velocity);
    d.from_canonical(state.acceleration, d.acceleration);
    d.from_canonical(state.load, d.load);
    d.from_canonical(state.point_load, d.previous_point_load);
    d.from_canonical(state.dirichlet_offset, d.dirichlet_offset);
    // A condensed body's state is that of its retained DOFs, its load the
    // reduced one (the same vectors for a state of a condensed body).
    for (LA::MPI::Vector *v :
         {&d.displacement, &d.velocity, &d.acceleration, &d.dirichlet_offset})
      d.zero_condensed(*v);
    d.project_onto_retained(d.load);
    std::fill(d.spring_load.begin(), d.spring_load.end(), 0.);
    d.spring_force.clear();
    d.time             = state.time;
    d.last_time_step   = state.time_step;
    d.external_work    = state.external_work;
    d.point_load_work  = state.point_load_work;
    d.mass_terms_valid = false;
    d.ghosts_valid     = false;
    d.residual_valid   = false;
    d.update_polylines();
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::to_canonical(const LA::MPI::Vector &v,
                                       std::vector<double>   &out) const
  {
    out.assign(dof_handler.n_dofs(), 0.);
    const double *values = v.begin();
    for (unsigned int k = 0; k < n_owned; ++k)
      out[canonical_of_owned[k]] = values[k];
    sum_in_place(out, mpi_communicator);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::to_canonical(const std::vector<double> &v,
                                       std::vector<double>       &out) const
  {
    out.assign(dof_handler.n_dofs(), 0.);
    for (unsigned int k = 0; k < n_owned; ++k)
      out[canonical_of_owned[k]] = v[k];
    sum_in_place(out, mpi_communicator);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::from_canonical(const std::vector<double> &in,
                                         LA::MPI::Vector           &v) const
  {
    AssertThrow(in.size() == dof_handler.n_dofs(),
                ExcMessage("state vector has " + std::to_string(in.size()) +
                           " entries, the body " +
                           std::to_string(dof_handler.n_dofs()) + " DOFs"));
    double *values = v.begin();
    for (unsigned int k = 0; k < n_owned; ++k)
      values[k] = in[canonical_of_owned[k]];
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::from_canonical(const std::vector<double> &in,
                                         std::vector<double>       &v) const
  {
    AssertThrow(in.size() == dof_handler.n_dofs(),
                ExcMessage("state vector size does not match the DOFs"));
    v.resize(n_owned);
    for (unsigned int k = 0; k < n_owned; ++k)
      v[k] = in[canonical_of_owned[k]];
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template BodyState
  ElasticBody<2>::Impl::get_state() const;

  template void
  ElasticBody<2>::Impl::set_state(const BodyState &);

  template void
  ElasticBody<2>::Impl::to_canonical(const LA::MPI::Vector &,
                                     std::vector<double> &) const;

  template void
  ElasticBody<2>::Impl::to_canonical(const std::vector<double> &,
                                     std::vector<double> &) const;

  template void
  ElasticBody<2>::Impl::from_canonical(const std::vector<double> &,
                                       LA::MPI::Vector &) const;

  template void
  ElasticBody<2>::Impl::from_canonical(const std::vector<double> &,
                                       std::vector<double> &) const;
} // namespace fem
