// The particle–wall contacts of the System (doc/design.md §2.2, §2.7): the
// geometry of a particle against a polyline segment with the vertex rule and
// the shares at slightly bent vertices, and the contact loop that applies
// the laws per candidate and then sums onto particles and walls in candidate
// order.
#include <dem/ellipse_geometry.h>
#include <dem/system.h>

#include "system_internals.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace dem
{
  using namespace system_internals;

  bool
  System::wall_geometry(const std::size_t i,
                        const Wall       &wall,
                        const std::size_t k,
                        ContactGeometry  &g,
                        double           &t,
                        Vec2             &normal,
                        bool             &too_deep,
                        double           &share) const
  {
    share = 1.0;
    // §2.2: closest point on the segment (ellipse: its support point in the
    // direction of the wall); a vertex shared by two segments belongs to the
    // segment that starts there, and only if the particle does not project
    // into the previous segment's interior: one contact per vertex, none
    // beside an interior contact.
    const Vec2 c    = store.position(i);
    const Vec2 a    = wall.segment_start(k);
    const Vec2 b    = wall.segment_end(k);
    const bool disk = store.shape[i] == Shape::disk;
    Ellipse    e;
    if (!disk)
      e = ellipse_of(store, i);
    // Parameter along segment q of the particle's projection: the centre for
    // a disk, the support point for an ellipse.
    GeometryStatus line_status = GeometryStatus::ok;
    auto           parameter =
      [&](const Vec2 &p0, const Vec2 &p1, ContactGeometry &line) {
        if (disk)
          return dot(c - p0, p1 - p0) / norm_squared(p1 - p0);
        double s;
        line_status = ellipse_segment_contact(e, p0, p1, line, s);
        return s;
      };
    // Where the particle projects onto segment p0 → p1, when that is
    // known without an ellipse's support point: −1 surely before p0
    // (t ≤ 0), +1 surely past p1 (t ≥ 1), 0 not known (a disk: always 0).
    // The support point projects within a − b of the centre's projection
    // (its offset along the line, (a² − b²) sin θ cos θ / (a² cos² θ + b²
    // sin² θ)^½ for a normal at θ to the major axis, is at most a − b);
    // the margin of 10⁻⁹ a is far above round-off, so every outcome is the
    // one the support point gives.
    const auto sure_side = [&](const Vec2 &p0, const Vec2 &p1) {
      const Vec2   q        = p1 - p0;
      const double length_2 = norm_squared(q);
      if (disk || !(length_2 > 0))
        return 0;
      const double slack =
        (std::abs(e.a - e.b) + 1e-9 * std::max(e.a, e.b)) * std::sqrt(length_2);
      const double along = dot(c - p0, q);
      return along - slack >= length_2 ? 1 : along + slack <= 0 ? -1 : 0;
    };
    ContactGeometry line;
    const int       known_side = sure_side(a, b);
    if (known_side > 0 && wall.has_next(k))
      return false; // the next segment's
    t = known_side < 0 ? 0 : known_side > 0 ? 1 : parameter(a, b, line);
    if (line_status == GeometryStatus::too_deep && t > 0 && t < 1)
      {
        too_deep = true;
        return false;
      }
    Vec2 vertex;
    if (t > 0 && t < 1)
      {
        // Interior: the contact first (the shares matter for a contact
        // only).
        if (!disk)
          {
            g = line;
            if (!(g.overlap > 0))
              return false;
          }
        else
          {
            // The distance along the segment's unit normal (better
            // conditioned than the difference to the projected point).
            const Vec2   unit_normal = (1.0 / norm(b - a)) * perp(b - a);
            const double side        = dot(c - a, unit_normal);
            const double r           = store.radius[i];
            if (!(std::abs(side) < r))
              return false;
            g.normal   = side > 0 ? -unit_normal : unit_normal;
            g.overlap  = r - std::abs(side);
            g.point    = c + (r - 0.5 * g.overlap) * g.normal;
            g.radius_a = r;
            g.radius_b = infinity;
          }
        // A vertex where the polyline bends by less than 10° towards the
        // particle: the particle may project into the interior of both
        // segments there, and both would press it with nearly the same
        // overlap. The two share the contact: this segment's share is the
        // particle's distance past the vertex along it over the sum of that
        // and the distance before the vertex along the neighbour, 1/2 on
        // the bisector and 0 where the projection onto this segment reaches
        // the vertex. A real corner keeps both contacts whole.
        const double length        = norm(b - a);
        const double reach         = store.radius[i];
        const auto   bent_slightly = [&](const Vec2 &p0, const Vec2 &p1) {
          return dot(b - a, p1 - p0) > 0.984807753 * length * norm(p1 - p0);
        };
        // The neighbour q0 → q1 and the particle's distance past the
        // vertex along this segment; before: the neighbour precedes it.
        const auto share_with = [&](const Vec2  &q0,
                                    const Vec2  &q1,
                                    const double here,
                                    const bool   before) {
          if (sure_side(q0, q1) != 0)
            return;
          ContactGeometry neighbour;
          const double    along = parameter(q0, q1, neighbour);
          if (along > 0 && along < 1 && bent_slightly(q0, q1))
            {
              const double there = (before ? 1 - along : along) * norm(q1 - q0);
              share *= here / (here + there);
            }
        };
        if (wall.has_previous(k) && t * length < reach)
          share_with(wall.segment_start(k == 0 ? wall.n_segments() - 1 : k - 1),
                     a,
                     t * length,
                     true);
        if (wall.has_next(k) && (1 - t) * length < reach)
          share_with(b,
                     wall.segment_end(k + 1 == wall.n_segments() ? 0 : k + 1),
                     (1 - t) * length,
                     false);
        return true;
      }
    else if (t <= 0)
      {
        if (wall.has_previous(k))
          {
            const std::size_t kp = k == 0 ? wall.n_segments() - 1 : k - 1;
            if (sure_side(wall.segment_start(kp), a) == 0)
              {
                ContactGeometry previous;
                const double    tp =
                  parameter(wall.segment_start(kp), a, previous);
                if (tp > 0 && tp < 1)
                  return false;
              }
          }
        t      = 0;
        vertex = a;
      }
    else
      {
        if (wall.has_next(k))
          return false;
        t      = 1;
        vertex = b;
      }
    // Vertex contact; the vertex counts as flat in the contact law.
    if (disk)
      {
        const Vec2   d    = vertex - c;
        const double dist = norm(d);
        const double r    = store.radius[i];
        if (!(dist < r))
          return false;
        g.normal =
          dist > 0 ? (1.0 / dist) * d : (1.0 / norm(b - a)) * perp(b - a);
        g.overlap  = r - dist;
        g.point    = 0.5 * (c + r * g.normal + vertex);
        g.radius_a = r;
        g.radius_b = infinity;
        return true;
      }
    const GeometryStatus status = ellipse_point_contact(e, vertex, normal, g);
    if (status == GeometryStatus::too_deep)
      {
        too_deep = true;
        return false;
      }
    return status == GeometryStatus::ok && g.overlap > 0;
  }


  bool
  System::wall_geometry(const std::size_t c,
                        ContactGeometry  &g,
                        double           &t,
                        double           &share) const
  {
    Vec2 normal   = wall_pair_normal[c];
    bool too_deep = false;
    return wall_geometry(wall_pair_particle[c],
                         wall_list[wall_pair_wall[c]],
                         wall_pair_segment[c],
                         g,
                         t,
                         normal,
                         too_deep,
                         share);
  }


  template <typename Normal, typename Damping, typename Tangential>
  double
  System::wall_contact_forces(const double dt_spring)
  {
    ParticleStore &s = store;

    // Particle–wall contacts, in candidate order (few, serial).
    for (Wall &wall : wall_list)
      {
        wall.force = {};
        std::fill(wall.segment_forces.begin(),
                  wall.segment_forces.end(),
                  Vec2{});
        wall.contact_stiffness = 0;
        wall.n_contacts        = 0;
        wall.contacts.clear();
      }
    // The contact laws per candidate (in parallel: each writes only its
    // own slots), then the sums on particles and walls in candidate order,
    // so the result does not depend on the thread count.
    const std::size_t n_wall_pairs  = wall_pair_particle.size();
    std::size_t       too_deep_wall = n_wall_pairs;
    wall_pair_last_displacement     = wall_pair_displacement;
    wall_pair_last_touching         = wall_pair_touching;
    // A contact new on segment k of a wall where the particle touched the
    // adjacent segment k ± 1 in the last evaluation, the two bent by less
    // than 10° (the vertex rule's "slightly"): the particle slides across
    // the vertex, and its tangential spring goes on (doc/design.md §2.2).
    // The spring is a coordinate along the contact's tangent, so it
    // carries over into the new segment's frame as it is.
    const auto inherited_spring = [&](const std::size_t c, double &xi) {
      const std::uint32_t i    = wall_pair_particle[c];
      const std::uint32_t w    = wall_pair_wall[c];
      const std::uint32_t k    = wall_pair_segment[c];
      const Wall         &wall = wall_list[w];
      const std::size_t   n    = wall.n_segments();
      const Vec2          e    = wall.segment_end(k) - wall.segment_start(k);
      const auto          take = [&](const std::size_t d) {
        if (d == c || wall_pair_particle[d] != i || wall_pair_wall[d] != w ||
            !wall_pair_last_touching[d])
          return false;
        const std::uint32_t q = wall_pair_segment[d];
        const bool          adjacent =
          (wall.has_next(k) && q == (k + 1) % n) ||
          (wall.has_previous(k) && q == (k == 0 ? n - 1 : k - 1));
        if (!adjacent)
          return false;
        const Vec2 f = wall.segment_end(q) - wall.segment_start(q);
        if (!(dot(e, f) > 0.984807753 * norm(e) * norm(f)))
          return false;
        xi = wall_pair_last_displacement[d];
        return true;
      };
      // The particle's candidates are consecutive.
      for (std::size_t d = c; d-- > 0 && wall_pair_particle[d] == i;)
        if (take(d))
          return true;
      for (std::size_t d = c + 1;
           d < wall_pair_particle.size() && wall_pair_particle[d] == i;
           ++d)
        if (take(d))
          return true;
      return false;
    };
    const auto wall_contact = [&](const std::size_t c) {
      const std::uint32_t i    = wall_pair_particle[c];
      const std::uint32_t w    = wall_pair_wall[c];
      const std::uint32_t k    = wall_pair_segment[c];
      const Wall         &wall = wall_list[w];
      ContactGeometry     g;
      double              t;
      bool                deep = false;
      double              share;
      const bool          touching =
        wall_geometry(i, wall, k, g, t, wall_pair_normal[c], deep, share);
      if (deep)
        {
#pragma omp critical(dem_too_deep_wall)
          too_deep_wall = std::min(too_deep_wall, c);
        }
      if (!touching)
        {
          wall_pair_touching[c]     = 0;
          wall_pair_displacement[c] = 0;
          wall_pair_fx[c]           = 0;
          wall_pair_fy[c]           = 0;
          return 0.0;
        }
      wall_pair_touching[c]    = 1;
      const PairProperties &pp = wall_properties(i, w);
      const NormalResponse  nr =
        Normal::evaluate(g.overlap, g.radius_a, g.radius_b, pp);
      const double m   = s.mass[i];
      const Vec2   r_i = g.point - s.position(i);
      const Vec2   v_p = {s.vx[i] - s.omega[i] * r_i.y,
                          s.vy[i] + s.omega[i] * r_i.x};
      const Vec2   v_w = (1.0 - t) * wall.velocities[k] +
                       t * wall.velocities[(k + 1) % wall.points.size()];
      const Vec2   v_rel = v_w - v_p;
      const Vec2   tt    = perp(g.normal);
      const double v_n   = dot(v_rel, g.normal);
      const double v_t   = dot(v_rel, tt);
      const double c_n   = Damping::coefficient(nr.stiffness, m, pp);
      double       f_n   = nr.force - c_n * v_n;
      f_n                = f_n > 0 ? f_n : 0.0;
      double f_t         = 0;
      if (wall.tangential && pp.friction > 0 && !wall_pair_last_touching[c] &&
          wall.n_segments() > 1)
        inherited_spring(c, wall_pair_displacement[c]);
      if (wall.tangential && pp.friction > 0)
        f_t = Tangential::force(wall_pair_displacement[c],
                                v_t,
                                dt_spring,
                                f_n,
                                nr.stiffness,
                                c_n,
                                pp);
      else
        wall_pair_displacement[c] = 0;
      // On the wall; a contact shared by two segments at a vertex
      // (wall_geometry) counts with its share on each.
      const Vec2 f                = share * (f_n * g.normal + f_t * tt);
      wall_pair_fx[c]             = -f.x;
      wall_pair_fy[c]             = -f.y;
      wall_pair_px[c]             = g.point.x;
      wall_pair_py[c]             = g.point.y;
      wall_pair_t[c]              = t;
      wall_pair_stiffness[c]      = share * nr.stiffness;
      wall_pair_contact_normal[c] = g.normal;
      return g.overlap / s.semi_minor[i];
    };
    const double max_fraction = max_over(n_wall_pairs,
                                         n_wall_pairs > wall_parallel_threshold,
                                         wall_contact);
    if (too_deep_wall < n_wall_pairs)
      fail_too_deep(too_deep_wall, true);

    for (std::size_t c = 0; c < n_wall_pairs; ++c)
      if (wall_pair_touching[c])
        {
          const std::uint32_t i     = wall_pair_particle[c];
          const std::uint32_t k     = wall_pair_segment[c];
          Wall               &wall  = wall_list[wall_pair_wall[c]];
          const Vec2          f     = {-wall_pair_fx[c], -wall_pair_fy[c]};
          const Vec2          point = {wall_pair_px[c], wall_pair_py[c]};
          s.fx[i] -= f.x;
          s.fy[i] -= f.y;
          s.torque[i] -= cross(point - s.position(i), f);
          wall.force += f;
          wall.segment_forces[k] += f;
          wall.contact_stiffness += wall_pair_stiffness[c];
          ++wall.n_contacts;
          if (wall.record_contacts)
            wall.contacts.push_back({k,
                                     wall_pair_t[c],
                                     point,
                                     f,
                                     s.id[i],
                                     wall_pair_stiffness[c],
                                     wall_pair_contact_normal[c]});
        }
    return max_fraction;
  }


  System::WallForceFunction
  System::wall_force_function_of(const ContactParameters &contact)
  {
    WallForceFunction result = nullptr;
    bind_laws(contact,
              [&result](auto *normal, auto *damping, auto *tangential) {
                using N = std::remove_pointer_t<decltype(normal)>;
                using D = std::remove_pointer_t<decltype(damping)>;
                using T = std::remove_pointer_t<decltype(tangential)>;
                result  = &System::wall_contact_forces<N, D, T>;
              });
    return result;
  }
} // namespace dem
