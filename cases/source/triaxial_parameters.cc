#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <cases/dem_parameters.h>
#include <cases/parameter_file.h>
#include <cases/triaxial_parameters.h>
#include <dem/exceptions.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace cases
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    constexpr unsigned int default_materials = 5;

    void
    declare(ParameterHandler &prm, const unsigned int n_materials)
    {
      prm.enter_subsection("specimen");
      prm.declare_entry("arrangement",
                        "lattice",
                        Patterns::Selection("lattice|random"),
                        "lattice = the paper's Fig. 1: square lattice of disks "
                        "at spacing 2r with horizontal pairs turned into "
                        "ellipses (a = 2r, b = 1.11256r); random = a "
                        "polydisperse packing settled under gravity.");
      prm.declare_entry("particle radius",
                        "0.001",
                        Patterns::Double(1e-9),
                        "r in m: the lattice disk radius, or the largest "
                        "radius of the random packing.");
      prm.declare_entry("width",
                        "20",
                        Patterns::Double(1),
                        "Specimen width L in particle diameters 2r (a whole "
                        "number for the lattice).");
      prm.declare_entry("height",
                        "40",
                        Patterns::Double(1),
                        "Specimen height h in particle diameters 2r (a whole "
                        "number for the lattice; for the random packing the "
                        "height of the region it is generated in).");
      prm.declare_entry("ellipse fraction",
                        "0.25",
                        Patterns::Double(0, 1),
                        "lattice: fraction of the horizontal site pairs that "
                        "become ellipses, in [0, 0.5] (0.5 = checkerboard); "
                        "random: fraction of the particles that are ellipses.");
      prm.declare_entry("ellipses in boundary rows",
                        "false",
                        Patterns::Bool(),
                        "lattice: allow ellipses in the first and last rows "
                        "(they reach 0.11r beyond the lattice).");
      prm.declare_entry("min radius ratio",
                        "0.6",
                        Patterns::Double(0.01, 1),
                        "random: smallest radius over the largest; radii are "
                        "uniform in between.");
      prm.declare_entry("aspect ratio",
                        "2",
                        Patterns::Double(1, 10),
                        "random: a/b of the ellipses (same area as the disk "
                        "they replace).");
      prm.declare_entry("seed",
                        "1",
                        Patterns::Integer(0),
                        "Seed of the choice of ellipses and of the random "
                        "packing (reproducible across machines).");
      prm.declare_entry("specimens",
                        "1",
                        Patterns::Anything(),
                        "demfem sweep and compare: the number K of "
                        "independent specimens, seeds seed, seed+1, ..., "
                        "seed+K-1; a whole number >= 1 (at most what the "
                        "memory holds). With K > 1 each specimen has its "
                        "folder specimen_01, ... and the results are "
                        "ensemble statistics.");
      prm.declare_entry("target half width",
                        "0.03",
                        Patterns::Double(1e-6, 10),
                        "demfem compare: the half-width of the 95 % interval "
                        "of a paired relative difference (0.03: +-3 % of the "
                        "rigid value) for which the verdict table gives the "
                        "specimens needed, from the measured spread.");
      prm.declare_entry("disk material",
                        "0",
                        Patterns::Integer(0),
                        "Material index of the disks.");
      prm.declare_entry("ellipse material",
                        "1",
                        Patterns::Integer(0),
                        "Material index of the ellipses.");
      prm.leave_subsection();

      prm.enter_subsection("boundary");
      prm.declare_entry("boundary",
                        "rigid",
                        Patterns::Selection("rigid|elastic"),
                        "rigid = servo-controlled rigid walls; elastic = the "
                        "deal.II platens and membrane.");
      prm.declare_entry("wall material",
                        "2",
                        Patterns::Integer(0),
                        "Material index of the rigid walls (friction and "
                        "restitution; the walls are infinitely stiff).");
      prm.declare_entry("platen friction",
                        "true",
                        Patterns::Bool(),
                        "Friction between the grains and the top and bottom "
                        "walls (the paper: yes).");
      prm.declare_entry("side friction",
                        "false",
                        Patterns::Bool(),
                        "Friction between the grains and the side walls (the "
                        "paper: no, normal force only).");
      prm.declare_entry("servo gain factor",
                        "0.2",
                        Patterns::Double(1e-6, 0.8),
                        "alpha in the servo gain G = alpha/(K_c dt), in "
                        "(0, 0.8]. The force is averaged over the window, "
                        "which delays the loop: keep alpha x window below ~2.");
      prm.declare_entry("servo max velocity",
                        "auto",
                        Patterns::Anything(),
                        "Velocity clamp of the servo-controlled walls in m/s, "
                        "or auto = 1e-3 r per time step.");
      prm.declare_entry("servo averaging window",
                        "5",
                        Patterns::Integer(1, 100000),
                        "Steps over which the wall force is averaged for the "
                        "servo.");
      prm.leave_subsection();

      prm.enter_subsection("elastic frame");
      prm.declare_entry("platen material",
                        "3",
                        Patterns::Integer(0),
                        "Material of the platens: its E, nu, rho make the FE "
                        "platens and it is the DEM material of their faces.");
      prm.declare_entry("membrane material",
                        "4",
                        Patterns::Integer(0),
                        "Material of the membranes (FE and DEM, as above).");
      prm.declare_entry(
        "platen thickness",
        "0.01",
        Patterns::Double(1e-9),
        "t_p in m. A thinner platen makes the FE step cheaper; 1 mm "
        "instead of 10 stiffens the default case's loops by a few per "
        "cent (cases/README.md, \"Platen thickness\").");
      prm.declare_entry("membrane thickness",
                        "0.001",
                        Patterns::Double(1e-9),
                        "t_m in m.");
      prm.declare_entry("element length",
                        "auto",
                        Patterns::Anything(),
                        "Largest element length along the faces the grains "
                        "touch, in m, or auto = the particle radius.");
      prm.declare_entry("degree",
                        "2",
                        Patterns::Integer(1, 4),
                        "Polynomial degree of the elements (2: no locking of "
                        "the nearly incompressible membrane).");
      prm.declare_entry("rayleigh mass",
                        "0",
                        Patterns::Double(0),
                        "alpha_M of the Rayleigh damping C = alpha_M M + "
                        "alpha_K K, in 1/s.");
      prm.declare_entry("rayleigh stiffness",
                        "0",
                        Patterns::Double(0),
                        "alpha_K of the Rayleigh damping, in s.");
      prm.declare_entry("cyclic rayleigh stiffness",
                        "auto",
                        Patterns::Anything(),
                        "alpha_K (s, >= 0) from the first FE window of the "
                        "cyclic phase on, or auto (= rayleigh stiffness). "
                        "The shipped coupled cases set 1e-5 with sub steps "
                        "= 16: it damps the membrane's fast modes that "
                        "windows of 16 DEM steps leave unresolved (zeta > "
                        "0.5 above 1e5 1/s, 9.4e-4 at 30 Hz); the "
                        "consolidation keeps rayleigh stiffness "
                        "(cases/README.md, Sub-stepping).");
      prm.declare_entry("guided top platen",
                        "true",
                        Patterns::Bool(),
                        "The top platen's outer face cannot move sideways "
                        "(the loading piston of a triaxial cell; the rigid "
                        "top wall moves only vertically too); false lets it "
                        "translate and tilt, held by the membranes only.");
      prm.declare_entry("platen grading",
                        "2",
                        Patterns::Double(1, 10),
                        "Ratio of the heights of successive element rows "
                        "through each platen from its inner face outwards (1 = "
                        "equal rows no higher than the element length): fine "
                        "next to the grains, coarse at the outer face.");
      prm.declare_entry("platen model",
                        "continuum",
                        Patterns::Selection("continuum|condensed"),
                        "continuum: the platens are the full dynamic "
                        "continuum; condensed: their interiors follow their "
                        "inner and outer faces by the static response (a Ritz "
                        "reduction of the same continuum; the membranes stay "
                        "whole): a cheaper FE step for narrow specimens (the "
                        "default case), a dearer one for wide ones, whose "
                        "platens' faces couple densely.");
      prm.declare_entry("sub steps",
                        "auto",
                        Patterns::Anything(),
                        "DEM steps per FE step m (>= 1) in the cyclic phase, "
                        "or auto (4). The shipped coupled cases set 16 with "
                        "cyclic rayleigh stiffness = 1e-5, which agrees with "
                        "m = 1 over 48 random specimens; with alpha_K = 1e-6 "
                        "s, 10 and more stop on the lattice (cases/README.md, "
                        "Sub-stepping).");
      prm.declare_entry("consolidation sub steps",
                        "1",
                        Patterns::Anything(),
                        "m while the specimen consolidates against the frame "
                        "(>= 1), or auto (= sub steps). 1: with m = 4 a "
                        "random specimen settles about 0.1 % looser after the "
                        "frame takes over (cases/README.md, Sub-stepping).");
      prm.declare_entry("grain motion",
                        "ballistic",
                        Patterns::Selection("ballistic|stationary"),
                        "What the implicit contact springs of the FE step "
                        "assume a grain touching a face does over the FE "
                        "step: ballistic (its velocity and acceleration; "
                        "the frame feels its approach without a lag) or "
                        "stationary (the earlier scheme, which loses more "
                        "energy with sub-steps).");
      prm.declare_entry("overlap solves",
                        "true",
                        Patterns::Bool(),
                        "The faces' positions after an FE step come from the "
                        "interface compliance, and the solve that spreads "
                        "the contact springs' correction through the rest "
                        "of the frame runs on a second thread while the DEM "
                        "sub-steps go on (one MPI rank, a core to spare, "
                        "few enough contacts). false: each FE step is "
                        "solved whole before the sub-steps (the results "
                        "agree to round-off).");
      prm.leave_subsection();

      prm.enter_subsection("consolidation");
      prm.declare_entry("confining pressure",
                        "1e5",
                        Patterns::Double(),
                        "Cell pressure p in Pa (>= 0) on the sides and, during "
                        "consolidation, on the top.");
      prm.declare_entry("settling time",
                        "0.02",
                        Patterns::Double(0),
                        "Longest settling under gravity before "
                        "consolidation, in s.");
      prm.declare_entry("unbalanced force ratio",
                        "0.01",
                        Patterns::Double(1e-12, 1),
                        "Consolidation (and settling) ends when the mean "
                        "unbalanced force over the mean contact force is "
                        "below this.");
      prm.declare_entry("kinetic energy ratio",
                        "1e-3",
                        Patterns::Double(1e-15, 1),
                        "... and the kinetic energy over the elastic contact "
                        "energy is below this.");
      prm.declare_entry("stress tolerance",
                        "0.01",
                        Patterns::Double(1e-6, 0.5),
                        "... and every wall stress is within this fraction "
                        "of p.");
      prm.declare_entry("damping",
                        "0",
                        Patterns::Double(0),
                        "Mass-proportional velocity damping c in 1/s "
                        "(dv/dt = -c v) during settling and consolidation "
                        "only, to bring the specimen to rest sooner (useful "
                        "with restitution near 1); 0 = none. The cyclic phase "
                        "is never damped this way.");
      prm.declare_entry("pressure ramp",
                        "0.01",
                        Patterns::Double(0),
                        "The pressure rises linearly from 0 to p over this "
                        "time (s) at the start of consolidation.");
      prm.declare_entry("time limit",
                        "1",
                        Patterns::Double(1e-9),
                        "Consolidation that has not converged after this "
                        "simulated time (s) stops the run with an error.");
      prm.leave_subsection();

      prm.enter_subsection("cyclic loading");
      prm.declare_entry("amplitude",
                        "1e-5",
                        Patterns::Double(),
                        "s0 in m (> 0) of demfem run: top displacement "
                        "s(t) = s0 (1 + sin(omega t + phi0)), downward.");
      prm.declare_entry("amplitudes",
                        "2e-5, 5e-5, 1e-4, 2e-4, 4e-4, 8e-4",
                        Patterns::Anything(),
                        "The s0 in m of demfem sweep, comma-separated "
                        "(at least one); the default is that of "
                        "cases/lattice-backbone.prm, so that an empty file "
                        "sweeps the default lattice from its linear range "
                        "to its collapse.");
      prm.declare_entry("frequency",
                        "10",
                        Patterns::Double(),
                        "f = omega/(2 pi) in Hz (> 0).");
      prm.declare_entry("phase",
                        "-1.5707963267948966",
                        Patterns::Double(-10, 10),
                        "phi0 in rad; -pi/2 starts from rest (s(0) = 0), the "
                        "paper's 0 starts with a jump s(0) = s0.");
      prm.declare_entry("cycles",
                        "4",
                        Patterns::Integer(1, 100000),
                        "Number of load cycles n.");
      prm.declare_entry("samples per cycle",
                        "200",
                        Patterns::Integer(8, 1000000),
                        "Rows of history.csv per cycle.");
      prm.declare_entry("representative loop",
                        "mean_of_last_half",
                        Patterns::Selection("mean_of_last_half|last_cycle"),
                        "The loop of a run that enters the backbone: the mean "
                        "of the last ceil(n/2) cycles, or the last one.");
      prm.declare_entry("axial stress",
                        "load_cell",
                        Patterns::Selection(
                          "load_cell|grains|weight_corrected"),
                        "The axial stress of the loops and the backbone: "
                        "load_cell = the reaction under the bottom platen "
                        "(history.csv axial_stress; with the elastic frame it "
                        "holds the force the membranes carry, as a laboratory "
                        "load cell), grains = the grains' force on the bottom "
                        "platen's inner face (bottom_grain_stress: the "
                        "membrane correction), weight_corrected = that force "
                        "less the grains' weight "
                        "(weight_corrected_bottom_stress: the seed paper's "
                        "stress). The same for rigid walls.");
      prm.declare_entry("parallel runs",
                        "0",
                        Patterns::Integer(0, 4096),
                        "Amplitudes of a rigid sweep run at the same time "
                        "on each rank (0: one per core, the cores of a node "
                        "shared among its ranks; an elastic sweep runs one "
                        "at a time).");
      prm.declare_entry("poisson ratio",
                        "0.5",
                        Patterns::Double(-0.999, 0.5),
                        "nu of the paper's assumed shear strain (1+nu) eps, "
                        "reported beside the measured eps1 - eps3.");
      prm.leave_subsection();

      prm.enter_subsection("time");
      prm.declare_entry("time step",
                        "auto",
                        Patterns::Anything(),
                        "Time step in s, or auto = safety x min(Rayleigh, "
                        "spring limit); a larger value is refused.");
      prm.declare_entry("time step safety",
                        "0.2",
                        Patterns::Double(1e-6, 1),
                        "Safety factor f in (0, 1].");
      prm.declare_entry("gravity",
                        "0, -9.81",
                        Patterns::Anything(),
                        "Gravitational acceleration 'gx, gy' in m/s^2.");
      prm.leave_subsection();

      prm.enter_subsection("output");
      prm.declare_entry("output directory",
                        "results/triaxial",
                        Patterns::Anything(),
                        "Where results go, relative to the working directory "
                        "(demfem --output DIR overrides it).");
      prm.declare_entry("snapshots",
                        "true",
                        Patterns::Bool(),
                        "Pictures of the specimen after consolidation and at "
                        "peak load.");
      prm.declare_entry("snapshots per cycle",
                        "10",
                        Patterns::Integer(0, 100000),
                        "HDF5 particle snapshots (particles.xdmf for ParaView) "
                        "and FE fields per loading cycle; 0: none.");
      prm.declare_entry("snapshot specimens",
                        "all",
                        Patterns::Anything(),
                        "With specimens > 1: how many specimens, from the "
                        "first, write the snapshots per cycle (the others "
                        "write none, and the same results); 'all' or a whole "
                        "number >= 0. An ensemble's snapshots take about "
                        "10 MB per run of 400 grains.");
      prm.declare_entry("checkpoint interval",
                        "0",
                        Patterns::Double(0),
                        "Write checkpoint.h5 every this much simulated time "
                        "(s; 0: never). demfem restart continues from it.");
      prm.declare_entry("checkpoint wall interval",
                        "600",
                        Patterns::Double(0),
                        "Write checkpoint.h5 every this much wall-clock time "
                        "(s; 0: never).");
      prm.declare_entry("stop time",
                        "0",
                        Patterns::Double(0),
                        "demfem run stops at this simulated time (s) with "
                        "checkpoint.h5 and exit status 0, for a run in stages "
                        "or within a batch time limit; demfem restart then "
                        "continues to the end. 0: run to the end (sweep and "
                        "compare need 0).");
      prm.leave_subsection();

      declare_contact_parameters(prm);
      declare_numerics_parameters(prm);
      // Materials 0 and 1 default to a quartz-like grain with the shipped
      // cases' scaled stiffness (cases/README.md, Particle stiffness,
      // scaled), 2 and 3 to steel (rigid walls, platens), 4 to latex
      // (membrane).
      dem::Material steel;
      steel.density       = 7850;
      steel.young_modulus = 2e11;
      steel.poisson_ratio = 0.3;
      steel.friction      = 0.3;
      steel.restitution   = 0.9;
      dem::Material latex;
      latex.density       = 930;
      latex.young_modulus = 1.4e6;
      latex.poisson_ratio = 0.49;
      latex.friction      = 0.5;
      latex.restitution   = 0.5;
      dem::Material disks;
      disks.young_modulus = 1e8;
      dem::Material ellipses;
      ellipses.young_modulus = 2e8;
      const std::string scaled =
        "The default is the shipped cases' scaled grain stiffness, not "
        "quartz's 70 GPa: what controls the mechanics is E*/p (about 500 "
        "at p = 100 kPa, small overlaps), and the time step grows as "
        "1/sqrt(E), so that an empty parameter file runs in minutes "
        "rather than hours (cases/README.md).";
      for (unsigned int k = 0; k < n_materials; ++k)
        declare_material(prm,
                         k,
                         k == 0           ? disks :
                         k == 1           ? ellipses :
                         k == 2 || k == 3 ? steel :
                         k == 4           ? latex :
                                            dem::Material{},
                         k < 2 ? scaled : std::string());
    }

    std::string
    number(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }

    [[noreturn]] void
    invalid(const std::string &entry,
            const double       value,
            const std::string &allowed)
    {
      throw dem::Error("entry '" + entry + "' = " + number(value) + ": " +
                       allowed);
    }

    /// output/snapshot specimens: 'all' (every specimen) or a whole number
    /// >= 0.
    unsigned int
    parse_snapshot_specimens(const std::string &text)
    {
      const std::size_t first = text.find_first_not_of(" \t");
      const std::string t =
        first == std::string::npos ?
          "" :
          text.substr(first, text.find_last_not_of(" \t") - first + 1);
      if (t == "all")
        return std::numeric_limits<unsigned int>::max();
      char        *end   = nullptr;
      const double value = std::strtod(t.c_str(), &end);
      if (t.empty() || *end != '\0' || !(value >= 0) || value > 1e9 ||
          value != std::floor(value))
        throw dem::Error("entry 'output/snapshot specimens' = '" + t +
                         "': expected 'all' or a whole number >= 0");
      return static_cast<unsigned int>(value);
    }

    /// A number of DEM steps per FE step (entry @p name of subsection
    /// elastic frame): a whole number in [1, 100000], or auto (0).
    unsigned int
    parse_sub_steps(const ParameterHandler &prm, const std::string &name)
    {
      const std::string entry = "elastic frame/" + name;
      const double m = parse_auto_or_number(prm.get(name), entry, 1, 100000);
      if (m != std::floor(m))
        invalid(entry, m, "a whole number >= 1");
      return static_cast<unsigned int>(m);
    }
  } // namespace


  double
  TriaxialParameters::angular_frequency() const
  {
    return 2.0 * M_PI * cyclic.frequency;
  }


  TriaxialParameters
  parse_triaxial_parameters(const std::string &parameter_file,
                            const bool         sweep,
                            const std::string &output_directory)
  {
    const ParameterFileScan scan = scan_parameter_file(parameter_file);
    scan.require_contiguous("material", default_materials);
    const unsigned int n_materials =
      std::max(default_materials, scan.count("material"));
    ParameterHandler prm;
    declare(prm, n_materials);
    parse_parameter_file(prm, parameter_file);

    TriaxialParameters p;
    p.parameter_file = parameter_file;

    SpecimenParameters &sp = p.specimen;
    prm.enter_subsection("specimen");
    sp.arrangement               = prm.get("arrangement");
    sp.particle_radius           = prm.get_double("particle radius");
    sp.width                     = prm.get_double("width");
    sp.height                    = prm.get_double("height");
    sp.ellipse_fraction          = prm.get_double("ellipse fraction");
    sp.ellipses_in_boundary_rows = prm.get_bool("ellipses in boundary rows");
    sp.min_radius_ratio          = prm.get_double("min radius ratio");
    sp.aspect_ratio              = prm.get_double("aspect ratio");
    sp.seed = static_cast<unsigned>(prm.get_integer("seed"));
    const std::string specimens_text = prm.get("specimens");
    sp.target_half_width             = prm.get_double("target half width");
    sp.disk_material = static_cast<unsigned>(prm.get_integer("disk material"));
    sp.ellipse_material =
      static_cast<unsigned>(prm.get_integer("ellipse material"));
    prm.leave_subsection();
    if (sp.arrangement == "lattice")
      {
        if (sp.width != std::floor(sp.width))
          invalid("specimen/width",
                  sp.width,
                  "the lattice needs a whole number of particle diameters");
        if (sp.height != std::floor(sp.height))
          invalid("specimen/height",
                  sp.height,
                  "the lattice needs a whole number of particle diameters");
        if (sp.ellipse_fraction > 0.5)
          invalid("specimen/ellipse fraction",
                  sp.ellipse_fraction,
                  "the lattice admits at most 0.5 (a checkerboard of pairs)");
      }

    {
      // Checked before anything runs: a whole number in [1, memory limit].
      const unsigned int limit = max_specimens(sp);
      auto               bad   = [&](const std::string &why) {
        throw dem::Error("parameter file '" + parameter_file +
                         "', subsection 'specimen', entry 'specimens' = '" +
                         specimens_text + "': " + why +
                         "; allowed: a whole number in [1, " +
                         std::to_string(limit) + "]");
      };
      char        *end   = nullptr;
      const double value = std::strtod(specimens_text.c_str(), &end);
      while (end != nullptr && (*end == ' ' || *end == '\t'))
        ++end;
      if (specimens_text.empty() || end == specimens_text.c_str() ||
          *end != '\0' || !std::isfinite(value))
        bad("not a number");
      if (value != std::floor(value))
        bad("not a whole number");
      if (value < 1)
        bad("at least one specimen is needed");
      if (value > limit)
        bad("the parameters and results of that many specimens would not "
            "fit in the memory of this machine");
      sp.specimens = static_cast<unsigned>(value);
      if (sp.specimens > 1 &&
          static_cast<unsigned long long>(sp.seed) + sp.specimens - 1 >
            0xffffffffULL)
        bad("the seeds seed .. seed+K-1 must stay below 2^32");
      if (sp.specimens > 1 && !sweep)
        bad("demfem run runs one specimen (ensembles are for demfem sweep "
            "and compare)");
    }

    BoundaryParameters &b = p.boundary;
    prm.enter_subsection("boundary");
    b.boundary        = prm.get("boundary");
    b.wall_material   = static_cast<unsigned>(prm.get_integer("wall material"));
    b.platen_friction = prm.get_bool("platen friction");
    b.side_friction   = prm.get_bool("side friction");
    b.servo.gain_factor  = prm.get_double("servo gain factor");
    b.servo.max_velocity = parse_auto_or_number(prm.get("servo max velocity"),
                                                "boundary/servo max velocity",
                                                1e-300,
                                                1e300);
    b.servo.window =
      static_cast<unsigned>(prm.get_integer("servo averaging window"));
    prm.leave_subsection();
    ElasticFrameParameters &f = p.frame;
    prm.enter_subsection("elastic frame");
    f.platen_material =
      static_cast<unsigned>(prm.get_integer("platen material"));
    f.membrane_material =
      static_cast<unsigned>(prm.get_integer("membrane material"));
    f.platen_thickness   = prm.get_double("platen thickness");
    f.membrane_thickness = prm.get_double("membrane thickness");
    f.element_length     = parse_auto_or_number(prm.get("element length"),
                                            "elastic frame/element length",
                                            1e-12,
                                            1e300);
    f.degree             = static_cast<unsigned>(prm.get_integer("degree"));
    f.rayleigh_mass      = prm.get_double("rayleigh mass");
    f.rayleigh_stiffness = prm.get_double("rayleigh stiffness");
    // (parse_auto_or_number() reads auto as 0, which is a value here.)
    const std::string cyclic_damping = prm.get("cyclic rayleigh stiffness");
    f.cyclic_rayleigh_stiffness =
      is_auto(cyclic_damping) ?
        f.rayleigh_stiffness :
        parse_auto_or_number(cyclic_damping,
                             "elastic frame/cyclic rayleigh stiffness",
                             0,
                             std::numeric_limits<double>::max());
    f.platen_grading          = prm.get_double("platen grading");
    f.guided_top              = prm.get_bool("guided top platen");
    f.condensed_platens       = prm.get("platen model") == "condensed";
    f.sub_steps               = parse_sub_steps(prm, "sub steps");
    f.consolidation_sub_steps = parse_sub_steps(prm, "consolidation sub steps");
    f.ballistic_grains        = prm.get("grain motion") == "ballistic";
    f.overlap_solves          = prm.get_bool("overlap solves");
    prm.leave_subsection();

    for (const auto &[entry, index] :
         {std::pair<const char *, unsigned>{"specimen/disk material",
                                            sp.disk_material},
          {"specimen/ellipse material", sp.ellipse_material},
          {"boundary/wall material", b.wall_material},
          {"elastic frame/platen material", f.platen_material},
          {"elastic frame/membrane material", f.membrane_material}})
      if (index >= n_materials)
        invalid(entry,
                index,
                "no such material (defined: 0.." +
                  std::to_string(n_materials - 1) + ")");

    ConsolidationParameters &c = p.consolidation;
    prm.enter_subsection("consolidation");
    c.confining_pressure     = prm.get_double("confining pressure");
    c.settling_time          = prm.get_double("settling time");
    c.unbalanced_force_ratio = prm.get_double("unbalanced force ratio");
    c.kinetic_energy_ratio   = prm.get_double("kinetic energy ratio");
    c.stress_tolerance       = prm.get_double("stress tolerance");
    c.time_limit             = prm.get_double("time limit");
    c.damping                = prm.get_double("damping");
    c.pressure_ramp          = prm.get_double("pressure ramp");
    prm.leave_subsection();
    if (!(c.confining_pressure >= 0))
      invalid("consolidation/confining pressure",
              c.confining_pressure,
              "must be >= 0 (Pa)");

    CyclicParameters &y = p.cyclic;
    prm.enter_subsection("cyclic loading");
    y.amplitude  = prm.get_double("amplitude");
    y.amplitudes = parse_number_list(prm.get("amplitudes"),
                                     "cyclic loading/amplitudes",
                                     0,
                                     1e300);
    y.frequency  = prm.get_double("frequency");
    y.phase      = prm.get_double("phase");
    y.cycles     = static_cast<unsigned>(prm.get_integer("cycles"));
    y.samples_per_cycle =
      static_cast<unsigned>(prm.get_integer("samples per cycle"));
    y.representative_loop = prm.get("representative loop");
    y.axial_stress        = prm.get("axial stress");
    y.parallel_runs = static_cast<unsigned>(prm.get_integer("parallel runs"));
    p.analysis_poisson_ratio = prm.get_double("poisson ratio");
    prm.leave_subsection();
    if (!(y.frequency > 0))
      invalid("cyclic loading/frequency", y.frequency, "must be > 0 (Hz)");
    const double h       = 2 * sp.particle_radius * sp.height;
    auto check_amplitude = [&](const std::string &entry, const double s0) {
      if (!(s0 > 0))
        invalid(entry, s0, "the amplitude s0 must be > 0 (m)");
      if (2 * s0 >= 0.25 * h)
        invalid(entry,
                s0,
                "the top would move 2 s0 = " + number(2 * s0) +
                  " m, more than a quarter of the specimen height " +
                  number(h) + " m");
    };
    if (sweep)
      {
        if (y.amplitudes.empty())
          throw dem::Error("entry 'cyclic loading/amplitudes' is empty: "
                           "demfem sweep needs at least one amplitude");
        for (const double s0 : y.amplitudes)
          check_amplitude("cyclic loading/amplitudes", s0);
      }
    else
      check_amplitude("cyclic loading/amplitude", y.amplitude);

    prm.enter_subsection("time");
    p.system.time_step        = parse_auto_or_number(prm.get("time step"),
                                              "time/time step",
                                              1e-300,
                                              1e300);
    p.system.time_step_safety = prm.get_double("time step safety");
    p.system.gravity = parse_vector(prm.get("gravity"), "time/gravity");
    prm.leave_subsection();

    prm.enter_subsection("output");
    p.output_directory =
      output_directory.empty() ? prm.get("output directory") : output_directory;
    if (!output_directory.empty())
      prm.set("output directory", output_directory);
    p.snapshots = prm.get_bool("snapshots");
    p.snapshots_per_cycle =
      static_cast<unsigned>(prm.get_integer("snapshots per cycle"));
    p.snapshot_specimens =
      parse_snapshot_specimens(prm.get("snapshot specimens"));
    p.checkpoint_interval      = prm.get_double("checkpoint interval");
    p.checkpoint_wall_interval = prm.get_double("checkpoint wall interval");
    p.stop_time                = prm.get_double("stop time");
    if (sweep && p.stop_time > 0)
      invalid("output/stop time",
              p.stop_time,
              "demfem sweep and compare run to the end (they write no "
              "checkpoints): 0 for them, or stop a demfem run");
    prm.leave_subsection();
    if (p.output_directory.empty())
      throw dem::Error("entry 'output/output directory' is empty");

    p.system.contact = parse_contact_parameters(prm);
    parse_numerics_parameters(prm, p.system);
    p.materials       = parse_material_parameters(prm, n_materials);
    p.parameters_text = parameters_as_text(prm);
    if (sp.specimens > 1)
      {
        // Each specimen's own file: a single-specimen run with its seed,
        // and none of the snapshots per cycle beyond the snapshot specimens.
        const auto set_entry = [&prm](const std::string &section,
                                      const std::string &entry,
                                      const long int     value) {
          prm.enter_subsection(section);
          prm.set(entry, value);
          prm.leave_subsection();
        };
        set_entry("specimen", "specimens", 1);
        for (unsigned int s = 0; s < sp.specimens; ++s)
          {
            set_entry("specimen", "seed", sp.seed + s);
            set_entry("output",
                      "snapshots per cycle",
                      s < p.snapshot_specimens ? p.snapshots_per_cycle : 0);
            p.specimen_parameters_text.push_back(parameters_as_text(prm));
          }
        set_entry("specimen", "seed", sp.seed);
        set_entry("output", "snapshots per cycle", p.snapshots_per_cycle);
        prm.enter_subsection("specimen");
        prm.set("specimens", specimens_text);
        prm.leave_subsection();
      }
    return p;
  }


  TriaxialParameters
  read_triaxial_parameters(const std::string &parameter_file,
                           const bool         sweep,
                           const std::string &output_directory)
  {
    // A value the pattern admits but get_double() cannot convert (1e-400)
    // comes as a deal.II exception: make it a dem::Error too.
    try
      {
        return parse_triaxial_parameters(parameter_file,
                                         sweep,
                                         output_directory);
      }
    catch (const dealii::ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        std::string message;
        for (const char c : info.str())
          message += (c == '\n') ? ' ' : c;
        throw dem::Error("parameter file '" + parameter_file + "': " + message);
      }
  }



  TriaxialParameters
  specimen_parameters(const TriaxialParameters &p, const unsigned int s)
  {
    if (p.specimen.specimens <= 1)
      return p;
    TriaxialParameters one = p;
    one.specimen.seed      = p.specimen.seed + s;
    one.specimen.specimens = 1;
    if (s >= p.snapshot_specimens)
      one.snapshots_per_cycle = 0;
    one.parameters_text = p.specimen_parameters_text.at(s);
    one.specimen_parameters_text.clear();
    return one;
  }


  unsigned int
  max_specimens(const SpecimenParameters &sp)
  {
    // A rank holds one consolidated specimen at a time (doc/design.md
    // §2.11) and, for every specimen of the ensemble, its parameters and
    // results. Grains of one specimen, at most: the lattice sites, or the
    // cells of the random packing's grid (doc/design.md §2.1: one grain per
    // cell of (1 + g) times the largest bounding diameter, g = 0.1, at least
    // the largest disk's, so at most width × height / 1.1² cells with width
    // and height in diameters). Bytes per grain of the specimen in hand: the
    // particle store, the neighbour and contact lists, the history, the
    // frame and the copies of a sweep's threads, generously (a 50-grain
    // specimen of the tests takes about 2 MB). Bytes per specimen of the
    // ensemble: 1 MB, generously (16 specimens of 406 grains on two ranks
    // peaked at the same 216 MB a process as 8).
    const double grains           = sp.arrangement == "lattice" ?
                                      sp.width * sp.height :
                                      sp.width * sp.height / (1.1 * 1.1);
    const double bytes_per_grain  = 64.0 * 1024;
    const double bytes_per_member = 1024.0 * 1024;
    const long   pages            = sysconf(_SC_PHYS_PAGES);
    const long   page_size        = sysconf(_SC_PAGE_SIZE);
    const double memory           = pages > 0 && page_size > 0 ?
                                      static_cast<double>(pages) * page_size :
                                      4.0 * 1024 * 1024 * 1024;
    const double k =
      (memory - bytes_per_grain * std::max(1.0, grains)) / bytes_per_member;
    return static_cast<unsigned int>(std::max(1.0, std::min(k, 1e6)));
  }



  void
  print_triaxial_parameters(std::ostream &out)
  {
    ParameterHandler prm;
    declare(prm, default_materials);
    print_documented_parameters(out, prm);
  }
} // namespace cases
