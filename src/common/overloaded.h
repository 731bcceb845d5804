// The overload set of lambdas for std::visit: std::visit(Overloaded{[](A) {...}, [](B) {...}}, v).
#pragma once

namespace uamc {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace uamc
