#include "report/escape.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string_view>
#include <vector>

namespace gyrocal {

namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD in UTF-8

// The length of the UTF-8 sequence a lead byte starts (0: not a lead byte;
// C0, C1 and F5..FF never start a valid one).
int SequenceLength(unsigned char c) {
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return 2;
  if (c >= 0xE0 && c <= 0xEF) return 3;
  if (c >= 0xF0 && c <= 0xF4) return 4;
  return 0;
}

// Calls f(code_point, bytes) for each code point of s; a byte that is not
// part of a valid sequence (truncated, overlong, a surrogate, past U+10FFFF)
// is U+FFFD, its bytes the replacement's.
template <typename F>
void ForEachCodePoint(const std::string& s, F&& f) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  for (size_t i = 0; i < s.size();) {
    const int len = SequenceLength(p[i]);
    bool ok = len > 0 && i + static_cast<size_t>(len) <= s.size();
    uint32_t cp = len == 1 ? p[i] : len == 2 ? p[i] & 0x1Fu : len == 3 ? p[i] & 0x0Fu : p[i] & 0x07u;
    for (int k = 1; ok && k < len; ++k) {
      ok = (p[i + k] & 0xC0) == 0x80;
      cp = cp << 6 | (p[i + k] & 0x3Fu);
    }
    if (ok && len == 3) ok = cp >= 0x800 && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (ok && len == 4) ok = cp >= 0x10000 && cp <= 0x10FFFF;
    if (!ok) {
      f(0xFFFDu, kReplacement);
      ++i;
      continue;
    }
    f(cp, std::string_view(s.data() + i, static_cast<size_t>(len)));
    i += static_cast<size_t>(len);
  }
}

// C0, DEL and C1: what a terminal, a YAML 1.1 reader or XML takes as control.
bool IsControl(uint32_t cp) { return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F); }
bool IsLineBreakOrTab(uint32_t cp) { return cp == '\n' || cp == '\r' || cp == '\t'; }

std::string Hex(const char* format, uint32_t cp) {
  char b[16];
  std::snprintf(b, sizeof b, format, static_cast<unsigned>(cp));
  return b;
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    switch (cp) {
      case '<': out += "&lt;"; return;
      case '>': out += "&gt;"; return;
      case '&': out += "&amp;"; return;
      case '"': out += "&quot;"; return;
      case '\'': out += "&#39;"; return;
    }
    const bool allowed = IsLineBreakOrTab(cp) || !(IsControl(cp) || cp == 0xFFFE || cp == 0xFFFF);
    out += allowed ? bytes : kReplacement;
  });
  return out;
}

std::string MarkdownText(const std::string& s) {
  static constexpr std::string_view kMarkup = "\\`*_[]<>|&~#";
  std::string out;
  out.reserve(s.size());
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    if (IsLineBreakOrTab(cp)) {
      out += ' ';
    } else if (IsControl(cp)) {
      out += kReplacement;
    } else {
      if (cp < 0x80 && kMarkup.find(static_cast<char>(cp)) != std::string_view::npos) out += '\\';
      out += bytes;
    }
  });
  return out;
}

std::string MarkdownCode(const std::string& s, bool in_table) {
  std::string body;
  body.reserve(s.size());
  size_t run = 0, longest = 0;
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    run = cp == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
    if (IsLineBreakOrTab(cp)) body += ' ';
    else if (IsControl(cp)) body += kReplacement;
    else if (cp == '|' && in_table) body += "\\|";
    else body += bytes;
  });
  if (body.empty()) return "` `";
  // A span's content that begins and ends with a space loses one of each:
  // padding keeps a leading or trailing backtick off the fence, and spaces.
  const bool all_spaces = body.find_first_not_of(' ') == std::string::npos;
  const bool pad = !all_spaces && (body.front() == '`' || body.back() == '`' || body.front() == ' ' || body.back() == ' ');
  const std::string fence(longest + 1, '`'), space = pad ? " " : "";
  return fence + space + body + space + fence;
}

std::string YamlQuoted(const std::string& s) {
  std::string out = "\"";
  out.reserve(s.size() + 2);
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    switch (cp) {
      case '\\': out += "\\\\"; return;
      case '"': out += "\\\""; return;
      case 0: out += "\\0"; return;
      case '\t': out += "\\t"; return;
      case '\n': out += "\\n"; return;
      case '\r': out += "\\r"; return;
      case 0x2028: case 0x2029: case 0xFEFF: case 0xFFFE: case 0xFFFF: out += Hex("\\u%04X", cp); return;
    }
    out += IsControl(cp) ? Hex("\\x%02X", cp) : std::string(bytes);
  });
  return out + "\"";
}

std::string MatlabString(const std::string& s) {
  std::vector<std::string> parts;
  std::string literal;
  bool open = false;  // a literal is being gathered (it may be empty: '')
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    if (IsControl(cp) || cp == 0x2028 || cp == 0x2029) {
      if (open) parts.push_back("'" + literal + "'");
      literal.clear();
      open = false;
      parts.push_back("char(" + std::to_string(cp) + ")");
      return;
    }
    open = true;
    if (cp == '\'') literal += "''";
    else literal += bytes;
  });
  if (open || parts.empty()) parts.push_back("'" + literal + "'");
  if (parts.size() == 1) return parts[0];
  std::string out = "[";
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? " " : "") + parts[i];
  return out + "]";
}

std::string GnuplotString(const std::string& s) {
  std::string out = "'";
  out.reserve(s.size() + 2);
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    if (cp == '\'') out += "''";
    else if (IsControl(cp)) out += ' ';
    else out += bytes;
  });
  return out + "'";
}

std::string PlainText(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  ForEachCodePoint(s, [&](uint32_t cp, std::string_view bytes) {
    if (IsLineBreakOrTab(cp)) out += ' ';
    else if (IsControl(cp)) out += kReplacement;
    else out += bytes;
  });
  return out;
}

std::string JsonText(const nlohmann::ordered_json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace gyrocal
