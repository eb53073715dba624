#include <cases/particle_file.h>
#include <dem/exceptions.h>

#include <io/atomic_file.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace cases
{
  namespace
  {
    std::string
    trim(const std::string &s)
    {
      const auto begin = s.find_first_not_of(" \t\r");
      if (begin == std::string::npos)
        return "";
      const auto end = s.find_last_not_of(" \t\r");
      return s.substr(begin, end - begin + 1);
    }

    std::vector<std::string>
    split_fields(const std::string &line)
    {
      std::vector<std::string> fields;
      std::size_t              start = 0;
      while (true)
        {
          const std::size_t comma = line.find(',', start);
          fields.push_back(trim(line.substr(start, comma - start)));
          if (comma == std::string::npos)
            break;
          start = comma + 1;
        }
      return fields;
    }

    /// A finite number, or an error naming the column and the line.
    double
    number(const std::string &field,
           const std::string &column,
           const std::string &where)
    {
      double      value = 0;
      const char *begin = field.data();
      const char *end   = field.data() + field.size();
      if (!field.empty() && *begin == '+')
        ++begin;
      const auto result = std::from_chars(begin, end, value);
      if (field.empty() || result.ec != std::errc() || result.ptr != end ||
          !std::isfinite(value))
        throw dem::Error(where + ": column '" + column + "' = '" + field +
                         "' is not a finite number");
      return value;
    }
  } // namespace


  dem::ParticleStore
  read_particle_file(const std::string                &path,
                     const std::vector<dem::Material> &materials)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw dem::Error("particles file '" + path + "' cannot be opened");
    std::string line;
    if (!std::getline(in, line))
      throw dem::Error(path + ": the file is empty; its first line must be '" +
                       std::string(particle_file_header) + "'");
    if (trim(line) != particle_file_header)
      throw dem::Error(path + ":1: the header is '" +
                       trim(line).substr(0, 200) + "'; it must be '" +
                       particle_file_header + "'");
    static const char *columns[] = {"shape",
                                    "x",
                                    "y",
                                    "theta",
                                    "vx",
                                    "vy",
                                    "omega",
                                    "r",
                                    "a",
                                    "b",
                                    "material"};
    dem::ParticleStore particles;
    unsigned           number_of_line = 1;
    while (std::getline(in, line))
      {
        ++number_of_line;
        if (trim(line).empty())
          continue;
        const std::string where = path + ":" + std::to_string(number_of_line);
        const std::vector<std::string> f = split_fields(line);
        if (f.size() != 11)
          throw dem::Error(where + ": " + std::to_string(f.size()) +
                           " fields; a particle has 11 (" +
                           particle_file_header + ")");
        const double x     = number(f[1], columns[1], where);
        const double y     = number(f[2], columns[2], where);
        const double theta = number(f[3], columns[3], where);
        const double vx    = number(f[4], columns[4], where);
        const double vy    = number(f[5], columns[5], where);
        const double omega = number(f[6], columns[6], where);
        const double m     = number(f[10], columns[10], where);
        if (m < 0 || m != std::floor(m) ||
            m >= static_cast<double>(materials.size()))
          throw dem::Error(where + ": material " + f[10] +
                           " is not defined (materials 0.." +
                           std::to_string(materials.size() - 1) + ")");
        const auto   material = static_cast<std::uint32_t>(m);
        const double density  = materials[material].density;
        if (f[0] == "disk")
          {
            const double r = number(f[7], columns[7], where);
            if (!(r > 0))
              throw dem::Error(where + ": disk radius r = " + f[7] +
                               " must be > 0");
            particles.add_disk(
              {x, y}, r, density, material, {vx, vy}, omega, theta);
          }
        else if (f[0] == "ellipse")
          {
            const double a = number(f[8], columns[8], where);
            const double b = number(f[9], columns[9], where);
            if (!(b > 0) || !(a >= b))
              throw dem::Error(where + ": ellipse semi-axes a = " + f[8] +
                               ", b = " + f[9] + " must satisfy a >= b > 0");
            particles.add_ellipse(
              {x, y}, a, b, theta, density, material, {vx, vy}, omega);
          }
        else
          throw dem::Error(where + ": shape '" + f[0].substr(0, 40) +
                           "' is unknown; allowed: disk | ellipse");
      }
    if (in.bad())
      throw dem::Error(path + ": read error");
    if (particles.size() == 0)
      throw dem::Error(path + ": the file holds no particles");
    return particles;
  }


  void
  write_particle_file(std::ostream &out, const dem::ParticleStore &s)
  {
    out << particle_file_header << '\n';
    for (const std::uint32_t i : s.index_by_id())
      {
        const bool disk = s.is_disk(i);
        out << (disk ? "disk" : "ellipse") << ',' << s.x[i] << ',' << s.y[i]
            << ',' << s.theta[i] << ',' << s.vx[i] << ',' << s.vy[i] << ','
            << s.omega[i] << ',';
        if (disk)
          out << s.radius[i] << ",,";
        else
          out << ',' << s.semi_major[i] << ',' << s.semi_minor[i];
        out << ',' << s.material[i] << '\n';
      }
  }


  dem::System
  make_system(dem::ParticleStore                particles,
              const std::vector<dem::Material> &materials,
              const std::vector<dem::Wall>     &walls,
              dem::SystemParameters             parameters,
              const std::string                &path,
              const double                      tolerance)
  {
    parameters.initial_overlap_tolerance = tolerance;
    try
      {
        return dem::System(std::move(particles), materials, walls, parameters);
      }
    catch (const dem::InitialOverlapError &e)
      {
        std::ostringstream message;
        message.precision(4);
        message << path << ": particles overlap at the start by " << e.fraction
                << " of the smaller radius (allowed: " << tolerance << "): ";
        // Particle k (id) is on line k + 2 of the file.
        if (e.wall)
          message << "particle on line " << e.id_a + 2 << " and wall "
                  << e.id_b;
        else
          message << "particles on lines " << e.id_a + 2 << " and "
                  << e.id_b + 2;
        throw dem::Error(message.str());
      }
  }


  void
  write_particle_rows(std::ostream &out, const dem::System &system)
  {
    const dem::ParticleStore &s = system.particles();
    const double              t = system.time();
    for (const std::uint32_t i : s.index_by_id())
      out << t << ',' << s.id[i] << ',' << s.x[i] << ',' << s.y[i] << ','
          << s.theta[i] << ',' << s.vx[i] << ',' << s.vy[i] << ',' << s.omega[i]
          << ',' << s.fx[i] << ',' << s.fy[i] << ',' << s.torque[i] << '\n';
  }


  void
  write_wall_rows(std::ostream &out, const dem::System &system)
  {
    for (std::size_t w = 0; w < system.walls().size(); ++w)
      out << system.time() << ',' << w << ',' << system.walls()[w].force.x
          << ',' << system.walls()[w].force.y << '\n';
  }


  void
  write_snapshot(const std::string &path, const dem::System &system)
  {
    io::AtomicFile            file(path);
    std::ostream             &out   = file.stream();
    const dem::ParticleStore &s     = system.particles();
    const std::vector<double> force = system.contact_force_magnitudes();
    out << "id,shape,x,y,theta,r,a,b,material,contact_force\n";
    for (const std::uint32_t i : s.index_by_id())
      out << s.id[i] << ',' << (s.is_disk(i) ? "disk" : "ellipse") << ','
          << s.x[i] << ',' << s.y[i] << ',' << s.theta[i] << ',' << s.radius[i]
          << ',' << s.semi_major[i] << ',' << s.semi_minor[i] << ','
          << s.material[i] << ',' << force[i] << '\n';
    file.commit();
  }


  void
  write_boundary(const std::string &path, const std::vector<dem::Wall> &walls)
  {
    io::AtomicFile file(path);
    std::ostream  &out = file.stream();
    out << "wall,x0,y0,x1,y1\n";
    for (std::size_t w = 0; w < walls.size(); ++w)
      for (std::size_t k = 0; k < walls[w].n_segments(); ++k)
        {
          const dem::Vec2 a = walls[w].segment_start(k);
          const dem::Vec2 b = walls[w].segment_end(k);
          out << w << ',' << a.x << ',' << a.y << ',' << b.x << ',' << b.y
              << '\n';
        }
    file.commit();
  }
} // namespace cases
