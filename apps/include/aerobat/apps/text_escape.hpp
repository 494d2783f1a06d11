#pragma once
/// \file text_escape.hpp
/// User text (a mission name, a path, an event's detail) on its way into the output files:
/// made valid UTF-8 and escaped for the format it lands in, so that summary.json stays JSON
/// and report.svg stays XML whatever bytes the text holds.

#include <string>
#include <string_view>
#include <vector>

namespace aerobat::apps {

/// `text` with every ill-formed UTF-8 sequence replaced by U+FFFD, one per maximal subpart
/// (Unicode §3.9, "U+FFFD substitution of maximal subparts"); well-formed text is unchanged.
[[nodiscard]] std::string validUtf8(std::string_view text);

/// `text` as XML 1.0 character data or attribute value: valid UTF-8, `& < > " '` as entities,
/// and the characters XML 1.0 forbids (C0 controls but tab, LF, CR; U+FFFE, U+FFFF) as U+FFFD.
[[nodiscard]] std::string escapeXml(std::string_view text);

/// `text` as one CSV field without quoting: valid UTF-8, with the field and row separators
/// (`,`, `"`, control characters) replaced by `;` (for free-text columns such as a failure).
[[nodiscard]] std::string csvField(std::string_view text);

/// The parts of `v` with `sep` between them (tables, error messages, command lines).
[[nodiscard]] std::string joined(const std::vector<std::string>& v, std::string_view sep);

/// Call `emit(code_point, bytes)` for each code point of `text` in order: the code point and
/// its bytes, or U+FFFD and its UTF-8 bytes for each maximal subpart of an ill-formed sequence.
template <typename Emit>
void forEachCodePoint(std::string_view text, Emit&& emit);

namespace detail {
/// The code point at text[i] (advancing i), or kBadUtf8 for an ill-formed sequence.
char32_t nextCodePoint(std::string_view text, std::size_t& i) noexcept;
inline constexpr char32_t kBadUtf8 = 0xFFFFFFFF;
inline constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD in UTF-8
}  // namespace detail

template <typename Emit>
void forEachCodePoint(std::string_view text, Emit&& emit) {
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t start = i;
    const char32_t cp = detail::nextCodePoint(text, i);
    if (cp == detail::kBadUtf8) {
      emit(char32_t{0xFFFD}, detail::kReplacement);
    } else {
      emit(cp, text.substr(start, i - start));
    }
  }
}

}  // namespace aerobat::apps
