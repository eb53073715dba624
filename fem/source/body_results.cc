// fem::ElasticBody: what is read off the state: energies, boundary means,
// the displacement and stress at a point, the deformed cell outlines and the
// critical time step of an explicit scheme (doc/design.md §2.7).

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/vector.h>

#include "elastic_body_impl.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace fem
{
  // @sect4{The ghosted state and the value at a point}

  template <int dim>
  void
  ElasticBody<dim>::Impl::update_ghosts() const
  {
    if (ghosts_valid)
      return;
    if (condensed_local.empty())
      {
        ghosted_displacement = displacement;
        ghosted_velocity     = velocity;
      }
    else
      {
        // The continuum's field: u_c = T u_b (condensation.cc).
        LA::MPI::Vector full(displacement);
        expand_condensed(full);
        ghosted_displacement = full;
        full                 = velocity;
        expand_condensed(full);
        ghosted_velocity = full;
      }
    ghosts_valid = true;
  }



  // Find the cell around a point (the same on every rank: the mesh is
  // shared), let its owner evaluate, and sum over the ranks.
  template <int dim>
  template <typename Evaluator>
  auto
  ElasticBody<dim>::Impl::evaluate_at(const Point<dim> &point,
                                      const Evaluator  &evaluator) const
  {
    update_ghosts();
    const auto found =
      GridTools::find_active_cell_around_point(mapping, dof_handler, point);
    AssertThrow(found.first.state() == IteratorState::valid,
                ExcMessage("the point is not inside the body"));
    using Result = decltype(evaluator(
      std::declval<const FEValues<dim> &>(),
      std::declval<const typename DoFHandler<dim>::active_cell_iterator &>()));
    Result result;
    if (found.first->is_locally_owned())
      {
        const Quadrature<dim> q(
          GeometryInfo<dim>::project_to_unit_cell(found.second));
        FEValues<dim> fe_values(mapping,
                                fe,
                                q,
                                update_values | update_gradients);
        fe_values.reinit(found.first);
        result = evaluator(fe_values, found.first);
      }
    return Utilities::MPI::sum(result, mpi_communicator);
  }



  // @sect4{Results}

  template <int dim>
  double
  ElasticBody<dim>::Impl::kinetic_energy() const
  {
    return 0.5 * mass_matrix.matrix_norm_square(velocity);
  }



  template <int dim>
  double
  ElasticBody<dim>::Impl::strain_energy() const
  {
    return 0.5 * stiffness_matrix.matrix_norm_square(displacement);
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::Impl::add_boundary_mean(
    const types::boundary_id boundary_id,
    const unsigned int       component)
  {
    AssertThrow(component < dim, ExcMessage("component must be < dim"));
    const auto it = boundary_loads.find({boundary_id, component});
    AssertThrow(it != boundary_loads.end(),
                ExcMessage("no boundary with id " +
                           std::to_string(boundary_id)));
    // ∫ φ_i,c ds summed over i is the length of the boundary (Σ φ = 1).
    const double length = Utilities::MPI::sum(
      std::accumulate(it->second.first.begin(), it->second.first.end(), 0.),
      mpi_communicator);
    boundary_means.push_back({boundary_id, component, length});
    return boundary_means.size() - 1;
  }



  template <int dim>
  double
  ElasticBody<dim>::Impl::boundary_mean_displacement(
    const unsigned int mean) const
  {
    const auto &m = boundary_means.at(mean);
    return (boundary_loads.at({m.boundary_id, m.component}).first *
            displacement) /
           m.length;
  }



  template <int dim>
  double
  ElasticBody<dim>::Impl::boundary_mean_velocity(const unsigned int mean) const
  {
    const auto &m = boundary_means.at(mean);
    return (boundary_loads.at({m.boundary_id, m.component}).first * velocity) /
           m.length;
  }



  template <int dim>
  Tensor<1, dim>
  ElasticBody<dim>::Impl::displacement_at(const Point<dim> &point) const
  {
    return evaluate_at(
      point,
      [this](const FEValues<dim> &fe_values,
             const typename DoFHandler<dim>::active_cell_iterator &) {
        std::vector<Vector<double>> values(1, Vector<double>(dim));
        fe_values.get_function_values(ghosted_displacement, values);
        Tensor<1, dim> u;
        for (unsigned int c = 0; c < dim; ++c)
          u[c] = values[0](c);
        return u;
      });
  }



  template <int dim>
  SymmetricTensor<2, dim>
  ElasticBody<dim>::Impl::stress_at(const Point<dim> &point) const
  {
    return evaluate_at(
      point,
      [this](const FEValues<dim>                                  &fe_values,
             const typename DoFHandler<dim>::active_cell_iterator &cell) {
        std::vector<SymmetricTensor<2, dim>> eps(1);
        fe_values[FEValuesExtractors::Vector(0)]
          .get_function_symmetric_gradients(ghosted_displacement, eps);
        return stress(material(cell), eps[0]);
      });
  }



  template <int dim>
  std::vector<typename ElasticBody<dim>::CellOutline>
  ElasticBody<dim>::Impl::deformed_cell_outlines(
    const unsigned int points_per_edge) const
  {
    AssertThrow(dim == 2, ExcMessage("cell outlines are 2D"));
    AssertThrow(points_per_edge >= 1, ExcMessage("need points_per_edge >= 1"));
    update_ghosts();
    // The unit square's edges counter-clockwise from (0, 0).
    const std::array<Point<dim>, 4> corner = {
      {Point<dim>(0, 0), Point<dim>(1, 0), Point<dim>(1, 1), Point<dim>(0, 1)}};
    std::vector<Point<dim>> unit_points;
    for (unsigned int e = 0; e < 4; ++e)
      for (unsigned int k = 0; k < points_per_edge; ++k)
        {
          const double s = static_cast<double>(k) / points_per_edge;
          unit_points.push_back(corner[e] +
                                s * (corner[(e + 1) % 4] - corner[e]));
        }
    FEValues<dim>               fe_values(mapping,
                            fe,
                            Quadrature<dim>(unit_points),
                            update_values | update_quadrature_points);
    std::vector<Vector<double>> u(unit_points.size(), Vector<double>(dim));
    std::vector<CellOutline>    outlines;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted_displacement, u);
          CellOutline outline{cell->material_id(), {}};
          for (unsigned int q = 0; q < unit_points.size(); ++q)
            {
              Point<dim> x = fe_values.quadrature_point(q);
              for (unsigned int c = 0; c < dim; ++c)
                x[c] += u[q](c);
              outline.points.push_back(x);
            }
          outlines.push_back(std::move(outline));
        }
    return outlines;
  }



  // Power iteration x ← M⁻¹ K x on the free DOFs; the Rayleigh quotient
  // xᵀKx / xᵀMx is a lower bound of ω_max² that converges to it.
  template <int dim>
  double
  ElasticBody<dim>::Impl::estimate_critical_time_step(
    const unsigned int n_iterations) const
  {
    const Impl     &d = *this;
    LA::MPI::Vector x(d.displacement), y(d.displacement);
    double         *xv = x.begin();
    for (unsigned int k = 0; k < d.n_owned; ++k)
      {
        // A deterministic, rank-independent start vector: the fractional
        // part of c times the golden ratio (no libm: the same bits on every
        // machine).
        const double c =
          0.6180339887498949 * static_cast<double>(d.canonical_of_owned[k]);
        xv[k] = 1. + 0.5 * (c - std::floor(c));
      }
    MassSolver mass(d);
    double     omega2 = 0.;
    for (unsigned int it = 0; it < n_iterations; ++it)
      {
        double *xp = x.begin();
        for (const unsigned int k : d.constrained_local)
          xp[k] = 0.;
        x /= x.l2_norm();
        omega2 = std::max(omega2,
                          d.stiffness_matrix.matrix_norm_square(x) /
                            d.mass_matrix.matrix_norm_square(x));
        d.stiffness_matrix.vmult(y, x);
        double *yp = y.begin();
        for (const unsigned int k : d.constrained_local)
          yp[k] = 0.;
        mass.solve(x, y);
      }
    return 2. / std::sqrt(omega2);
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template void
  ElasticBody<2>::Impl::update_ghosts() const;

  template double
  ElasticBody<2>::Impl::kinetic_energy() const;

  template double
  ElasticBody<2>::Impl::strain_energy() const;

  template unsigned int
  ElasticBody<2>::Impl::add_boundary_mean(const types::boundary_id,
                                          const unsigned int);

  template double
  ElasticBody<2>::Impl::boundary_mean_displacement(const unsigned int) const;

  template double
  ElasticBody<2>::Impl::boundary_mean_velocity(const unsigned int) const;

  template Tensor<1, 2>
  ElasticBody<2>::Impl::displacement_at(const Point<2> &) const;

  template SymmetricTensor<2, 2>
  ElasticBody<2>::Impl::stress_at(const Point<2> &) const;

  template std::vector<ElasticBody<2>::CellOutline>
  ElasticBody<2>::Impl::deformed_cell_outlines(const unsigned int) const;

  template double
  ElasticBody<2>::Impl::estimate_critical_time_step(const unsigned int) const;
} // namespace fem
