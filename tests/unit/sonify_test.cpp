// Sonification: the written audio's spectral peak sits at f* sqrt(g/d) within 1% for several diameters;
// durations are exact; nothing clips; an audified record like the teaching demo's (a resting bed's creep,
// then a ringing bed) is its tone: most of its power near the mode and almost none below 100 Hz, at its
// loudness target, following the record's course without looping it; a WAV file holds exactly the samples
// written.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "analysis/spectrum.hpp"
#include "sound/sonify.hpp"

namespace booming::sound {
namespace {

constexpr double kPi = 3.14159265358979;

double peakHz(const std::vector<float>& s) {
  const std::vector<double> x(s.begin(), s.end());
  return analysis::refinedPeakFrequency(x, 1.0 / kSampleRate, 20.0, 20000.0);
}

// The shares of power near `tone` (within a factor 1.4) and below 100 Hz, as `booming sonify` states them.
std::pair<double, double> shares(const std::vector<float>& s, double tone) {
  const std::vector<double> x(s.begin(), s.end());
  const analysis::Spectrum p = analysis::welch(x, 1.0 / kSampleRate, 16384, analysis::Detrend::None);
  return {analysis::powerShare(p, tone / 1.4, tone * 1.4), analysis::powerShare(p, 0.0, 100.0)};
}

TEST(Sonify, AudifiedToneSoundsAtTheScaledFrequency) {
  const double f = 5.0;         // cycles per sqrt(d/g)
  const double interval = 0.0025;  // sqrt(d/g)
  std::vector<double> record(10000);
  for (std::size_t i = 0; i < record.size(); ++i) {
    record[i] = 0.01 * std::sin(2.0 * kPi * f * interval * static_cast<double>(i)) + 1e-4 * i;
  }
  for (double d : {50e-6, 200e-6, 1e-3}) {
    const PhysicalScale scale{d, 9.81};
    AudifyOptions options;
    options.tone = scale.hertz(f);
    const AudifyResult r = audify(record, interval, scale, 1.5, options);
    ASSERT_EQ(r.samples.size(), 72000u) << d;  // exactly 1.5 s at 48 kHz
    float largest = 0.0f;
    for (float v : r.samples) largest = std::max(largest, std::abs(v));
    EXPECT_LE(largest, kPeakCeiling + 1e-6f) << "no clipping";
    const double expected = f * std::sqrt(9.81 / d);
    EXPECT_NEAR(peakHz(r.samples), expected, 0.01 * expected) << "d = " << d;
    EXPECT_NEAR(r.recordSeconds, 10000 * interval * std::sqrt(d / 9.81), 1e-9);
    EXPECT_NEAR(*r.loudness.after, kTargetLoudness, 0.05) << "d = " << d;
    EXPECT_NEAR(r.highPassHz, expected / 3.0, 1e-9);
  }
}

// A record like the teaching demo's vz_bed where its bed rings after coming to rest (20 sqrt(d/g), sampled
// every 0.0025): the settling bed's creep (a mean vertical velocity of -1e-3 sqrt(gd) decaying over 3 sqrt(d/g),
// with a slow swing of 0.2 cycles per sqrt(d/g)), the ring at f* = 5.78 (3e-4, dying away over 5 sqrt(d/g)),
// and a little noise. Detrended and looped as before, most of its power sat below 100 Hz.
std::vector<double> restingBed(double interval, double f) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 1e-5);
  std::vector<double> v(static_cast<std::size_t>(20.0 / interval));
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double t = static_cast<double>(i) * interval;
    v[i] = -1e-3 * std::exp(-t / 3.0) + 2e-4 * std::exp(-t / 5.0) * std::sin(2.0 * kPi * 0.2 * t) +
           3e-4 * std::exp(-t / 5.0) * std::sin(2.0 * kPi * f * t) + noise(random);
  }
  return v;
}

TEST(Sonify, AudifiedRecordOfARestingBedIsItsTone) {
  const double f = 5.78, interval = 0.0025;
  const std::vector<double> record = restingBed(interval, f);
  for (double d : {100e-6, 200e-6, 500e-6}) {
    const PhysicalScale scale{d, 9.81};
    AudifyOptions options;
    options.tone = scale.hertz(f);
    const AudifyResult r = audify(record, interval, scale, 3.0, options);
    ASSERT_EQ(r.samples.size(), 144000u);
    EXPECT_GT(r.stretch, 3.0 / r.recordSeconds - 1e-9) << "stretched, not looped";
    const auto [near, below] = shares(r.samples, options.tone);
    EXPECT_GE(near, 0.8) << "d = " << d << ": the tone dominates";
    EXPECT_LT(below, 0.01) << "d = " << d << ": no drift or seam below 100 Hz";
    EXPECT_NEAR(peakHz(r.samples), options.tone, 0.01 * options.tone);
    EXPECT_NEAR(*r.loudness.after, kTargetLoudness, 0.05);
    EXPECT_EQ(r.samples.front(), 0.0f) << "faded in";
    EXPECT_LT(std::abs(r.samples.back()), 1e-3f) << "faded out";
  }
}

TEST(Sonify, StretchedRecordFollowsItsCourse) {
  // Silence for the first half of the record, a tone in the second: the clip is silent, then sounds.
  const double interval = 0.0025;
  std::vector<double> record(8000);
  for (std::size_t i = 4000; i < record.size(); ++i) {
    record[i] = std::sin(2.0 * kPi * 5.0 * interval * static_cast<double>(i));
  }
  const PhysicalScale scale{200e-6, 9.81};
  AudifyOptions options;
  options.tone = scale.hertz(5.0);
  const AudifyResult r = audify(record, interval, scale, 2.0, options);
  const std::size_t n = r.samples.size();
  double early = 0.0, late = 0.0;
  for (std::size_t i = 0; i < n / 3; ++i) early = std::max(early, static_cast<double>(std::abs(r.samples[i])));
  for (std::size_t i = 2 * n / 3; i < n - n / 10; ++i) late = std::max(late, static_cast<double>(std::abs(r.samples[i])));
  EXPECT_LT(early, 0.01 * late);
  EXPECT_GT(late, 0.1);
  EXPECT_THROW(audify(record, interval, scale, 2.0, AudifyOptions{}), SoundError) << "no tone given";
}

TEST(Sonify, SynthesisedToneHasItsFrequencyAndLength) {
  const std::vector<float> s = synthesise({{440.0, 1.0}}, 2.0);
  EXPECT_EQ(s.size(), 96000u);
  EXPECT_NEAR(peakHz(s), 440.0, 4.4);
  EXPECT_LT(std::abs(s.front()), 1e-3f) << "attack from silence";
}

TEST(Sonify, SoundtrackInSyncHasTheVideosLengthAndThePhysicalPitch) {
  // A record sampled every 0.0025 sqrt(d/g): silence for 5 units, then a tone at f* = 5 for 5 units.
  std::vector<double> t, v;
  for (int i = 0; i < 4000; ++i) {
    t.push_back(40.0 + 0.0025 * i);
    v.push_back(t.back() < 45.0 ? 0.0 : std::sin(2.0 * kPi * 5.0 * (t.back() - 45.0)));
  }
  std::vector<double> frames;
  for (int k = 0; k < 400; ++k) frames.push_back(40.0 + 0.025 * k);  // 400 frames, 0.025 apart
  const PhysicalScale scale{200e-6, 9.81};
  const std::vector<float> track = granularTrack(v, t, frames, 30, scale, 0.8, 5.0);
  ASSERT_EQ(track.size(), 400u * 1600u) << "exactly frames / fps seconds";
  // Silent while the picture shows the silent part; the tone while it shows the tone, at its physical pitch.
  const std::vector<float> first(track.begin(), track.begin() + 150 * 1600);
  const std::vector<float> second(track.begin() + 250 * 1600, track.end());
  float loudFirst = 0, loudSecond = 0;
  for (float x : first) loudFirst = std::max(loudFirst, std::abs(x));
  for (float x : second) loudSecond = std::max(loudSecond, std::abs(x));
  EXPECT_LT(loudFirst, 1e-6f);
  EXPECT_GT(loudSecond, 0.5f);
  const double expected = 5.0 * std::sqrt(9.81 / 200e-6);
  EXPECT_NEAR(peakHz(second), expected, 0.01 * expected);
}

TEST(Sonify, APartialsWidthSpreadsItsPeak) {
  const std::vector<float> pure = synthesise({{500.0, 1.0, 0.0}}, 4.0);
  const std::vector<float> wide = synthesise({{500.0, 1.0, 20.0}}, 4.0);
  EXPECT_NEAR(peakHz(wide), 500.0, 20.0);
  // The power-weighted spread of frequency within +-60 Hz of the tone.
  auto width = [](const std::vector<float>& s) {
    const std::vector<double> x(s.begin(), s.end());
    const analysis::Spectrum sp = analysis::welch(x, 1.0 / kSampleRate, 65536);
    double w = 0.0, m = 0.0, m2 = 0.0;
    for (std::size_t i = 0; i < sp.power.size(); ++i) {
      if (std::abs(sp.frequency[i] - 500.0) > 60.0) continue;
      w += sp.power[i];
      m += sp.power[i] * sp.frequency[i];
      m2 += sp.power[i] * sp.frequency[i] * sp.frequency[i];
    }
    m /= w;
    return std::sqrt(std::max(0.0, m2 / w - m * m));
  };
  EXPECT_GT(width(wide), 0.3 * 20.0);
  EXPECT_LT(width(wide), 1.5 * 20.0);
  EXPECT_GT(width(wide), 3.0 * width(pure));
}

TEST(Sonify, WavFileHoldsTheSamples) {
  const auto path = std::filesystem::temp_directory_path() / ("booming-sound-" + std::to_string(::getpid()) + ".wav");
  const std::vector<float> s = synthesise({{300.0, 1.0}}, 0.5);
  writeAudio(path, s);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = bytes.find("data");
  ASSERT_NE(at, std::string::npos);
  std::uint32_t size = 0;
  std::memcpy(&size, bytes.data() + at + 4, 4);
  ASSERT_EQ(size, 4 * s.size());
  std::vector<float> back(s.size());
  std::memcpy(back.data(), bytes.data() + at + 8, size);
  EXPECT_EQ(back, s);
  std::filesystem::remove(path);
  EXPECT_THROW(writeAudio(path.string() + ".mp3", s), SoundError);
}

}  // namespace
}  // namespace booming::sound
