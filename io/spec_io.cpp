#include "io/spec_io.h"

#include "io/spec_sections_json.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/finite_tree.h"
#include "calib/error.h"
#include "io/number.h"
#include "calib/units.h"
#include "io/yaml_util.h"

namespace gyrocal {

namespace {

// An uncertainty or bound of an estimate in range r: not negative, and at
// most 100 times r's largest magnitude (a poorly determined term may exceed
// the value's range, but never by a unit slip's factor).
NumberRange SpreadRange(const NumberRange& r) {
  return NumberRange{r.key, 0, 100 * std::max(std::abs(r.min), std::abs(r.max)), false, r.unit};
}

// {not_significant: true, value, sigma, bound_95, held_at}: the model uses
// held_at (0 when absent); the other numbers are the significance test's.
Estimate ReadNotSignificant(const YAML::Node& node, const std::string& key, const NumberRange& range,
                            const std::string& path, Estimate e) {
  const NumberRange spread = SpreadRange(range);
  e.not_significant = true;
  e.tested_value = ReadNumberIn(node["value"], "'" + key + ".value'", range, path);
  e.tested_sigma = ReadNumberIn(node["sigma"], "'" + key + ".sigma'", spread, path);
  e.bound_95 = ReadNumberIn(node["bound_95"], "'" + key + ".bound_95'", spread, path);
  if (node["held_at"]) e.value = ReadNumberIn(node["held_at"], "'" + key + ".held_at'", range, path);
  return e;
}

// tau_range_s: [lo, hi], 0 <= lo <= hi.
std::array<double, 2> ReadTauRange(const YAML::Node& r, const std::string& key, const std::string& path) {
  if (!r.IsSequence() || r.size() != 2) throw Error(path, LineOf(r), "'" + key + ".tau_range_s' must be [lo, hi]");
  const std::string what = "'" + key + ".tau_range_s'";
  const std::array<double, 2> tau = {ReadNumberIn(r[0], what, InputRange("tau_s"), path),
                                     ReadNumberIn(r[1], what, InputRange("tau_s"), path)};
  if (tau[0] > tau[1]) throw Error(path, LineOf(r), what + ": lo is above hi");
  return tau;
}

// held_from: where an undetermined term's held value came from; "nominal"
// is the one source a fit writes.
std::string ReadHeldFrom(const YAML::Node& node, const std::string& key, const std::string& path) {
  const std::string from = ReadString(node, "'" + key + ".held_from'", path);
  if (from != "nominal")
    throw Error(path, LineOf(node), "'" + key + ".held_from' is " + QuotedField(from) + ", not nominal");
  return from;
}

// An undetermined estimate: held_at (with held_from) and upper_bound only.
Estimate ReadUndetermined(const YAML::Node& node, const std::string& key, const NumberRange& range,
                          const std::string& path, Estimate e) {
  if (node["value"] || node["sigma"])
    throw Error(path, LineOf(node), "'" + key + "' is undetermined, so it cannot have a value or sigma");
  e.undetermined = true;
  if (node["held_at"]) e.value = ReadNumberIn(node["held_at"], "'" + key + ".held_at'", range, path);
  if (node["held_from"]) {
    if (!node["held_at"])
      throw Error(path, LineOf(node["held_from"]), "'" + key + ".held_from' needs the held_at it explains");
    e.held_from = ReadHeldFrom(node["held_from"], key, path);
  }
  if (node["upper_bound"])
    e.upper_bound = ReadNumberIn(node["upper_bound"], "'" + key + ".upper_bound'", SpreadRange(range), path);
  if (node["upper_bound_k2"]) {
    if (!e.upper_bound)
      throw Error(path, LineOf(node["upper_bound_k2"]), "'" + key + ".upper_bound_k2' needs the upper_bound beside it");
    e.upper_bound_k2 = ReadNumberIn(node["upper_bound_k2"], "'" + key + ".upper_bound_k2'", SpreadRange(range), path);
    if (*e.upper_bound_k2 < *e.upper_bound)
      throw Error(path, LineOf(node["upper_bound_k2"]),
                  "'" + key + ".upper_bound_k2' is below its upper_bound (68%): a bound at k = 2 lies above it");
  }
  return e;
}

}  // namespace

std::vector<std::string> ReadWarnings(const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) throw Error(path, LineOf(node), "'warnings' must be a list of strings");
  std::vector<std::string> out;
  for (const YAML::Node& w : node) out.push_back(ReadString(w, "an entry of 'warnings'", path));
  return out;
}

void PutWarnings(const std::vector<std::string>& warnings, nlohmann::ordered_json* j) {
  if (!warnings.empty()) (*j)["warnings"] = warnings;
}

NumberRange LoadRangeOfKey(const std::string& key) {
  const int p = ParamIndex(key);
  if (p >= 0) return ParamLoadRange(p);
  const int n = NoiseIndexOf(key);
  if (n >= 0) return NoiseLoadRange(n);
  throw std::logic_error("no load range for '" + key + "'");
}

Estimate ReadEstimate(const YAML::Node& node, const std::string& key, const std::string& path) {
  return ReadEstimate(node, key, LoadRangeOfKey(key), path);
}

Estimate ReadEstimate(const YAML::Node& node, const std::string& key, const NumberRange& range,
                      const std::string& path) {
  Estimate e;
  if (node.IsScalar()) {  // shorthand: "bias_deg_h: 6"
    e.value = ReadNumberIn(node, "'" + key + "'", range, path);
    return e;
  }
  RequireMap(node, "'" + key + "'", path);
  CheckKeys(node,
            {"value", "sigma", "undetermined", "held_at", "held_from", "upper_bound", "upper_bound_k2", "unit", "tau_range_s", "note",
             "fixed", "not_significant", "bound_95"},
            "'" + key + "'", path);
  if (node["note"]) e.note = ReadString(node["note"], "'" + key + ".note'", path);
  if (const YAML::Node r = node["tau_range_s"]) e.tau_range_s = ReadTauRange(r, key, path);
  if (node["undetermined"] && ReadBool(node["undetermined"], "'" + key + ".undetermined'", path))
    return ReadUndetermined(node, key, range, path, std::move(e));
  for (const char* k : {"upper_bound", "upper_bound_k2", "held_from"})
    if (node[k]) throw Error(path, LineOf(node[k]), "'" + key + "." + k + "' belongs to an undetermined term only");
  if (node["not_significant"] && ReadBool(node["not_significant"], "'" + key + ".not_significant'", path))
    return ReadNotSignificant(node, key, range, path, std::move(e));
  for (const char* k : {"held_at", "bound_95"})
    if (node[k])
      throw Error(path, LineOf(node[k]), "'" + key + "." + k + "' belongs to an undetermined or not_significant term only");
  if (node["fixed"]) e.fixed = ReadBool(node["fixed"], "'" + key + ".fixed'", path);
  e.value = ReadNumberIn(node["value"], "'" + key + ".value'", range, path);
  if (node["sigma"]) e.sigma = ReadNumberIn(node["sigma"], "'" + key + ".sigma'", SpreadRange(range), path);
  return e;
}

namespace {

// yaml-cpp shares aliased nodes, so a small file can name an exponential
// tree (an "alias bomb"); copying it is capped.
constexpr int64_t kMaxCarriedNodes = 1000000;
nlohmann::ordered_json YamlToJson(const YAML::Node& node, int64_t* budget, const std::string& path);

}  // namespace

nlohmann::ordered_json SectionToJson(const YAML::Node& node, const std::string& path) {
  int64_t budget = kMaxCarriedNodes;
  return YamlToJson(node, &budget, path);
}

namespace {

nlohmann::ordered_json YamlToJson(const YAML::Node& node, int64_t* budget, const std::string& path) {
  using J = nlohmann::ordered_json;
  if (--*budget < 0)
    throw Error(path, LineOf(node),
                "more than " + std::to_string(kMaxCarriedNodes) + " YAML nodes (a YAML alias bomb?): refused");
  if (node.IsMap()) {
    J j = J::object();
    for (const auto& kv : node) {
      if (!IsValidUtf8(kv.first.Scalar())) throw Error(path, LineOf(kv.first), "a key is not valid UTF-8");
      j[kv.first.Scalar()] = YamlToJson(kv.second, budget, path);
    }
    return j;
  }
  if (node.IsSequence()) {
    J j = J::array();
    for (const auto& v : node) j.push_back(YamlToJson(v, budget, path));
    return j;
  }
  if (node.IsScalar()) {
    double x;
    if (node.Tag() != "!" && ParseDouble(node.Scalar(), &x) && std::isfinite(x)) return x;
    const std::string& s = node.Scalar();
    if (!IsValidUtf8(s)) throw Error(path, LineOf(node), "a value is not valid UTF-8");
    if (node.Tag() != "!" && (s == "true" || s == "false")) return s == "true";
    return s;
  }
  return nullptr;
}

// A string that reads back as the same string: yaml-cpp quotes and escapes
// whatever YAML would read otherwise (newlines, CR, NUL, quotes, ': ', ' #',
// leading indicators); a string the readers would take for a number or a
// boolean (YamlToJson) or an empty one is quoted here.
void EmitString(YAML::Emitter& out, const std::string& s) {
  double x;
  if (ParseDouble(s, &x) || s == "true" || s == "false" || s.empty())
    out << YAML::DoubleQuoted << s;
  else
    out << s;
}

void EmitJson(YAML::Emitter& out, const nlohmann::ordered_json& j) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out << YAML::Key;
      EmitString(out, it.key());
      out << YAML::Value;
      EmitJson(out, it.value());
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    const bool flat = std::all_of(j.begin(), j.end(), [](const auto& v) { return v.is_primitive(); });
    if (flat) out << YAML::Flow;
    out << YAML::BeginSeq;
    for (const auto& v : j) EmitJson(out, v);
    out << YAML::EndSeq;
  } else if (j.is_number_float()) {
    out << FormatDouble(j.get<double>());
  } else if (j.is_number_integer()) {
    out << j.get<long long>();
  } else if (j.is_boolean()) {
    out << (j.get<bool>() ? "true" : "false");
  } else if (j.is_null()) {
    out << YAML::Null;
  } else {
    EmitString(out, j.get<std::string>());
  }
}

// The fitted spec's sections into their structs, any other top-level
// section into extra.
void ReadSections(const YAML::Node& root, const std::string& path, Spec* spec) {
  int64_t budget = kMaxCarriedNodes;
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key == "gyrocal_spec" || key == "sensor" || key == "gyro" || key == "T_ref_C" || key == "full_scale_deg_s" ||
        key == "parameters" || key == "noise")
      continue;
    if (key == "warnings") {
      spec->warnings = ReadWarnings(kv.second, path);
      continue;
    }
    RefuseMisspeltSection(key, kv.first, path);
    // A triad's or an IMU's section in one gyro's spec: its `sensor: triad`
    // line lost, never carried unread (every term would read as zero).
    if (key == "axes" || key == "inter_axis_angles_deg" || key == "accelerometer" || key == "imu_session")
      throw Error(path, LineOf(kv.first),
                  "'" + key + "' is a section of a triad's or an IMU's spec, and this spec reads as one gyro's (no "
                  "'sensor: triad'): add the sensor line, or remove the section");
    const nlohmann::ordered_json tree = YamlToJson(kv.second, &budget, path);
    try {
      if (key == "fit")
        spec->fit = FitSectionFromJson(tree);
      else if (key == "covariance")
        spec->covariance = CovarianceFromJson(tree);
      else if (key == "ieee952")
        spec->ieee952 = Ieee952FromJson(tree);
      else if (key == "provenance")
        spec->provenance = ProvenanceFromJson(tree);
      else
        spec->extra.emplace_back(key, tree.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
    } catch (const nlohmann::json::exception& e) {
      throw Error(path, LineOf(kv.second), "section '" + key + "': a value of the wrong kind (" + e.what() + ")");
    }
  }
}

// A spec whose fit section holds a fit's record (parameters_estimated, or
// its runs') was written by a fit, which writes every term of its model:
// each parameter but g-terms the model lacks, each noise term, each
// parameter its covariance names. One edited out would read as 0, a
// measured zero that accept PASSes and an export writes: refused by line.
void RefuseTermsEditedOut(const YAML::Node& root, const Spec& spec, const ParamKeys& keys, const std::string& path) {
  const YAML::Node fit = root["fit"];
  if (!fit || !fit.IsMap() || !(fit["parameters_estimated"] || fit["per_run"])) return;
  const YAML::Node p = root["parameters"], n = root["noise"];
  auto missing = [&](const YAML::Node& section, const char* name, const std::string& key, const std::string& why) {
    if (section && section[key]) return;
    throw Error(path, section ? LineOf(section) : LineOf(root["fit"]),
                "'" + std::string(name) + "' has no '" + key +
                    "', which a fitted spec (its 'fit' section records a fit) always lists" + why +
                    ": a term edited out would read as a measured 0; restore it, or fit again");
  };
  for (int k = 0; k < kFirstGParam; ++k) missing(p, "parameters", keys.KeyOf(k), "");
  for (const NoiseInfo& t : kNoise) missing(n, "noise", t.key, "");
  if (spec.covariance)
    for (const std::string& key : spec.covariance->parameters)
      if (ParamIndex(key) >= 0) missing(p, "parameters", key, " (its covariance names it)");
}

}  // namespace

Spec ReadSpec(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_spec", kSpecMajorVersion, path);
  const std::string sensor = ReadSensorKind(root, path);
  if (sensor != "single")
    throw Error(path, LineOf(root["sensor"]),
                (sensor == "triad" ? "a triad's spec" : "an IMU's spec") + (" (sensor: " + sensor) +
                    "), where one gyro's spec is wanted");
  return SpecFromYaml(root, path);
}

Spec SpecFromYaml(const YAML::Node& root, const std::string& path, const ParamKeys& keys) {
  Spec spec;
  if (const YAML::Node g = root["gyro"]) {
    RequireMap(g, "'gyro'", path);
    if (g["model"]) spec.gyro_model = ReadString(g["model"], "'gyro.model'", path);
    if (g["serial"]) spec.gyro_serial = ReadString(g["serial"], "'gyro.serial'", path);
  }
  if (root["T_ref_C"]) spec.T_ref_C = ReadNumberIn(root["T_ref_C"], "'T_ref_C'", InputRange("temperature_C"), path);
  if (root["full_scale_deg_s"])
    spec.full_scale_deg_s =
        ReadNumberIn(root["full_scale_deg_s"], "'full_scale_deg_s'", InputRange("full_scale_deg_s"), path);
  if (const YAML::Node p = root["parameters"]) {
    RequireMap(p, "'parameters'", path);
    for (const auto& kv : p) {
      const std::string key = kv.first.Scalar();
      if (key == kThermalLag.key) {
        spec.thermal_lag = ReadEstimate(
            kv.second, key, NumberRange{kThermalLag.key, 0, kThermalLag.load_max, false, kThermalLag.unit}, path);
        continue;
      }
      const int i = keys.IndexOf(key);
      if (i < 0) throw Error(path, LineOf(kv.first), "unknown parameter '" + key + "'");
      spec.parameters[i] = ReadEstimate(kv.second, key, ParamLoadRange(i), path);
    }
  }
  if (const YAML::Node n = root["noise"]) {
    RequireMap(n, "'noise'", path);
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const int i = NoiseIndexOf(key);
      if (i < 0) throw Error(path, LineOf(kv.first), "unknown noise term '" + key + "'");
      spec.noise[i] = ReadEstimate(kv.second, key, path);  // its range holds no negative value
    }
    if (spec.noise[kMarkovSigma_deg_h].value > 0 && !(spec.noise[kMarkovTau_s].value > 0))
      throw Error(path, LineOf(n), "'markov_sigma_deg_h' is set but 'markov_tau_s' is not positive");
  }
  const bool nonlinear = spec.Param("eps_K_nl2_ppm").value != 0 || spec.Param("eps_K_nl3_ppm").value != 0;
  if (nonlinear && !spec.full_scale_deg_s)
    throw Error(path, LineOf(root["parameters"]),
                "nonlinearity terms need 'full_scale_deg_s' (the rate the polynomial is scaled to)");
  ReadSections(root, path, &spec);
  RefuseTermsEditedOut(root, spec, keys, path);
  return spec;
}

nlohmann::ordered_json SpecToJson(const Spec& spec) {
  using J = nlohmann::ordered_json;
  J j = J::object();
  j["gyrocal_spec"] = 1;
  j["gyro"] = J{{"model", spec.gyro_model}, {"serial", spec.gyro_serial}};
  j["T_ref_C"] = spec.T_ref_C;
  if (spec.full_scale_deg_s) j["full_scale_deg_s"] = *spec.full_scale_deg_s;
  PutWarnings(SpecWarnings(spec), &j);  // first of what a reader meets
  J& p = j["parameters"] = J::object();
  for (size_t i = 0; i < kParams.size(); ++i)
    if (!TermAbsent(static_cast<int>(i), spec.parameters[i])) p[kParams[i].key] = EstimateToJson(spec.parameters[i]);
  if (spec.thermal_lag) p[kThermalLag.key] = EstimateToJson(*spec.thermal_lag);
  J& n = j["noise"] = J::object();
  for (size_t i = 0; i < kNoise.size(); ++i) n[kNoise[i].key] = EstimateToJson(spec.noise[i]);
  if (spec.fit) j["fit"] = FitSectionToJson(*spec.fit);
  if (spec.covariance) j["covariance"] = CovarianceToJson(*spec.covariance);
  if (spec.ieee952) j["ieee952"] = Ieee952ToJson(*spec.ieee952);
  if (spec.provenance) j["provenance"] = ProvenanceToJson(*spec.provenance);
  for (const auto& [key, text] : spec.extra) j[key] = nlohmann::ordered_json::parse(text);
  return j;
}

std::vector<ProvenanceEntry> ProvenanceEntries(const Spec& spec) {
  std::vector<ProvenanceEntry> out;
  if (!spec.provenance) return out;
  const ProvenanceSection& p = *spec.provenance;
  auto text = [&](const char* key, const std::string& value) {
    ProvenanceEntry e;
    e.key = key;
    e.text = value;
    out.push_back(e);
  };
  text("plan", p.plan);
  for (const auto& d : p.data) {
    ProvenanceEntry e;
    e.key = "data";
    e.is_data = true;
    e.file = d.file;
    e.sha256 = d.sha256;
    e.rows = d.rows;
    out.push_back(e);
  }
  if (!p.nominal.empty()) text("nominal", p.nominal);
  text("gyrocal_version", p.gyrocal_version);
  text("command", p.command);
  text("time_utc", p.time_utc);
  return out;
}

std::string JsonToYaml(const nlohmann::ordered_json& tree) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  EmitJson(out, tree);
  return std::string(out.c_str()) + "\n";
}

namespace {

// The spec as text, refused (naming path) when a number in it is NaN or inf.
std::string CheckedSpecText(const Spec& spec, SpecFormat format, const std::string& path) {
  const auto tree = SpecToJson(spec);
  RequireFiniteNumbers(tree, path);
  // Strings were checked as UTF-8 when read; replace rather than throw for
  // any built in code.
  if (format == SpecFormat::kJson) return tree.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  return JsonToYaml(tree);
}

}  // namespace

std::string SpecToText(const Spec& spec, SpecFormat format) { return CheckedSpecText(spec, format, ""); }

void WriteSpec(const Spec& spec, const std::string& path, SpecFormat format) {
  WriteFileAtomic(path, CheckedSpecText(spec, format, path));
}

}  // namespace gyrocal
