#include <deal.II/base/parameter_handler.h>

#include <cases/dem_parameters.h>
#include <cases/parameter_file.h>
#include <dem/exceptions.h>
#include <dem/laws/law_registry.h>

#include <limits>

namespace cases
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  namespace
  {
    std::string
    selection(const std::vector<std::string> &names)
    {
      std::string s;
      for (const std::string &name : names)
        s += (s.empty() ? "" : "|") + name;
      return s;
    }

    std::string
    number(const double v)
    {
      std::ostringstream s;
      s.precision(10);
      s << v;
      return s.str();
    }
  } // namespace


  void
  declare_contact_parameters(ParameterHandler &prm)
  {
    // The laws, their help texts and their own parameters come from the
    // registry (dem/include/dem/laws/law_registry.h).
    prm.enter_subsection("contact");
    prm.declare_entry("normal law",
                      "paper",
                      Selection(selection(dem::law_names(dem::NormalLaws{}))),
                      "Normal force law (doc/design.md 2.3): " +
                        dem::law_help(dem::NormalLaws{}) + ".");
    prm.declare_entry("damping law",
                      "restitution",
                      Selection(selection(dem::law_names(dem::DampingLaws{}))),
                      "Normal damping (doc/design.md 2.3): " +
                        dem::law_help(dem::DampingLaws{}) + ".");
    prm.declare_entry("tangential law",
                      "linear_coulomb",
                      Selection(
                        selection(dem::law_names(dem::TangentialLaws{}))),
                      "Tangential force (doc/design.md 2.4): " +
                        dem::law_help(dem::TangentialLaws{}) + ".");
    declare_law_parameters(prm, dem::registered_law_parameters());
    prm.declare_entry("tangential stiffness ratio",
                      "auto",
                      dealii::Patterns::Anything(),
                      "k_t/k_n, a number > 0, or auto = 2(1-nu)/(2-nu) with "
                      "the mean nu of the pair.");
    prm.leave_subsection();
  }


  dem::ContactParameters
  parse_contact_parameters(ParameterHandler &prm)
  {
    dem::ContactParameters c;
    prm.enter_subsection("contact");
    c.normal_law     = prm.get("normal law");
    c.damping_law    = prm.get("damping law");
    c.tangential_law = prm.get("tangential law");
    parse_law_parameters(prm, dem::registered_law_parameters(), c);
    c.tangential_stiffness_ratio =
      parse_auto_or_number(prm.get("tangential stiffness ratio"),
                           "contact/tangential stiffness ratio",
                           1e-6,
                           1e6);
    prm.leave_subsection();
    return c;
  }


  void
  declare_law_parameters(
    ParameterHandler                               &prm,
    const std::vector<dem::RegisteredLawParameter> &parameters)
  {
    for (const dem::RegisteredLawParameter &p : parameters)
      prm.declare_entry(p.parameter.name,
                        number(p.parameter.default_value),
                        Double(p.parameter.min_value, p.parameter.max_value),
                        p.parameter.documentation);
  }


  void
  parse_law_parameters(
    ParameterHandler                               &prm,
    const std::vector<dem::RegisteredLawParameter> &parameters,
    dem::ContactParameters                         &contact)
  {
    for (const dem::RegisteredLawParameter &p : parameters)
      contact.law_parameters[p.parameter.name] =
        prm.get_double(p.parameter.name);
  }


  void
  declare_material_parameters(ParameterHandler    &prm,
                              const unsigned int   n,
                              const dem::Material &defaults)
  {
    for (unsigned int k = 0; k < n; ++k)
      declare_material(prm, k, defaults);
  }


  void
  declare_material(ParameterHandler    &prm,
                   const unsigned int   k,
                   const dem::Material &defaults,
                   const std::string   &young_modulus_note)
  {
    prm.enter_subsection("material " + std::to_string(k));
    prm.declare_entry("density",
                      number(defaults.density),
                      Double(1e-12),
                      "Density rho in kg/m^3 (> 0).");
    prm.declare_entry("young modulus",
                      number(defaults.young_modulus),
                      Double(1e-12),
                      "Young's modulus E in Pa (> 0)." +
                        (young_modulus_note.empty() ?
                           std::string() :
                           " " + young_modulus_note));
    prm.declare_entry("poisson ratio",
                      number(defaults.poisson_ratio),
                      Double(-0.999999, 0.499999),
                      "Poisson's ratio nu in (-1, 0.5).");
    prm.declare_entry("friction",
                      number(defaults.friction),
                      Double(0),
                      "Coulomb friction coefficient mu (>= 0); pairs use "
                      "the geometric mean of their two materials.");
    prm.declare_entry("restitution",
                      number(defaults.restitution),
                      Double(1e-6, 1),
                      "Coefficient of restitution e in (0, 1]; pairs use "
                      "the geometric mean.");
    prm.leave_subsection();
  }


  std::vector<dem::Material>
  parse_material_parameters(ParameterHandler &prm, const unsigned int n)
  {
    std::vector<dem::Material> materials(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        prm.enter_subsection("material " + std::to_string(k));
        dem::Material &m = materials[k];
        m.density        = prm.get_double("density");
        m.young_modulus  = prm.get_double("young modulus");
        m.poisson_ratio  = prm.get_double("poisson ratio");
        m.friction       = prm.get_double("friction");
        m.restitution    = prm.get_double("restitution");
        prm.leave_subsection();
        dem::validate(m, "material " + std::to_string(k));
      }
    return materials;
  }


  void
  declare_wall_parameters(ParameterHandler &prm, const unsigned int n)
  {
    for (unsigned int k = 0; k < n; ++k)
      {
        prm.enter_subsection("wall " + std::to_string(k));
        prm.declare_entry("points",
                          "0,0 ; 1,0",
                          dealii::Patterns::Anything(),
                          "Vertices of the polyline in m: 'x0,y0 ; x1,y1 ; "
                          "...' (at least two). Repeat the first point at the "
                          "end to close it.");
        prm.declare_entry("velocity",
                          "0, 0",
                          dealii::Patterns::Anything(),
                          "Prescribed velocity 'vx, vy' in m/s.");
        prm.declare_entry("material",
                          "0",
                          Integer(0),
                          "Index of the wall's material.");
        prm.declare_entry("tangential",
                          "true",
                          Bool(),
                          "Friction on this wall's contacts (false: normal "
                          "force only).");
        prm.declare_entry("rigid",
                          "true",
                          Bool(),
                          "Infinitely stiff wall: its E and nu drop out of E*; "
                          "its material then gives friction and restitution "
                          "only. false: E* includes the wall material.");
        prm.leave_subsection();
      }
  }


  std::vector<dem::Wall>
  parse_wall_parameters(ParameterHandler  &prm,
                        const unsigned int n,
                        const unsigned int n_materials)
  {
    std::vector<dem::Wall> walls(n);
    for (unsigned int k = 0; k < n; ++k)
      {
        const std::string name = "wall " + std::to_string(k);
        prm.enter_subsection(name);
        dem::Wall &w = walls[k];
        w.name       = name;
        w.points     = parse_points(prm.get("points"), name + "/points");
        if (w.points.size() < 2)
          throw dem::Error("entry '" + name +
                           "/points': a wall needs at least two points");
        if (w.points.size() > 2 && w.points.front().x == w.points.back().x &&
            w.points.front().y == w.points.back().y)
          {
            w.points.pop_back();
            w.closed = true;
          }
        w.set_velocity(parse_vector(prm.get("velocity"), name + "/velocity"));
        const long material = prm.get_integer("material");
        if (material < 0 || static_cast<unsigned long>(material) >= n_materials)
          throw dem::Error("entry '" + name +
                           "/material' = " + std::to_string(material) +
                           ": no such material (defined: 0.." +
                           std::to_string(n_materials - 1) + ")");
        w.material   = static_cast<std::uint32_t>(material);
        w.tangential = prm.get_bool("tangential");
        w.rigid      = prm.get_bool("rigid");
        prm.leave_subsection();
      }
    return walls;
  }


  void
  declare_numerics_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("numerics");
    prm.declare_entry("neighbor skin",
                      "auto",
                      dealii::Patterns::Anything(),
                      "Verlet skin in m, or auto = 0.3 x the smallest radius.");
    prm.declare_entry("sort interval",
                      "10",
                      Integer(0, 1000000),
                      "Spatial sort of the particles every this many "
                      "neighbour-list rebuilds (0: never).");
    prm.declare_entry("max overlap fraction",
                      "0.1",
                      Double(1e-6, 0.5),
                      "Stability guard: largest overlap, as a fraction of the "
                      "smaller radius (semi-minor axis), before the run "
                      "stops.");
    prm.declare_entry("max step fraction",
                      "0.05",
                      Double(1e-6, 1),
                      "Stability guard: largest distance a particle may move "
                      "in one step, as a fraction of its radius.");
    prm.declare_entry("initial overlap tolerance",
                      "0.01",
                      Double(0, 0.5),
                      "Largest overlap accepted in the initial state, as a "
                      "fraction of the smaller radius; more is an input "
                      "error.");
    prm.declare_entry("reference overlap fraction",
                      "0.05",
                      Double(1e-6, 0.5),
                      "Overlap (fraction of the smallest radius) at which the "
                      "tangent stiffness of the spring time-step limit is "
                      "taken.");
    prm.leave_subsection();
  }


  void
  parse_numerics_parameters(ParameterHandler      &prm,
                            dem::SystemParameters &system)
  {
    prm.enter_subsection("numerics");
    system.neighbor_skin = parse_auto_or_number(prm.get("neighbor skin"),
                                                "numerics/neighbor skin",
                                                1e-300,
                                                1e300);
    system.sort_interval =
      static_cast<unsigned int>(prm.get_integer("sort interval"));
    system.stability.max_overlap_fraction =
      prm.get_double("max overlap fraction");
    system.stability.max_step_fraction = prm.get_double("max step fraction");
    system.reference_overlap_fraction =
      prm.get_double("reference overlap fraction");
    prm.leave_subsection();
  }
} // namespace cases
