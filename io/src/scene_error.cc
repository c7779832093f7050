#include "orthodyn/io/scene_error.h"

namespace orthodyn {

SceneError::~SceneError() = default;

}  // namespace orthodyn
