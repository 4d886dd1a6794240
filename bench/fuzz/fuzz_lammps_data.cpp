// libFuzzer harness: the LAMMPS data and dump readers take arbitrary bytes (through a file, as in use) and
// either return grains or throw FormatError / ParameterError naming the problem.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/contact_model.hpp"
#include "io/lammps_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/booming-fuzz-" + std::to_string(::getpid()) + ".data";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)booming::io::readLammpsData(path, {2});
  } catch (const booming::io::FormatError&) {
  } catch (const booming::core::ParameterError&) {
  }
  try {
    (void)booming::io::readLammpsDump(path);
  } catch (const booming::io::FormatError&) {
  }
  return 0;
}
