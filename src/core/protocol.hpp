#pragma once
// The paper's preparation protocol as engine operations (no I/O): grains on a loose lattice above a flat
// floor, the rough base made of the grains that settle onto the floor, and the chain-model estimate of the
// bed's lowest vertical mode. Units: d, sqrt(d/g), m, mg/d.

#include <cstdint>
#include <random>

#include "core/engine.hpp"

namespace booming::core {

struct PourSpec {
  double lx = 20.0;         // d
  double ly = 10.0;         // d
  std::size_t count = 8000; // grains
  double sigma = 0.0;       // diameters uniform in [1 - sigma, 1 + sigma]
  double spacing = 1.2;     // lattice spacing (at least the largest diameter), d
  double speed = 0.1;       // r.m.s. initial speed per component, sqrt(gd)
};

// All grains mobile, on a jittered simple cubic lattice starting just above the floor z = 0 (so the pour
// needs no long free fall), with random velocities. Masses are diameter^3 (density 6/pi). Ids 1..count.
Particles makePourLattice(const PourSpec& spec, std::mt19937_64& rng, Box& box);

// Fixes every mobile grain whose gap to the floor (z - r - floorZ) is below `gap`, at rest. Returns how
// many were fixed.
std::size_t fixGrainsNearFloor(Particles& particles, double floorZ, double gap);

// The same in a running engine, for the grains that reach the floor through a hole in the base: the grains are
// edited (forces recomputed before the next step) only when one is that low. Returns how many were fixed.
std::size_t fixFallenGrains(Engine& engine, double gap);

std::size_t mobileCount(const Particles& particles);

// The lightest grain's mass (1 for no grains): what the time step is chosen for.
double lightestMass(const Particles& particles);

// The number of layers nL = N_mobile / (Lx Ly) (the paper's 40 = 8000 / 200).
double layerCount(const Particles& particles, const Box& box);

// The lowest vertical mode of a chain of nL grains of mass 1 on springs kn, fixed at the bottom and free at
// the top: f = sqrt(kn) / (4 nL) (cycles per sqrt(d/g)), valid for nL >> 1.
double chainModeFrequency(double kn, double layers);

// The same chain for any contact law (the paper's argument carried to Hertz and soft-layer contacts): contact
// j from the top carries the weight of j grains (j mg, gravity along the chain), so its stiffness is the law's
// dF/d delta at the static overlap of that load: for Hertz 1.5 kn^{2/3} R_eff^{1/3} (j mg)^{1/3}, so that
// f ~ kn^{1/3} nL^{-5/6}. The lowest mode of that chain (masses 1, fixed below, free above; round(nL) grains,
// nL >= 1) by the eigenvalues of its stiffness matrix, cycles per sqrt(d/g). For the Hooke law it is the
// formula above (the discrete chain is lower by about 1/(2 nL): 1.2% at nL = 40). R_eff = 1/4 (grains of d = 1).
double chainModeFrequency(const ContactParams& contact, double layers);

}  // namespace booming::core
