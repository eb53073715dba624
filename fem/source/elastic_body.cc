// fem::ElasticBody (fem/elastic_body.h): the construction of the body and
// the checks of its parameters, and the public interface, which only waits
// for a deferred step and forwards to the Impl (elastic_body_impl.h lists
// the sources of the rest).

#include <deal.II/distributed/shared_tria.h>
#include <deal.II/fe/fe_q.h>

#include "elastic_body_impl.h"
#include <sched.h>

#include <memory>
#include <string>
#include <thread>

namespace fem
{
  namespace
  {
    /// The cores this process may run on (its affinity mask).
    unsigned int
    cores_of_this_process()
    {
      cpu_set_t set;
      CPU_ZERO(&set);
      if (sched_getaffinity(0, sizeof(set), &set) != 0)
        return std::thread::hardware_concurrency();
      return static_cast<unsigned int>(CPU_COUNT(&set));
    }
  } // namespace

  // @sect3{Construction and parameters}

  template <int dim>
  ElasticBody<dim>::Impl::Impl(const Triangulation<dim>    &triangulation,
                               const ElasticBodyParameters &parameters,
                               const MPI_Comm               mpi_communicator)
    : mpi_communicator(mpi_communicator)
    , parameters(parameters)
    , triangulation(triangulation)
    , fe(FE_Q<dim>(parameters.degree), dim)
    , mapping(parameters.mapping_degree)
    , dof_handler(triangulation)
    , quadrature(parameters.degree + 1)
    , face_quadrature(parameters.degree + 1)
  {
    AssertThrow(dim == 2, ExcMessage("fem::ElasticBody is plane strain, 2D"));
    AssertThrow(parameters.degree >= 1, ExcMessage("need degree >= 1"));
    // Eigen blocks its dense products (the Woodbury factorisation) by the
    // cache sizes it reads off the CPU, and the blocking sets the order of
    // the sums: fixed sizes give the same bits on every machine (README.md,
    // "Reproducibility"). (They hold for the whole process, point_springs.cc
    // included.)
    Eigen::setCpuCacheSizes(32 * 1024, 512 * 1024, 4 * 1024 * 1024);
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi_communicator) == 1 ||
                  dynamic_cast<const parallel::shared::Triangulation<dim> *>(
                    &triangulation) != nullptr,
                ExcMessage("fem::ElasticBody on more than one rank needs a "
                           "parallel::shared::Triangulation"));
    AssertThrow(!triangulation.has_hanging_nodes(),
                ExcMessage("fem::ElasticBody needs a conforming mesh"));
    AssertThrow(parameters.rayleigh_mass >= 0. &&
                  parameters.rayleigh_stiffness >= 0.,
                ExcMessage("Rayleigh coefficients must be >= 0"));
    // The worker thread only on a lone rank, and only with a core to spare
    // for it: the sweep's ranks share the machine's cores, and a rank
    // bound to one core (mpirun -np 1 or 2 binds each rank to a core) has
    // none to spare.
    if (parameters.overlap_solves && parameters.solve_thread &&
        Utilities::MPI::n_mpi_processes(mpi_communicator) == 1 &&
        std::thread::hardware_concurrency() >=
          2 * Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) &&
        cores_of_this_process() >= 2)
      worker = std::make_unique<StepWorker>();
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        const auto it = parameters.materials.find(cell->material_id());
        AssertThrow(it != parameters.materials.end(),
                    ExcMessage("no material for material id " +
                               std::to_string(cell->material_id())));
        const ElasticMaterial &m = it->second;
        AssertThrow(m.young_modulus > 0. && m.density > 0. &&
                      m.poisson_ratio > -1. && m.poisson_ratio < 0.5,
                    ExcMessage("material " +
                               std::to_string(cell->material_id()) +
                               ": need E > 0, ρ > 0, −1 < ν < 0.5"));
      }

    setup_system();
    assemble_system();
    assemble_boundary_loads();
    condense();
    make_canonical_order();
  }



  template <int dim>
  const ElasticMaterial &
  ElasticBody<dim>::Impl::material(
    const typename Triangulation<dim>::cell_iterator &cell) const
  {
    return parameters.materials.at(cell->material_id());
  }



  // @sect3{The public interface}

  // Every member waits for a step left to the worker thread (finish_step())
  // before it reads or changes the body, except those that touch nothing
  // the deferred step works on; the work itself is the Impl's.

  template <int dim>
  ElasticBody<dim>::ElasticBody(const Triangulation<dim>    &triangulation,
                                const ElasticBodyParameters &parameters,
                                MPI_Comm                     mpi_communicator)
    : impl(std::make_unique<Impl>(triangulation, parameters, mpi_communicator))
  {}



  template <int dim>
  ElasticBody<dim>::~ElasticBody() = default;



  template <int dim>
  types::global_dof_index
  ElasticBody<dim>::n_dofs() const
  {
    return impl->dof_handler.n_dofs();
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_condensed_dofs() const
  {
    return impl->condensed_local.size();
  }



  template <int dim>
  const ElasticBodyParameters &
  ElasticBody<dim>::get_parameters() const
  {
    return impl->parameters;
  }



  template <int dim>
  double
  ElasticBody<dim>::time() const
  {
    impl->finish_step();
    return impl->time;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_factorizations() const
  {
    impl->finish_step();
    return impl->n_factorizations;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_deferred_steps() const
  {
    return impl->n_deferred_steps;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_threaded_woodbury_steps() const
  {
    return impl->n_threaded_woodbury_steps;
  }



  template <int dim>
  bool
  ElasticBody<dim>::has_solve_thread() const
  {
    return impl->worker != nullptr;
  }



  // @sect4{Prescribed displacements (newmark.cc)}

  template <int dim>
  unsigned int
  ElasticBody<dim>::add_dirichlet_boundary(const types::boundary_id boundary_id,
                                           const ComponentMask     &components,
                                           const double             value,
                                           const bool keep_current_shape)
  {
    impl->finish_step();
    return impl->add_dirichlet_boundary(boundary_id,
                                        components,
                                        value,
                                        keep_current_shape);
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::add_dirichlet_vertex(const Point<dim>    &vertex,
                                         const ComponentMask &components,
                                         const double         value)
  {
    impl->finish_step();
    return impl->add_dirichlet_vertex(vertex, components, value);
  }



  template <int dim>
  void
  ElasticBody<dim>::remove_dirichlet(const unsigned int group)
  {
    impl->finish_step();
    impl->remove_dirichlet(group);
  }



  template <int dim>
  void
  ElasticBody<dim>::set_dirichlet_value(const unsigned int group,
                                        const double       value)
  {
    impl->finish_step();
    impl->set_dirichlet_value(group, value);
  }



  template <int dim>
  double
  ElasticBody<dim>::get_dirichlet_value(const unsigned int group) const
  {
    impl->finish_step();
    return impl->get_dirichlet_value(group);
  }



  template <int dim>
  Tensor<1, dim>
  ElasticBody<dim>::reaction_force(const unsigned int group) const
  {
    impl->finish_step();
    return impl->reaction_force(group);
  }



  // @sect4{Loads (assembly.cc, point_springs.cc)}

  template <int dim>
  void
  ElasticBody<dim>::set_pressure(const types::boundary_id boundary_id,
                                 const double             pressure)
  {
    impl->finish_step();
    impl->set_pressure(boundary_id, pressure);
  }



  template <int dim>
  void
  ElasticBody<dim>::set_rayleigh_damping(const double mass,
                                         const double stiffness)
  {
    AssertThrow(mass >= 0. && stiffness >= 0.,
                ExcMessage("Rayleigh damping needs alpha_M >= 0 and "
                           "alpha_K >= 0"));
    impl->finish_step();
    Impl &d = *impl;
    if (mass == d.parameters.rayleigh_mass &&
        stiffness == d.parameters.rayleigh_stiffness)
      return;
    d.parameters.rayleigh_mass      = mass;
    d.parameters.rayleigh_stiffness = stiffness;
    // A = (1 + c1 α_K) K + (c0 + c1 α_M) M, the shift z and M w, and the
    // residual's C v̄ all hold the old values.
    d.needs_factorization = true;
    d.mass_terms_valid    = false;
    d.residual_valid      = false;
  }



  template <int dim>
  void
  ElasticBody<dim>::set_traction(const types::boundary_id boundary_id,
                                 const Tensor<1, dim>    &traction)
  {
    impl->finish_step();
    impl->set_traction(boundary_id, traction);
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::add_boundary_polyline(const types::boundary_id boundary_id,
                                          const unsigned int       axis)
  {
    impl->finish_step();
    return impl->add_boundary_polyline(boundary_id, axis);
  }



  // (No wait: the polylines are up to date when advance() returns.)
  template <int dim>
  const BoundaryPolyline<dim> &
  ElasticBody<dim>::boundary_polyline(const unsigned int polyline) const
  {
    return impl->boundary_polyline(polyline);
  }



  template <int dim>
  void
  ElasticBody<dim>::clear_point_loads()
  {
    impl->finish_step();
    impl->clear_point_loads();
  }



  template <int dim>
  void
  ElasticBody<dim>::add_point_load(const unsigned int       polyline,
                                   const unsigned int       segment,
                                   const double             t,
                                   const Tensor<1, dim>    &force,
                                   const PointInterpolation interpolation)
  {
    impl->finish_step();
    impl->add_point_load(polyline, segment, t, force, interpolation);
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  ElasticBody<dim>::polyline_nodal_loads(const unsigned int polyline) const
  {
    impl->finish_step();
    return impl->polyline_nodal_loads(polyline);
  }



  template <int dim>
  void
  ElasticBody<dim>::point_load_resultant(const Point<dim> &center,
                                         Tensor<1, dim>   &force,
                                         double           &moment) const
  {
    impl->finish_step();
    impl->load_resultant(impl->point_load, center, force, moment);
  }



  template <int dim>
  void
  ElasticBody<dim>::add_point_spring(const unsigned int    polyline,
                                     const unsigned int    segment,
                                     const double          t,
                                     const Tensor<1, dim> &direction,
                                     const double          stiffness,
                                     const double          damping,
                                     const double reference_displacement,
                                     const double reference_velocity,
                                     const PointInterpolation interpolation,
                                     const double             position_weight)
  {
    impl->finish_step();
    impl->add_point_spring(polyline,
                           segment,
                           t,
                           direction,
                           stiffness,
                           damping,
                           reference_displacement,
                           reference_velocity,
                           interpolation,
                           position_weight);
  }



  template <int dim>
  void
  ElasticBody<dim>::clear_point_springs()
  {
    impl->finish_step();
    impl->springs.clear();
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_point_springs() const
  {
    impl->finish_step();
    return impl->springs.size();
  }



  template <int dim>
  void
  ElasticBody<dim>::point_spring_resultant(const Point<dim> &center,
                                           Tensor<1, dim>   &force,
                                           double           &moment) const
  {
    impl->finish_step();
    impl->load_resultant(impl->spring_load, center, force, moment);
  }



  template <int dim>
  const std::vector<double> &
  ElasticBody<dim>::point_spring_forces() const
  {
    return impl->spring_force;
  }



  // @sect4{Time stepping (newmark.cc)}

  template <int dim>
  void
  ElasticBody<dim>::set_initial_condition(
    const std::function<Tensor<1, dim>(const Point<dim> &)> &u0,
    const std::function<Tensor<1, dim>(const Point<dim> &)> &v0)
  {
    impl->finish_step();
    impl->set_initial_condition(u0, v0);
  }



  template <int dim>
  void
  ElasticBody<dim>::advance(const double dt)
  {
    impl->finish_step();
    impl->advance(dt);
  }



  template <int dim>
  void
  ElasticBody<dim>::finish_step() const
  {
    impl->finish_step();
  }



  // @sect4{Results (body_results.cc, body_output.cc)}

  template <int dim>
  double
  ElasticBody<dim>::kinetic_energy() const
  {
    impl->finish_step();
    return impl->kinetic_energy();
  }



  template <int dim>
  double
  ElasticBody<dim>::strain_energy() const
  {
    impl->finish_step();
    return impl->strain_energy();
  }



  template <int dim>
  double
  ElasticBody<dim>::external_work() const
  {
    impl->finish_step();
    return impl->external_work;
  }



  template <int dim>
  double
  ElasticBody<dim>::point_load_work() const
  {
    impl->finish_step();
    return impl->point_load_work;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::add_boundary_mean(const types::boundary_id boundary_id,
                                      const unsigned int       component)
  {
    impl->finish_step();
    return impl->add_boundary_mean(boundary_id, component);
  }



  template <int dim>
  double
  ElasticBody<dim>::boundary_mean_displacement(const unsigned int mean) const
  {
    impl->finish_step();
    return impl->boundary_mean_displacement(mean);
  }



  template <int dim>
  double
  ElasticBody<dim>::boundary_mean_velocity(const unsigned int mean) const
  {
    impl->finish_step();
    return impl->boundary_mean_velocity(mean);
  }



  template <int dim>
  Tensor<1, dim>
  ElasticBody<dim>::displacement_at(const Point<dim> &point) const
  {
    impl->finish_step();
    return impl->displacement_at(point);
  }



  template <int dim>
  std::vector<typename ElasticBody<dim>::CellOutline>
  ElasticBody<dim>::deformed_cell_outlines(
    const unsigned int points_per_edge) const
  {
    impl->finish_step();
    return impl->deformed_cell_outlines(points_per_edge);
  }



  template <int dim>
  SymmetricTensor<2, dim>
  ElasticBody<dim>::stress_at(const Point<dim> &point) const
  {
    impl->finish_step();
    return impl->stress_at(point);
  }



  template <int dim>
  double
  ElasticBody<dim>::estimate_critical_time_step(
    const unsigned int n_iterations) const
  {
    impl->finish_step();
    return impl->estimate_critical_time_step(n_iterations);
  }



  template <int dim>
  void
  ElasticBody<dim>::write_output(const std::string &directory,
                                 const std::string &basename,
                                 const unsigned int step,
                                 const double       time)
  {
    impl->finish_step();
    impl->write_output(directory, basename, step, time);
  }



  // @sect4{Checkpoints (body_state.cc)}

  template <int dim>
  BodyState
  ElasticBody<dim>::get_state() const
  {
    impl->finish_step();
    return impl->get_state();
  }



  template <int dim>
  void
  ElasticBody<dim>::set_state(const BodyState &state)
  {
    impl->finish_step();
    impl->set_state(state);
  }



  // The public class and the members defined here (the constructor and
  // material() of the Impl) for dim = 2; the other sources instantiate
  // their own.
  template class ElasticBody<2>;
} // namespace fem
