#include "config/waypoint_csv.h"

#include <algorithm>
#include <cctype>

#include "config/number.h"

namespace uamc::config {

namespace {

constexpr const char* kColumns[5] = {"t", "x", "y", "z", "yaw"};
constexpr const char* kUnits[5] = {"s", "m", "m", "m", "rad"};

struct Cell {
  std::string text;
  int column;  // 1-based
};

std::vector<Cell> split_cells(const std::string& line) {
  std::vector<Cell> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    std::size_t a = start, b = end;
    while (a < b && std::isspace(static_cast<unsigned char>(line[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(line[b - 1]))) --b;
    out.push_back({line.substr(a, b - a), static_cast<int>(a) + 1});
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

bool read_bounded(std::istream& in, std::size_t limit, std::string* text) {
  char buf[65536];
  text->clear();
  while (in && text->size() <= limit) {
    in.read(buf, sizeof buf);
    text->append(buf, static_cast<std::size_t>(in.gcount()));
  }
  return text->size() <= limit;
}

std::vector<WaypointTable::Row> parse_waypoint_csv(const std::string& text, const std::string& file, const std::string& key,
                                                   std::vector<InputProblem>& problems) {
  std::vector<WaypointTable::Row> rows;
  std::vector<int> row_line;               // line of each row
  std::vector<std::vector<int>> row_cols;  // column of each cell
  const std::size_t before = problems.size();
  bool first = true;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = std::min(text.find('\n', pos), text.size());
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto nonblank = line.find_first_not_of(" \t");
    if (nonblank == std::string::npos || line[nonblank] == '#') {
      if (nl == text.size()) break;
      continue;
    }
    const std::vector<Cell> cells = split_cells(line);
    if (first) {
      first = false;
      if (!parse_number(cells[0].text)) {  // a header line
        bool ok = cells.size() == 4 || cells.size() == 5;
        for (std::size_t k = 0; ok && k < cells.size(); ++k) ok = lower(cells[k].text) == kColumns[k];
        if (!ok)
          problems.emplace_back(SourceLocation{file, line_no, cells[0].column}, key, line,
                                "expected the header t,x,y,z or t,x,y,z,yaw, or a first waypoint of numbers");
        continue;
      }
    }
    if (rows.size() == kMaxWaypoints) {
      problems.emplace_back(SourceLocation{file, line_no, 1}, key, std::to_string(kMaxWaypoints + 1) + " rows or more",
                            "expected at most " + std::to_string(kMaxWaypoints) + " waypoints (this is row " +
                                std::to_string(kMaxWaypoints + 1) + ")");
      return {};
    }
    WaypointTable::Row row;
    std::vector<int> cols;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const char* name = k < 5 ? kColumns[k] : "(extra)";
      const auto x = parse_number(cells[k].text);
      if (!x) {
        problems.emplace_back(SourceLocation{file, line_no, cells[k].column}, key, cells[k].text,
                              std::string("expected a number") + (k < 5 ? std::string(" (") + kUnits[k] + ")" : "") + " in column " +
                                  name + ", got " + (cells[k].text.empty() ? "an empty cell" : "text"));
        continue;
      }
      row.push_back(*x);
      cols.push_back(cells[k].column);
    }
    if (row.size() == cells.size()) {
      rows.push_back(std::move(row));
      row_line.push_back(line_no);
      row_cols.push_back(std::move(cols));
    }
    if (nl == text.size()) break;
  }
  if (problems.size() != before) return {};
  if (const auto p = WaypointTable::check(rows)) {
    const bool located = p->row < rows.size();
    const int line = located ? row_line[p->row] : 0;
    const bool cell = located && p->column >= 0 && static_cast<std::size_t>(p->column) < row_cols[p->row].size();
    const int col = cell ? row_cols[p->row][static_cast<std::size_t>(p->column)] : (located ? 1 : 0);
    std::string value;
    if (cell) value = WaypointTable::shortest(rows[p->row][static_cast<std::size_t>(p->column)]);
    std::string expected = p->expected;
    if (cell) expected += std::string(" in column ") + kColumns[p->column];
    problems.emplace_back(SourceLocation{file, line, col}, key, value, expected);
    return {};
  }
  return rows;
}

}  // namespace uamc::config
