#pragma once
/// @file
/// Writes an FMU's modelDescription.xml (FMI 2.0, Co-Simulation) from its variable table: the build runs each
/// FMU's .cpp compiled with -DGYRO_FMU_GENERATOR (fmu/CMakeLists.txt).

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "fmu_core.hpp"
#include "gyro/version.hpp"

namespace gyro::fmu {

inline std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
/// Shortest text that reads back as the same double.
inline std::string xml_number(double v) {
  char buf[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

template <class F>
void write_model_description(std::ostream& os) {
  const auto q = [](std::string_view s) {  // appended piecewise: GCC 12's -Wrestrict misfires on "\"" + string
    std::string out(1, '"');
    out += xml_escape(s);
    out += '"';
    return out;
  };
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<fmiModelDescription fmiVersion=\"2.0\" modelName=" << q(F::kModelName) << " guid=" << q(guid<F>())
     << "\n  description=" << q(F::kDescription) << "\n  author=\"the gyro developers\" version=\"" << gyro::kVersion
     << "\" copyright=\"Copyright 2026 the gyro developers\" license=\"BSD-3-Clause\""
     << "\n  generationTool=\"gyro " << gyro::kVersion
     << " (fmu/model_description.hpp)\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n";
  os << "  <CoSimulation modelIdentifier=" << q(F::kModelIdentifier)
     << " canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\""
     << " canNotUseMemoryManagementFunctions=\"true\" providesDirectionalDerivative=\"false\"/>\n";

  os << "  <UnitDefinitions>\n";
  for (const auto& u : F::kUnits) {
    os << "    <Unit name=" << q(u.name);
    if (u.kg == 0 && u.m == 0 && u.s == 0 && u.rad == 0) {
      os << "/>\n";
      continue;
    }
    os << ">\n      <BaseUnit";
    if (u.kg) os << " kg=\"" << u.kg << "\"";
    if (u.m) os << " m=\"" << u.m << "\"";
    if (u.s) os << " s=\"" << u.s << "\"";
    if (u.rad) os << " rad=\"" << u.rad << "\"";
    if (u.factor != 1) os << " factor=\"" << xml_number(u.factor) << "\"";
    os << "/>\n    </Unit>\n";
  }
  os << "  </UnitDefinitions>\n";

  if (!F::kEnumerations.empty()) {
    os << "  <TypeDefinitions>\n";
    for (const auto& e : F::kEnumerations) {
      os << "    <SimpleType name=" << q(e.name) << " description=" << q(e.description) << ">\n      <Enumeration>\n";
      for (std::size_t i = 0; i < e.count; ++i)
        os << "        <Item name=" << q(e.items[i].name) << " value=\"" << e.items[i].value
           << "\" description=" << q(e.items[i].description) << "/>\n";
      os << "      </Enumeration>\n    </SimpleType>\n";
    }
    os << "  </TypeDefinitions>\n";
  }

  os << "  <LogCategories>\n";
  for (std::size_t i = 0; i < kLogCategories.size(); ++i)
    os << "    <Category name=" << q(kLogCategories[i]) << " description=" << q(kLogCategoryDescriptions[i]) << "/>\n";
  os << "  </LogCategories>\n";

  const auto& e = F::kDefaultExperiment;
  os << "  <DefaultExperiment startTime=\"" << xml_number(e.start) << "\" stopTime=\"" << xml_number(e.stop)
     << "\" stepSize=\"" << xml_number(e.step) << "\"/>\n";

  os << "  <ModelVariables>\n";
  std::vector<std::size_t> outputs, initial_unknowns;  // 1-based indices into ModelVariables
  for (std::size_t i = 0; i < F::kVariables.size(); ++i) {
    const auto& v = F::kVariables[i];
    os << "    <!-- index " << i + 1 << " -->\n    <ScalarVariable name=" << q(v.name) << " valueReference=\"" << v.vr
       << "\" description=" << q(v.description) << " causality=\"" << to_string(v.causality) << "\" variability=\""
       << to_string(v.variability) << "\"";
    if (v.initial != Initial::none) os << " initial=\"" << to_string(v.initial) << "\"";
    os << ">\n      <" << to_string(v.type);
    if (v.type == Type::enumeration) os << " declaredType=" << q(v.declared_type);
    if (v.type == Type::real && !v.unit.empty()) os << " unit=" << q(v.unit);
    // a start value where FMI 2.0 requires or allows one: initial exact/approx, inputs and parameters
    const bool start = v.initial == Initial::exact || v.initial == Initial::approx || v.causality == Causality::input ||
                       (v.initial == Initial::none && v.causality == Causality::parameter);
    if (start) {
      if (v.type == Type::real)
        os << " start=\"" << xml_number(v.start) << "\"";
      else if (v.type == Type::boolean)
        os << " start=\"" << (v.start != 0 ? "true" : "false") << "\"";
      else
        os << " start=\"" << static_cast<int>(v.start) << "\"";
    }
    os << "/>\n    </ScalarVariable>\n";
    if (v.causality == Causality::output) outputs.push_back(i + 1);
    if ((v.causality == Causality::output && (v.initial == Initial::approx || v.initial == Initial::calculated)) ||
        v.causality == Causality::calculated_parameter)
      initial_unknowns.push_back(i + 1);
  }
  os << "  </ModelVariables>\n  <ModelStructure>\n";
  // no `dependencies` attribute: each unknown may depend on every known (the parameters, the inputs)
  if (!outputs.empty()) {
    os << "    <Outputs>\n";
    for (auto i : outputs) os << "      <Unknown index=\"" << i << "\"/>\n";
    os << "    </Outputs>\n";
  }
  if (!initial_unknowns.empty()) {
    os << "    <InitialUnknowns>\n";
    for (auto i : initial_unknowns) os << "      <Unknown index=\"" << i << "\"/>\n";
    os << "    </InitialUnknowns>\n";
  }
  os << "  </ModelStructure>\n</fmiModelDescription>\n";
}

/// `<generator> OUT.xml` writes the model description of F (`-` or no argument: stdout).
template <class F>
int generator_main(int argc, char** argv) {
  std::ostringstream os;
  write_model_description<F>(os);
  if (argc < 2 || std::string(argv[1]) == "-") {
    std::cout << os.str();
    return 0;
  }
  std::ofstream f(argv[1], std::ios::binary);
  f << os.str();
  if (!f) {
    std::cerr << argv[0] << ": cannot write " << argv[1] << "\n";
    return 1;
  }
  return 0;
}

}  // namespace gyro::fmu
