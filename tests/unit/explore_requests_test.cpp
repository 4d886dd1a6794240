// What the explorer's server takes from a browser: a good batch of events is read whole; malformed bodies
// (not JSON, not an array, an event missing a field, of an unknown type, a number out of range or not finite,
// too many events, too big) are refused with a message naming the problem (the server answers 400); the frame
// sequence of ?after= is digits only.

#include <gtest/gtest.h>

#include <string>

#include "ui/explore/requests.hpp"

namespace booming::ui::explore {
namespace {

TEST(ExploreRequests, AGoodBatchIsReadWhole) {
  const InputParse p = parseInputEvents(
      R"([{"type":"move","x":10.5,"y":20},{"type":"down","button":1},{"type":"up","button":1},)"
      R"({"type":"wheel","dy":-1},{"type":"key","code":"Space"},{"type":"key","code":"F13"}])");
  ASSERT_TRUE(p.error.empty()) << p.error;
  ASSERT_EQ(p.events.size(), 5u);  // F13 is no key of the explorer's: skipped
  EXPECT_EQ(p.events[0].kind, RemoteEvent::Kind::Move);
  EXPECT_FLOAT_EQ(p.events[0].x, 10.5f);
  EXPECT_EQ(p.events[1].button, 1);
  EXPECT_FLOAT_EQ(p.events[3].wheel, -1.0f);
  EXPECT_NE(p.events[4].scancode, 0);
}

TEST(ExploreRequests, MalformedBodiesAreRefusedWithTheirProblemNamed) {
  const struct {
    std::string body, says;
  } cases[] = {{"", "not JSON"},
               {"[{\"type\":\"move\",\"x\":1", "not JSON"},
               {"{\"type\":\"move\"}", "array"},
               {"[1, 2]", "string 'type'"},
               {"[{\"type\":\"move\",\"x\":1}]", "'y'"},
               {"[{\"type\":\"move\",\"x\":\"1\",\"y\":2}]", "'x'"},
               {"[{\"type\":\"move\",\"x\":1e300,\"y\":2}]", "out of range"},
               {"[{\"type\":\"down\",\"button\":7}]", "out of range"},
               {"[{\"type\":\"down\",\"button\":0.5}]", "0, 1 or 2"},
               {"[{\"type\":\"key\"}]", "'code'"},
               {"[{\"type\":\"jump\"}]", "unknown type 'jump'"}};
  for (const auto& c : cases) {
    const InputParse p = parseInputEvents(c.body);
    EXPECT_NE(p.error.find(c.says), std::string::npos) << c.body << " -> " << p.error;
    EXPECT_TRUE(p.events.empty() || !p.error.empty());
  }
  std::string many = "[";
  for (std::size_t k = 0; k <= kMaxInputEvents; ++k) many += std::string(k ? "," : "") + "{\"type\":\"wheel\",\"dy\":1}";
  EXPECT_NE(parseInputEvents(many + "]").error.find("at most"), std::string::npos);
  EXPECT_NE(parseInputEvents(std::string(kMaxInputBody + 1, ' ')).error.find("bytes"), std::string::npos);
}

TEST(ExploreRequests, TheFrameSequenceIsDigitsOnly) {
  EXPECT_EQ(parseSequence("0"), 0u);
  EXPECT_EQ(parseSequence("12345"), 12345u);
  EXPECT_FALSE(parseSequence(""));
  EXPECT_FALSE(parseSequence("-1"));
  EXPECT_FALSE(parseSequence("1e3"));
  EXPECT_FALSE(parseSequence("99999999999999999999999"));
}

}  // namespace
}  // namespace booming::ui::explore
