// The clip's signal processing: the high-pass has the Butterworth response it states (measured on sines),
// keeps a tone's waveform (zero phase), and leaves no ringing at the ends; the K-weighting is BS.1770's at
// 48 kHz; the integrated loudness of known sines is the standard's (997 Hz at 0 dBFS: -3.01 LUFS) and its
// gates drop silence and the quiet parts as EBU Tech 3341 says; normalisation reaches its target, or stops at
// the peak ceiling.

#include <gtest/gtest.h>

#include <cmath>

#include "sound/dsp.hpp"

namespace booming::sound {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<float> sine(double hz, double amplitude, double seconds, double phase = 0.0) {
  std::vector<float> s(static_cast<std::size_t>(std::lround(seconds * kSampleRate)));
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i] = static_cast<float>(amplitude * std::sin(2.0 * kPi * hz * static_cast<double>(i) / kSampleRate + phase));
  }
  return s;
}

// The r.m.s. over the middle half (away from the filter's start).
double middleRms(const std::vector<float>& s) {
  double sum = 0.0;
  const std::size_t a = s.size() / 4, b = 3 * s.size() / 4;
  for (std::size_t i = a; i < b; ++i) sum += static_cast<double>(s[i]) * s[i];
  return std::sqrt(sum / static_cast<double>(b - a));
}

TEST(SoundDsp, HighPassHasTheButterworthResponse) {
  const double cutoff = 300.0;
  for (double f : {30.0, 100.0, 150.0, 300.0, 600.0, 940.0, 3000.0}) {
    std::vector<float> s = sine(f, 1.0, 1.0);
    filter(butterworthHighPass(cutoff), s);
    const double measured = middleRms(s) / std::sqrt(0.5);
    const double expected = highPassGain(cutoff, f);
    EXPECT_NEAR(20.0 * std::log10(measured), 20.0 * std::log10(expected), 0.05) << f << " Hz";
  }
  // The analog Butterworth's 1/sqrt(2) at the cutoff, 24 dB per octave below it.
  EXPECT_NEAR(highPassGain(cutoff, cutoff), 1.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(20.0 * std::log10(highPassGain(cutoff, cutoff / 4.0)), -48.0, 0.3);
  EXPECT_GT(highPassGain(cutoff, 3.0 * cutoff), 0.9999);
  EXPECT_THROW(butterworthHighPass(0.0), std::invalid_argument);
  EXPECT_THROW(butterworthHighPass(0.46 * kSampleRate), std::invalid_argument);
}

TEST(SoundDsp, ZeroPhaseHighPassKeepsTheToneAndRemovesTheDrift) {
  // A 940 Hz tone on a slow drift and an offset: the tone comes out sample for sample, the drift does not.
  std::vector<float> tone = sine(940.0, 0.1, 0.5);
  std::vector<float> s(tone.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / kSampleRate;
    s[i] = tone[i] + static_cast<float>(0.5 + 2.0 * t + 0.3 * std::sin(2.0 * kPi * 9.0 * t));
  }
  highPassZeroPhase(s, 940.0 / 3.0);
  // Odd reflection keeps the drift from ringing at the ends; within 5 ms of them a tone that does not end on
  // a zero crossing is pulled towards zero (the reflection's mean differs), which the clip's fades cover.
  const std::size_t edge = kSampleRate / 200;
  double worst = 0.0, ends = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double e = std::abs(static_cast<double>(s[i] - tone[i]));
    double& bound = i < edge || i + edge >= s.size() ? ends : worst;
    bound = std::max(bound, e);
  }
  EXPECT_LT(worst, 5e-4) << "within 0.5% of the tone's amplitude (no ringing, no phase shift)";
  EXPECT_LT(ends, 0.02);
}

TEST(SoundDsp, KWeightingIsTheStandardsAt48kHz) {
  // ITU-R BS.1770-4, tables 1 and 2.
  const std::vector<Biquad> k = kWeighting(48000);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_NEAR(k[0].b0, 1.53512485958697, 1e-10);
  EXPECT_NEAR(k[0].b1, -2.69169618940638, 1e-10);
  EXPECT_NEAR(k[0].b2, 1.19839281085285, 1e-10);
  EXPECT_NEAR(k[0].a1, -1.69065929318241, 1e-10);
  EXPECT_NEAR(k[0].a2, 0.73248077421585, 1e-10);
  EXPECT_NEAR(k[1].a1, -1.99004745483398, 1e-10);
  EXPECT_NEAR(k[1].a2, 0.99007225036621, 1e-10);
  EXPECT_EQ(k[1].b0, 1.0);
  EXPECT_EQ(k[1].b1, -2.0);
  EXPECT_EQ(k[1].b2, 1.0);
}

TEST(SoundDsp, LoudnessOfKnownSines) {
  // BS.1770: a 997 Hz sine at 0 dBFS in one channel reads -3.01 LKFS; at -20 dBFS, -23.01.
  EXPECT_NEAR(*integratedLoudness(sine(997.0, 1.0, 5.0)), -3.01, 0.02);
  EXPECT_NEAR(*integratedLoudness(sine(997.0, 0.1, 5.0)), -23.01, 0.02);
  EXPECT_NEAR(*integratedLoudness(sine(1000.0, 0.1, 5.0)), -23.0, 0.05);
  // The K-weighting's response (of the standard's 48 kHz filters): +0.69 dB at 997 Hz, +4.04 at 8 kHz, -3.93 at 50 Hz.
  const double at997 = *integratedLoudness(sine(997.0, 0.1, 5.0));
  EXPECT_NEAR(*integratedLoudness(sine(8000.0, 0.1, 5.0)) - at997, 4.04 - 0.69, 0.05);
  EXPECT_NEAR(*integratedLoudness(sine(50.0, 0.1, 5.0)) - at997, -3.93 - 0.69, 0.05);
  EXPECT_FALSE(integratedLoudness(std::vector<float>(48000, 0.0f)).has_value()) << "silence has no loudness";
  // Shorter than a block: one block of the whole clip.
  EXPECT_NEAR(*integratedLoudness(sine(997.0, 1.0, 0.2)), -3.01, 0.05);
}

TEST(SoundDsp, LoudnessGatesDropSilenceAndQuietParts) {
  // Silence is below the absolute gate: a tone with as much silence reads as the tone.
  // (The 3 blocks that straddle the end hold 75, 50 and 25% of the tone and pass the gates: 0.03 dB lower.)
  std::vector<float> s = sine(997.0, 0.1, 20.0);
  s.resize(s.size() * 2, 0.0f);
  EXPECT_NEAR(*integratedLoudness(s), -23.01 - 0.03, 0.01);
  // EBU Tech 3341 case 3 (in one channel): 10 s at -36, 60 s at -23, 10 s at -36 dBFS reads as the loud
  // part alone: the quiet parts are more than 10 LU below the ungated mean.
  std::vector<float> c;
  for (const auto& [dbfs, seconds] : {std::pair{-36.0, 10.0}, {-23.0, 60.0}, {-36.0, 10.0}}) {
    const std::vector<float> part = sine(1000.0, std::pow(10.0, dbfs / 20.0), seconds);
    c.insert(c.end(), part.begin(), part.end());
  }
  EXPECT_NEAR(*integratedLoudness(c), *integratedLoudness(sine(1000.0, std::pow(10.0, -23.0 / 20.0), 60.0)), 0.1);
  // Parts within 10 LU of each other all stay in: 20 s at -26 and 20 s at -20 dBFS read as their mean power.
  std::vector<float> d;
  for (const auto& [dbfs, seconds] : {std::pair{-26.0, 20.0}, {-20.0, 20.0}}) {
    const std::vector<float> part = sine(1000.0, std::pow(10.0, dbfs / 20.0), seconds);
    d.insert(d.end(), part.begin(), part.end());
  }
  const double quiet = *integratedLoudness(sine(1000.0, std::pow(10.0, -26.0 / 20.0), 20.0));
  const double loud = *integratedLoudness(sine(1000.0, std::pow(10.0, -20.0 / 20.0), 20.0));
  const double mean = 10.0 * std::log10(0.5 * (std::pow(10.0, quiet / 10.0) + std::pow(10.0, loud / 10.0)));
  EXPECT_NEAR(*integratedLoudness(d), mean, 0.1);
}

TEST(SoundDsp, NormalisationReachesItsTargetOrStopsAtTheCeiling) {
  std::vector<float> s = sine(997.0, 0.9, 2.0);
  const LoudnessNormalisation n = normaliseLoudness(s, -23.0);
  ASSERT_TRUE(n.after.has_value());
  EXPECT_NEAR(*n.after, -23.0, 0.01);
  EXPECT_FALSE(n.peakLimited);
  EXPECT_NEAR(*n.atCeiling, -3.01 + 20.0 * std::log10(kPeakCeiling), 0.02);
  EXPECT_NEAR(n.gainDb, -23.0 - (-3.01 + 20.0 * std::log10(0.9)), 0.02);
  // A record's own units do not matter: a ringing bed's 1e-4 reaches the target too (not gated as silence).
  std::vector<float> faint = sine(940.0, 1e-4, 2.0);
  EXPECT_NEAR(*normaliseLoudness(faint, -23.0).after, -23.0, 0.01);
  // A click train is loud in peak, not in loudness: the ceiling holds it at -1 dBFS.
  std::vector<float> clicks(96000, 0.0f);
  for (std::size_t i = 0; i < clicks.size(); i += 4800) clicks[i] = 0.5f;
  const LoudnessNormalisation c = normaliseLoudness(clicks, -10.0);
  EXPECT_TRUE(c.peakLimited);
  EXPECT_NEAR(c.peak, kPeakCeiling, 1e-6);
  EXPECT_LT(*c.after, -10.0);
  std::vector<float> silence(4800, 0.0f);
  EXPECT_FALSE(normaliseLoudness(silence).after.has_value());
}

TEST(SoundDsp, FadesStartAndEndInSilence) {
  std::vector<float> s(48000, 1.0f);
  fade(s, 0.02, 0.1);
  EXPECT_EQ(s.front(), 0.0f);
  EXPECT_LT(s.back(), 1e-3f);
  EXPECT_EQ(s[24000], 1.0f);
  EXPECT_NEAR(s[480], 0.5f, 0.01f) << "half way through the 20 ms fade in";
}

}  // namespace
}  // namespace booming::sound
