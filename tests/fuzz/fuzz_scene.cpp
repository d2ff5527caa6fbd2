// libFuzzer target: any text given to the scene parser either parses or is
// refused with a SceneError; nothing else may escape, crash or hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "model/scene.hpp"

#include "setup/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    floe::parse_scene(text, "fuzz.yaml");
  } catch (const floe::SceneError&) {
  }
  return 0;
}
