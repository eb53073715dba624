// Amesos_Klu for fem::ElasticBody (direct_solver.h).

#include "direct_solver.h"

#include <deal.II/base/exceptions.h>

#include <Amesos.h>

namespace fem
{
  using namespace dealii;

  void
  TransposedDirectSolver::initialize(
    const TrilinosWrappers::SparseMatrix &transposed)
  {
    // Amesos keeps the operator non-const; it only reads it.
    problem.SetOperator(
      const_cast<Epetra_CrsMatrix *>(&transposed.trilinos_matrix()));
    Amesos factory;
    solver.reset(factory.Create("Amesos_Klu", problem));
    AssertThrow(solver != nullptr, ExcMessage("Amesos_Klu is missing"));
    AssertThrow(solver->SetUseTranspose(true) == 0 &&
                  solver->SymbolicFactorization() == 0 &&
                  solver->NumericFactorization() == 0,
                ExcMessage("the factorisation of the effective matrix "
                           "failed (is it singular?)"));
  }



  void
  TransposedDirectSolver::solve(TrilinosWrappers::MPI::Vector       &x,
                                const TrilinosWrappers::MPI::Vector &b)
  {
    problem.SetLHS(&x.trilinos_vector());
    problem.SetRHS(const_cast<Epetra_MultiVector *>(
      static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
    AssertThrow(solver->Solve() == 0,
                ExcMessage("the direct solve of the effective matrix "
                           "failed"));
  }
} // namespace fem
