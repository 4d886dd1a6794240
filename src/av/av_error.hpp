#pragma once
// libav's error codes in words: one helper for both libraries that call libav (render's video, PNG and JPEG
// encoders; sound's audio files), each of which throws its own error with them (target booming_av, header only).

extern "C" {
#include <libavutil/error.h>
}

#include <cerrno>
#include <string>

namespace booming::av {

// "libav: WHAT failed: REASON" for a negative libav code.
inline std::string failure(int code, const std::string& what) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof text);
  return "libav: " + what + " failed: " + text;
}

// The errno behind a negative libav code when the operating system refused (no space, no quota, no permission, a
// read-only or vanished folder, an I/O error); 0 for any other failure.
inline int systemError(int code) {
  for (const int e : {ENOSPC, EDQUOT, EACCES, EPERM, EROFS, ENOENT, EIO}) {
    if (code == AVERROR(e)) return e;
  }
  return 0;
}

}  // namespace booming::av
