#ifndef fem_frame_ids_h
#define fem_frame_ids_h

namespace fem
{
  /**
   * Material and boundary ids of the elastic frame (doc/design.md §2.7): two
   * platens [−t_m, L+t_m]×[−t_p, 0] and [−t_m, L+t_m]×[h, h+t_p], and two
   * membrane strips [−t_m, 0]×[0, h] and [L, L+t_m]×[0, h] tied to them,
   * framing the specimen [0, L]×[0, h].
   */
  namespace frame_ids
  {
    constexpr unsigned int platen   = 0;
    constexpr unsigned int membrane = 1;

    /// Platen face y = 0, x ∈ [0, L] (the load cell's face to the grains).
    constexpr unsigned int bottom_inner = 0;
    /// Platen face y = h, x ∈ [0, L].
    constexpr unsigned int top_inner = 1;
    /// Membrane face x = 0, y ∈ [0, h].
    constexpr unsigned int left_inner = 2;
    /// Membrane face x = L, y ∈ [0, h].
    constexpr unsigned int right_inner = 3;
    /// y = −t_p: fixed.
    constexpr unsigned int bottom = 4;
    /// y = h + t_p: load or displacement control.
    constexpr unsigned int top = 5;
    /// x = −t_m, y ∈ [0, h]: cell pressure.
    constexpr unsigned int left_outer = 6;
    /// x = L + t_m, y ∈ [0, h]: cell pressure.
    constexpr unsigned int right_outer = 7;
    /// The remaining (traction-free) side faces of the platens.
    constexpr unsigned int other = 8;
  } // namespace frame_ids
} // namespace fem

#endif
