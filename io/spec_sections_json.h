// spec_sections_json.h: the fitted spec's sections (calib/spec_sections.h)
// as JSON trees, the form both the YAML and the JSON spec file are written
// from. Keys and their order are the file contract (DESIGN §4).
#pragma once

#include <nlohmann/json.hpp>

#include "calib/spec.h"

namespace gyrocal {

nlohmann::ordered_json EstimateToJson(const Estimate& e);

nlohmann::ordered_json FitSectionToJson(const FitSection& fit);
nlohmann::ordered_json CovarianceToJson(const CovarianceSection& cov);
nlohmann::ordered_json Ieee952ToJson(const Ieee952Section& figures);
nlohmann::ordered_json ProvenanceToJson(const ProvenanceSection& provenance);
nlohmann::ordered_json ImportRecordToJson(const ImportRecord& record);

// The inverses, for a tree read from a spec file. A missing key keeps its
// default; a value of the wrong type throws nlohmann::json::exception (the
// spec reader turns it into an Error naming the file).
FitSection FitSectionFromJson(const nlohmann::ordered_json& j);
CovarianceSection CovarianceFromJson(const nlohmann::ordered_json& j);
Ieee952Section Ieee952FromJson(const nlohmann::ordered_json& j);
ProvenanceSection ProvenanceFromJson(const nlohmann::ordered_json& j);
ImportRecord ImportRecordFromJson(const nlohmann::ordered_json& j);

}  // namespace gyrocal
