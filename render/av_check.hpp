#pragma once
// libav's error codes as EncodeError, for the encoders of this folder (video, PNG, JPEG); the words from av_error.hpp.
#include <string>

namespace booming::render {

// Throws EncodeError("libav: WHAT failed: REASON") when code < 0, with its systemError set when the reason is
// the operating system's (no space, no permission, a read-only or vanished folder).
void checkAv(int code, const std::string& what);

}  // namespace booming::render
