// Typed access to a Scenario by path, without YAML: the numeric paths a campaign disperses
// and a tuning frees, their values, units and matrices (implemented in access.cpp on the
// schema table, config/schema.h). Reading and writing scenario files is
// config/scenario_yaml.h, which includes this.
//
// Paths. A field is addressed by its dotted key path, `vehicle.mass`. A component of a vector
// field by a 0-based index, `controller.gamma[5]`; an entry of a 3x3 matrix field by row and
// column, `vehicle.inertia[0][1]`. Matrix fields are symmetric inertia tensors: setting
// `[i][j]` also sets `[j][i]`, and numeric_paths() lists only the upper triangle (i <= j).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "config/schema.h"
#include "model/scenario.h"

namespace uamc {

/// The resolved value of a field as text, as emit_scenario (config/scenario_yaml.h) writes it.
std::string field_text(const schema::Field& f, const Scenario& s);

/// Shortest decimal text that reads back as exactly `x` (std::to_chars); a scientific
/// form always carries a '.' ("1.0e-05") so that YAML 1.1 readers see a float.
std::string format_double(double x);

/// Paths of the fields whose values differ between `a` and `b` (bitwise comparison of
/// doubles), in schema order; empty when the scenarios are identical.
std::vector<std::string> differing_fields(const Scenario& a, const Scenario& b);

/// Every dispersible numeric scalar path, in schema order: scalars, vector components
/// `path[i]`, and the upper triangle `path[i][j]` (i <= j) of matrix fields.
std::vector<std::string> numeric_paths();

/// Paths of the 3x3 matrix fields (for get_matrix), e.g. "vehicle.inertia".
std::vector<std::string> matrix_paths();

/// nullopt when `path` addresses a numeric scalar (any i, j for matrices); otherwise a
/// problem text, with a "did you mean ...?" suggestion for unknown keys.
std::optional<std::string> check_path(const std::string& path);

/// Sets the numeric scalar at `path` (check_path must accept it; a matrix entry [i][j] also
/// sets [j][i]). Returns false, leaving `s` unchanged, for any other path.
bool set_numeric(Scenario& s, const std::string& path, double value);

/// The resolved value at `path` (defaults included), nullopt when check_path fails.
std::optional<double> get_numeric(const Scenario& s, const std::string& path);

/// The resolved matrix at a matrix path, nullopt for any other path.
std::optional<Mat3> get_matrix(const Scenario& s, const std::string& path);

/// The schema's SI unit of the numeric field a scalar path addresses ("kg", "N m"; "1" for a
/// dimensionless field), as written on result datasets; nullopt when check_path fails.
std::optional<std::string> unit_of_path(const std::string& path);

}  // namespace uamc
