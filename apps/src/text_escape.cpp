#include "aerobat/apps/text_escape.hpp"

namespace aerobat::apps {

namespace detail {

char32_t nextCodePoint(std::string_view text, std::size_t& i) noexcept {
  const auto b0 = static_cast<unsigned char>(text[i++]);
  if (b0 < 0x80) return b0;
  // Well-formed sequences (Unicode Table 3-7): the lead byte fixes the length and the range
  // of the second byte (no overlong forms, no surrogates, nothing past U+10FFFF).
  int trail = 0;
  char32_t cp = 0;
  unsigned char lo = 0x80, hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    trail = 1;
    cp = b0 & 0x1F;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    trail = 2;
    cp = b0 & 0x0F;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    trail = 3;
    cp = b0 & 0x07;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return kBadUtf8;
  }
  for (int k = 0; k < trail; ++k) {
    if (i >= text.size()) return kBadUtf8;
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < lo || b > hi) return kBadUtf8;  // the subpart so far is replaced; b starts anew
    cp = (cp << 6) | (b & 0x3F);
    ++i;
    lo = 0x80;
    hi = 0xBF;
  }
  return cp;
}

}  // namespace detail

std::string joined(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += sep;
    out += v[i];
  }
  return out;
}

std::string validUtf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  forEachCodePoint(text, [&](char32_t, std::string_view bytes) { out += bytes; });
  return out;
}

std::string escapeXml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  forEachCodePoint(text, [&](char32_t cp, std::string_view bytes) {
    switch (cp) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\t':
      case '\n':
      case '\r': out += bytes; break;
      default:
        // XML 1.0 Char: #x9 | #xA | #xD | [#x20-#xD7FF] | [#xE000-#xFFFD] | [#x10000-#x10FFFF]
        // (surrogates never decode from valid UTF-8).
        if (cp < 0x20 || cp == 0xFFFE || cp == 0xFFFF) {
          out += detail::kReplacement;
        } else {
          out += bytes;
        }
    }
  });
  return out;
}

std::string csvField(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  forEachCodePoint(text, [&](char32_t cp, std::string_view bytes) {
    if (cp == ',' || cp == '"' || cp < 0x20 || cp == 0x7F) {
      out += ';';
    } else {
      out += bytes;
    }
  });
  return out;
}

}  // namespace aerobat::apps
