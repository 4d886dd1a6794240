#pragma once
// The study's JSON files write an unmeasured number (NaN) as null and read a missing or null one back as NaN.

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace booming::study::detail {

inline nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

inline double numberOf(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace booming::study::detail
