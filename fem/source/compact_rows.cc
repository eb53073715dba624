// A matrix's rows without its stored zeros (compact_rows.h).

#include "compact_rows.h"

#include <Epetra_Comm.h>
#include <Epetra_Map.h>

namespace fem
{
  bool
  has_local_columns(const Epetra_CrsMatrix &matrix)
  {
    return matrix.Comm().NumProc() == 1 && matrix.Filled() &&
           matrix.ColMap().SameAs(matrix.RowMap());
  }



  double
  row_product(const Epetra_CrsMatrix &matrix, const int row, const double *x)
  {
    int     n       = 0;
    double *entries = nullptr;
    int    *columns = nullptr;
    matrix.ExtractMyRowView(row, n, entries, columns);
    double sum = 0.;
    for (int k = 0; k < n; ++k)
      sum += entries[k] * x[columns[k]];
    return sum;
  }



  bool
  CompactRows::reinit(const Epetra_CrsMatrix &matrix)
  {
    row_start.clear();
    column.clear();
    value.clear();
    if (!has_local_columns(matrix))
      return false;
    const int n_rows = matrix.NumMyRows();
    row_start.reserve(n_rows + 1);
    column.reserve(matrix.NumMyNonzeros());
    value.reserve(matrix.NumMyNonzeros());
    row_start.push_back(0);
    for (int i = 0; i < n_rows; ++i)
      {
        int     n       = 0;
        double *entries = nullptr;
        int    *columns = nullptr;
        matrix.ExtractMyRowView(i, n, entries, columns);
        for (int k = 0; k < n; ++k)
          if (entries[k] != 0.)
            {
              column.push_back(columns[k]);
              value.push_back(entries[k]);
            }
        row_start.push_back(value.size());
      }
    return true;
  }



  void
  CompactRows::vmult(double *y, const double *x) const
  {
    const unsigned int n_rows = row_start.size() - 1;
    for (unsigned int i = 0; i < n_rows; ++i)
      {
        double sum = 0.;
        for (unsigned int k = row_start[i]; k < row_start[i + 1]; ++k)
          sum += value[k] * x[column[k]];
        y[i] = sum;
      }
  }
} // namespace fem
