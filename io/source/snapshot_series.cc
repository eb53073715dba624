#include <dem/exceptions.h>
#include <dem/portable_math.h>

#include "hdf5_support.h"
#include <io/atomic_file.h>
#include <io/snapshot_series.h>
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
  using dem::System;
  using dem::Wall;

  namespace
  {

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
          const double c  = dem::portable::cos(s.theta[i]),
                       sn = dem::portable::sin(s.theta[i]);
          for (unsigned int v = 0; v < vertices; ++v)
            {
              const double      t = 2.0 * M_PI * v / vertices;
              const double      u = a[k] * dem::portable::cos(t);
              const double      w = b[k] * dem::portable::sin(t);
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
      write_file_atomically(path,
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
    write_file_atomically(xdmf_path(),
                          std::vector<unsigned char>(text.begin(), text.end()),
                          "snapshot series");
  }


} // namespace io
