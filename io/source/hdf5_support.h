#ifndef io_hdf5_support_h
#define io_hdf5_support_h

// The HDF5 library as the io writers use it (private to io/): one lock
// around every call, errors as dem::Error with HDF5's own message, typed
// datasets and attributes with every type and shape checked on reading, and
// files built in memory (the core driver) so that they reach the disk whole
// (io/atomic_file.h).

#include <dem/exceptions.h>
#include <dem/vec2.h>

#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace io
{
  namespace hdf5
  {
    using dem::Error;
    using dem::Vec2;

    // ------------------------------------------------------------------
    // The HDF5 library: one lock, no printed error stacks.

    inline std::mutex &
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
    inline std::string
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

    inline void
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
    inline hid_t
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

    inline hid_t
    create_group(const hid_t location, const std::string &name)
    {
      const hid_t properties = untimed(H5P_GROUP_CREATE);
      const hid_t group      = H5Gcreate2(
        location, name.c_str(), H5P_DEFAULT, properties, H5P_DEFAULT);
      H5Pclose(properties);
      return group;
    }

    /// Link creation with UTF-8 names (for the names a protocol chooses).
    inline hid_t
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
    inline void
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
    inline void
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

    inline void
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

    inline void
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
    inline hid_t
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

    inline void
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

    inline void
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

    inline bool
    has_link(const hid_t location, const std::string &name)
    {
      return H5Lexists(location, name.c_str(), H5P_DEFAULT) > 0;
    }

    inline hid_t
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

    inline std::vector<Vec2>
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

    inline std::vector<std::vector<Vec2>>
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

    inline std::string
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

    inline std::int64_t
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
    inline void
    reclaim(const hid_t type, const hid_t space, void *buffer)
    {
#if H5_VERSION_GE(1, 12, 0)
      H5Treclaim(type, space, H5P_DEFAULT, buffer);
#else
      H5Dvlen_reclaim(type, space, H5P_DEFAULT, buffer);
#endif
    }

    inline std::vector<std::string>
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

    inline std::vector<std::string>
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
    inline std::vector<std::string>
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
    inline std::string
    memory_name()
    {
      static unsigned long counter = 0;
      return "/dev/null/demfem-memory-image-" + std::to_string(++counter);
    }

    /// A file image built by `fill` with the core driver (nothing touches
    /// the disk).
    inline std::vector<unsigned char>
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
    inline hid_t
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

    inline hid_t
    open_hdf5_image(const std::vector<unsigned char> &image,
                    const std::string                &path,
                    const std::string                &what)
    {
      if (image.size() < 8 ||
          std::memcmp(image.data(), "\211HDF\r\n\032\n", 8) != 0)
        throw Error(what + " '" + path + "' is not an HDF5 file");
      return open_image(image, path, what);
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
  } // namespace hdf5
} // namespace io

#endif
