// The H5MD files: a state written and read back is the same state (every array, the history, the
// bookkeeping), in the layout H5MD readers take (time-dependent elements of one sample), and the shipped states
// of the older layout still read; a series resumed from a checkpoint keeps exactly the rows the checkpoint counts;
// a trajectory's box, its frames as datasets of their own and its XDMF; the H5MD header and the reduced units
// (never in H5MD's "unit" attribute).

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <fstream>
#include <iterator>

#include "core/packing.hpp"
#include "io/h5md.hpp"
#include "io/lammps_data.hpp"
#include "scene/scene.hpp"

namespace booming::io {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("booming-h5md-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(H5md, StateRoundTripsExactly) {
  core::ChuteBedSpec spec;
  spec.mobile = 300;
  core::Box box;
  SavedState s;
  s.particles = core::makeChuteBed(spec, box);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.fx[i] = 0.1 * static_cast<double>(i);
    s.particles.wy[i] = -0.3 / static_cast<double>(i + 1);
    s.particles.tz[i] = 1e-17 * static_cast<double>(i);
  }
  s.box = box;
  s.history = {{3, 7, {1e-3, -2e-4, 5e-9}}, {8, 2, {0.0, 1.0 / 3.0, -1e-300}}};
  s.step = 123456789;
  s.time = 12.345678901234567;
  s.scene = "[scene]\nname = \"x\"\n";
  s.numbers["kn"] = 2e5;
  s.strings["stage"] = "tilt";
  const fs::path path = scratch("state.h5");
  writeState(path, s);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  const SavedState r = readState(path);
  EXPECT_EQ(r.particles.id, s.particles.id);
  EXPECT_EQ(r.particles.fixed, s.particles.fixed);
  EXPECT_EQ(r.particles.x, s.particles.x);
  EXPECT_EQ(r.particles.vz, s.particles.vz);
  EXPECT_EQ(r.particles.fx, s.particles.fx);
  EXPECT_EQ(r.particles.wy, s.particles.wy);
  EXPECT_EQ(r.particles.tz, s.particles.tz);
  EXPECT_EQ(r.particles.radius, s.particles.radius);
  EXPECT_EQ(r.particles.mass, s.particles.mass);
  ASSERT_EQ(r.history.size(), 2u);
  EXPECT_EQ(r.history[1].idA, 8);
  EXPECT_EQ(r.history[1].shear, s.history[1].shear);
  EXPECT_EQ(r.step, s.step);
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.scene, s.scene);
  EXPECT_EQ(r.numbers.at("kn"), 2e5);
  EXPECT_EQ(r.strings.at("stage"), "tilt");
  EXPECT_EQ(r.box.lx, box.lx);
  EXPECT_EQ(r.box.lz, 0.0);  // the chute: z open
  EXPECT_THROW(readState(scratch("missing.h5")), FormatError);

  // The layout: one-sample elements sharing position's step and time (hard links), the box with them, whose open
  // z holds the placeholder (twice the highest top); units as reduced_unit, none as H5MD's unit.
  h5::File file(path, h5::Mode::ReadOnly);
  h5::Handle all(H5Gopen2(file.id(), "particles/all", H5P_DEFAULT), H5Gclose, "open");
  std::vector<double> force;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    force.insert(force.end(), {s.particles.fx[i], s.particles.fy[i], s.particles.fz[i]});
  }
  EXPECT_EQ(h5::readDoubles(all.id(), "force/value"), force);
  for (const char* element : {"position", "velocity", "angular_velocity", "force", "torque", "box/edges"}) {
    const std::string name(element);
    EXPECT_EQ(h5::readIntegers(all.id(), name + "/step"), std::vector<std::int64_t>{s.step}) << name;
    EXPECT_EQ(h5::readDoubles(all.id(), name + "/time"), std::vector<double>{s.time}) << name;
    H5O_info_t step, shared;
    ASSERT_GE(H5Oget_info_by_name2(all.id(), (name + "/step").c_str(), &step, H5O_INFO_BASIC, H5P_DEFAULT), 0);
    ASSERT_GE(H5Oget_info_by_name2(all.id(), "position/step", &shared, H5O_INFO_BASIC, H5P_DEFAULT), 0);
    EXPECT_EQ(step.addr, shared.addr) << name << "/step is not position/step";
  }
  double top = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) top = std::max(top, s.particles.z[i] + s.particles.radius[i]);
  EXPECT_EQ(h5::readDoubles(all.id(), "box/edges/value"),
            (std::vector<double>{box.lx, 0, 0, 0, box.ly, 0, 0, 0, 2.0 * top}));
  h5::Handle boxGroup(H5Gopen2(all.id(), "box", H5P_DEFAULT), H5Gclose, "open");
  EXPECT_EQ(h5::readStringsAttribute(boxGroup.id(), "boundary"),
            (std::vector<std::string>{"periodic", "periodic", "none"}));
  h5::Handle position(H5Dopen2(all.id(), "position/value", H5P_DEFAULT), H5Dclose, "open");
  EXPECT_EQ(h5::readStringAttribute(position.id(), "reduced_unit"), "d");
  EXPECT_EQ(H5Aexists(position.id(), "unit"), 0);
  fs::remove_all(path.parent_path());
}

TEST(H5md, PeriodicBoxKeepsItsHeight) {
  SavedState s;
  s.box.lz = 7.5;
  s.particles.add(1, 1.0, 1.0, 1.0, 0.5, 1.0, false);
  const fs::path path = scratch("periodic.h5");
  writeState(path, s);
  EXPECT_EQ(readState(path).box.lz, 7.5);
  fs::remove_all(path.parent_path());
}

TEST(H5md, ShippedStatesOfTheOlderLayoutStillRead) {
  // assets/reproduce/*.h5 were written with plain (N, 3) datasets and the box's edges as one dataset.
  const fs::path shipped = scene::sceneDirectory().parent_path() / "reproduce" / "hertz-n-500.h5";
  ASSERT_TRUE(fs::exists(shipped)) << shipped;
  const SavedState s = readState(shipped);
  ASSERT_EQ(s.particles.size(), 500u);
  EXPECT_EQ(s.particles.vz.size(), 500u);
  EXPECT_EQ(s.box.lz, 0.0);
  EXPECT_GT(s.box.lx, 0.0);
  EXPECT_FALSE(s.history.empty());
}

TEST(H5md, SeriesResumesWithTheCheckpointsRows) {
  const fs::path path = scratch("series.h5");
  core::BedSample sample;
  sample.vzLayers.assign(4, 0.0);
  {
    SeriesWriter w(path, 4, 1.0, false, 0);
    for (int k = 0; k < 10; ++k) {
      sample.vzBed = k;
      sample.vzLayers[2] = -k;
      w.append(k * 10, k * 0.5, sample);
    }
    w.flush();
  }
  {
    SeriesWriter w(path, 4, 1.0, true, 6);  // the checkpoint counted 6 rows
    EXPECT_EQ(w.rows(), 6u);
    sample.vzBed = 100;
    w.append(60, 3.0, sample);
  }
  const SeriesColumn vz = readSeries(path, "vz_bed");
  ASSERT_EQ(vz.value.size(), 7u);
  EXPECT_EQ(vz.value[5], 5.0);
  EXPECT_EQ(vz.value[6], 100.0);
  EXPECT_EQ(vz.time[6], 3.0);
  const SeriesColumn layers = readSeries(path, "vz_layers");
  EXPECT_EQ(layers.columns, 4u);
  EXPECT_EQ(layers.value[5 * 4 + 2], -5.0);
  h5::File file(path, h5::Mode::ReadOnly);
  EXPECT_TRUE(h5::exists(file.id(), "h5md/creator"));
  h5::Handle g(H5Gopen2(file.id(), "observables/vz_bed", H5P_DEFAULT), H5Gclose, "open");
  h5::Handle d(H5Dopen2(g.id(), "value", H5P_DEFAULT), H5Dclose, "open");
  EXPECT_EQ(h5::readStringAttribute(d.id(), "reduced_unit"), "sqrt(g d)");
  EXPECT_EQ(H5Aexists(d.id(), "unit"), 0);
  h5::Handle parameters(H5Gopen2(file.id(), "parameters", H5P_DEFAULT), H5Gclose, "open");
  EXPECT_EQ(h5::readStringAttribute(parameters.id(), "unit_time"), "sqrt(d/g)");
  fs::remove_all(path.parent_path());
}

TEST(H5md, TrajectoryFramesOpenAsDatasetsOfTheirOwn) {
  // Two grains (ids 2 and 1, stored by id), three frames; after finish() each frame of position and velocity is a
  // dataset of its own, the XDMF reads those (no HyperSlab), the box (a 3 x 3 matrix) holds in its open z twice
  // the highest top of each frame, and a writer resumed with two frames keeps them and their edges exactly.
  core::Particles p;
  p.add(2, 1.0, 2.0, 3.0, 0.5, 1.0, false);
  p.add(1, 4.0, 5.0, 0.5, 0.25, 1.0, true);
  core::Box box;
  box.lx = 6.0;
  box.ly = 7.0;
  const fs::path path = scratch("trajectory.h5");
  const fs::path again = scratch("trajectory-resumed.h5");
  {
    TrajectoryWriter w(path, p, box, false, 0);
    for (int f = 0; f < 3; ++f) {
      p.z[0] = 3.0 + f;
      p.vx[0] = 0.5 * f;
      w.append(10 * f, 0.1 * f, p);
    }
    w.finish();
  }
  h5::File file(path, h5::Mode::ReadOnly);
  EXPECT_EQ(h5::readFloats(file.id(), "booming/frames/position/2"),
            (std::vector<float>{4.0f, 5.0f, 0.5f, 1.0f, 2.0f, 5.0f}));
  EXPECT_EQ(h5::readFloats(file.id(), "booming/frames/velocity/1"), (std::vector<float>{0, 0, 0, 0.5f, 0, 0}));
  const auto box3 = [](double lz) { return std::vector<double>{6, 0, 0, 0, 7, 0, 0, 0, lz}; };
  std::vector<double> edges;
  for (double lz : {7.0, 9.0, 11.0}) {
    const auto row = box3(lz);
    edges.insert(edges.end(), row.begin(), row.end());
  }
  EXPECT_EQ(h5::readDoubles(file.id(), "particles/all/box/edges/value"), edges);
  EXPECT_EQ(h5::readIntegers(file.id(), "particles/all/box/edges/step"), (std::vector<std::int64_t>{0, 10, 20}));
  EXPECT_EQ(h5::readIntegers(file.id(), "particles/all/velocity/step"), (std::vector<std::int64_t>{0, 10, 20}));
  const TrajectoryReader reader(path);
  EXPECT_EQ(reader.frames(), 3u);
  EXPECT_EQ(reader.box().lx, 6.0);
  EXPECT_EQ(reader.box().lz, 0.0);
  std::ifstream in(fs::path(path).replace_extension(".xdmf"));
  const std::string xdmf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xdmf.find("trajectory.h5:/booming/frames/position/2</DataItem>"), std::string::npos) << xdmf;
  EXPECT_NE(xdmf.find("trajectory.h5:/booming/frames/velocity/0</DataItem>"), std::string::npos) << xdmf;
  EXPECT_EQ(xdmf.find("HyperSlab"), std::string::npos);
  EXPECT_NE(xdmf.find("<Time Value=\"0.20000000000000001\"/>"), std::string::npos) << xdmf;

  fs::copy_file(path, again);
  {
    TrajectoryWriter w(again, p, box, true, 2);
    EXPECT_EQ(w.frames(), 2u);
    w.finish();
  }
  h5::File resumed(again, h5::Mode::ReadOnly);
  edges.resize(18);
  EXPECT_EQ(h5::readDoubles(resumed.id(), "particles/all/box/edges/value"), edges);
  EXPECT_FALSE(h5::exists(resumed.id(), "booming/frames/position/2"));
  EXPECT_TRUE(h5::exists(resumed.id(), "booming/frames/position/1"));
  fs::remove_all(path.parent_path());
}

}  // namespace
}  // namespace booming::io

TEST(H5md, SolidFractionAndGranularTemperatureProfiles) {
  // A simple cubic lattice of unit spheres (spacing 1) on a 4 x 4 cell, centres at z = k + 0.3 (each sphere
  // cut by a bin face): the slices of the spheres add up to pi/6 of a bin's volume, whichever way they are cut. The lowest layer is fixed (it counts for the solid fraction, not the
  // temperature). In the layer at z = 2.3, vx alternates +-0.6 about a mean of 1: variance 0.36 in x only,
  // temperature 0.12; the other mobile layers move rigidly (temperature 0).
  booming::core::Particles p;
  std::int64_t id = 1;
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        p.add(id++, 0.5 + i, 0.5 + j, 0.3 + k, 0.5, 1.0, k == 0);
        p.vx.back() = k == 2 ? 1.0 + ((i + j) % 2 ? 0.6 : -0.6) : (k == 0 ? 0.0 : 2.0);
      }
    }
  }
  booming::core::BedObserver observer(p, 1.0);
  observer.setCellArea(16.0);
  observer.accumulate(p);
  observer.accumulate(p);
  const booming::core::BedSample s = observer.take();
  ASSERT_GE(s.phiLayers.size(), 6u);
  // Bins 0 to 3 hold pi/6 each (bin 0 lacks the fixed layer's cap below z = 0 and gains the next layer's
  // equal cap above z = 0.8); bin 4 holds the top layer above z = 4, that is all but its cap of u in
  // [-0.5, -0.3]: pi (r^2 u - u^3 / 3) over it; bin 5 is empty.
  const double pi = std::numbers::pi;
  const auto slice = [&](double u) { return pi * (0.25 * u - u * u * u / 3.0); };
  for (std::size_t b = 0; b <= 3; ++b) EXPECT_NEAR(s.phiLayers[b], pi / 6.0, 1e-12) << "bin " << b;
  EXPECT_NEAR(s.phiLayers[4], pi / 6.0 - (slice(-0.3) - slice(-0.5)), 1e-12);
  EXPECT_NEAR(s.phiLayers[5], 0.0, 1e-15);
  EXPECT_NEAR(s.temperatureLayers[2], 0.12, 1e-12);
  EXPECT_NEAR(s.temperatureLayers[1], 0.0, 1e-12);
  EXPECT_NEAR(s.temperatureLayers[3], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.temperatureLayers[0], 0.0);  // fixed grains only
  // Without the cell's area there is no solid fraction.
  booming::core::BedObserver unknown(p, 1.0);
  unknown.accumulate(p);
  EXPECT_TRUE(std::isnan(unknown.take().phiLayers[1]));
  // Written with the series.
  const auto dir = std::filesystem::temp_directory_path() / ("booming-phi-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    booming::io::SeriesWriter writer(dir / "series.h5", observer.layers(), 1.0, false, 0);
    writer.append(1, 0.1, s);
  }
  const booming::io::SeriesColumn phi = booming::io::readSeries(dir / "series.h5", "phi_layers");
  const booming::io::SeriesColumn temperature = booming::io::readSeries(dir / "series.h5", "temperature_layers");
  ASSERT_EQ(phi.columns, observer.layers());
  EXPECT_NEAR(phi.value[2], std::numbers::pi / 6.0, 1e-12);
  EXPECT_NEAR(temperature.value[2], 0.12, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(H5md, VelocityProfileBinsTheMobileGrainsByHeightAndIsWrittenWithTheSeries) {
  // Grains at known heights with vx = 2 z: each 1 d bin's mean vx is twice its grains' mean height; the fixed
  // grain (vx 100) is left out.
  booming::core::Particles p;
  const double heights[] = {0.2, 0.6, 1.5, 2.25, 2.75, 4.5};
  for (int k = 0; k < 6; ++k) {
    p.add(k + 1, 1.0 + k, 1.0, heights[k], 0.5, 1.0, false);
    p.vx[static_cast<std::size_t>(k)] = 2.0 * heights[k];
  }
  p.add(7, 9.0, 1.0, 0.4, 0.5, 1.0, true);
  p.vx[6] = 100.0;
  booming::core::BedObserver observer(p, 1.0);
  observer.accumulate(p);
  const booming::core::BedSample s = observer.take();
  ASSERT_GE(s.vxLayers.size(), 5u);
  EXPECT_DOUBLE_EQ(s.vxLayers[0], 0.8);   // (0.4 + 1.2) / 2
  EXPECT_DOUBLE_EQ(s.vxLayers[1], 3.0);
  EXPECT_DOUBLE_EQ(s.vxLayers[2], 5.0);   // (4.5 + 5.5) / 2
  EXPECT_DOUBLE_EQ(s.vxLayers[3], 0.0);   // empty
  EXPECT_DOUBLE_EQ(s.vxLayers[4], 9.0);
  const auto dir = std::filesystem::temp_directory_path() / ("booming-vx-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    booming::io::SeriesWriter writer(dir / "series.h5", observer.layers(), 1.0, false, 0);
    writer.append(1, 0.1, s);
  }
  const booming::io::SeriesColumn column = booming::io::readSeries(dir / "series.h5", "vx_layers");
  ASSERT_EQ(column.columns, observer.layers());
  EXPECT_DOUBLE_EQ(column.value[2], 5.0);
  std::filesystem::remove_all(dir);
}

TEST(H5md, StressProfileSharesEachContactAlongItsSegmentAndAddsTheMomentumFlux) {
  // Grains far apart (the observer takes the contacts it is given): i at z = 2.25 over j at z = 1.25, one
  // contact across bins 1 and 2 (3/4 of its height in bin 1); a horizontal contact at z = 3.5; two grains at
  // z = 4.5 moving with velocities (1, 0, 1) and (-1, 0, -1) about their mean of zero.
  booming::core::Particles p;
  p.add(1, 1.0, 1.0, 2.25, 0.5, 1.0, false);
  p.add(2, 1.2, 1.0, 1.25, 0.5, 1.0, false);
  p.add(3, 1.0, 3.0, 3.5, 0.5, 1.0, false);
  p.add(4, 2.0, 3.0, 3.5, 0.5, 1.0, false);
  p.add(5, 1.0, 1.0, 4.5, 0.5, 1.0, false);
  p.add(6, 3.0, 1.0, 4.5, 0.5, 1.0, false);
  p.add(7, 3.0, 3.0, 6.5, 0.5, 1.0, false);  // sets the bins' extent
  p.vx[4] = 1.0, p.vz[4] = 1.0, p.vx[5] = -1.0, p.vz[5] = -1.0;
  std::vector<booming::core::ContactForce> contacts(2);
  contacts[0] = {0, 1, {-0.2, 0.0, 1.0}, {-0.3, 0.1, 2.0}};  // the force on grain 0 (the upper one)
  contacts[1] = {3, 2, {1.0, 0.0, 0.0}, {1.5, 0.0, 0.25}};
  booming::core::BedObserver observer(p, 1.0);
  const double volume = 16.0;  // lx ly w = 16 x 1
  observer.setCellArea(volume);
  observer.accumulate(p, 1, &contacts);
  const booming::core::BedSample s = observer.take();
  ASSERT_GE(s.stressZzLayers.size(), 6u);
  EXPECT_NEAR(s.stressZzLayers[1], 0.75 * 2.0 * 1.0 / volume, 1e-15);
  EXPECT_NEAR(s.stressZzLayers[2], 0.25 * 2.0 * 1.0 / volume, 1e-15);
  EXPECT_NEAR(s.stressXzLayers[1], 0.75 * -0.3 * 1.0 / volume, 1e-15);
  EXPECT_NEAR(s.stressXxLayers[1], 0.75 * -0.3 * -0.2 / volume, 1e-15);
  EXPECT_NEAR(s.stressYyLayers[2], 0.0, 1e-15);
  // The horizontal contact: all in its bin, xx = f_x d_x, no zz or xz (d_z = 0).
  EXPECT_NEAR(s.stressXxLayers[3], 1.5 / volume, 1e-15);
  EXPECT_NEAR(s.stressZzLayers[3], 0.0, 1e-15);
  EXPECT_NEAR(s.stressXzLayers[3], 0.0, 1e-15);
  // The momentum flux: sum m u_x u_z = 2, m u_z u_z = 2, m u_x u_x = 2 over the bin's volume.
  EXPECT_NEAR(s.stressXzLayers[4], 2.0 / volume, 1e-15);
  EXPECT_NEAR(s.stressZzLayers[4], 2.0 / volume, 1e-15);
  EXPECT_NEAR(s.stressXxLayers[4], 2.0 / volume, 1e-15);
  EXPECT_NEAR(s.stressYyLayers[4], 0.0, 1e-15);
  EXPECT_NEAR(s.stressZzLayers[0], 0.0, 1e-15);
  // Without contacts only the momentum flux remains; without the cell's area, none.
  booming::core::BedObserver bare(p, 1.0);
  bare.setCellArea(volume);
  bare.accumulate(p);
  const booming::core::BedSample b = bare.take();
  EXPECT_NEAR(b.stressZzLayers[1], 0.0, 1e-15);
  EXPECT_NEAR(b.stressZzLayers[4], 2.0 / volume, 1e-15);
  booming::core::BedObserver unknown(p, 1.0);
  unknown.accumulate(p, 1, &contacts);
  EXPECT_TRUE(std::isnan(unknown.take().stressZzLayers[1]));
}

TEST(H5md, SeriesRowsHeldInBlocksAreAllWrittenInOrder) {
  // The writer holds rows in memory and writes them 64 at a time, at flush() and when it closes: a run of 70
  // rows, a flush, 3 more rows and the close leave the 73 rows in order, each with its step and time.
  const auto dir = std::filesystem::temp_directory_path() / ("booming-held-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  booming::core::BedSample s;
  s.vzLayers.assign(3, 0.0);
  s.vxLayers.assign(3, 0.0);
  {
    booming::io::SeriesWriter writer(dir / "series.h5", 3, 1.0, false, 0);
    for (int k = 0; k < 73; ++k) {
      s.vzBed = k;
      s.vzLayers[1] = -k;
      writer.append(k, 0.5 * k, s);
      EXPECT_EQ(writer.rows(), static_cast<std::size_t>(k + 1));
      if (k == 69) writer.flush();
    }
  }
  const booming::io::SeriesColumn vz = booming::io::readSeries(dir / "series.h5", "vz_bed");
  const booming::io::SeriesColumn layers = booming::io::readSeries(dir / "series.h5", "vz_layers");
  ASSERT_EQ(vz.value.size(), 73u);
  ASSERT_EQ(layers.value.size(), 73u * 3u);
  for (std::size_t k = 0; k < 73; ++k) {
    EXPECT_EQ(vz.value[k], static_cast<double>(k));
    EXPECT_EQ(vz.time[k], 0.5 * static_cast<double>(k));
    EXPECT_EQ(layers.value[3 * k + 1], -static_cast<double>(k));
  }
  std::filesystem::remove_all(dir);
}
