// Tests of io/spec_io: the spec file read and written, exactly.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "io/compensate_csv.h"
#include "io/csv.h"
#include "io/data_batch_reader.h"
#include "io/decimal.h"
#include "io/number.h"
#include "calib/plan.h"
#include "io/rate_series.h"
#include "io/sha256.h"
#include "calib/spec.h"
#include "test_helpers.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "io/triad_spec_io.h"
#include "calib/triad.h"
#include "calib/output_kind.h"

namespace gyrocal {
namespace {

using testing::ExpectError;
using testing::TempDir;

const std::string kSource = GYROCAL_SOURCE_DIR;

Spec FullSpec() {
  Spec s;
  s.gyro_model = "FOG-X";
  s.gyro_serial = "SN42";
  s.T_ref_C = 22.5;
  s.full_scale_deg_s = 450;
  for (size_t i = 0; i < s.parameters.size(); ++i) {
    s.parameters[i].value = 0.1 * (i + 1) - 0.37 / 3.0;  // values that need all digits
    if (i % 2 == 0) s.parameters[i].sigma = 0.01 * (i + 1) / 7.0;
  }
  for (size_t i = 0; i < s.noise.size(); ++i) s.noise[i].value = 0.3 * (i + 1) / 3.0;
  s.provenance = ProvenanceSection{};
  s.provenance->plan = "p.yaml";
  s.provenance->data.push_back({"d.csv", "0011", 12, std::nullopt});  // a hash that reads as a number
  s.extra.emplace_back("lab_notes", R"({"operator":"A. N. Other","table":"0042","runs":3})");
  return s;
}

void ExpectSameSpec(const Spec& a, const Spec& b) {
  EXPECT_EQ(a.gyro_model, b.gyro_model);
  EXPECT_EQ(a.gyro_serial, b.gyro_serial);
  EXPECT_EQ(a.T_ref_C, b.T_ref_C);
  EXPECT_EQ(a.full_scale_deg_s, b.full_scale_deg_s);
  for (size_t i = 0; i < a.parameters.size(); ++i) {
    EXPECT_EQ(a.parameters[i].value, b.parameters[i].value) << kParams[i].key;  // bit-exact
    EXPECT_EQ(a.parameters[i].sigma, b.parameters[i].sigma) << kParams[i].key;
  }
  for (size_t i = 0; i < a.noise.size(); ++i) EXPECT_EQ(a.noise[i].value, b.noise[i].value) << kNoise[i].key;
  ASSERT_EQ(a.extra.size(), b.extra.size());
  for (size_t i = 0; i < a.extra.size(); ++i) {  // the same key and tree (3 and 3.0 alike)
    EXPECT_EQ(a.extra[i].first, b.extra[i].first);
    EXPECT_EQ(nlohmann::json::parse(a.extra[i].second), nlohmann::json::parse(b.extra[i].second));
  }
  ASSERT_EQ(a.provenance.has_value(), b.provenance.has_value());
  if (a.provenance) {
    EXPECT_EQ(a.provenance->plan, b.provenance->plan);
    ASSERT_EQ(a.provenance->data.size(), b.provenance->data.size());
    EXPECT_EQ(a.provenance->data[0].sha256, b.provenance->data[0].sha256);
    EXPECT_EQ(a.provenance->data[0].rows, b.provenance->data[0].rows);
  }
}

TEST(Spec, YamlRoundTripIsExact) {
  TempDir dir;
  const Spec s = FullSpec();
  WriteSpec(s, dir.File("s.yaml"), SpecFormat::kYaml);
  ExpectSameSpec(s, ReadSpec(dir.File("s.yaml")));
}

TEST(Spec, JsonRoundTripIsExact) {
  TempDir dir;
  const Spec s = FullSpec();
  WriteSpec(s, dir.File("s.json"), SpecFormat::kJson);
  const std::string text = testing::ReadText(dir.File("s.json"));
  EXPECT_EQ(nlohmann::json::parse(text)["parameters"]["bias_deg_h"]["value"].get<double>(),
            s.Param("bias_deg_h").value);
  ExpectSameSpec(s, ReadSpec(dir.File("s.json")));
}

// The YAML text without the entry `key` of a section (two spaces in) and
// the lines under it.
// A fitted spec (a fit section) lists every term of its model: one edited
// out read as a measured 0 (accept PASSed it, exports wrote it, a fleet's
// statistics took it). Refused by the section's line; a nominal spec may
// leave terms out.
TEST(Spec, ATermEditedOutOfAFittedSpecIsRefused) {
  TempDir dir;
  Spec s = FullSpec();
  s.fit = FitSection{};
  s.covariance = CovarianceSection{{"bias_deg_h", "g_IRA_deg_h_per_g"}, Eigen::MatrixXd::Identity(2, 2)};
  WriteSpec(s, dir.File("s.yaml"), SpecFormat::kYaml);
  const std::string text = testing::ReadText(dir.File("s.yaml"));
  ReadSpec(dir.File("s.yaml"));  // as written, it reads
  const auto without = [&](const std::string& key) { return testing::WithoutEntry(text, key); };
  const int parameters_line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + text.find("\nparameters:") + 1, '\n'));
  for (const std::string key : {"bias_deg_h", "N_deg_rt_h", "g_IRA_deg_h_per_g"}) {
    const std::string edited = dir.Write("e.yaml", without(key));
    const std::string message = testing::ErrorTextOf([&] { ReadSpec(edited); });
    EXPECT_NE(message.find("has no '" + key + "', which a fitted spec (its 'fit' section records a fit) always lists"),
              std::string::npos)
        << message;
    if (key == "bias_deg_h") EXPECT_EQ(message.rfind(edited + ":" + std::to_string(parameters_line + 1) + ":", 0), 0u) << message;
  }
  s.fit.reset(), s.covariance.reset();
  WriteSpec(s, dir.File("nominal.yaml"), SpecFormat::kYaml);
  const std::string nominal = testing::WithoutEntry(testing::ReadText(dir.File("nominal.yaml")), "bias_deg_h");
  EXPECT_EQ(ReadSpec(dir.Write("n.yaml", nominal)).Param("bias_deg_h").value, 0.0);
}

// A triad's fitted gyro is read by one gyro's reader under the file's own
// keys: a term edited out, or out of range, is named as the file names it
// (the gyro's ia angles, not theta), with its gyro and line.
TEST(Spec, ATriadGyrosTermIsNamedByTheFilesKey) {
  TempDir dir;
  TriadSpec t;
  for (int i = 0; i < kTriadAxes; ++i) {
    t.axes[i] = FullSpec();
    t.axes[i].fit = FitSection{};
  }
  DeriveTriadTerms(&t);
  WriteTriadSpec(t, dir.File("t.yaml"), SpecFormat::kYaml);
  const std::string text = testing::ReadText(dir.File("t.yaml"));
  ReadTriadSpec(dir.File("t.yaml"));  // as written, it reads
  const std::string ia = TriadKey(0, ParamIndex("theta_x_mrad"));
  ASSERT_EQ(ia.rfind("ia_", 0), 0u) << ia;
  const std::string cut = testing::ErrorTextOf(
      [&] { ReadTriadSpec(dir.Write("cut.yaml", testing::WithoutEntry(text, ia, 6))); });
  EXPECT_NE(cut.find("gyro x: 'parameters' has no '" + ia + "', which a fitted spec"), std::string::npos) << cut;
  EXPECT_EQ(cut.find("theta"), std::string::npos) << cut;
  const size_t at = text.find("\n      " + ia + ":\n        value: ");
  ASSERT_NE(at, std::string::npos) << text;
  const int line = 3 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));  // its value's
  std::string wide = text;
  const size_t value = text.find("value: ", at) + 7;
  wide.replace(value, text.find('\n', value) - value, "2000");
  ExpectError([&] { ReadTriadSpec(dir.Write("wide.yaml", wide)); }, dir.File("wide.yaml"), line,
              "gyro x: '" + ia + ".value' must lie in [-500, 500] mrad");
}

// A triad's covariance section (each gyro's block, its ia pair transformed
// from theta) was not read: written again, by Python's write_spec or any
// reader-writer, the section was gone. Read back into each gyro's block, it
// is written again as it was, and a name or a cross-gyro term the section
// cannot hold is refused by line.
TEST(Spec, ATriadsCovarianceIsReadAndWrittenAgainAsItWas) {
  TempDir dir;
  TriadSpec t;
  for (int i = 0; i < kTriadAxes; ++i) {
    Spec& g = t.axes[i];
    g.parameters[ParamIndex("theta_x_mrad")].value = 0.4 + i;
    g.parameters[ParamIndex("theta_y_mrad")].value = -1.3 + 0.5 * i;
    CovarianceSection c;
    c.parameters = {"eps_K_ppm", "theta_x_mrad", "theta_y_mrad", "bias_deg_h"};
    Eigen::MatrixXd a = Eigen::MatrixXd::Random(4, 4);
    c.matrix = a * a.transpose() + Eigen::MatrixXd::Identity(4, 4);
    for (int k = 0; k < 4; ++k) g.parameters[ParamIndex(c.parameters[k])].sigma = std::sqrt(c.matrix(k, k));
    g.covariance = c;
  }
  DeriveTriadTerms(&t);
  WriteTriadSpec(t, dir.File("a.yaml"), SpecFormat::kYaml);
  const TriadSpec back = ReadTriadSpec(dir.File("a.yaml"));
  for (int i = 0; i < kTriadAxes; ++i) {
    ASSERT_TRUE(back.axes[i].covariance) << i;
    EXPECT_EQ(back.axes[i].covariance->parameters, t.axes[i].covariance->parameters);
    EXPECT_LT((back.axes[i].covariance->matrix - t.axes[i].covariance->matrix).cwiseAbs().maxCoeff(), 1e-12) << i;
  }
  WriteTriadSpec(back, dir.File("b.yaml"), SpecFormat::kYaml);
  const nlohmann::json a = TriadSpecToJson(t)["covariance"], b = TriadSpecToJson(back)["covariance"];
  ASSERT_EQ(a["parameters"], b["parameters"]);
  for (size_t r = 0; r < a["matrix"].size(); ++r)
    for (size_t c = 0; c < a["matrix"][r].size(); ++c)
      EXPECT_NEAR(a["matrix"][r][c].get<double>(), b["matrix"][r][c].get<double>(), 1e-12) << r << " " << c;
  // Spoilt: a name no gyro has, and a term joining two gyros.
  const std::string text = testing::ReadText(dir.File("a.yaml"));
  const size_t names = text.find("parameters: [x.eps_K_ppm");
  ASSERT_NE(names, std::string::npos) << text;
  std::string bad_name = text;
  bad_name.replace(names + 13, 11, "x.eps_Q_ppm");
  const int names_line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + names, '\n'));
  ExpectError([&] { ReadTriadSpec(dir.Write("n.yaml", bad_name)); }, dir.File("n.yaml"), names_line,
              "'covariance.parameters' names 'x.eps_Q_ppm', no gyro's parameter");
  std::string cross = text;
  const size_t row = cross.find("\n    - [", names);
  const size_t last = cross.find_last_of(',', cross.find(']', row));
  cross.replace(last + 1, cross.find(']', row) - last - 1, " 0.5");
  const std::string crossed = testing::ErrorTextOf([&] { ReadTriadSpec(dir.Write("c.yaml", cross)); });
  EXPECT_EQ(crossed.rfind(dir.File("c.yaml") + ":", 0), 0u) << crossed;
  EXPECT_NE(crossed.find("'covariance' correlates x.eps_K_ppm and z."), std::string::npos) << crossed;
  EXPECT_NE(crossed.find("two gyros' parameters"), std::string::npos) << crossed;
}

// The top-level warnings list: the spec's own and its fit's WARNING notes,
// once each, through YAML and JSON; written again, the same list. A spec
// without warnings has no key; an old spec with WARNING notes only gains it.
TEST(Spec, WarningsRoundTripThroughYamlAndJson) {
  TempDir dir;
  Spec s = FullSpec();
  s.warnings = {"the noise model misses the data"};
  s.fit = FitSection{};
  s.fit->notes.push_back("WARNING: chi2/dof 2.03: the model misses the data beyond its noise");
  s.fit->notes.push_back("reference rates from the data");
  const std::vector<std::string> expected = {"the noise model misses the data",
                                             "chi2/dof 2.03: the model misses the data beyond its noise"};
  EXPECT_EQ(SpecWarnings(s), expected);
  for (SpecFormat format : {SpecFormat::kYaml, SpecFormat::kJson}) {
    const std::string path = dir.File(format == SpecFormat::kYaml ? "w.yaml" : "w.json");
    WriteSpec(s, path, format);
    const Spec back = ReadSpec(path);
    EXPECT_EQ(back.warnings, expected);
    EXPECT_EQ(SpecWarnings(back), expected);  // written again: no warning doubled
  }
  EXPECT_NE(testing::ReadText(dir.File("w.yaml"))
                .find("T_ref_C: 22.5\nfull_scale_deg_s: 450\nwarnings: [the noise model misses the data, "
                      "\"chi2/dof 2.03: the model misses the data beyond its noise\"]\nparameters:\n"),
            std::string::npos)
      << testing::ReadText(dir.File("w.yaml"));
  EXPECT_EQ(nlohmann::json::parse(testing::ReadText(dir.File("w.json")))["warnings"][1].get<std::string>(), expected[1]);
  const Spec none = FullSpec();
  EXPECT_EQ(SpecToText(none, SpecFormat::kYaml).find("warnings"), std::string::npos);
  // Refused: a warnings entry that is not a string, a warnings that is not a list.
  const std::string bad = dir.Write("bad.yaml", "gyrocal_spec: 1\nwarnings: [a, [b]]\n");
  ExpectError([&] { ReadSpec(bad); }, bad, 2, "an entry of 'warnings'");
  const std::string bad2 = dir.Write("bad2.yaml", "gyrocal_spec: 1\nwarnings: oops\n");
  ExpectError([&] { ReadSpec(bad2); }, bad2, 2, "'warnings' must be a list of strings");
}

// held_from: nominal only with held_at, on an undetermined term; another
// source is refused.
TEST(Spec, HeldFromIsReadOnAnUndeterminedTermOnly) {
  TempDir dir;
  const Spec s = ReadSpec(dir.Write(
      "h.yaml", "gyrocal_spec: 1\nparameters:\n  theta_x_mrad: {undetermined: true, held_at: 0.1, held_from: nominal}\n"));
  EXPECT_EQ(s.Param("theta_x_mrad").held_from, "nominal");
  EXPECT_EQ(s.Param("theta_x_mrad").value, 0.1);
  const std::string head = "gyrocal_spec: 1\nparameters:\n  theta_x_mrad: ";
  const std::string a = dir.Write("a.yaml", head + "{undetermined: true, held_at: 0.1, held_from: datasheet}\n");
  ExpectError([&] { ReadSpec(a); }, a, 3, "'theta_x_mrad.held_from' is 'datasheet', not nominal");
  const std::string b = dir.Write("b.yaml", head + "{undetermined: true, held_from: nominal}\n");
  ExpectError([&] { ReadSpec(b); }, b, 3, "'theta_x_mrad.held_from' needs the held_at it explains");
  const std::string c = dir.Write("c.yaml", head + "{value: 0.1, held_from: nominal}\n");
  ExpectError([&] { ReadSpec(c); }, c, 3, "'theta_x_mrad.held_from' belongs to an undetermined term only");
}

// A noise term's bound at k = 2 rides beside its 68% one, and never below it.
TEST(Spec, TheBoundAtKEquals2IsReadBesideTheUpperBound) {
  TempDir dir;
  const Spec s = ReadSpec(dir.Write(
      "k.yaml", "gyrocal_spec: 1\nnoise:\n  B_deg_h: {undetermined: true, upper_bound: 0.015, upper_bound_k2: 0.019}\n"));
  EXPECT_EQ(*s.noise[kB_deg_h].upper_bound, 0.015);
  EXPECT_EQ(*s.noise[kB_deg_h].upper_bound_k2, 0.019);
  for (const SpecFormat f : {SpecFormat::kYaml, SpecFormat::kJson}) {
    const std::string out = dir.File(f == SpecFormat::kJson ? "back.json" : "back.yaml");
    WriteSpec(s, out, f);
    EXPECT_EQ(ReadSpec(out).noise[kB_deg_h].upper_bound_k2, std::optional<double>(0.019)) << out;
  }
  const std::string head = "gyrocal_spec: 1\nnoise:\n  B_deg_h: ";
  const std::string a = dir.Write("a.yaml", head + "{undetermined: true, upper_bound: 0.015, upper_bound_k2: 0.01}\n");
  ExpectError([&] { ReadSpec(a); }, a, 3, "'B_deg_h.upper_bound_k2' is below its upper_bound (68%)");
  const std::string b = dir.Write("b.yaml", head + "{undetermined: true, upper_bound_k2: 0.02}\n");
  ExpectError([&] { ReadSpec(b); }, b, 3, "'B_deg_h.upper_bound_k2' needs the upper_bound beside it");
  const std::string c = dir.Write("c.yaml", head + "{value: 0.01, upper_bound_k2: 0.02}\n");
  ExpectError([&] { ReadSpec(c); }, c, 3, "'B_deg_h.upper_bound_k2' belongs to an undetermined term only");
}

TEST(Spec, TableIFileReadsAsThePaperSays) {
  const Spec s = ReadSpec(kSource + "/data/specs/table1_fog.yaml");
  EXPECT_EQ(s.Param("eps_K_ppm").value, 2000.0);
  EXPECT_EQ(s.Param("bias_deg_h").value, 6.0);
  EXPECT_EQ(s.Param("theta_x_mrad").value, 5.0);
  EXPECT_EQ(s.Param("theta_y_mrad").value, -5.0);
  EXPECT_FALSE(s.Param("bias_deg_h").sigma);  // nominal, not estimated
  EXPECT_EQ(s.Noise(kN_deg_rt_h), 0.6);
  EXPECT_EQ(s.Noise(kMarkovTau_s), 1000.0);
  // Model units: mrad -> rad.
  EXPECT_DOUBLE_EQ(s.Blocks().mis[kThetaX_rad], 5e-3);
}

}  // namespace
}  // namespace gyrocal
