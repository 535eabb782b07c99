#include "cli.h"

#include "calib/triad.h"
#include "gyrocal/version.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <map>
#include <iostream>
#include <sstream>

#include "calib/error.h"
#include "calib/plan.h"
#include "calib/time_checks.h"
#include "calib/observations.h"
#include "io/atomic_file.h"
#include "io/number.h"
#include "io/plan_io.h"
#include "io/spec_io.h"
#include "pipeline/fit_files.h"

namespace gyrocal::cli {

namespace {

constexpr const char* kEarliestTestDate = "1950-01-01";

// A test is never dated after the fit of its data: a date past tomorrow (UTC;
// a local date may run a day ahead) is a typo such as 9999-12-31 or 2062.
void RefuseFutureDate(const std::string& option, const std::string& date) {
  const std::time_t tomorrow = std::time(nullptr) + 86400;
  char buf[16];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&tomorrow));
  if (date.substr(0, 10) > buf)
    throw Error(option + ": " + QuotedField(date) + " is after today (" + NowUtc().substr(0, 10) +
                "): a test is dated when it ran; nothing written");
  if (date.substr(0, 10) < kEarliestTestDate)
    throw Error(option + ": " + QuotedField(date) + " is before " + kEarliestTestDate +
                ": a typo (0000-01-01, a year of two digits?); nothing written");
}

// A serial, model or lot prints on one line of a table, a sheet and a chart,
// and names one unit: "D003 " would be a second unit beside "D003".
void RefuseControlCharacters(const std::string& name, const std::string& value) {
  const std::string problem = UnitNameProblem(value);
  if (!problem.empty()) throw Error("--" + name + " " + QuotedField(value) + ": " + problem + "; nothing written");
}

}  // namespace

bool ParseOptions(int argc, char** argv, const std::string& usage, const po::options_description& desc,
                  po::variables_map* vm) {
  po::options_description all(desc);
  all.add_options()("help,h", "show this help");
  if (desc.find_nothrow("plan", false))
    all.add_options()("max-samples", po::value<double>(&PlanMaxSamples())->default_value(kDefaultMaxSamples, "2e9"),
                      "refuse a plan that implies more samples than this (its memory and time)");
  po::store(po::command_line_parser(argc, argv).options(all).run(), *vm);
  if (vm->count("help")) {
    std::cout << "usage: " << usage << "\n\n" << all << "\n";
    return false;
  }
  po::notify(*vm);
  const std::vector<NamedPath> outputs = NamedPaths(*vm, {"out", "report", "plot", "spec-out"});
  const std::vector<NamedPath> inputs =
      NamedPaths(*vm, {"plan", "data", "in", "spec", "limits", "nominal", "reference", "allan", "equipment", "base",
                       "jobs", "db"});
  // An empty name is an unset variable in a script: never taken as "not given".
  for (const auto* paths : {&outputs, &inputs})
    for (const NamedPath& p : *paths)
      if (p.path.empty()) throw Error(p.option + ": an empty file name (an unset variable?); nothing written");
  RefuseOutputsThatAreInputs(outputs, inputs);
  // NaN would compare false with every plan's size: no limit at all.
  if (!(PlanMaxSamples() >= 1))
    throw Error("--max-samples: " + MessageNumber(PlanMaxSamples()) + " is not a number of samples (1 or more)");
  if (vm->count("test-date") && !IsIsoDate((*vm)["test-date"].as<std::string>()))
    throw Error("--test-date: " + QuotedField((*vm)["test-date"].as<std::string>()) +
                " is not a date as ISO 8601 writes it (2026-12-14, or 2026-12-14T09:30:00Z); nothing written");
  if (vm->count("test-date")) RefuseFutureDate("--test-date", (*vm)["test-date"].as<std::string>());
  for (const char* name : {"serial", "model", "lot"})
    if (vm->count(name) && desc.find_nothrow(name, false)) RefuseControlCharacters(name, (*vm)[name].as<std::string>());
  return true;
}

namespace {

// The file a --db URL names (sqlite:PATH, sqlite://PATH or a plain path), so
// that no output lands on the registry; a server's URL names none ("").
std::string DbFile(const std::string& url) {
  if (url.rfind("postgres", 0) == 0) return "";
  if (url.rfind("sqlite:", 0) != 0) return url;
  const std::string path = url.substr(7);
  return path.rfind("//", 0) == 0 ? path.substr(2) : path;
}

}  // namespace

std::vector<NamedPath> NamedPaths(const po::variables_map& vm, const std::vector<std::string>& names) {
  std::vector<NamedPath> paths;
  for (const std::string& name : names) {
    if (!vm.count(name)) continue;
    const boost::any& v = vm[name].value();
    if (const auto* one = boost::any_cast<std::string>(&v)) {
      if (name == "db") {
        if (!DbFile(*one).empty()) paths.push_back({"--db", DbFile(*one)});
        continue;
      }
      paths.push_back({"--" + name, *one});
    }
    if (const auto* many = boost::any_cast<std::vector<std::string>>(&v))
      for (const std::string& p : *many) paths.push_back({"--" + name, p});
  }
  return paths;
}

double& PlanMaxSamples() {
  static double max_samples = kDefaultMaxSamples;
  return max_samples;
}

Plan ReadCommandPlan(const std::string& path) { return ReadPlan(path, PlanMaxSamples()); }

namespace {
std::vector<std::string>& WrittenLines() {
  static std::vector<std::string> lines;
  return lines;
}
}  // namespace

void SayWritten(const char* format, ...) {
  char buf[4096];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  WrittenLines().push_back(buf);
}

void PrintWritten() {
  for (const std::string& line : WrittenLines()) std::fputs(line.c_str(), stderr);
  WrittenLines().clear();
}

namespace {
std::vector<std::function<void()>>& AfterWork() {
  static std::vector<std::function<void()>> work;
  return work;
}
}  // namespace

int NotConverged(const std::string& where, const std::string& solver_report) {
  std::fprintf(stderr, "gyrocal: %s: the fit did not converge: %s; nothing written\n", where.c_str(),
               solver_report.c_str());
  return 1;
}

void AfterOutputs(std::function<void()> work) { AfterWork().push_back(std::move(work)); }

void RunAfterOutputs() {
  std::vector<std::function<void()>> work;
  work.swap(AfterWork());
  for (const auto& w : work) w();
}

void TermOptions::AddTo(po::options_description* desc) {
  desc->add_options()
      ("fix", po::value(&fix)->composing(),
       "NAME[=VALUE]: hold this parameter at VALUE (file units; default its nominal value, 0 without one); "
       "repeatable")
      ("free", po::value(&free)->composing(),
       "NAME: always estimate this optional term, whether or not the data show it; repeatable");
}

std::array<TermSettings, 3> TermOptions::MergedTriad(const Plan& plan) const {
  return MergedTriadTerms(plan, fix, free);
}

TermSettings TermOptions::Merged(const Plan& plan) const { return MergedTerms(plan, fix, free); }

std::string ProvenanceLine(int argc, char** argv, const std::vector<std::string>& left_out) {
  std::string s = "gyrocal " GYROCAL_VERSION;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(left_out.begin(), left_out.end(), name) != left_out.end()) {
      if (arg.find('=') == std::string::npos) ++i;  // and its value
      continue;
    }
    s += " " + arg;
  }
  // The line heads CSV files as a comment: a newline in a path must not end it.
  std::string one_line;
  for (const char c : s) {
    if (c == '\n') one_line += "\\n";
    else if (c == '\r') one_line += "\\r";
    else if (static_cast<unsigned char>(c) < 0x20 && c != '\t') one_line += '?';
    else one_line += c;
  }
  return one_line;
}

void ParseTauChoice(const std::string& text, TauSpacing* spacing, std::vector<double>* list_s) {
  list_s->clear();
  if (text == "octave" || text == "decade" || text == "all") {
    *spacing = text == "octave" ? TauSpacing::kOctave : text == "decade" ? TauSpacing::kDecade : TauSpacing::kAll;
    return;
  }
  *spacing = TauSpacing::kList;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double t;
    if (!ParseDouble(item, &t))  // its range: AllanAnalysisOptions::IsValid, for every caller
      throw Error("--taus: '" + item + "' is not a number of seconds");
    list_s->push_back(t);
  }
  if (list_s->empty()) throw Error("--taus: no taus given");
}

void DataOptions::AddTo(po::options_description* desc) {
  desc->add_options()
      ("clip-outliers", po::value(&clip_outliers_k),
       "set samples beyond K robust sigmas (MAD about each block's robust line) to that line, in every station")
      ("exclude", po::value(&exclude)->composing(),
       "ID or ID:T0-T1 (s from the station's start): leave a station, or a span of it, out of the fit; repeatable");
}

std::optional<double> DataOptions::Clip() const {
  return std::isnan(clip_outliers_k) ? std::nullopt : std::optional<double>(clip_outliers_k);
}

void NominalSpecOption::AddTo(po::options_description* desc, const char* what) {
  desc->add_options()("spec", po::value(&spec), what)("nominal", po::value(&nominal), "the same as --spec (as fit "
                                                                                     "names it)");
}

std::string NominalSpecOption::Path() const {
  if (!spec.empty() && !nominal.empty()) throw Error("--spec and --nominal name the same file: give one");
  if (spec.empty() && nominal.empty()) throw Error("the option '--spec' (or '--nominal') is required but missing");
  return spec.empty() ? nominal : spec;
}

double ParseTimeUnit(const std::string& unit) {
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e3;
  if (unit == "us") return 1e6;
  if (unit == "ns") return 1e9;
  throw Error("--time-unit: '" + unit + "' is not s, ms, us or ns");
}

FitOptions::Loss ParseLoss(const std::string& loss) {
  if (loss == "huber") return FitOptions::Loss::kHuber;
  if (loss == "cauchy") return FitOptions::Loss::kCauchy;
  if (loss != "none") throw Error("--loss: '" + loss + "' is not none, huber or cauchy");
  return FitOptions::Loss::kNone;
}

void PrintNotes(const std::vector<std::string>& notes) {
  for (const std::string& note : notes) {
    if (note.rfind("WARNING: ", 0) == 0)
      std::fprintf(stderr, "gyrocal: warning: %s\n", note.c_str() + 9);
    else
      std::fprintf(stderr, "gyrocal: note: %s\n", note.c_str());
  }
}

std::string NowUtc() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

}  // namespace gyrocal::cli
