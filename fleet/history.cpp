// A unit's history: each parameter across its calibrations, its drift and
// the date its drift band reaches a limit.
#include <algorithm>
#include <map>

#include "calib/error.h"
#include "fleet/lot.h"

namespace gyrocal::fleet {

std::optional<Limit> LimitOfParameter(const Limits& limits, const std::string& name) {
  const size_t dot = name.find('.');
  const std::string all = dot == std::string::npos ? "" : "all." + name.substr(dot + 1);
  // A triad's inter_axis_angle_xy_deg is judged by inter_axis_angle_deg.
  const bool angle = name.rfind("inter_axis_angle_", 0) == 0;
  for (const Limit& l : limits.limits)
    if (l.key == name || (!all.empty() && l.key == all) || (angle && l.key == "inter_axis_angle_deg")) return l;
  return std::nullopt;
}

namespace {

std::vector<DriftPoint> MeasuredPoints(const ParameterHistory& h) {
  std::vector<DriftPoint> points;
  for (const HistoryPoint& p : h.points) {
    const ParameterRow& r = p.parameter;
    if (Measured(r) && r.sigma && *r.sigma > 0)
      points.push_back({*DaysOfIsoDate(p.test_date), *r.value, *r.sigma});
  }
  return points;
}

}  // namespace

namespace {

// "'SN1' model 'G1' (gyro)", or "model -" for a spec that named none.
std::string UnitName(const CalibrationRow& c) {
  return QuotedField(c.serial) + " model " + (c.model.empty() ? "-" : QuotedField(c.model)) + " (" + c.sensor + ")";
}

// A drift across two units is no unit's: a serial naming several is refused.
void RefuseSeveralUnits(const std::vector<CalibrationRow>& calibrations) {
  std::vector<std::string> models, names;
  for (const CalibrationRow& c : calibrations)
    if (std::find(models.begin(), models.end(), c.model) == models.end()) {
      models.push_back(c.model);
      names.push_back(UnitName(c));
    }
  if (names.size() < 2) return;
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error("serial " + QuotedField(calibrations[0].serial) + " names " + std::to_string(names.size()) +
              " units: " + list + "; choose one with --model M (--model - for none)");
}

}  // namespace

UnitHistory HistoryOf(const Registry& registry, const std::string& serial, const std::optional<std::string>& model,
                      const Limits* limits) {
  UnitHistory h;
  h.serial = serial;
  h.calibrations = registry.Calibrations("", serial, model);
  if (h.calibrations.empty())
    throw Error("unit " + QuotedField(serial) + (model ? " model " + (model->empty() ? "-" : QuotedField(*model)) : "") +
                " has no calibrations in the registry");
  RefuseSeveralUnits(h.calibrations);
  h.model = h.calibrations[0].model;
  h.sensor = h.calibrations[0].sensor;
  if (limits) h.coverage_k = limits->coverage_k;
  h.with_limits = limits != nullptr;
  std::map<std::string, size_t> index;
  for (const CalibrationRow& c : h.calibrations)
    for (const ParameterRow& p : registry.Parameters(c.id)) {
      auto [it, fresh] = index.try_emplace(p.name, h.parameters.size());
      if (fresh) h.parameters.push_back({p.name, p.unit, {}, std::nullopt, std::nullopt, std::nullopt, 0});
      h.parameters[it->second].points.push_back({c.test_date, c.id, p});
    }
  for (ParameterHistory& p : h.parameters) {
    const std::vector<DriftPoint> measured = MeasuredPoints(p);
    p.measured = static_cast<int>(measured.size());
    std::vector<int64_t> days;
    for (const DriftPoint& d : measured)
      if (std::find(days.begin(), days.end(), d.day) == days.end()) days.push_back(d.day);
    p.measured_dates = static_cast<int>(days.size());
    p.drift = FitDrift(measured);
    if (!limits) continue;
    p.limit = LimitOfParameter(*limits, p.name);
    if (!p.drift || !p.limit) continue;
    p.recalibration_day = RecalibrationDay(*p.drift, p.limit->lo, p.limit->hi, limits->coverage_k);
    if (p.recalibration_day && (!h.recalibration_day || *p.recalibration_day < *h.recalibration_day)) {
      h.recalibration_day = p.recalibration_day;
      h.recalibration_parameter = p.name;
    }
  }
  return h;
}

nlohmann::ordered_json HistoryToJson(const UnitHistory& h) {
  nlohmann::ordered_json j;
  j["serial"] = h.serial;
  j["model"] = h.model;
  j["sensor"] = h.sensor;
  j["calibrations"] = nlohmann::ordered_json::array();
  for (const CalibrationRow& c : h.calibrations)
    j["calibrations"].push_back({{"id", c.id}, {"test_date", c.test_date}, {"lot", c.lot}, {"spec_sha256", c.spec_sha256}});
  j["recalibration_rule"] = "the first date on which the drift line's +/- k sigma band reaches a limit, k = " +
                            MessageNumber(h.coverage_k);
  j["recalibration_date"] = h.recalibration_day ? nlohmann::ordered_json(IsoDateOfDays(*h.recalibration_day)) : nullptr;
  j["recalibration_parameter"] = h.recalibration_parameter;
  j["parameters"] = nlohmann::ordered_json::array();
  for (const ParameterHistory& p : h.parameters) {
    nlohmann::ordered_json e{{"name", p.name}, {"unit", p.unit}, {"points", nlohmann::ordered_json::array()}};
    for (const HistoryPoint& q : p.points) {
      const ParameterRow& r = q.parameter;
      e["points"].push_back({{"test_date", q.test_date},
                             {"value", r.value ? nlohmann::ordered_json(*r.value) : nullptr},
                             {"sigma", r.sigma ? nlohmann::ordered_json(*r.sigma) : nullptr},
                             {"state", ParamStateName(r.state)}});
    }
    if (p.drift)
      e["drift"] = {{"rate_per_year", p.drift->rate_per_year}, {"sigma_per_year", p.drift->rate_sigma_per_year},
                    {"n", p.drift->n}, {"chi2", p.drift->chi2}, {"dof", p.drift->dof}, {"sigma_scale", p.drift->scale}};
    if (p.limit) e["limit"] = p.limit->text;
    if (p.recalibration_day) e["recalibration_date"] = IsoDateOfDays(*p.recalibration_day);
    j["parameters"].push_back(e);
  }
  return j;
}

}  // namespace gyrocal::fleet
