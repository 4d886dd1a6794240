#include "sound/sonify.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

#include <algorithm>
#include <cmath>

#include "av_error.hpp"
#include "sound/dsp.hpp"

namespace booming::sound {

namespace {

void check(int code, const std::string& what) {
  if (code < 0) throw SoundError(av::failure(code, what));
}

void normalise(std::vector<float>& s, float peak = 0.9f) {
  float largest = 0.0f;
  for (float v : s) largest = std::max(largest, std::abs(v));
  if (largest > 0.0f) {
    for (float& v : s) v *= peak / largest;
  }
}

// Resamples mono float samples from `from` Hz to 48 kHz (libswresample), exactly `count` samples out.
std::vector<float> resample(const std::vector<float>& source, int from, std::size_t count) {
  SwrContext* swr = nullptr;
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  check(swr_alloc_set_opts2(&swr, &mono, AV_SAMPLE_FMT_FLT, kSampleRate, &mono, AV_SAMPLE_FMT_FLT, from, 0, nullptr),
        "configuring the resampler");
  struct Free {
    SwrContext** s;
    ~Free() { swr_free(s); }
  } freeSwr{&swr};
  check(swr_init(swr), "starting the resampler");
  std::vector<float> out(count + 4096);
  const std::uint8_t* in[1] = {reinterpret_cast<const std::uint8_t*>(source.data())};
  std::uint8_t* dst[1] = {reinterpret_cast<std::uint8_t*>(out.data())};
  int got = swr_convert(swr, dst, static_cast<int>(out.size()), in, static_cast<int>(source.size()));
  check(got, "resampling");
  std::size_t have = static_cast<std::size_t>(got);
  dst[0] = reinterpret_cast<std::uint8_t*>(out.data() + have);
  const int tail = swr_convert(swr, dst, static_cast<int>(out.size() - have), nullptr, 0);
  check(tail, "flushing the resampler");
  have += static_cast<std::size_t>(tail);
  // The last few samples may lack (the rate is rounded to whole Hz): zeros.
  if (have + 16 < count) throw SoundError("audify: the resampler returned fewer samples than the record holds");
  out.resize(count);
  return out;
}

// A fixed pseudo-random number in [-1, 1) for each index (splitmix64), the same on every platform.
double unitNoise(std::uint64_t index) {
  std::uint64_t z = index + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return 2.0 * static_cast<double>(z >> 11) * 0x1.0p-53 - 1.0;
}

// Overlap-add of Hann grains of `grain` output samples every grain / 2 (which sum to one), `total` samples
// long. Output sample i of a grain read from position p is sampleAt(p + i step) (positions in the source's
// time unit). The first grain reads from targetAt(0); each later one from within +-maxShift of
// targetAt(start), candidates every `searchStep`, at the offset whose first half-grain best matches the
// natural continuation of the previous grain (WSOLA), so the waveform goes on without a phase jump. Each
// grain's mean is removed.
template <typename SampleAt, typename TargetAt>
std::vector<float> overlapAdd(const SampleAt& sampleAt, const TargetAt& targetAt, std::size_t total, std::size_t grain,
                              double step, double searchStep, double maxShift) {
  const std::size_t hop = grain / 2;
  std::vector<float> out(total + grain, 0.0f);
  std::vector<float> window(grain);
  for (std::size_t i = 0; i < grain; ++i) {
    window[i] = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(grain)));
  }
  const double hopUnits = static_cast<double>(hop) * step;
  const auto candidates = static_cast<int>(std::ceil(maxShift / searchStep));
  double read = 0.0;
  std::vector<double> g(grain);
  for (std::size_t start = 0; start < total; start += hop) {
    const double target = targetAt(start);
    if (start == 0) {
      read = target;
    } else {
      const double natural = read + hopUnits;
      double best = -1e300;
      double chosen = target;
      for (int j = -candidates; j <= candidates; ++j) {
        const double c = target + j * searchStep;
        double score = 0.0;
        for (std::size_t i = 0; i < hop; i += 2) {
          score += sampleAt(c + static_cast<double>(i) * step) * sampleAt(natural + static_cast<double>(i) * step);
        }
        if (score > best) {
          best = score;
          chosen = c;
        }
      }
      read = chosen;
    }
    double mean = 0.0;
    for (std::size_t i = 0; i < grain; ++i) {
      g[i] = sampleAt(read + static_cast<double>(i) * step);
      mean += g[i];
    }
    mean /= static_cast<double>(grain);
    for (std::size_t i = 0; i < grain; ++i) out[start + i] += static_cast<float>(g[i] - mean) * window[i];
  }
  out.resize(total);
  return out;
}

}  // namespace

double PhysicalScale::tau() const { return std::sqrt(diameter / gravity); }

AudifyResult audify(const std::vector<double>& values, double interval, const PhysicalScale& scale, double duration,
                    const AudifyOptions& options) {
  if (values.size() < 64) throw SoundError("the record is too short to play: 64 samples at least");
  if (!(interval > 0.0) || !(scale.diameter > 0.0) || !(scale.gravity > 0.0)) {
    throw SoundError("audify: the sample interval, the diameter and g must be positive");
  }
  if (!(options.tone > 0.0) || !(options.highPass > 0.0 && options.highPass < 1.0)) {
    throw SoundError("audify: the tone must be positive and the high-pass a fraction of it");
  }
  AudifyResult r;
  const double sourceRate = 1.0 / (interval * scale.tau());
  if (sourceRate < 1000.0 || sourceRate > 2.0e6) {
    throw SoundError("audify: the record's sample rate at this diameter is " + std::to_string(sourceRate) +
                     " Hz; it must be between 1 kHz and 2 MHz (choose another --diameter or sample interval)");
  }
  r.sourceRate = static_cast<int>(std::lround(sourceRate));
  r.recordSeconds = static_cast<double>(values.size()) / sourceRate;
  // The linear trend out (a stopping flow is not a sound), at 48 kHz, then the high-pass.
  const std::size_t n = values.size();
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    st += t;
    sx += values[i];
    stt += t * t;
    stx += t * values[i];
  }
  const double dn = static_cast<double>(n);
  const double slope = (dn * stx - st * sx) / (dn * stt - st * st);
  const double offset = (sx - slope * st) / dn;
  std::vector<float> one(n);
  for (std::size_t i = 0; i < n; ++i) one[i] = static_cast<float>(values[i] - offset - slope * static_cast<double>(i));
  std::vector<float> record = resample(one, r.sourceRate, static_cast<std::size_t>(std::floor(r.recordSeconds * kSampleRate)));
  r.highPassHz = options.highPass * options.tone;
  highPassZeroPhase(record, r.highPassHz);

  const double want = duration > 0.0 ? duration : r.recordSeconds;
  const auto total = static_cast<std::size_t>(std::lround(want * kSampleRate));
  std::vector<float> out;
  if (total <= record.size()) {
    out.assign(record.begin(), record.begin() + static_cast<std::ptrdiff_t>(total));
  } else {
    // Stretched: the read position moves evenly from the record's start to its last grain over the clip,
    // never closer than the search range to either end.
    const auto grain = static_cast<std::size_t>(std::lround(4.0 / options.tone * kSampleRate)) & ~std::size_t{1};
    const double maxShift = 0.6 / options.tone * kSampleRate;  // samples
    const double first = std::ceil(maxShift);
    const double last = static_cast<double>(record.size()) - static_cast<double>(grain) - std::ceil(maxShift) - 1.0;
    if (!(last > first)) {
      throw SoundError("audify: the record holds " + std::to_string(r.recordSeconds * options.tone) +
                       " periods of its tone: too few to stretch by grains of 4 periods (5.2 at least)");
    }
    const auto sampleAt = [&](double p) {
      const double u = std::clamp(p, 0.0, static_cast<double>(record.size() - 1));
      const auto k = std::min(static_cast<std::size_t>(u), record.size() - 2);
      const double a = u - static_cast<double>(k);
      return (1.0 - a) * record[k] + a * record[k + 1];
    };
    // About that sweep each grain's read position is offset by up to two grains (fixed pseudo-random offsets):
    // a slow sweep alone reads nearly the same samples every hop, so the record's noise would repeat at the grain
    // rate (a comb at half the tone and its multiples); WSOLA still keeps the tone's phase across the joins.
    const double jitter = std::min(2.0 * static_cast<double>(grain), 0.25 * (last - first));
    const auto targetAt = [&](std::size_t start) {
      const double sweep = first + (last - first) * static_cast<double>(start) / static_cast<double>(total);
      return std::clamp(sweep + jitter * unitNoise(start), first, last);
    };
    out = overlapAdd(sampleAt, targetAt, total, grain, 1.0, 1.0, maxShift);
    r.stretch = want / r.recordSeconds;
    r.grainSeconds = static_cast<double>(grain) / kSampleRate;
  }
  fade(out, options.fadeIn, options.fadeOut);
  r.loudness = normaliseLoudness(out, options.loudness);
  r.samples = std::move(out);
  return r;
}

std::vector<float> synthesise(const std::vector<Partial>& partials, double duration) {
  if (!(duration > 0.0) || partials.empty()) throw SoundError("synthesise: a positive duration and a partial are needed");
  const auto n = static_cast<std::size_t>(std::lround(duration * kSampleRate));
  std::vector<float> s(n, 0.0f);
  const double attack = std::min(0.03, 0.25 * duration);
  const double release = 0.3 * duration;
  struct Tone {
    double frequency, amplitude, phase;
  };
  std::vector<Tone> tones;
  for (const auto& p : partials) {
    if (p.width <= 0.0) {
      tones.push_back({p.frequency, p.amplitude, 0.0});
      continue;
    }
    for (int j = -3; j <= 3; ++j) {
      const double offset = p.width * j / 3.0;
      tones.push_back({p.frequency + offset, p.amplitude * std::exp(-0.5 * (j / 1.5) * (j / 1.5)), 2.399963 * j * j});
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kSampleRate;
    double v = 0.0;
    for (const auto& tone : tones) v += tone.amplitude * std::sin(2.0 * kPi * tone.frequency * t + tone.phase);
    double envelope = std::min(1.0, t / attack);
    if (t > duration - release) envelope *= std::exp(-5.0 * (t - (duration - release)) / release);
    s[i] = static_cast<float>(v * envelope);
  }
  normalise(s);
  return s;
}

std::vector<float> granularTrack(const std::vector<double>& values, const std::vector<double>& valueTimes,
                                 const std::vector<double>& frameTimes, int fps, const PhysicalScale& scale,
                                 double windowUnits, double modeFrequency) {
  if (values.size() != valueTimes.size() || values.size() < 16 || frameTimes.empty() || fps < 1) {
    throw SoundError("granularTrack: a record of 16 samples or more and at least one frame are needed");
  }
  const double interval = (valueTimes.back() - valueTimes.front()) / static_cast<double>(values.size() - 1);
  // One grain: the window at the physical scale, in 48 kHz samples (at least 64).
  const double grainSeconds = windowUnits * scale.tau();
  const auto grain = std::max<std::size_t>(64, static_cast<std::size_t>(std::lround(grainSeconds * kSampleRate)));
  const std::size_t hop = grain / 2;
  const std::size_t perFrame = static_cast<std::size_t>(kSampleRate / fps);
  const std::size_t total = perFrame * frameTimes.size();
  const double step = 1.0 / kSampleRate / scale.tau();  // simulated time per output sample
  const double maxShift = modeFrequency > 0.0 ? 0.6 / modeFrequency : 0.5 * windowUnits;
  const auto sampleAt = [&](double t) {
    const double u = std::clamp((t - valueTimes.front()) / interval, 0.0, static_cast<double>(values.size() - 1));
    const auto k = std::min(static_cast<std::size_t>(u), values.size() - 2);
    const double a = u - static_cast<double>(k);
    return (1.0 - a) * values[k] + a * values[k + 1];
  };
  // Each grain near where the picture is.
  const auto targetAt = [&](std::size_t start) {
    return frameTimes[std::min(frameTimes.size() - 1, (start + hop) / perFrame)] - 0.5 * windowUnits;
  };
  std::vector<float> out = overlapAdd(sampleAt, targetAt, total, grain, step, interval, maxShift);
  normalise(out);
  return out;
}

void writeAudio(const std::filesystem::path& path, const std::vector<float>& samples) {
  const std::string extension = path.extension().string();
  const bool flac = extension == ".flac";
  if (!flac && extension != ".wav") throw SoundError(path.string() + ": the audio file must end in .wav or .flac");
  const std::filesystem::path temporary = path.string() + ".tmp";
  AVFormatContext* format = nullptr;
  check(avformat_alloc_output_context2(&format, nullptr, flac ? "flac" : "wav", temporary.c_str()), "creating the muxer");
  struct Closer {
    AVFormatContext* f;
    AVCodecContext* c = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    ~Closer() {
      av_packet_free(&packet);
      av_frame_free(&frame);
      avcodec_free_context(&c);
      if (f && f->pb) avio_closep(&f->pb);
      avformat_free_context(f);
    }
  } closer{format};
  const AVCodec* codec = avcodec_find_encoder(flac ? AV_CODEC_ID_FLAC : AV_CODEC_ID_PCM_F32LE);
  if (!codec) throw SoundError("libav: no encoder for " + extension);
  AVStream* stream = avformat_new_stream(format, nullptr);
  closer.c = avcodec_alloc_context3(codec);
  AVCodecContext* c = closer.c;
  c->sample_rate = kSampleRate;
  c->sample_fmt = flac ? AV_SAMPLE_FMT_S32 : AV_SAMPLE_FMT_FLT;
  if (flac) c->bits_per_raw_sample = 24;
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  check(av_channel_layout_copy(&c->ch_layout, &mono), "setting the channel layout");
  c->time_base = AVRational{1, kSampleRate};
  check(avcodec_open2(c, codec, nullptr), "opening the audio encoder");
  check(avcodec_parameters_from_context(stream->codecpar, c), "copying the audio parameters");
  stream->time_base = c->time_base;
  check(avio_open(&format->pb, temporary.c_str(), AVIO_FLAG_WRITE), "opening " + temporary.string());
  check(avformat_write_header(format, nullptr), "writing the audio header");
  closer.frame = av_frame_alloc();
  closer.packet = av_packet_alloc();
  const int frameSize = c->frame_size > 0 ? c->frame_size : 1024;
  auto drain = [&] {
    while (avcodec_receive_packet(c, closer.packet) >= 0) {
      av_packet_rescale_ts(closer.packet, c->time_base, stream->time_base);
      closer.packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, closer.packet), "writing audio");
    }
  };
  for (std::size_t start = 0; start < samples.size(); start += static_cast<std::size_t>(frameSize)) {
    const int count = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(frameSize), samples.size() - start));
    AVFrame* f = closer.frame;
    av_frame_unref(f);
    f->nb_samples = count;
    f->format = c->sample_fmt;
    f->sample_rate = kSampleRate;
    check(av_channel_layout_copy(&f->ch_layout, &c->ch_layout), "setting the frame layout");
    check(av_frame_get_buffer(f, 0), "allocating an audio frame");
    if (flac) {
      auto* d = reinterpret_cast<std::int32_t*>(f->data[0]);
      for (int i = 0; i < count; ++i) {
        const double v = std::clamp(static_cast<double>(samples[start + static_cast<std::size_t>(i)]), -1.0, 1.0);
        d[i] = static_cast<std::int32_t>(std::lround(v * 8388607.0)) * 256;  // 24 significant bits
      }
    } else {
      std::copy_n(samples.data() + start, count, reinterpret_cast<float*>(f->data[0]));
    }
    f->pts = static_cast<std::int64_t>(start);
    check(avcodec_send_frame(c, f), "encoding audio");
    drain();
  }
  check(avcodec_send_frame(c, nullptr), "flushing the audio encoder");
  drain();
  check(av_write_trailer(format), "finishing " + temporary.string());
  check(avio_closep(&format->pb), "closing " + temporary.string());
  std::filesystem::rename(temporary, path);
}

}  // namespace booming::sound
