// fem::ElasticBody: the static (Guyan) condensation of the interiors of
// chosen materials onto their faces (ElasticBodyParameters::
// condensed_materials; doc/design.md §2.7, "Condensed platens").
//
// The condensed DOFs c follow the retained DOFs b next to them by the static
// response u_c = T u_b, T = −K_cc⁻¹ K_cb (K_cb: the columns of b coupled to
// c). With P the map from the retained DOFs to all of them (P = I on the
// retained, T on the condensed rows) the body is the Ritz reduction of the
// continuum onto the range of P: K̃ = PᵀKP, M̃ = PᵀMP, f̃ = Pᵀf. Only the
// b × b block of each group of connected condensed DOFs changes,
//   X̃_bb = X_bb + X_bc T + Tᵀ X_cb + Tᵀ X_cc T      (X = K or M),
// and the condensed rows and columns are left empty but for a zero
// diagonal: the Newmark step treats them as prescribed (at zero) and keeps
// the condensed entries of the state at zero; update_ghosts() writes T u_b
// there for the fields, the output and the outlines.

#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "elastic_body_impl.h"
#include <Epetra_CrsMatrix.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace fem
{
  // @sect4{Which DOFs are condensed}

  // The DOFs of the cells of a condensed material, less those on a retained
  // boundary face or on a face shared with a cell of another material.
  template <int dim>
  std::vector<char>
  ElasticBody<dim>::Impl::find_condensed_dofs() const
  {
    const auto condensed_material = [this](const types::material_id id) {
      return parameters.condensed_materials.count(id) > 0;
    };
    std::vector<char> candidate(dof_handler.n_dofs(), 0),
      retained(dof_handler.n_dofs(), 0);
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (condensed_material(cell->material_id()))
        {
          cell->get_dof_indices(dofs);
          for (const types::global_dof_index i : dofs)
            candidate[i] = 1;
          for (const unsigned int f : cell->face_indices())
            {
              const bool keep =
                cell->face(f)->at_boundary() ?
                  parameters.retained_boundaries.count(
                    cell->face(f)->boundary_id()) > 0 :
                  !condensed_material(cell->neighbor(f)->material_id());
              if (keep)
                {
                  cell->face(f)->get_dof_indices(face_dofs);
                  for (const types::global_dof_index i : face_dofs)
                    retained[i] = 1;
                }
            }
        }
    for (std::size_t i = 0; i < candidate.size(); ++i)
      candidate[i] = candidate[i] && !retained[i];
    return candidate;
  }



  // @sect4{The condensation}

  template <int dim>
  void
  ElasticBody<dim>::Impl::condense()
  {
    if (parameters.condensed_materials.empty())
      return;
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi_communicator) == 1,
                ExcMessage("fem::ElasticBody: the static condensation "
                           "(condensed_materials) runs on one MPI rank"));
    // One rank: the local index of a DOF is its global index.
    const unsigned int n = dof_handler.n_dofs();
    is_condensed         = find_condensed_dofs();
    condensed_local.clear();
    for (unsigned int k = 0; k < n; ++k)
      if (is_condensed[k])
        condensed_local.push_back(k);
    if (condensed_local.empty())
      return;

    // The matrices' rows, read once: columns and values of K and M (the
    // same sparsity).
    std::vector<std::vector<unsigned int>> columns(n);
    std::vector<std::vector<double>>       k_values(n), m_values(n);
    {
      const Epetra_CrsMatrix &k = stiffness_matrix.trilinos_matrix();
      const Epetra_CrsMatrix &m = mass_matrix.trilinos_matrix();
      for (unsigned int row = 0; row < n; ++row)
        {
          int       n_k, n_m;
          double   *k_row, *m_row;
          int      *k_columns, *m_columns;
          const int local = k.LRID(static_cast<int>(row));
          AssertThrow(local >= 0 &&
                        k.ExtractMyRowView(local, n_k, k_row, k_columns) == 0 &&
                        m.ExtractMyRowView(m.LRID(static_cast<int>(row)),
                                           n_m,
                                           m_row,
                                           m_columns) == 0 &&
                        n_k == n_m,
                      ExcInternalError());
          for (int e = 0; e < n_k; ++e)
            {
              const int column = k.ColMap().GID(k_columns[e]);
              AssertThrow(m.ColMap().GID(m_columns[e]) == column,
                          ExcInternalError());
              columns[row].push_back(column);
              k_values[row].push_back(k_row[e]);
              m_values[row].push_back(m_row[e]);
            }
        }
    }

    // Groups of condensed DOFs connected through K (one per platen), in
    // the order of their smallest DOF.
    std::vector<int> group(n, -1);
    condensed_blocks.clear();
    for (const unsigned int seed : condensed_local)
      if (group[seed] < 0)
        {
          CondensedBlock            block;
          std::vector<unsigned int> stack{seed};
          group[seed] = static_cast<int>(condensed_blocks.size());
          while (!stack.empty())
            {
              const unsigned int i = stack.back();
              stack.pop_back();
              block.interior.push_back(i);
              for (const unsigned int j : columns[i])
                if (is_condensed[j] && group[j] < 0)
                  {
                    group[j] = group[seed];
                    stack.push_back(j);
                  }
                else if (!is_condensed[j])
                  block.boundary.push_back(j);
            }
          std::sort(block.interior.begin(), block.interior.end());
          std::sort(block.boundary.begin(), block.boundary.end());
          block.boundary.erase(std::unique(block.boundary.begin(),
                                           block.boundary.end()),
                               block.boundary.end());
          condensed_blocks.push_back(std::move(block));
        }

    // The new matrices' rows (column → K, M): the retained rows and columns
    // as they were, a zero diagonal in every condensed row; each group's
    // b × b block, full, gets its change below.
    std::vector<std::map<unsigned int, std::pair<double, double>>> rows(n);
    for (unsigned int row = 0; row < n; ++row)
      if (is_condensed[row])
        rows[row][row] = {0., 0.};
      else
        for (unsigned int e = 0; e < columns[row].size(); ++e)
          if (!is_condensed[columns[row][e]])
            rows[row][columns[row][e]] = {k_values[row][e], m_values[row][e]};

    // Per group: T = −K_cc⁻¹ K_cb and the changes of the b × b blocks.
    std::vector<int> position(n, -1);
    for (CondensedBlock &block : condensed_blocks)
      {
        const unsigned int n_c = block.interior.size(),
                           n_b = block.boundary.size();
        for (unsigned int a = 0; a < n_c; ++a)
          position[block.interior[a]] = a;
        for (unsigned int a = 0; a < n_b; ++a)
          position[block.boundary[a]] = a;
        std::vector<Eigen::Triplet<double>> k_cc, m_cc;
        Eigen::MatrixXd k_cb = Eigen::MatrixXd::Zero(n_c, n_b),
                        m_cb = Eigen::MatrixXd::Zero(n_c, n_b);
        for (unsigned int a = 0; a < n_c; ++a)
          {
            const unsigned int i = block.interior[a];
            for (unsigned int e = 0; e < columns[i].size(); ++e)
              {
                const unsigned int j = columns[i][e];
                if (is_condensed[j])
                  {
                    k_cc.emplace_back(a, position[j], k_values[i][e]);
                    m_cc.emplace_back(a, position[j], m_values[i][e]);
                  }
                else
                  {
                    k_cb(a, position[j]) = k_values[i][e];
                    m_cb(a, position[j]) = m_values[i][e];
                  }
              }
          }
        Eigen::SparseMatrix<double> kcc(n_c, n_c), mcc(n_c, n_c);
        kcc.setFromTriplets(k_cc.begin(), k_cc.end());
        mcc.setFromTriplets(m_cc.begin(), m_cc.end());
        const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> k_cc_factor(
          kcc);
        AssertThrow(k_cc_factor.info() == Eigen::Success,
                    ExcMessage("fem::ElasticBody: the stiffness of a "
                               "condensed interior is singular (retain a "
                               "face of it)"));
        block.map = -k_cc_factor.solve(k_cb);

        // M: M_bc T + Tᵀ M_cb + Tᵀ M_cc T. K: K_cc T = −K_cb makes the
        // last two cancel, K_bc T, taken as ½ (K_bc T + Tᵀ K_cb). Both made
        // exactly symmetric.
        const Eigen::MatrixXd k_cross  = k_cb.transpose() * block.map;
        const Eigen::MatrixXd k_change = 0.5 * (k_cross + k_cross.transpose());
        const Eigen::MatrixXd m_cross  = m_cb.transpose() * block.map;
        Eigen::MatrixXd m_inner = block.map.transpose() * (mcc * block.map);
        m_inner                 = 0.5 * (m_inner + m_inner.transpose()).eval();
        const Eigen::MatrixXd m_change =
          m_cross + m_cross.transpose() + m_inner;
        for (unsigned int x = 0; x < n_b; ++x)
          for (unsigned int y = 0; y < n_b; ++y)
            {
              auto &entry = rows[block.boundary[x]][block.boundary[y]];
              entry.first += k_change(x, y);
              entry.second += m_change(x, y);
            }
        for (const unsigned int i : block.interior)
          position[i] = -1;
        for (const unsigned int i : block.boundary)
          position[i] = -1;
      }

    TrilinosWrappers::SparsityPattern sparsity(locally_owned_dofs,
                                               locally_owned_dofs,
                                               locally_relevant_dofs,
                                               mpi_communicator);
    for (unsigned int row = 0; row < n; ++row)
      for (const auto &entry : rows[row])
        sparsity.add(row, entry.first);
    sparsity.compress();
    stiffness_matrix.reinit(sparsity);
    mass_matrix.reinit(sparsity);
    effective_matrix.reinit(sparsity);
    std::vector<types::global_dof_index> row_columns;
    std::vector<double>                  row_k, row_m;
    for (unsigned int row = 0; row < n; ++row)
      {
        row_columns.clear();
        row_k.clear();
        row_m.clear();
        for (const auto &[column, values] : rows[row])
          {
            row_columns.push_back(column);
            row_k.push_back(values.first);
            row_m.push_back(values.second);
          }
        stiffness_matrix.set(row, row_columns, row_k);
        mass_matrix.set(row, row_columns, row_m);
      }
    stiffness_matrix.compress(VectorOperation::insert);
    mass_matrix.compress(VectorOperation::insert);

    // f̃ = Pᵀ f for the unit boundary loads.
    for (auto &entry : boundary_loads)
      project_onto_retained(entry.second.first);
    needs_factorization = true;
  }



  // @sect4{Moving vectors between the continuum and the retained DOFs}

  // f_b += Tᵀ f_c, f_c = 0: a load of the continuum as the reduced body's.
  template <int dim>
  void
  ElasticBody<dim>::Impl::project_onto_retained(LA::MPI::Vector &f) const
  {
    double *values = f.begin();
    for (const CondensedBlock &block : condensed_blocks)
      for (unsigned int x = 0; x < block.boundary.size(); ++x)
        {
          double sum = values[block.boundary[x]];
          for (unsigned int a = 0; a < block.interior.size(); ++a)
            sum += block.map(a, x) * values[block.interior[a]];
          values[block.boundary[x]] = sum;
        }
    zero_condensed(f);
  }



  // u_c = T u_b: the field of the continuum that the retained DOFs stand for.
  template <int dim>
  void
  ElasticBody<dim>::Impl::expand_condensed(LA::MPI::Vector &u) const
  {
    double *values = u.begin();
    for (const CondensedBlock &block : condensed_blocks)
      for (unsigned int a = 0; a < block.interior.size(); ++a)
        {
          double sum = 0.;
          for (unsigned int x = 0; x < block.boundary.size(); ++x)
            sum += block.map(a, x) * values[block.boundary[x]];
          values[block.interior[a]] = sum;
        }
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::zero_condensed(LA::MPI::Vector &u) const
  {
    double *values = u.begin();
    for (const unsigned int k : condensed_local)
      values[k] = 0.;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::check_not_condensed(
    const std::vector<unsigned int> &local_dofs,
    const std::string               &what) const
  {
    for (const unsigned int k : local_dofs)
      AssertThrow(is_condensed.empty() || !is_condensed[k],
                  ExcMessage("fem::ElasticBody: " + what +
                             " lies in a condensed interior "
                             "(ElasticBodyParameters::condensed_materials); "
                             "retain its boundary (retained_boundaries)"));
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template std::vector<char>
  ElasticBody<2>::Impl::find_condensed_dofs() const;

  template void
  ElasticBody<2>::Impl::condense();

  template void
  ElasticBody<2>::Impl::project_onto_retained(LA::MPI::Vector &) const;

  template void
  ElasticBody<2>::Impl::expand_condensed(LA::MPI::Vector &) const;

  template void
  ElasticBody<2>::Impl::zero_condensed(LA::MPI::Vector &) const;

  template void
  ElasticBody<2>::Impl::check_not_condensed(const std::vector<unsigned int> &,
                                            const std::string &) const;
} // namespace fem
