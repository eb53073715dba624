// fem::ElasticBody: the fields for ParaView, deal.II DataOut to VTU with a
// PVD record and to HDF5 with an XDMF record (doc/design.md §3, "Outputs").

#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include "elastic_body_impl.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fem
{
  namespace
  {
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
  } // namespace



  template <int dim>
  void
  ElasticBody<dim>::Impl::write_output(const std::string &directory,
                                       const std::string &basename,
                                       const unsigned int step,
                                       const double       time)
  {
    Impl &d = *this;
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

    // zlib's fastest level: deal.II's default (best compression) cost the
    // default case 0.15 s a cycle, a quarter of its FE windows, for .vtu
    // files 3 % smaller.
    DataOutBase::VtkFlags vtk_flags;
    vtk_flags.compression_level = DataOutBase::VtkFlags::best_speed;
    data_out.set_flags(vtk_flags);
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



  // The instantiations for dim = 2 (plane strain, the only one).

  template void
  ElasticBody<2>::Impl::write_output(const std::string &,
                                     const std::string &,
                                     const unsigned int,
                                     const double);
} // namespace fem
