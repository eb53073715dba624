#include <dem/exceptions.h>

#include "hdf5_support.h"
#include <io/atomic_file.h>
#include <io/checkpoint.h>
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
  using dem::ParticleStore;
  using dem::Shape;
  using dem::System;
  using dem::SystemState;
  using dem::WallContact;

  // The checkpoint writer names every field: a new field of ParticleStore or
  // SystemState must be added to the tables below (and here).
  static_assert(sizeof(ParticleStore) == 21 * sizeof(std::vector<double>),
                "ParticleStore changed: update the checkpoint tables in "
                "io/source/checkpoint.cc");
  static_assert(sizeof(SystemState) == sizeof(ParticleStore) +
                                         21 * sizeof(std::vector<double>) +
                                         3 * sizeof(std::uint64_t),
                "SystemState changed: update the checkpoint tables in "
                "io/source/checkpoint.cc");

  namespace
  {
    // ------------------------------------------------------------------
    // Checkpoints.

    constexpr const char   *checkpoint_format  = "demfem checkpoint";
    constexpr std::int64_t  checkpoint_version = 3;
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
      Id state(create_group(file, "dem"), H5Gclose, "dem");
      Id group(create_group(state, "particles"), H5Gclose, "dem/particles");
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
      // the segment, the particle id, (t, point, force) and (stiffness,
      // normal).
      std::vector<std::uint32_t> counts, segments, ids;
      std::vector<double>        values, springs;
      for (const std::vector<WallContact> &contacts : s.wall_contacts)
        {
          counts.push_back(static_cast<std::uint32_t>(contacts.size()));
          for (const WallContact &c : contacts)
            {
              segments.push_back(c.segment);
              ids.push_back(c.particle_id);
              values.insert(values.end(),
                            {c.t, c.point.x, c.point.y, c.force.x, c.force.y});
              springs.insert(springs.end(),
                             {c.stiffness, c.normal.x, c.normal.y});
            }
        }
      write_vector(state, "wall_contact_counts", counts);
      write_vector(state, "wall_contact_segments", segments);
      write_vector(state, "wall_contact_ids", ids);
      write_vector(state, "wall_contact_values", values);
      write_vector(state, "wall_contact_springs", springs);
    }

    SystemState
    read_state(const Reader &r)
    {
      Id             state(open_group(r, r.file, "dem"), H5Gclose, "dem");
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
      const auto springs =
        read_vector<double>(r, state, "wall_contact_springs");
      std::size_t total = 0;
      for (const std::uint32_t n : counts)
        total += n;
      if (segments.size() != total || ids.size() != total ||
          values.size() != 5 * total || springs.size() != 3 * total)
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
              c.stiffness   = springs[3 * k];
              c.normal      = {springs[3 * k + 1], springs[3 * k + 2]};
              ++k;
            }
          s.wall_contacts.push_back(std::move(contacts));
        }
      check_state_consistency(s, r.where);
      return s;
    }

    /// The names of a group's datasets and sub-groups, each once.
    void
    check_names(const StateGroup &g, const std::string &where)
    {
      std::set<std::string> seen;
      const auto            take = [&](const std::string &name) {
        check_name(name, "dataset or group");
        if (!seen.insert(name).second)
          throw Error("checkpoint: '" + where + "/" + name +
                      "' is given twice (names are unique within a group)");
      };
      for (const auto &entry : g.reals)
        take(entry.first);
      for (const auto &entry : g.integers)
        take(entry.first);
      for (const auto &entry : g.strings)
        take(entry.first);
      for (const auto &[name, child] : g.groups)
        {
          take(name);
          check_names(child, where + "/" + name);
        }
    }

    void
    write_group(const hid_t location, const StateGroup &g)
    {
      Id links(utf8_links(), H5Pclose, "link properties");
      for (const auto &[name, values] : g.reals)
        write_vector(location, name, values, links);
      for (const auto &[name, values] : g.integers)
        write_vector(location, name, values, links);
      for (const auto &[name, text] : g.strings)
        write_dataset(location,
                      name,
                      reinterpret_cast<const std::uint8_t *>(text.data()),
                      {text.size()},
                      links);
      for (const auto &[name, child] : g.groups)
        {
          Id group(create_group(location, name), H5Gclose, name);
          write_group(group, child);
        }
    }

    std::vector<unsigned char>
    checkpoint_image(const std::string &path, const Checkpoint &c)
    {
      check_state_consistency(c.state, "checkpoint '" + path + "'");
      check_names(c.layers, "");
      if (c.layers.groups.count("dem") || c.layers.reals.count("dem") ||
          c.layers.integers.count("dem") || c.layers.strings.count("dem"))
        throw Error("checkpoint: the name 'dem' is the DEM state's");

      Library                    library;
      std::vector<unsigned char> image =
        build_image(path, header_size, [&](const hid_t file) {
          write_string_attribute(file, "format", checkpoint_format);
          write_integer_attribute(file, "version", checkpoint_version);
          write_state(file, c.state);
          write_group(file, c.layers);
        });
      // The core driver's image starts at the superblock (whose base
      // address counts the user block): the file is the header, then it.
      const std::string header =
        checkpoint_header(header_size + image.size(),
                          fnv1a(image.data(), image.size()));
      image.insert(image.begin(), header.begin(), header.end());
      return image;
    }

    /// A group of the file into `g`: sub-groups, and datasets by their
    /// element type (float64: reals, uint64: integers, uint8: strings).
    void
    read_group(const Reader      &r,
               const hid_t        location,
               const std::string &where,
               StateGroup        &g)
    {
      for (const std::string &name : link_names(r, location))
        {
          if (where.empty() && name == "dem")
            continue;
          const std::string path = where + "/" + name;
          H5I_type_t        kind_of_object;
          {
            Id object(H5Oopen(location, name.c_str(), H5P_DEFAULT),
                      H5Oclose,
                      r.where + ": opening '" + path + "'");
            kind_of_object = H5Iget_type(object);
          }
          if (kind_of_object == H5I_GROUP)
            {
              Id group(open_group(r, location, name), H5Gclose, path);
              read_group(r, group, path, g.groups[name]);
              continue;
            }
          if (kind_of_object != H5I_DATASET)
            r.fail("'" + path + "' is neither a group nor a dataset");
          Id set(H5Dopen2(location, name.c_str(), H5P_DEFAULT),
                 H5Dclose,
                 r.where + ": opening '" + path + "'");
          Id type(H5Dget_type(set), H5Tclose, r.where + ": type of " + path);
          const H5T_class_t kind = H5Tget_class(type);
          const std::size_t size = H5Tget_size(type);
          if (kind == H5T_FLOAT && size == 8)
            g.reals[name] = read_vector<double>(r, location, name);
          else if (kind == H5T_INTEGER && size == 8)
            g.integers[name] = read_vector<std::uint64_t>(r, location, name);
          else if (kind == H5T_INTEGER && size == 1)
            {
              const std::vector<std::uint8_t> bytes =
                read_vector<std::uint8_t>(r, location, name);
              g.strings[name].assign(bytes.begin(), bytes.end());
            }
          else
            r.fail("dataset '" + path +
                   "' holds neither float64, uint64 nor bytes");
        }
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
      read_group(r, file, "", c.layers);
      return c;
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
                  replace_file(link, previous, "checkpoint");
                }
              catch (const Error &)
                {
                  ::unlink(temporary.c_str());
                  throw;
                }
            }
        }
      replace_file(temporary, path, "checkpoint");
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

} // namespace io
