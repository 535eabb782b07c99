#include "io/yaml_util.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "calib/error.h"
#include "io/number.h"

namespace gyrocal {

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, 0, "cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "malformed YAML: " + e.msg);
  }
  if (!root || root.IsNull()) throw Error(path, 0, "file is empty");
  if (!root.IsMap()) throw Error(path, LineOf(root), "expected a YAML map at the top level");
  return root;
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

}  // namespace gyrocal
