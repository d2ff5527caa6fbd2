// Reading a scene: the YAML file, with its --set overrides, into a Scene;
// every error a SceneError naming file, line and key.
#pragma once
#include <string>
#include <vector>

#include "model/scene.hpp"

namespace floe {

/// \brief Parses a scene file; `overrides` are "key.path=value" strings (--set).
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
/// \brief Parses scene text (for tests); `name` is used in messages.
Scene parse_scene(const std::string& text, const std::string& name,
                  const std::vector<std::string>& overrides = {});

}  // namespace floe
