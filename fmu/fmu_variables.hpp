#pragma once
/// @file
/// The variable table of an FMU: one constexpr array per FMU, read both by the FMI entry points
/// (fmu_core.hpp: get/set by value reference) and by the generator of modelDescription.xml
/// (model_description.hpp), so the two cannot disagree on a value reference, a type or a start value.
///
/// An FMU type F provides (see fmu/cardan.cpp):
///   struct Data;                                   // trivially copyable: every variable's value, plus F's own fields
///   static constexpr std::array<Variable<Data>, n> kVariables;
///   static constexpr std::array<EnumType, m> kEnumerations;   // may be empty
///   static constexpr std::array<Unit, k> kUnits;              // every unit a Real variable names
/// Value references are unique across all types (FMI 2.0 needs them unique per base type only).

#include <array>
#include <cstddef>
#include <string_view>

namespace gyro::fmu {

enum class Type { real, integer, boolean, enumeration };
enum class Causality { parameter, calculated_parameter, input, output, local };
enum class Variability { constant, fixed, tunable, discrete, continuous };
/// none: the attribute is left out (FMI 2.0 then implies the default of the causality/variability pair).
enum class Initial { none, exact, approx, calculated };

/// One scalar variable. Real variables point at a double of Data, the others at an int (fmi2Integer,
/// fmi2Boolean and enumerations are all int).
template <class Data>
struct Variable {
  std::string_view name;
  unsigned vr;
  Type type;
  Causality causality;
  Variability variability;
  Initial initial;
  std::string_view unit;  ///< Real only: a name in F::kUnits
  std::string_view description;
  double start;                      ///< the value at fmi2Instantiate and fmi2Reset
  double Data::* real = nullptr;     ///< Type::real
  int Data::* integer = nullptr;     ///< the other types
  std::string_view declared_type{};  ///< Type::enumeration: a name in F::kEnumerations
};

/// The common kinds of row: a fixed Real parameter (set before initialization, start = its default) and a
/// continuous Real output (computed by the FMU).
template <class Data>
constexpr Variable<Data> real_parameter(std::string_view name, unsigned vr, std::string_view unit,
                                        std::string_view description, double start, double Data::* field) {
  return {name,        vr,    Type::real, Causality::parameter, Variability::fixed, Initial::exact, unit,
          description, start, field};
}
template <class Data>
constexpr Variable<Data> real_output(std::string_view name, unsigned vr, std::string_view unit,
                                     std::string_view description, double Data::* field) {
  return {name,        vr, Type::real, Causality::output, Variability::continuous, Initial::calculated, unit,
          description, 0,  field};
}
/// A Real input: set by the master before each fmi2DoStep (continuous: the FMU holds it over the step).
template <class Data>
constexpr Variable<Data> real_input(std::string_view name, unsigned vr, std::string_view unit,
                                    std::string_view description, double start, double Data::* field) {
  return {name,        vr,    Type::real, Causality::input, Variability::continuous, Initial::none, unit,
          description, start, field};
}

/// A unit of UnitDefinitions: the exponents of the SI base units it is made of.
struct Unit {
  std::string_view name;
  int kg = 0, m = 0, s = 0, rad = 0;
  double factor = 1;  ///< the value in SI units is factor times the value in this unit (deg: pi/180)
};

struct EnumItem {
  std::string_view name;
  int value;
  std::string_view description;
};
/// An enumeration of TypeDefinitions (at most 8 items).
struct EnumType {
  std::string_view name;
  std::string_view description;
  std::array<EnumItem, 8> items{};
  std::size_t count = 0;
};

constexpr std::string_view to_string(Causality c) {
  constexpr std::array<std::string_view, 5> s{"parameter", "calculatedParameter", "input", "output", "local"};
  return s[static_cast<std::size_t>(c)];
}
constexpr std::string_view to_string(Variability v) {
  constexpr std::array<std::string_view, 5> s{"constant", "fixed", "tunable", "discrete", "continuous"};
  return s[static_cast<std::size_t>(v)];
}
constexpr std::string_view to_string(Initial i) {
  constexpr std::array<std::string_view, 4> s{"", "exact", "approx", "calculated"};
  return s[static_cast<std::size_t>(i)];
}
constexpr std::string_view to_string(Type t) {
  constexpr std::array<std::string_view, 4> s{"Real", "Integer", "Boolean", "Enumeration"};
  return s[static_cast<std::size_t>(t)];
}

/// Checks a table at compile time (static_assert in each FMU): unique names and value references, every
/// variable bound to a field of its type, every Real with a known unit and every enumeration declared.
template <class Data, std::size_t N, std::size_t M, std::size_t K>
constexpr bool well_formed(const std::array<Variable<Data>, N>& vars, const std::array<EnumType, M>& enums,
                           const std::array<Unit, K>& units) {
  for (std::size_t i = 0; i < N; ++i) {
    const auto& v = vars[i];
    if (v.name.empty() || v.description.empty()) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (vars[j].vr == v.vr || vars[j].name == v.name) return false;
    if (v.type == Type::real) {
      if (v.real == nullptr || v.integer != nullptr) return false;
      bool known = false;
      for (const auto& u : units) known = known || u.name == v.unit;
      if (!known) return false;
    } else {
      if (v.integer == nullptr || v.real != nullptr || !v.unit.empty()) return false;
    }
    if (v.type == Type::enumeration) {
      bool declared = false;
      for (const auto& e : enums) declared = declared || e.name == v.declared_type;
      if (!declared) return false;
    }
  }
  return true;
}

}  // namespace gyro::fmu
