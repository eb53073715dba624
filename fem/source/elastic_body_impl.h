#ifndef fem_elastic_body_impl_h
#define fem_elastic_body_impl_h

// Private to fem/source (not installed): the data of fem::ElasticBody
// (fem/include/fem/elastic_body.h; doc/design.md §2.7–2.8) and the members
// that work on it. Each concept has a source file, which defines its
// members and instantiates them for dim = 2:
//
//   elastic_body.cc        construction, parameters, the public interface
//                          (it only forwards)
//   assembly.cc            DOFs, sparsity, M and K, the unit boundary loads
//                          and the load vector, the canonical DOF order
//   newmark.cc             Dirichlet groups and reactions, the effective
//                          matrix, the Newmark step and its deferred
//                          completion
//   point_springs.cc       point loads, point springs, the interface
//                          compliance and the Woodbury solve
//   boundary_polylines.cc  the face polylines, point interpolation
//   body_results.cc        energies, boundary means, point values, outlines,
//                          the critical time step
//   body_output.cc         DataOut, PVD and XDMF records
//   body_state.cc          checkpoints (get_state(), set_state())
//   condensation.cc        the static condensation of chosen materials'
//                          interiors (condensed_materials)
//   direct_solver.h/.cc    Amesos_Klu (TransposedDirectSolver)
//   compact_rows.h/.cc     M without its stored zeros (CompactRows), rows
//                          of a product
//   solve_thread.h/.cc     the worker thread (StepWorker)

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/generic_linear_algebra.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <fem/elastic_body.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "compact_rows.h"
#include "direct_solver.h"
#include "solve_thread.h"
#include <boost/container/small_vector.hpp>

#include <array>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fem
{
  // (Every source that includes this header works in deal.II's names.)
  using namespace dealii;

  namespace LA
  {
    using namespace dealii::LinearAlgebraTrilinos;
  }

  /// The few entries of a point's weights, held inline up to Q3 (no
  /// allocation per point load or spring).
  template <typename T>
  using PointVector = boost::container::small_vector<T, 8>;

  inline void
  sum_in_place(std::vector<double> &values, const MPI_Comm comm)
  {
    if (Utilities::MPI::n_mpi_processes(comm) > 1)
      {
        const int ierr = MPI_Allreduce(MPI_IN_PLACE,
                                       values.data(),
                                       static_cast<int>(values.size()),
                                       MPI_DOUBLE,
                                       MPI_SUM,
                                       comm);
        AssertThrowMPI(ierr);
      }
  }

  /// Plane-strain stress σ = λ tr(ε) I + 2μ ε (in-plane part).
  template <int dim>
  SymmetricTensor<2, dim>
  stress(const ElasticMaterial &material, const SymmetricTensor<2, dim> &eps)
  {
    return material.lame_lambda() * trace(eps) * unit_symmetric_tensor<dim>() +
           2. * material.shear_modulus() * eps;
  }



  // @sect3{The implementation class}

  template <int dim>
  class ElasticBody<dim>::Impl
  {
  public:
    struct DirichletGroup
    {
      bool active = true;
      /// Indices within the locally owned DOFs.
      std::vector<unsigned int> local_dofs;
      ComponentMask             components;
      double                    value = 0.;
    };

    struct PolylineNode
    {
      std::array<types::global_dof_index, dim> dofs;
      /// Index within the locally owned DOFs, or −1.
      std::array<int, dim> local;
      /// Index among the interface DOFs (all polyline DOFs).
      std::array<unsigned int, dim> interface;
    };

    /// One implicit point spring (add_point_spring()): its weights w_i =
    /// N_a(ξ) n_c on the interface DOFs, w·u being n·u at the point.
    struct PointSpring
    {
      PointVector<unsigned int> interface;
      PointVector<int>          local;
      PointVector<double>       weight;
      double                    stiffness              = 0.;
      double                    damping                = 0.;
      double                    reference_displacement = 0.;
      double                    reference_velocity     = 0.;
      double                    position_weight        = 1.;
      unsigned int              polyline               = 0;
    };

    struct Polyline
    {
      BoundaryPolyline<dim>     data;
      std::vector<PolylineNode> nodes;
    };

    struct BoundaryMean
    {
      types::boundary_id boundary_id;
      unsigned int       component;
      double             length;
    };

    /// The Newmark constants of the step under way (advance()).
    struct StepConstants
    {
      double dt = 0., c0 = 0., c1 = 0., c2 = 0., c3 = 0., c4 = 0., c5 = 0.;
      bool   newmark = false, step_mean = false;
    };

    /// One group of connected condensed DOFs (a platen's interior): u_c =
    /// T u_b on its interior DOFs c from the retained DOFs b next to them
    /// (map = T, interior × boundary). (condensation.cc)
    struct CondensedBlock
    {
      std::vector<unsigned int> interior, boundary;
      Eigen::MatrixXd           map;
    };

    /// M with the rows of the prescribed DOFs replaced by I, factorised:
    /// solves M x = b with x = 0 there (b must vanish there). (newmark.cc)
    struct MassSolver
    {
      explicit MassSolver(const Impl &impl);
      void
      solve(LA::MPI::Vector &x, const LA::MPI::Vector &b);

      LA::MPI::SparseMatrix          matrix;
      SolverControl                  control;
      TrilinosWrappers::SolverDirect direct;
    };

    /// @name Construction and parameters (elastic_body.cc)
    /// @{

    Impl(const Triangulation<dim>    &triangulation,
         const ElasticBodyParameters &parameters,
         const MPI_Comm               mpi_communicator);

    const ElasticMaterial &
    material(const typename Triangulation<dim>::cell_iterator &cell) const;

    /// @}
    /// @name Setup, assembly and loads (assembly.cc)
    /// @{

    void
    setup_system();
    void
    assemble_system();
    void
    assemble_boundary_loads();
    void
    make_canonical_order();

    void
    set_pressure(const types::boundary_id boundary_id, const double pressure);
    void
    set_traction(const types::boundary_id boundary_id,
                 const Tensor<1, dim>    &traction);
    void
    assemble_load(LA::MPI::Vector &load) const;

    /// @}
    /// @name Static condensation (condensation.cc)
    /// @{

    std::vector<char>
    find_condensed_dofs() const;
    /// Replaces K, M and the unit boundary loads by the reduced body's
    /// (nothing without condensed_materials).
    void
    condense();
    /// f_b += Tᵀ f_c, f_c = 0.
    void
    project_onto_retained(LA::MPI::Vector &f) const;
    /// u_c = T u_b.
    void
    expand_condensed(LA::MPI::Vector &u) const;
    void
    zero_condensed(LA::MPI::Vector &u) const;
    /// Throws if one of the locally owned DOFs is condensed (@p what names
    /// them in the message).
    void
    check_not_condensed(const std::vector<unsigned int> &local_dofs,
                        const std::string               &what) const;

    /// @}
    /// @name Dirichlet groups and the Newmark step (newmark.cc)
    /// @{

    std::vector<unsigned int>
    owned_boundary_dofs(const types::boundary_id boundary_id,
                        const ComponentMask     &components) const;

    unsigned int
    add_dirichlet_boundary(const types::boundary_id boundary_id,
                           const ComponentMask     &components,
                           const double             value,
                           const bool               keep_current_shape);
    unsigned int
    add_dirichlet_vertex(const Point<dim>    &vertex,
                         const ComponentMask &components,
                         const double         value);
    void
    remove_dirichlet(const unsigned int group);
    void
    set_dirichlet_value(const unsigned int group, const double value);
    double
    get_dirichlet_value(const unsigned int group) const;
    Tensor<1, dim>
    reaction_force(const unsigned int group) const;

    void
    invalidate_constraints();
    void
    collect_constrained_dofs();
    void
    factorize(const double dt);
    void
    compute_residual() const;

    void
    set_initial_condition(
      const std::function<Tensor<1, dim>(const Point<dim> &)> &u0,
      const std::function<Tensor<1, dim>(const Point<dim> &)> &v0);
    void
    advance(const double dt);

    /// The end of advance() once the increment is known: the state update,
    /// the loads and the work (all but the polylines).
    void
    complete_step();
    /// The new displacement and velocity of the interface DOFs from
    /// interface_increment, and the polylines from them.
    void
    update_interface_state();
    /// The springs' correction of the increment, then complete_step(); the
    /// interface DOFs keep the values update_interface_state() gave them.
    void
    complete_deferred_step();
    /// z and M w of the Newmark right-hand side (see advance()) for the
    /// current state and the constants in `step`, in mass_terms (and z in
    /// shifted_displacement), valid until the state or the factorisation
    /// changes.
    void
    compute_mass_terms();

    /// Waits for a step left to the worker thread.
    void
    finish_step() const
    {
      if (worker)
        worker->wait();
    }

    /// @}
    /// @name Point loads and point springs (point_springs.cc)
    /// @{

    void
    clear_point_loads();
    void
    add_point_load(const unsigned int       polyline,
                   const unsigned int       segment,
                   const double             t,
                   const Tensor<1, dim>    &force,
                   const PointInterpolation interpolation);
    std::vector<Tensor<1, dim>>
    polyline_nodal_loads(const unsigned int polyline) const;

    /// Sum and moment about @p center of the owned entries of a nodal load
    /// vector, at the reference support points of the DOFs. Collective.
    void
    load_resultant(const std::vector<double> &load,
                   const Point<dim>          &center,
                   Tensor<1, dim>            &force,
                   double                    &moment) const;

    void
    add_point_spring(const unsigned int       polyline,
                     const unsigned int       segment,
                     const double             t,
                     const Tensor<1, dim>    &direction,
                     const double             stiffness,
                     const double             damping,
                     const double             reference_displacement,
                     const double             reference_velocity,
                     const PointInterpolation interpolation,
                     const double             position_weight);

    void
    compute_interface_compliance();
    /// Solves for the increment; @p shift (or nullptr) times
    /// @p shift_factor is subtracted from the solution of A x = rhs. True
    /// if the springs' correction A⁻¹ W y is left to
    /// complete_deferred_step(): the increment is then final only on the
    /// interface DOFs (interface_increment).
    bool
    solve_with_springs(const double           load_factor,
                       const double           cv,
                       const double           c4,
                       const double           c5,
                       const LA::MPI::Vector *shift        = nullptr,
                       const double           shift_factor = 0.);
    void
    update_touched_compliance();
    void
    fill_spring_compliance(const unsigned int d);
    /// Replace spring_y = Wᵀ x₀ by y = G⁻¹ Wᵀ x₀ (see solve_with_springs).
    void
    solve_woodbury_directly(const std::vector<double> &kappa);
    void
    solve_woodbury_iteratively(const std::vector<double> &kappa);
    /// Up to this many springs the Woodbury matrix is factorised whole.
    static constexpr unsigned int direct_woodbury_limit = 64;

    /// start + wᵀ x of a spring, x given on the slots of the touched DOFs
    /// (a column of E = H W, or H W v).
    double
    spring_dot(const PointSpring &spring,
               const double      *slot_values,
               const double       start = 0.) const
    {
      double sum = start;
      for (unsigned int e = 0; e < spring.weight.size(); ++e)
        sum +=
          spring.weight[e] * slot_values[slot_position[spring.interface[e]]];
      return sum;
    }
    /// Column j of the lower triangle of G = K⁻¹ + Wᵀ S W, r × r
    /// column-major into g: G(i, j) = w_i · E e_j + δ_ij / κ_j.
    void
    woodbury_column(const unsigned int         j,
                    const std::vector<double> &kappa,
                    double                    *g) const
    {
      const unsigned int r      = springs.size();
      const double      *column = spring_compliance.col(j).data();
      for (unsigned int i = j; i < r; ++i)
        g[static_cast<std::size_t>(j) * r + i] = spring_dot(springs[i], column);
      g[static_cast<std::size_t>(j) * r + j] += 1. / kappa[j];
    }
    /// @}
    /// @name Boundary polylines (boundary_polylines.cc)
    /// @{

    unsigned int
    add_boundary_polyline(const types::boundary_id boundary_id,
                          const unsigned int       axis);
    const BoundaryPolyline<dim> &
    boundary_polyline(const unsigned int polyline) const;
    void
    update_polylines();
    PointVector<std::pair<unsigned int, double>>
    point_weights(const unsigned int       polyline,
                  const unsigned int       segment,
                  const double             t,
                  const PointInterpolation interpolation) const;

    /// @}
    /// @name Results (body_results.cc)
    /// @{

    void
    update_ghosts() const;
    template <typename Evaluator>
    auto
    evaluate_at(const Point<dim> &point, const Evaluator &evaluator) const;

    double
    kinetic_energy() const;
    double
    strain_energy() const;
    unsigned int
    add_boundary_mean(const types::boundary_id boundary_id,
                      const unsigned int       component);
    double
    boundary_mean_displacement(const unsigned int mean) const;
    double
    boundary_mean_velocity(const unsigned int mean) const;
    Tensor<1, dim>
    displacement_at(const Point<dim> &point) const;
    SymmetricTensor<2, dim>
    stress_at(const Point<dim> &point) const;
    std::vector<CellOutline>
    deformed_cell_outlines(const unsigned int points_per_edge) const;
    double
    estimate_critical_time_step(const unsigned int n_iterations) const;

    /// @}
    /// @name Output (body_output.cc)
    /// @{

    /// (@p step and @p time are the output's; they hide the members.)
    void
    write_output(const std::string &directory,
                 const std::string &basename,
                 const unsigned int step,
                 const double       time);

    /// @}
    /// @name Checkpoints (body_state.cc)
    /// @{

    BodyState
    get_state() const;
    void
    set_state(const BodyState &state);

    void
    to_canonical(const LA::MPI::Vector &v, std::vector<double> &out) const;
    void
    from_canonical(const std::vector<double> &in, LA::MPI::Vector &v) const;
    void
    to_canonical(const std::vector<double> &v, std::vector<double> &out) const;
    void
    from_canonical(const std::vector<double> &in, std::vector<double> &v) const;

    /// @}

    // The data. (The order is that of construction; worker comes last.)

    StepConstants step;

    LA::MPI::Vector mass_terms;
    bool            mass_terms_valid = false;
    double          mass_terms_dt    = 0.;

    MPI_Comm                  mpi_communicator;
    ElasticBodyParameters     parameters;
    const Triangulation<dim> &triangulation;
    FESystem<dim>             fe;
    MappingQ<dim>             mapping;
    DoFHandler<dim>           dof_handler;
    QGauss<dim>               quadrature;
    QGauss<dim - 1>           face_quadrature;

    IndexSet                             locally_owned_dofs;
    IndexSet                             locally_relevant_dofs;
    unsigned int                         n_owned = 0;
    std::vector<Point<dim>>              owned_support_points;
    std::vector<unsigned int>            owned_components;
    std::vector<types::global_dof_index> canonical_of_owned;

    LA::MPI::SparseMatrix mass_matrix;
    /// M without its stored zeros, for compute_mass_terms() on one rank
    /// (empty otherwise); formed with the factorisation.
    CompactRows           compact_mass;
    LA::MPI::SparseMatrix stiffness_matrix;
    LA::MPI::SparseMatrix effective_matrix;

    LA::MPI::Vector displacement, velocity, acceleration;
    LA::MPI::Vector load, next_load, rhs, increment, scratch;
    /// z of the one-product right-hand side (see advance()).
    LA::MPI::Vector         shifted_displacement;
    LA::MPI::Vector         dirichlet_offset;
    mutable LA::MPI::Vector residual;
    mutable LA::MPI::Vector ghosted_displacement, ghosted_velocity;
    mutable bool            ghosts_valid   = false;
    mutable bool            residual_valid = false;

    /// Unit boundary loads: key (boundary id, kind), kind < dim: traction
    /// component, kind = dim: pressure. Value: vector and coefficient.
    std::map<std::pair<types::boundary_id, unsigned int>,
             std::pair<LA::MPI::Vector, double>>
      boundary_loads;

    /// Point loads of add_point_load(); spring forces of the last step;
    /// their sum at the last step (for the work integral).
    std::vector<double> point_load, spring_load, previous_point_load;

    /// The DOFs of the polyline nodes: global index and local index (or
    /// −1), and the dense compliance S = A⁻¹ restricted to them (row-major;
    /// zero rows and columns at prescribed DOFs), valid for the current
    /// factorisation.
    std::vector<types::global_dof_index>            interface_dofs;
    std::vector<int>                                interface_local;
    std::map<types::global_dof_index, unsigned int> interface_index;
    std::vector<char>                               interface_prescribed;
    /// The position in constrained_local of each interface DOF, or −1.
    std::vector<int> interface_constraint;
    /// When the correction solve is deferred (solve_with_springs()): S W y,
    /// the increment of the interface DOFs, their new displacement and
    /// velocity.
    std::vector<double> interface_correction, interface_increment,
      interface_displacement, interface_velocity;
    std::vector<double>      interface_compliance;
    bool                     compliance_valid = false;
    std::vector<PointSpring> springs;
    /// Work vectors of the Woodbury update.
    std::vector<double> spring_beta, spring_y, woodbury;
    /// The springs' forces along their directions in the last step.
    std::vector<double> spring_force;
    /// H = S on the interface DOFs the springs touch, kept from window to
    /// window: slot_dofs[a] is the interface DOF of row and column a of
    /// touched_compliance, slot_position[k] the slot of interface DOF k (or
    /// −1); spring_compliance is E = H W.
    std::vector<unsigned int> slot_dofs;
    std::vector<int>          slot_position;
    std::vector<unsigned int> touched_scratch;
    Eigen::MatrixXd           touched_compliance, spring_compliance;
    /// The springs by their first interface DOF (the order E is built in).
    std::vector<unsigned int> spring_order;
    /// The springs of each polyline and their blocks of the Woodbury
    /// matrix, factorised (the preconditioner of solve_woodbury_iteratively).
    std::vector<std::vector<unsigned int>>   polyline_springs;
    std::vector<Eigen::LLT<Eigen::MatrixXd>> polyline_woodbury;
    /// Work space of solve_woodbury_iteratively, the blocks among it (kept:
    /// no allocation per window once the sizes have settled).
    std::vector<Eigen::MatrixXd> polyline_blocks;
    /// Whether this window's Woodbury step runs on the OpenMP threads: when
    /// E has more than parallel_woodbury_size entries, on one rank.
    bool                    woodbury_in_parallel   = false;
    static constexpr double parallel_woodbury_size = 1e5;
    Eigen::VectorXd cg_solution, cg_residual, cg_preconditioned, cg_direction,
      cg_product, polyline_part;
    LA::MPI::Vector correction;

    /// The condensed DOFs (empty without condensed_materials): a flag per
    /// DOF, their list, and their groups.
    std::vector<char>           is_condensed;
    std::vector<unsigned int>   condensed_local;
    std::vector<CondensedBlock> condensed_blocks;

    std::vector<DirichletGroup> dirichlet_groups;
    /// Locally owned constrained DOFs and the group that prescribes each.
    std::vector<unsigned int> constrained_local;
    std::vector<unsigned int> constrained_group;
    std::vector<double>       prescribed_increment;
    bool                      needs_factorization = true;
    double                    factorized_dt       = 0.;
    double                    diagonal_scale      = 1.;
    /// A = c_k K + c_m M before the prescribed rows are replaced.
    double       effective_stiffness_factor = 1., effective_mass_factor = 0.;
    unsigned int n_factorizations          = 0;
    unsigned int n_deferred_steps          = 0;
    unsigned int n_threaded_woodbury_steps = 0;
    std::unique_ptr<TransposedDirectSolver> solver;

    std::vector<Polyline>     polylines;
    std::vector<BoundaryMean> boundary_means;

    double time            = 0.;
    double external_work   = 0.;
    double point_load_work = 0.;
    /// Δt of the last step.
    double last_time_step = 0.;

    std::map<std::string, std::vector<std::pair<double, std::string>>>
                                                  pvd_records;
    std::map<std::string, std::vector<XDMFEntry>> xdmf_records;

    /// Runs complete_deferred_step() beside the caller
    /// (ElasticBodyParameters::overlap_solves), or nullptr. Last: it goes
    /// first, before the data its job works on.
    std::unique_ptr<StepWorker> worker;
  };
} // namespace fem

#endif
