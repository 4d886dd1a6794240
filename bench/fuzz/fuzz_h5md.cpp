// libFuzzer harness: the H5MD readers (a run's state.h5, series.h5 and trajectory.h5) take arbitrary bytes (through a file, as
// in use; the corpus holds real files, which the fuzzer mutates) and either return what they read or throw
// DamagedFileError / FormatError naming the file and the problem: no crash, no hang, no leak of ours.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "io/errors.hpp"
#include "io/h5md.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/booming-fuzz-" + std::to_string(::getpid()) + ".h5";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)booming::io::readState(path);
  } catch (const booming::io::DamagedFileError&) {
  } catch (const booming::io::FormatError&) {
  }
  for (const char* column : {"vz_bed", "vx_bed", "ke_translational"}) {
    try {
      (void)booming::io::readSeries(path, column);
    } catch (const booming::io::DamagedFileError&) {
    } catch (const booming::io::FormatError&) {
    }
  }
  try {
    const booming::io::TrajectoryReader trajectory(path);
    std::vector<float> position, velocity;
    for (std::size_t k = 0; k < trajectory.frames() && k < 4; ++k) trajectory.frame(k, position, velocity);
  } catch (const booming::io::DamagedFileError&) {
  } catch (const booming::io::FormatError&) {
  }
  return 0;
}
