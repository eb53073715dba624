#ifndef fem_direct_solver_h
#define fem_direct_solver_h

// Private to fem/source (not installed): the direct solver of
// fem::ElasticBody's effective matrix (doc/design.md §2.7).

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>

#include <memory>

namespace fem
{
  /**
   * A x = b by Amesos_Klu, given Aᵀ: Amesos factorises a row-major
   * matrix as KLU's column-major one, that is its transpose, and would
   * solve with KLU's transposed substitutions (a dot product per row,
   * one dependent addition after another); solving with the transpose of
   * Aᵀ runs the plain ones (38 against 46 µs a solve on the coupled
   * case's frame, measured with bench_fem_frame).
   */
  class TransposedDirectSolver
  {
  public:
    /// Factorises; @p transposed must outlive the solver (Amesos keeps a
    /// pointer to it).
    void
    initialize(const dealii::TrilinosWrappers::SparseMatrix &transposed);

    void
    solve(dealii::TrilinosWrappers::MPI::Vector       &x,
          const dealii::TrilinosWrappers::MPI::Vector &b);

  private:
    Epetra_LinearProblem               problem;
    std::unique_ptr<Amesos_BaseSolver> solver;
  };
} // namespace fem

#endif
