// Reference kind `waypoints`: rows (t, x, y, z[, yaw]) from a CSV file or written inline,
// joined by the degree-9 C⁸ spline of common/spline.h (at rest at the first and last
// waypoint, which are held before and after), so p_d and its derivatives up to snap are
// exact and continuous everywhere. Yaw: reference.yaw; mode from_file interpolates the yaw
// column with the same spline (C⁸, so ψ̇_d and ψ̈_d exist). Angles are interpolated as
// written: unwrap them in the file (3.1 then -3.1 turns the long way round).
//
// A scenario stores the rows themselves (emit_scenario writes them inline), so a stored or
// exported scenario replays without the CSV file. This kind was added as docs/MODEL.md, "Adding a
// reference kind" describes: this file and one line in reference/kinds.h; its value type
// (the table) is a schema field type of its own (config/schema.h: waypoint table).
#pragma once

#include <charconv>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "common/spline.h"
#include "reference/kind.h"
#include "reference/kinds/curve_yaw.h"

namespace uamc {

/// The waypoints as data, and the spline through them, built together (so they never
/// disagree). Copies share the spline.
class WaypointTable {
 public:
  using Row = std::vector<double>;  // t, x, y, z[, yaw]

  /// Where rows break the table's rules: row index, column (-1 = the whole row) and what was
  /// expected; nullopt when they make a table. Rules: at least 2 rows, each of 4 or 5 values
  /// like the first, every value finite, t strictly increasing.
  struct Problem {
    std::size_t row = 0;
    int column = -1;
    std::string expected;
  };
  static std::optional<Problem> check(const std::vector<Row>& rows) {
    if (rows.size() < 2)
      return Problem{rows.empty() ? 0 : rows.size() - 1, -1,
                     "expected at least 2 waypoints (rows t, x, y, z[, yaw]), got " + std::to_string(rows.size())};
    const std::size_t n = rows.front().size();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].size() != n || (n != 4 && n != 5))
        return Problem{i, -1, "expected " + std::string(n == 4 || n == 5 ? std::to_string(n) + " values like the first row" : "4 or 5 values") +
                                  " (t, x, y, z[, yaw]), got " + std::to_string(rows[i].size())};
      for (std::size_t k = 0; k < n; ++k)
        if (!std::isfinite(rows[i][k])) return Problem{i, static_cast<int>(k), "expected a finite number"};
      if (i > 0 && !(rows[i][0] > rows[i - 1][0]))
        return Problem{i, 0, "expected t > " + shortest(rows[i - 1][0]) + " s (the previous waypoint's t): times must increase strictly"};
    }
    return std::nullopt;
  }

  static std::string shortest(double x) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
  }

  WaypointTable() = default;
  /// Throws std::invalid_argument when check(rows) finds a problem (readers check first).
  explicit WaypointTable(std::vector<Row> rows) : rows_(std::move(rows)) {
    if (const auto p = check(rows_)) throw std::invalid_argument("WaypointTable: row " + std::to_string(p->row) + ": " + p->expected);
    const int dims = static_cast<int>(rows_.front().size()) - 1;
    std::vector<double> t(rows_.size());
    Eigen::MatrixXd y(static_cast<Eigen::Index>(rows_.size()), dims);
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      t[i] = rows_[i][0];
      for (int k = 0; k < dims; ++k) y(static_cast<Eigen::Index>(i), k) = rows_[i][static_cast<std::size_t>(k) + 1];
    }
    spline_ = std::make_shared<const PiecewisePolynomial>(std::move(t), y);
  }

  const std::vector<Row>& rows() const { return rows_; }
  bool empty() const { return rows_.empty(); }
  bool has_yaw() const { return !rows_.empty() && rows_.front().size() == 5; }
  /// Columns x, y, z (and yaw) over t; only when !empty().
  const PiecewisePolynomial& spline() const { return *spline_; }

  friend bool operator==(const WaypointTable& a, const WaypointTable& b) { return a.rows_ == b.rows_; }

 private:
  std::vector<Row> rows_;
  std::shared_ptr<const PiecewisePolynomial> spline_;
};

struct WaypointsParams {
  static constexpr const char* key = "waypoints";
  WaypointTable points;

  template <class Rows>
  static void rows(Rows& r) {
    r.add("points", &WaypointsParams::points, param_check::finite, "s, m, rad",
          "the waypoints: a CSV file (path relative to the file that names it; columns t, x, y, z and optionally "
          "yaw; an optional header line t,x,y,z[,yaw]; # comments) or inline rows [[t, x, y, z(, yaw)], ...]; "
          "resolved scenarios carry the rows");
  }
};

struct Waypoints {
  static constexpr const char* name = "waypoints";
  static constexpr const char* doc = "waypoints joined by a C⁸ spline (reference.waypoints, reference.yaw)";
  static constexpr const char* check_doc =
      "reference.waypoints.points is given; reference.yaw.mode from_file needs a yaw column";
  using Sections = std::tuple<WaypointsParams, CurveYawParams>;

  static RefSample evaluate(const WaypointsParams& w, const CurveYawParams& yaw, double t) {
    RefSample r;
    if (w.points.empty()) return r;  // refused by check()
    const PiecewisePolynomial::Derivs d = w.points.spline().evaluate(t);
    r.p = d[0].head<3>();
    r.v = d[1].head<3>();
    r.a = d[2].head<3>();
    r.j = d[3].head<3>();
    r.s = d[4].head<3>();
    if (yaw.mode == YawMode::kFromFile && w.points.has_yaw()) {
      r.psi = d[0](3);
      r.psi_dot = d[1](3);
      r.psi_ddot = d[2](3);
    } else {
      apply_curve_yaw(yaw, r);
    }
    return r;
  }

  static std::optional<KindProblem> check(const WaypointsParams& w, const CurveYawParams& yaw) {
    if (w.points.empty())
      return KindProblem{"waypoints.points",
                         "expected reference.waypoints.points (a CSV file or inline rows) when reference.kind is waypoints"};
    if (yaw.mode == YawMode::kFromFile && !w.points.has_yaw())
      return KindProblem{"yaw.mode", "expected a yaw column (t, x, y, z, yaw) in reference.waypoints.points for "
                                     "reference.yaw.mode from_file, or mode constant or along_velocity"};
    return std::nullopt;
  }
};

}  // namespace uamc
