// The contact laws the engine knows. A new law is one header (a struct with `name` and a static
// `template <bool kLedger> compute`, see linear.hpp: with kLedger false it may skip its energy
// terms) plus one line in ContactModels below. The hot loop dispatches with a
// compile-time generated switch (dispatch_contact), never a virtual call.
#pragma once

#include "contact/linear.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

namespace rl {

using ContactModels = std::tuple<LinearContact /* register new laws here */>;

inline constexpr std::size_t kContactModelCount = std::tuple_size_v<ContactModels>;

// Index of a law by name, or -1.
inline int contact_model_index(std::string_view name) {
  int found = -1;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((std::tuple_element_t<I, ContactModels>::name == name ? (found = int(I)) : 0), ...);
  }
  (std::make_index_sequence<kContactModelCount>{});
  return found;
}

inline std::string contact_model_names() {
  std::string s;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((s += (I ? ", " : "") + std::string(std::tuple_element_t<I, ContactModels>::name)), ...);
  }
  (std::make_index_sequence<kContactModelCount>{});
  return s;
}

template <bool kLedger = true>
inline void dispatch_contact(std::uint8_t model, const ContactKinematics& k, const ContactParams& p,
                             ContactHistory& h, ContactResult& r) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((model == I
          ? (std::tuple_element_t<I, ContactModels>::template compute<kLedger>(k, p, h, r), true)
          : false) ||
     ...);
  }
  (std::make_index_sequence<kContactModelCount>{});
}

} // namespace rl
