#pragma once
// Sines and cosines of many angles at once, for the kinematic sweeps: every revolute joint
// of a configuration at the start of a sweep, instead of one libm call per joint. libm's
// sin and cos are scalar and take about 12 ns a pair here, a quarter of the iiwa's CRBA;
// this evaluates eight angles per call in the vector registers.

namespace torq {

/// sines[i] = sin(angles[i]), cosines[i] = cos(angles[i]) for i < count, within one unit in
/// the last place (faithfully rounded) for |angle| <= kLargestVectorAngle; larger, infinite
/// and NaN angles take libm's sin and cos. The arrays may not overlap.
void sin_cos(const double* angles, int count, double* sines, double* cosines);

/// sin_cos evaluates the angles in blocks of this many; a count that is a multiple of it
/// saves the copy of the last, partial block (zero angles are fine padding).
inline constexpr int kSinCosBlock = 8;

/// Beyond this magnitude sin_cos hands an angle to libm: the reduction by pi / 2 in three
/// parts is exact up to here, and joint angles stay far below it.
inline constexpr double kLargestVectorAngle = 1e5;

}  // namespace torq
