// libFuzzer harness: the scene parser and --set overrides take arbitrary bytes and either return a valid
// scene or throw SceneError; anything else (a crash, a sanitizer report, another exception) is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    booming::scene::Scene scene = booming::scene::parseScene(text, "fuzz.toml");
    (void)booming::scene::parseScene(booming::scene::toToml(scene), "printed");  // what we print reads back
  } catch (const booming::scene::SceneError&) {
  }
  booming::scene::Scene scene;
  try {
    booming::scene::applyOverride(scene, text);
    booming::scene::validate(scene);
  } catch (const booming::scene::SceneError&) {
  }
  return 0;
}
