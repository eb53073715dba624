#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/shared_tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/generic_linear_algebra.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <fem/elastic_body.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>
#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

namespace fem
{
  using namespace dealii;

  namespace LA
  {
    using namespace dealii::LinearAlgebraTrilinos;
  }

  namespace
  {
    /// Lagrange basis polynomial a over the nodes ξ_0..ξ_p, at ξ.
    double
    lagrange(const std::vector<double> &nodes,
             const unsigned int         a,
             const double               xi)
    {
      double value = 1.;
      for (unsigned int b = 0; b < nodes.size(); ++b)
        if (b != a)
          value *= (xi - nodes[b]) / (nodes[a] - nodes[b]);
      return value;
    }

    /// Plane-strain stress σ = λ tr(ε) I + 2μ ε (in-plane part).
    template <int dim>
    SymmetricTensor<2, dim>
    stress(const ElasticMaterial &material, const SymmetricTensor<2, dim> &eps)
    {
      return material.lame_lambda() * trace(eps) *
               unit_symmetric_tensor<dim>() +
             2. * material.shear_modulus() * eps;
    }

    /// The few entries of a point's weights, held inline up to Q3 (no
    /// allocation per point load or spring).
    template <typename T>
    using PointVector = boost::container::small_vector<T, 8>;

    void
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

    /// σ_xx, σ_yy, σ_xy, σ_zz and von Mises stress for DataOut.
    template <int dim>
    class StressPostprocessor : public DataPostprocessor<dim>
    {
    public:
      explicit StressPostprocessor(const ElasticBodyParameters &parameters)
        : parameters(parameters)
      {}

      std::vector<std::string>
      get_names() const override
      {
        return {"sigma_xx", "sigma_yy", "sigma_xy", "sigma_zz", "von_mises"};
      }

      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        return std::vector<
          DataComponentInterpretation::DataComponentInterpretation>(
          5, DataComponentInterpretation::component_is_scalar);
      }

      UpdateFlags
      get_needed_update_flags() const override
      {
        return update_gradients;
      }

      void
      evaluate_vector_field(
        const DataPostprocessorInputs::Vector<dim> &inputs,
        std::vector<Vector<double>> &computed_quantities) const override
      {
        const auto             cell = inputs.template get_cell<dim>();
        const ElasticMaterial &material =
          parameters.materials.at(cell->material_id());
        for (unsigned int q = 0; q < computed_quantities.size(); ++q)
          {
            SymmetricTensor<2, dim> eps;
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = i; j < dim; ++j)
                eps[i][j] = 0.5 * (inputs.solution_gradients[q][i][j] +
                                   inputs.solution_gradients[q][j][i]);
            const SymmetricTensor<2, dim> s = stress(material, eps);
            const double s_zz = material.lame_lambda() * trace(eps);
            const double s_xx = s[0][0], s_yy = s[1][1], s_xy = s[0][1];
            computed_quantities[q](0) = s_xx;
            computed_quantities[q](1) = s_yy;
            computed_quantities[q](2) = s_xy;
            computed_quantities[q](3) = s_zz;
            computed_quantities[q](4) =
              std::sqrt(0.5 * ((s_xx - s_yy) * (s_xx - s_yy) +
                               (s_yy - s_zz) * (s_yy - s_zz) +
                               (s_zz - s_xx) * (s_zz - s_xx)) +
                        3. * s_xy * s_xy);
          }
      }

    private:
      const ElasticBodyParameters &parameters;
    };

    /**
     * A x = b by Amesos_Klu, given Aᵀ: Amesos factorises a row-major
     * matrix as KLU's column-major one, that is its transpose, and would
     * solve with KLU's transposed substitutions (a dot product per row,
     * one dependent addition after another); solving with the transpose of
     * Aᵀ runs the plain ones (38 against 46 µs a solve on the coupled
     * case's frame, tests/bench/README.md).
     */
    class TransposedDirectSolver
    {
    public:
      void
      initialize(const LA::MPI::SparseMatrix &transposed)
      {
        // Amesos keeps the operator non-const; it only reads it.
        problem.SetOperator(
          const_cast<Epetra_CrsMatrix *>(&transposed.trilinos_matrix()));
        Amesos factory;
        solver.reset(factory.Create("Amesos_Klu", problem));
        AssertThrow(solver != nullptr, ExcMessage("Amesos_Klu is missing"));
        AssertThrow(solver->SetUseTranspose(true) == 0 &&
                      solver->SymbolicFactorization() == 0 &&
                      solver->NumericFactorization() == 0,
                    ExcMessage("the factorisation of the effective matrix "
                               "failed (is it singular?)"));
      }

      void
      solve(LA::MPI::Vector &x, const LA::MPI::Vector &b)
      {
        problem.SetLHS(&x.trilinos_vector());
        problem.SetRHS(const_cast<Epetra_MultiVector *>(
          static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
        AssertThrow(solver->Solve() == 0,
                    ExcMessage("the direct solve of the effective matrix "
                               "failed"));
      }

    private:
      Epetra_LinearProblem               problem;
      std::unique_ptr<Amesos_BaseSolver> solver;
    };

    /**
     * One job at a time on a thread of its own (ElasticBodyParameters::
     * overlap_solves): run() hands a job over and returns, wait() returns
     * once it is done and rethrows what it threw. Jobs come every window,
     * a few hundred microseconds apart, so the thread polls for 200 µs
     * before it sleeps (a sleeping thread needs a system call and the
     * scheduler to wake).
     */
    class StepWorker
    {
    public:
      StepWorker()
        : thread([this]() { loop(); })
      {}

      ~StepWorker()
      {
        {
          std::lock_guard<std::mutex> lock(mutex);
          stopping = true;
        }
        wake.notify_one();
        thread.join();
      }

      void
      run(std::function<void()> new_job)
      {
        {
          std::lock_guard<std::mutex> lock(mutex);
          job = std::move(new_job);
          pending.store(true, std::memory_order_release);
        }
        wake.notify_one();
      }

      void
      wait()
      {
        if (!poll(
              [this]() { return !pending.load(std::memory_order_acquire); }))
          {
            std::unique_lock<std::mutex> lock(mutex);
            done.wait(lock, [this]() {
              return !pending.load(std::memory_order_acquire);
            });
          }
        if (error)
          std::rethrow_exception(std::exchange(error, nullptr));
      }

    private:
      /// True once @p ready holds, false after the polling time.
      template <typename Predicate>
      static bool
      poll(const Predicate &ready)
      {
        const auto end =
          std::chrono::steady_clock::now() + std::chrono::microseconds(200);
        // (Yielding, the poll gives way to any other thread that is ready
        // to run on this core.)
        for (unsigned int k = 1;; ++k)
          if (ready())
            return true;
          else if (k % 16 == 0 && std::chrono::steady_clock::now() > end)
            return false;
          else
            std::this_thread::yield();
      }

      void
      loop()
      {
        while (true)
          {
            poll([this]() { return pending.load(std::memory_order_acquire); });
            std::function<void()> current;
            {
              std::unique_lock<std::mutex> lock(mutex);
              wake.wait(lock, [this]() {
                return stopping || pending.load(std::memory_order_acquire);
              });
              if (!pending.load(std::memory_order_acquire))
                return;
              current = std::move(job);
            }
            try
              {
                current();
              }
            catch (...)
              {
                error = std::current_exception();
              }
            {
              std::lock_guard<std::mutex> lock(mutex);
              pending.store(false, std::memory_order_release);
            }
            done.notify_all();
          }
      }

      std::mutex              mutex;
      std::condition_variable wake, done;
      std::function<void()>   job;
      std::atomic<bool>       pending{false};
      bool                    stopping = false;
      std::exception_ptr      error;
      std::thread             thread;
    };
  } // namespace



  // @sect3{The implementation class}

  template <int dim>
  class ElasticBody<dim>::Impl
  {
  public:
    Impl(const Triangulation<dim>    &triangulation,
         const ElasticBodyParameters &parameters,
         const MPI_Comm               mpi_communicator);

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

    void
    setup_system();
    void
    assemble_system();
    void
    assemble_boundary_loads();
    void
    make_canonical_order();

    const ElasticMaterial &
    material(const typename Triangulation<dim>::cell_iterator &cell) const;

    std::vector<unsigned int>
    owned_boundary_dofs(const types::boundary_id boundary_id,
                        const ComponentMask     &components) const;

    void
    invalidate_constraints();
    void
    collect_constrained_dofs();
    void
    factorize(const double dt);
    void
    assemble_load(LA::MPI::Vector &load) const;
    void
    compute_residual() const;

    /// Sum and moment about @p center of the owned entries of a nodal load
    /// vector, at the reference support points of the DOFs. Collective.
    void
    load_resultant(const std::vector<double> &load,
                   const Point<dim>          &center,
                   Tensor<1, dim>            &force,
                   double                    &moment) const;
    void
    update_ghosts() const;
    void
    update_polylines();
    PointVector<std::pair<unsigned int, double>>
    point_weights(const unsigned int       polyline,
                  const unsigned int       segment,
                  const double             t,
                  const PointInterpolation interpolation) const;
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
    /// The Newmark constants of the step under way (advance()).
    struct StepConstants
    {
      double dt = 0., c0 = 0., c1 = 0., c2 = 0., c3 = 0., c4 = 0., c5 = 0.;
      bool   newmark = false, step_mean = false;
    };
    StepConstants step;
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

    LA::MPI::Vector mass_terms;
    bool            mass_terms_valid = false;
    double          mass_terms_dt    = 0.;

    /// Waits for a step left to the worker thread.
    void
    finish_step() const
    {
      if (worker)
        worker->wait();
    }
    /// Replace spring_y = Wᵀ x₀ by y = G⁻¹ Wᵀ x₀ (see solve_with_springs).
    void
    solve_woodbury_directly(const std::vector<double> &kappa);
    void
    solve_woodbury_iteratively(const std::vector<double> &kappa);
    /// Up to this many springs the Woodbury matrix is factorised whole.
    static constexpr unsigned int direct_woodbury_limit = 64;
    /// M with the rows of the prescribed DOFs replaced by I, factorised:
    /// solves M x = b with x = 0 there (b must vanish there).
    struct MassSolver
    {
      explicit MassSolver(const Impl &impl);
      void
      solve(LA::MPI::Vector &x, const LA::MPI::Vector &b);

      LA::MPI::SparseMatrix          matrix;
      SolverControl                  control;
      TrilinosWrappers::SolverDirect direct;
    };

    void
    to_canonical(const LA::MPI::Vector &v, std::vector<double> &out) const;
    void
    from_canonical(const std::vector<double> &in, LA::MPI::Vector &v) const;
    void
    to_canonical(const std::vector<double> &v, std::vector<double> &out) const;
    void
    from_canonical(const std::vector<double> &in, std::vector<double> &v) const;

    template <typename Evaluator>
    auto
    evaluate_at(const Point<dim> &point, const Evaluator &evaluator) const;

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
    /// H = S on the interface DOFs the springs touch, kept from window to
    /// window: slot_dofs[a] is the interface DOF of row and column a of
    /// touched_compliance, slot_position[k] the slot of interface DOF k (or
    /// −1); spring_compliance is E = H W.
    std::vector<unsigned int> slot_dofs;
    std::vector<int>          slot_position;
    std::vector<unsigned int> touched_scratch;
    Eigen::MatrixXd           touched_compliance, spring_compliance;
    void
    update_touched_compliance();
    /// The springs of each polyline and their blocks of the Woodbury
    /// matrix, factorised (the preconditioner of solve_woodbury_iteratively).
    std::vector<std::vector<unsigned int>>   polyline_springs;
    std::vector<Eigen::LLT<Eigen::MatrixXd>> polyline_woodbury;
    /// Work space of solve_woodbury_iteratively (kept: no allocation per
    /// window once the sizes have settled).
    Eigen::MatrixXd woodbury_block;
    Eigen::VectorXd cg_solution, cg_residual, cg_preconditioned, cg_direction,
      cg_product, compliance_product, polyline_part;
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
    /// The lower triangle of G = K⁻¹ + Wᵀ S W for the springs spring(0), …,
    /// spring(n − 1), column-major n × n into g: G(i, j) = w_i · E e_j +
    /// δ_ij / κ_j.
    template <typename SpringIndex>
    void
    woodbury_lower_triangle(const unsigned int         n,
                            const SpringIndex         &spring,
                            const std::vector<double> &kappa,
                            double                    *g) const
    {
      for (unsigned int j = 0; j < n; ++j)
        {
          const double *column = spring_compliance.col(spring(j)).data();
          for (unsigned int i = j; i < n; ++i)
            g[static_cast<std::size_t>(j) * n + i] =
              spring_dot(springs[spring(i)], column);
          g[static_cast<std::size_t>(j) * n + j] += 1. / kappa[spring(j)];
        }
    }
    LA::MPI::Vector correction;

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
    unsigned int n_factorizations = 0;
    unsigned int n_deferred_steps = 0;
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



  template <int dim>
  ElasticBody<dim>::Impl::Impl(const Triangulation<dim>    &triangulation,
                               const ElasticBodyParameters &parameters,
                               const MPI_Comm               mpi_communicator)
    : mpi_communicator(mpi_communicator)
    , parameters(parameters)
    , triangulation(triangulation)
    , fe(FE_Q<dim>(parameters.degree), dim)
    , mapping(parameters.mapping_degree)
    , dof_handler(triangulation)
    , quadrature(parameters.degree + 1)
    , face_quadrature(parameters.degree + 1)
  {
    AssertThrow(dim == 2, ExcMessage("fem::ElasticBody is plane strain, 2D"));
    AssertThrow(parameters.degree >= 1, ExcMessage("need degree >= 1"));
    // Eigen blocks its dense products (the Woodbury factorisation) by the
    // cache sizes it reads off the CPU, and the blocking sets the order of
    // the sums: fixed sizes give the same bits on every machine (README.md,
    // "Reproducibility").
    Eigen::setCpuCacheSizes(32 * 1024, 512 * 1024, 4 * 1024 * 1024);
    AssertThrow(Utilities::MPI::n_mpi_processes(mpi_communicator) == 1 ||
                  dynamic_cast<const parallel::shared::Triangulation<dim> *>(
                    &triangulation) != nullptr,
                ExcMessage("fem::ElasticBody on more than one rank needs a "
                           "parallel::shared::Triangulation"));
    AssertThrow(!triangulation.has_hanging_nodes(),
                ExcMessage("fem::ElasticBody needs a conforming mesh"));
    AssertThrow(parameters.rayleigh_mass >= 0. &&
                  parameters.rayleigh_stiffness >= 0.,
                ExcMessage("Rayleigh coefficients must be >= 0"));
    // The worker thread only on a lone rank, and only with a core to spare
    // for it on this machine (the sweep's ranks share the cores).
    if (parameters.overlap_solves && parameters.solve_thread &&
        Utilities::MPI::n_mpi_processes(mpi_communicator) == 1 &&
        std::thread::hardware_concurrency() >=
          2 * Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD))
      worker = std::make_unique<StepWorker>();
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        const auto it = parameters.materials.find(cell->material_id());
        AssertThrow(it != parameters.materials.end(),
                    ExcMessage("no material for material id " +
                               std::to_string(cell->material_id())));
        const ElasticMaterial &m = it->second;
        AssertThrow(m.young_modulus > 0. && m.density > 0. &&
                      m.poisson_ratio > -1. && m.poisson_ratio < 0.5,
                    ExcMessage("material " +
                               std::to_string(cell->material_id()) +
                               ": need E > 0, ρ > 0, −1 < ν < 0.5"));
      }

    setup_system();
    assemble_system();
    assemble_boundary_loads();
    make_canonical_order();
  }



  template <int dim>
  const ElasticMaterial &
  ElasticBody<dim>::Impl::material(
    const typename Triangulation<dim>::cell_iterator &cell) const
  {
    return parameters.materials.at(cell->material_id());
  }



  // @sect4{Setup: DOFs, sparsity, vectors}

  template <int dim>
  void
  ElasticBody<dim>::Impl::setup_system()
  {
    dof_handler.distribute_dofs(fe);
    locally_owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant_dofs);
    n_owned = locally_owned_dofs.n_elements();
    AssertThrow(locally_owned_dofs.is_contiguous(),
                ExcMessage("expected contiguous locally owned DOFs"));

    TrilinosWrappers::SparsityPattern sparsity(locally_owned_dofs,
                                               locally_owned_dofs,
                                               locally_relevant_dofs,
                                               mpi_communicator);
    DoFTools::make_sparsity_pattern(dof_handler,
                                    sparsity,
                                    AffineConstraints<double>(),
                                    false,
                                    Utilities::MPI::this_mpi_process(
                                      mpi_communicator));
    sparsity.compress();
    mass_matrix.reinit(sparsity);
    stiffness_matrix.reinit(sparsity);
    effective_matrix.reinit(sparsity);

    for (LA::MPI::Vector *v : {&displacement,
                               &velocity,
                               &acceleration,
                               &load,
                               &next_load,
                               &rhs,
                               &increment,
                               &scratch,
                               &shifted_displacement,
                               &mass_terms,
                               &dirichlet_offset,
                               &residual})
      v->reinit(locally_owned_dofs, mpi_communicator);
    ghosted_displacement.reinit(locally_owned_dofs,
                                locally_relevant_dofs,
                                mpi_communicator);
    ghosted_velocity.reinit(locally_owned_dofs,
                            locally_relevant_dofs,
                            mpi_communicator);
    point_load.assign(n_owned, 0.);
    spring_load.assign(n_owned, 0.);
    previous_point_load.assign(n_owned, 0.);
    correction.reinit(locally_owned_dofs, mpi_communicator);

    // Support point and component of every locally owned DOF.
    owned_support_points.resize(n_owned);
    owned_components.resize(n_owned);
    const Quadrature<dim> support_quadrature(fe.get_unit_support_points());
    FEValues<dim>         fe_values(mapping,
                            fe,
                            support_quadrature,
                            update_quadrature_points);
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (locally_owned_dofs.is_element(dofs[i]))
              {
                const unsigned int k =
                  locally_owned_dofs.index_within_set(dofs[i]);
                owned_support_points[k] = fe_values.quadrature_point(i);
                owned_components[k]     = fe.system_to_component_index(i).first;
              }
        }
  }



  // @sect4{Mass and stiffness matrices}

  // K_ij = ∫ λ div φ_i div φ_j + 2μ ε(φ_i) : ε(φ_j),  M_ij = ∫ ρ φ_i · φ_j
  // (plane strain, doc/design.md §2.7). Both are assembled once.
  template <int dim>
  void
  ElasticBody<dim>::Impl::assemble_system()
  {
    FEValues<dim>      fe_values(mapping,
                            fe,
                            quadrature,
                            update_values | update_gradients |
                              update_JxW_values);
    const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
    FullMatrix<double> cell_mass(dofs_per_cell, dofs_per_cell);
    FullMatrix<double> cell_stiffness(dofs_per_cell, dofs_per_cell);
    std::vector<types::global_dof_index> dofs(dofs_per_cell);
    std::vector<SymmetricTensor<2, dim>> eps(dofs_per_cell);
    std::vector<double>                  div(dofs_per_cell);
    const FEValuesExtractors::Vector     u(0);
    AffineConstraints<double>            no_constraints;
    no_constraints.close();

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_mass                     = 0.;
          cell_stiffness                = 0.;
          const ElasticMaterial &m      = material(cell);
          const double           lambda = m.lame_lambda();
          const double           mu     = m.shear_modulus();
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              const double JxW = fe_values.JxW(q);
              for (unsigned int i = 0; i < dofs_per_cell; ++i)
                {
                  eps[i] = fe_values[u].symmetric_gradient(i, q);
                  div[i] = trace(eps[i]);
                }
              for (unsigned int i = 0; i < dofs_per_cell; ++i)
                {
                  const unsigned int ci = fe.system_to_component_index(i).first;
                  for (unsigned int j = 0; j < dofs_per_cell; ++j)
                    {
                      cell_stiffness(i, j) += (lambda * div[i] * div[j] +
                                               2. * mu * (eps[i] * eps[j])) *
                                              JxW;
                      if (fe.system_to_component_index(j).first == ci)
                        cell_mass(i, j) += m.density *
                                           fe_values.shape_value(i, q) *
                                           fe_values.shape_value(j, q) * JxW;
                    }
                }
            }
          cell->get_dof_indices(dofs);
          no_constraints.distribute_local_to_global(cell_mass,
                                                    dofs,
                                                    mass_matrix);
          no_constraints.distribute_local_to_global(cell_stiffness,
                                                    dofs,
                                                    stiffness_matrix);
        }
    mass_matrix.compress(VectorOperation::add);
    stiffness_matrix.compress(VectorOperation::add);
  }



  // @sect4{Unit boundary loads}

  // For every boundary id: f_i = ∫ −n·φ_i ds (unit pressure on the reference
  // normal) and f_i = ∫ φ_i,c ds (unit traction in direction c). Loads are
  // then combinations of these vectors: no assembly during the steps.
  template <int dim>
  void
  ElasticBody<dim>::Impl::assemble_boundary_loads()
  {
    FEFaceValues<dim>                    fe_face_values(mapping,
                                     fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors |
                                       update_JxW_values);
    const unsigned int                   dofs_per_cell = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> dofs(dofs_per_cell);

    for (const types::boundary_id b : triangulation.get_boundary_ids())
      for (unsigned int kind = 0; kind <= dim; ++kind)
        boundary_loads[{b, kind}].first.reinit(locally_owned_dofs,
                                               mpi_communicator);

    std::vector<Vector<double>> cell_load(dim + 1,
                                          Vector<double>(dofs_per_cell));
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              fe_face_values.reinit(cell, f);
              for (auto &v : cell_load)
                v = 0.;
              for (const unsigned int q :
                   fe_face_values.quadrature_point_indices())
                for (unsigned int i = 0; i < dofs_per_cell; ++i)
                  {
                    const unsigned int c =
                      fe.system_to_component_index(i).first;
                    const double phi_JxW =
                      fe_face_values.shape_value(i, q) * fe_face_values.JxW(q);
                    cell_load[c](i) += phi_JxW;
                    cell_load[dim](i) -=
                      fe_face_values.normal_vector(q)[c] * phi_JxW;
                  }
              cell->get_dof_indices(dofs);
              for (unsigned int kind = 0; kind <= dim; ++kind)
                boundary_loads[{cell->face(f)->boundary_id(), kind}].first.add(
                  dofs, cell_load[kind]);
            }
    for (auto &entry : boundary_loads)
      entry.second.first.compress(VectorOperation::add);
  }



  // @sect4{A rank-independent order of the DOFs}

  // The order in which a serial enumeration cell by cell meets the DOFs; the
  // cells and their local DOFs come in the same order on every partition.
  template <int dim>
  void
  ElasticBody<dim>::Impl::make_canonical_order()
  {
    std::vector<types::global_dof_index> canonical(dof_handler.n_dofs(),
                                                   numbers::invalid_dof_index);
    types::global_dof_index              next = 0;
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        cell->get_dof_indices(dofs);
        for (const types::global_dof_index i : dofs)
          if (canonical[i] == numbers::invalid_dof_index)
            canonical[i] = next++;
      }
    AssertThrow(next == dof_handler.n_dofs(), ExcInternalError());
    canonical_of_owned.resize(n_owned);
    for (unsigned int k = 0; k < n_owned; ++k)
      canonical_of_owned[k] = canonical[locally_owned_dofs.nth_index_in_set(k)];
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::to_canonical(const LA::MPI::Vector &v,
                                       std::vector<double>   &out) const
  {
    out.assign(dof_handler.n_dofs(), 0.);
    const double *values = v.begin();
    for (unsigned int k = 0; k < n_owned; ++k)
      out[canonical_of_owned[k]] = values[k];
    sum_in_place(out, mpi_communicator);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::to_canonical(const std::vector<double> &v,
                                       std::vector<double>       &out) const
  {
    out.assign(dof_handler.n_dofs(), 0.);
    for (unsigned int k = 0; k < n_owned; ++k)
      out[canonical_of_owned[k]] = v[k];
    sum_in_place(out, mpi_communicator);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::from_canonical(const std::vector<double> &in,
                                         LA::MPI::Vector           &v) const
  {
    AssertThrow(in.size() == dof_handler.n_dofs(),
                ExcMessage("state vector has " + std::to_string(in.size()) +
                           " entries, the body " +
                           std::to_string(dof_handler.n_dofs()) + " DOFs"));
    double *values = v.begin();
    for (unsigned int k = 0; k < n_owned; ++k)
      values[k] = in[canonical_of_owned[k]];
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::from_canonical(const std::vector<double> &in,
                                         std::vector<double>       &v) const
  {
    AssertThrow(in.size() == dof_handler.n_dofs(),
                ExcMessage("state vector size does not match the DOFs"));
    v.resize(n_owned);
    for (unsigned int k = 0; k < n_owned; ++k)
      v[k] = in[canonical_of_owned[k]];
  }



  // @sect4{Prescribed displacements}

  template <int dim>
  std::vector<unsigned int>
  ElasticBody<dim>::Impl::owned_boundary_dofs(
    const types::boundary_id boundary_id,
    const ComponentMask     &components) const
  {
    std::vector<unsigned int>            local;
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() &&
            cell->face(f)->boundary_id() == boundary_id)
          {
            cell->face(f)->get_dof_indices(face_dofs);
            for (unsigned int j = 0; j < face_dofs.size(); ++j)
              if (components[fe.face_system_to_component_index(j, f).first] &&
                  locally_owned_dofs.is_element(face_dofs[j]))
                local.push_back(
                  locally_owned_dofs.index_within_set(face_dofs[j]));
          }
    std::sort(local.begin(), local.end());
    local.erase(std::unique(local.begin(), local.end()), local.end());
    return local;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::invalidate_constraints()
  {
    needs_factorization = true;
    residual_valid      = false;
    collect_constrained_dofs();
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::collect_constrained_dofs()
  {
    // A DOF in several groups takes the value of the last one.
    std::map<unsigned int, unsigned int> group_of_dof;
    for (unsigned int g = 0; g < dirichlet_groups.size(); ++g)
      if (dirichlet_groups[g].active)
        for (const unsigned int k : dirichlet_groups[g].local_dofs)
          group_of_dof[k] = g;
    constrained_local.clear();
    constrained_group.clear();
    for (const auto &[k, g] : group_of_dof)
      {
        constrained_local.push_back(k);
        constrained_group.push_back(g);
      }
  }



  // @sect4{The effective matrix}

  // A = (1 + c1 α_K) K + (c0 + c1 α_M) M with the rows of the prescribed DOFs
  // replaced by d·I (d = mean diagonal there), factorised with Amesos_Klu
  // (given as Aᵀ, see TransposedDirectSolver).
  template <int dim>
  void
  ElasticBody<dim>::Impl::factorize(const double dt)
  {
    double c_k = 1., c_m = 0.;
    if (parameters.integration == TimeIntegration::newmark)
      {
        const double beta = 0.25, gamma = 0.5;
        const double c0 = 1. / (beta * dt * dt), c1 = gamma / (beta * dt);
        c_k = 1. + c1 * parameters.rayleigh_stiffness;
        c_m = c0 + c1 * parameters.rayleigh_mass;
      }
    effective_stiffness_factor = c_k;
    effective_mass_factor      = c_m;
    effective_matrix.copy_from(stiffness_matrix);
    effective_matrix *= c_k;
    if (c_m != 0.)
      effective_matrix.add(c_m, mass_matrix);

    std::vector<types::global_dof_index> rows;
    rows.reserve(constrained_local.size());
    double diagonal_sum = 0.;
    for (const unsigned int k : constrained_local)
      {
        rows.push_back(locally_owned_dofs.nth_index_in_set(k));
        diagonal_sum += effective_matrix.diag_element(rows.back());
      }
    const double n_rows =
      Utilities::MPI::sum(static_cast<double>(rows.size()), mpi_communicator);
    diagonal_sum   = Utilities::MPI::sum(diagonal_sum, mpi_communicator);
    diagonal_scale = n_rows > 0 ? diagonal_sum / n_rows : 1.;
    // The solver takes Aᵀ: A is symmetric but for its replaced rows, so Aᵀ
    // is the matrix with the columns of the prescribed DOFs replaced.
    std::vector<char> prescribed(dof_handler.n_dofs(), 0);
    for (const std::vector<types::global_dof_index> &part :
         Utilities::MPI::all_gather(mpi_communicator, rows))
      for (const types::global_dof_index k : part)
        prescribed[k] = 1;
    for (const types::global_dof_index row : locally_owned_dofs)
      for (auto entry = effective_matrix.begin(row);
           entry != effective_matrix.end(row);
           ++entry)
        if (prescribed[entry->column()])
          entry->value() = entry->column() == row ? diagonal_scale : 0.;
    effective_matrix.compress(VectorOperation::insert);

    solver = std::make_unique<TransposedDirectSolver>();
    solver->initialize(effective_matrix);
    factorized_dt       = dt;
    needs_factorization = false;
    compliance_valid    = false;
    mass_terms_valid    = false;
    ++n_factorizations;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::assemble_load(LA::MPI::Vector &f) const
  {
    f = 0.;
    for (const auto &entry : boundary_loads)
      if (entry.second.second != 0.)
        f.add(entry.second.second, entry.second.first);
    double *values = f.begin();
    for (unsigned int k = 0; k < n_owned; ++k)
      values[k] += point_load[k];
  }



  // r = M a + C v + K u − f: at the prescribed DOFs, the support's force on
  // the body.
  template <int dim>
  void
  ElasticBody<dim>::Impl::compute_residual() const
  {
    if (residual_valid)
      return;
    LA::MPI::Vector tmp(displacement);
    if (parameters.integration == TimeIntegration::newmark &&
        parameters.load_timing == LoadTiming::step_mean)
      {
        // The step means ū = u − Δt v/2 + Δt² a/4, v̄ = v − Δt a/2 (a the
        // mean acceleration): r̄ = M a + C v̄ + K ū − f̄.
        const double    dt = last_time_step;
        LA::MPI::Vector v_mean(velocity);
        v_mean.add(-0.5 * dt, acceleration);
        tmp.add(-0.5 * dt, velocity, 0.25 * dt * dt, acceleration);
        tmp.add(parameters.rayleigh_stiffness, v_mean);
        stiffness_matrix.vmult(residual, tmp);
        tmp = acceleration;
        tmp.add(parameters.rayleigh_mass, v_mean);
        mass_matrix.vmult_add(residual, tmp);
      }
    else if (parameters.integration == TimeIntegration::newmark)
      {
        tmp.add(parameters.rayleigh_stiffness, velocity);
        stiffness_matrix.vmult(residual, tmp);
        tmp = acceleration;
        tmp.add(parameters.rayleigh_mass, velocity);
        mass_matrix.vmult_add(residual, tmp);
      }
    else
      stiffness_matrix.vmult(residual, tmp);
    residual.add(-1., load);
    residual_valid = true;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::load_resultant(const std::vector<double> &load,
                                         const Point<dim>          &center,
                                         Tensor<1, dim>            &force,
                                         double &moment) const
  {
    double sums[3] = {0., 0., 0.};
    for (unsigned int k = 0; k < n_owned; ++k)
      {
        const unsigned int c = owned_components[k];
        const double       f = load[k];
        sums[c] += f;
        // (x − center) × f e_c
        sums[2] += c == 0 ? -(owned_support_points[k][1] - center[1]) * f :
                            (owned_support_points[k][0] - center[0]) * f;
      }
    Utilities::MPI::sum(ArrayView<const double>(sums, 3),
                        mpi_communicator,
                        ArrayView<double>(sums, 3));
    force[0] = sums[0];
    force[1] = sums[1];
    moment   = sums[2];
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::update_ghosts() const
  {
    if (ghosts_valid)
      return;
    ghosted_displacement = displacement;
    ghosted_velocity     = velocity;
    ghosts_valid         = true;
  }



  // Every rank gets the positions and velocities of all polyline nodes: the
  // owners fill in their entries and one all-reduce sums them.
  template <int dim>
  void
  ElasticBody<dim>::Impl::update_polylines()
  {
    std::size_t n = 0;
    for (const Polyline &p : polylines)
      n += p.nodes.size();
    std::vector<double> buffer(2 * dim * n, 0.);
    const double       *u = displacement.begin();
    const double       *v = velocity.begin();
    std::size_t         i = 0;
    for (const Polyline &p : polylines)
      for (const PolylineNode &node : p.nodes)
        {
          for (unsigned int c = 0; c < dim; ++c)
            if (node.local[c] >= 0)
              {
                buffer[i + c]       = u[node.local[c]];
                buffer[i + dim + c] = v[node.local[c]];
              }
          i += 2 * dim;
        }
    sum_in_place(buffer, mpi_communicator);
    i = 0;
    for (Polyline &p : polylines)
      for (unsigned int a = 0; a < p.nodes.size(); ++a)
        {
          for (unsigned int c = 0; c < dim; ++c)
            {
              p.data.points[a][c] =
                p.data.reference_points[a][c] + buffer[i + c];
              p.data.velocities[a][c] = buffer[i + dim + c];
            }
          i += 2 * dim;
        }
  }



  // @sect4{Implicit point springs (doc/design.md §2.8)}

  // S = A⁻¹ on the interface DOFs, one solve per free interface DOF. A is
  // symmetric on the free DOFs, and its prescribed rows are identity rows
  // scaled by d, so columns of free DOFs vanish at the prescribed rows.
  template <int dim>
  void
  ElasticBody<dim>::Impl::compute_interface_compliance()
  {
    const unsigned int n = interface_dofs.size();
    std::vector<char>  constrained(n_owned, 0);
    for (const unsigned int k : constrained_local)
      constrained[k] = 1;
    std::vector<double> prescribed(n, 0.);
    for (unsigned int i = 0; i < n; ++i)
      if (interface_local[i] >= 0 && constrained[interface_local[i]])
        prescribed[i] = 1.;
    sum_in_place(prescribed, mpi_communicator);
    interface_prescribed.assign(n, 0);
    for (unsigned int i = 0; i < n; ++i)
      interface_prescribed[i] = prescribed[i] > 0.;
    std::vector<int> position(n_owned, -1);
    for (unsigned int c = 0; c < constrained_local.size(); ++c)
      position[constrained_local[c]] = c;
    interface_constraint.assign(n, -1);
    for (unsigned int i = 0; i < n; ++i)
      if (interface_local[i] >= 0)
        interface_constraint[i] = position[interface_local[i]];

    interface_compliance.assign(static_cast<std::size_t>(n) * n, 0.);
    std::vector<double> column(n);
    for (unsigned int j = 0; j < n; ++j)
      {
        if (interface_prescribed[j])
          continue;
        correction = 0.;
        if (interface_local[j] >= 0)
          correction.begin()[interface_local[j]] = 1.;
        solver->solve(scratch, correction);
        const double *x = scratch.begin();
        for (unsigned int i = 0; i < n; ++i)
          column[i] = (interface_local[i] >= 0 && !interface_prescribed[i]) ?
                        x[interface_local[i]] :
                        0.;
        sum_in_place(column, mpi_communicator);
        for (unsigned int i = 0; i < n; ++i)
          interface_compliance[static_cast<std::size_t>(i) * n + j] = column[i];
      }
    // A is symmetric, its inverse's columns are so at round-off only: make
    // S exactly symmetric, so that H does not depend on which of S(i, j)
    // and S(j, i) is read (the slots' order differs after a restart).
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < i; ++j)
        {
          double &upper =
            interface_compliance[static_cast<std::size_t>(j) * n + i];
          double &lower =
            interface_compliance[static_cast<std::size_t>(i) * n + j];
          upper = lower = 0.5 * (upper + lower);
        }
    compliance_valid = true;
    slot_position.clear(); // H is gathered anew from the new S
  }



  // A spring's force is −w (κ w·Δu − β), with u = u_n + s Δu and the
  // velocity v = cv Δu − c4 v_n − c5 a_n of the scheme:
  //   κ = k s + c cv, β = k (u_ref − w·u_n) + c (v_ref + c4 w·v_n + c5 w·a_n).
  // The loads enter the right-hand side times φ (2 for step means), so
  // (A + φ W K Wᵀ) Δu = rhs + φ W β, solved by Woodbury: x₀ = A⁻¹ (rhs +
  // φ W β), y = ((φK)⁻¹ + Wᵀ S W)⁻¹ Wᵀ x₀, Δu = x₀ − A⁻¹ W y; then
  // w·Δu = y/(φκ) and the force is −w (y/φ − β).
  template <int dim>
  bool
  ElasticBody<dim>::Impl::solve_with_springs(const double           phi,
                                             const double           cv,
                                             const double           c4,
                                             const double           c5,
                                             const LA::MPI::Vector *shift,
                                             const double shift_factor)
  {
    const unsigned int r = springs.size();
    std::fill(spring_load.begin(), spring_load.end(), 0.);
    const auto solve_shifted = [&]() {
      solver->solve(increment, rhs);
      if (shift != nullptr)
        increment.add(-shift_factor, *shift);
    };
    if (r == 0)
      {
        solve_shifted();
        return false;
      }
    if (!compliance_valid)
      compute_interface_compliance();

    // w·u, w·v, w·a now; prescribed DOFs take no part.
    std::vector<double> values(3 * r, 0.);
    const double       *u = displacement.begin();
    const double       *v = velocity.begin();
    const double       *a = acceleration.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            {
              values[3 * c] += s.weight[e] * u[s.local[e]];
              values[3 * c + 1] += s.weight[e] * v[s.local[e]];
              values[3 * c + 2] += s.weight[e] * a[s.local[e]];
            }
      }
    sum_in_place(values, mpi_communicator);

    spring_beta.resize(r);
    spring_y.assign(r, 0.);
    std::vector<double> kappa(r);
    double             *b = rhs.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        kappa[c] = phi * (s.stiffness * s.position_weight + s.damping * cv);
        spring_beta[c] =
          s.stiffness * (s.reference_displacement - values[3 * c]) +
          s.damping * (s.reference_velocity + c4 * values[3 * c + 1] +
                       c5 * values[3 * c + 2]);
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            b[s.local[e]] += phi * s.weight[e] * spring_beta[c];
      }
    solve_shifted();

    const double *x0 = increment.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            spring_y[c] += s.weight[e] * x0[s.local[e]];
      }
    sum_in_place(spring_y, mpi_communicator);

    // G = K⁻¹ + Wᵀ S W (the same on every rank: S is replicated), through
    // the interface DOFs the springs touch: H = S there (d × d, d slots
    // kept from the last window), E = H W (d × r), G = Wᵀ E. Then G y =
    // Wᵀ x₀, directly for a few springs, by block-preconditioned CG for
    // many.
    update_touched_compliance();
    const unsigned int d = slot_dofs.size();
    spring_compliance.setZero(d, r);
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &sc = springs[c];
        for (unsigned int e = 0; e < sc.weight.size(); ++e)
          spring_compliance.col(c) +=
            sc.weight[e] *
            touched_compliance.col(slot_position[sc.interface[e]]).head(d);
      }
    if (r <= direct_woodbury_limit)
      solve_woodbury_directly(kappa);
    else
      solve_woodbury_iteratively(kappa);

    correction = 0.;
    double *w  = correction.begin();
    for (unsigned int c = 0; c < r; ++c)
      {
        const PointSpring &s = springs[c];
        for (unsigned int e = 0; e < s.weight.size(); ++e)
          if (s.local[e] >= 0 && !interface_prescribed[s.interface[e]])
            {
              w[s.local[e]] += s.weight[e] * spring_y[c];
              spring_load[s.local[e]] -=
                s.weight[e] * (spring_y[c] / phi - spring_beta[c]);
            }
      }

    // On one rank and while it is cheaper than a solve, the correction's
    // values on the interface are −S W y (S = A⁻¹ there; one row of S per
    // touched DOF): the polylines need no more, the solve for the rest of
    // the body waits for complete_deferred_step(). The rows are read in
    // order, vectorised, against the solve's scattered updates: up to
    // twice A's entries (98 grains: 156 touched of 320 interface DOFs,
    // 41 280 entries). The choice depends on the springs only, not on the
    // slots' history, so that a restart takes the same path.
    const unsigned int n = interface_dofs.size();
    if (!parameters.overlap_solves ||
        Utilities::MPI::n_mpi_processes(mpi_communicator) > 1 ||
        static_cast<double>(touched_scratch.size()) * n >
          2. * static_cast<double>(effective_matrix.n_nonzero_elements()))
      {
        solver->solve(scratch, correction);
        increment.add(-1., scratch);
        return false;
      }
    interface_correction.assign(n, 0.);
    // Distinct arrays (restrict): the loop vectorises, the sums keep their
    // order.
    double *__restrict sw = interface_correction.data();
    for (const unsigned int j : touched_scratch)
      {
        const double c = w[interface_local[j]];
        if (c == 0.)
          continue;
        const double *__restrict row =
          &interface_compliance[static_cast<std::size_t>(j) * n];
        for (unsigned int i = 0; i < n; ++i)
          sw[i] += row[i] * c;
      }
    ++n_deferred_steps;
    interface_increment.resize(n);
    const double *x = increment.begin();
    for (unsigned int i = 0; i < n; ++i)
      interface_increment[i] = x[interface_local[i]] - sw[i];
    return true;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::update_interface_state()
  {
    const unsigned int n  = interface_dofs.size();
    const double      *u  = displacement.begin();
    const double      *v  = velocity.begin();
    const double      *a  = acceleration.begin();
    const double       dt = step.dt;
    interface_displacement.resize(n);
    interface_velocity.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const int k = interface_local[i];
        if (interface_constraint[i] >= 0)
          interface_increment[i] =
            prescribed_increment[interface_constraint[i]];
        const double du           = interface_increment[i];
        interface_displacement[i] = u[k] + du;
        // As in complete_step().
        if (step.step_mean)
          interface_velocity[i] = 2. / dt * du - v[k];
        else if (step.newmark)
          interface_velocity[i] =
            step.c1 * du - step.c4 * v[k] - step.c5 * a[k];
        else
          interface_velocity[i] = du / dt;
      }
    for (Polyline &p : polylines)
      for (unsigned int b = 0; b < p.nodes.size(); ++b)
        for (unsigned int c = 0; c < dim; ++c)
          {
            const unsigned int i = p.nodes[b].interface[c];
            p.data.points[b][c] =
              p.data.reference_points[b][c] + interface_displacement[i];
            p.data.velocities[b][c] = interface_velocity[i];
          }
  }



  // z and M w of advance() for the state and the step constants in `step`
  // (Newmark).
  template <int dim>
  void
  ElasticBody<dim>::Impl::compute_mass_terms()
  {
    const double alpha_m = parameters.rayleigh_mass;
    const double alpha_k = parameters.rayleigh_stiffness;
    const double c_m     = effective_mass_factor;
    const double s = (step.step_mean ? 2. : 1.) / effective_stiffness_factor;
    const StepConstants   &k     = step;
    const LA::MPI::Vector *shift = &displacement;
    if (k.step_mean)
      scratch.equ(k.c2, velocity);
    else
      {
        shifted_displacement = displacement;
        if (alpha_k != 0.)
          {
            shifted_displacement.add(-alpha_k * k.c4, velocity);
            if (k.c5 != 0.)
              shifted_displacement.add(-alpha_k * k.c5, acceleration);
          }
        shift = &shifted_displacement;
        scratch.equ(k.c2 + alpha_m * k.c4, velocity);
        scratch.add(k.c3 + alpha_m * k.c5, acceleration);
      }
    scratch.add(s * c_m, *shift);
    mass_matrix.vmult(mass_terms, scratch);
    mass_terms_valid = true;
    mass_terms_dt    = k.dt;
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::complete_deferred_step()
  {
    solver->solve(scratch, correction);
    increment.add(-1., scratch);
    const unsigned int n  = interface_dofs.size();
    double            *du = increment.begin();
    for (unsigned int i = 0; i < n; ++i)
      du[interface_local[i]] = interface_increment[i];
    complete_step();
    double *u = displacement.begin();
    double *v = velocity.begin();
    for (unsigned int i = 0; i < n; ++i)
      {
        u[interface_local[i]] = interface_displacement[i];
        v[interface_local[i]] = interface_velocity[i];
      }
    // The next step's M w, while the caller is busy (the same as advance()
    // would form).
    if (step.newmark)
      compute_mass_terms();
  }



  // A DOF the springs touch for the first time takes the next slot, its row
  // and column gathered from S (one row of S). When the slots outnumber the
  // touched DOFs twice (contacts have moved on), they are rebuilt: S is
  // dense, n × n, and gathering all of H every window would read most of
  // it (7 MB for 1700 grains).
  template <int dim>
  void
  ElasticBody<dim>::Impl::update_touched_compliance()
  {
    const unsigned int n = interface_dofs.size();
    if (slot_position.size() != n)
      {
        slot_position.assign(n, -1);
        slot_dofs.clear();
      }
    std::vector<unsigned int> &touched = touched_scratch;
    touched.clear();
    for (const PointSpring &s : springs)
      for (const unsigned int k : s.interface)
        touched.push_back(k);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    const unsigned int n_touched = touched.size();

    unsigned int n_new = 0;
    for (const unsigned int k : touched)
      n_new += slot_position[k] < 0;
    const unsigned int first_new =
      slot_dofs.size() + n_new > 2 * n_touched + 16 ? 0 : slot_dofs.size();
    if (first_new == 0)
      {
        for (const unsigned int k : slot_dofs)
          slot_position[k] = -1;
        slot_dofs.clear();
      }
    for (const unsigned int k : touched)
      if (slot_position[k] < 0)
        {
          slot_position[k] = slot_dofs.size();
          slot_dofs.push_back(k);
        }
    const unsigned int d = slot_dofs.size();
    if (touched_compliance.rows() < d)
      {
        const Eigen::Index capacity =
          std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * d, 64));
        touched_compliance.conservativeResize(capacity, capacity);
      }
    for (unsigned int a = first_new; a < d; ++a)
      {
        const double *row =
          &interface_compliance[static_cast<std::size_t>(slot_dofs[a]) * n];
        for (unsigned int b = 0; b <= a; ++b)
          touched_compliance(a, b) = touched_compliance(b, a) =
            row[slot_dofs[b]];
      }
  }



  // G y = Wᵀ x₀ with G = K⁻¹ + Wᵀ S W formed and factorised whole (Eigen's
  // blocked LLᵀ: r³/3 operations).
  template <int dim>
  void
  ElasticBody<dim>::Impl::solve_woodbury_directly(
    const std::vector<double> &kappa)
  {
    const unsigned int r = springs.size();
    woodbury.resize(static_cast<std::size_t>(r) * r);
    woodbury_lower_triangle(
      r, [](const unsigned int c) { return c; }, kappa, woodbury.data());
    {
      Eigen::Map<Eigen::MatrixXd>             g(woodbury.data(), r, r);
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> cholesky(g);
      AssertThrow(cholesky.info() == Eigen::Success,
                  ExcMessage("the Woodbury matrix of the point springs "
                             "is not positive definite"));
      Eigen::Map<Eigen::VectorXd> y(spring_y.data(), r);
      cholesky.solveInPlace(y);
    }
  }



  // The same system by conjugate gradients, preconditioned by G's diagonal
  // blocks of the springs on one polyline (factorised by LLᵀ): the faces
  // are coupled only through the body, weakly next to the contact
  // compliance. A product with G is one with E = S W (d × r). Converged
  // to 10⁻¹³ of the right-hand side; G is SPD, so CG converges, and it
  // falls back to the direct solve if it has not within 100 iterations.
  template <int dim>
  void
  ElasticBody<dim>::Impl::solve_woodbury_iteratively(
    const std::vector<double> &kappa)
  {
    const unsigned int r = springs.size();
    polyline_springs.resize(polylines.size());
    for (std::vector<unsigned int> &group : polyline_springs)
      group.clear();
    for (unsigned int c = 0; c < r; ++c)
      polyline_springs[springs[c].polyline].push_back(c);
    polyline_woodbury.resize(polylines.size());
    for (unsigned int p = 0; p < polylines.size(); ++p)
      {
        const std::vector<unsigned int> &group = polyline_springs[p];
        const unsigned int               n     = group.size();
        if (n == 0)
          continue;
        woodbury_block.resize(n, n);
        woodbury_lower_triangle(
          n,
          [&group](const unsigned int k) { return group[k]; },
          kappa,
          woodbury_block.data());
        polyline_woodbury[p].compute(woodbury_block);
        AssertThrow(polyline_woodbury[p].info() == Eigen::Success,
                    ExcMessage("a block of the Woodbury matrix of the point "
                               "springs is not positive definite"));
      }

    // G v = v/κ + Wᵀ E v, E v column by column, so that each entry is the
    // same sum whatever the slots' order (checkpoints rebuild them in
    // another).
    const auto apply_g = [&](const Eigen::VectorXd &v, Eigen::VectorXd &out) {
      compliance_product.setZero(spring_compliance.rows());
      for (unsigned int c = 0; c < r; ++c)
        compliance_product += v[c] * spring_compliance.col(c);
      for (unsigned int c = 0; c < r; ++c)
        out[c] =
          spring_dot(springs[c], compliance_product.data(), v[c] / kappa[c]);
    };
    const auto precondition = [&](const Eigen::VectorXd &v,
                                  Eigen::VectorXd       &out) {
      for (unsigned int p = 0; p < polylines.size(); ++p)
        {
          const std::vector<unsigned int> &group = polyline_springs[p];
          if (group.empty())
            continue;
          polyline_part.resize(group.size());
          for (unsigned int i = 0; i < group.size(); ++i)
            polyline_part[i] = v[group[i]];
          polyline_woodbury[p].solveInPlace(polyline_part);
          for (unsigned int i = 0; i < group.size(); ++i)
            out[group[i]] = polyline_part[i];
        }
    };
    const Eigen::Map<const Eigen::VectorXd> rhs(spring_y.data(), r);
    Eigen::VectorXd &y = cg_solution, &residual = cg_residual,
                    &z = cg_preconditioned, &direction = cg_direction,
                    &g_direction = cg_product;
    y.setZero(r);
    residual = rhs;
    z.resize(r);
    g_direction.resize(r);
    const double tolerance = 1e-13 * rhs.norm();
    precondition(residual, z);
    direction        = z;
    double rho       = residual.dot(z);
    bool   converged = residual.norm() <= tolerance;
    for (unsigned int k = 0; k < 100 && !converged; ++k)
      {
        apply_g(direction, g_direction);
        const double alpha = rho / direction.dot(g_direction);
        y += alpha * direction;
        residual -= alpha * g_direction;
        converged = residual.norm() <= tolerance;
        precondition(residual, z);
        const double rho_next = residual.dot(z);
        direction             = z + (rho_next / rho) * direction;
        rho                   = rho_next;
      }
    if (!converged)
      {
        solve_woodbury_directly(kappa);
        return;
      }
    std::copy(y.data(), y.data() + r, spring_y.begin());
  }



  template <int dim>
  ElasticBody<dim>::Impl::MassSolver::MassSolver(const Impl &impl)
    : direct(control)
  {
    matrix.copy_from(impl.mass_matrix);
    std::vector<types::global_dof_index> rows;
    for (const unsigned int k : impl.constrained_local)
      rows.push_back(impl.locally_owned_dofs.nth_index_in_set(k));
    matrix.clear_rows(rows, 1.);
    direct.initialize(matrix);
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::MassSolver::solve(LA::MPI::Vector       &x,
                                            const LA::MPI::Vector &b)
  {
    direct.solve(x, b);
  }



  // Find the cell around a point (the same on every rank: the mesh is
  // shared), let its owner evaluate, and sum over the ranks.
  template <int dim>
  template <typename Evaluator>
  auto
  ElasticBody<dim>::Impl::evaluate_at(const Point<dim> &point,
                                      const Evaluator  &evaluator) const
  {
    update_ghosts();
    const auto found =
      GridTools::find_active_cell_around_point(mapping, dof_handler, point);
    AssertThrow(found.first.state() == IteratorState::valid,
                ExcMessage("the point is not inside the body"));
    using Result = decltype(evaluator(
      std::declval<const FEValues<dim> &>(),
      std::declval<const typename DoFHandler<dim>::active_cell_iterator &>()));
    Result result;
    if (found.first->is_locally_owned())
      {
        const Quadrature<dim> q(
          GeometryInfo<dim>::project_to_unit_cell(found.second));
        FEValues<dim> fe_values(mapping,
                                fe,
                                q,
                                update_values | update_gradients);
        fe_values.reinit(found.first);
        result = evaluator(fe_values, found.first);
      }
    return Utilities::MPI::sum(result, mpi_communicator);
  }



  // @sect3{The public interface}

  template <int dim>
  ElasticBody<dim>::ElasticBody(const Triangulation<dim>    &triangulation,
                                const ElasticBodyParameters &parameters,
                                MPI_Comm                     mpi_communicator)
    : impl(std::make_unique<Impl>(triangulation, parameters, mpi_communicator))
  {}



  template <int dim>
  ElasticBody<dim>::~ElasticBody() = default;



  template <int dim>
  types::global_dof_index
  ElasticBody<dim>::n_dofs() const
  {
    return impl->dof_handler.n_dofs();
  }



  template <int dim>
  const ElasticBodyParameters &
  ElasticBody<dim>::get_parameters() const
  {
    return impl->parameters;
  }



  template <int dim>
  double
  ElasticBody<dim>::time() const
  {
    impl->finish_step();
    return impl->time;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_factorizations() const
  {
    impl->finish_step();
    return impl->n_factorizations;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_deferred_steps() const
  {
    return impl->n_deferred_steps;
  }



  template <int dim>
  bool
  ElasticBody<dim>::has_solve_thread() const
  {
    return impl->worker != nullptr;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::add_dirichlet_boundary(const types::boundary_id boundary_id,
                                           const ComponentMask     &components,
                                           const double             value,
                                           const bool keep_current_shape)
  {
    impl->finish_step();
    AssertThrow(components.size() == dim,
                ExcMessage("need a mask of dim entries"));
    typename Impl::DirichletGroup group;
    group.local_dofs     = impl->owned_boundary_dofs(boundary_id, components);
    group.components     = components;
    group.value          = value;
    double       *offset = impl->dirichlet_offset.begin();
    const double *u      = impl->displacement.begin();
    for (const unsigned int k : group.local_dofs)
      offset[k] = keep_current_shape ? u[k] - value : 0.;
    impl->dirichlet_groups.push_back(group);
    impl->invalidate_constraints();
    return impl->dirichlet_groups.size() - 1;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::add_dirichlet_vertex(const Point<dim>    &vertex,
                                         const ComponentMask &components,
                                         const double         value)
  {
    impl->finish_step();
    AssertThrow(components.size() == dim,
                ExcMessage("need a mask of dim entries"));
    const double tolerance = 1e-10 * GridTools::diameter(impl->triangulation);
    typename Impl::DirichletGroup group;
    for (unsigned int k = 0; k < impl->n_owned; ++k)
      if (components[impl->owned_components[k]] &&
          impl->owned_support_points[k].distance(vertex) < tolerance)
        group.local_dofs.push_back(k);
    const unsigned int n_found =
      Utilities::MPI::sum(static_cast<unsigned int>(group.local_dofs.size()),
                          impl->mpi_communicator);
    AssertThrow(n_found == components.n_selected_components(),
                ExcMessage("no mesh vertex at the given point"));
    group.components = components;
    group.value      = value;
    double *offset   = impl->dirichlet_offset.begin();
    for (const unsigned int k : group.local_dofs)
      offset[k] = 0.;
    impl->dirichlet_groups.push_back(group);
    impl->invalidate_constraints();
    return impl->dirichlet_groups.size() - 1;
  }



  template <int dim>
  void
  ElasticBody<dim>::remove_dirichlet(const unsigned int group)
  {
    impl->finish_step();
    AssertThrow(group < impl->dirichlet_groups.size() &&
                  impl->dirichlet_groups[group].active,
                ExcMessage("no such Dirichlet group"));
    impl->dirichlet_groups[group].active = false;
    double *offset                       = impl->dirichlet_offset.begin();
    for (const unsigned int k : impl->dirichlet_groups[group].local_dofs)
      offset[k] = 0.;
    impl->invalidate_constraints();
  }



  template <int dim>
  void
  ElasticBody<dim>::set_dirichlet_value(const unsigned int group,
                                        const double       value)
  {
    impl->finish_step();
    AssertThrow(group < impl->dirichlet_groups.size() &&
                  impl->dirichlet_groups[group].active,
                ExcMessage("no such Dirichlet group"));
    impl->dirichlet_groups[group].value = value;
  }



  template <int dim>
  double
  ElasticBody<dim>::get_dirichlet_value(const unsigned int group) const
  {
    impl->finish_step();
    AssertThrow(group < impl->dirichlet_groups.size(),
                ExcMessage("no such Dirichlet group"));
    return impl->dirichlet_groups[group].value;
  }



  template <int dim>
  Tensor<1, dim>
  ElasticBody<dim>::reaction_force(const unsigned int group) const
  {
    impl->finish_step();
    AssertThrow(group < impl->dirichlet_groups.size(),
                ExcMessage("no such Dirichlet group"));
    impl->compute_residual();
    Tensor<1, dim> force;
    const double  *r = impl->residual.begin();
    const auto    &g = impl->dirichlet_groups[group];
    if (g.active)
      for (const unsigned int k : g.local_dofs)
        force[impl->owned_components[k]] += r[k];
    return Utilities::MPI::sum(force, impl->mpi_communicator);
  }



  template <int dim>
  void
  ElasticBody<dim>::set_pressure(const types::boundary_id boundary_id,
                                 const double             pressure)
  {
    impl->finish_step();
    const auto it = impl->boundary_loads.find({boundary_id, dim});
    AssertThrow(it != impl->boundary_loads.end(),
                ExcMessage("no boundary with id " +
                           std::to_string(boundary_id)));
    it->second.second = pressure;
  }



  template <int dim>
  void
  ElasticBody<dim>::set_traction(const types::boundary_id boundary_id,
                                 const Tensor<1, dim>    &traction)
  {
    impl->finish_step();
    for (unsigned int c = 0; c < dim; ++c)
      {
        const auto it = impl->boundary_loads.find({boundary_id, c});
        AssertThrow(it != impl->boundary_loads.end(),
                    ExcMessage("no boundary with id " +
                               std::to_string(boundary_id)));
        it->second.second = traction[c];
      }
  }



  // @sect4{Polylines and point loads (doc/design.md §2.8)}

  template <int dim>
  unsigned int
  ElasticBody<dim>::add_boundary_polyline(const types::boundary_id boundary_id,
                                          const unsigned int       axis)
  {
    impl->finish_step();
    AssertThrow(axis < dim, ExcMessage("axis must be < dim"));
    const FiniteElement<dim>          &base = impl->fe.base_element(0);
    const unsigned int                 p    = impl->parameters.degree;
    const std::vector<Point<dim - 1>> &unit_points =
      base.get_unit_face_support_points();

    // One entry per face: nodes sorted along the axis, with their ξ.
    struct FaceElement
    {
      double                                   start;
      std::vector<double>                      xi;
      std::vector<Point<dim>>                  points;
      std::vector<typename Impl::PolylineNode> nodes;
    };
    std::vector<FaceElement>             elements;
    std::vector<types::global_dof_index> face_dofs(impl->fe.n_dofs_per_face());
    for (const auto &cell : impl->dof_handler.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() &&
            cell->face(f)->boundary_id() == boundary_id)
          {
            const auto       face = cell->face(f);
            const Point<dim> v0 = face->vertex(0), v1 = face->vertex(1);
            const bool       reversed = v1[axis] < v0[axis];
            face->get_dof_indices(face_dofs);
            // Base face DOF b ↔ unit point s_b; order by ξ = s or 1 − s.
            std::vector<std::pair<double, unsigned int>> order;
            for (unsigned int b = 0; b <= p; ++b)
              order.emplace_back(reversed ? 1. - unit_points[b][0] :
                                            unit_points[b][0],
                                 b);
            std::sort(order.begin(), order.end());
            FaceElement element;
            element.start = std::min(v0[axis], v1[axis]);
            for (const auto &[xi, b] : order)
              {
                typename Impl::PolylineNode node;
                for (unsigned int j = 0; j < face_dofs.size(); ++j)
                  {
                    const auto ci =
                      impl->fe.face_system_to_component_index(j, f);
                    if (ci.second == b)
                      node.dofs[ci.first] = face_dofs[j];
                  }
                for (unsigned int c = 0; c < dim; ++c)
                  node.local[c] =
                    impl->locally_owned_dofs.is_element(node.dofs[c]) ?
                      static_cast<int>(
                        impl->locally_owned_dofs.index_within_set(
                          node.dofs[c])) :
                      -1;
                const double s = unit_points[b][0];
                element.xi.push_back(xi);
                element.points.push_back(v0 + s * (v1 - v0));
                element.nodes.push_back(node);
              }
            elements.push_back(element);
          }
    AssertThrow(!elements.empty(),
                ExcMessage("no faces with boundary id " +
                           std::to_string(boundary_id)));
    std::sort(elements.begin(),
              elements.end(),
              [](const FaceElement &a, const FaceElement &b) {
                return a.start < b.start;
              });

    typename Impl::Polyline polyline;
    polyline.data.degree              = p;
    polyline.data.element_coordinates = elements.front().xi;
    for (unsigned int e = 0; e < elements.size(); ++e)
      {
        const FaceElement &element = elements[e];
        for (unsigned int a = 0; a <= p; ++a)
          AssertThrow(std::abs(element.xi[a] -
                               polyline.data.element_coordinates[a]) < 1e-12,
                      ExcInternalError());
        if (e > 0)
          AssertThrow(polyline.nodes.back().dofs == element.nodes.front().dofs,
                      ExcMessage("the faces with boundary id " +
                                 std::to_string(boundary_id) +
                                 " do not form one chain along the axis"));
        for (unsigned int a = (e == 0 ? 0 : 1); a <= p; ++a)
          {
            polyline.nodes.push_back(element.nodes[a]);
            polyline.data.reference_points.push_back(element.points[a]);
          }
      }
    polyline.data.points = polyline.data.reference_points;
    polyline.data.velocities.resize(polyline.nodes.size());
    // Number the polyline DOFs among the interface DOFs (shared corner
    // nodes once).
    for (auto &node : polyline.nodes)
      for (unsigned int c = 0; c < dim; ++c)
        {
          const auto [it, inserted] =
            impl->interface_index.emplace(node.dofs[c],
                                          impl->interface_dofs.size());
          if (inserted)
            {
              impl->interface_dofs.push_back(node.dofs[c]);
              impl->interface_local.push_back(node.local[c]);
              impl->compliance_valid = false;
            }
          node.interface[c] = it->second;
        }
    impl->polylines.push_back(polyline);
    impl->update_polylines();
    return impl->polylines.size() - 1;
  }



  template <int dim>
  const BoundaryPolyline<dim> &
  ElasticBody<dim>::boundary_polyline(const unsigned int polyline) const
  {
    AssertThrow(polyline < impl->polylines.size(),
                ExcMessage("no such polyline"));
    return impl->polylines[polyline].data;
  }



  template <int dim>
  void
  ElasticBody<dim>::clear_point_loads()
  {
    impl->finish_step();
    std::fill(impl->point_load.begin(), impl->point_load.end(), 0.);
  }



  // The nodes a point is tied to, with their weights: N_a(ξ) of the face
  // element, or 1 − t and t on the segment's end points.
  template <int dim>
  PointVector<std::pair<unsigned int, double>>
  ElasticBody<dim>::Impl::point_weights(
    const unsigned int       polyline,
    const unsigned int       segment,
    const double             t,
    const PointInterpolation interpolation) const
  {
    AssertThrow(polyline < polylines.size(), ExcMessage("no such polyline"));
    const auto &pl = polylines[polyline];
    AssertThrow(segment < pl.data.n_segments(),
                ExcMessage("segment " + std::to_string(segment) +
                           " out of range"));
    const double                                 tc = std::clamp(t, 0., 1.);
    PointVector<std::pair<unsigned int, double>> weights;
    if (interpolation == PointInterpolation::segment)
      {
        weights.emplace_back(segment, 1. - tc);
        weights.emplace_back(segment + 1, tc);
        return weights;
      }
    const unsigned int         p  = pl.data.degree;
    const unsigned int         e  = segment / p;
    const unsigned int         j  = segment % p;
    const std::vector<double> &xi = pl.data.element_coordinates;
    const double               x  = xi[j] + tc * (xi[j + 1] - xi[j]);
    for (unsigned int a = 0; a <= p; ++a)
      weights.emplace_back(e * p + a, lagrange(xi, a, x));
    return weights;
  }



  // f_a = N_a(ξ) F: the virtual work of the nodal loads equals F·u(ξ) (or
  // F·u of the polyline at t with PointInterpolation::segment).
  template <int dim>
  void
  ElasticBody<dim>::add_point_load(const unsigned int       polyline,
                                   const unsigned int       segment,
                                   const double             t,
                                   const Tensor<1, dim>    &force,
                                   const PointInterpolation interpolation)
  {
    impl->finish_step();
    const auto &pl = impl->polylines.at(polyline);
    for (const auto &[a, N] :
         impl->point_weights(polyline, segment, t, interpolation))
      {
        const auto &node = pl.nodes[a];
        for (unsigned int c = 0; c < dim; ++c)
          if (node.local[c] >= 0)
            impl->point_load[node.local[c]] += N * force[c];
      }
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  ElasticBody<dim>::polyline_nodal_loads(const unsigned int polyline) const
  {
    impl->finish_step();
    AssertThrow(polyline < impl->polylines.size(),
                ExcMessage("no such polyline"));
    const auto         &pl = impl->polylines[polyline];
    std::vector<double> buffer(dim * pl.nodes.size(), 0.);
    for (unsigned int a = 0; a < pl.nodes.size(); ++a)
      for (unsigned int c = 0; c < dim; ++c)
        if (pl.nodes[a].local[c] >= 0)
          buffer[dim * a + c] = impl->point_load[pl.nodes[a].local[c]];
    sum_in_place(buffer, impl->mpi_communicator);
    std::vector<Tensor<1, dim>> loads(pl.nodes.size());
    for (unsigned int a = 0; a < pl.nodes.size(); ++a)
      for (unsigned int c = 0; c < dim; ++c)
        loads[a][c] = buffer[dim * a + c];
    return loads;
  }



  template <int dim>
  void
  ElasticBody<dim>::point_load_resultant(const Point<dim> &center,
                                         Tensor<1, dim>   &force,
                                         double           &moment) const
  {
    impl->finish_step();
    impl->load_resultant(impl->point_load, center, force, moment);
  }



  template <int dim>
  void
  ElasticBody<dim>::add_point_spring(const unsigned int    polyline,
                                     const unsigned int    segment,
                                     const double          t,
                                     const Tensor<1, dim> &direction,
                                     const double          stiffness,
                                     const double          damping,
                                     const double reference_displacement,
                                     const double reference_velocity,
                                     const PointInterpolation interpolation,
                                     const double             position_weight)
  {
    impl->finish_step();
    AssertThrow(position_weight > 0. && position_weight <= 1.,
                ExcMessage("a point spring's position weight must lie in "
                           "(0, 1]"));
    AssertThrow(stiffness >= 0. && damping >= 0. && stiffness + damping > 0.,
                ExcMessage("a point spring needs k >= 0, c >= 0, k + c > 0"));
    const auto                &pl = impl->polylines.at(polyline);
    typename Impl::PointSpring spring;
    for (const auto &[a, N] :
         impl->point_weights(polyline, segment, t, interpolation))
      {
        const auto &node = pl.nodes[a];
        for (unsigned int c = 0; c < dim; ++c)
          if (N * direction[c] != 0.)
            {
              spring.interface.push_back(node.interface[c]);
              spring.local.push_back(node.local[c]);
              spring.weight.push_back(N * direction[c]);
            }
      }
    spring.stiffness              = stiffness;
    spring.damping                = damping;
    spring.reference_displacement = reference_displacement;
    spring.reference_velocity     = reference_velocity;
    spring.position_weight        = position_weight;
    spring.polyline               = polyline;
    impl->springs.push_back(std::move(spring));
  }



  template <int dim>
  void
  ElasticBody<dim>::clear_point_springs()
  {
    impl->finish_step();
    impl->springs.clear();
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::n_point_springs() const
  {
    impl->finish_step();
    return impl->springs.size();
  }



  template <int dim>
  void
  ElasticBody<dim>::point_spring_resultant(const Point<dim> &center,
                                           Tensor<1, dim>   &force,
                                           double           &moment) const
  {
    impl->finish_step();
    impl->load_resultant(impl->spring_load, center, force, moment);
  }



  // @sect4{Time stepping}

  template <int dim>
  void
  ElasticBody<dim>::set_initial_condition(
    const std::function<Tensor<1, dim>(const Point<dim> &)> &u0,
    const std::function<Tensor<1, dim>(const Point<dim> &)> &v0)
  {
    impl->finish_step();
    Impl   &d = *impl;
    double *u = d.displacement.begin();
    double *v = d.velocity.begin();
    for (unsigned int k = 0; k < d.n_owned; ++k)
      {
        u[k] = u0(d.owned_support_points[k])[d.owned_components[k]];
        v[k] = v0(d.owned_support_points[k])[d.owned_components[k]];
      }
    // M a = f − K u − C v, a = 0 where the displacement is prescribed.
    d.assemble_load(d.load);
    d.previous_point_load = d.point_load;
    std::fill(d.spring_load.begin(), d.spring_load.end(), 0.);
    d.acceleration = 0.;
    if (d.parameters.integration == TimeIntegration::newmark)
      {
        d.scratch = d.displacement;
        d.scratch.add(d.parameters.rayleigh_stiffness, d.velocity);
        d.stiffness_matrix.vmult(d.rhs, d.scratch);
        d.mass_matrix.vmult(d.scratch, d.velocity);
        d.rhs.add(d.parameters.rayleigh_mass, d.scratch);
        d.rhs.sadd(-1., 1., d.load);
        double *r = d.rhs.begin();
        for (const unsigned int k : d.constrained_local)
          r[k] = 0.;
        typename Impl::MassSolver(d).solve(d.acceleration, d.rhs);
      }
    d.mass_terms_valid = false;
    d.ghosts_valid     = false;
    d.residual_valid   = false;
    d.update_polylines();
  }



  template <int dim>
  void
  ElasticBody<dim>::finish_step() const
  {
    impl->finish_step();
  }



  template <int dim>
  void
  ElasticBody<dim>::advance(const double dt)
  {
    impl->finish_step();
    AssertThrow(dt > 0., ExcMessage("time step must be > 0"));
    Impl      &d       = *impl;
    const bool newmark = d.parameters.integration == TimeIntegration::newmark;
    if (d.needs_factorization || (newmark && dt != d.factorized_dt))
      d.factorize(dt);

    d.assemble_load(d.next_load);

    // Newmark constants (β = 1/4, γ = 1/2; doc/design.md §2.7).
    const double beta = 0.25, gamma = 0.5;
    const double c0 = 1. / (beta * dt * dt), c1 = gamma / (beta * dt),
                 c2 = 1. / (beta * dt), c3 = 1. / (2. * beta) - 1.,
                 c4 = gamma / beta - 1., c5 = dt * (gamma / (2. * beta) - 1.);

    // Step means (LoadTiming::step_mean): the loads stand for f̄ and
    //   A Δu = 2 f̄ − 2 K u_n + c2 M v_n,  v_{n+1} = 2 Δu/Δt − v_n
    // (c2 = 4/Δt; the damping terms all sit in A).
    const bool step_mean =
      newmark && d.parameters.load_timing == LoadTiming::step_mean;
    // Newmark: on the free rows K = (A − c_m M)/c_k (A before its prescribed
    // rows are replaced), so −s K z = s c_m M z − s A z and
    //   Δu = A⁻¹ (F + M w) − s z,  w = (mass terms) + s c_m z,
    // one product with M per step instead of one with K and one with M.
    // Step means: F = 2 f̄, s = 2/c_k, z = u_n, mass terms c2 v_n.
    // Otherwise: F = f, s = 1/c_k, z = u − α_K (c4 v + c5 a), mass terms
    // (c2 + α_M c4) v + (c3 + α_M c5) a.
    d.step = {dt, c0, c1, c2, c3, c4, c5, newmark, step_mean};
    const LA::MPI::Vector *shift        = nullptr;
    double                 shift_factor = 0.;
    if (newmark)
      {
        shift_factor = (step_mean ? 2. : 1.) / d.effective_stiffness_factor;
        shift        = step_mean ? &d.displacement : &d.shifted_displacement;
        // M w, unless the worker has formed it at the end of the last step.
        if (!d.mass_terms_valid || d.mass_terms_dt != dt)
          d.compute_mass_terms();
        d.rhs = d.mass_terms;
        d.rhs.add(step_mean ? 2. : 1., d.next_load);
      }
    else
      {
        // Quasi-static: rhs = f − K u.
        d.stiffness_matrix.vmult(d.rhs, d.displacement);
        d.rhs.sadd(-1., 1., d.next_load);
      }

    // Prescribed increments Δu_D = offset + value − u_D.
    double              *r          = d.rhs.begin();
    const double        *u          = d.displacement.begin();
    const double        *offset     = d.dirichlet_offset.begin();
    std::vector<double> &prescribed = d.prescribed_increment;
    const double        *z          = shift ? shift->begin() : nullptr;
    prescribed.resize(d.constrained_local.size());
    for (unsigned int i = 0; i < d.constrained_local.size(); ++i)
      {
        const unsigned int k = d.constrained_local[i];
        prescribed[i] =
          offset[k] + d.dirichlet_groups[d.constrained_group[i]].value - u[k];
        r[k] = d.diagonal_scale * prescribed[i];
        // A x = rhs gives x = Δu + s z there as well.
        if (z != nullptr)
          r[k] += d.diagonal_scale * shift_factor * z[k];
      }
    d.mass_terms_valid = false;
    bool deferred;
    if (step_mean)
      deferred = d.solve_with_springs(2., 1. / dt, 0., 0., shift, shift_factor);
    else if (newmark)
      deferred = d.solve_with_springs(1., c1, c4, c5, shift, shift_factor);
    else
      deferred = d.solve_with_springs(1., 1. / dt, 0., 0.);
    if (!deferred)
      {
        d.complete_step();
        d.update_polylines();
      }
    else
      {
        d.update_interface_state();
        if (d.worker)
          d.worker->run([&d]() { d.complete_deferred_step(); });
        else
          d.complete_deferred_step();
      }
  }



  template <int dim>
  void
  ElasticBody<dim>::Impl::complete_step()
  {
    Impl        &d  = *this;
    const double dt = step.dt, c0 = step.c0, c1 = step.c1, c2 = step.c2,
                 c3 = step.c3, c4 = step.c4, c5 = step.c5;
    const bool newmark = step.newmark, step_mean = step.step_mean;
    double    *du = d.increment.begin();
    for (unsigned int i = 0; i < d.constrained_local.size(); ++i)
      du[d.constrained_local[i]] = d.prescribed_increment[i];

    // The spring forces join the point loads of the new state.
    {
      double *f_new = d.next_load.begin();
      for (unsigned int k = 0; k < d.n_owned; ++k)
        f_new[k] += d.spring_load[k];
    }

    // Work of the applied loads, trapezoidal in time (or f̄·Δu).
    {
      const double *f_old = d.load.begin();
      const double *f_new = d.next_load.begin();
      double        w[2]  = {0., 0.};
      if (step_mean)
        for (unsigned int k = 0; k < d.n_owned; ++k)
          {
            w[0] += f_new[k] * du[k];
            w[1] += (d.point_load[k] + d.spring_load[k]) * du[k];
          }
      else
        for (unsigned int k = 0; k < d.n_owned; ++k)
          {
            w[0] += 0.5 * (f_old[k] + f_new[k]) * du[k];
            w[1] +=
              0.5 *
              (d.previous_point_load[k] + d.point_load[k] + d.spring_load[k]) *
              du[k];
          }
      // (No MPI call on one rank: this may run on the worker thread.)
      if (Utilities::MPI::n_mpi_processes(d.mpi_communicator) > 1)
        Utilities::MPI::sum(ArrayView<const double>(w, 2),
                            d.mpi_communicator,
                            ArrayView<double>(w, 2));
      d.external_work += w[0];
      d.point_load_work += w[1];
    }

    if (step_mean)
      {
        // v_{n+1} = 2 Δu/Δt − v_n; a is the step's mean acceleration.
        d.scratch.equ(2. / (dt * dt), d.increment);
        d.scratch.add(-2. / dt, d.velocity);
        d.velocity.sadd(-1., 2. / dt, d.increment);
        d.acceleration.swap(d.scratch);
      }
    else if (newmark)
      {
        // a_{n+1} = c0 Δu − c2 v_n − c3 a_n, v_{n+1} = c1 Δu − c4 v_n − c5 a_n
        d.scratch.equ(c0, d.increment);
        d.scratch.add(-c2, d.velocity, -c3, d.acceleration);
        d.velocity.sadd(-c4, c1, d.increment);
        if (c5 != 0.)
          d.velocity.add(-c5, d.acceleration);
        d.acceleration.swap(d.scratch);
      }
    else
      {
        d.velocity.equ(1. / dt, d.increment);
        d.acceleration = 0.;
      }
    d.displacement.add(1., d.increment);
    d.load.swap(d.next_load);
    for (unsigned int k = 0; k < d.n_owned; ++k)
      d.previous_point_load[k] = d.point_load[k] + d.spring_load[k];
    d.time += dt;
    d.last_time_step = dt;
    d.ghosts_valid   = false;
    d.residual_valid = false;
  }



  // @sect4{Results}

  template <int dim>
  double
  ElasticBody<dim>::kinetic_energy() const
  {
    impl->finish_step();
    return 0.5 * impl->mass_matrix.matrix_norm_square(impl->velocity);
  }



  template <int dim>
  double
  ElasticBody<dim>::strain_energy() const
  {
    impl->finish_step();
    return 0.5 * impl->stiffness_matrix.matrix_norm_square(impl->displacement);
  }



  template <int dim>
  double
  ElasticBody<dim>::external_work() const
  {
    impl->finish_step();
    return impl->external_work;
  }



  template <int dim>
  double
  ElasticBody<dim>::point_load_work() const
  {
    impl->finish_step();
    return impl->point_load_work;
  }



  template <int dim>
  unsigned int
  ElasticBody<dim>::add_boundary_mean(const types::boundary_id boundary_id,
                                      const unsigned int       component)
  {
    impl->finish_step();
    AssertThrow(component < dim, ExcMessage("component must be < dim"));
    const auto it = impl->boundary_loads.find({boundary_id, component});
    AssertThrow(it != impl->boundary_loads.end(),
                ExcMessage("no boundary with id " +
                           std::to_string(boundary_id)));
    // ∫ φ_i,c ds summed over i is the length of the boundary (Σ φ = 1).
    const double length = Utilities::MPI::sum(
      std::accumulate(it->second.first.begin(), it->second.first.end(), 0.),
      impl->mpi_communicator);
    impl->boundary_means.push_back({boundary_id, component, length});
    return impl->boundary_means.size() - 1;
  }



  template <int dim>
  double
  ElasticBody<dim>::boundary_mean_displacement(const unsigned int mean) const
  {
    impl->finish_step();
    const auto &m = impl->boundary_means.at(mean);
    return (impl->boundary_loads.at({m.boundary_id, m.component}).first *
            impl->displacement) /
           m.length;
  }



  template <int dim>
  double
  ElasticBody<dim>::boundary_mean_velocity(const unsigned int mean) const
  {
    impl->finish_step();
    const auto &m = impl->boundary_means.at(mean);
    return (impl->boundary_loads.at({m.boundary_id, m.component}).first *
            impl->velocity) /
           m.length;
  }



  template <int dim>
  Tensor<1, dim>
  ElasticBody<dim>::displacement_at(const Point<dim> &point) const
  {
    impl->finish_step();
    return impl->evaluate_at(
      point,
      [this](const FEValues<dim> &fe_values,
             const typename DoFHandler<dim>::active_cell_iterator &) {
        std::vector<Vector<double>> values(1, Vector<double>(dim));
        fe_values.get_function_values(impl->ghosted_displacement, values);
        Tensor<1, dim> u;
        for (unsigned int c = 0; c < dim; ++c)
          u[c] = values[0](c);
        return u;
      });
  }



  template <int dim>
  std::vector<typename ElasticBody<dim>::CellOutline>
  ElasticBody<dim>::deformed_cell_outlines(
    const unsigned int points_per_edge) const
  {
    AssertThrow(dim == 2, ExcMessage("cell outlines are 2D"));
    AssertThrow(points_per_edge >= 1, ExcMessage("need points_per_edge >= 1"));
    impl->finish_step();
    impl->update_ghosts();
    // The unit square's edges counter-clockwise from (0, 0).
    const std::array<Point<dim>, 4> corner = {
      {Point<dim>(0, 0), Point<dim>(1, 0), Point<dim>(1, 1), Point<dim>(0, 1)}};
    std::vector<Point<dim>> unit_points;
    for (unsigned int e = 0; e < 4; ++e)
      for (unsigned int k = 0; k < points_per_edge; ++k)
        {
          const double s = static_cast<double>(k) / points_per_edge;
          unit_points.push_back(corner[e] +
                                s * (corner[(e + 1) % 4] - corner[e]));
        }
    FEValues<dim>               fe_values(impl->mapping,
                            impl->fe,
                            Quadrature<dim>(unit_points),
                            update_values | update_quadrature_points);
    std::vector<Vector<double>> u(unit_points.size(), Vector<double>(dim));
    std::vector<CellOutline>    outlines;
    for (const auto &cell : impl->dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(impl->ghosted_displacement, u);
          CellOutline outline{cell->material_id(), {}};
          for (unsigned int q = 0; q < unit_points.size(); ++q)
            {
              Point<dim> x = fe_values.quadrature_point(q);
              for (unsigned int c = 0; c < dim; ++c)
                x[c] += u[q](c);
              outline.points.push_back(x);
            }
          outlines.push_back(std::move(outline));
        }
    return outlines;
  }



  template <int dim>
  SymmetricTensor<2, dim>
  ElasticBody<dim>::stress_at(const Point<dim> &point) const
  {
    impl->finish_step();
    return impl->evaluate_at(
      point,
      [this](const FEValues<dim>                                  &fe_values,
             const typename DoFHandler<dim>::active_cell_iterator &cell) {
        std::vector<SymmetricTensor<2, dim>> eps(1);
        fe_values[FEValuesExtractors::Vector(0)]
          .get_function_symmetric_gradients(impl->ghosted_displacement, eps);
        return stress(impl->material(cell), eps[0]);
      });
  }



  // Power iteration x ← M⁻¹ K x on the free DOFs; the Rayleigh quotient
  // xᵀKx / xᵀMx is a lower bound of ω_max² that converges to it.
  template <int dim>
  double
  ElasticBody<dim>::estimate_critical_time_step(
    const unsigned int n_iterations) const
  {
    impl->finish_step();
    Impl           &d = *impl;
    LA::MPI::Vector x(d.displacement), y(d.displacement);
    double         *xv = x.begin();
    for (unsigned int k = 0; k < d.n_owned; ++k)
      {
        // A deterministic, rank-independent start vector: the fractional
        // part of c times the golden ratio (no libm: the same bits on every
        // machine).
        const double c =
          0.6180339887498949 * static_cast<double>(d.canonical_of_owned[k]);
        xv[k] = 1. + 0.5 * (c - std::floor(c));
      }
    typename Impl::MassSolver mass(d);
    double                    omega2 = 0.;
    for (unsigned int it = 0; it < n_iterations; ++it)
      {
        double *xp = x.begin();
        for (const unsigned int k : d.constrained_local)
          xp[k] = 0.;
        x /= x.l2_norm();
        omega2 = std::max(omega2,
                          d.stiffness_matrix.matrix_norm_square(x) /
                            d.mass_matrix.matrix_norm_square(x));
        d.stiffness_matrix.vmult(y, x);
        double *yp = y.begin();
        for (const unsigned int k : d.constrained_local)
          yp[k] = 0.;
        mass.solve(x, y);
      }
    return 2. / std::sqrt(omega2);
  }



  template <int dim>
  void
  ElasticBody<dim>::write_output(const std::string &directory,
                                 const std::string &basename,
                                 const unsigned int step,
                                 const double       time)
  {
    impl->finish_step();
    Impl &d = *impl;
    if (Utilities::MPI::this_mpi_process(d.mpi_communicator) == 0)
      std::filesystem::create_directories(directory);
    MPI_Barrier(d.mpi_communicator);
    d.update_ghosts();

    DataOut<dim> data_out;
    data_out.attach_dof_handler(d.dof_handler);
    const std::vector<DataComponentInterpretation::DataComponentInterpretation>
      vector_field(dim,
                   DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(d.ghosted_displacement,
                             std::vector<std::string>(dim, "displacement"),
                             DataOut<dim>::type_dof_data,
                             vector_field);
    data_out.add_data_vector(d.ghosted_velocity,
                             std::vector<std::string>(dim, "velocity"),
                             DataOut<dim>::type_dof_data,
                             vector_field);
    const StressPostprocessor<dim> stress_postprocessor(d.parameters);
    data_out.add_data_vector(d.ghosted_displacement, stress_postprocessor);
    Vector<float> material_id(d.triangulation.n_active_cells());
    Vector<float> subdomain(d.triangulation.n_active_cells());
    for (const auto &cell : d.triangulation.active_cell_iterators())
      {
        material_id(cell->active_cell_index()) = cell->material_id();
        subdomain(cell->active_cell_index())   = cell->subdomain_id();
      }
    data_out.add_data_vector(material_id, "material_id");
    data_out.add_data_vector(subdomain, "subdomain");
    data_out.build_patches(d.mapping, d.parameters.degree);

    const std::string pvtu = data_out.write_vtu_with_pvtu_record(
      directory + "/", basename, step, d.mpi_communicator, 6);
    auto &pvd = d.pvd_records[basename];
    pvd.emplace_back(time, pvtu);
    if (Utilities::MPI::this_mpi_process(d.mpi_communicator) == 0)
      {
        std::ofstream out(directory + "/" + basename + ".pvd");
        DataOutBase::write_pvd_record(out, pvd);
      }

    DataOutBase::DataOutFilter filter(
      DataOutBase::DataOutFilterFlags(true, true));
    data_out.write_filtered_data(filter);
    const std::string h5 =
      basename + "_" + Utilities::int_to_string(step, 6) + ".h5";
    data_out.write_hdf5_parallel(filter,
                                 directory + "/" + h5,
                                 d.mpi_communicator);
    auto &xdmf = d.xdmf_records[basename];
    xdmf.push_back(
      data_out.create_xdmf_entry(filter, h5, time, d.mpi_communicator));
    data_out.write_xdmf_file(xdmf,
                             directory + "/" + basename + ".xdmf",
                             d.mpi_communicator);
  }



  // @sect4{Checkpoints}

  template <int dim>
  BodyState
  ElasticBody<dim>::get_state() const
  {
    impl->finish_step();
    const Impl &d = *impl;
    BodyState   state;
    state.time = d.time;
    d.to_canonical(d.displacement, state.displacement);
    d.to_canonical(d.velocity, state.velocity);
    d.to_canonical(d.acceleration, state.acceleration);
    d.to_canonical(d.load, state.load);
    d.to_canonical(d.previous_point_load, state.point_load);
    d.to_canonical(d.dirichlet_offset, state.dirichlet_offset);
    state.external_work   = d.external_work;
    state.point_load_work = d.point_load_work;
    state.time_step       = d.last_time_step;
    return state;
  }



  template <int dim>
  void
  ElasticBody<dim>::set_state(const BodyState &state)
  {
    impl->finish_step();
    Impl &d = *impl;
    d.from_canonical(state.displacement, d.displacement);
    d.from_canonical(state.velocity, d.velocity);
    d.from_canonical(state.acceleration, d.acceleration);
    d.from_canonical(state.load, d.load);
    d.from_canonical(state.point_load, d.previous_point_load);
    d.from_canonical(state.dirichlet_offset, d.dirichlet_offset);
    std::fill(d.spring_load.begin(), d.spring_load.end(), 0.);
    d.time             = state.time;
    d.last_time_step   = state.time_step;
    d.external_work    = state.external_work;
    d.point_load_work  = state.point_load_work;
    d.mass_terms_valid = false;
    d.ghosts_valid     = false;
    d.residual_valid   = false;
    d.update_polylines();
  }



  template class ElasticBody<2>;
} // namespace fem
