// File names as JSON text (io/utf8.hpp): UTF-8 passes unchanged, every byte that is not part
// of a well-formed sequence (RFC 3629) becomes U+FFFD, and the result always dumps as JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "lsma/io/utf8.hpp"

namespace lsma {
namespace {

const std::string fffd = "\xEF\xBF\xBD";

TEST(ValidUtf8, LeavesUtf8Unchanged) {
  for (const std::string s : {"", "plain/deck.toml", "caf\xC3\xA9.toml",  // U+00E9
                              "\xE2\x82\xAC", "\xF0\x9F\x98\x80",         // U+20AC, U+1F600
                              "\xED\x9F\xBF", "\xEE\x80\x80",             // U+D7FF, U+E000
                              "\xF4\x8F\xBF\xBF"})                        // U+10FFFF
    EXPECT_EQ(valid_utf8(s), s);
}

TEST(ValidUtf8, ReplacesEachStrayByte) {
  EXPECT_EQ(valid_utf8("caf\xE9.toml"), "caf" + fffd + ".toml");  // Latin-1
  EXPECT_EQ(valid_utf8("\xFF\xFE"), fffd + fffd);
  EXPECT_EQ(valid_utf8("a\x80z"), "a" + fffd + "z");                     // a lone continuation byte
  EXPECT_EQ(valid_utf8("\xC3"), fffd);                                   // cut short at the end
  EXPECT_EQ(valid_utf8("\xE2\x82z"), fffd + fffd + "z");                 // cut short inside
  EXPECT_EQ(valid_utf8("\xC0\xAF"), fffd + fffd);                        // overlong '/'
  EXPECT_EQ(valid_utf8("\xE0\x80\xAF"), fffd + fffd + fffd);             // overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), fffd + fffd + fffd);             // a surrogate, U+D800
  EXPECT_EQ(valid_utf8("\xF4\x90\x80\x80"), fffd + fffd + fffd + fffd);  // above U+10FFFF
}

TEST(ValidUtf8, AlwaysDumpsAsJson) {
  std::string all;
  for (int b = 1; b < 256; ++b) all += static_cast<char>(b);
  EXPECT_THROW((void)nlohmann::json(all).dump(), nlohmann::json::type_error);
  const std::string text = nlohmann::json(valid_utf8(all)).dump();
  EXPECT_EQ(nlohmann::json::parse(text).get<std::string>(), valid_utf8(all));
}

}  // namespace
}  // namespace lsma
