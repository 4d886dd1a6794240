#include "video_encoder.hpp"

#include "av_check.hpp"
#include "av_error.hpp"

#include <cerrno>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace booming::render {

void checkAv(int code, const std::string& what) {
  if (code < 0) throw EncodeError(av::failure(code, what), av::systemError(code));
}

struct VideoEncoder::State {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scaler = nullptr;
  bool headerWritten = false;
  // The soundtrack.
  AVCodecContext* audioCodec = nullptr;
  AVStream* audioStream = nullptr;
  AVFrame* audioFrame = nullptr;
  const std::vector<float>* audio = nullptr;
  bool lateAudio = false;
  std::size_t audioDone = 0;
  std::int64_t encoded = 0;  // video frames sent to the encoder
  std::string file;          // the file being written, for messages

  ~State() {
    av_frame_free(&audioFrame);
    avcodec_free_context(&audioCodec);
    sws_freeContext(scaler);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  void drainCodec(AVCodecContext* c, AVStream* s, bool flush) {
    if (flush) checkAv(avcodec_send_frame(c, nullptr), "flushing the encoder");
    while (true) {
      const int r = avcodec_receive_packet(c, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      checkAv(r, "encoding");
      av_packet_rescale_ts(packet, c->time_base, s->time_base);
      packet->stream_index = s->index;
      checkAv(av_interleaved_write_frame(format, packet), "writing a packet to " + file);
    }
  }

  void encodeFrame(const std::uint8_t* rgba) {
    checkAv(av_frame_make_writable(frame), "making a frame writable");
    const std::uint8_t* source[1] = {rgba};
    const int stride[1] = {4 * codec->width};
    sws_scale(scaler, source, stride, 0, codec->height, frame->data, frame->linesize);
    frame->pts = encoded++;
    checkAv(avcodec_send_frame(codec, frame), "sending a frame to the encoder");
    drainCodec(codec, stream, false);
    encodeAudio(static_cast<std::size_t>(encoded * 48000 / codec->time_base.den), false);
  }

  // Encodes the soundtrack up to sample `until` (whole AAC frames; the rest, zero-padded, at the end).
  void encodeAudio(std::size_t until, bool last) {
    if (!audio) return;
    const std::size_t size = static_cast<std::size_t>(audioCodec->frame_size);
    until = std::min(until, audio->size());
    const bool smallLast = audioCodec->codec->capabilities & AV_CODEC_CAP_SMALL_LAST_FRAME;
    while (audioDone + size <= until || (last && audioDone < audio->size())) {
      checkAv(av_frame_make_writable(audioFrame), "making an audio frame writable");
      const std::size_t count = std::min(size, audio->size() - audioDone);
      // The last frame is cut to the track's end where the encoder allows it (the streams end together).
      audioFrame->nb_samples = static_cast<int>(smallLast ? count : size);
      auto* out = reinterpret_cast<float*>(audioFrame->data[0]);
      for (std::size_t i = 0; i < static_cast<std::size_t>(audioFrame->nb_samples); ++i) {
        out[i] = i < count ? (*audio)[audioDone + i] : 0.0f;
      }
      audioFrame->pts = static_cast<std::int64_t>(audioDone);
      checkAv(avcodec_send_frame(audioCodec, audioFrame), "encoding audio");
      drainCodec(audioCodec, audioStream, false);
      audioDone += count;
    }
  }
};

// The encoding thread: frames queue up (at most two waiting), are converted and encoded in order; the first
// error stops it and is rethrown to the caller.
struct VideoEncoder::Worker {
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<std::uint8_t>> queue;
  std::vector<std::vector<std::uint8_t>> spare;
  std::size_t frameBytes = 0;
  bool stopping = false;
  std::exception_ptr error;
  std::thread thread;

  void run(State& st) {
    std::unique_lock lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return stopping || !queue.empty(); });
      if (queue.empty()) return;
      std::vector<std::uint8_t> rgba = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      try {
        if (!error) st.encodeFrame(rgba.data());
      } catch (...) {
        lock.lock();
        error = std::current_exception();
        lock.unlock();
      }
      lock.lock();
      spare.push_back(std::move(rgba));
      changed.notify_all();
    }
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path, const VideoSettings& s)
    : m_state(std::make_unique<State>()), m_path(path), m_temporary(path.string() + ".tmp.mp4") {
  m_state->file = m_temporary.string();
  if (s.width < 16 || s.height < 16 || s.width % 2 || s.height % 2) {
    throw EncodeError("the video size must be even and at least 16x16, not " + std::to_string(s.width) + "x" +
                      std::to_string(s.height));
  }
  if (s.fps < 1 || s.fps > 240) throw EncodeError("the frame rate must be between 1 and 240 frames per second");
  av_log_set_level(AV_LOG_ERROR);  // x264's statistics and libav's notes are not for our users
  State& st = *m_state;
  checkAv(avformat_alloc_output_context2(&st.format, nullptr, "mp4", m_temporary.c_str()), "creating the MP4 muxer");
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw EncodeError("libav: the libx264 encoder is missing (Debian's libavcodec59 has it: run scripts/setup)");
  st.stream = avformat_new_stream(st.format, nullptr);
  st.codec = avcodec_alloc_context3(codec);
  if (!st.stream || !st.codec) throw EncodeError("libav: allocating the video stream failed");
  st.codec->width = s.width;
  st.codec->height = s.height;
  st.codec->time_base = AVRational{1, s.fps};
  st.codec->framerate = AVRational{s.fps, 1};
  st.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  st.codec->gop_size = 2 * s.fps;
  st.codec->max_b_frames = 2;
  st.codec->thread_count = 2;
  if (st.format->oformat->flags & AVFMT_GLOBALHEADER) st.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(st.codec->priv_data, "preset", s.preset.c_str(), 0);
  av_opt_set(st.codec->priv_data, "crf", std::to_string(s.crf).c_str(), 0);
  checkAv(avcodec_open2(st.codec, codec, nullptr), "opening the H.264 encoder");
  checkAv(avcodec_parameters_from_context(st.stream->codecpar, st.codec), "copying the stream parameters");
  st.stream->time_base = st.codec->time_base;
  st.stream->avg_frame_rate = st.codec->framerate;
  if ((s.audio && !s.audio->empty()) || s.lateAudio) {
    const AVCodec* aac = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (!aac) throw EncodeError("libav: the AAC encoder is missing (run scripts/setup)");
    st.audio = s.lateAudio ? nullptr : s.audio;
    st.lateAudio = s.lateAudio;
    st.audioStream = avformat_new_stream(st.format, nullptr);
    st.audioCodec = avcodec_alloc_context3(aac);
    st.audioCodec->sample_rate = 48000;
    st.audioCodec->sample_fmt = AV_SAMPLE_FMT_FLTP;
    st.audioCodec->bit_rate = 128000;
    AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
    checkAv(av_channel_layout_copy(&st.audioCodec->ch_layout, &mono), "setting the audio layout");
    st.audioCodec->time_base = AVRational{1, 48000};
    if (st.format->oformat->flags & AVFMT_GLOBALHEADER) st.audioCodec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    checkAv(avcodec_open2(st.audioCodec, aac, nullptr), "opening the AAC encoder");
    checkAv(avcodec_parameters_from_context(st.audioStream->codecpar, st.audioCodec), "copying the audio parameters");
    st.audioStream->time_base = st.audioCodec->time_base;
    st.audioFrame = av_frame_alloc();
    st.audioFrame->nb_samples = st.audioCodec->frame_size;
    st.audioFrame->format = AV_SAMPLE_FMT_FLTP;
    st.audioFrame->sample_rate = 48000;
    checkAv(av_channel_layout_copy(&st.audioFrame->ch_layout, &mono), "setting the audio frame layout");
    checkAv(av_frame_get_buffer(st.audioFrame, 0), "allocating an audio frame");
  }
  checkAv(avio_open(&st.format->pb, m_temporary.c_str(), AVIO_FLAG_WRITE), "opening " + m_temporary.string());
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  if (s.lateAudio) st.format->max_interleave_delta = 0;  // wait for the audio however late it comes
  const int header = avformat_write_header(st.format, &options);
  av_dict_free(&options);
  checkAv(header, "writing the MP4 header");
  st.headerWritten = true;
  st.frame = av_frame_alloc();
  st.packet = av_packet_alloc();
  st.frame->format = st.codec->pix_fmt;
  st.frame->width = s.width;
  st.frame->height = s.height;
  checkAv(av_frame_get_buffer(st.frame, 0), "allocating a frame");
  st.scaler = sws_getContext(s.width, s.height, AV_PIX_FMT_RGBA, s.width, s.height, AV_PIX_FMT_YUV420P,
                             SWS_BICUBIC, nullptr, nullptr, nullptr);
  if (!st.scaler) throw EncodeError("libswscale: creating the RGBA to YUV 4:2:0 converter failed");
  m_worker = std::make_unique<Worker>();
  m_worker->frameBytes = 4 * static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  m_worker->thread = std::thread([this] { m_worker->run(*m_state); });
}

void VideoEncoder::stopWorker() {
  if (!m_worker || !m_worker->thread.joinable()) return;
  {
    const std::lock_guard lock(m_worker->mutex);
    m_worker->stopping = true;
  }
  m_worker->changed.notify_all();
  m_worker->thread.join();
}

VideoEncoder::~VideoEncoder() {
  stopWorker();
  if (!m_finished) {
    m_state.reset();
    std::error_code ec;
    std::filesystem::remove(m_temporary, ec);
  }
}

void VideoEncoder::addFrame(const std::uint8_t* rgba) {
  Worker& w = *m_worker;
  std::unique_lock lock(w.mutex);
  w.changed.wait(lock, [&] { return w.queue.size() < 2 || w.error; });
  if (w.error) std::rethrow_exception(w.error);
  std::vector<std::uint8_t> buffer;
  if (!w.spare.empty()) {
    buffer = std::move(w.spare.back());
    w.spare.pop_back();
  }
  lock.unlock();
  buffer.assign(rgba, rgba + w.frameBytes);
  lock.lock();
  w.queue.push_back(std::move(buffer));
  ++m_frames;
  w.changed.notify_all();
}

void VideoEncoder::finish(const std::vector<float>* lateAudio) {
  stopWorker();
  if (m_worker->error) std::rethrow_exception(m_worker->error);
  State& st = *m_state;
  if (st.lateAudio) {
    if (!lateAudio || lateAudio->empty()) throw EncodeError("the video was opened with a late soundtrack: pass its samples to finish()");
    st.audio = lateAudio;
  }
  st.drainCodec(st.codec, st.stream, true);
  if (st.audio) {
    st.encodeAudio(st.audio->size(), true);
    st.drainCodec(st.audioCodec, st.audioStream, true);
  }
  checkAv(av_write_trailer(st.format), "writing the MP4 index of " + m_temporary.string());
  checkAv(avio_closep(&st.format->pb), "closing " + m_temporary.string());
  std::error_code renamed;
  std::filesystem::rename(m_temporary, m_path, renamed);
  if (renamed) {
    throw EncodeError("renaming " + m_temporary.string() + " to " + m_path.string() + " failed: " + renamed.message(),
                      renamed.value());
  }
  m_finished = true;
}

DecodedVideo decodeVideo(const std::filesystem::path& path, bool keepFrames) {
  DecodedVideo out;
  AVFormatContext* format = nullptr;
  checkAv(avformat_open_input(&format, path.c_str(), nullptr, nullptr), "opening " + path.string());
  struct Closer {
    AVFormatContext** f;
    AVCodecContext* c = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    SwsContext* sws = nullptr;
    ~Closer() {
      sws_freeContext(sws);
      av_packet_free(&packet);
      av_frame_free(&frame);
      avcodec_free_context(&c);
      avformat_close_input(f);
    }
  } closer{&format};
  checkAv(avformat_find_stream_info(format, nullptr), "reading the streams of " + path.string());
  int videoIndex = -1;
  for (unsigned k = 0; k < format->nb_streams; ++k) {
    const auto type = format->streams[k]->codecpar->codec_type;
    if (type == AVMEDIA_TYPE_VIDEO) {
      ++out.videoStreams;
      if (videoIndex < 0) videoIndex = static_cast<int>(k);
    }
    if (type == AVMEDIA_TYPE_AUDIO) ++out.audioStreams;
  }
  if (videoIndex < 0) return out;
  AVStream* stream = format->streams[videoIndex];
  const AVCodec* codec = avcodec_find_decoder(stream->codecpar->codec_id);
  if (!codec) throw EncodeError("libav: no decoder for " + path.string());
  closer.c = avcodec_alloc_context3(codec);
  checkAv(avcodec_parameters_to_context(closer.c, stream->codecpar), "reading the codec parameters");
  checkAv(avcodec_open2(closer.c, codec, nullptr), "opening the decoder");
  out.width = closer.c->width;
  out.height = closer.c->height;
  out.fps = av_q2d(stream->avg_frame_rate);
  closer.frame = av_frame_alloc();
  closer.packet = av_packet_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(closer.c, closer.frame) >= 0) {
      ++out.frames;
      if (!keepFrames) continue;
      if (!closer.sws) {
        closer.sws = sws_getContext(out.width, out.height, static_cast<AVPixelFormat>(closer.frame->format), out.width,
                                    out.height, AV_PIX_FMT_RGBA, SWS_BICUBIC, nullptr, nullptr, nullptr);
      }
      std::vector<std::uint8_t> rgba(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 4);
      std::uint8_t* dest[1] = {rgba.data()};
      const int stride[1] = {4 * out.width};
      sws_scale(closer.sws, closer.frame->data, closer.frame->linesize, 0, out.height, dest, stride);
      out.rgba.push_back(std::move(rgba));
    }
  };
  while (av_read_frame(format, closer.packet) >= 0) {
    if (closer.packet->stream_index == videoIndex) {
      checkAv(avcodec_send_packet(closer.c, closer.packet), "decoding a packet");
      receive();
    }
    av_packet_unref(closer.packet);
  }
  avcodec_send_packet(closer.c, nullptr);
  receive();
  return out;
}

}  // namespace booming::render
