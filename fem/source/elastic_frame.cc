#include <deal.II/base/table.h>
#include <deal.II/distributed/shared_tria.h>
#include <deal.II/grid/grid_generator.h>

#include <fem/elastic_body.h>
#include <fem/elastic_frame.h>
#include <fem/frame_mesh.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fem
{
  using namespace dealii;

  // @sect3{The mesh}

  double
  make_frame_mesh(Triangulation<2> &triangulation, const FrameParameters &prm)
  {
    const double L = prm.width, h = prm.height, t_p = prm.platen_thickness,
                 t_m   = prm.membrane_thickness,
                 h_max = prm.max_inner_element_length;
    if (!(L > 0. && h > 0. && t_p > 0. && t_m > 0. && h_max > 0.))
      throw std::invalid_argument(
        "fem::make_frame_mesh: width, height, platen and membrane thickness "
        "and max inner element length must be > 0");

    // Equal elements no longer than h_max (the 1e-9 keeps L/h_max = 40 at 40).
    const auto n_elements = [h_max](const double length) {
      return std::max(
        1u, static_cast<unsigned int>(std::ceil(length / h_max - 1e-9)));
    };
    if (!(prm.platen_grading >= 1.))
      throw std::invalid_argument(
        "fem::make_frame_mesh: platen grading must be >= 1");
    const unsigned int n_x = n_elements(L), n_y = n_elements(h),
                       n_m = n_elements(t_m);
    // Platen rows h q^k (k = 0 … n−1) from the inner face out, scaled to
    // fill t_p; n the fewest rows with h ≤ h_max, i.e. with
    // h_max (1 + q + … + q^(n−1)) ≥ t_p. Products and sums only (no libm:
    // the same mesh on every machine, README.md "Reproducibility").
    const double q   = prm.platen_grading;
    unsigned int n_p = n_elements(t_p);
    if (q != 1.)
      {
        n_p             = 1;
        double reach    = h_max;
        double next_row = h_max;
        while (reach < t_p * (1. - 1e-9))
          {
            next_row *= q;
            reach += next_row;
            ++n_p;
          }
      }
    std::vector<double> platen_rows(n_p, t_p / n_p);
    if (q != 1.)
      {
        // q^k by repeated products, and Σ q^k = (q^n − 1)/(q − 1).
        std::vector<double> power(n_p + 1, 1.);
        for (unsigned int k = 1; k <= n_p; ++k)
          power[k] = power[k - 1] * q;
        const double first = t_p * (q - 1.) / (power[n_p] - 1.);
        for (unsigned int k = 0; k < n_p; ++k)
          platen_rows[k] = first * power[k];
      }

    std::vector<std::vector<double>> steps(2);
    steps[0].insert(steps[0].end(), n_m, t_m / n_m);
    steps[0].insert(steps[0].end(), n_x, L / n_x);
    steps[0].insert(steps[0].end(), n_m, t_m / n_m);
    // Bottom platen from its outer face up (coarse first), top platen
    // from its inner face up.
    steps[1].insert(steps[1].end(), platen_rows.rbegin(), platen_rows.rend());
    steps[1].insert(steps[1].end(), n_y, h / n_y);
    steps[1].insert(steps[1].end(), platen_rows.begin(), platen_rows.end());

    // Platen rows below and above the specimen, membrane columns beside it,
    // and the hole.
    Table<2, types::material_id> material(2 * n_m + n_x, 2 * n_p + n_y);
    for (unsigned int i = 0; i < material.size(0); ++i)
      for (unsigned int j = 0; j < material.size(1); ++j)
        if (j < n_p || j >= n_p + n_y)
          material[i][j] = frame_ids::platen;
        else if (i < n_m || i >= n_m + n_x)
          material[i][j] = frame_ids::membrane;
        else
          material[i][j] = numbers::invalid_material_id;
    GridGenerator::subdivided_hyper_rectangle(triangulation,
                                              steps,
                                              Point<2>(-t_m, -t_p),
                                              material);

    const double eps  = 1e-9 * std::min(h_max, std::min(t_m, t_p));
    const auto   near = [eps](const double a, const double b) {
      return std::abs(a - b) < eps;
    };
    const auto between =
      [eps](const double a, const double lo, const double hi) {
        return a > lo + eps && a < hi - eps;
      };
    for (const auto &cell : triangulation.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const Point<2>     c  = face->center();
            types::boundary_id id = frame_ids::other;
            if (near(c[1], 0.) && between(c[0], 0., L))
              id = frame_ids::bottom_inner;
            else if (near(c[1], h) && between(c[0], 0., L))
              id = frame_ids::top_inner;
            else if (near(c[0], 0.) && between(c[1], 0., h))
              id = frame_ids::left_inner;
            else if (near(c[0], L) && between(c[1], 0., h))
              id = frame_ids::right_inner;
            else if (near(c[1], -t_p))
              id = frame_ids::bottom;
            else if (near(c[1], h + t_p))
              id = frame_ids::top;
            else if (near(c[0], -t_m) && between(c[1], 0., h))
              id = frame_ids::left_outer;
            else if (near(c[0], L + t_m) && between(c[1], 0., h))
              id = frame_ids::right_outer;
            face->set_boundary_id(id);
          }
    return std::max(L / n_x, h / n_y);
  }



  FaceCoordinate
  face_coordinate(const FramePolyline &polyline,
                  const unsigned int   segment,
                  const double         t)
  {
    if (segment >= polyline.n_segments())
      throw std::out_of_range("fem::face_coordinate: no segment " +
                              std::to_string(segment));
    const unsigned int p  = polyline.degree;
    const unsigned int j  = segment % p;
    const auto        &xi = polyline.element_coordinates;
    return {segment / p, xi[j] + std::clamp(t, 0., 1.) * (xi[j + 1] - xi[j])};
  }



  double
  face_shape_function(const std::vector<double> &nodes,
                      const unsigned int         a,
                      const double               xi)
  {
    double value = 1.;
    for (unsigned int b = 0; b < nodes.size(); ++b)
      if (b != a)
        value *= (xi - nodes[b]) / (nodes[a] - nodes[b]);
    return value;
  }



  // @sect3{The frame}

  class ElasticFrame::Impl
  {
  public:
    Impl(const FrameParameters &parameters, const MPI_Comm mpi_communicator);

    unsigned int
    polyline(const FrameFace face) const
    {
      return polylines[static_cast<unsigned int>(face)];
    }

    FrameParameters                    parameters;
    parallel::shared::Triangulation<2> triangulation;
    double                             inner_element_length;
    std::unique_ptr<ElasticBody<2>>    body;
    unsigned int                       bottom_group;
    unsigned int                top_group = numbers::invalid_unsigned_int;
    std::array<unsigned int, 4> polylines;
    std::array<std::array<double, 2>, 4> point_load_sums{};
    unsigned int                         top_mean;
    TopControl                           top_control   = TopControl::load;
    double                               top_pressure  = 0.;
    double                               cell_pressure = 0.;
  };



  ElasticFrame::Impl::Impl(const FrameParameters &prm,
                           const MPI_Comm         mpi_communicator)
    : parameters(prm)
    , triangulation(mpi_communicator)
    , inner_element_length(make_frame_mesh(triangulation, prm))
  {
    ElasticBodyParameters body_parameters;
    body_parameters.materials          = {{frame_ids::platen, prm.platen},
                                          {frame_ids::membrane, prm.membrane}};
    body_parameters.degree             = prm.degree;
    body_parameters.rayleigh_mass      = prm.rayleigh_mass;
    body_parameters.rayleigh_stiffness = prm.rayleigh_stiffness;
    body_parameters.integration        = prm.integration;
    body_parameters.load_timing        = prm.load_timing;
    body_parameters.overlap_solves     = prm.overlap_solves;
    body_parameters.solve_thread       = prm.solve_thread;
    if (prm.condensed_platens)
      {
        body_parameters.condensed_materials = {frame_ids::platen};
        body_parameters.retained_boundaries = {frame_ids::bottom_inner,
                                               frame_ids::top_inner,
                                               frame_ids::bottom,
                                               frame_ids::top};
      }
    body = std::make_unique<ElasticBody<2>>(triangulation,
                                            body_parameters,
                                            mpi_communicator);

    bottom_group =
      body->add_dirichlet_boundary(frame_ids::bottom, ComponentMask(2, true));
    if (prm.guided_top)
      body->add_dirichlet_boundary(
        frame_ids::top, ComponentMask(std::vector<bool>{true, false}));
    polylines = {{body->add_boundary_polyline(frame_ids::bottom_inner, 0),
                  body->add_boundary_polyline(frame_ids::top_inner, 0),
                  body->add_boundary_polyline(frame_ids::left_inner, 1),
                  body->add_boundary_polyline(frame_ids::right_inner, 1)}};
    top_mean  = body->add_boundary_mean(frame_ids::top, 1);
    if (prm.initial_top_control == TopControl::displacement)
      {
        top_group = body->add_dirichlet_boundary(
          frame_ids::top, ComponentMask(std::vector<bool>{false, true}));
        top_control = TopControl::displacement;
      }
  }



  ElasticFrame::ElasticFrame(const FrameParameters &parameters,
                             MPI_Comm               mpi_communicator)
    : impl(std::make_unique<Impl>(parameters, mpi_communicator))
  {}



  ElasticFrame::~ElasticFrame() = default;



  const FrameParameters &
  ElasticFrame::parameters() const
  {
    return impl->parameters;
  }



  unsigned long
  ElasticFrame::n_dofs() const
  {
    return impl->body->n_dofs();
  }



  unsigned int
  ElasticFrame::n_condensed_dofs() const
  {
    return impl->body->n_condensed_dofs();
  }



  double
  ElasticFrame::inner_element_length() const
  {
    return impl->inner_element_length;
  }



  FramePolyline
  ElasticFrame::inner_face_polyline(const FrameFace face) const
  {
    const BoundaryPolyline<2> &p =
      impl->body->boundary_polyline(impl->polyline(face));
    FramePolyline result;
    result.degree              = p.degree;
    result.element_coordinates = p.element_coordinates;
    const auto to_array        = [](const auto &x) {
      return std::array<double, 2>{{x[0], x[1]}};
    };
    for (unsigned int a = 0; a < p.points.size(); ++a)
      {
        result.reference_positions.push_back(to_array(p.reference_points[a]));
        result.positions.push_back(to_array(p.points[a]));
        result.velocities.push_back(to_array(p.velocities[a]));
      }
    return result;
  }



  void
  ElasticFrame::inner_face_positions(
    const FrameFace                     face,
    std::vector<std::array<double, 2>> &positions) const
  {
    const BoundaryPolyline<2> &p =
      impl->body->boundary_polyline(impl->polyline(face));
    positions.resize(p.points.size());
    for (unsigned int a = 0; a < p.points.size(); ++a)
      positions[a] = {{p.points[a][0], p.points[a][1]}};
  }



  void
  ElasticFrame::clear_point_loads()
  {
    impl->body->clear_point_loads();
    impl->point_load_sums = {};
  }



  void
  ElasticFrame::add_point_load(const FrameFace              face,
                               const unsigned int           segment,
                               const double                 t,
                               const std::array<double, 2> &force,
                               const PointInterpolation     interpolation)
  {
    impl->body->add_point_load(impl->polyline(face),
                               segment,
                               t,
                               Tensor<1, 2>({force[0], force[1]}),
                               interpolation);
    auto &sum = impl->point_load_sums[static_cast<unsigned int>(face)];
    sum[0] += force[0];
    sum[1] += force[1];
  }



  std::array<double, 2>
  ElasticFrame::point_load_sum(const FrameFace face) const
  {
    return impl->point_load_sums[static_cast<unsigned int>(face)];
  }



  FrameLoadResultant
  ElasticFrame::point_load_resultant() const
  {
    Tensor<1, 2>       force;
    FrameLoadResultant r;
    impl->body->point_load_resultant(Point<2>(), force, r.moment);
    r.force = {{force[0], force[1]}};
    return r;
  }



  const std::vector<double> &
  ElasticFrame::point_spring_forces() const
  {
    return impl->body->point_spring_forces();
  }



  void
  ElasticFrame::add_point_spring(const FrameFace              face,
                                 const unsigned int           segment,
                                 const double                 t,
                                 const std::array<double, 2> &direction,
                                 const double                 stiffness,
                                 const double                 damping,
                                 const double reference_displacement,
                                 const double reference_velocity,
                                 const PointInterpolation interpolation,
                                 const double             position_weight)
  {
    impl->body->add_point_spring(impl->polyline(face),
                                 segment,
                                 t,
                                 Tensor<1, 2>({direction[0], direction[1]}),
                                 stiffness,
                                 damping,
                                 reference_displacement,
                                 reference_velocity,
                                 interpolation,
                                 position_weight);
  }



  void
  ElasticFrame::clear_point_springs()
  {
    impl->body->clear_point_springs();
  }



  FrameLoadResultant
  ElasticFrame::point_spring_resultant() const
  {
    Tensor<1, 2>       force;
    FrameLoadResultant r;
    impl->body->point_spring_resultant(Point<2>(), force, r.moment);
    r.force = {{force[0], force[1]}};
    return r;
  }



  void
  ElasticFrame::set_cell_pressure(const double pressure)
  {
    impl->cell_pressure = pressure;
    impl->body->set_pressure(frame_ids::left_outer, pressure);
    impl->body->set_pressure(frame_ids::right_outer, pressure);
  }



  void
  ElasticFrame::set_top_pressure(const double pressure)
  {
    impl->top_pressure = pressure;
    if (impl->top_control == TopControl::load)
      impl->body->set_pressure(frame_ids::top, pressure);
  }



  void
  ElasticFrame::set_rayleigh_damping(const double mass, const double stiffness)
  {
    impl->body->set_rayleigh_damping(mass, stiffness);
    impl->parameters.rayleigh_mass      = mass;
    impl->parameters.rayleigh_stiffness = stiffness;
  }



  // The top face keeps its shape: u_y = (u_y now − s) + s, s the mean.
  void
  ElasticFrame::switch_top_to_displacement_control()
  {
    if (impl->top_control == TopControl::displacement)
      return;
    impl->body->set_pressure(frame_ids::top, 0.);
    impl->top_group =
      impl->body->add_dirichlet_boundary(frame_ids::top,
                                         ComponentMask(
                                           std::vector<bool>{false, true}),
                                         top_displacement(),
                                         true);
    impl->top_control = TopControl::displacement;
  }



  void
  ElasticFrame::switch_top_to_load_control()
  {
    if (impl->top_control == TopControl::load)
      return;
    impl->body->remove_dirichlet(impl->top_group);
    impl->top_group   = numbers::invalid_unsigned_int;
    impl->top_control = TopControl::load;
    impl->body->set_pressure(frame_ids::top, impl->top_pressure);
  }



  TopControl
  ElasticFrame::top_control() const
  {
    return impl->top_control;
  }



  void
  ElasticFrame::set_top_displacement(const double displacement)
  {
    if (impl->top_control != TopControl::displacement)
      throw std::logic_error("fem::ElasticFrame::set_top_displacement: the "
                             "top is in load control");
    impl->body->set_dirichlet_value(impl->top_group, displacement);
  }



  void
  ElasticFrame::advance(const double dt)
  {
    impl->body->advance(dt);
  }



  void
  ElasticFrame::finish_step() const
  {
    impl->body->finish_step();
  }



  double
  ElasticFrame::time() const
  {
    return impl->body->time();
  }



  unsigned int
  ElasticFrame::n_factorizations() const
  {
    return impl->body->n_factorizations();
  }



  unsigned int
  ElasticFrame::n_deferred_steps() const
  {
    return impl->body->n_deferred_steps();
  }



  unsigned int
  ElasticFrame::n_threaded_woodbury_steps() const
  {
    return impl->body->n_threaded_woodbury_steps();
  }



  bool
  ElasticFrame::has_solve_thread() const
  {
    return impl->body->has_solve_thread();
  }



  std::array<double, 2>
  ElasticFrame::reaction_force(const FrameFace face) const
  {
    Tensor<1, 2> force;
    if (face == FrameFace::bottom)
      force = impl->body->reaction_force(impl->bottom_group);
    else if (face == FrameFace::top)
      {
        if (impl->top_control == TopControl::displacement)
          force = impl->body->reaction_force(impl->top_group);
        else
          force[1] =
            -impl->top_pressure *
            (impl->parameters.width + 2. * impl->parameters.membrane_thickness);
      }
    else
      throw std::invalid_argument("fem::ElasticFrame::reaction_force: only "
                                  "the bottom and top faces are supported");
    return {{force[0], force[1]}};
  }



  double
  ElasticFrame::top_displacement() const
  {
    return impl->body->boundary_mean_displacement(impl->top_mean);
  }



  double
  ElasticFrame::top_velocity() const
  {
    return impl->body->boundary_mean_velocity(impl->top_mean);
  }



  double
  ElasticFrame::kinetic_energy() const
  {
    return impl->body->kinetic_energy();
  }



  double
  ElasticFrame::strain_energy() const
  {
    return impl->body->strain_energy();
  }



  double
  ElasticFrame::point_load_work() const
  {
    return impl->body->point_load_work();
  }



  double
  ElasticFrame::external_work() const
  {
    return impl->body->external_work();
  }



  std::vector<ElasticFrame::CellOutline>
  ElasticFrame::deformed_cell_outlines(const unsigned int points_per_edge) const
  {
    std::vector<CellOutline> outlines;
    for (const auto &cell : impl->body->deformed_cell_outlines(points_per_edge))
      {
        CellOutline outline{cell.material, {}};
        for (const Point<2> &p : cell.points)
          outline.points.push_back({{p[0], p[1]}});
        outlines.push_back(std::move(outline));
      }
    return outlines;
  }



  void
  ElasticFrame::write_output(const std::string &directory,
                             const unsigned int step,
                             const double       time)
  {
    impl->body->write_output(directory, "frame", step, time);
  }



  FrameState
  ElasticFrame::get_state() const
  {
    FrameState state;
    state.body          = impl->body->get_state();
    state.top_control   = impl->top_control;
    state.top_pressure  = impl->top_pressure;
    state.cell_pressure = impl->cell_pressure;
    state.top_displacement =
      impl->top_control == TopControl::displacement ?
        impl->body->get_dirichlet_value(impl->top_group) :
        top_displacement();
    return state;
  }



  void
  ElasticFrame::set_state(const FrameState &state)
  {
    set_cell_pressure(state.cell_pressure);
    set_top_pressure(state.top_pressure);
    if (state.top_control != impl->top_control)
      {
        if (state.top_control == TopControl::displacement)
          switch_top_to_displacement_control();
        else
          switch_top_to_load_control();
      }
    if (state.top_control == TopControl::displacement)
      set_top_displacement(state.top_displacement);
    // Restores u, v, a and the offsets of the top face's shape.
    impl->body->set_state(state.body);
  }
} // namespace fem
