#include "analysis/spectrum_file.hpp"

#include <system_error>
#include <vector>

#include "io/h5.hpp"
#include "io/text_file.hpp"

namespace booming::analysis {

namespace fs = std::filesystem;

void writeSpectrumFile(const fs::path& path, const BedModeReport& r) {
  const fs::path temporary = path.string() + ".tmp";
  try {
    io::h5::File file(temporary, io::h5::Mode::Create);
    {  // every group closed before the file, so that its close sees the last writes
      io::h5::Handle spectra = io::h5::requireGroup(file.id(), "spectra");
      io::h5::writeDataset(spectra.id(), "frequency", r.vzSpectrum.frequency);
      io::h5::writeDataset(spectra.id(), "psd_vz_bed", r.vzSpectrum.power);
      io::h5::writeDataset(spectra.id(), "psd_ke_translational", r.keSpectrum.power);
      io::h5::writeDataset(spectra.id(), "coherence_bottom_top", r.coherenceSpectrum);
      io::h5::writeAttribute(spectra.id(), "units", std::string("frequency sqrt(g/d); PSD (unit)^2 per sqrt(g/d); Welch, Hann, "
                                                                "half overlap, linear detrend"));
      io::h5::writeAttribute(spectra.id(), "segment", static_cast<std::int64_t>(r.segment));
      io::h5::Handle gram = io::h5::requireGroup(file.id(), "spectrogram");
      std::vector<double> times;
      for (double t : r.vzSpectrogram.time) times.push_back(r.time.front() + t);
      io::h5::writeDataset(gram.id(), "time", times);
      io::h5::writeDataset(gram.id(), "frequency", r.vzSpectrogram.frequency);
      io::h5::writeDataset(gram.id(), "psd_vz_bed", r.vzSpectrogram.power, r.vzSpectrogram.frequency.size());
      io::h5::writeAttribute(gram.id(), "units", std::string("time sqrt(d/g) (segment centres); frequency sqrt(g/d); PSD "
                                                             "(sqrt(gd))^2 per sqrt(g/d), one Hann segment each, rows = times"));
      io::h5::writeAttribute(gram.id(), "segment", static_cast<std::int64_t>(r.segment));
      io::h5::Handle window = io::h5::requireGroup(file.id(), "window");
      io::h5::writeDataset(window.id(), "time", r.time);
      io::h5::writeDataset(window.id(), "vz_bed", r.vz);
      io::h5::writeDataset(window.id(), "ke_translational", r.ke);
      io::h5::Handle shape = io::h5::requireGroup(file.id(), "mode_shape");
      std::vector<double> z, amplitude, phase, coherence, quarter;
      for (const auto& l : r.modeShape) {
        z.push_back(l.z);
        amplitude.push_back(l.amplitude);
        phase.push_back(l.phase);
        coherence.push_back(l.coherence);
        quarter.push_back(l.quarterWave);
      }
      io::h5::writeDataset(shape.id(), "z", z);
      io::h5::writeDataset(shape.id(), "amplitude", amplitude);
      io::h5::writeDataset(shape.id(), "phase_deg", phase);
      io::h5::writeDataset(shape.id(), "coherence", coherence);
      io::h5::writeDataset(shape.id(), "quarter_wave", quarter);
      io::h5::writeAttribute(shape.id(), "frequency", r.refinedFrequency);
      io::h5::writeAttribute(shape.id(), "meaning", std::string("each layer's vz against the top layer's at the peak: "
                                                                 "|S_kt|/S_tt and arg S_kt (degrees)"));
    }
    file.close();  // a write the system refuses fails here, before the rename
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  io::renameFile(temporary, path);
}

}  // namespace booming::analysis
