#include "jpeg.hpp"

#include <string>

#include "av_check.hpp"
#include "video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

namespace booming::render {

struct JpegEncoder::State {
  AVCodecContext* codec = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  int width = 0, height = 0, quality = 5;
  std::int64_t frames = 0;
  ~State() {
    sws_freeContext(scale);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
  }
};

JpegEncoder::JpegEncoder(int width, int height, int quality) : m_state(std::make_unique<State>()) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2) {
    throw EncodeError("a JPEG frame needs an even width and height, not " + std::to_string(width) + "x" +
                      std::to_string(height));
  }
  State& s = *m_state;
  s.width = width;
  s.height = height;
  s.quality = quality;
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_MJPEG);
  if (!codec) throw EncodeError("libav: the MJPEG encoder is missing (run scripts/setup)");
  s.codec = avcodec_alloc_context3(codec);
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  if (!s.codec || !s.frame || !s.packet) throw EncodeError("libav: allocating the JPEG encoder failed");
  s.codec->width = width;
  s.codec->height = height;
  s.codec->pix_fmt = AV_PIX_FMT_YUV420P;  // full range, as JPEG wants (the YUVJ formats are deprecated)
  s.codec->color_range = AVCOL_RANGE_JPEG;
  s.codec->time_base = AVRational{1, 30};
  s.codec->flags |= AV_CODEC_FLAG_QSCALE;
  s.codec->global_quality = FF_QP2LAMBDA * quality;
  checkAv(avcodec_open2(s.codec, codec, nullptr), "opening the JPEG encoder");
  s.frame->format = AV_PIX_FMT_YUV420P;
  s.frame->color_range = AVCOL_RANGE_JPEG;
  s.frame->width = width;
  s.frame->height = height;
  checkAv(av_frame_get_buffer(s.frame, 0), "allocating a JPEG frame");
  s.scale = sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr,
                           nullptr, nullptr);
  if (!s.scale) throw EncodeError("libswscale: no RGBA to YUV420P conversion");
  const int* coefficients = sws_getCoefficients(SWS_CS_ITU601);
  sws_setColorspaceDetails(s.scale, coefficients, 1, coefficients, 1, 0, 1 << 16, 1 << 16);
}

JpegEncoder::~JpegEncoder() = default;

void JpegEncoder::encode(const std::uint8_t* rgba, std::vector<std::uint8_t>& jpeg) {
  State& s = *m_state;
  checkAv(av_frame_make_writable(s.frame), "making a JPEG frame writable");
  const std::uint8_t* planes[1] = {rgba};
  const int strides[1] = {4 * s.width};
  sws_scale(s.scale, planes, strides, 0, s.height, s.frame->data, s.frame->linesize);
  s.frame->quality = s.codec->global_quality;
  s.frame->pts = s.frames++;  // the encoder wants rising timestamps
  checkAv(avcodec_send_frame(s.codec, s.frame), "encoding a JPEG");
  checkAv(avcodec_receive_packet(s.codec, s.packet), "encoding a JPEG");
  jpeg.assign(s.packet->data, s.packet->data + s.packet->size);
  av_packet_unref(s.packet);
}

}  // namespace booming::render
