// The bond models the engine knows. A new model is one header (a struct with `name` and a static
// `compute(const BondKinematics&, const BondParams&, BondState&, bool intact, BondResult&)`) plus
// one line in BondModels below. Dispatch is a compile-time generated switch, not a virtual call.
#pragma once

#include "bond/contact_bond.hpp"
#include "bond/new_bond.hpp"
#include "bond/parallel_bond.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

namespace rl {

using BondModels = std::tuple<ContactBond, NewBond, ParallelBond /* register new bond models here */>;

inline constexpr std::size_t kBondModelCount = std::tuple_size_v<BondModels>;

inline int bond_model_index(std::string_view name) {
  int found = -1;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((std::tuple_element_t<I, BondModels>::name == name ? (found = int(I)) : 0), ...);
  }(std::make_index_sequence<kBondModelCount>{});
  return found;
}

inline std::string bond_model_name(std::size_t index) {
  std::string s;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((I == index ? (s = std::string(std::tuple_element_t<I, BondModels>::name), 0) : 0), ...);
  }(std::make_index_sequence<kBondModelCount>{});
  return s;
}

inline std::string bond_model_names() {
  std::string s;
  for (std::size_t i = 0; i < kBondModelCount; ++i) s += (i ? ", " : "") + bond_model_name(i);
  return s;
}

inline void dispatch_bond(std::uint8_t model, const BondKinematics& k, const BondParams& p, BondState& s,
                          bool intact, BondResult& r) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((model == I ? (std::tuple_element_t<I, BondModels>::compute(k, p, s, intact, r), true) : false) || ...);
  }(std::make_index_sequence<kBondModelCount>{});
}

} // namespace rl
