#pragma once
// sin and cos of six angles at once, to about 1 ulp for |x| < 1e5: Cody-Waite reduction by pi/2
// and fdlibm's minimax kernels, written without branches so the compiler vectorises the loop.
// Six libm sincos calls would cost as much as the whole forward kinematics.
#include <bit>
#include <cstdint>

#include "workcell/robot/types.hpp"

namespace workcell::robot::detail {

inline void sincos6(const Joints& x, Joints& s, Joints& c) {
  constexpr double two_over_pi = 0.63661977236758134308;
  constexpr double pio2_hi = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2_lo = 6.07710050650619224932e-11;  // pi/2 - pio2_hi
  constexpr double round_magic = 6755399441055744.0;      // 1.5 * 2^52: adding it rounds to an integer
  for (int i = 0; i < kJoints; ++i) {
    const double shifted = x[i] * two_over_pi + round_magic;
    const double k = shifted - round_magic;
    const auto quadrant = std::bit_cast<std::uint64_t>(shifted);  // low bits hold k mod 4
    const double r = (x[i] - k * pio2_hi) - k * pio2_lo;
    const double z = r * r;
    const double sin_r = r + r * z *
                                 (-1.66666666666666324348e-01 +
                                  z * (8.33333333332248946124e-03 +
                                       z * (-1.98412698298579493134e-04 +
                                            z * (2.75573137070700676789e-06 +
                                                 z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    const double cos_r = 1.0 - 0.5 * z +
                         z * z *
                             (4.16666666666666019037e-02 +
                              z * (-1.38888888888741095749e-03 +
                                   z * (2.48015872894767294178e-05 +
                                        z * (-2.75573143513906633035e-07 +
                                             z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    // Odd quadrants swap sin and cos; quadrants 2, 3 negate sin, quadrants 1, 2 negate cos.
    const std::uint64_t swap = ~((quadrant & 1U) - 1U);
    const auto sb = std::bit_cast<std::uint64_t>(sin_r);
    const auto cb = std::bit_cast<std::uint64_t>(cos_r);
    const std::uint64_t so = ((sb & ~swap) | (cb & swap)) ^ ((quadrant & 2U) << 62);
    const std::uint64_t co = ((cb & ~swap) | (sb & swap)) ^ (((quadrant + 1U) & 2U) << 62);
    s[i] = std::bit_cast<double>(so);
    c[i] = std::bit_cast<double>(co);
  }
}

}  // namespace workcell::robot::detail
