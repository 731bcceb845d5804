// Reading waypoint tables (reference.waypoints.points) from CSV files.
//
// Format: one waypoint per line, cells separated by commas: t, x, y, z and optionally yaw
// (s, m in frame W, rad), the same number of cells on every line. Blank lines and lines
// starting with '#' are skipped; the first other line may be the header t,x,y,z[,yaw]
// (case and spaces ignored). Numbers use the scenario files' grammar (config/number.h).
// Then the table's rules (reference/kinds/waypoints.h): at least 2 rows, finite values,
// t strictly increasing. Every problem names the CSV file, line and column, the cell and
// what was expected.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "common/error.h"
#include "reference/kinds/waypoints.h"

namespace uamc::config {

/// The most rows a waypoint table may have (CSV or inline): the resolved scenario, which
/// stores the rows inline, must stay readable by the YAML reader (kMaxYamlNodes) when a result
/// file is merged or replayed. A CSV file is read up to kMaxInputBytes.
inline constexpr std::size_t kMaxWaypoints = 10000;

/// Reads `in` into `text` up to `limit` bytes; false (at once, whatever follows: /dev/zero)
/// when there are more.
bool read_bounded(std::istream& in, std::size_t limit, std::string* text);

/// The rows of the CSV `text` read from `file` (for messages); problems are reported with
/// `key` and collected into `problems` (the rows are then empty).
std::vector<WaypointTable::Row> parse_waypoint_csv(const std::string& text, const std::string& file, const std::string& key,
                                                   std::vector<InputProblem>& problems);

}  // namespace uamc::config
