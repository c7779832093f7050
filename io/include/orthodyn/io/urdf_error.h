#pragma once

#include "orthodyn/core/error.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// A URDF that cannot be loaded: the file cannot be read, the XML is malformed, urdfdom rejects it,
/// or it describes something orthodyn cannot simulate (a negative mass, a non-physical inertia, a
/// cycle, a mimic naming an unknown joint, a NaN in an origin, a massless link between two moving
/// joints, ...). The message reads `file:line: element 'name': problem`, with the line of the
/// element at fault, for instance `robot.urdf:42: joint 'j2': urdfdom: Joint [j2] is of type
/// REVOLUTE but it does not specify limits`, and quotes urdfdom's own diagnostics, which are
/// captured instead of printed.
class ORTHODYN_EXPORT UrdfError : public ModelError {
 public:
  using ModelError::ModelError;
  ~UrdfError() override;
};

}  // namespace orthodyn
