#include "io/text_file.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace booming::io {

void writeTextAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary);
    out << text;
    if (!out) throw std::runtime_error(temporary.string() + ": write failed");
  }
  std::filesystem::rename(temporary, path);
}

std::optional<double> readJsonNumber(const std::filesystem::path& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::smatch match;
  if (std::regex_search(text, match, std::regex("\"" + key + "\": *([-0-9.eE+]+)"))) return std::stod(match[1]);
  return std::nullopt;
}

}  // namespace booming::io
