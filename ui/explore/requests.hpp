#pragma once
// What the explorer's server accepts from a browser, checked before anything reaches the explorer: the body
// of POST /input (a JSON array of events) and the frame sequence of GET /frame.jpg?after=N. Malformed input
// gets an error that names what is wrong (the server answers it with 400); nothing here throws.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ui/explore/remote_input.hpp"

namespace booming::ui::explore {

inline constexpr std::size_t kMaxInputBody = 64 * 1024;  // bytes of one POST /input
inline constexpr std::size_t kMaxInputEvents = 1024;     // events of one POST /input

struct InputParse {
  std::vector<RemoteEvent> events;
  std::string error;  // "" when the body was good
};

// [{"type": "move", "x": 1, "y": 2}, {"type": "down", "button": 0}, {"type": "wheel", "dy": -1},
//  {"type": "key", "code": "Space"}, ...]: every event complete and of a known type, numbers finite and within
// the frame's reach (|x|, |y| <= 1e5), buttons 0..2; keys of no known scancode are skipped.
InputParse parseInputEvents(const std::string& body);

// The decimal sequence number of ?after= (at most 19 digits), or nullopt.
std::optional<std::uint64_t> parseSequence(const std::string& text);

}  // namespace booming::ui::explore
