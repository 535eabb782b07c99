#include "io/yaml_util.h"

#include <algorithm>
#include <vector>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "calib/error.h"
#include "calib/params.h"
#include "calib/plan.h"
#include "io/number.h"

namespace gyrocal {

YAML::Node LoadYamlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path, 0, "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, 0, "cannot open file");
  // A plan, spec or limits file is kilobytes: /dev/zero or a log given
  // here would be read into memory whole.
  constexpr size_t kMaxBytes = 64 << 20;
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxBytes)
      throw Error(path, 0, "larger than 64 MB: not a plan, spec or limits file (a log, or a device?)");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw Error(path, 0, "file is empty");
  if (!root.IsMap()) throw Error(path, LineOf(root), "expected a YAML map at the top level");
  CheckNoDuplicateKeys(root, path);
  return root;
}

namespace {

// Each map and list once: an alias shares its anchor's node (and mark), so
// an alias bomb is walked in linear time.
void CheckMapsOnce(const YAML::Node& node, const std::string& path, std::unordered_set<int>* seen) {
  if (!node.IsMap() && !node.IsSequence()) return;
  if (!seen->insert(node.Mark().pos).second) return;
  if (node.IsSequence()) {
    for (const auto& v : node) CheckMapsOnce(v, path, seen);
    return;
  }
  std::unordered_map<std::string, int> line_of_key;
  for (const auto& kv : node) {
    if (kv.first.IsScalar()) {
      const auto [at, fresh] = line_of_key.emplace(kv.first.Scalar(), LineOf(kv.first));
      if (!fresh)
        throw Error(path, LineOf(kv.first),
                    "key " + QuotedField(kv.first.Scalar()) + " given twice (lines " + std::to_string(at->second) +
                        " and " + std::to_string(LineOf(kv.first)) + "): which one is meant?");
    }
    CheckMapsOnce(kv.second, path, seen);
  }
}

}  // namespace

void CheckNoDuplicateKeys(const YAML::Node& root, const std::string& path) {
  std::unordered_set<int> seen;
  CheckMapsOnce(root, path, &seen);
}

bool IsValidUtf8(std::string_view t) {
  size_t i = 0;
  while (i < t.size()) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    int extra;
    uint32_t cp;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= t.size()) return false;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char d = static_cast<unsigned char>(t[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    // Overlong forms, surrogates and beyond U+10FFFF are not UTF-8.
    if ((extra == 1 && cp < 0x80) || (extra == 2 && cp < 0x800) || (extra == 3 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    i += extra + 1;
  }
  return true;
}

int LineOf(const YAML::Node& node) {
  if (!node) return 0;
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : 0;
}

void CheckVersion(const YAML::Node& root, const std::string& kind_key, int supported_major,
                  const std::string& path) {
  const YAML::Node v = root[kind_key];
  if (!v) throw Error(path, 1, "missing '" + kind_key + "' version key: is this a " + kind_key.substr(8) + " file?");
  if (!v.IsScalar()) throw Error(path, LineOf(v), "'" + kind_key + "' must be a version number");
  const std::string text = v.Scalar();
  const auto dot = text.find('.');
  const std::string major_text = text.substr(0, dot);
  int major = 0;
  if (!ParseInt(major_text, &major) || major < 1)
    throw Error(path, LineOf(v), "'" + kind_key + "' must be a version number, not '" + text + "'");
  if (major > supported_major)
    throw Error(path, LineOf(v),
                kind_key + " version " + text + " is newer than this gyrocal reads (major version " +
                    std::to_string(supported_major) + "); upgrade gyrocal");
}

double ReadNumber(const YAML::Node& node, const std::string& what, const std::string& path) {
  if (!node) throw Error(path, 0, "missing " + what);
  if (!node.IsScalar()) throw Error(path, LineOf(node), what + " must be a number");
  double x = 0.0;
  if (!ParseDouble(node.Scalar(), &x))
    throw Error(path, LineOf(node), what + ": '" + node.Scalar() + "' is not a number");
  if (!std::isfinite(x)) throw Error(path, LineOf(node), what + ": '" + node.Scalar() + "' is not finite");
  return x;
}

double ReadNumberIn(const YAML::Node& node, const std::string& what, const NumberRange& range,
                    const std::string& path) {
  const double x = ReadNumber(node, what, path);
  if (InRange(x, range)) return x;
  // Below a zero minimum is a sign (a positive or non-negative quantity);
  // beyond the range otherwise, a unit slip or garbage.
  const bool positive = range.min == 0 && range.min_open && x <= 0, non_negative = range.min == 0 && x < 0;
  const std::string rule = positive ? " must be positive (in " + RangeText(range) + ")"
                           : non_negative ? " must not be negative (in " + RangeText(range) + ")"
                                          : " must lie in " + RangeText(range);
  throw Error(path, LineOf(node),
              what + rule + ", not " + QuotedField(node.Scalar()) +
                  (positive || non_negative ? "" : " (a unit or sign slip?)"));
}

std::string ReadString(const YAML::Node& node, const std::string& what, const std::string& path) {
  if (!node) throw Error(path, 0, "missing " + what);
  if (!node.IsScalar()) throw Error(path, LineOf(node), what + " must be a string");
  if (!IsValidUtf8(node.Scalar())) throw Error(path, LineOf(node), what + " is not valid UTF-8");
  return node.Scalar();
}

bool ReadBool(const YAML::Node& node, const std::string& what, const std::string& path) {
  const std::string s = ReadString(node, what, path);
  if (s == "true" || s == "True" || s == "yes") return true;
  if (s == "false" || s == "False" || s == "no") return false;
  throw Error(path, LineOf(node), what + ": '" + s + "' is not true or false");
}

std::optional<double> ReadOptionalNumber(const YAML::Node& map, const std::string& key,
                                         const std::string& path) {
  const YAML::Node n = map[key];
  if (!n) return std::nullopt;
  return ReadNumber(n, "'" + key + "'", path);
}

std::string ReadSensorKind(const YAML::Node& root, const std::string& path) {
  const YAML::Node n = root["sensor"];
  if (!n) return "single";
  const std::string kind = ReadString(n, "'sensor'", path);
  if (kind != "single" && kind != "triad" && kind != "imu")
    throw Error(path, LineOf(n), "'sensor' is " + QuotedField(kind) + ": not one of single, triad, imu");
  return kind;
}

void CheckStationId(const std::string& id, const std::string& path, int line) {
  if (IsSafeStationId(id)) return;
  throw Error(path, line,
              "station id " + QuotedField(id) +
                  ": an id may hold only letters, digits and _ - + . : (it names CSV columns and files)");
}

void RequireMap(const YAML::Node& node, const std::string& what, const std::string& path) {
  if (!node || !node.IsMap()) throw Error(path, LineOf(node), what + " must be a map");
}

void CheckKeys(const YAML::Node& map, std::initializer_list<const char*> allowed,
               const std::string& what, const std::string& path) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) throw Error(path, LineOf(kv.first), "unknown key '" + key + "' in " + what);
  }
}

namespace {

// Edits (insert, delete, substitute, swap of neighbours) from a to b.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

void RefuseMisspeltSection(const std::string& key, const YAML::Node& node, const std::string& path) {
  static const char* const kSections[] = {"gyrocal_spec", "sensor", "gyro", "T_ref_C", "full_scale_deg_s",
                                          "parameters", "noise", "fit", "covariance", "ieee952", "provenance",
                                          "axes", "inter_axis_angles_deg", "scale_misalignment_matrix",
                                          "accelerometer", "imu_session", "uncertainty_budget", "test_conditions",
                                          "warnings"};
  if (key.size() > 200) return;  // no section name: carried as it is
  for (const char* known : kSections) {
    if (key == known) return;
  }
  for (const char* known : kSections)
    if (EditDistance(key, known) <= 2 && std::string(known).size() > 3)
      throw Error(path, LineOf(node),
                  "section '" + key + "': did you mean '" + known + "'? (a misspelt section would be carried "
                  "unread; an extra section of your own needs a name unlike gyrocal's)");
}

}  // namespace gyrocal
