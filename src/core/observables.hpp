#pragma once
// Observables of the mobile bed, averaged over a sampling interval (every step contributes, or every stride-th
// step with at least 10 per collision time: observerStride), so that collision noise above the sampling rate
// does not alias into the band of the bed's modes.
// Units: energies mgd per mobile grain, velocities sqrt(gd), heights d.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/engine.hpp"
#include "core/particles.hpp"

namespace booming::core {

struct BedSample {
  double keTranslational = 0.0;  // per mobile grain
  double keRotational = 0.0;     // per mobile grain
  double vzBed = 0.0;            // mean base-normal velocity of the mobile grains
  double vzTop = 0.0;            // the same for the top layer (grains within 1 d of the surface)
  double zCom = 0.0;             // centre-of-mass height of the mobile grains
  double vxBed = 0.0;            // mean downslope velocity
  std::vector<double> vzLayers;  // mean vz in bins of height layerWidth from z = 0 (0 for empty bins)
  std::vector<double> vxLayers;  // mean vx (downslope) in the same bins: the velocity profile
  // The solid fraction in the same bins: every grain's volume inside the bin (exact sphere slices, fixed
  // grains included) over the bin's volume lx ly w (NaN until the observer knows the cell's area). It and the
  // temperature are averaged over every 16th step of the interval (the first included).
  std::vector<double> phiLayers;
  // The granular temperature in the same bins: the mobile grains' velocity variance about the bin's mean
  // velocity, averaged over x, y and z ((g d); 0 for bins with fewer than two grains).
  std::vector<double> temperatureLayers;
  // The stress in the same bins (m g / d^2, compressive positive, averaged over every 32nd step; NaN until the
  // observer knows the cell's area): the contacts' f_a d_b split over the bins along each centre-to-centre
  // segment by the share of its height in each (f the force on the upper end's grain, d its separation), plus
  // the mobile grains' momentum flux m u_a u_b about the bin's mass-weighted mean velocity, over lx ly w.
  // stressXz is the downslope force per area across a horizontal plane on the material below it from the
  // material above, with a minus sign (the tensor's xz component: negative in a flow down the slope), so the
  // steady-flow balance reads -stressXz / stressZz = tan theta.
  std::vector<double> stressXxLayers, stressYyLayers, stressZzLayers, stressXzLayers;
  // The energy ledger at the sample's end since the run stage began (all grains, m g d; NaN without the
  // audit): see core::EnergyLedger.
  double energyGravity = std::numeric_limits<double>::quiet_NaN();
  double energyParameters = std::numeric_limits<double>::quiet_NaN();
  double energyKinetic = std::numeric_limits<double>::quiet_NaN();
  double energyElastic = std::numeric_limits<double>::quiet_NaN();
  double energyDamping = std::numeric_limits<double>::quiet_NaN();
  double energyTangential = std::numeric_limits<double>::quiet_NaN();
  double energyResidual = std::numeric_limits<double>::quiet_NaN();
};

// Engine steps between two observations of the bed: at least 10 per collision time t_c (the fastest motion in
// the bed; `stepsPerCollision` = t_c / dt) and at least 8 per sampling interval of `sampleSteps` steps. The
// sample's boxcar average over the interval is then still the anti-alias filter of every series: the first
// frequency folded into it, 1 / (stride dt), lies at 10 / t_c or above, where a step-resolved bed holds no motion.
std::int64_t observerStride(double stepsPerCollision, std::int64_t sampleSteps);

class BedObserver {
 public:
  // Takes the layer bins and the top layer from the grains' current heights: bins of `layerWidth` from
  // z = 0 to 2 d above the highest mobile grain; the top layer is everything above the surface minus 1 d,
  // the surface being the height below which 99% of the mobile grains lie.
  BedObserver(const Particles& particles, double layerWidth);
  // The same bins and top layer as an earlier observer (resuming a run).
  BedObserver(std::size_t layers, double layerWidth, double surface);
  // The cell's area lx ly (d^2), for the solid fraction.
  void setCellArea(double area) { m_area = area; }
  // Adds the current state to the running average (on `threads` threads; the same sums for any count).
  // Without `contacts` the stress holds only the momentum flux.
  void accumulate(const Particles& particles, int threads = 1, const std::vector<ContactForce>* contacts = nullptr);
  // The same for an engine's current step, with its contacts' forces on the steps that sample the stress.
  void accumulate(const Engine& engine);
  // Observations come every `steps` engine steps (Engine::run with `every`): the solid fraction, temperature and
  // stress keep their cadence in steps (every 16th and 32nd, to the nearest observation).
  void setStride(std::int64_t steps);
  // The average since the last call (or construction); resets the running sums.
  BedSample take();

  std::size_t layers() const { return m_bins; }
  double layerWidth() const { return m_width; }
  double surface() const { return m_surface; }
  // The scratch the sums hold (bytes), once the first observation has sized it: at most 44 a grain (40 of the
  // chunks' bins, 4 of each grain's bin) for a bed of at least 16 grains per bin, however tall.
  std::size_t scratchBytes() const;

 private:
  double m_width;
  std::size_t m_bins = 0;
  double m_surface = 0.0;
  double m_topFrom = 0.0;
  std::size_t m_steps = 0;
  BedSample m_sum;
  double m_area = 0.0;
  void resetSums();
  // vz, n, vx, vy, vx^2, vy^2, vz^2, volume, m, m vx, m vy, m vz, m vx^2, m vy^2, m vz^2, m vx vz, then the
  // contacts' xx, yy, zz, xz.
  static constexpr std::size_t kBinFields = 20;
  static constexpr std::size_t kProfileSteps = 16;  // steps between the solid fraction's and temperature's samples
  static constexpr std::size_t kStressSteps = 32;  // steps between the stress's samples
  // The same in observations (setStride): the stress's a multiple of the profiles' (it needs their momentum sums).
  std::size_t m_profileEvery = kProfileSteps, m_stressEvery = kStressSteps;
  std::size_t m_profileSteps = 0, m_stressSteps = 0;
  std::vector<double> m_bin;  // kBinFields x bins, summed over the chunks
  std::vector<double> m_partial;      // per chunk of grains (scratch)
  std::vector<double> m_partialBins;  // kBinFields x bins per chunk (scratch)
  // Per chunk and bin: two rows of (vz, n, vx, 0) for sumChunk and three of four moments for sumProfiles
  // (scratch; 64-byte aligned, so each row of four is aligned for one vector addition).
  static constexpr std::size_t kRowDoubles = 20;
  Column<double> m_rowScratch;
  std::vector<std::int32_t> m_binOf;  // each grain's bin on this step (scratch)
  std::vector<ContactForce> m_contacts;  // scratch for accumulate(const Engine&)
  void addContactStress(const std::vector<ContactForce>& contacts, const Particles& particles);
  static constexpr std::size_t kMinChunk = 2048;    // grains per chunk of the sums, at least ...
  static constexpr std::size_t kGrainsPerBin = 16;  // ... and at least this many per bin (resetSums)
  std::size_t m_chunk = kMinChunk;
  static constexpr std::size_t kFields = 10;   // ke, rot, vz, vzTop, top, mz, m, vx, n, (pad)
  void sumChunk(const Particles& particles, std::size_t chunk, bool profiles);
  void sumProfiles(const Particles& particles, std::size_t chunk);
  void addLayers(bool profiles, bool stress);
};

}  // namespace booming::core
