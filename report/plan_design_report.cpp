#include "report/plan_design_report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "io/plan_io.h"

namespace gyrocal {

namespace {

std::string Num(double x) {
  char t[32];
  std::snprintf(t, sizeof t, "%.4g", x == 0 ? 0.0 : x);  // never "-0"
  return t;
}

std::string Ratio(const LimitPrediction& l) { return l.sigma ? Num(l.ratio) : "undetermined"; }

std::string NeedsText(const PlanDesign& d, size_t i) {
  return d.needs_s[i] ? Num(*d.needs_s[i] / 3600) + " h" : "never (" + d.needs_why[i] + ")";
}

std::string Escaped(std::string text) {  // a | inside a Markdown table cell
  for (size_t p = text.find('|'); p != std::string::npos; p = text.find('|', p + 2)) text.insert(p, "\\");
  return text;
}

std::string LimitRow(const PlanDesign& d, size_t i) {
  const LimitPrediction& l = d.at_budget.limits[i];
  std::string row = "| " + l.limit.key + " | " + Escaped(l.limit.text) + " | " + Num(l.nominal) + " | " +
                    (l.sigma ? Num(*l.sigma) : "undetermined") + " | " + Num(l.margin) + " | " + Ratio(l) + " | " +
                    (l.decided ? "yes" : "no") + " | " + NeedsText(d, i) + " |";
  if (d.base) row += " " + Ratio(d.base->limits[i]) + " |";
  return row + "\n";
}

}  // namespace

// When every limit is decided, or which never are (their needs column
// says why): a summary that claims all while one is never decided misleads.
std::string DecidedLine(const PlanDesign& d) {
  std::string never;
  for (size_t i = 0; i < d.needs_s.size(); ++i)
    if (!d.needs_s[i]) never += (never.empty() ? "" : ", ") + d.at_budget.limits[i].limit.key;
  const std::string when = d.needs_all_s ? Num(*d.needs_all_s / 3600) + " h" : std::string("no time searched");
  if (never.empty()) return "Every limit decided at " + when;
  return "Not every limit can be decided: " + never + " never (the needs column says why)" +
         (d.needs_all_s ? "; every other limit decided at " + when : std::string());
}

std::string PlanDesignMarkdown(const PlanDesign& d, const Limits& limits, double budget_s) {
  std::string s = "# Plan design: " + limits.path + "\n\n";
  s += "Budget " + Num(budget_s / 3600) + " h; the designed plan takes " + Num(d.total_s / 3600) + " h (" +
       std::to_string(d.plan.stations.size()) + " stations). Criterion: the largest k sigma / |L - v| over the " +
       "limits, k = " + Num(limits.coverage_k) + "; a limit is decided when its ratio is below 1.\n\n";
  s += "| limit | bound | nominal | sigma | margin | ratio | decided | needs |";
  if (d.base) s += " base ratio |";
  s += d.base ? "\n|---|---|---|---|---|---|---|---|---|\n" : "\n|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < d.at_budget.limits.size(); ++i) s += LimitRow(d, i);
  s += "\n" + DecidedLine(d) + ".";
  if (d.base) s += " The base plan as given takes " + Num(d.base_total_s / 3600) + " h.";
  s += "\n\n| station | mount | rate deg/s | duration s | why |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < d.plan.stations.size(); ++i) {
    const Station& st = d.plan.stations[i];
    s += "| " + st.id + (st.allan ? " (allan)" : "") + " | " + st.mount_text + " | " + Num(st.table_rate_deg_s) +
         " | " + Num(st.duration_s) + " | " + d.reasons[i] + " |\n";
  }
  for (const std::string& n : d.notes) s += "\nNote: " + n + ".\n";
  return s;
}

std::string PlanDesignJson(const PlanDesign& d, const Limits& limits, double budget_s) {
  using J = nlohmann::ordered_json;
  J j = {{"total_h", d.total_s / 3600}, {"budget_h", budget_s / 3600},
         {"needs_all_h", d.needs_all_s ? J(*d.needs_all_s / 3600) : J()}, {"coverage_k", limits.coverage_k}};
  J never = J::array();  // the limits no time decides (needs_all_h leaves them out)
  for (size_t i = 0; i < d.needs_s.size(); ++i)
    if (!d.needs_s[i]) never.push_back(d.at_budget.limits[i].limit.key);
  j["never_decided"] = never;
  J rows = J::array();
  for (size_t i = 0; i < d.at_budget.limits.size(); ++i) {
    const LimitPrediction& l = d.at_budget.limits[i];
    J r = {{"name", l.limit.key}, {"nominal", l.nominal}, {"limit", l.limit.text},
           {"sigma", l.sigma ? J(*l.sigma) : J()}, {"margin", l.margin}, {"ratio", l.sigma ? J(l.ratio) : J()},
           {"decided", l.decided}, {"verdict", VerdictName(l.verdict)},
           {"needs_h", d.needs_s[i] ? J(*d.needs_s[i] / 3600) : J()}};
    if (!d.needs_s[i]) r["needs_why"] = d.needs_why[i];
    if (!l.why.empty()) r["why"] = l.why;
    if (d.base) r["base_ratio"] = d.base->limits[i].sigma ? J(d.base->limits[i].ratio) : J();
    rows.push_back(r);
  }
  j["limits"] = rows;
  J st = J::array();
  for (size_t i = 0; i < d.plan.stations.size(); ++i) {
    const Station& s = d.plan.stations[i];
    st.push_back({{"id", s.id}, {"mount", s.mount_text}, {"table_rate_deg_s", s.table_rate_deg_s},
                  {"duration_s", s.duration_s}, {"allan", s.allan}, {"reason", d.reasons[i]}});
  }
  j["stations"] = st;
  if (d.base) j["base_total_h"] = d.base_total_s / 3600;
  j["notes"] = d.notes;
  return j.dump(2) + "\n";
}

std::string CommentedPlanYaml(const PlanDesign& d) {
  const std::string yaml = PlanToYaml(d.plan);
  std::string out = "# Designed by gyrocal plan design: " + Num(d.total_s / 3600) + " h.\n";
  for (const std::string& note : d.notes) out += "# Note: " + note + "\n";
  size_t pos = 0, station = 0;
  while (pos < yaml.size()) {
    size_t end = yaml.find('\n', pos);
    if (end == std::string::npos) end = yaml.size() - 1;
    const std::string line = yaml.substr(pos, end - pos + 1);
    const size_t dash = line.find_first_not_of(' ');
    if (station < d.reasons.size() && dash != std::string::npos && line.compare(dash, 2, "- ") == 0 &&
        yaml.rfind("stations:", pos) != std::string::npos)
      out += std::string(dash, ' ') + "# " + d.reasons[station++] + "\n";
    out += line;
    pos = end + 1;
  }
  if (!out.empty() && out.back() != '\n') out += '\n';
  return out;
}

}  // namespace gyrocal
