// Text helpers for the one-line error messages of the two file loaders: the ordering-scheme loader
// (generator/scheme.cpp) and the model loader (runtime/src/model/). Header-only, standard library only, so both the
// GiNaC generator and the Eigen runtime include it without linking anything.
//
// One copy on purpose: the two loaders had diverged (one accepted any shared prefix as a near match, the other
// only one of three characters or more), so the same typo got a hint in one file format and none in the other.
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <numeric>
#include <string>
#include <string_view>
#include <vector>

namespace rotor::text {

/// ASCII lower case (keys and option values are ASCII; other bytes are left alone).
inline std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// Without leading and trailing blanks, tabs, carriage returns and newlines.
inline std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

inline std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

/// A number as a message shows it: printf %.<significant>g (6 digits by default, enough to tell the user which
/// bound was meant without printing rounding noise).
inline std::string format_number(double v, int significant = 6) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, v);
  return buffer;
}

/// Strict decimal integer: the whole text (an optional leading '+', then digits with an optional '-'), in range of
/// int. Returns false if it is not one; the caller checks bounds and words the message.
inline bool parse_integer(std::string_view text, int& out) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && ptr == end;
}

/// Edit distance (insertions, deletions, substitutions), byte-wise.
inline std::size_t levenshtein(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// Shortest shared prefix that makes a near match beyond edit distance 2 ("aerodynamic" -> "aero"): one or two
/// letters in common say nothing ("fl" would suggest "flight" and "flap_frequency" alike).
inline constexpr std::size_t kNearMatchMinPrefix = 3;

/// The candidate closest to `word` for a "did you mean" hint, or "" if none is close. Case-insensitive. Close
/// means edit distance <= 2, or one of the two is a prefix of the other with at least kNearMatchMinPrefix
/// characters. The smallest distance wins; ties go to the alphabetically first candidate. Empty words and empty
/// candidates never match.
inline std::string near_match(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.empty()) return "";
  const std::string w = lower(word);
  const auto is_prefix = [](const std::string& prefix, const std::string& s) {
    return prefix.size() >= kNearMatchMinPrefix && s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
  };
  std::string best;
  std::size_t best_distance = 0;
  bool found = false;
  for (const std::string& candidate : candidates) {
    if (candidate.empty()) continue;
    const std::string c = lower(candidate);
    const std::size_t d = levenshtein(w, c);
    if (d > 2 && !is_prefix(w, c) && !is_prefix(c, w)) continue;
    if (!found || d < best_distance || (d == best_distance && candidate < best)) {
      best = candidate;
      best_distance = d;
      found = true;
    }
  }
  return best;
}

/// " (did you mean 'M'?)" for the near match M of `word`, or "".
inline std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string m = near_match(word, candidates);
  return m.empty() ? std::string() : " (did you mean '" + m + "'?)";
}

/// The message contract is one printable line, whatever the input file or yaml-cpp says: every control character
/// (newline, carriage return, NUL, which would cut what() short, terminal escapes) becomes a space.
inline std::string one_line(std::string text) {
  for (char& c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
  }
  return text;
}

}  // namespace rotor::text
