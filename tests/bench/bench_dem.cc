// DEM throughput benchmark: a dense packing of N disks in a box under
// gravity, relaxed for a number of steps, then timed over a fixed number of
// steps. Prints particle-steps per second, contacts per particle and memory
// per particle; optionally writes the relaxed packing for LAMMPS
// (tests/bench/compare_lammps.py runs both).
//
//   bench_dem --n 10000 --steps 2000 [--settle 2000] [--law paper]
//             [--lammps-data FILE] [--scene disks] [--read-data FILE]
//
// --read-data starts from a packing written by --lammps-data (positions,
// radii, velocities and spins; no contact history, as in LAMMPS), so that a
// large packing settles once and both codes time the same state.

#include <cases/build_info.h>
#include <dem/exceptions.h>
#include <dem/kernel_set.h>
#include <dem/specimen.h>
#include <dem/system.h>

#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace
{
  struct Options
  {
    std::size_t n      = 10000;
    long        steps  = 2000;
    long        settle = 40000;
    std::string law    = "paper";
    std::string lammps_data;
    std::string scene = "disks";
    std::string read_data;
  };

  /// Radii uniform in [0.8, 1] r (r = 0.5 mm) on a triangular grid of
  /// spacing 2.02 r with a small random jitter, at most 50 rows (a slab, so
  /// that settling takes the same time for every N); it settles under
  /// gravity into a dense disordered packing.
  constexpr double radius  = 5e-4;
  constexpr double spacing = 2.02 * radius;

  dem::ParticleStore
  packing(const std::size_t n, std::size_t &nx, std::size_t &ny)
  {
    ny = std::min<std::size_t>(50, static_cast<std::size_t>(std::sqrt(n)));
    nx = (n + ny - 1) / ny;
    std::mt19937       rng(42);
    dem::ParticleStore s;
    auto uniform = [&rng]() { return double(rng() >> 5) / double(1u << 27); };
    for (std::size_t k = 0; k < n; ++k)
      {
        const std::size_t i = k % nx, j = k / nx;
        const double x = spacing * (0.5 + double(i) + 0.5 * double(j % 2)) +
                         0.005 * spacing * (2 * uniform() - 1);
        const double y = 1.01 * radius + 0.87 * spacing * double(j);
        s.add_disk({x, y}, radius * (0.8 + 0.2 * uniform()), 2500, 0);
      }
    return s;
  }

  /// A packing written by --lammps-data (atom_style sphere; the density
  /// there is 3ρ/(4r), see below) and its box.
  dem::ParticleStore
  read_lammps_data(const std::string &file, double &width, double &height)
  {
    std::ifstream in(file);
    if (!in)
      throw std::runtime_error("bench_dem: cannot read " + file);
    dem::ParticleStore s;
    std::string        line;
    std::size_t        n_atoms = 0;
    while (std::getline(in, line))
      {
        std::istringstream words(line);
        double             lo = 0, hi = 0;
        std::string        a, b;
        if (line.find(" atoms") != std::string::npos)
          words >> n_atoms;
        else if (line.find("xlo xhi") != std::string::npos)
          {
            words >> lo >> hi;
            width = hi - lo;
          }
        else if (line.find("ylo yhi") != std::string::npos)
          {
            words >> lo >> hi;
            height = 0.5 * (hi - lo);
          }
        else if (line == "Atoms")
          {
            std::getline(in, line);
            for (std::size_t k = 0; k < n_atoms; ++k)
              {
                std::size_t id, type;
                double      diameter, density, x, y, z;
                if (!(in >> id >> type >> diameter >> density >> x >> y >> z))
                  break;
                const double r = 0.5 * diameter;
                s.add_disk({x, y}, r, density * 4. * r / 3., 0);
              }
          }
        else if (line == "Velocities")
          {
            std::getline(in, line);
            for (std::size_t k = 0; k < n_atoms; ++k)
              {
                std::size_t id;
                double      vx, vy, vz, wx, wy, wz;
                if (!(in >> id >> vx >> vy >> vz >> wx >> wy >> wz) || id < 1 ||
                    id > s.size())
                  throw std::runtime_error("bench_dem: " + file +
                                           ": bad Velocities line");
                s.vx[id - 1]    = vx;
                s.vy[id - 1]    = vy;
                s.omega[id - 1] = wz;
              }
          }
      }
    if (!in.eof() || s.size() != n_atoms || n_atoms == 0 || !(width > 0))
      throw std::runtime_error("bench_dem: " + file +
                               " is not a packing written by --lammps-data");
    return s;
  }



  double
  seconds_since(const std::chrono::steady_clock::time_point t)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t)
      .count();
  }
} // namespace

/// The process's peak resident memory (getrusage; Linux reports kB).
long long
max_rss_bytes()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return 1024LL * usage.ru_maxrss;
}


int
main(int argc, char **argv)
{
  Options o;
  for (int k = 1; k + 1 < argc; k += 2)
    {
      const std::string key = argv[k], value = argv[k + 1];
      if (key == "--n")
        o.n = std::stoul(value);
      else if (key == "--steps")
        o.steps = std::stol(value);
      else if (key == "--settle")
        o.settle = std::stol(value);
      else if (key == "--law")
        o.law = value;
      else if (key == "--lammps-data")
        o.lammps_data = value;
      else if (key == "--scene")
        o.scene = value;
      else if (key == "--read-data")
        o.read_data = value;
      else
        {
          std::cerr << "unknown option " << key << '\n';
          return 2;
        }
    }

  // DEMFEM_KERNELS (dem/kernel_set.h) before any work.
  try
    {
      dem::selected_kernel_set();
    }
  catch (const dem::Error &e)
    {
      std::cerr << "bench_dem: " << e.what() << '\n';
      return 1;
    }

  std::size_t        nx = 0, ny = 0;
  dem::ParticleStore particles;
  double             width = 0, height = 0;
  if (!o.read_data.empty())
    {
      try
        {
          particles = read_lammps_data(o.read_data, width, height);
        }
      catch (const std::exception &e)
        {
          std::cerr << e.what() << '\n';
          return 1;
        }
      o.scene = "read";
    }
  else if (o.scene == "disks")
    {
      particles = packing(o.n, nx, ny);
      width     = spacing * (double(nx) + 0.5);
      height    = 0.87 * spacing * double(ny) + 2 * radius;
    }
  else if (o.scene == "lattice50" || o.scene == "lattice0")
    {
      // The paper's Fig. 1 arrangement (50% of the site pairs ellipses, or
      // none) with about N sites, 50 rows, in contact from the start.
      dem::RegularArrangementParameters lattice;
      lattice.radius  = radius;
      lattice.rows    = 50;
      lattice.columns = static_cast<unsigned>((o.n + 49) / 50);
      lattice.columns += lattice.columns % 2;
      lattice.ellipse_fraction          = o.scene == "lattice50" ? 0.5 : 0.0;
      lattice.ellipses_in_boundary_rows = true;
      lattice.origin = {0, dem::paper_ellipse_minor_axis(radius) - radius};
      particles      = dem::make_regular_arrangement(lattice);
      width          = 2 * radius * lattice.columns;
      height         = 2 * radius * lattice.rows + 0.25 * radius;
    }
  else if (o.scene == "mixed")
    {
      // A random polydisperse mix: radii in [0.6, 1] r, 30% ellipses of
      // aspect ratio 1.5, settled from a loose packing.
      dem::RandomPackingParameters random;
      random.max_radius       = radius;
      random.min_radius       = 0.6 * radius;
      random.ellipse_fraction = 0.3;
      random.aspect_ratio     = 1.5;
      random.n_particles      = o.n;
      // 50 rows of the generator's cells ((1 + gap) times the largest
      // bounding diameter, 2 √k r), with a quarter of the cells left empty.
      const double cell =
        (1 + random.gap) * 2 * radius * std::sqrt(random.aspect_ratio);
      random.height          = 50 * cell;
      random.width           = std::ceil(double(o.n) / 50 * 1.25) * cell;
      random.disk_density    = 2500;
      random.ellipse_density = 2500;
      particles              = dem::make_random_packing(random);
      width                  = random.width;
      height                 = random.height;
    }
  else
    {
      std::cerr << "unknown scene " << o.scene
                << " (disks | lattice50 | lattice0 | mixed)\n";
      return 2;
    }
  dem::Material m;
  m.density                    = 2500;
  m.young_modulus              = 1e7; // a soft sand analogue: Δt ≈ 3.5e-6 s
  m.poisson_ratio              = 0.25;
  m.friction                   = 0.5;
  m.restitution                = 0.5;
  std::vector<dem::Wall> walls = {
    dem::make_straight_wall("bottom", {0, 0}, {width, 0}, 0, true),
    dem::make_straight_wall("left", {0, 0}, {0, 2 * height}, 0, true),
    dem::make_straight_wall("right", {width, 0}, {width, 2 * height}, 0, true)};
  dem::SystemParameters p;
  p.gravity            = {0, -9.81};
  p.contact.normal_law = o.law;
  dem::System system(std::move(particles), {m}, walls, p);

  system.advance(static_cast<std::uint64_t>(o.settle));
  const std::uint64_t rebuilds_before = system.n_rebuilds();
  const auto          start           = std::chrono::steady_clock::now();
  system.advance(static_cast<std::uint64_t>(o.steps));
  const double elapsed = seconds_since(start);

  const double contacts =
    2.0 * double(system.n_contacts()) / double(system.particles().size());
  std::cout << "scene " << o.scene << " law " << o.law << " N "
            << system.particles().size() << " threads " << omp_get_max_threads()
            << " steps " << o.steps << " dt " << system.time_step()
            << " seconds " << elapsed << " particle_steps_per_second "
            << double(system.particles().size()) * double(o.steps) / elapsed
            << " contacts_per_particle " << contacts << " neighbor_pairs "
            << system.n_neighbor_pairs() << " rebuilds "
            << system.n_rebuilds() - rebuilds_before << " max_rss_bytes "
            << max_rss_bytes();
  // The instruction set of the build and of the CPU, then the flags (the
  // rest of the line).
  const cases::BuildInfo build = cases::build_info();
  std::string            cpu;
  for (const std::string &e : build.cpu_extensions)
    cpu += (cpu.empty() ? "" : ",") + e;
  std::cout << " target_level " << build.target_level << " kernels "
            << build.kernels << " cpu_extensions "
            << (cpu.empty() ? "none" : cpu) << " flags " << build.flags << '\n';

  if (!o.lammps_data.empty())
    {
      // The relaxed packing as a LAMMPS data file (atom_style sphere:
      // id type diameter density x y z) with the box and time step in a
      // companion file of variables. LAMMPS gives a 2D sphere the mass
      // (4/3) π r³ ρ; the density written is 3ρ/(4r) so that the mass per
      // unit thickness is π r² ρ as here.
      const dem::ParticleStore &s = system.particles();
      std::ofstream             out(o.lammps_data);
      out.precision(17);
      out << "demfem benchmark packing\n\n"
          << s.size() << " atoms\n1 atom types\n\n"
          << 0.0 << ' ' << width << " xlo xhi\n"
          << 0.0 << ' ' << 2 * height << " ylo yhi\n"
          << -0.5 << ' ' << 0.5 << " zlo zhi\n\nAtoms\n\n";
      for (std::size_t i = 0; i < s.size(); ++i)
        out << i + 1 << " 1 " << 2 * s.radius[i] << ' '
            << 0.75 * m.density / s.radius[i] << ' ' << s.x[i] << ' ' << s.y[i]
            << " 0\n";
      out << "\nVelocities\n\n";
      for (std::size_t i = 0; i < s.size(); ++i)
        out << i + 1 << ' ' << s.vx[i] << ' ' << s.vy[i] << " 0 0 0 "
            << s.omega[i] << '\n';
      std::ofstream vars(o.lammps_data + ".vars");
      vars.precision(17);
      vars << "variable dt equal " << system.time_step() << '\n'
           << "variable width equal " << width << '\n'
           << "variable steps equal " << o.steps << '\n';
    }
  return 0;
}
