// text.*: the loaders' shared text helpers (common/rotor/text.hpp), in particular the one near-match rule of
// model files and ordering schemes.
#include <gtest/gtest.h>

#include "rotor/text.hpp"

using namespace rotor::text;

TEST(text, near_match_rule) {
  // Within edit distance 2, case-insensitive; the nearest wins, ties alphabetically.
  EXPECT_EQ(near_match("flght", {"blade", "flight", "rotor"}), "flight");
  EXPECT_EQ(near_match("FLIGHT", {"flight"}), "flight");
  EXPECT_EQ(near_match("lamda", {"lambda_i", "lambda"}), "lambda");
  EXPECT_EQ(near_match("theta_1", {"theta_1s", "theta_1c"}), "theta_1c");
  // Beyond distance 2 only a shared prefix of at least 3 characters counts, on either side.
  EXPECT_EQ(near_match("aerodynamic", {"inertial", "aero"}), "aero");
  EXPECT_EQ(near_match("zero_flap", {"zero_hub_moments", "zero_flapping"}), "zero_flapping");
  EXPECT_EQ(near_match("fla", {"flap_frequency"}), "flap_frequency");
  EXPECT_EQ(near_match("fl", {"flap_frequency", "flight"}), "");  // two letters say nothing
  EXPECT_EQ(near_match("f", {"flight"}), "");
  // Empty words and candidates never match (an empty candidate was within distance 2 of any 2-letter word).
  EXPECT_EQ(near_match("ab", {""}), "");
  EXPECT_EQ(near_match("", {"a", "b"}), "");
  EXPECT_EQ(near_match("chord", {"omega", "sigma"}), "");
}

TEST(text, did_you_mean) {
  EXPECT_EQ(did_you_mean("kep", {"keep", "drop"}), " (did you mean 'keep'?)");
  EXPECT_EQ(did_you_mean("xyz", {"keep", "drop"}), "");
}

TEST(text, levenshtein) {
  EXPECT_EQ(levenshtein("", ""), 0u);
  EXPECT_EQ(levenshtein("abc", ""), 3u);
  EXPECT_EQ(levenshtein("kitten", "sitting"), 3u);
  EXPECT_EQ(levenshtein("flght", "flight"), 1u);
}

TEST(text, one_line_trim_join_lower) {
  EXPECT_EQ(one_line(std::string("a\nb\rc\td") + '\0' + "e\x1b[0m\x7f"), "a b c d e [0m ");
  EXPECT_EQ(trim(" \t x y \r\n"), "x y");
  EXPECT_EQ(trim(" \t\r\n"), "");
  EXPECT_EQ(join({"a", "b", "c"}, ", "), "a, b, c");
  EXPECT_EQ(join({}, ", "), "");
  EXPECT_EQ(lower("Blade.MODES"), "blade.modes");
}

TEST(text, format_number) {
  EXPECT_EQ(format_number(0.05), "0.05");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.333333");
  EXPECT_EQ(format_number(1.5707963267948966), "1.5708");
  EXPECT_EQ(format_number(1.0 / 3.0, 9), "0.333333333");
}

TEST(text, parse_integer) {
  int v = 0;
  EXPECT_TRUE(parse_integer("12", v));
  EXPECT_EQ(v, 12);
  EXPECT_TRUE(parse_integer("+3", v));
  EXPECT_EQ(v, 3);
  EXPECT_TRUE(parse_integer("-4", v));
  EXPECT_EQ(v, -4);
  for (const char* bad : {"", "+", "++3", "3.0", "3 ", " 3", "0x10", "99999999999", "three"})
    EXPECT_FALSE(parse_integer(bad, v)) << bad;
}
