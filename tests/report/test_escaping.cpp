// Hostile strings (line breaks, quotes, markup, NUL, a 1 MB name) through
// the real writers of report/: each output parses back to the same string,
// and no string ends its literal, its line or its table cell.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>

#include "calib/accept.h"
#include "report/acceptance_report.h"
#include "report/allan_plot.h"
#include "report/escape.h"
#include "report/export.h"
#include "report/import_summary.h"
#include "report/plan_check_table.h"
#include "report/spec_sheet.h"
#include "report/svg_plot.h"
#include "test_helpers.h"

namespace gyrocal {
namespace {

const std::string kInjected = "INJECTED";

// Each one alone after a name, then all of them in one string; every one is
// followed by a line that would be code, a key or a table row if let out.
std::vector<std::string> Hostile() {
  std::vector<std::string> v;
  for (const std::string& c : std::vector<std::string>{"\n", "\r", "\r\n", "'", "\"", "%", ";", "#", ":", "\\",
                                                      std::string(1, '\0'), "|", "<", "`", "]", "\x1b[2J", "\x7f",
                                                      "\xc2\x85", "\xe2\x80\xa8", "\xe2\x80\xa9"})
    v.push_back("FOG" + c + kInjected + ": 1");
  v.push_back("a'); system('rm -rf ~'); x=('\n" + kInjected + "=1; system('touch pwned')\n%{\n");
  v.push_back("x\"\nrostopic: /evil\n" + kInjected + ": [1, 2]\n# \"");
  v.push_back("| a | b |\n|---|---|\n" + kInjected + " | c |");
  v.push_back("<script>alert(1)</script>&amp;'\"");
  v.push_back("");
  v.push_back("' \" \\ % ; # : | < > & ` * _ [ ] ~ \t\n\r" + std::string(1, '\0') + kInjected);
  return v;
}

std::string Megabyte() { return std::string(1 << 20, 'n') + "\n" + kInjected + "|'\"\\"; }

bool AnyLineStartsWith(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0 || (!line.empty() && line.find(prefix) == line.find_first_not_of(" \t")))
      return true;
  return false;
}

// No byte a YAML 1.1 reader (PyYAML, Kalibr's) refuses or takes as a line
// break: C0 but LF, DEL, NEL, U+2028, U+2029.
bool OnlyPrintable(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\n') || c == 0x7f) return false;
    if (text.compare(i, 2, "\xc2\x85") == 0 || text.compare(i, 3, "\xe2\x80\xa8") == 0 ||
        text.compare(i, 3, "\xe2\x80\xa9") == 0)
      return false;
  }
  return true;
}

// --- the escaping functions, against hand-written expectations -----------

TEST(Escape, EachFormatByHand) {
  EXPECT_EQ(YamlQuoted("a\"b\\c\nd\te\r\x01" + std::string(1, '\0') + "\xc2\x85\xe2\x80\xa8"),
            "\"a\\\"b\\\\c\\nd\\te\\r\\x01\\0\\x85\\u2028\"");
  EXPECT_EQ(MatlabString("it's"), "'it''s'");
  EXPECT_EQ(MatlabString(""), "''");
  EXPECT_EQ(MatlabString("a\nb"), "['a' char(10) 'b']");
  EXPECT_EQ(MatlabString("\r\n"), "[char(13) char(10)]");
  EXPECT_EQ(MatlabString("x\xff"), "'x\xef\xbf\xbd'");  // an invalid byte: U+FFFD
  EXPECT_EQ(MarkdownText("a|b\nc*d_e<f>&`\\#~[x]"), "a\\|b c\\*d\\_e\\<f\\>\\&\\`\\\\\\#\\~\\[x\\]");
  EXPECT_EQ(MarkdownCode("a|b"), "`a|b`");
  EXPECT_EQ(MarkdownCode("a|b", true), "`a\\|b`");
  EXPECT_EQ(MarkdownCode("a``b`"), "``` a``b` ```");
  EXPECT_EQ(MarkdownCode("x\ny"), "`x y`");
  EXPECT_EQ(XmlEscape("<a href='x'>&\"\x01\n"), "&lt;a href=&#39;x&#39;&gt;&amp;&quot;\xef\xbf\xbd\n");
  EXPECT_EQ(XmlEscape("\xc3\xa9\xed\xa0\x80"), "\xc3\xa9\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");  // a surrogate
  EXPECT_EQ(GnuplotString("a'b\"c\n`x`"), "'a''b\"c `x`'");
  EXPECT_EQ(PlainText("a\x1b[2Jb\nc"), "a\xef\xbf\xbd[2Jb c");
  EXPECT_EQ(JsonText(nlohmann::ordered_json("a\n\"\xff"), -1), "\"a\\n\\\"\xef\xbf\xbd\"\n");
}

// What yaml-cpp reads back from a quoted scalar: the string itself (valid
// UTF-8), for every hostile one and the 1 MB name.
TEST(Escape, YamlQuotedReadsBack) {
  auto strings = Hostile();
  strings.push_back(Megabyte());
  strings.push_back("\xc3\xa9t\xc3\xa9 \xf0\x9f\x9b\xb0 \xef\xbb\xbf");
  for (const std::string& s : strings) {
    const std::string q = YamlQuoted(s);
    EXPECT_TRUE(OnlyPrintable(q)) << q;
    EXPECT_EQ(YAML::Load("k: " + q)["k"].as<std::string>(), s);
  }
}

// A MATLAB char expression ('...' with '', char(N), [a b]) evaluated here;
// nullopt unless the whole of `text` from `*at` up to `stop` is one.
std::optional<std::string> MatlabEval(const std::string& text, size_t* at) {
  auto item = [&](std::string* out) {
    if (text.compare(*at, 5, "char(") == 0) {
      const size_t close = text.find(')', *at);
      const unsigned long cp = std::stoul(text.substr(*at + 5, close - *at - 5));
      if (cp >= 0x80) {  // the few non-ASCII controls the writer emits: C1, U+2028, U+2029
        if (cp < 0x800) {
          *out += static_cast<char>(0xC0 | (cp >> 6));
        } else {
          *out += static_cast<char>(0xE0 | (cp >> 12));
          *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        }
        *out += static_cast<char>(0x80 | (cp & 0x3F));
      } else {
        *out += static_cast<char>(cp);
      }
      *at = close + 1;
      return true;
    }
    if (text[*at] != '\'') return false;
    for (++*at; *at < text.size(); ++*at) {
      if (text[*at] == '\n') return false;  // a literal never spans lines
      if (text[*at] != '\'') {
        *out += text[*at];
      } else if (text.compare(*at, 2, "''") == 0) {
        *out += '\'';
        ++*at;
      } else {
        ++*at;
        return true;
      }
    }
    return false;
  };
  std::string out;
  if (text[*at] != '[') return item(&out) ? std::optional<std::string>(out) : std::nullopt;
  for (++*at;; ++*at) {
    if (!item(&out)) return std::nullopt;
    if (text[*at] == ']') break;
    if (text[*at] != ' ') return std::nullopt;
  }
  ++*at;
  return out;
}

TEST(Escape, MatlabStringEvaluatesBack) {
  auto strings = Hostile();
  strings.push_back(Megabyte());
  for (const std::string& s : strings) {
    const std::string m = MatlabString(s);
    EXPECT_EQ(m.find('\n'), std::string::npos);
    EXPECT_EQ(m.find('\r'), std::string::npos);
    size_t at = 0;
    EXPECT_EQ(MatlabEval(m, &at), s) << m;
    EXPECT_EQ(at, m.size()) << m;
  }
}

// --- the exporters --------------------------------------------------------

Spec SampleSpec(const std::string& model, const std::string& serial) {
  Spec s;
  s.gyro_model = model;
  s.gyro_serial = serial;
  s.Param("bias_deg_h").value = 6.0;
  s.Param("theta_x_mrad").value = 1;
  s.Param("theta_y_mrad").value = -1;
  s.noise[kN_deg_rt_h].value = 0.6;
  s.noise[kK_deg_h_rt_h].value = 0.5;
  s.noise[kB_deg_h].value = 0.05;
  return s;
}

TriadSpec SampleTriad(const std::string& model) {
  TriadSpec t;
  t.gyro_model = model;
  for (int i = 0; i < 3; ++i) {
    t.axes[i] = SampleSpec(model, "");
    t.axes[i].Param("bias_deg_h").value = i + 1.0;
  }
  return t;
}

// The quoted YAML scalar a comment line holds after `after`, read back.
std::string QuotedInComment(const std::string& text, const std::string& after) {
  const size_t at = text.find(after);
  EXPECT_NE(at, std::string::npos) << after;
  if (at == std::string::npos) return "";
  size_t end = at + after.size() + 1;
  while (end < text.size() && text[end] != '"') end += text[end] == '\\' ? 2 : 1;
  return YAML::Load(text.substr(at + after.size(), end + 1 - at - after.size())).as<std::string>();
}

void ExpectKalibrKeys(const std::string& y, const std::set<std::string>& keys, const std::string& rostopic) {
  EXPECT_TRUE(OnlyPrintable(y));
  EXPECT_FALSE(AnyLineStartsWith(y, kInjected));
  const YAML::Node n = YAML::Load(y);
  std::set<std::string> got;
  for (const auto& kv : n) got.insert(kv.first.as<std::string>());
  EXPECT_EQ(got, keys);
  EXPECT_EQ(n["rostopic"].as<std::string>(), rostopic);
}

TEST(EscapeExport, KalibrReadsBackEveryHostileString) {
  auto strings = Hostile();
  strings.push_back(Megabyte());
  const std::set<std::string> single = {"rostopic", "update_rate", "gyroscope_noise_density", "gyroscope_random_walk",
                                        "accelerometer_noise_density", "accelerometer_random_walk"};
  const std::set<std::string> triad = {"rostopic", "update_rate", "gyroscope_noise_density", "gyroscope_random_walk",
                                       "accelerometer_noise_density", "accelerometer_random_walk", "model",
                                       "gyroscopes"};
  for (const std::string& s : strings) {
    ExportOptions o;
    o.update_rate_hz = 200;
    o.rostopic = s;
    o.accel_noise_density = 2e-3;  // Kalibr requires them, and a gyro's or a triad's spec does not hold them
    o.accel_random_walk = 3e-4;
    const std::string y = ExportSpec(SampleSpec(s, s + "2"), s + ".yaml", ExportFormat::kKalibr, o);
    ExpectKalibrKeys(y, single, s);
    EXPECT_EQ(QuotedInComment(y, "# gyro: model "), s);
    EXPECT_EQ(QuotedInComment(y, ", serial "), s + "2");
    EXPECT_EQ(QuotedInComment(y, "from gyrocal spec "), s + ".yaml");
    const std::string t = ExportTriadSpec(SampleTriad(s), s, ExportFormat::kKalibr, o);
    ExpectKalibrKeys(t, triad, s);
    EXPECT_EQ(QuotedInComment(t, "from gyrocal triad spec "), s);
  }
}

// Kalibr's own YAML reader (PyYAML) reads the same keys and rostopic.
TEST(EscapeExport, KalibrReadsBackInPyYaml) {
  if (std::system("python3 -c 'import yaml' 2>/dev/null") != 0) GTEST_SKIP() << "python3-yaml missing";
  testing::TempDir dir;
  const std::string s = Hostile()[Hostile().size() - 1] + "\xc2\x85\xe2\x80\xa8" + kInjected + ": 2";
  ExportOptions o;
  o.update_rate_hz = 100;
  o.rostopic = s;
  o.accel_noise_density = 2e-3, o.accel_random_walk = 3e-4;
  const std::string y = dir.Write("k.yaml", ExportSpec(SampleSpec(s, s), s, ExportFormat::kKalibr, o));
  const std::string cmd = "python3 -c \"import yaml,sys; d=yaml.safe_load(open(sys.argv[1],encoding='utf-8')); "
                          "open(sys.argv[2],'w',encoding='utf-8',newline='').write(' '.join(sorted(d))+'|'+d['rostopic'])\" " +
                          y + " " + dir.File("out.txt");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(testing::ReadText(dir.File("out.txt")),
            "accelerometer_noise_density accelerometer_random_walk gyroscope_noise_density gyroscope_random_walk "
            "rostopic update_rate|" + s);
}

// Every line of the script is a comment or the gyroparams call; the model,
// serial and path are each one literal that evaluates to themselves.
void ExpectMatlabScript(const std::string& m) {
  std::istringstream in(m);
  for (std::string line; std::getline(in, line);) {
    EXPECT_EQ(line.find('\r'), std::string::npos);
    EXPECT_NE(line, "%{");  // would open a block comment
    if (line[0] == '%') continue;
    EXPECT_TRUE(line.rfind("params = gyroparams( ...", 0) == 0 || line.rfind("    '", 0) == 0) << line;
    EXPECT_EQ(line.find("system"), std::string::npos) << line;
    EXPECT_EQ(line.find(kInjected), std::string::npos) << line;
  }
}

std::string LiteralAfter(const std::string& m, const std::string& after) {
  size_t at = m.find(after);
  EXPECT_NE(at, std::string::npos) << after;
  if (at == std::string::npos) return "";
  at += after.size();
  return MatlabEval(m, &at).value_or("(not one literal)");
}

TEST(EscapeExport, MatlabHoldsEachStringInOneLiteral) {
  auto strings = Hostile();
  strings.push_back(Megabyte());
  for (const std::string& s : strings) {
    const std::string m = ExportSpec(SampleSpec(s, s + "'"), s + ".yaml", ExportFormat::kMatlab, {});
    ExpectMatlabScript(m);
    EXPECT_EQ(LiteralAfter(m, "% gyro: model "), s);
    EXPECT_EQ(LiteralAfter(m, ", serial "), s + "'");
    EXPECT_EQ(LiteralAfter(m, " from gyrocal spec "), s + ".yaml");
    const std::string t = ExportTriadSpec(SampleTriad(s), s, ExportFormat::kMatlab, {});
    ExpectMatlabScript(t);
    EXPECT_EQ(LiteralAfter(t, "from gyrocal triad spec "), s);
  }
}

TEST(EscapeExport, JsonReadsBack) {
  for (const std::string& s : Hostile()) {
    const auto j = nlohmann::json::parse(ExportSpec(SampleSpec(s, s), "p", ExportFormat::kJson, {}));
    EXPECT_EQ(j["gyro"]["model"], s);
    const auto t = nlohmann::json::parse(ExportTriadSpec(SampleTriad(s), "p", ExportFormat::kJson, {}));
    EXPECT_EQ(t["gyro"]["model"], s);
  }
}

TEST(EscapeExport, KalibrRefusesANumberItCannotWrite) {
  for (double bad : {double{INFINITY}, double{NAN}, -1.0, 0.0}) {
    ExportOptions o;
    o.update_rate_hz = bad;
    EXPECT_THROW(ExportSpec(SampleSpec("m", "s"), "p", ExportFormat::kKalibr, o), Error) << bad;
    o.update_rate_hz = 100;
    o.accel_noise_density = bad;
    EXPECT_THROW(ExportTriadSpec(SampleTriad("m"), "p", ExportFormat::kKalibr, o), Error) << bad;
  }
}

// --- Markdown tables --------------------------------------------------------

// No < that opens HTML: each one outside a code span has its backslash.
bool NoRawHtml(const std::string& md) {
  for (size_t i = 0; i < md.size(); ++i) {
    if (md[i] == '\\') {
      ++i;
    } else if (md[i] == '`') {  // a code span: to the next run of as many backticks
      const size_t n = md.find_first_not_of('`', i) - i;
      size_t close = md.find(std::string(n, '`'), i + n);
      while (close != std::string::npos && md.find_first_not_of('`', close) - close != n)
        close = md.find(std::string(n, '`'), md.find_first_not_of('`', close));
      if (close == std::string::npos) return false;  // an unclosed span: not what the writers make
      i = close + n - 1;
    } else if (md[i] == '<') {
      return false;
    }
  }
  return true;
}

// The cells of a table row: its | that no backslash escapes, less one.
int Cells(const std::string& row) {
  int pipes = 0;
  for (size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\') ++i;
    else if (row[i] == '|') ++pipes;
  }
  return pipes - 1;
}

// Every line of the table that starts at `head` has its column count, and
// the table has `rows` rows under its head and rule.
void ExpectTable(const std::string& md, const std::string& head, int columns, int rows) {
  const size_t at = md.find(head);
  ASSERT_NE(at, std::string::npos) << head;
  std::istringstream in(md.substr(at));
  int n = 0;
  for (std::string line; std::getline(in, line) && !line.empty(); ++n) EXPECT_EQ(Cells(line), columns) << line;
  EXPECT_EQ(n, rows + 2);
}

TEST(EscapeMarkdown, AcceptanceReportKeepsItsTable) {
  auto strings = Hostile();
  strings.push_back(Megabyte());
  for (const std::string& s : strings) {
    Spec spec = SampleSpec(s, s);
    spec.Param("bias_deg_h").sigma = 0.5;
    spec.provenance = ProvenanceSection{};
    spec.provenance->plan = s;
    spec.provenance->command = s;
    spec.provenance->data.push_back({s, s, 7, std::nullopt});
    Limits limits;
    limits.path = s;
    for (const char* key : {"bias_deg_h", "N_deg_rt_h"}) {
      Limit l;
      l.key = key;
      l.text = s;
      l.hi = 10;
      limits.limits.push_back(l);
    }
    const std::string md = AcceptanceReport(spec, s, limits, Judge(spec, limits));
    ExpectTable(md, "| quantity |", 9, 2);
    EXPECT_FALSE(AnyLineStartsWith(md, kInjected));
    EXPECT_TRUE(NoRawHtml(md));
    EXPECT_EQ(md.find('\0'), std::string::npos);
    EXPECT_EQ(md.find('\r'), std::string::npos);
    EXPECT_EQ(md.find("\n\n## Provenance"), md.find("\n## Provenance") - 1);
  }
}

TEST(EscapeMarkdown, ImportSummaryKeepsItsTable) {
  for (const std::string& s : Hostile()) {
    Plan plan;
    plan.path = plan.name = s;
    ImportResult r;
    r.logs.resize(1);
    r.logs[0].path = s;
    r.time_offset_s = {0.0};
    for (int i = 0; i < 2; ++i) {
      Station st;
      st.id = s + std::to_string(i);
      plan.stations.push_back(st);
      ImportedStation is;
      is.station = i;
      is.samples = 10;
      r.stations.push_back(is);
    }
    r.unmatched.push_back({0, Plateau{}});
    const std::string md = ImportSummaryMarkdown(plan, r);
    ExpectTable(md, "| station |", 8, 2);
    EXPECT_FALSE(AnyLineStartsWith(md, kInjected));
    EXPECT_TRUE(NoRawHtml(md));
    const std::string text = ImportSummaryText(plan, r);
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);  // head, two stations, the plateau left out
    EXPECT_FALSE(AnyLineStartsWith(text, kInjected));
  }
}

// The plan check's console table: an equipment name or a station id keeps
// to its line, however long.
TEST(EscapeMarkdown, PlanCheckTableKeepsItsLines) {
  auto strings = Hostile();
  strings.push_back(Megabyte());
  for (const std::string& s : strings) {
    PlanCheck c;
    c.sigma_all_terms[0] = 1.0;
    c.sigma[0] = 1.0;
    c.sigma_combined[0] = 2.0;
    BudgetTerm t;
    t.name = s;
    t.u = 0.1;
    c.equipment.push_back(t);
    c.noise.emplace();
    for (Estimate& e : *c.noise) e.undetermined = true;
    (*c.noise)[kN_deg_rt_h] = Estimate{};
    (*c.noise)[kN_deg_rt_h].value = 0.1;
    (*c.noise)[kN_deg_rt_h].sigma = 0.01;
    c.noise_station = s;
    c.noise_reach = {s};
    const std::string text = PlanCheckTable(c);
    EXPECT_FALSE(AnyLineStartsWith(text, kInjected));
    EXPECT_EQ(text.back(), '\n');
    for (const char* line : {"noise: N_deg_rt_h = 0.1 +/- 0.01 deg/sqrt(h) from station ", "(type B): "})
      EXPECT_NE(text.find(line + PlainText(s)), std::string::npos) << line;
    const auto j = nlohmann::json::parse(PlanCheckJson(c, s, s));
    EXPECT_EQ(j["noise"]["station"], s);
  }
}

// --- HTML, SVG, gnuplot ---------------------------------------------------

bool XmlSafe(const std::string& text) {
  for (unsigned char c : text)
    if ((c < 0x20 && c != '\n' && c != '\t' && c != '\r') || c == 0x7f) return false;
  return true;
}

TEST(EscapeHtml, SheetAndChartsHoldNoMarkupOfAName) {
  for (const std::string& s : Hostile()) {
    Spec spec = SampleSpec(s, s);
    spec.provenance = ProvenanceSection{};
    spec.provenance->plan = s;
    spec.provenance->data.push_back({s, "<b>" + s, 7, std::nullopt});
    const std::string html = SpecSheetHtml(spec, s, nullptr);
    EXPECT_EQ(html.find("<script"), std::string::npos);
    EXPECT_EQ(html.find("<b>"), std::string::npos);
    EXPECT_TRUE(XmlSafe(html));
    SvgChart chart;
    chart.title = chart.x_label = chart.y_label = s;
    SvgSeries series;
    series.label = s;
    series.x = {1, 2};
    series.y = {1, 2};
    chart.series.push_back(series);
    chart.bands.push_back({1, 2, s});
    const std::string svg = chart.Render();
    EXPECT_EQ(svg.find("<script"), std::string::npos);
    EXPECT_TRUE(XmlSafe(svg));
    size_t open = 0, close = 0;
    for (size_t at = svg.find("<text"); at != std::string::npos; at = svg.find("<text", at + 1)) ++open;
    for (size_t at = svg.find("</text>"); at != std::string::npos; at = svg.find("</text>", at + 1)) ++close;
    EXPECT_EQ(open, close);
    for (size_t at = svg.find('<'); at != std::string::npos; at = svg.find('<', at + 1))
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(svg[at + 1])) || svg[at + 1] == '/') << svg.substr(at, 20);
  }
}

// A title that would run a shell command in gnuplot's script, were it not
// one single-quoted string.
TEST(EscapeGnuplot, AllanPlotTitleRunsNothing) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot missing";
  testing::TempDir dir;
  const std::string mark = dir.File("pwned");
  std::vector<AdevPoint> adev;
  for (double tau : {1.0, 10.0, 100.0}) {
    AdevPoint p;
    p.tau_s = tau;
    p.adev = 1 / std::sqrt(tau);
    p.adev_lo = 0.9 * p.adev;
    p.adev_hi = 1.1 * p.adev;
    adev.push_back(p);
  }
  NoiseFitResult fit;
  fit.fitted_tau_range_s = {1.0, 100.0};
  for (const std::string& title : {"x\" noenhanced\nsystem \"touch " + mark + "\"\nset title \"y",
                                   "x' noenhanced\nsystem 'touch " + mark + "'\nset title 'y",
                                   "`touch " + mark + "` @x"}) {
    std::string why;
    EXPECT_TRUE(PlotAllan(adev, 1.0, fit, title, dir.File("plot.svg"), &why)) << why;
    EXPECT_FALSE(std::filesystem::exists(mark)) << title;
  }
}

}  // namespace
}  // namespace gyrocal
