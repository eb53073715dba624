#ifndef fem_frame_mesh_h
#define fem_frame_mesh_h

#include <deal.II/grid/tria.h>

#include <fem/elastic_frame.h>

namespace fem
{
  /**
   * Build the frame mesh (doc/design.md §2.7) into an empty triangulation:
   * GridGenerator::subdivided_hyper_rectangle with step sizes and a material
   * table whose hole (the specimen) is numbers::invalid_material_id. The
   * specimen width, height and the membrane thickness are divided into
   * equal elements no longer than max_inner_element_length, the platen
   * thickness into rows graded by platen_grading (equal rows for 1).
   * Material and
   * boundary ids as in frame_ids. Returns the largest inner-face element
   * length.
   */
  double
  make_frame_mesh(dealii::Triangulation<2> &triangulation,
                  const FrameParameters    &parameters);
} // namespace fem

#endif
