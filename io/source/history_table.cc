#include <dem/exceptions.h>

#include "hdf5_support.h"
#include <io/atomic_file.h>
#include <io/history_table.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

namespace io
{
  using namespace hdf5;

  // ----------------------------------------------------------------------
  // Time histories.

  const std::vector<double> &
  HistoryTable::column(const std::string &name) const
  {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name)
        return columns[k];
    throw Error("time history: no column '" + name + "'");
  }


  void
  write_history_table(const std::string &path, const HistoryTable &table)
  {
    const std::string where = "time history '" + path + "'";
    if (table.names.size() != table.columns.size() ||
        table.text_names.size() != table.text_columns.size())
      throw Error(where + ": the column names and columns differ in number");
    std::set<std::string> unique;
    std::size_t           rows  = 0;
    bool                  first = true;
    auto take = [&](const std::string &name, const std::size_t n) {
      if (name.empty() || name == "." || name.find('/') != std::string::npos)
        throw Error(where + ": column name '" + name +
                    "' is not allowed (non-empty, without '/')");
      if (!unique.insert(name).second)
        throw Error(where + ": column '" + name + "' is given twice");
      if (!first && n != rows)
        throw Error(where + ": column '" + name + "' has " + std::to_string(n) +
                    " rows, the first has " + std::to_string(rows));
      rows  = n;
      first = false;
    };
    for (std::size_t k = 0; k < table.names.size(); ++k)
      take(table.names[k], table.columns[k].size());
    for (std::size_t k = 0; k < table.text_names.size(); ++k)
      take(table.text_names[k], table.text_columns[k].size());

    guarded("writing time history", path, [&]() {
      std::vector<unsigned char> image;
      {
        Library library;
        image = build_image(path, 0, [&](const hid_t file) {
          write_string_attribute(file, "format", "demfem time history");
          write_integer_attribute(file, "version", 1);
          write_text_list_attribute(file, "columns", table.names);
          write_text_list_attribute(file, "text_columns", table.text_names);
          Id links(utf8_links(), H5Pclose, "link properties");
          for (std::size_t k = 0; k < table.names.size(); ++k)
            write_vector(file, table.names[k], table.columns[k], links);
          for (std::size_t k = 0; k < table.text_names.size(); ++k)
            write_text_dataset(file,
                               table.text_names[k],
                               table.text_columns[k]);
        });
      }
      write_file_atomically(path, image, "time history");
    });
  }


  HistoryTable
  read_history_table(const std::string &path)
  {
    return guarded("reading time history", path, [&]() {
      const std::vector<unsigned char> image =
        read_whole_file(path, "time history");
      Library      library;
      Id           file(open_hdf5_image(image, path, "time history"),
              H5Fclose,
              "time history '" + path + "'");
      const Reader r{file, "time history '" + path + "'", image.size()};
      if (read_string_attribute(r, file, "format") != "demfem time history")
        r.fail("not a demfem time history");
      HistoryTable table;
      table.names      = read_text_list_attribute(r, file, "columns");
      table.text_names = read_text_list_attribute(r, file, "text_columns");
      for (const std::string &name : table.names)
        table.columns.push_back(read_vector<double>(r, file, name));
      for (const std::string &name : table.text_names)
        table.text_columns.push_back(read_text_dataset(r, file, name));
      return table;
    });
  }


  Hdf5Array
  read_hdf5_array(const std::string &path, const std::string &dataset)
  {
    return guarded("reading", path, [&]() {
      const std::vector<unsigned char> image = read_whole_file(path, "file");
      Library                          library;
      Id           file(open_hdf5_image(image, path, "file"),
              H5Fclose,
              "file '" + path + "'");
      const Reader r{file, "'" + path + "'", image.size()};
      if (H5Lexists(file, dataset.c_str(), H5P_DEFAULT) <= 0)
        r.fail("dataset '" + dataset + "' is missing");
      Id set(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT),
             H5Dclose,
             r.where + ": opening '" + dataset + "'");
      Id type(H5Dget_type(set), H5Tclose, r.where + ": " + dataset);
      const H5T_class_t type_class = H5Tget_class(type);
      if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
        r.fail("dataset '" + dataset + "' is not numeric");
      Id        space(H5Dget_space(set), H5Sclose, r.where + ": " + dataset);
      const int rank = H5Sget_simple_extent_ndims(space);
      if (rank < 0 || rank > 8)
        r.fail("dataset '" + dataset + "' has a bad dataspace");
      std::vector<hsize_t> dimensions(static_cast<std::size_t>(rank));
      if (rank > 0)
        H5Sget_simple_extent_dims(space, dimensions.data(), nullptr);
      Hdf5Array   array;
      std::size_t count = 1;
      for (const hsize_t d : dimensions)
        {
          if (d > image.size() || (d > 0 && count > image.size() / d))
            r.fail("dataset '" + dataset + "' is larger than the file");
          count *= static_cast<std::size_t>(d);
          array.dimensions.push_back(static_cast<std::size_t>(d));
        }
      array.values.resize(count);
      if (count > 0)
        check(H5Dread(set,
                      H5T_NATIVE_DOUBLE,
                      H5S_ALL,
                      H5S_ALL,
                      H5P_DEFAULT,
                      array.values.data()),
              r.where + ": reading '" + dataset + "'");
      return array;
    });
  }
} // namespace io
