#include "io/triad_spec_io.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <set>

#include "calib/error.h"
#include "io/atomic_file.h"
#include "io/finite_tree.h"
#include "io/spec_io.h"
#include "io/spec_sections_json.h"
#include "io/yaml_util.h"

namespace gyrocal {

namespace {

using J = nlohmann::ordered_json;

const int kThetaX = ParamIndex("theta_x_mrad"), kThetaY = ParamIndex("theta_y_mrad");

// The transform of one axis's parameters (in the order `names`) into the
// triad's: identity but for theta_x, theta_y, which become ia_<IRY>, ia_<IRX>.
Eigen::MatrixXd ToTriadTransform(const Spec& s, const std::vector<std::string>& names) {
  const int n = static_cast<int>(names.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  int px = -1, py = -1;
  for (int i = 0; i < n; ++i) {
    if (names[i] == "theta_x_mrad") px = i;
    if (names[i] == "theta_y_mrad") py = i;
  }
  if (px < 0 || py < 0) return T;
  Eigen::Matrix2d jac;
  ThetaToIa_mrad({s.parameters[kThetaX].value, s.parameters[kThetaY].value}, &jac);
  T(px, px) = jac(1, 0), T(px, py) = jac(1, 1);  // ia_<IRY>
  T(py, px) = jac(0, 0), T(py, py) = jac(0, 1);  // ia_<IRX>
  return T;
}

// The axis's theta_x/theta_y estimates as its two ia estimates.
void PutIaAngles(int axis, const Spec& s, J* params) {
  const std::array<Estimate, 2> ia = IaEstimates(s);
  (*params)[TriadKey(axis, kThetaY)] = EstimateToJson(ia[0]);
  (*params)[TriadKey(axis, kThetaX)] = EstimateToJson(ia[1]);
}

J AxisToJson(int axis, const Spec& s) {
  J single = SpecToJson(s);
  J out = J::object();
  if (s.full_scale_deg_s) out["full_scale_deg_s"] = *s.full_scale_deg_s;
  J params = J::object();
  for (int k = 0; k < static_cast<int>(kParams.size()); ++k) {
    if (k == kThetaX) PutIaAngles(axis, s, &params);
    if (k == kThetaX || k == kThetaY || TermAbsent(k, s.parameters[k])) continue;
    params[TriadKey(axis, k)] = EstimateToJson(s.parameters[k]);
  }
  out["parameters"] = params;
  out["noise"] = single["noise"];
  for (const char* key : {"fit", "ieee952"})
    if (single.contains(key)) out[key] = single[key];
  if (out.contains("fit") && out["fit"].contains("per_run"))
    for (J& run : out["fit"]["per_run"]) run.erase("parameters");  // single-axis names: left out
  for (const auto& [key, text] : s.extra) out[key] = J::parse(text);
  return out;
}

// The block-diagonal covariance of every axis's estimated parameters,
// named "x.eps_K_ppm", ...
J TriadCovariance(const TriadSpec& spec) {
  std::vector<std::string> names;
  std::vector<Eigen::MatrixXd> blocks;
  for (int i = 0; i < kTriadAxes; ++i) {
    const Spec& s = spec.axes[i];
    if (!s.covariance) continue;
    const Eigen::MatrixXd T = ToTriadTransform(s, s.covariance->parameters);
    blocks.push_back(T * s.covariance->matrix * T.transpose());
    for (const std::string& n : s.covariance->parameters)
      names.push_back(std::string(kTriadAxisNames[i]) + "." + TriadKey(i, ParamIndex(n)));
  }
  CovarianceSection all;
  all.parameters = names;
  all.matrix = Eigen::MatrixXd::Zero(static_cast<int>(names.size()), static_cast<int>(names.size()));
  int at = 0;
  for (const Eigen::MatrixXd& b : blocks) {
    all.matrix.block(at, at, b.rows(), b.cols()) = b;
    at += static_cast<int>(b.rows());
  }
  return CovarianceToJson(all);
}

}  // namespace

J TriadSpecToJson(const TriadSpec& spec) {
  J j = J::object();
  j["gyrocal_spec"] = kSpecMajorVersion;
  j["sensor"] = "triad";
  j["gyro"] = J{{"model", spec.gyro_model}, {"serial", spec.gyro_serial}};
  j["T_ref_C"] = spec.T_ref_C;
  PutWarnings(TriadWarnings(spec), &j);
  J& axes = j["axes"] = J::object();
  for (int i = 0; i < kTriadAxes; ++i) axes[kTriadAxisNames[i]] = AxisToJson(i, spec.axes[i]);
  J& angles = j["inter_axis_angles_deg"] = J::object();
  const char* pairs[] = {"xy", "xz", "yz"};
  for (int p = 0; p < 3; ++p) angles[pairs[p]] = EstimateToJson(spec.inter_axis_angles_deg[p]);
  J m = J::array();
  for (int r = 0; r < 3; ++r)
    m.push_back(J::array({spec.scale_misalignment(r, 0), spec.scale_misalignment(r, 1), spec.scale_misalignment(r, 2)}));
  j["scale_misalignment_matrix"] = m;
  if (spec.axes[0].covariance) j["covariance"] = TriadCovariance(spec);
  for (const auto& [key, text] : spec.extra) j[key] = J::parse(text);
  if (spec.axes[0].provenance) j["provenance"] = SpecToJson(spec.axes[0])["provenance"];
  return j;
}

void WriteTriadSpec(const TriadSpec& spec, const std::string& path, SpecFormat format) {
  const J tree = TriadSpecToJson(spec);
  RequireFiniteNumbers(tree, path);
  WriteFileAtomic(path, format == SpecFormat::kJson
                            ? tree.dump(2, ' ', false, J::error_handler_t::replace) + "\n"
                            : JsonToYaml(tree));
}

namespace {

// Gyro `axis`'s single-axis spec from its node of the triad's file.
Spec ReadAxis(const YAML::Node& root, int axis, const std::string& path) {
  const std::string name = kTriadAxisNames[axis];
  const YAML::Node node = root["axes"][name];
  if (!node) throw Error(path, LineOf(root["axes"]), "'axes' has no gyro '" + name + "'");
  RequireMap(node, "'axes." + name + "'", path);
  // The gyro's own nodes, shared rather than cloned: a clone loses their
  // lines, and a message would point at line 1.
  YAML::Node single(YAML::NodeType::Map);
  for (const auto& kv : node)
    if (kv.first.Scalar() != "covariance" && kv.first.Scalar() != "parameters") single[kv.first.Scalar()] = kv.second;
  if (root["T_ref_C"]) single["T_ref_C"] = root["T_ref_C"];
  if (root["provenance"]) single["provenance"] = root["provenance"];  // the triad's, for each gyro
  if (const YAML::Node p = node["parameters"]) {
    RequireMap(p, "'axes." + name + ".parameters'", path);
    single["parameters"] = p;
  }
  // The gyro's own keys: its ia angles read under theta's places (and
  // range), turned into theta below.
  Spec s;
  try {
    s = SpecFromYaml(single, path, ParamKeys{axis});
  } catch (const Error& e) {  // the single gyro's reader does not know which gyro
    throw Error(e.file(), e.line(), "gyro " + name + ": " + e.problem());
  }
  const YAML::Node p = node["parameters"];
  if (p && (p[TriadKey(axis, kThetaX)] || p[TriadKey(axis, kThetaY)])) {
    const Estimate ia_x = s.parameters[kThetaY], ia_y = s.parameters[kThetaX];  // ia_<IRX> at theta_y's place
    const Eigen::Vector2d theta = IaToTheta_mrad({ia_x.value, ia_y.value});
    Estimate tx = ia_y, ty = ia_x;  // theta_x rests on ia_<IRY>, theta_y on ia_<IRX>
    tx.value = theta(0);
    ty.value = theta(1);
    s.parameters[kThetaX] = tx;
    s.parameters[kThetaY] = ty;
  }
  return s;
}

// A triad's file names x, y and z only, and either every gyro has its
// parameters or none does (a nominal of noise terms alone): a gyro without
// them beside two with them is a file damaged or cut, and would read as a
// gyro whose every term is zero.
void RefuseDamagedAxes(const YAML::Node& axes, const std::string& path) {
  int with_parameters = 0;
  for (const auto& kv : axes) {
    const std::string key = kv.first.Scalar();
    if (key != "x" && key != "y" && key != "z")
      throw Error(path, LineOf(kv.first), "'axes' has an unknown gyro '" + key + "' (a triad's are x, y and z)");
    if (kv.second.IsMap() && kv.second["parameters"]) ++with_parameters;
  }
  if (with_parameters == 0 || with_parameters == kTriadAxes) return;
  for (int i = 0; i < kTriadAxes; ++i) {
    const YAML::Node g = axes[kTriadAxisNames[i]];
    if (g && g.IsMap() && !g["parameters"])
      throw Error(path, LineOf(g), std::string("gyro ") + kTriadAxisNames[i] +
                                       " has no 'parameters' while the other gyros have theirs: the file is damaged "
                                       "or cut (its terms would read as zero)");
  }
}

// The file's scale-misalignment matrix is derived from the gyros' eps_K and
// input-axis angles, which are what is read. One that disagrees (a row
// negated or edited by hand, or a matrix given without the parameters it
// stands for) would be ignored silently: refused, naming the row.
void RefuseMatrixOtherThanDerived(const YAML::Node& m, const TriadSpec& t, const std::string& path) {
  if (!m.IsSequence() || m.size() != 3)
    throw Error(path, LineOf(m), "'scale_misalignment_matrix' must be three rows of three numbers");
  for (int i = 0; i < kTriadAxes; ++i) {
    const YAML::Node row = m[i];
    if (!row.IsSequence() || row.size() != 3)
      throw Error(path, LineOf(row), "'scale_misalignment_matrix' must be three rows of three numbers");
    for (int j = 0; j < 3; ++j) {
      const double x = ReadNumber(row[j], "'scale_misalignment_matrix'", path);
      if (std::abs(x - t.scale_misalignment(i, j)) <= 1e-9 * std::max(1.0, std::abs(x))) continue;
      throw Error(path, LineOf(row[j]),
                  std::string("'scale_misalignment_matrix' row ") + kTriadAxisNames[i] + " is not what gyro " +
                      kTriadAxisNames[i] + "'s eps_K and ia angles give (" + MessageNumber(x) + " where they give " +
                      MessageNumber(t.scale_misalignment(i, j)) +
                      "): the matrix is derived from them, and they are what is read; edit the parameters, or "
                      "remove the matrix");
    }
  }
}

// The triad's covariance section back into each gyro's block, in the
// gyro's own names (the ia pair through the inverse of the transform the
// writer applied): read, written again, the section is the same. A name
// that is no gyro's parameter, or a correlation between two gyros (each
// gyro's block is all a triad's spec holds), is refused by line.
void ReadTriadCovariance(const YAML::Node& node, const std::string& path, TriadSpec* t) {
  CovarianceSection all;
  try {
    all = CovarianceFromJson(SectionToJson(node, path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, LineOf(node), std::string("section 'covariance': a value of the wrong kind (") + e.what() + ")");
  }
  const int n = static_cast<int>(all.parameters.size());
  std::vector<int> gyro(n), param(n);
  for (int a = 0; a < n; ++a) {
    const std::string& name = all.parameters[a];
    gyro[a] = name.size() > 2 && name[1] == '.' ? static_cast<int>(std::string("xyz").find(name[0])) : -1;
    param[a] = gyro[a] >= 0 && gyro[a] < kTriadAxes ? SingleParamOfTriadKey(gyro[a], name.substr(2)) : -1;
    if (param[a] < 0)
      throw Error(path, LineOf(node["parameters"]),
                  "'covariance.parameters' names '" + name + "', no gyro's parameter (x.KEY, y.KEY or z.KEY)");
    for (int b = 0; b < a; ++b)
      if (gyro[b] != gyro[a] && (all.matrix(a, b) != 0.0 || all.matrix(b, a) != 0.0))
        throw Error(path, LineOf(node["matrix"]),
                    "'covariance' correlates " + all.parameters[b] + " and " + name +
                        ", two gyros' parameters: a triad's spec holds each gyro's block alone");
  }
  for (int i = 0; i < kTriadAxes; ++i) {
    std::vector<int> rows;
    CovarianceSection own;
    for (int a = 0; a < n; ++a)
      if (gyro[a] == i) rows.push_back(a), own.parameters.push_back(kParams[param[a]].key);
    if (rows.empty()) continue;
    const int m = static_cast<int>(rows.size());
    Eigen::MatrixXd block(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) block(a, b) = all.matrix(rows[a], rows[b]);
    const Eigen::MatrixXd T_inv = ToTriadTransform(t->axes[i], own.parameters).inverse();
    own.matrix = T_inv * block * T_inv.transpose();
    t->axes[i].covariance = own;
  }
}

}  // namespace

TriadSpec ReadTriadSpec(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  CheckVersion(root, "gyrocal_spec", kSpecMajorVersion, path);
  if (ReadSensorKind(root, path) != "triad")
    throw Error(path, LineOf(root["sensor"]), "not a triad's spec: 'sensor: triad' is missing");
  return TriadSpecFromYaml(root, path);
}

TriadSpec TriadSpecFromYaml(const YAML::Node& root, const std::string& path) {
  if (!root["axes"]) throw Error(path, 0, "missing 'axes' (x, y, z)");
  RequireMap(root["axes"], "'axes'", path);
  RefuseDamagedAxes(root["axes"], path);
  TriadSpec t;
  t.path = path;  // for the messages of what reads it (compensate)
  if (const YAML::Node g = root["gyro"]) {
    if (g["model"]) t.gyro_model = ReadString(g["model"], "'gyro.model'", path);
    if (g["serial"]) t.gyro_serial = ReadString(g["serial"], "'gyro.serial'", path);
  }
  if (root["T_ref_C"]) t.T_ref_C = ReadNumberIn(root["T_ref_C"], "'T_ref_C'", InputRange("temperature_C"), path);
  for (int i = 0; i < kTriadAxes; ++i) {
    t.axes[i] = ReadAxis(root, i, path);
    t.axes[i].gyro_model = t.gyro_model;
    t.axes[i].gyro_serial = t.gyro_serial;
  }
  DeriveTriadTerms(&t);
  if (const YAML::Node m = root["scale_misalignment_matrix"]) RefuseMatrixOtherThanDerived(m, t, path);
  if (const YAML::Node c = root["covariance"]) ReadTriadCovariance(c, path, &t);
  const char* pairs[] = {"xy", "xz", "yz"};
  if (const YAML::Node a = root["inter_axis_angles_deg"])
    for (int p = 0; p < 3; ++p)
      if (a[pairs[p]])
        t.inter_axis_angles_deg[p] = ReadEstimate(a[pairs[p]], std::string("inter_axis_angles_deg.") + pairs[p],
                                                  InputRange("inter_axis_angle_deg"), path);
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    static const std::set<std::string> kKnown = {"gyrocal_spec", "sensor", "gyro", "T_ref_C", "axes",
                                                 "inter_axis_angles_deg", "scale_misalignment_matrix",
                                                 "covariance", "provenance"};
    if (key == "warnings") t.warnings = ReadWarnings(kv.second, path);
    if (kKnown.count(key) || key == "warnings") continue;
    RefuseMisspeltSection(key, kv.first, path);
    t.extra.emplace_back(key, SectionToJson(kv.second, path).dump());
  }
  return t;
}


}  // namespace gyrocal
