#include <dem/exceptions.h>
#include <dem/hdf5_io.h>
#include <dem/portable_math.h>

#include <hdf5.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <new>
#include <set>
#include <sstream>

namespace dem
{
  // The checkpoint writer names every field: a new field of ParticleStore or
  // SystemState must be added to the tables below (and here).
  static_assert(sizeof(ParticleStore) == 21 * sizeof(std::vector<double>),
                "ParticleStore changed: update the checkpoint tables in "
                "hdf5_io.cc");
  static_assert(sizeof(SystemState) == sizeof(ParticleStore) +
                                         21 * sizeof(std::vector<double>) +
                                         3 * sizeof(std::uint64_t),
                "SystemState changed: update the checkpoint tables in "
                "hdf5_io.cc");

  namespace
  {
    // ------------------------------------------------------------------
    // The HDF5 library: one lock, no printed error stacks.

    std::mutex &
    hdf5_mutex()
    {
      static std::mutex mutex;
      return mutex;
    }

    /// Held around every use of HDF5 (the Debian build is not thread-safe).
    class Library
    {
    public:
      Library()
        : lock(hdf5_mutex())
      {
        H5Eget_auto2(H5E_DEFAULT, &old_function, &old_data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      }

      ~Library()
      {
        H5Eclear2(H5E_DEFAULT);
        H5Eset_auto2(H5E_DEFAULT, old_function, old_data);
      }

      Library(const Library &) = delete;
      Library &
      operator=(const Library &) = delete;

    private:
      std::lock_guard<std::mutex> lock;
      H5E_auto2_t                 old_function = nullptr;
      void                       *old_data     = nullptr;
    };

    /// The innermost messages of the HDF5 error stack (then cleared).
    std::string
    hdf5_message()
    {
      std::vector<std::string> messages;
      H5Ewalk2(
        H5E_DEFAULT,
        H5E_WALK_UPWARD,
        [](unsigned, const H5E_error2_t *e, void *data) -> herr_t {
          auto &m = *static_cast<std::vector<std::string> *>(data);
          if (e->desc != nullptr && m.size() < 2)
            m.emplace_back(e->desc);
          return 0;
        },
        &messages);
      H5Eclear2(H5E_DEFAULT);
      std::string text;
      for (const std::string &m : messages)
        text += (text.empty() ? "" : "; ") + m;
      return text.empty() ? "HDF5 error" : "HDF5: " + text;
    }

    /// An HDF5 identifier, closed at the end of its scope.
    class Id
    {
    public:
      Id(const hid_t id, herr_t (*close)(hid_t), const std::string &what)
        : id(id)
        , close(close)
      {
        if (id < 0)
          throw Error(what + " failed (" + hdf5_message() + ")");
      }

      ~Id()
      {
        close(id);
      }

      Id(const Id &) = delete;
      Id &
      operator=(const Id &) = delete;

      operator hid_t() const
      {
        return id;
      }

    private:
      hid_t id;
      herr_t (*close)(hid_t);
    };

    void
    check(const herr_t status, const std::string &what)
    {
      if (status < 0)
        throw Error(what + " failed (" + hdf5_message() + ")");
    }

    // ------------------------------------------------------------------
    // Element types.

    template <typename T>
    struct Type;

    template <>
    struct Type<double>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_DOUBLE;
      }
      static hid_t
      file()
      {
        return H5T_IEEE_F64LE;
      }
      static constexpr H5T_class_t type_class = H5T_FLOAT;
      static constexpr H5T_sign_t  sign       = H5T_SGN_ERROR;
      static constexpr const char *name       = "64-bit floats";
    };

    template <>
    struct Type<std::uint8_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_UINT8;
      }
      static hid_t
      file()
      {
        return H5T_STD_U8LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
      static constexpr H5T_sign_t  sign       = H5T_SGN_NONE;
      static constexpr const char *name       = "unsigned 8-bit integers";
    };

    template <>
    struct Type<std::uint32_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_UINT32;
      }
      static hid_t
      file()
      {
        return H5T_STD_U32LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
      static constexpr H5T_sign_t  sign       = H5T_SGN_NONE;
      static constexpr const char *name       = "unsigned 32-bit integers";
    };

    template <>
    struct Type<std::uint64_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_UINT64;
      }
      static hid_t
      file()
      {
        return H5T_STD_U64LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
      static constexpr H5T_sign_t  sign       = H5T_SGN_NONE;
      static constexpr const char *name       = "unsigned 64-bit integers";
    };

    template <>
    struct Type<std::int32_t>
    {
      static hid_t
      memory()
      {
        return H5T_NATIVE_INT32;
      }
      static hid_t
      file()
      {
        return H5T_STD_I32LE;
      }
      static constexpr H5T_class_t type_class = H5T_INTEGER;
      static constexpr H5T_sign_t  sign       = H5T_SGN_2;
      static constexpr const char *name       = "signed 32-bit integers";
    };

    // ------------------------------------------------------------------
    // Writing datasets and attributes.

    /// Creation properties of groups and datasets without the times HDF5
    /// records by default, so that the same data give the same bytes
    /// (checkpoints compared across builds; README.md, "Reproducibility").
    hid_t
    untimed(const hid_t property_class)
    {
      const hid_t list = H5Pcreate(property_class);
      if (list >= 0 && H5Pset_obj_track_times(list, false) < 0)
        {
          H5Pclose(list);
          return -1;
        }
      return list;
    }

    hid_t
    create_group(const hid_t location, const std::string &name)
    {
      const hid_t properties = untimed(H5P_GROUP_CREATE);
      const hid_t group      = H5Gcreate2(
        location, name.c_str(), H5P_DEFAULT, properties, H5P_DEFAULT);
      H5Pclose(properties);
      return group;
    }

    /// Link creation with UTF-8 names (for the names a protocol chooses).
    hid_t
    utf8_links()
    {
      const hid_t list = H5Pcreate(H5P_LINK_CREATE);
      if (list >= 0)
        H5Pset_char_encoding(list, H5T_CSET_UTF8);
      return list;
    }

    template <typename T>
    void
    write_dataset(const hid_t                 location,
                  const std::string          &name,
                  const T                    *data,
                  const std::vector<hsize_t> &dimensions,
                  const hid_t                 links = H5P_DEFAULT)
    {
      const std::string what = "writing dataset '" + name + "'";
      Id                space(dimensions.empty() ?
                 H5Screate(H5S_SCALAR) :
                 H5Screate_simple(static_cast<int>(dimensions.size()),
                                  dimensions.data(),
                                  nullptr),
               H5Sclose,
               what);
      Id      properties(untimed(H5P_DATASET_CREATE), H5Pclose, what);
      Id      set(H5Dcreate2(location,
                        name.c_str(),
                        Type<T>::file(),
                        space,
                        links,
                        properties,
                        H5P_DEFAULT),
             H5Dclose,
             what);
      hsize_t count = 1;
      for (const hsize_t d : dimensions)
        count *= d;
      if (count > 0)
        check(
          H5Dwrite(set, Type<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          what);
    }

    template <typename T>
    void
    write_vector(const hid_t           location,
                 const std::string    &name,
                 const std::vector<T> &values,
                 const hid_t           links = H5P_DEFAULT)
    {
      write_dataset(location, name, values.data(), {values.size()}, links);
    }

    template <typename T>
    void
    write_scalar(const hid_t location, const std::string &name, const T value)
    {
      write_dataset(location, name, &value, {});
    }

    /// Points as an n × 2 array.
    void
    write_points(const hid_t              location,
                 const std::string       &name,
                 const std::vector<Vec2> &points)
    {
      std::vector<double> xy(2 * points.size());
      for (std::size_t k = 0; k < points.size(); ++k)
        {
          xy[2 * k]     = points[k].x;
          xy[2 * k + 1] = points[k].y;
        }
      write_dataset(location, name, xy.data(), {points.size(), 2});
    }

    /// A list of point lists: group with `counts` and `points` (all joined).
    void
    write_point_lists(const hid_t                           location,
                      const std::string                    &name,
                      const std::vector<std::vector<Vec2>> &lists)
    {
      Id group(create_group(location, name), H5Gclose, "group " + name);
      std::vector<std::uint64_t> counts;
      std::vector<Vec2>          all;
      for (const std::vector<Vec2> &list : lists)
        {
          counts.push_back(list.size());
          all.insert(all.end(), list.begin(), list.end());
        }
      write_vector(group, "counts", counts);
      write_points(group, "points", all);
    }

    void
    write_string_attribute(const hid_t        location,
                           const std::string &name,
                           const std::string &value)
    {
      const std::string what = "writing attribute '" + name + "'";
      Id                type(H5Tcopy(H5T_C_S1), H5Tclose, what);
      check(H5Tset_size(type, std::max<std::size_t>(value.size(), 1)), what);
      check(H5Tset_strpad(type, H5T_STR_NULLPAD), what);
      check(H5Tset_cset(type, H5T_CSET_UTF8), what);
      Id space(H5Screate(H5S_SCALAR), H5Sclose, what);
      Id attribute(
        H5Acreate2(
          location, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose,
        what);
      std::string padded = value;
      padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
      check(H5Awrite(attribute, type, padded.data()), what);
    }

    void
    write_integer_attribute(const hid_t        location,
                            const std::string &name,
                            const std::int64_t value)
    {
      const std::string what = "writing attribute '" + name + "'";
      Id                space(H5Screate(H5S_SCALAR), H5Sclose, what);
      Id                attribute(H5Acreate2(location,
                              name.c_str(),
                              H5T_STD_I64LE,
                              space,
                              H5P_DEFAULT,
                              H5P_DEFAULT),
                   H5Aclose,
                   what);
      check(H5Awrite(attribute, H5T_NATIVE_INT64, &value), what);
    }

    /// A variable-length UTF-8 string type.
    hid_t
    text_type()
    {
      const hid_t type = H5Tcopy(H5T_C_S1);
      if (type >= 0 && (H5Tset_size(type, H5T_VARIABLE) < 0 ||
                        H5Tset_cset(type, H5T_CSET_UTF8) < 0))
        {
          H5Tclose(type);
          return -1;
        }
      return type;
    }

    void
    write_text_list_attribute(const hid_t                     location,
                              const std::string              &name,
                              const std::vector<std::string> &values)
    {
      const std::string what = "writing attribute '" + name + "'";
      Id                type(text_type(), H5Tclose, what);
      const hsize_t     n = values.size();
      Id                space(H5Screate_simple(1, &n, nullptr), H5Sclose, what);
      Id                attribute(
        H5Acreate2(
          location, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose,
        what);
      std::vector<const char *> pointers;
      for (const std::string &v : values)
        pointers.push_back(v.c_str());
      if (n > 0)
        check(H5Awrite(attribute, type, pointers.data()), what);
    }

    void
    write_text_dataset(const hid_t                     location,
                       const std::string              &name,
                       const std::vector<std::string> &values)
    {
      const std::string what = "writing dataset '" + name + "'";
      Id                type(text_type(), H5Tclose, what);
      const hsize_t     n = values.size();
      Id                space(H5Screate_simple(1, &n, nullptr), H5Sclose, what);
      Id                links(utf8_links(), H5Pclose, what);
      Id                properties(untimed(H5P_DATASET_CREATE), H5Pclose, what);
      Id                set(
        H5Dcreate2(
          location, name.c_str(), type, space, links, properties, H5P_DEFAULT),
        H5Dclose,
        what);
      std::vector<const char *> pointers;
      for (const std::string &v : values)
        pointers.push_back(v.c_str());
      if (n > 0)
        check(
          H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()),
          what);
    }

    // ------------------------------------------------------------------
    // Reading, with every type and shape checked.

    struct Reader
    {
      hid_t       file;
      std::string where; // "checkpoint 'path'"
      std::size_t size_limit;

      [[noreturn]] void
      fail(const std::string &what) const
      {
        throw Error(where + ": " + what);
      }
    };

    bool
    has_link(const hid_t location, const std::string &name)
    {
      return H5Lexists(location, name.c_str(), H5P_DEFAULT) > 0;
    }

    hid_t
    open_group(const Reader &r, const hid_t location, const std::string &name)
    {
      if (!has_link(location, name))
        r.fail("group '" + name + "' is missing");
      const hid_t group = H5Oopen(location, name.c_str(), H5P_DEFAULT);
      if (group < 0)
        r.fail("group '" + name + "' cannot be opened (" + hdf5_message() +
               ")");
      if (H5Iget_type(group) != H5I_GROUP)
        {
          H5Oclose(group);
          r.fail("'" + name + "' is not a group");
        }
      return group;
    }

    /// The dimensions of a dataset of element type T.
    template <typename T>
    std::vector<hsize_t>
    dataset_shape(const Reader &r, const hid_t set, const std::string &name)
    {
      Id type(H5Dget_type(set), H5Tclose, r.where + ": type of " + name);
      if (H5Tget_class(type) != Type<T>::type_class ||
          H5Tget_size(type) != sizeof(T) ||
          (Type<T>::type_class == H5T_INTEGER &&
           H5Tget_sign(type) != Type<T>::sign))
        r.fail("dataset '" + name + "' does not hold " + Type<T>::name);
      Id        space(H5Dget_space(set), H5Sclose, r.where + ": " + name);
      const int rank = H5Sget_simple_extent_ndims(space);
      if (rank < 0 || rank > 8)
        r.fail("dataset '" + name + "' has a bad dataspace");
      std::vector<hsize_t> dimensions(static_cast<std::size_t>(rank));
      if (rank > 0 &&
          H5Sget_simple_extent_dims(space, dimensions.data(), nullptr) < 0)
        r.fail("dataset '" + name + "' has a bad dataspace");
      return dimensions;
    }

    template <typename T>
    std::vector<T>
    read_dataset(const Reader         &r,
                 const hid_t           location,
                 const std::string    &name,
                 std::vector<hsize_t> &dimensions)
    {
      if (!has_link(location, name))
        r.fail("dataset '" + name + "' is missing");
      Id set(H5Dopen2(location, name.c_str(), H5P_DEFAULT),
             H5Dclose,
             r.where + ": opening dataset '" + name + "'");
      dimensions          = dataset_shape<T>(r, set, name);
      std::size_t count   = 1;
      const auto  maximum = r.size_limit / sizeof(T) + 1;
      for (const hsize_t d : dimensions)
        {
          if (d > maximum || (d > 0 && count > maximum / d))
            r.fail("dataset '" + name + "' is larger than the file");
          count *= static_cast<std::size_t>(d);
        }
      std::vector<T> values(count);
      if (count > 0)
        check(H5Dread(set,
                      Type<T>::memory(),
                      H5S_ALL,
                      H5S_ALL,
                      H5P_DEFAULT,
                      values.data()),
              r.where + ": reading dataset '" + name + "'");
      return values;
    }

    template <typename T>
    std::vector<T>
    read_vector(const Reader &r, const hid_t location, const std::string &name)
    {
      std::vector<hsize_t> dimensions;
      std::vector<T> values = read_dataset<T>(r, location, name, dimensions);
      if (dimensions.size() != 1)
        r.fail("dataset '" + name + "' is not one-dimensional");
      return values;
    }

    template <typename T>
    T
    read_scalar(const Reader &r, const hid_t location, const std::string &name)
    {
      std::vector<hsize_t> dimensions;
      std::vector<T> values = read_dataset<T>(r, location, name, dimensions);
      if (!dimensions.empty() || values.size() != 1)
        r.fail("dataset '" + name + "' is not a scalar");
      return values[0];
    }

    std::vector<Vec2>
    read_points(const Reader &r, const hid_t location, const std::string &name)
    {
      std::vector<hsize_t>      dimensions;
      const std::vector<double> xy =
        read_dataset<double>(r, location, name, dimensions);
      if (dimensions.size() != 2 || dimensions[1] != 2)
        r.fail("dataset '" + name + "' is not an n x 2 array of points");
      std::vector<Vec2> points(dimensions[0]);
      for (std::size_t k = 0; k < points.size(); ++k)
        points[k] = {xy[2 * k], xy[2 * k + 1]};
      return points;
    }

    std::vector<std::vector<Vec2>>
    read_point_lists(const Reader      &r,
                     const hid_t        location,
                     const std::string &name)
    {
      Id group(open_group(r, location, name), H5Gclose, name);
      const std::vector<std::uint64_t> counts =
        read_vector<std::uint64_t>(r, group, "counts");
      const std::vector<Vec2> all   = read_points(r, group, "points");
      std::uint64_t           total = 0;
      for (const std::uint64_t c : counts)
        {
          if (c > all.size() - total)
            r.fail("'" + name + "/counts' exceed the points stored");
          total += c;
        }
      if (total != all.size())
        r.fail("'" + name + "/counts' do not add up to the points stored");
      std::vector<std::vector<Vec2>> lists;
      std::size_t                    begin = 0;
      for (const std::uint64_t c : counts)
        {
          lists.emplace_back(all.begin() + begin, all.begin() + begin + c);
          begin += c;
        }
      return lists;
    }

    std::string
    read_string_attribute(const Reader      &r,
                          const hid_t        location,
                          const std::string &name)
    {
      if (H5Aexists(location, name.c_str()) <= 0)
        r.fail("attribute '" + name + "' is missing");
      const std::string what = r.where + ": attribute '" + name + "'";
      Id                attribute(H5Aopen(location, name.c_str(), H5P_DEFAULT),
                   H5Aclose,
                   what);
      Id                type(H5Aget_type(attribute), H5Tclose, what);
      if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) != 0)
        r.fail("attribute '" + name + "' is not a fixed-length string");
      const std::size_t size = H5Tget_size(type);
      if (size == 0 || size > r.size_limit)
        r.fail("attribute '" + name + "' has a bad size");
      std::string value(size, '\0');
      check(H5Aread(attribute, type, value.data()), what);
      value.resize(std::strlen(value.c_str()));
      return value;
    }

    std::int64_t
    read_integer_attribute(const Reader      &r,
                           const hid_t        location,
                           const std::string &name)
    {
      if (H5Aexists(location, name.c_str()) <= 0)
        r.fail("attribute '" + name + "' is missing");
      const std::string what = r.where + ": attribute '" + name + "'";
      Id                attribute(H5Aopen(location, name.c_str(), H5P_DEFAULT),
                   H5Aclose,
                   what);
      Id                type(H5Aget_type(attribute), H5Tclose, what);
      Id                space(H5Aget_space(attribute), H5Sclose, what);
      if (H5Tget_class(type) != H5T_INTEGER ||
          H5Sget_simple_extent_npoints(space) != 1)
        r.fail("attribute '" + name + "' is not an integer");
      std::int64_t value = 0;
      check(H5Aread(attribute, H5T_NATIVE_INT64, &value), what);
      return value;
    }

    /// Frees the strings HDF5 allocated for a variable-length read.
    void
    reclaim(const hid_t type, const hid_t space, void *buffer)
    {
#if H5_VERSION_GE(1, 12, 0)
      H5Treclaim(type, space, H5P_DEFAULT, buffer);
#else
      H5Dvlen_reclaim(type, space, H5P_DEFAULT, buffer);
#endif
    }

    std::vector<std::string>
    read_text_list_attribute(const Reader      &r,
                             const hid_t        location,
                             const std::string &name)
    {
      if (H5Aexists(location, name.c_str()) <= 0)
        r.fail("attribute '" + name + "' is missing");
      const std::string what = r.where + ": attribute '" + name + "'";
      Id                attribute(H5Aopen(location, name.c_str(), H5P_DEFAULT),
                   H5Aclose,
                   what);
      Id                stored(H5Aget_type(attribute), H5Tclose, what);
      Id                space(H5Aget_space(attribute), H5Sclose, what);
      if (H5Tget_class(stored) != H5T_STRING ||
          H5Tis_variable_str(stored) <= 0 ||
          H5Sget_simple_extent_ndims(space) != 1)
        r.fail("attribute '" + name + "' is not a list of strings");
      const hssize_t n = H5Sget_simple_extent_npoints(space);
      if (n < 0 || static_cast<std::size_t>(n) > r.size_limit)
        r.fail("attribute '" + name + "' has a bad size");
      Id                       type(text_type(), H5Tclose, what);
      std::vector<char *>      pointers(static_cast<std::size_t>(n), nullptr);
      std::vector<std::string> values;
      if (n > 0)
        {
          check(H5Aread(attribute, type, pointers.data()), what);
          for (const char *p : pointers)
            values.emplace_back(p == nullptr ? "" : p);
          reclaim(type, space, pointers.data());
        }
      return values;
    }

    std::vector<std::string>
    read_text_dataset(const Reader      &r,
                      const hid_t        location,
                      const std::string &name)
    {
      if (!has_link(location, name))
        r.fail("dataset '" + name + "' is missing");
      const std::string what = r.where + ": dataset '" + name + "'";
      Id set(H5Dopen2(location, name.c_str(), H5P_DEFAULT), H5Dclose, what);
      Id stored(H5Dget_type(set), H5Tclose, what);
      Id space(H5Dget_space(set), H5Sclose, what);
      if (H5Tget_class(stored) != H5T_STRING ||
          H5Tis_variable_str(stored) <= 0 ||
          H5Sget_simple_extent_ndims(space) != 1)
        r.fail("dataset '" + name + "' is not a list of strings");
      const hssize_t n = H5Sget_simple_extent_npoints(space);
      if (n < 0 || static_cast<std::size_t>(n) > r.size_limit)
        r.fail("dataset '" + name + "' has a bad size");
      Id                       type(text_type(), H5Tclose, what);
      std::vector<char *>      pointers(static_cast<std::size_t>(n), nullptr);
      std::vector<std::string> values;
      if (n > 0)
        {
          check(
            H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()),
            what);
          for (const char *p : pointers)
            values.emplace_back(p == nullptr ? "" : p);
          reclaim(type, space, pointers.data());
        }
      return values;
    }

    /// Names of the links in a group, in name order.
    std::vector<std::string>
    link_names(const Reader &r, const hid_t group)
    {
      std::vector<std::string> names;
      hsize_t                  index  = 0;
      const herr_t             status = H5Literate(
        group,
        H5_INDEX_NAME,
        H5_ITER_INC,
        &index,
        [](hid_t, const char *name, const H5L_info_t *, void *data) {
          static_cast<std::vector<std::string> *>(data)->emplace_back(name);
          return herr_t(0);
        },
        &names);
      if (status < 0)
        r.fail("cannot list a group (" + hdf5_message() + ")");
      return names;
    }

    // ------------------------------------------------------------------
    // Files: built in memory, written whole, renamed into place.

    /// A name for an in-memory file that no file on disk can have.
    std::string
    memory_name()
    {
      static unsigned long counter = 0;
      return "/dev/null/demfem-memory-image-" + std::to_string(++counter);
    }

    /// A file image built by `fill` with the core driver (nothing touches
    /// the disk).
    std::vector<unsigned char>
    build_image(const std::string                &name,
                const hsize_t                     user_block,
                const std::function<void(hid_t)> &fill)
    {
      const std::string what = "building '" + name + "' in memory";
      Id                access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, what);
      check(H5Pset_fapl_core(access, 1 << 20, false), what);
      check(H5Pset_fclose_degree(access, H5F_CLOSE_STRONG), what);
      Id create(untimed(H5P_FILE_CREATE), H5Pclose, what);
      if (user_block > 0)
        check(H5Pset_userblock(create, user_block), what);
      Id file(H5Fcreate(memory_name().c_str(), H5F_ACC_TRUNC, create, access),
              H5Fclose,
              what);
      fill(file);
      check(H5Fflush(file, H5F_SCOPE_GLOBAL), what);
      const ssize_t size = H5Fget_file_image(file, nullptr, 0);
      if (size <= 0)
        throw Error(what + " failed (" + hdf5_message() + ")");
      std::vector<unsigned char> image(static_cast<std::size_t>(size));
      if (H5Fget_file_image(file, image.data(), image.size()) != size)
        throw Error(what + " failed (" + hdf5_message() + ")");
      return image;
    }

    /// Opens a file image read-only (the core driver keeps its own copy);
    /// dem::Error naming `path` if HDF5 refuses it.
    hid_t
    open_image(const std::vector<unsigned char> &image,
               const std::string                &path,
               const std::string                &what)
    {
      const std::string where = what + " '" + path + "'";
      Id                access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, where);
      check(H5Pset_fapl_core(access, 1 << 20, false), where);
      check(H5Pset_fclose_degree(access, H5F_CLOSE_STRONG), where);
      check(H5Pset_file_image(access,
                              const_cast<unsigned char *>(image.data()),
                              image.size()),
            where);
      // The core driver refuses to open an image under the name of a file
      // that exists: give it one that cannot.
      const hid_t file = H5Fopen(memory_name().c_str(), H5F_ACC_RDONLY, access);
      if (file < 0)
        throw Error(where + " cannot be read (" + hdf5_message() + ")");
      return file;
    }

    std::string
    error_text(const int error)
    {
      std::string text = std::strerror(error);
      if (error == ENOSPC || error == EFBIG || error == EDQUOT)
        text += " (disk full or file size limit)";
      return text;
    }

    /// Writes `data` to a new file `path` (replacing one there), synced if
    /// `durable`; on failure the file is removed and dem::Error thrown.
    void
    write_whole_file(const std::string   &path,
                     const unsigned char *data,
                     const std::size_t    size,
                     const bool           durable,
                     const std::string   &what)
    {
      const int fd =
        ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0)
        throw Error("cannot create " + what + " '" + path +
                    "': " + error_text(errno));
      int         error = 0;
      std::size_t done  = 0;
      while (done < size)
        {
          const ssize_t n = ::write(fd, data + done, size - done);
          if (n < 0 && errno == EINTR)
            continue;
          if (n <= 0)
            {
              error = n < 0 ? errno : EIO;
              break;
            }
          done += static_cast<std::size_t>(n);
        }
      if (error == 0 && durable && ::fsync(fd) != 0)
        error = errno;
      if (::close(fd) != 0 && error == 0)
        error = errno;
      if (error != 0)
        {
          ::unlink(path.c_str());
          throw Error("writing " + what + " '" + path +
                      "' failed: " + error_text(error));
        }
    }

    void
    sync_directory(const std::string &file)
    {
      const std::string directory =
        std::filesystem::path(file).parent_path().string();
      const int fd = ::open(directory.empty() ? "." : directory.c_str(),
                            O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd >= 0)
        {
          ::fsync(fd); // not every file system supports it; best effort
          ::close(fd);
        }
    }

    /// Moves `temporary` to `path`; on failure removes it and throws.
    void
    install(const std::string &temporary,
            const std::string &path,
            const std::string &what)
    {
      if (std::rename(temporary.c_str(), path.c_str()) != 0)
        {
          const int error = errno;
          ::unlink(temporary.c_str());
          throw Error("cannot rename '" + temporary + "' to " + what + " '" +
                      path + "': " + std::strerror(error));
        }
    }

    /// An output file, complete or absent: `<path>.part`, then renamed.
    void
    write_atomically(const std::string                &path,
                     const std::vector<unsigned char> &data,
                     const std::string                &what)
    {
      const std::string temporary = path + ".part";
      write_whole_file(temporary, data.data(), data.size(), false, what);
      install(temporary, path, what);
    }

    /// The bytes of a regular file; dem::Error naming it otherwise.
    std::vector<unsigned char>
    read_whole_file(const std::string &path,
                    const std::string &what,
                    const std::size_t  limit = static_cast<std::size_t>(-1))
    {
      const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0)
        throw Error(what + " '" + path +
                    "' cannot be opened: " + std::strerror(errno));
      struct stat status;
      if (::fstat(fd, &status) != 0 || !S_ISREG(status.st_mode))
        {
          ::close(fd);
          throw Error(what + " '" + path + "' is not a regular file");
        }
      std::vector<unsigned char> data;
      unsigned char              buffer[1 << 16];
      while (data.size() < limit)
        {
          const ssize_t n =
            ::read(fd,
                   buffer,
                   std::min<std::size_t>(sizeof(buffer), limit - data.size()));
          if (n < 0 && errno == EINTR)
            continue;
          if (n < 0)
            {
              const int error = errno;
              ::close(fd);
              throw Error("reading " + what + " '" + path +
                          "' failed: " + std::strerror(error));
            }
          if (n == 0)
            break;
          data.insert(data.end(), buffer, buffer + n);
        }
      ::close(fd);
      return data;
    }

    /// Opens an HDF5 file read from disk; dem::Error if it is not one.
    hid_t
    open_hdf5_image(const std::vector<unsigned char> &image,
                    const std::string                &path,
                    const std::string                &what)
    {
      if (image.size() < 8 ||
          std::memcmp(image.data(), "\211HDF\r\n\032\n", 8) != 0)
        throw Error(what + " '" + path + "' is not an HDF5 file");
      return open_image(image, path, what);
    }

    // ------------------------------------------------------------------
    // Checkpoints.

    constexpr const char   *checkpoint_format  = "demfem checkpoint";
    constexpr std::int64_t  checkpoint_version = 1;
    constexpr std::size_t   header_size        = 512;
    constexpr std::uint64_t fnv_offset         = 14695981039346656037ull;
    constexpr std::uint64_t fnv_prime          = 1099511628211ull;

    std::uint64_t
    fnv1a(const unsigned char *data, const std::size_t size)
    {
      std::uint64_t hash = fnv_offset;
      for (std::size_t k = 0; k < size; ++k)
        {
          hash ^= data[k];
          hash *= fnv_prime;
        }
      return hash;
    }

    /// The user-block text: format, size of the file, checksum of the rest.
    std::string
    checkpoint_header(const std::uint64_t size, const std::uint64_t hash)
    {
      char text[header_size];
      std::snprintf(text,
                    sizeof(text),
                    "%s %lld\nbytes %llu\nfnv1a64 %016llx\n",
                    checkpoint_format,
                    static_cast<long long>(checkpoint_version),
                    static_cast<unsigned long long>(size),
                    static_cast<unsigned long long>(hash));
      std::string header(text);
      header.resize(header_size, '\0');
      return header;
    }

    /// The file size and checksum the header of a checkpoint states;
    /// dem::Error if it has none or a bad one. Needs the first 512 bytes.
    std::pair<std::uint64_t, std::uint64_t>
    checkpoint_header_values(const std::vector<unsigned char> &image,
                             const std::string                &path)
    {
      const std::string where  = "checkpoint '" + path + "'";
      const std::string prefix = std::string(checkpoint_format) + " ";
      if (image.empty())
        throw Error(where + " is empty");
      if (image.size() < prefix.size() ||
          std::memcmp(image.data(), prefix.data(), prefix.size()) != 0)
        throw Error(
          where + " is not a demfem checkpoint (" +
          (image.size() >= 8 && std::memcmp(image.data(), "\211HDF", 4) == 0 ?
             "an HDF5 file without the checkpoint header" :
             "no checkpoint header") +
          ")");
      if (image.size() < header_size)
        throw Error(where + " is truncated (" + std::to_string(image.size()) +
                    " bytes, shorter than its header)");
      std::string text(reinterpret_cast<const char *>(image.data()),
                       header_size - 1);
      text.resize(std::strlen(text.c_str()));
      long long          version = 0;
      unsigned long long size = 0, hash = 0;
      if (std::sscanf(text.c_str() + prefix.size(),
                      "%lld\nbytes %llu\nfnv1a64 %llx\n",
                      &version,
                      &size,
                      &hash) != 3 ||
          checkpoint_header(size, hash)
              .compare(0,
                       header_size,
                       reinterpret_cast<const char *>(image.data()),
                       header_size) != 0)
        {
          if (version != checkpoint_version && version > 0)
            throw Error(where + " has format version " +
                        std::to_string(version) + "; this demfem reads " +
                        std::to_string(checkpoint_version));
          throw Error(where + " is corrupt (bad header)");
        }
      return {size, hash};
    }

    /// Checks the header, the size and the checksum of a checkpoint.
    void
    verify_checkpoint_image(const std::vector<unsigned char> &image,
                            const std::string                &path)
    {
      const std::string where = "checkpoint '" + path + "'";
      const auto [size, hash] = checkpoint_header_values(image, path);
      if (image.size() < size)
        throw Error(where + " is truncated (" + std::to_string(image.size()) +
                    " of " + std::to_string(size) + " bytes)");
      if (image.size() > size)
        throw Error(where + " is corrupt (" + std::to_string(image.size()) +
                    " bytes, the header says " + std::to_string(size) + ")");
      if (fnv1a(image.data() + header_size, image.size() - header_size) != hash)
        throw Error(where + " is corrupt (checksum mismatch)");
    }

    template <typename T>
    using ParticleField =
      std::pair<const char *, std::vector<T> ParticleStore::*>;

    const ParticleField<double> particle_doubles[] = {
      {"x", &ParticleStore::x},
      {"y", &ParticleStore::y},
      {"theta", &ParticleStore::theta},
      {"vx", &ParticleStore::vx},
      {"vy", &ParticleStore::vy},
      {"omega", &ParticleStore::omega},
      {"fx", &ParticleStore::fx},
      {"fy", &ParticleStore::fy},
      {"torque", &ParticleStore::torque},
      {"mass", &ParticleStore::mass},
      {"inv_mass", &ParticleStore::inv_mass},
      {"inertia", &ParticleStore::inertia},
      {"inv_inertia", &ParticleStore::inv_inertia},
      {"radius", &ParticleStore::radius},
      {"semi_major", &ParticleStore::semi_major},
      {"semi_minor", &ParticleStore::semi_minor},
      {"axis_x", &ParticleStore::axis_x},
      {"axis_y", &ParticleStore::axis_y}};

    const ParticleField<std::uint32_t> particle_integers[] =
      {{"material", &ParticleStore::material}, {"id", &ParticleStore::id}};

    template <typename T>
    using StateField = std::pair<const char *, std::vector<T> SystemState::*>;

    const StateField<double> state_doubles[] = {
      {"reference_x", &SystemState::reference_x},
      {"reference_y", &SystemState::reference_y},
      {"pair_displacement", &SystemState::pair_displacement},
      {"wall_pair_displacement", &SystemState::wall_pair_displacement},
      {"wall_contact_stiffness", &SystemState::wall_contact_stiffness}};

    const StateField<std::uint32_t> state_integers[] = {
      {"pair_i", &SystemState::pair_i},
      {"pair_j", &SystemState::pair_j},
      {"wall_pair_particle", &SystemState::wall_pair_particle},
      {"wall_pair_wall", &SystemState::wall_pair_wall},
      {"wall_pair_segment", &SystemState::wall_pair_segment},
      {"wall_n_contacts", &SystemState::wall_n_contacts}};

    const StateField<std::uint8_t> state_flags[] = {
      {"pair_touching", &SystemState::pair_touching},
      {"wall_pair_touching", &SystemState::wall_pair_touching}};

    const StateField<Vec2> state_points[] = {
      {"pair_normal", &SystemState::pair_normal},
      {"wall_pair_normal", &SystemState::wall_pair_normal},
      {"wall_forces", &SystemState::wall_forces}};

    const StateField<std::vector<Vec2>> state_point_lists[] = {
      {"wall_points", &SystemState::wall_points},
      {"wall_velocities", &SystemState::wall_velocities},
      {"wall_reference_points", &SystemState::wall_reference_points},
      {"wall_segment_forces", &SystemState::wall_segment_forces}};

    /// The sizes and indices of a state agree with one another.
    void
    check_state_consistency(const SystemState &s, const std::string &where)
    {
      const ParticleStore &p    = s.particles;
      const std::size_t    n    = p.x.size();
      auto                 fail = [&](const std::string &what) {
        throw Error(where + ": inconsistent DEM state: " + what);
      };
      for (const auto &[name, member] : particle_doubles)
        if ((p.*member).size() != n)
          fail(std::string("particle array '") + name + "' has " +
               std::to_string((p.*member).size()) + " entries, x has " +
               std::to_string(n));
      for (const auto &[name, member] : particle_integers)
        if ((p.*member).size() != n)
          fail(std::string("particle array '") + name + "' has " +
               std::to_string((p.*member).size()) + " entries, x has " +
               std::to_string(n));
      if (p.shape.size() != n)
        fail("particle array 'shape' has the wrong length");
      for (const Shape shape : p.shape)
        if (shape != Shape::disk && shape != Shape::ellipse)
          fail("a particle shape is neither 0 (disk) nor 1 (ellipse)");
      std::vector<bool> seen(n, false);
      for (const std::uint32_t id : p.id)
        {
          if (id >= n || seen[id])
            fail("particle ids are not a permutation of 0.." +
                 std::to_string(n) + "-1");
          seen[id] = true;
        }
      if (s.reference_x.size() != n || s.reference_y.size() != n)
        fail("reference positions do not match the particle count");

      const std::size_t n_walls = s.wall_points.size();
      if (s.wall_velocities.size() != n_walls ||
          (!s.wall_reference_points.empty() &&
           s.wall_reference_points.size() != n_walls))
        fail("wall point, velocity and reference lists differ in length");
      for (const std::size_t size : {s.wall_forces.size(),
                                     s.wall_segment_forces.size(),
                                     s.wall_contact_stiffness.size(),
                                     s.wall_n_contacts.size(),
                                     s.wall_contacts.size()})
        if (size != n_walls && size != 0)
          fail("the wall results do not match the wall count");
      for (std::size_t w = 0; w < n_walls; ++w)
        if (s.wall_velocities[w].size() != s.wall_points[w].size() ||
            (!s.wall_reference_points.empty() &&
             s.wall_reference_points[w].size() != s.wall_points[w].size()))
          fail("wall " + std::to_string(w) +
               ": point, velocity and reference counts differ");

      const std::size_t n_pairs = s.pair_i.size();
      if (s.pair_j.size() != n_pairs || s.pair_displacement.size() != n_pairs ||
          s.pair_normal.size() != n_pairs || s.pair_touching.size() != n_pairs)
        fail("the pair arrays differ in length");
      for (std::size_t k = 0; k < n_pairs; ++k)
        if (s.pair_i[k] >= n || s.pair_j[k] >= n || s.pair_touching[k] > 1)
          fail("pair " + std::to_string(k) +
               " has a particle index out of range");

      const std::size_t n_wall_pairs = s.wall_pair_particle.size();
      if (s.wall_pair_wall.size() != n_wall_pairs ||
          s.wall_pair_segment.size() != n_wall_pairs ||
          s.wall_pair_displacement.size() != n_wall_pairs ||
          s.wall_pair_normal.size() != n_wall_pairs ||
          s.wall_pair_touching.size() != n_wall_pairs)
        fail("the wall pair arrays differ in length");
      for (std::size_t k = 0; k < n_wall_pairs; ++k)
        if (s.wall_pair_particle[k] >= n || s.wall_pair_wall[k] >= n_walls ||
            s.wall_pair_segment[k] >=
              s.wall_points[s.wall_pair_wall[k]].size() ||
            s.wall_pair_touching[k] > 1)
          fail("wall pair " + std::to_string(k) + " has an index out of range");
    }

    void
    check_name(const std::string &name, const std::string &kind)
    {
      if (name.empty() || name == "." || name.find('/') != std::string::npos)
        throw Error("checkpoint " + kind + " name '" + name +
                    "' is not allowed (it must be non-empty, without '/' and "
                    "other than '.')");
    }

    void
    write_state(const hid_t file, const SystemState &s)
    {
      Id state(create_group(file, "state"), H5Gclose, "state");
      Id group(create_group(state, "particles"), H5Gclose, "state/particles");
      const ParticleStore &p = s.particles;
      for (const auto &[name, member] : particle_doubles)
        write_vector(group, name, p.*member);
      for (const auto &[name, member] : particle_integers)
        write_vector(group, name, p.*member);
      std::vector<std::uint8_t> shape(p.shape.size());
      for (std::size_t k = 0; k < shape.size(); ++k)
        shape[k] = static_cast<std::uint8_t>(p.shape[k]);
      write_vector(group, "shape", shape);

      write_scalar(state, "step_count", s.step_count);
      write_scalar(state, "start_time", s.start_time);
      write_scalar(state, "n_rebuilds", s.n_rebuilds);
      for (const auto &[name, member] : state_doubles)
        write_vector(state, name, s.*member);
      for (const auto &[name, member] : state_integers)
        write_vector(state, name, s.*member);
      for (const auto &[name, member] : state_flags)
        write_vector(state, name, s.*member);
      for (const auto &[name, member] : state_points)
        write_points(state, name, s.*member);
      for (const auto &[name, member] : state_point_lists)
        write_point_lists(state, name, s.*member);
      // The recorded wall contacts, flattened: per wall a count, per contact
      // the segment, the particle id and (t, point, force).
      std::vector<std::uint32_t> counts, segments, ids;
      std::vector<double>        values;
      for (const std::vector<WallContact> &contacts : s.wall_contacts)
        {
          counts.push_back(static_cast<std::uint32_t>(contacts.size()));
          for (const WallContact &c : contacts)
            {
              segments.push_back(c.segment);
              ids.push_back(c.particle_id);
              values.insert(values.end(),
                            {c.t, c.point.x, c.point.y, c.force.x, c.force.y});
            }
        }
      write_vector(state, "wall_contact_counts", counts);
      write_vector(state, "wall_contact_segments", segments);
      write_vector(state, "wall_contact_ids", ids);
      write_vector(state, "wall_contact_values", values);
    }

    SystemState
    read_state(const Reader &r)
    {
      Id             state(open_group(r, r.file, "state"), H5Gclose, "state");
      Id             group(open_group(r, state, "particles"), H5Gclose, "p");
      SystemState    s;
      ParticleStore &p = s.particles;
      for (const auto &[name, member] : particle_doubles)
        p.*member = read_vector<double>(r, group, name);
      for (const auto &[name, member] : particle_integers)
        p.*member = read_vector<std::uint32_t>(r, group, name);
      for (const std::uint8_t shape :
           read_vector<std::uint8_t>(r, group, "shape"))
        {
          if (shape > 1)
            r.fail("particle shape " + std::to_string(shape) +
                   " is neither 0 (disk) nor 1 (ellipse)");
          p.shape.push_back(static_cast<Shape>(shape));
        }

      s.step_count = read_scalar<std::uint64_t>(r, state, "step_count");
      s.start_time = read_scalar<double>(r, state, "start_time");
      s.n_rebuilds = read_scalar<std::uint64_t>(r, state, "n_rebuilds");
      for (const auto &[name, member] : state_doubles)
        s.*member = read_vector<double>(r, state, name);
      for (const auto &[name, member] : state_integers)
        s.*member = read_vector<std::uint32_t>(r, state, name);
      for (const auto &[name, member] : state_flags)
        s.*member = read_vector<std::uint8_t>(r, state, name);
      for (const auto &[name, member] : state_points)
        s.*member = read_points(r, state, name);
      for (const auto &[name, member] : state_point_lists)
        s.*member = read_point_lists(r, state, name);
      const auto counts =
        read_vector<std::uint32_t>(r, state, "wall_contact_counts");
      const auto segments =
        read_vector<std::uint32_t>(r, state, "wall_contact_segments");
      const auto ids = read_vector<std::uint32_t>(r, state, "wall_contact_ids");
      const auto values = read_vector<double>(r, state, "wall_contact_values");
      std::size_t total = 0;
      for (const std::uint32_t n : counts)
        total += n;
      if (segments.size() != total || ids.size() != total ||
          values.size() != 5 * total)
        r.fail("the recorded wall contacts are inconsistent");
      std::size_t k = 0;
      for (const std::uint32_t n : counts)
        {
          std::vector<WallContact> contacts(n);
          for (WallContact &c : contacts)
            {
              c.segment     = segments[k];
              c.particle_id = ids[k];
              c.t           = values[5 * k];
              c.point       = {values[5 * k + 1], values[5 * k + 2]};
              c.force       = {values[5 * k + 3], values[5 * k + 4]};
              ++k;
            }
          s.wall_contacts.push_back(std::move(contacts));
        }
      check_state_consistency(s, r.where);
      return s;
    }

    std::vector<unsigned char>
    checkpoint_image(const std::string &path, const Checkpoint &c)
    {
      check_state_consistency(c.state, "checkpoint '" + path + "'");
      for (const auto &entry : c.reals)
        check_name(entry.first, "real");
      for (const auto &entry : c.integers)
        check_name(entry.first, "integer");
      for (const auto &entry : c.strings)
        check_name(entry.first, "string");

      Library                    library;
      std::vector<unsigned char> image =
        build_image(path, header_size, [&](const hid_t file) {
          write_string_attribute(file, "format", checkpoint_format);
          write_integer_attribute(file, "version", checkpoint_version);
          write_state(file, c.state);
          Id links(utf8_links(), H5Pclose, "link properties");
          Id reals(create_group(file, "reals"), H5Gclose, "reals");
          for (const auto &[name, values] : c.reals)
            write_vector(reals, name, values, links);
          Id integers(create_group(file, "integers"), H5Gclose, "integers");
          for (const auto &[name, values] : c.integers)
            write_vector(integers, name, values, links);
          Id strings(create_group(file, "strings"), H5Gclose, "strings");
          for (const auto &[name, text] : c.strings)
            write_dataset(strings,
                          name,
                          reinterpret_cast<const std::uint8_t *>(text.data()),
                          {text.size()},
                          links);
        });
      // The core driver's image starts at the superblock (whose base
      // address counts the user block): the file is the header, then it.
      const std::string header =
        checkpoint_header(header_size + image.size(),
                          fnv1a(image.data(), image.size()));
      image.insert(image.begin(), header.begin(), header.end());
      return image;
    }

    Checkpoint
    parse_checkpoint(const std::vector<unsigned char> &bytes,
                     const std::string                &path)
    {
      verify_checkpoint_image(bytes, path);
      const std::vector<unsigned char> image(bytes.begin() + header_size,
                                             bytes.end());
      Library                          library;
      const Reader probe{-1, "checkpoint '" + path + "'", image.size()};
      Id file(open_image(image, path, "checkpoint"), H5Fclose, probe.where);
      const Reader r{file, probe.where, image.size()};
      if (read_string_attribute(r, file, "format") != checkpoint_format ||
          read_integer_attribute(r, file, "version") != checkpoint_version)
        r.fail("not a demfem checkpoint of version " +
               std::to_string(checkpoint_version));
      Checkpoint c;
      c.state = read_state(r);
      Id reals(open_group(r, file, "reals"), H5Gclose, "reals");
      for (const std::string &name : link_names(r, reals))
        c.reals[name] = read_vector<double>(r, reals, name);
      Id integers(open_group(r, file, "integers"), H5Gclose, "integers");
      for (const std::string &name : link_names(r, integers))
        c.integers[name] = read_vector<std::uint64_t>(r, integers, name);
      Id strings(open_group(r, file, "strings"), H5Gclose, "strings");
      for (const std::string &name : link_names(r, strings))
        {
          const std::vector<std::uint8_t> bytes =
            read_vector<std::uint8_t>(r, strings, name);
          c.strings[name].assign(bytes.begin(), bytes.end());
        }
      return c;
    }

    /// Runs `f`, turning any exception other than dem::Error (bad_alloc, …)
    /// into one naming the file.
    template <typename F>
    auto
    guarded(const std::string &what, const std::string &path, F &&f)
      -> decltype(f())
    {
      try
        {
          return f();
        }
      catch (const Error &)
        {
          throw;
        }
      catch (const std::exception &e)
        {
          throw Error(what + " '" + path + "': " + e.what());
        }
    }

    // ------------------------------------------------------------------
    // Snapshots.

    constexpr const char *snapshot_format = "demfem particle snapshot";

    bool
    valid_basename(const std::string &name)
    {
      if (name.empty() || name == "." || name == "..")
        return false;
      for (const char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' ||
              c == '_' || c == '-'))
          return false;
      return true;
    }

    std::string
    xml_escape(const std::string &text)
    {
      std::string out;
      for (const char c : text)
        switch (c)
          {
            case '&':
              out += "&amp;";
              break;
            case '<':
              out += "&lt;";
              break;
            case '>':
              out += "&gt;";
              break;
            case '"':
              out += "&quot;";
              break;
            default:
              out += c;
          }
      return out;
    }

    /// The per-particle arrays of a snapshot, in the XDMF attribute order.
    struct SnapshotAttribute
    {
      const char *name;    // attribute name in ParaView
      const char *dataset; // under /particles
      bool        vector;  // n × 3
      const char *number_type;
      int         precision;
    };

    const SnapshotAttribute snapshot_attributes[] = {
      {"id", "id", false, "UInt", 4},
      {"shape", "shape", false, "UChar", 1},
      {"material", "material", false, "UInt", 4},
      {"theta", "theta", false, "Float", 8},
      {"a", "semi_major", false, "Float", 8},
      {"b", "semi_minor", false, "Float", 8},
      {"velocity", "velocity", true, "Float", 8},
      {"angular_velocity", "angular_velocity", false, "Float", 8},
      {"force", "force", true, "Float", 8},
      {"torque", "torque", false, "Float", 8},
      {"contact_force", "contact_force", false, "Float", 8}};

    std::vector<unsigned char>
    snapshot_image(const std::string &path,
                   const System      &system,
                   const double       time,
                   const unsigned int vertices)
    {
      const ParticleStore             &s     = system.particles();
      const std::vector<std::uint32_t> order = s.index_by_id();
      const std::vector<double> contact = system.contact_force_magnitudes();
      const std::size_t         n       = s.size();
      if (static_cast<double>(n) * vertices >
          static_cast<double>(std::numeric_limits<std::int32_t>::max()))
        throw Error("snapshot '" + path + "': too many particles");

      std::vector<double> position(3 * n), velocity(3 * n), force(3 * n);
      std::vector<double> theta(n), a(n), b(n), omega(n), torque(n),
        contact_force(n);
      std::vector<std::uint32_t> id(n), material(n);
      std::vector<std::uint8_t>  shape(n);
      std::vector<double>        outline(3 * n * vertices, 0.0);
      std::vector<std::int32_t>  connectivity(n * vertices);
      std::vector<std::int32_t>  vertex(n);
      for (std::size_t k = 0; k < n; ++k)
        {
          const std::size_t i = order[k];
          position[3 * k]     = s.x[i];
          position[3 * k + 1] = s.y[i];
          position[3 * k + 2] = 0;
          velocity[3 * k]     = s.vx[i];
          velocity[3 * k + 1] = s.vy[i];
          velocity[3 * k + 2] = 0;
          force[3 * k]        = s.fx[i];
          force[3 * k + 1]    = s.fy[i];
          force[3 * k + 2]    = 0;
          theta[k]            = s.theta[i];
          a[k]                = s.semi_major[i];
          b[k]                = s.semi_minor[i];
          omega[k]            = s.omega[i];
          torque[k]           = s.torque[i];
          contact_force[k]    = i < contact.size() ? contact[i] : 0.0;
          id[k]               = s.id[i];
          material[k]         = s.material[i];
          shape[k]            = static_cast<std::uint8_t>(s.shape[i]);
          vertex[k]           = static_cast<std::int32_t>(k);
          // The outline: x = c + a cos(t) e1 + b sin(t) e2, e1 at θ.
          const double c  = portable::cos(s.theta[i]),
                       sn = portable::sin(s.theta[i]);
          for (unsigned int v = 0; v < vertices; ++v)
            {
              const double      t = 2.0 * M_PI * v / vertices;
              const double      u = a[k] * portable::cos(t);
              const double      w = b[k] * portable::sin(t);
              const std::size_t q = k * vertices + v;
              outline[3 * q]      = s.x[i] + c * u - sn * w;
              outline[3 * q + 1]  = s.y[i] + sn * u + c * w;
              connectivity[q]     = static_cast<std::int32_t>(q);
            }
        }

      std::vector<double>        wall_points, wall_force;
      std::vector<std::int32_t>  wall_connectivity;
      std::vector<std::uint32_t> wall_index;
      for (std::size_t w = 0; w < system.walls().size(); ++w)
        {
          const Wall &wall  = system.walls()[w];
          const auto  first = static_cast<std::int32_t>(wall_points.size() / 3);
          for (const Vec2 &p : wall.points)
            wall_points.insert(wall_points.end(), {p.x, p.y, 0.0});
          for (std::size_t k = 0; k < wall.n_segments(); ++k)
            {
              wall_connectivity.push_back(first + static_cast<std::int32_t>(k));
              wall_connectivity.push_back(
                first +
                static_cast<std::int32_t>((k + 1) % wall.points.size()));
              wall_index.push_back(static_cast<std::uint32_t>(w));
              const Vec2 f = k < wall.segment_forces.size() ?
                               wall.segment_forces[k] :
                               Vec2{};
              wall_force.insert(wall_force.end(), {f.x, f.y, 0.0});
            }
        }

      Library library;
      return build_image(path, 0, [&](const hid_t file) {
        write_string_attribute(file, "format", snapshot_format);
        write_integer_attribute(file, "version", 1);
        write_integer_attribute(file, "vertices_per_particle", vertices);
        write_scalar(file, "time", time);
        {
          Id g(create_group(file, "particles"), H5Gclose, "particles");
          write_dataset(g, "position", position.data(), {n, 3});
          write_vector(g, "vertex", vertex);
          write_vector(g, "id", id);
          write_vector(g, "shape", shape);
          write_vector(g, "material", material);
          write_vector(g, "theta", theta);
          write_vector(g, "semi_major", a);
          write_vector(g, "semi_minor", b);
          write_dataset(g, "velocity", velocity.data(), {n, 3});
          write_vector(g, "angular_velocity", omega);
          write_dataset(g, "force", force.data(), {n, 3});
          write_vector(g, "torque", torque);
          write_vector(g, "contact_force", contact_force);
        }
        {
          Id g(create_group(file, "outline"), H5Gclose, "outline");
          write_dataset(g, "points", outline.data(), {n * vertices, 3});
          write_dataset(g, "connectivity", connectivity.data(), {n, vertices});
        }
        {
          Id                g(create_group(file, "walls"), H5Gclose, "walls");
          const std::size_t segments = wall_index.size();
          write_dataset(g,
                        "points",
                        wall_points.data(),
                        {wall_points.size() / 3, 3});
          write_dataset(g,
                        "connectivity",
                        wall_connectivity.data(),
                        {segments, 2});
          write_vector(g, "wall", wall_index);
          write_dataset(g, "force", wall_force.data(), {segments, 3});
        }
      });
    }

    std::string
    number(const double value)
    {
      char text[32];
      std::snprintf(text, sizeof(text), "%.17g", value);
      return text;
    }

    std::string
    data_item(const std::string &file,
              const std::string &dataset,
              const std::string &dimensions,
              const char        *number_type,
              const int          precision)
    {
      return "<DataItem Dimensions=\"" + dimensions + "\" NumberType=\"" +
             number_type + "\" Precision=\"" + std::to_string(precision) +
             "\" Format=\"HDF\">" + xml_escape(file) + ":" + dataset +
             "</DataItem>";
    }

    /// The per-particle attributes, on the cells of the outlines or on the
    /// points of the centres.
    void
    attributes(std::ostream      &x,
               const std::string &file,
               const std::string &n,
               const char        *center)
    {
      for (const SnapshotAttribute &a : snapshot_attributes)
        x << "          <Attribute Name=\"" << a.name << "\" AttributeType=\""
          << (a.vector ? "Vector" : "Scalar") << "\" Center=\"" << center
          << "\">\n"
          << "            "
          << data_item(file,
                       std::string("/particles/") + a.dataset,
                       a.vector ? n + " 3" : n,
                       a.number_type,
                       a.precision)
          << "\n          </Attribute>\n";
    }
  } // namespace


  // ----------------------------------------------------------------------
  // Checkpoints.

  std::string
  previous_checkpoint_path(const std::string &path)
  {
    return path + ".previous";
  }


  void
  write_checkpoint(const std::string &path, const Checkpoint &checkpoint)
  {
    guarded("writing checkpoint", path, [&]() {
      const std::vector<unsigned char> image =
        checkpoint_image(path, checkpoint);
      const std::string temporary = path + ".part";
      try
        {
          write_whole_file(
            temporary, image.data(), image.size(), true, "checkpoint");
        }
      catch (const Error &e)
        {
          throw Error(std::string(e.what()) + "; '" + path + "' is unchanged");
        }

      // Keep a good checkpoint already there as <path>.previous (by a hard
      // link, so that `path` never disappears; by a copy where links fail).
      struct stat status;
      if (::stat(path.c_str(), &status) == 0 && S_ISREG(status.st_mode))
        {
          std::vector<unsigned char> old;
          bool                       good = true;
          try
            {
              old = read_whole_file(path, "checkpoint");
              verify_checkpoint_image(old, path);
            }
          catch (const Error &)
            {
              good = false; // a bad file is replaced, not kept
            }
          if (good)
            {
              const std::string previous = previous_checkpoint_path(path);
              const std::string link     = previous + ".part";
              ::unlink(link.c_str());
              try
                {
                  if (::link(path.c_str(), link.c_str()) != 0)
                    write_whole_file(
                      link, old.data(), old.size(), true, "checkpoint");
                  install(link, previous, "checkpoint");
                }
              catch (const Error &)
                {
                  ::unlink(temporary.c_str());
                  throw;
                }
            }
        }
      install(temporary, path, "checkpoint");
      sync_directory(path);
    });
  }


  Checkpoint
  read_checkpoint(const std::string &path)
  {
    return guarded("reading checkpoint", path, [&]() {
      // The header first: a foreign or damaged file is refused before it is
      // read whole.
      const std::uint64_t size =
        checkpoint_header_values(
          read_whole_file(path, "checkpoint", header_size), path)
          .first;
      std::error_code      error;
      const std::uintmax_t actual = std::filesystem::file_size(path, error);
      if (!error && actual > size)
        throw Error("checkpoint '" + path + "' is corrupt (" +
                    std::to_string(actual) + " bytes, the header says " +
                    std::to_string(size) + ")");
      return parse_checkpoint(read_whole_file(path, "checkpoint"), path);
    });
  }


  Checkpoint
  read_latest_checkpoint(const std::string &path, std::string *used_path)
  {
    try
      {
        Checkpoint c = read_checkpoint(path);
        if (used_path != nullptr)
          *used_path = path;
        return c;
      }
    catch (const Error &first)
      {
        const std::string previous = previous_checkpoint_path(path);
        try
          {
            Checkpoint c = read_checkpoint(previous);
            if (used_path != nullptr)
              *used_path = previous;
            return c;
          }
        catch (const Error &second)
          {
            throw Error(std::string("no good checkpoint: ") + first.what() +
                        "; " + second.what());
          }
      }
  }


  void
  check_state_fits(const System      &system,
                   const SystemState &state,
                   const std::string &where)
  {
    check_state_consistency(state, where);
    auto fail = [&](const std::string &what) {
      throw Error(where +
                  ": the saved DEM state does not fit this scene: " + what);
    };
    const std::size_t n = system.particles().size();
    if (state.particles.size() != n)
      fail(std::to_string(state.particles.size()) + " particles saved, " +
           std::to_string(n) + " in the scene");
    if (state.wall_points.size() != system.walls().size())
      fail(std::to_string(state.wall_points.size()) + " walls saved, " +
           std::to_string(system.walls().size()) + " in the scene");
    for (std::size_t w = 0; w < system.walls().size(); ++w)
      if (state.wall_points[w].size() != system.walls()[w].points.size())
        fail("wall " + std::to_string(w) + " has " +
             std::to_string(state.wall_points[w].size()) + " points saved, " +
             std::to_string(system.walls()[w].points.size()) + " in the scene");
    if (state.wall_reference_points.size() != system.walls().size())
      fail("the wall reference points are missing");
    for (std::size_t w = 0; w < system.walls().size(); ++w)
      if (system.walls()[w].n_segments() > 0)
        for (std::size_t k = 0; k < state.wall_pair_wall.size(); ++k)
          if (state.wall_pair_wall[k] == w &&
              state.wall_pair_segment[k] >= system.walls()[w].n_segments())
            fail("a wall contact refers to a segment the wall does not have");
    for (const std::uint32_t m : state.particles.material)
      if (m >= system.materials().size())
        fail("material " + std::to_string(m) + " is not defined (" +
             std::to_string(system.materials().size()) + " materials)");
  }


  // ----------------------------------------------------------------------
  // Snapshots.

  SnapshotSeries::SnapshotSeries(std::string        directory_,
                                 std::string        basename_,
                                 const unsigned int vertices_per_particle)
    : directory(std::move(directory_))
    , basename(std::move(basename_))
    , vertices(vertices_per_particle)
  {
    if (!valid_basename(basename))
      throw Error("snapshot name '" + basename +
                  "' is not allowed (letters, digits, '.', '_', '-')");
    if (vertices < 3 || vertices > 1024)
      throw Error("snapshots: " + std::to_string(vertices) +
                  " vertices per particle; allowed 3..1024");
    std::error_code error;
    if (!std::filesystem::is_directory(directory, error))
      throw Error("snapshot directory '" + directory + "' does not exist");
  }


  std::string
  SnapshotSeries::xdmf_path() const
  {
    return directory + "/" + basename + ".xdmf";
  }


  std::string
  SnapshotSeries::snapshot_path(const std::size_t k) const
  {
    char index[32];
    std::snprintf(index, sizeof(index), "_%06zu.h5", k);
    return directory + "/" + basename + index;
  }


  void
  SnapshotSeries::write(const System &system, const double time)
  {
    const std::string path = snapshot_path(entries.size());
    guarded("writing snapshot", path, [&]() {
      write_atomically(path,
                       snapshot_image(path, system, time, vertices),
                       "snapshot");
    });
    std::uint64_t points = 0, segments = 0;
    for (const Wall &wall : system.walls())
      {
        points += wall.points.size();
        segments += wall.n_segments();
      }
    entries.push_back({time, system.particles().size(), points, segments});
    try
      {
        write_xdmf();
      }
    catch (const Error &)
      {
        // Keep the files on disk and the series in step.
        entries.pop_back();
        ::unlink(path.c_str());
        throw;
      }
  }


  void
  SnapshotSeries::resume(const double time)
  {
    entries.clear();
    for (std::size_t k = 0;; ++k)
      {
        const std::string path = snapshot_path(k);
        if (!std::filesystem::exists(path))
          break;
        const std::vector<unsigned char> image =
          read_whole_file(path, "snapshot");
        Library      library;
        Id           file(open_hdf5_image(image, path, "snapshot"),
                H5Fclose,
                "snapshot '" + path + "'");
        const Reader r{file, "snapshot '" + path + "'", image.size()};
        if (read_string_attribute(r, file, "format") != snapshot_format ||
            read_integer_attribute(r, file, "vertices_per_particle") !=
              vertices)
          r.fail("not a snapshot of this series");
        const double t = read_scalar<double>(r, file, "time");
        if (t > time)
          break;
        std::vector<hsize_t> particles, points, segments;
        Id g(open_group(r, file, "particles"), H5Gclose, "particles");
        read_dataset<double>(r, g, "position", particles);
        Id w(open_group(r, file, "walls"), H5Gclose, "walls");
        read_dataset<double>(r, w, "points", points);
        read_dataset<std::int32_t>(r, w, "connectivity", segments);
        if (particles.size() != 2 || points.size() != 2 || segments.size() != 2)
          r.fail("unexpected dataset shapes");
        entries.push_back({t, particles[0], points[0], segments[0]});
      }
    // The snapshots after the checkpoint belong to the run that is redone.
    for (std::size_t k = entries.size();; ++k)
      {
        const std::string path = snapshot_path(k);
        if (!std::filesystem::exists(path))
          break;
        ::unlink(path.c_str());
      }
    write_xdmf();
  }


  void
  SnapshotSeries::write_xdmf() const
  {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n"
         "<!-- demfem particle snapshots: open in ParaView -->\n"
         "<Xdmf Version=\"3.0\">\n"
         "  <Domain>\n"
         "    <Grid Name=\"specimen\" GridType=\"Collection\" "
         "CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < entries.size(); ++k)
      {
        const Entry      &e    = entries[k];
        const std::string file = snapshot_path(k).substr(directory.size() + 1);
        const std::string n    = std::to_string(e.n_particles);
        x << "      <Grid Name=\"snapshot " << k
          << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
          << "        <Time Value=\"" << number(e.time) << "\"/>\n";
        if (e.n_particles > 0)
          {
            const std::string nv = std::to_string(e.n_particles * vertices);
            x << "        <Grid Name=\"particles\" GridType=\"Uniform\">\n"
              << "          <Topology TopologyType=\"Polygon\" "
                 "NumberOfElements=\""
              << n << "\" NodesPerElement=\"" << vertices << "\">\n"
              << "            "
              << data_item(file,
                           "/outline/connectivity",
                           n + " " + std::to_string(vertices),
                           "Int",
                           4)
              << "\n          </Topology>\n"
              << "          <Geometry GeometryType=\"XYZ\">\n"
              << "            "
              << data_item(file, "/outline/points", nv + " 3", "Float", 8)
              << "\n          </Geometry>\n";
            attributes(x, file, n, "Cell");
            x << "        </Grid>\n"
              << "        <Grid Name=\"centres\" GridType=\"Uniform\">\n"
              << "          <Topology TopologyType=\"Polyvertex\" "
                 "NumberOfElements=\""
              << n << "\" NodesPerElement=\"1\">\n"
              << "            "
              << data_item(file, "/particles/vertex", n, "Int", 4)
              << "\n          </Topology>\n"
              << "          <Geometry GeometryType=\"XYZ\">\n"
              << "            "
              << data_item(file, "/particles/position", n + " 3", "Float", 8)
              << "\n          </Geometry>\n";
            attributes(x, file, n, "Node");
            x << "        </Grid>\n";
          }
        if (e.n_wall_segments > 0)
          {
            const std::string s = std::to_string(e.n_wall_segments);
            x << "        <Grid Name=\"walls\" GridType=\"Uniform\">\n"
              << "          <Topology TopologyType=\"Polyline\" "
                 "NumberOfElements=\""
              << s << "\" NodesPerElement=\"2\">\n"
              << "            "
              << data_item(file, "/walls/connectivity", s + " 2", "Int", 4)
              << "\n          </Topology>\n"
              << "          <Geometry GeometryType=\"XYZ\">\n"
              << "            "
              << data_item(file,
                           "/walls/points",
                           std::to_string(e.n_wall_points) + " 3",
                           "Float",
                           8)
              << "\n          </Geometry>\n"
              << "          <Attribute Name=\"wall\" AttributeType=\"Scalar\" "
                 "Center=\"Cell\">\n"
              << "            " << data_item(file, "/walls/wall", s, "UInt", 4)
              << "\n          </Attribute>\n"
              << "          <Attribute Name=\"force\" AttributeType=\"Vector\" "
                 "Center=\"Cell\">\n"
              << "            "
              << data_item(file, "/walls/force", s + " 3", "Float", 8)
              << "\n          </Attribute>\n"
              << "        </Grid>\n";
          }
        x << "      </Grid>\n";
      }
    x << "    </Grid>\n"
         "  </Domain>\n"
         "</Xdmf>\n";
    const std::string text = x.str();
    write_atomically(xdmf_path(),
                     std::vector<unsigned char>(text.begin(), text.end()),
                     "snapshot series");
  }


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
      write_atomically(path, image, "time history");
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
} // namespace dem
