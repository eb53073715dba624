#ifndef fem_compact_rows_h
#define fem_compact_rows_h

// Private to fem/source (not installed): a matrix's rows without its
// stored zeros, for the product with M in every Newmark step (doc/design.md
// §2.7).

#include <Epetra_CrsMatrix.h>

#include <vector>

namespace fem
{
  /// True if @p matrix lives on one rank, filled, with its columns
  /// numbered as its rows: its local indices then address the vectors'
  /// entries directly.
  bool
  has_local_columns(const Epetra_CrsMatrix &matrix);

  /// Row @p row of A x with all of the row's stored entries, summed one
  /// after the other in their stored order, as Epetra's product does (the
  /// same bits as that row of it); needs has_local_columns().
  double
  row_product(const Epetra_CrsMatrix &matrix, int row, const double *x);

  /**
   * The locally stored rows of an Epetra matrix on one rank, each in its
   * stored column order, with the entries that are exactly zero left out:
   * M shares K's sparsity, and the couplings of one displacement component
   * with the other are zeros there, half of the entries. y = A x sums each
   * row's products one after the other in that order, as Epetra's own
   * product does, so the result is the same bit for bit (a product with an
   * exact zero adds nothing).
   */
  class CompactRows
  {
  public:
    /// False (and empty) unless @p matrix lives on one rank with its
    /// columns numbered as its rows, the case where local indices address
    /// the vectors directly.
    bool
    reinit(const Epetra_CrsMatrix &matrix);

    bool
    empty() const
    {
      return row_start.empty();
    }

    /// y = A x, both of the matrix's local size.
    void
    vmult(double *y, const double *x) const;

    std::size_t
    n_entries() const
    {
      return value.size();
    }

  private:
    std::vector<unsigned int> row_start;
    std::vector<unsigned int> column;
    std::vector<double>       value;
  };
} // namespace fem

#endif
