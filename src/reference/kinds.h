// The registry of reference kinds: the one list that makes the `reference.kind` names, the
// `reference.*` schema rows (config/schema_table.cpp), the dispatch of evaluate_reference
// (reference.cpp) and the storage of every kind's parameters (ReferenceParams).
//
// To add a kind: write reference/kinds/<name>.h (a kind and its sections, reference/kind.h
// says what they hold), include it below and append it to ReferenceKinds. Never reorder the
// list: ReferenceKind is the index in it (files store the name, not the index, but keep the
// order stable for the documentation and for code that compares kinds).
#pragma once

#include <array>
#include <cstdint>
#include <tuple>

#include "reference/kind.h"
#include "reference/kinds/figure8.h"
#include "reference/kinds/helix.h"
#include "reference/kinds/lissajous.h"
#include "reference/kinds/pick_place.h"
#include "reference/kinds/point_to_point.h"
#include "reference/kinds/setpoint.h"
#include "reference/kinds/waypoints.h"

namespace uamc {

using ReferenceKinds = KindList<Figure8, Setpoint, PointToPoint, PickPlace, Helix, Circle, Lissajous, Waypoints>;

/// Index of a kind in ReferenceKinds.
enum class ReferenceKind : std::uint8_t {};
template <class K>
inline constexpr ReferenceKind kind_id = static_cast<ReferenceKind>(kind_detail::IndexOf<K, ReferenceKinds>::value);

/// Every section any kind reads, each once, in order of first use.
using ReferenceSections = kind_detail::AllSections<ReferenceKinds>::type;

struct ReferenceParams {
  ReferenceKind kind = kind_id<Figure8>;
  ReferenceSections sections;

  template <class Section>
  Section& get() {
    return std::get<Section>(sections);
  }
  template <class Section>
  const Section& get() const {
    return std::get<Section>(sections);
  }
};

/// Calls f.template operator()<K>() for every kind K of the registry, in order.
template <class F>
void for_each_kind(F&& f) {
  [&]<class... Ks>(KindList<Ks...>) { (f.template operator()<Ks>(), ...); }(ReferenceKinds{});
}

/// Calls f.template operator()<S>() for every section S, in order.
template <class F>
void for_each_section(F&& f) {
  [&]<class... Ss>(std::tuple<Ss...>*) { (f.template operator()<Ss>(), ...); }(static_cast<ReferenceSections*>(nullptr));
}

/// K::evaluate on the sections K reads.
template <class K>
RefSample evaluate_kind(const ReferenceParams& ref, double t) {
  return [&]<class... Ss>(std::tuple<Ss...>*) { return K::evaluate(ref.get<Ss>()..., t); }(static_cast<typename K::Sections*>(nullptr));
}

/// K::check on the sections K reads (nullopt for kinds without one).
template <class K>
std::optional<KindProblem> check_kind(const ReferenceParams& ref) {
  return [&]<class... Ss>(std::tuple<Ss...>*) -> std::optional<KindProblem> {
    if constexpr (requires { K::check(ref.get<Ss>()...); }) return K::check(ref.get<Ss>()...);
    else return std::nullopt;
  }(static_cast<typename K::Sections*>(nullptr));
}

}  // namespace uamc
