// engine/core/utf8.h against RFC 3629's table of well-formed byte sequences.
#include <string>

#include <gtest/gtest.h>

#include "engine/core/utf8.h"

namespace relume {
namespace {

TEST(Utf8, WellFormedSequencesPass) {
  for (const char* text : {"", "plain ascii", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x99\x82", "\xed\x9f\xbf",
                           "\xee\x80\x80", "\xf4\x8f\xbf\xbf", "\x7f"})
    EXPECT_TRUE(is_valid_utf8(text)) << text;
}

TEST(Utf8, IllFormedSequencesFail) {
  for (const char* text : {"\xff", "\x80", "a\xc3", "\xc0\xaf", "\xc1\xbf", "\xe0\x80\xaf", "\xed\xa0\x80",
                           "\xf0\x80\x80\xaf", "\xf4\x90\x80\x80", "\xf5\x80\x80\x80", "\xe2\x82", "\xe2\x28\xa1"})
    EXPECT_FALSE(is_valid_utf8(text)) << text;
  EXPECT_TRUE(is_valid_utf8(std::string("a\0b", 3))) << "NUL is UTF-8; the names' own rule refuses it";
}

}  // namespace
}  // namespace relume
