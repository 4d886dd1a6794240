#include "ui/explore/browser.hpp"

namespace booming::ui::explore {

void Browser::present(const std::vector<std::uint8_t>& rgba) {
  if (!m_server.watched()) return;  // frames are encoded only while a page asks for them
  m_jpeg.encode(rgba.data(), m_encoded);
  m_server.publishFrame(std::move(m_encoded));
  m_encoded = {};
}

}  // namespace booming::ui::explore
