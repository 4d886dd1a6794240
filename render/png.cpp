#include "png.hpp"

#include <algorithm>
#include <fstream>
#include <memory>
#include <string>

#include "av_check.hpp"
#include "video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
}

namespace booming::render {

void writePng(const std::filesystem::path& path, const std::vector<std::uint8_t>& rgba, int width, int height) {
  if (width <= 0 || height <= 0 || rgba.size() < 4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw EncodeError("a PNG of " + std::to_string(width) + "x" + std::to_string(height) + " needs that many RGBA pixels");
  }
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_PNG);
  if (!codec) throw EncodeError("libav: the PNG encoder is missing (run scripts/setup)");
  std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> c(avcodec_alloc_context3(codec),
                                                                [](AVCodecContext* p) { avcodec_free_context(&p); });
  std::unique_ptr<AVFrame, void (*)(AVFrame*)> frame(av_frame_alloc(), [](AVFrame* p) { av_frame_free(&p); });
  std::unique_ptr<AVPacket, void (*)(AVPacket*)> packet(av_packet_alloc(), [](AVPacket* p) { av_packet_free(&p); });
  if (!c || !frame || !packet) throw EncodeError("libav: allocating the PNG encoder failed");
  c->width = width;
  c->height = height;
  c->pix_fmt = AV_PIX_FMT_RGBA;
  c->time_base = AVRational{1, 1};
  checkAv(avcodec_open2(c.get(), codec, nullptr), "opening the PNG encoder");
  frame->format = AV_PIX_FMT_RGBA;
  frame->width = width;
  frame->height = height;
  checkAv(av_frame_get_buffer(frame.get(), 0), "allocating a PNG frame");
  for (int y = 0; y < height; ++y) {
    std::copy_n(rgba.begin() + 4 * static_cast<std::ptrdiff_t>(y) * width, 4 * width, frame->data[0] + y * frame->linesize[0]);
  }
  frame->pts = 0;
  checkAv(avcodec_send_frame(c.get(), frame.get()), "encoding a PNG");
  checkAv(avcodec_receive_packet(c.get(), packet.get()), "encoding a PNG");
  const std::filesystem::path temporary = path.string() + ".tmp.png";
  {
    std::ofstream out(temporary, std::ios::binary);
    out.write(reinterpret_cast<const char*>(packet->data), packet->size);
    if (!out) throw EncodeError("writing " + temporary.string() + " failed");
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace booming::render
