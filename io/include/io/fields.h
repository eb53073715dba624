#ifndef io_fields_h
#define io_fields_h

#include <dem/exceptions.h>
#include <dem/vec2.h>

#include <io/state_group.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

/**
 * @file
 * Records that describe themselves. A record lists its fields once, in a
 * static member template, with each field's name, member and unit:
 *
 * @code
 *   template <typename Self, typename Visit>
 *   static void
 *   for_each_field(Self &self, Visit &&visit)
 *   {
 *     visit("time", self.time, "s");
 *     visit("phase", self.phase, "");
 *   }
 * @endcode
 *
 * (`Self` is the record or the const record.) Every use of the record runs
 * from that one table: its part of a checkpoint (save_fields, load_fields;
 * save_rows, load_rows for a table of records, column by column), the
 * header and rows of its CSV file (write_csv_header, write_csv_row), and
 * its packing into doubles for MPI (pack, unpack). A new field is one line
 * of the table; every writer and reader follows it, so a restart cannot
 * silently miss it.
 *
 * Field types: double, bool, integers and enums (saved as unsigned 64-bit
 * integers), std::string, std::vector of doubles, integers or dem::Vec2
 * (x and y interleaved), std::array of any of these (a sub-group "0", "1",
 * …; of doubles, one dataset), records (a sub-group) and std::vector of
 * records (a sub-group with a column per field, save_rows). In CSV rows an
 * enum is written as the text `field_text(value)` that its namespace
 * provides.
 */

namespace io
{
  namespace internal
  {
    /// A visitor that accepts every field and does nothing (to detect
    /// records).
    struct NoVisit
    {
      template <typename T>
      void
      operator()(const char *, T &, const char *) const
      {}
    };

    template <typename T, typename = void>
    struct IsRecord : std::false_type
    {};

    template <typename T>
    struct IsRecord<
      T,
      std::void_t<decltype(T::for_each_field(std::declval<T &>(), NoVisit{}))>>
      : std::true_type
    {};

    template <typename T>
    struct IsVector : std::false_type
    {};
    template <typename T>
    struct IsVector<std::vector<T>> : std::true_type
    {};

    template <typename T>
    struct IsArray : std::false_type
    {};
    template <typename T, std::size_t n>
    struct IsArray<std::array<T, n>> : std::true_type
    {};

    /// Integers, bools and enums: saved as std::uint64_t.
    template <typename T>
    constexpr bool is_integral_like =
      std::is_integral_v<T> || std::is_enum_v<T>;

    template <typename T>
    struct IsVectorOfIntegers : std::false_type
    {};
    template <typename T>
    struct IsVectorOfIntegers<std::vector<T>>
      : std::bool_constant<is_integral_like<T>>
    {};

    template <typename T>
    struct IsVectorOfRecords : std::false_type
    {};
    template <typename T>
    struct IsVectorOfRecords<std::vector<T>> : IsRecord<T>
    {};

    template <typename T>
    struct IsArrayOfDoubles : std::false_type
    {};
    template <std::size_t n>
    struct IsArrayOfDoubles<std::array<double, n>> : std::true_type
    {};

    template <typename T>
    std::uint64_t
    to_integer(const T value)
    {
      if constexpr (std::is_enum_v<T>)
        return static_cast<std::uint64_t>(
          static_cast<std::underlying_type_t<T>>(value));
      else
        return static_cast<std::uint64_t>(value);
    }

    template <typename T>
    T
    from_integer(const std::uint64_t value)
    {
      if constexpr (std::is_enum_v<T>)
        return static_cast<T>(static_cast<std::underlying_type_t<T>>(value));
      else if constexpr (std::is_same_v<T, bool>)
        return value != 0;
      else
        return static_cast<T>(value);
    }

    [[noreturn]] inline void
    malformed(const std::string &where,
              const std::string &name,
              const std::string &what)
    {
      throw dem::Error(where + ": '" + name + "' " + what);
    }
  } // namespace internal


  template <typename T>
  constexpr bool is_record = internal::IsRecord<T>::value;

  template <typename Record>
  void
  save_fields(StateGroup &group, const Record &record);

  template <typename Record>
  void
  load_fields(const StateGroup  &group,
              Record            &record,
              const std::string &where);

  template <typename Record>
  void
  save_rows(StateGroup &group, const std::vector<Record> &rows);

  template <typename Record>
  std::vector<Record>
  load_rows(const StateGroup &group, const std::string &where);

  /// One field's value into `group` under `name`.
  template <typename T>
  void
  save_field(StateGroup &group, const std::string &name, const T &value)
  {
    using namespace internal;
    if constexpr (std::is_same_v<T, double>)
      group.reals[name] = {value};
    else if constexpr (is_integral_like<T>)
      group.integers[name] = {to_integer(value)};
    else if constexpr (std::is_same_v<T, std::string>)
      group.strings[name] = value;
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      group.reals[name] = value;
    else if constexpr (std::is_same_v<T, std::vector<dem::Vec2>>)
      {
        std::vector<double> &xy = group.reals[name];
        xy.clear();
        for (const dem::Vec2 &p : value)
          xy.insert(xy.end(), {p.x, p.y});
      }
    else if constexpr (IsVectorOfIntegers<T>::value)
      {
        std::vector<std::uint64_t> &v = group.integers[name];
        v.clear();
        for (const auto x : value)
          v.push_back(to_integer(x));
      }
    else if constexpr (IsVectorOfRecords<T>::value)
      save_rows(group.group(name), value);
    else if constexpr (IsArrayOfDoubles<T>::value)
      group.reals[name] = {value.begin(), value.end()};
    else if constexpr (IsArray<T>::value)
      {
        StateGroup &entries = group.group(name);
        for (std::size_t k = 0; k < value.size(); ++k)
          save_field(entries, std::to_string(k), value[k]);
      }
    else if constexpr (is_record<T>)
      save_fields(group.group(name), value);
    else
      static_assert(sizeof(T) == 0, "io::save_field: unsupported field type");
  }


  /// One field's value from `group`; dem::Error naming `where` and the
  /// field if it is missing or has the wrong size.
  template <typename T>
  void
  load_field(const StateGroup  &group,
             const std::string &name,
             T                 &value,
             const std::string &where)
  {
    using namespace internal;
    if constexpr (std::is_same_v<T, double>)
      {
        const std::vector<double> &v = group.real(name, where);
        if (v.size() != 1)
          malformed(where, name, "is not one number");
        value = v[0];
      }
    else if constexpr (is_integral_like<T>)
      {
        const std::vector<std::uint64_t> &v = group.integer(name, where);
        if (v.size() != 1)
          malformed(where, name, "is not one integer");
        value = from_integer<T>(v[0]);
      }
    else if constexpr (std::is_same_v<T, std::string>)
      value = group.string(name, where);
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      value = group.real(name, where);
    else if constexpr (std::is_same_v<T, std::vector<dem::Vec2>>)
      {
        const std::vector<double> &xy = group.real(name, where);
        if (xy.size() % 2 != 0)
          malformed(where, name, "does not hold pairs of coordinates");
        value.resize(xy.size() / 2);
        for (std::size_t k = 0; k < value.size(); ++k)
          value[k] = {xy[2 * k], xy[2 * k + 1]};
      }
    else if constexpr (IsVectorOfIntegers<T>::value)
      {
        const std::vector<std::uint64_t> &v = group.integer(name, where);
        value.resize(v.size());
        for (std::size_t k = 0; k < v.size(); ++k)
          value[k] = from_integer<typename T::value_type>(v[k]);
      }
    else if constexpr (IsVectorOfRecords<T>::value)
      value = load_rows<typename T::value_type>(group.group(name, where),
                                                where + "/" + name);
    else if constexpr (IsArrayOfDoubles<T>::value)
      {
        const std::vector<double> &v = group.real(name, where);
        if (v.size() != value.size())
          malformed(where,
                    name,
                    "has " + std::to_string(v.size()) + " values, not " +
                      std::to_string(value.size()));
        for (std::size_t k = 0; k < value.size(); ++k)
          value[k] = v[k];
      }
    else if constexpr (IsArray<T>::value)
      {
        const StateGroup &entries = group.group(name, where);
        for (std::size_t k = 0; k < value.size(); ++k)
          load_field(entries, std::to_string(k), value[k], where + "/" + name);
      }
    else if constexpr (is_record<T>)
      load_fields(group.group(name, where), value, where + "/" + name);
    else
      static_assert(sizeof(T) == 0, "io::load_field: unsupported field type");
  }


  /// Every field of the record into `group`, by name.
  template <typename Record>
  void
  save_fields(StateGroup &group, const Record &record)
  {
    Record::for_each_field(
      record, [&group](const char *name, const auto &value, const char *) {
        save_field(group, name, value);
      });
  }


  /// Every field of the record from `group`.
  template <typename Record>
  void
  load_fields(const StateGroup &group, Record &record, const std::string &where)
  {
    Record::for_each_field(record,
                           [&](const char *name, auto &value, const char *) {
                             load_field(group, name, value, where);
                           });
  }


  /// A table of records into `group`, one dataset per field (its column).
  /// The fields must be numbers, integers or enums.
  template <typename Record>
  void
  save_rows(StateGroup &group, const std::vector<Record> &rows)
  {
    const Record probe{};
    Record::for_each_field(
      probe, [&group](const char *name, const auto &value, const char *) {
        using T = std::decay_t<decltype(value)>;
        static_assert(std::is_same_v<T, double> ||
                        internal::is_integral_like<T>,
                      "io::save_rows: a column must be "
                      "a number, integer or enum");
        if constexpr (std::is_same_v<T, double>)
          group.reals[name].clear();
        else
          group.integers[name].clear();
      });
    for (const Record &row : rows)
      Record::for_each_field(
        row, [&group](const char *name, const auto &value, const char *) {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, double>)
            group.reals[name].push_back(value);
          else
            group.integers[name].push_back(internal::to_integer(value));
        });
  }


  /// A table of records from `group` (save_rows); dem::Error naming
  /// `where` if a column is missing or the columns differ in length.
  template <typename Record>
  std::vector<Record>
  load_rows(const StateGroup &group, const std::string &where)
  {
    std::size_t  n     = 0;
    bool         first = true;
    const Record probe{};
    Record::for_each_field(
      probe, [&](const char *name, const auto &value, const char *) {
        using T                = std::decay_t<decltype(value)>;
        const std::size_t size = std::is_same_v<T, double> ?
                                   group.real(name, where).size() :
                                   group.integer(name, where).size();
        if (!first && size != n)
          internal::malformed(where,
                              name,
                              "has " + std::to_string(size) +
                                " rows, the first column " + std::to_string(n));
        n     = size;
        first = false;
      });
    std::vector<Record> rows(n);
    for (std::size_t k = 0; k < n; ++k)
      Record::for_each_field(rows[k],
                             [&](const char *name, auto &value, const char *) {
                               using T = std::decay_t<decltype(value)>;
                               if constexpr (std::is_same_v<T, double>)
                                 value = group.real(name, where)[k];
                               else
                                 value = internal::from_integer<T>(
                                   group.integer(name, where)[k]);
                             });
    return rows;
  }


  /// The names of the record's fields, in table order (a CSV header, the
  /// columns of an HDF5 table).
  template <typename Record>
  std::vector<std::string>
  field_names()
  {
    std::vector<std::string> names;
    const Record             probe{};
    Record::for_each_field(probe,
                           [&names](const char *name,
                                    const auto &,
                                    const char *) { names.push_back(name); });
    return names;
  }


  /// The header line of a CSV file of records: the field names, comma
  /// separated, and a newline.
  template <typename Record>
  void
  write_csv_header(std::ostream &out)
  {
    bool first = true;
    for (const std::string &name : field_names<Record>())
      {
        out << (first ? "" : ",") << name;
        first = false;
      }
    out << '\n';
  }


  /// One record as a CSV row with the stream's precision; an enum as
  /// `field_text(value)` of its namespace.
  template <typename Record>
  void
  write_csv_row(std::ostream &out, const Record &record)
  {
    bool first = true;
    Record::for_each_field(
      record, [&](const char *, const auto &value, const char *) {
        using T = std::decay_t<decltype(value)>;
        static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>,
                      "io::write_csv_row: a column must be a number, "
                      "integer or enum");
        if (!first)
          out << ',';
        first = false;
        if constexpr (std::is_enum_v<T>)
          out << field_text(value);
        else
          out << value;
      });
    out << '\n';
  }


  /// The record's numeric fields as doubles, in table order (for MPI; the
  /// integers must stay below 2^53).
  template <typename Record>
  void
  pack(const Record &record, std::vector<double> &out)
  {
    Record::for_each_field(
      record, [&out](const char *, const auto &value, const char *) {
        using T = std::decay_t<decltype(value)>;
        static_assert(std::is_same_v<T, double> ||
                        internal::is_integral_like<T>,
                      "io::pack: a field must be a number, integer or enum");
        if constexpr (std::is_same_v<T, double>)
          out.push_back(value);
        else
          out.push_back(static_cast<double>(internal::to_integer(value)));
      });
  }


  /// The number of doubles pack() writes for one record.
  template <typename Record>
  std::size_t
  packed_size()
  {
    std::vector<double> out;
    pack(Record(), out);
    return out.size();
  }


  /// The record from doubles written by pack(), starting at `in`; returns
  /// the position after it.
  template <typename Record>
  const double *
  unpack(const double *in, Record &record)
  {
    Record::for_each_field(record,
                           [&in](const char *, auto &value, const char *) {
                             using T = std::decay_t<decltype(value)>;
                             if constexpr (std::is_same_v<T, double>)
                               value = *in++;
                             else
                               value = internal::from_integer<T>(
                                 static_cast<std::uint64_t>(*in++));
                           });
    return in;
  }
} // namespace io

#endif
