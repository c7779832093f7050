#pragma once

#include "orthodyn/core/error.h"
#include "orthodyn/export.h"

namespace orthodyn {

/// A scene file that cannot be loaded. The message reads `file:line: element 'name': problem`
/// ("scene.xml:12: body 'bob': mass -1 is negative"; `file:line: <gravity>: problem` for an
/// element without a name), with the line of the
/// element at fault: an unknown element or attribute, a missing required attribute, a number that
/// does not parse or is not finite, a negative mass, a non-physical inertia, an unknown body, link
/// or joint, an unknown joint type, a duplicate name, a plugin or URDF include that fails (the
/// plugin's or the URDF's own message quoted after the include's line), malformed XML
/// (`file:line: malformed XML: ...`), or a file that cannot be read (`file: cannot be read: ...`).
class ORTHODYN_EXPORT SceneError : public ModelError {
 public:
  using ModelError::ModelError;
  ~SceneError() override;
};

}  // namespace orthodyn
