// fem::ElasticBody: DOFs and sparsity, the mass and stiffness matrices, the
// unit boundary loads and the load vector of a step, and the rank-independent
// order of the DOFs (doc/design.md §2.7).

#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include "elastic_body_impl.h"

#include <string>
#include <vector>

namespace fem
{
  // @sect4{Setup: DOFs, sparsity, vectors}

  template <int dim>
  void
  ElasticBody<dim>::Impl::setup_system()
  {
    dof_handler.distribute_dofs(fe);
    locally_owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant_dofs);
    n_owned = locally_owned_dofs.n_elements();
    AssertThrow(locally_owned_dofs.is_contiguous(),
                ExcMessage("expected contiguous locally owned DOFs"));

    TrilinosWrappers::SparsityPattern sparsity(locally_owned_dofs,
                                               locally_owned_dofs,
                                               locally_relevant_dofs,
                                               mpi_communicator);
    DoFTools::make_sparsity_pattern(dof_handler,
                                    sparsity,
                                    AffineConstraints<double>(),
                                    false,
                                    Utilities::MPI::this_mpi_process(
                                      mpi_communicator));
    sparsity.compress();
    mass_matrix.reinit(sparsity);
    stiffness_matrix.reinit(sparsity);
    effective_matrix.reinit(sparsity);

    for (LA::MPI::Vector *v : {&displacement,
                               &velocity,
                               &acceleration,
                               &load,
                               &next_load,
                               &rhs,
                               &increment,
                               &scratch,
                               &shifted_displacement,
                               &mass_terms,
                               &dirichlet_offset,
                               &residual})
      v->reinit(locally_owned_dofs, mpi_communicator);
    ghosted_displacement.reinit(locally_owned_dofs,
                                locally_relevant_dofs,
                                mpi_communicator);
    ghosted_velocity.reinit(locally_owned_dofs,
                            locally_relevant_dofs,
                            mpi_communicator);
    point_load.assign(n_owned, 0.);
    spring_load.assign(n_owned, 0.);
    previous_point_load.assign(n_owned, 0.);
    correction.reinit(locally_owned_dofs, mpi_communicator);

    // Support point and component of every locally owned DOF.
    owned_support_points.resize(n_owned);
    owned_components.resize(n_owned);
    const Quadrature<dim> support_quadrature(fe.get_unit_support_points());
    FEValues<dim>         fe_values(mapping,
                            fe,
                            support_quadrature,
                            update_quadrature_points);
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (locally_owned_dofs.is_element(dofs[i]))
              {
                const unsigned int k =
                  locally_owned_dofs.index_within_set(dofs[i]);
                owned_support_points[k] = fe_values.quadrature_point(i);
                owned_components[k]     = fe.system_to_component_index(i).first;
              }
        }
  }



  // @sect4{Mass and stiffness matrices}

  // K_ij = ∫ λ div φ_i div φ_j + 2μ ε(φ_i) : ε(φ_j),  M_ij = ∫ ρ φ_i · φ_j
  // (plane strain, doc/design.md §2.7). Both are assembled once.
  template <int dim>
  void
  ElasticBody<dim>::Impl::assemble_system()
  {
    FEValues<dim>      fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_gradients |
                              update_JxW_values);
    const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
    FullMatrix<double> cell_mass(dofs_per_cell, dofs_per_cell);
    FullMatrix<double> cell_stiffness(dofs_per_cell, dofs_per_cell);
    std::vector<types::global_dof_index> dofs(dofs_per_cell);
    std::vector<SymmetricTensor<2, dim>> eps(dofs_per_cell);
    std::vector<double>                  div(dofs_per_cell);
    const FEValuesExtractors::Vector     u(0);
    AffineConstraints<double>            no_constraints;
    no_constraints.close();

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_mass                     = 0.;
          cell_stiffness                = 0.;
          const ElasticMaterial &m      = material(cell);
          const double           lambda = m.lame_lambda();
          const double           mu     = m.shear_modulus();
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              const double JxW = fe_values.JxW(q);
              for (unsigned int i = 0; i < dofs_per_cell; ++i)
                {
                  eps[i] = fe_values[u].symmetric_gradient(i, q);
                  div[i] = trace(eps[i]);
                }
              for (unsigned int i = 0; i < dofs_per_cell; ++i)
                {
                  const unsigned int ci = fe.system_to_component_index(i).first;
                  for (unsigned int j = 0; j < dofs_per_cell; ++j)
                    {
                      cell_stiffness(i, j) += (lambda * div[i] * div[j] +
                                               2. * mu * (eps[i] * eps[j])) *
                                              JxW;
                      if (fe.system_to_component_index(j).first == ci)
                        cell_mass(i, j) += m.density *
                                           fe_values.shape_value(i, q) *
                                           fe_values.shape_value(j, q) * JxW;
                    }
                }
            }
          cell->get_dof_indices(dofs);
          no_constraints.distribute_local_to_global(cell_mass,
                                                    dofs,
                                                    mass_matrix);
          no_constraints.distribute_local_to_global(cell_stiffness,
                                                    dofs,
                                                    stiffness_matrix);
        }
    mass_matrix.compress(VectorOperation::add);
    stiffness_matrix.compress(VectorOperation::add);
  }



  // @sect4{Unit boundary loads}

  // For every boundary id: f_i = ∫ −n·φ_i ds (unit pressure on the reference
  // normal) and f_i = ∫ φ_i,c ds (unit traction in direction c). Loads are
  // then combinations of these vectors: no assembly during the steps.
  template <int dim>
  void
  ElasticBody<dim>::Impl::assemble_boundary_loads()
  {
    FEFaceValues<dim>                    fe_face_values(mapping,
                                     fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors |
                                       update_JxW_values);
    const unsigned int                   dofs_per_cell = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> dofs(dofs_per_cell);

    for (const types::boundary_id b : triangulation.get_boundary_ids())
      for (unsigned int kind = 0; kind <= dim; ++kind)
        boundary_loads[{b, kind}].first.reinit(locally_owned_dofs,
                                               mpi_communicator);

    std::vector<Vector<double>> cell_load(dim + 1,
                                          Vector<double>(dofs_per_cell));
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              fe_face_values.reinit(cell, f);
              for (auto &v : cell_load)
                v = 0.;
              for (const unsigned int q :
                   fe_face_values.quadrature_point_indices())
                for (unsigned int i = 0; i < dofs_per_cell; ++i)
                  {
                    const unsigned int c =
                      fe.system_to_component_index(i).first;
                    const double phi_JxW =
                      fe_face_values.shape_value(i, q) * fe_face_values.JxW(q);
                    cell_load[c](i) += phi_JxW;
                    cell_load[dim](i) -=
                      fe_face_values.normal_vector(q)[c] * phi_JxW;
                  }
              cell->get_dof_indices(dofs);
              for (unsigned int kind = 0; kind <= dim; ++kind)
                boundary_loads[{cell->face(f)->boundary_id(), kind}].first.add(
                  dofs, cell_load[kind]);
            }
    for (auto &entry : boundary_loads)
      entry.second.first.compress(VectorOperation::add);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::set_pressure(const types::boundary_id boundary_id,
                                       const double             pressure)
  {
    const auto it = boundary_loads.find({boundary_id, dim});
    AssertThrow(it != boundary_loads.end(),
                ExcMessage("no boundary with id " +
                           std::to_string(boundary_id)));
    it->second.second = pressure;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::set_traction(const types::boundary_id boundary_id,
                                       const Tensor<1, dim>    &traction)
  {
    for (unsigned int c = 0; c < dim; ++c)
      {
        const auto it = boundary_loads.find({boundary_id, c});
        AssertThrow(it != boundary_loads.end(),
                    ExcMessage("no boundary with id " +
                               std::to_string(boundary_id)));
        it->second.second = traction[c];
      }
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::assemble_load(LA::MPI::Vector &f) const
  {
    f = 0.;
    for (const auto &entry : boundary_loads)
      if (entry.second.second != 0.)
        f.add(entry.second.second, entry.second.first);
    double *values = f.begin();
    for (unsigned int k = 0; k < n_owned; ++k)
      values[k] += point_load[k];
  }



  // @sect4{A rank-independent order of the DOFs}

  // The order in which a serial enumeration cell by cell meets the DOFs; the
  // cells and their local DOFs come in the same order on every partition.
  template <int dim>
  void
  ElasticBody<dim>::Impl::make_canonical_order()
  {
    std::vector<types::global_dof_index> canonical(dof_handler.n_dofs(),
                                                   numbers::invalid_dof_index);
    types::global_dof_index              next = 0;
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        cell->get_dof_indices(dofs);
        for (const types::global_dof_index i : dofs)
          if (canonical[i] == numbers::invalid_dof_index)
            canonical[i] = next++;
      }
    AssertThrow(next == dof_handler.n_dofs(), ExcInternalError());
    canonical_of_owned.resize(n_owned);
    for (unsigned int k = 0; k < n_owned; ++k)
      canonical_of_owned[k] = canonical[locally_owned_dofs.nth_index_in_set(k)];
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template void
  ElasticBody<2>::Impl::setup_system();

  template void
  ElasticBody<2>::Impl::assemble_system();

  template void
  ElasticBody<2>::Impl::assemble_boundary_loads();

  template void
  ElasticBody<2>::Impl::set_pressure(const types::boundary_id, const double);

  template void
  ElasticBody<2>::Impl::set_traction(const types::boundary_id,
                                     const Tensor<1, 2> &);

  template void
  ElasticBody<2>::Impl::assemble_load(LA::MPI::Vector &) const;

  template void
  ElasticBody<2>::Impl::make_canonical_order();
} // namespace fem
