#ifndef io_history_table_h
#define io_history_table_h

#include <io/fields.h>

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

// Time histories by columns in HDF5 (`history.h5` beside `history.csv`), and
// a reader of any numeric dataset for tests and post-processing
// (doc/design.md §3 "Outputs").

namespace io
{
  /**
   * A time history by columns, for `<name>.h5` beside the CSV: numeric
   * columns (doubles) and text columns (e.g. `phase`), all of the same
   * length. Each column is a 1-D dataset at the root named after it (text
   * as UTF-8 strings); the root attributes `columns` and `text_columns`
   * list the names in order.
   */
  struct HistoryTable
  {
    std::vector<std::string>              names;
    std::vector<std::vector<double>>      columns;
    std::vector<std::string>              text_names;
    std::vector<std::vector<std::string>> text_columns;

    void
    add_column(const std::string &name, std::vector<double> values)
    {
      names.push_back(name);
      columns.push_back(std::move(values));
    }

    void
    add_text_column(const std::string &name, std::vector<std::string> values)
    {
      text_names.push_back(name);
      text_columns.push_back(std::move(values));
    }

    /// The column of that name; throws dem::Error if there is none.
    const std::vector<double> &
    column(const std::string &name) const;
  };

  /// The table of records by their field table (io/fields.h): a numeric
  /// column per number or integer field, in table order, and a text column
  /// `field_text(value)` per enum field.
  template <typename Record>
  HistoryTable
  table_of(const std::vector<Record> &rows)
  {
    std::vector<std::string> number_names, text_names;
    const Record             probe{};
    Record::for_each_field(
      probe, [&](const char *name, const auto &value, const char *) {
        using T = std::decay_t<decltype(value)>;
        (std::is_enum_v<T> ? text_names : number_names).push_back(name);
      });
    std::vector<std::vector<double>>      numbers(number_names.size());
    std::vector<std::vector<std::string>> texts(text_names.size());
    for (const Record &row : rows)
      {
        std::size_t n = 0, t = 0;
        Record::for_each_field(
          row, [&](const char *, const auto &value, const char *) {
            using T = std::decay_t<decltype(value)>;
            if constexpr (std::is_enum_v<T>)
              texts[t++].push_back(field_text(value));
            else
              numbers[n++].push_back(static_cast<double>(value));
          });
      }
    HistoryTable table;
    for (std::size_t k = 0; k < numbers.size(); ++k)
      table.add_column(number_names[k], std::move(numbers[k]));
    for (std::size_t k = 0; k < texts.size(); ++k)
      table.add_text_column(text_names[k], std::move(texts[k]));
    return table;
  }

  /// Writes the table (atomically); dem::Error for unequal column lengths,
  /// a bad or repeated name, or a failed write.
  void
  write_history_table(const std::string &path, const HistoryTable &table);

  HistoryTable
  read_history_table(const std::string &path);

  /// One dataset of any numeric type, converted to double (row-major).
  struct Hdf5Array
  {
    std::vector<std::size_t> dimensions;
    std::vector<double>      values;
  };

  /// Reads `dataset` (e.g. "/particles/theta") from an HDF5 file, for tests
  /// and post-processing; dem::Error if the file or the dataset is missing.
  Hdf5Array
  read_hdf5_array(const std::string &path, const std::string &dataset);
} // namespace io

#endif
