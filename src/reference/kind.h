// The interface of a reference kind (see kinds.h for the registry and docs/MODEL.md, "Adding a
// reference kind").
//
// A kind is a struct with
//   static constexpr const char* name;  // its `reference.kind` value, e.g. "helix"
//   static constexpr const char* doc;   // one line for docs/SCENARIO.md
//   using Sections = std::tuple<P1, P2, ...>;  // the parameter sections it reads
//   static RefSample evaluate(const P1&, const P2&, ..., double t);  // p_d..s_d, ψ_d..ψ̈_d
// and optionally
//   static std::optional<KindProblem> check(const P1&, ..., double duration);  // cross-field
//   static constexpr const char* check_doc;                                    // its rule text
// A section is a plain aggregate with
//   static constexpr const char* key;              // `reference.<key>.*` in scenario files
//   template <class Rows> static void rows(Rows&);  // one r.add(...) per member, in order
// where r.add(key, &Section::member, check, unit, doc[, enum names]) describes a member
// (config/schema_table.cpp turns it into a schema row). Several kinds may share a section (circle
// reads helix's, the curves share `yaw`): it is stored, parsed and documented once.
// Everything here depends on common only, so kinds can be header-only files.
#pragma once

#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "common/types.h"
#include "reference/sample.h"

namespace uamc {

/// Per-value check of a section member; config/schema_table.cpp maps it to a schema Constraint.
struct ParamCheck {
  enum class Kind { kFinite, kPositive, kNonNegative };
  Kind kind = Kind::kFinite;
};
namespace param_check {
inline constexpr ParamCheck finite{ParamCheck::Kind::kFinite};
inline constexpr ParamCheck positive{ParamCheck::Kind::kPositive};
inline constexpr ParamCheck non_negative{ParamCheck::Kind::kNonNegative};
}  // namespace param_check

/// A kind's own cross-field problem: `at` is a key below `reference.` ("waypoints.points").
struct KindProblem {
  std::string at;
  std::string expected;
};

template <class... Kinds>
struct KindList {
  static constexpr std::size_t size = sizeof...(Kinds);
};

namespace kind_detail {

template <class Acc, class... Ts>
struct Unique {
  using type = Acc;
};
template <class... As, class T, class... Ts>
struct Unique<std::tuple<As...>, T, Ts...> {
  using type = typename std::conditional_t<(std::is_same_v<T, As> || ...), Unique<std::tuple<As...>, Ts...>,
                                           Unique<std::tuple<As..., T>, Ts...>>::type;
};
template <class Tuple>
struct UniqueOf;
template <class... Ts>
struct UniqueOf<std::tuple<Ts...>> {
  using type = typename Unique<std::tuple<>, Ts...>::type;
};

template <class List>
struct AllSections;
template <class... Kinds>
struct AllSections<KindList<Kinds...>> {
  using type = typename UniqueOf<decltype(std::tuple_cat(std::declval<typename Kinds::Sections>()...))>::type;
};

template <class K, class List>
struct IndexOf;
template <class K, class... Kinds>
struct IndexOf<K, KindList<K, Kinds...>> {
  static constexpr std::size_t value = 0;
};
template <class K, class First, class... Kinds>
struct IndexOf<K, KindList<First, Kinds...>> {
  static constexpr std::size_t value = 1 + IndexOf<K, KindList<Kinds...>>::value;
};

}  // namespace kind_detail

}  // namespace uamc
