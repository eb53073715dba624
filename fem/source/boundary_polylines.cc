// fem::ElasticBody: the boundary faces as polylines of their support points,
// kept up to date with the body, and the map from a point on a segment to the
// polyline's nodes (doc/design.md §2.7–2.8).

#include <deal.II/fe/fe.h>

#include <fem/elastic_frame.h>

#include "elastic_body_impl.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace fem
{



  // @sect4{Polylines (doc/design.md §2.7)}

  template <int dim>
  unsigned int
  ElasticBody<dim>::Impl::add_boundary_polyline(
    const types::boundary_id boundary_id,
    const unsigned int       axis)
  {
    AssertThrow(axis < dim, ExcMessage("axis must be < dim"));
    const FiniteElement<dim>          &base = fe.base_element(0);
    const unsigned int                 p    = parameters.degree;
    const std::vector<Point<dim - 1>> &unit_points =
      base.get_unit_face_support_points();

    // One entry per face: nodes sorted along the axis, with their ξ.
    struct FaceElement
    {
      double                    start;
      std::vector<double>       xi;
      std::vector<Point<dim>>   points;
      std::vector<PolylineNode> nodes;
    };
    std::vector<FaceElement>             elements;
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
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
                PolylineNode node;
                for (unsigned int j = 0; j < face_dofs.size(); ++j)
                  {
                    const auto ci = fe.face_system_to_component_index(j, f);
                    if (ci.second == b)
                      node.dofs[ci.first] = face_dofs[j];
                  }
                for (unsigned int c = 0; c < dim; ++c)
                  node.local[c] =
                    locally_owned_dofs.is_element(node.dofs[c]) ?
                      static_cast<int>(
                        locally_owned_dofs.index_within_set(node.dofs[c])) :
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

    Polyline polyline;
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
            interface_index.emplace(node.dofs[c], interface_dofs.size());
          if (inserted)
            {
              interface_dofs.push_back(node.dofs[c]);
              interface_local.push_back(node.local[c]);
              compliance_valid = false;
            }
          node.interface[c] = it->second;
        }
    std::vector<unsigned int> owned_nodes;
    for (const auto &node : polyline.nodes)
      for (unsigned int c = 0; c < dim; ++c)
        if (node.local[c] >= 0)
          owned_nodes.push_back(node.local[c]);
    check_not_condensed(owned_nodes,
                        "the polyline of boundary " +
                          std::to_string(boundary_id));
    polylines.push_back(polyline);
    update_polylines();
    return polylines.size() - 1;
  }



  template <int dim>
  const BoundaryPolyline<dim> &
  ElasticBody<dim>::Impl::boundary_polyline(const unsigned int polyline) const
  {
    AssertThrow(polyline < polylines.size(), ExcMessage("no such polyline"));
    return polylines[polyline].data;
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
      weights.emplace_back(e * p + a, face_shape_function(xi, a, x));
    return weights;
  }



  // The instantiations for dim = 2 (plane strain, the only one).

  template unsigned int
  ElasticBody<2>::Impl::add_boundary_polyline(const types::boundary_id,
                                              const unsigned int);

  template const BoundaryPolyline<2> &
  ElasticBody<2>::Impl::boundary_polyline(const unsigned int) const;

  template void
  ElasticBody<2>::Impl::update_polylines();

  template PointVector<std::pair<unsigned int, double>>
  ElasticBody<2>::Impl::point_weights(const unsigned int,
                                      const unsigned int,
                                      const double,
                                      const PointInterpolation) const;
} // namespace fem
