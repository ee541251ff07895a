// The JSON string writer of the tools and result files: quotes, escapes, control characters.
#include <gtest/gtest.h>

#include "replan_core/common/json.h"

using replan::jsonString;

TEST(JsonString, QuotesAndEscapes) {
  EXPECT_EQ(jsonString(""), "\"\"");
  EXPECT_EQ(jsonString("bar \"quoted\""), "\"bar \\\"quoted\\\"\"");
  EXPECT_EQ(jsonString("a\\b"), "\"a\\\\b\"");
  EXPECT_EQ(jsonString("line\nnext\t"), "\"line\\u000anext\\u0009\"");
  EXPECT_EQ(jsonString("café"), "\"café\"");  // UTF-8 passes as it is
}
