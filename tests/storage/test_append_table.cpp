#include <hdf5.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "storage/append_table.h"
#include "storage/h5file.h"
#include "storage_test_util.h"

using namespace uamc::storage;
using uamc::storage::test::same_bits;
using uamc::storage::test::temp_file;

namespace {

std::vector<AppendColumn> evaluation_columns() {
  return {{"index", ColumnType::int64, {"1", "evaluation index"}},
          {"gains/k_p", ColumnType::float64, {"1/s^2", "position gain"}},
          {"gains/k_d", ColumnType::float64, {"1/s", "velocity gain"}},
          {"objective", ColumnType::float64, {"m", "objective"}},
          {"constraints/failure_rate", ColumnType::float64, {"1", "<= 0 satisfied"}},
          {"wall_time_s", ColumnType::float64, {"s", "wall time"}}};
}

std::vector<double> floats_of(std::int64_t i) {
  const double x = static_cast<double>(i);
  return {1.0 + x, std::sqrt(x), std::sin(x), -0.05 + 1e-3 * x, 0.5 * x};
}

void check_rows(const AppendTable& t, std::int64_t n) {
  REQUIRE(t.rows() == n);
  const auto idx = t.read_int("index");
  const auto names = t.float_columns();
  REQUIRE(idx.size() == static_cast<std::size_t>(n));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const auto col = t.read_float(names[c]);
    REQUIRE(col.size() == static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      INFO(names[c] << " row " << i);
      REQUIRE(same_bits(col[static_cast<std::size_t>(i)], floats_of(i)[c]));
    }
  }
  for (std::int64_t i = 0; i < n; ++i) REQUIRE(idx[static_cast<std::size_t>(i)] == 100 + i);
}

}  // namespace

TEST_CASE("AppendTable rows survive close and reopen and appending continues after them", "[storage][append]") {
  const std::string path = temp_file("append_reopen");
  {
    H5File f = H5File::create(path, false);
    AppendTable t = AppendTable::create(f, "/evaluations", evaluation_columns(), 4);
    for (std::int64_t i = 0; i < 5; ++i) t.append(floats_of(i), {100 + i});
    check_rows(t, 5);
    REQUIRE_THROWS_AS(t.append({1.0}, {1}), StorageError);
    REQUIRE(t.rows() == 5);
  }
  {
    H5File f = H5File::open_rw(path);
    AppendTable t = AppendTable::open(f, "/evaluations");  // discovers the columns
    REQUIRE(t.float_columns() ==
            std::vector<std::string>{"gains/k_p", "gains/k_d", "objective", "constraints/failure_rate", "wall_time_s"});
    REQUIRE(t.int_columns() == std::vector<std::string>{"index"});
    check_rows(t, 5);
    for (std::int64_t i = 5; i < 13; ++i) t.append(floats_of(i), {100 + i});
  }
  H5File f = H5File::open_ro(path);
  AppendTable t = AppendTable::open(f, "/evaluations", evaluation_columns());
  check_rows(t, 13);
  REQUIRE(f.dims("/evaluations/gains/k_p") == Dims{13});
  REQUIRE(f.read_meta("/evaluations/objective").unit == "m");
  REQUIRE_THROWS_AS(t.append(floats_of(13), {113}), StorageError);  // read-only
  REQUIRE_THROWS_AS(t.read_float("index"), StorageError);          // wrong type
  auto wrong = evaluation_columns();
  wrong[0].type = ColumnType::float64;
  REQUIRE_THROWS_AS(AppendTable::open(f, "/evaluations", wrong), StorageError);
}

TEST_CASE("AppendTable counts rows by its shortest column and trims the others on the next append",
          "[storage][append]") {
  // What an append interrupted between two columns would leave: one column a row longer.
  const std::string path = temp_file("append_ragged");
  {
    H5File f = H5File::create(path, false);
    AppendTable t = AppendTable::create(f, "/e", {{"a", ColumnType::float64, {}}, {"b", ColumnType::int64, {}}});
    t.append({1.0}, {1});
    t.append({2.0}, {2});
    const hid_t b = H5Dopen2(f.native_id(), "/e/b", H5P_DEFAULT);
    const hsize_t one = 1;
    REQUIRE(H5Dset_extent(b, &one) >= 0);
    H5Dclose(b);
  }
  H5File f = H5File::open_rw(path);
  AppendTable t = AppendTable::open(f, "/e");
  REQUIRE(t.rows() == 1);
  REQUIRE(t.read_float("a") == std::vector<double>{1.0});
  t.append({3.0}, {3});
  REQUIRE(t.read_float("a") == std::vector<double>{1.0, 3.0});
  REQUIRE(t.read_int("b") == std::vector<std::int64_t>{1, 3});
  REQUIRE(f.dims("/e/a") == Dims{2});
}

namespace {
/// Sets element `row` of a float64 column of a closed file through HDF5 itself (as any
/// HDF5 tool would edit it): the table's checksum is not updated.
void edit_value(const std::string& path, const std::string& dataset, hsize_t row, double value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t fs = H5Dget_space(d);
  const hsize_t one = 1;
  REQUIRE(H5Sselect_hyperslab(fs, H5S_SELECT_SET, &row, nullptr, &one, nullptr) >= 0);
  const hid_t ms = H5Screate_simple(1, &one, nullptr);
  REQUIRE(H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &value) >= 0);
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(d);
  H5Fclose(f);
}
}  // namespace

TEST_CASE("AppendTable rows carry a CRC-32: a value changed after writing is found and its row named", "[storage][append]") {
  const std::string path = temp_file("append_crc");
  {
    H5File f = H5File::create(path, true);
    AppendTable t = AppendTable::create(f, "/evaluations", evaluation_columns(), 4);
    for (std::int64_t i = 0; i < 6; ++i) t.append(floats_of(i), {100 + i});
    REQUIRE(t.has_checksums());
    REQUIRE(t.damaged_rows().empty());
  }
  {  // the checksum column is the table's own: not among the discovered columns
    H5File f = H5File::open_ro(path);
    AppendTable t = AppendTable::open(f, "/evaluations");
    REQUIRE(t.columns().size() == evaluation_columns().size());
    check_rows(t, 6);
    REQUIRE(t.damaged_rows().empty());
  }
  edit_value(path, "/evaluations/gains/k_d", 2, floats_of(2)[1] + 1e-12);
  edit_value(path, "/evaluations/objective", 5, 0.0);
  H5File f = H5File::open_ro(path);
  const AppendTable t = AppendTable::open(f, "/evaluations", evaluation_columns());
  REQUIRE(t.damaged_rows() == std::vector<std::int64_t>{2, 5});
}

TEST_CASE("AppendTable refuses a column named crc (its checksum column)", "[storage][append]") {
  H5File f = H5File::create(temp_file("append_crc_name"), true);
  REQUIRE_THROWS_AS(AppendTable::create(f, "/e", {{"crc", ColumnType::int64, {}}}), StorageError);
}
