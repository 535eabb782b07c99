// escape.h: a string as each output format takes it, one function a format
// (a context, for Markdown: text or a code span). Every string of report/
// that comes from a file, a path or an option goes through one of these on
// its way out, so that no name can end a literal, a line or a table cell.
//
// All of them read the string as UTF-8; a byte that is not part of a valid
// UTF-8 sequence becomes U+FFFD (no output format here can carry it).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace gyrocal {

// Text or a double-quoted attribute value in HTML, SVG or XML: & < > " '
// as entities; a control character other than tab, LF and CR, DEL, a C1
// control and U+FFFE/U+FFFF (not allowed in XML) as U+FFFD.
std::string XmlEscape(const std::string& s);

// Markdown (CommonMark with GitHub's tables) inline text, also in a table
// cell: the characters that could start markup or end a cell (\ ` * _ [ ]
// < > | & ~ #) backslash-escaped; LF, CR and tab as a space (a line break
// would end the row or the paragraph); other control characters as U+FFFD.
std::string MarkdownText(const std::string& s);

// A Markdown code span holding s, fenced with one backtick more than s's
// longest run of them. In a table cell (in_table) each | is written \|,
// which the table takes out again before the span is read; outside a table
// a \ would stay, so it is not. Line breaks and controls as MarkdownText.
std::string MarkdownCode(const std::string& s, bool in_table = false);

// A double-quoted YAML scalar that yaml-cpp and PyYAML (Kalibr) read back
// as s: \ and " escaped, every control character, DEL, C1 control, U+2028,
// U+2029 (line breaks to YAML 1.1), U+FEFF, U+FFFE and U+FFFF as an escape.
// It holds no raw line break or control character, so it is also what a
// YAML comment quotes.
std::string YamlQuoted(const std::string& s);

// A MATLAB char-array expression that evaluates to s: one '...' literal with
// ' doubled, or, when s holds control characters (or U+2028, U+2029), the
// literals and char(N) concatenated: ['a' char(10) 'b']. No raw line break,
// so it is also what a MATLAB comment quotes.
std::string MatlabString(const std::string& s);

// A single-quoted gnuplot string ('...' with ' doubled: gnuplot substitutes
// no backquoted command and no macro inside one); control characters, which
// would end the command, as a space.
std::string GnuplotString(const std::string& s);

// One line of console text: control characters (a terminal's escape
// sequences, line breaks) as a space (LF, CR, tab) or U+FFFD.
std::string PlainText(const std::string& s);

// A JSON document as text: strings escaped by nlohmann::json, an invalid
// UTF-8 byte as U+FFFD (instead of a throw), then a newline.
std::string JsonText(const nlohmann::ordered_json& j, int indent = 2);

}  // namespace gyrocal
