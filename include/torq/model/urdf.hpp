#pragma once
// Robot models from URDF (parsed by urdfdom). Fixed joints are merged into their parent body
// and their frames kept; locked joints are treated as fixed at the given value.
#include <map>
#include <string>

#include "torq/model/model.hpp"

namespace torq {

struct ModelOptions {
  /// Put a floating base (FORMULATION.md: q = [r, psi, q_j]) under the URDF root link.
  bool floating_base = false;
  /// Movable joints to lock, with their values (rad or m). The model has the same dynamics
  /// as the full model with those coordinates held at those values.
  std::map<std::string, double> locked_joints;
};

/// Builds a model from URDF text; `source` names the text in error messages (a file path).
/// Throws InputError for malformed or unsupported input.
Model<double> model_from_urdf_string(const std::string& urdf_xml, const ModelOptions& options,
                                     const std::string& source = "<string>");

/// Builds a model from a URDF file. Throws InputError naming the file on any problem.
Model<double> model_from_urdf_file(const std::string& path, const ModelOptions& options);

}  // namespace torq
