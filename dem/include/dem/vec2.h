#ifndef dem_vec2_h
#define dem_vec2_h

#include <dem/portable_math.h>

#include <cmath>

namespace dem
{
  /**
   * A 2D vector of doubles with the few operations the DEM needs.
   */
  struct Vec2
  {
    double x = 0.0;
    double y = 0.0;
  };

  inline Vec2
  operator+(const Vec2 &a, const Vec2 &b)
  {
    return {a.x + b.x, a.y + b.y};
  }

  inline Vec2
  operator-(const Vec2 &a, const Vec2 &b)
  {
    return {a.x - b.x, a.y - b.y};
  }

  inline Vec2
  operator-(const Vec2 &a)
  {
    return {-a.x, -a.y};
  }

  inline Vec2
  operator*(const double s, const Vec2 &a)
  {
    return {s * a.x, s * a.y};
  }

  inline Vec2
  operator*(const Vec2 &a, const double s)
  {
    return {s * a.x, s * a.y};
  }

  inline Vec2 &
  operator+=(Vec2 &a, const Vec2 &b)
  {
    a.x += b.x;
    a.y += b.y;
    return a;
  }

  inline Vec2 &
  operator-=(Vec2 &a, const Vec2 &b)
  {
    a.x -= b.x;
    a.y -= b.y;
    return a;
  }

  inline double
  dot(const Vec2 &a, const Vec2 &b)
  {
    return a.x * b.x + a.y * b.y;
  }

  /// The z component of the 3D cross product a × b.
  inline double
  cross(const Vec2 &a, const Vec2 &b)
  {
    return a.x * b.y - a.y * b.x;
  }

  inline double
  norm(const Vec2 &a)
  {
    return std::sqrt(a.x * a.x + a.y * a.y);
  }

  inline double
  norm_squared(const Vec2 &a)
  {
    return a.x * a.x + a.y * a.y;
  }

  /// The vector turned by +90°: ẑ × a.
  inline Vec2
  perp(const Vec2 &a)
  {
    return {-a.y, a.x};
  }

  /// The vector turned by the angle whose cosine and sine are given.
  inline Vec2
  rotate(const Vec2 &a, const double cos_angle, const double sin_angle)
  {
    return {cos_angle * a.x - sin_angle * a.y,
            sin_angle * a.x + cos_angle * a.y};
  }

  /// The unit vector at the given angle from the x axis: one argument
  /// reduction for both components, bitwise portable::cos and
  /// portable::sin (the same bits on every machine).
  inline Vec2
  unit_vector(const double angle)
  {
    Vec2 u;
    portable::sincos(angle, u.y, u.x);
    return u;
  }
} // namespace dem

#endif
