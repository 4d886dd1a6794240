#include "ui/explore/requests.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace booming::ui::explore {

using nlohmann::json;

namespace {

// A finite number field of an event, within +-limit; sets error otherwise.
std::optional<double> numberField(const json& e, const char* key, double limit, std::size_t index, std::string& error) {
  if (!e.contains(key) || !e.at(key).is_number()) {
    error = fmt::format("event {} needs a number '{}'", index, key);
    return std::nullopt;
  }
  const double v = e.at(key).get<double>();
  if (!std::isfinite(v) || std::abs(v) > limit) {
    error = fmt::format("event {}: '{}' = {} is out of range (|{}| <= {:g})", index, key, v, key, limit);
    return std::nullopt;
  }
  return v;
}

}  // namespace

InputParse parseInputEvents(const std::string& body) {
  InputParse out;
  if (body.size() > kMaxInputBody) {
    out.error = fmt::format("the body has {} bytes: at most {} per request", body.size(), kMaxInputBody);
    return out;
  }
  const json events = json::parse(body, nullptr, false);
  if (events.is_discarded()) {
    out.error = "the body is not JSON: post an array of events, e.g. [{\"type\": \"key\", \"code\": \"Space\"}]";
    return out;
  }
  if (!events.is_array()) {
    out.error = "the body must be a JSON array of events";
    return out;
  }
  if (events.size() > kMaxInputEvents) {
    out.error = fmt::format("{} events: at most {} per request", events.size(), kMaxInputEvents);
    return out;
  }
  for (std::size_t k = 0; k < events.size(); ++k) {
    const json& e = events[k];
    if (!e.is_object() || !e.contains("type") || !e.at("type").is_string()) {
      out.error = fmt::format("event {} must be an object with a string 'type'", k);
      return out;
    }
    const std::string type = e.at("type").get<std::string>();
    RemoteEvent r;
    if (type == "move") {
      const auto x = numberField(e, "x", 1e5, k, out.error);
      const auto y = x ? numberField(e, "y", 1e5, k, out.error) : std::nullopt;
      if (!y) return out;
      r.kind = RemoteEvent::Kind::Move;
      r.x = static_cast<float>(*x);
      r.y = static_cast<float>(*y);
    } else if (type == "down" || type == "up") {
      const auto b = numberField(e, "button", 2, k, out.error);
      if (!b) return out;
      if (*b < 0 || *b != std::floor(*b)) {
        out.error = fmt::format("event {}: 'button' must be 0, 1 or 2", k);
        return out;
      }
      r.kind = type == "down" ? RemoteEvent::Kind::Down : RemoteEvent::Kind::Up;
      r.button = static_cast<int>(*b);
    } else if (type == "wheel") {
      const auto dy = numberField(e, "dy", 100, k, out.error);
      if (!dy) return out;
      r.kind = RemoteEvent::Kind::Wheel;
      r.wheel = static_cast<float>(*dy);
    } else if (type == "key") {
      if (!e.contains("code") || !e.at("code").is_string()) {
        out.error = fmt::format("event {} needs a string 'code' (a KeyboardEvent.code such as \"Space\")", k);
        return out;
      }
      r.kind = RemoteEvent::Kind::Key;
      r.scancode = scancodeOf(e.at("code").get<std::string>());
      if (r.scancode == 0) continue;  // a key the explorer does not use
    } else {
      out.error = fmt::format("event {} has an unknown type '{}' (move, down, up, wheel, key)", k, type.substr(0, 40));
      return out;
    }
    out.events.push_back(r);
  }
  return out;
}

std::optional<std::uint64_t> parseSequence(const std::string& text) {
  if (text.empty() || text.size() > 19) return std::nullopt;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return v;
}

}  // namespace booming::ui::explore
