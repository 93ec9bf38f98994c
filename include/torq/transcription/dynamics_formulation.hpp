#pragma once
// The one switch between the two transcriptions of the paper (FORMULATION.md,
// "Transcription"): dynamics defects by forward dynamics (paper eq. 5) or by inverse dynamics
// (paper eq. 7). Nothing else in a transcription depends on it.
#include <string_view>

namespace torq {

enum class DynamicsFormulation { Forward, Inverse };

/// "forward" or "inverse", as in solution files.
constexpr std::string_view dynamics_formulation_name(DynamicsFormulation formulation) {
  return formulation == DynamicsFormulation::Forward ? "forward" : "inverse";
}

}  // namespace torq
